"""Atomic file output: write temporary files in the target directory, then rename.

Readers (and a second ``symdyn derive`` running at the same time) see either the old or the
new version of every file, never a part of one. A failure or Ctrl-C before the renames
leaves every existing output as it was and no temporary file behind.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Mapping

from ..errors import SymdynError

__all__ = ["write_atomic", "write_all_atomic", "ensure_directory", "check_output_directory", "TEMP_SUFFIX"]

#: suffix of the temporary files (``.NAME.<random>.tmp``) renamed into place
TEMP_SUFFIX = ".tmp"


def check_output_directory(path: Path) -> None:
    """An output directory given by the user must be a writable directory, or be missing with
    an existing writable parent (it is then created, like ``mkdir``; a missing parent is
    reported instead of creating a whole tree from a typo). Checked before any work."""
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise SymdynError(str(path), "", "cannot write outputs: a file is in the way of the output directory")
        if not os.access(path, os.W_OK | os.X_OK):
            raise SymdynError(str(path), "", "output directory is not writable")
        return
    parent = path.absolute().parent
    if not parent.is_dir():
        raise SymdynError(str(path), "", f"output directory does not exist, nor does its parent {parent} (create it first)")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise SymdynError(str(path), "", f"output directory does not exist and cannot be created: {parent} is not writable")


def ensure_directory(path: Path) -> None:
    """Create an output directory (and parents) or raise a one-line SymdynError."""
    if path.exists() and not path.is_dir():
        raise SymdynError(str(path), "", "cannot write outputs: a file is in the way of the output directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SymdynError(str(path), "", f"cannot create output directory ({exc.strerror or exc})") from None


def _stage(path: Path, text: str) -> str:
    """Write ``text`` to a new temporary file next to ``path``; returns its name."""
    if path.exists() and path.is_dir():
        raise SymdynError(str(path), "", "cannot write output: a directory is in the way")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=TEMP_SUFFIX, dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return tmp


def write_all_atomic(files: Mapping[Path, str]) -> list[Path]:
    """Write several files: every one is first staged as a temporary file, then all are renamed.

    A failure (disk full, permissions, Ctrl-C) while staging leaves every existing file as
    it was; the renames come last, each atomic. Returns the paths written, in order.
    """
    staged: list[tuple[str, Path]] = []
    current: Path | None = None
    try:
        for path, text in files.items():
            current = Path(path)
            ensure_directory(current.parent)
            staged.append((_stage(current, text), current))
        for tmp, path in staged:
            current = path
            os.replace(tmp, path)
        staged = []
    except OSError as exc:
        raise SymdynError(str(current), "", f"cannot write output ({exc.strerror or exc})") from None
    finally:
        for tmp, _ in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)
    return [Path(p) for p in files]


def write_atomic(path: Path, text: str) -> None:
    """Replace ``path`` with ``text`` so that readers see the old or the new file, never a part."""
    write_all_atomic({Path(path): text})
