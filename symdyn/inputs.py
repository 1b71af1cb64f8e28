"""Reading input files with a bound: an endless device or a huge file is an error, not a hang."""

from __future__ import annotations

import os
import re
from pathlib import Path

from .errors import SymdynError

__all__ = ["read_limited", "NUMBER"]

#: a decimal number as a user writes one (float() would also take 1_0 or non-ASCII digits)
NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|[-+]?(?:inf|nan)", re.IGNORECASE)


def read_limited(path: str | os.PathLike, limit: int, what: str = "file") -> bytes:
    """The bytes of ``path``, at most ``limit`` of them: reading stops at ``limit + 1`` bytes (so
    that /dev/zero or a growing file cannot exhaust memory) and more is an error naming the file."""
    label = str(path)
    p = Path(path)
    try:
        if p.is_dir():
            raise SymdynError(label, "", f"is a directory, not a {what}")
        with open(p, "rb") as fh:
            raw = fh.read(limit + 1)
    except FileNotFoundError:
        raise SymdynError(label, "", "file not found") from None
    except IsADirectoryError:
        raise SymdynError(label, "", f"is a directory, not a {what}") from None
    except OSError as exc:
        raise SymdynError(label, "", f"cannot read file ({exc.strerror or exc})") from None
    if len(raw) > limit:
        raise SymdynError(label, "", f"file too large (more than {limit} bytes)")
    return raw
