"""Atomic file output: write a temporary file in the target directory, then rename."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import SymdynError

__all__ = ["write_atomic", "ensure_directory"]


def ensure_directory(path: Path) -> None:
    """Create an output directory (and parents) or raise a one-line SymdynError."""
    if path.exists() and not path.is_dir():
        raise SymdynError(str(path), "", "cannot write outputs: a file is in the way of the output directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SymdynError(str(path), "", f"cannot create output directory ({exc.strerror or exc})") from None


def write_atomic(path: Path, text: str) -> None:
    """Replace ``path`` with ``text`` so that readers see the old or the new file, never a part."""
    path = Path(path)
    ensure_directory(path.parent)
    if path.exists() and path.is_dir():
        raise SymdynError(str(path), "", "cannot write output: a directory is in the way")
    fd, tmp = None, None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fd = None
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise SymdynError(str(path), "", f"cannot write output ({exc.strerror or exc})") from None
    finally:
        if fd is not None:
            os.close(fd)
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
