"""Atomic file output: write temporary files in the target directory, then rename.

Readers (and a second ``symdyn derive`` running at the same time) see either the old or the
new version of every file, never a part of one. A failure or Ctrl-C before the renames
leaves every existing output as it was and no temporary file behind.

* The outputs of one robot (:func:`write_directory_atomic`) are staged in a new directory next
  to ``DIR/NAME`` and switched in with one atomic exchange (Linux ``renameat2`` with
  ``RENAME_EXCHANGE``), so a reader never sees the new header beside the old module, even if the
  process is killed; files of others in ``DIR/NAME`` are kept. Where the exchange is not
  available the files are renamed one by one.
* A symbolic link is written through (its target is replaced, the link stays); a device or a
  FIFO (``-o /dev/stdout``) is written to directly, never replaced by a regular file; an
  existing file keeps its permission bits.
* Temporary names carry the writer's process id: those of a process that was killed (SIGKILL
  cannot be caught) are removed by the next write into the same directory.
"""

from __future__ import annotations

import ctypes
import os
import re
import shutil
import stat
import tempfile
from pathlib import Path
from typing import Mapping

from ..errors import SymdynError

__all__ = [
    "write_atomic",
    "write_all_atomic",
    "write_directory_atomic",
    "write_texts",
    "ensure_directory",
    "check_output_directory",
    "check_output_file",
    "same_file",
    "TEMP_SUFFIX",
]

#: suffix of the temporary files and directories (``.NAME.<pid>.<random>.tmp``) renamed into place
TEMP_SUFFIX = ".tmp"
_TEMP_RE = re.compile(r"^\..+\.(\d+)\.[^.]+\.tmp$")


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
        raise SymdynError(
            str(path), "", f"output directory does not exist, nor does its parent {parent} (create it first)"
        )
    if not os.access(parent, os.W_OK | os.X_OK):
        raise SymdynError(
            str(path), "", f"output directory does not exist and cannot be created: {parent} is not writable"
        )


def same_file(a: str | os.PathLike, b: str | os.PathLike) -> bool:
    """``a`` and ``b`` are one existing file (the same inode: the same path, a link to it, a hard link)."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def check_output_file(path: str | os.PathLike, inputs=(), option: str = "-o") -> None:
    """The rule of every command's output file, checked before any work: it may not be one of the
    command's ``inputs`` (the same file, through links too), nor a directory; its folder must
    exist or be missing with an existing parent (it is then created, one level, like ``derive
    -o DIR``: a typo does not create a tree)."""
    path = Path(path)
    for source in inputs:
        if source is not None and same_file(path, source):
            raise SymdynError(
                str(path),
                option,
                f"is an input of this command ({source}): refusing to overwrite it; write the output elsewhere",
            )
    if path.is_dir():
        raise SymdynError(str(path), option, "is a directory, not a file to write")
    parent = path.absolute().parent
    if not parent.exists():
        if not parent.parent.is_dir():
            raise SymdynError(
                str(path),
                option,
                f"its folder {parent} does not exist, nor does that folder's parent (create it first)",
            )
        if not os.access(parent.parent, os.W_OK | os.X_OK):
            raise SymdynError(
                str(path),
                option,
                f"its folder {parent} does not exist and cannot be created: {parent.parent} is not writable",
            )
    elif not parent.is_dir():
        raise SymdynError(str(path), option, f"a file is in the way of its folder {parent}")
    elif not os.access(parent, os.W_OK | os.X_OK) and not _special(path):
        raise SymdynError(str(path), option, f"its folder {parent} is not writable")


def ensure_directory(path: Path) -> None:
    """Create an output directory (and parents) or raise a one-line SymdynError."""
    if path.exists() and not path.is_dir():
        raise SymdynError(str(path), "", "cannot write outputs: a file is in the way of the output directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SymdynError(str(path), "", f"cannot create output directory ({exc.strerror or exc})") from None


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # somebody else's process: alive
        return True
    return True


def clean_stale(directory: Path) -> None:
    """Remove the temporary files and directories of writers that no longer run (killed)."""
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return
    for entry in entries:
        m = _TEMP_RE.match(entry.name)
        if m and not _alive(int(m.group(1))):
            try:
                if entry.is_dir(follow_symlinks=False):
                    shutil.rmtree(entry.path, ignore_errors=True)
                else:
                    os.unlink(entry.path)
            except OSError:
                pass


def _temp_name(path: Path) -> str:
    return f".{path.name}.{os.getpid()}."


def _resolve(path: Path) -> Path:
    """The file a path writes: through symbolic links (the link stays a link)."""
    path = Path(path)
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _special(path: Path) -> bool:
    """A device, FIFO or socket: written to directly, never replaced."""
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)


def _open_for(fd_or_path, content: str | bytes):
    """A file object for ``content``: binary for bytes (a PNG), UTF-8 text with \\n line ends else."""
    if isinstance(content, bytes):
        return open(fd_or_path, "wb")
    return open(fd_or_path, "w", encoding="utf-8", newline="\n")


def _stage(path: Path, text: str | bytes, directory: Path | None = None) -> str:
    """Write ``text`` (or bytes) to a new temporary file next to ``path`` (or in ``directory``);
    returns its name. It gets the permission bits of the file it will replace (0644 for a new one)."""
    if path.exists() and path.is_dir():
        raise SymdynError(str(path), "", "cannot write output: a directory is in the way")
    fd, tmp = tempfile.mkstemp(prefix=_temp_name(path), suffix=TEMP_SUFFIX, dir=directory or path.parent)
    try:
        with _open_for(fd, text) as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        try:
            mode = stat.S_IMODE(os.stat(path).st_mode) if path.exists() else 0o644
        except OSError:
            mode = 0o644
        os.chmod(tmp, mode)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return tmp


def write_all_atomic(files: Mapping[Path, str | bytes]) -> list[Path]:
    """Write several files (text, or bytes such as a PNG): every one is first staged as a
    temporary file, then all are renamed.

    A failure (disk full, permissions, Ctrl-C) while staging leaves every existing file as
    it was; the renames come last, each atomic. Returns the paths written, in order.
    """
    staged: list[tuple[str, Path]] = []
    current: Path | None = None
    try:
        for path, text in files.items():
            current = Path(path)
            if _special(current):  # a device or FIFO (/dev/stdout into a pipe): write through the path as given
                with _open_for(current, text) as fh:
                    fh.write(text)
                continue
            current = _resolve(current)
            ensure_directory(current.parent)
            clean_stale(current.parent)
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


def write_atomic(path: Path, text: str | bytes) -> None:
    """Replace ``path`` with ``text`` (or bytes) so that readers see the old or the new file, never a part."""
    write_all_atomic({Path(path): text})


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux renameat2 RENAME_EXCHANGE); False where unavailable."""
    if not hasattr(os, "uname") or os.uname().sysname != "Linux":
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    return False


def write_directory_atomic(directory: Path, files: Mapping[str, str]) -> list[Path]:
    """Write ``files`` (name → text) into ``directory`` as one set: readers see all the old
    files or all the new ones (see the module docstring). Returns the paths written."""
    target = _resolve(Path(directory))
    parent = target.parent
    ensure_directory(parent)
    clean_stale(parent)
    if target.exists() and not target.is_dir():
        raise SymdynError(str(directory), "", "cannot write outputs: a file is in the way of the output directory")
    one_by_one = {target / name: text for name, text in files.items()}
    if target.is_dir() and any(_special(target / name) or (target / name).is_symlink() for name in files):
        return write_all_atomic(one_by_one)  # devices and links among the outputs: file by file
    staging = Path(tempfile.mkdtemp(prefix=_temp_name(target), suffix=TEMP_SUFFIX, dir=parent))
    try:
        try:
            for name, text in files.items():
                (staging / name).parent.mkdir(parents=True, exist_ok=True)  # a name may hold a folder (matlab/...)
                os.replace(_stage(target / name, text, (staging / name).parent), staging / name)
            if target.is_dir():  # keep whatever else is there (hard links: no copy, the same files)
                if not _keep_others(target, staging, set(files), ""):
                    return write_all_atomic(one_by_one)  # a subdirectory of the user's: leave the directory where it is
                os.chmod(staging, stat.S_IMODE(os.stat(target).st_mode))
            else:
                os.chmod(staging, 0o777 & ~_umask())
        except OSError as exc:
            raise SymdynError(str(directory), "", f"cannot write output ({exc.strerror or exc})") from None
        try:
            if not target.exists():
                os.rename(staging, target)
                return list(one_by_one)
            if _exchange(staging, target):
                return list(one_by_one)  # the old set is now at ``staging``, removed below
        except OSError:
            pass  # a concurrent writer got there first, or the file system cannot: file by file
        return write_all_atomic(one_by_one)
    finally:
        if staging.exists():
            shutil.rmtree(staging, ignore_errors=True)


def write_texts(directory: Path, texts: Mapping[str, str]) -> dict[str, Path]:
    """Write generated texts (name → text; a name may hold a folder, ``matlab/NAME_fn.m``) into a
    scratch ``directory`` such as ``symdyn check``'s, plainly: no staging, no kept files.
    Returns {name: path}. Outputs a user keeps go through :func:`write_directory_atomic`."""
    directory = Path(directory)
    paths = {}
    for name, text in texts.items():
        if Path(name).is_absolute() or ".." in Path(name).parts:
            raise ValueError(f"generated file name {name!r} leaves {directory}")
        path = directory / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        paths[name] = path
    return paths


def _keep_others(source: Path, staging: Path, names: set[str], prefix: str) -> bool:
    """Link into ``staging`` every entry of ``source`` that is not an output (``names``: paths
    relative to the robot's directory). Folders of the outputs (``matlab/``) are kept
    recursively; False when ``source`` holds a folder of the user's (which is then left where it is)."""
    folders = {n.split("/")[0] for n in (x[len(prefix) :] for x in names if x.startswith(prefix)) if "/" in n}
    for entry in os.scandir(source):
        rel = prefix + entry.name
        if rel in names:
            continue
        if entry.is_symlink():
            os.symlink(os.readlink(entry.path), staging / entry.name)
        elif entry.is_file(follow_symlinks=False):
            try:
                os.link(entry.path, staging / entry.name)
            except OSError:
                shutil.copy2(entry.path, staging / entry.name)
        elif entry.is_dir(follow_symlinks=False) and entry.name in folders:
            (staging / entry.name).mkdir(exist_ok=True)
            if not _keep_others(Path(entry.path), staging / entry.name, names, rel + "/"):
                return False
            os.chmod(staging / entry.name, stat.S_IMODE(os.stat(entry.path).st_mode))
        else:
            return False
    return True


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
