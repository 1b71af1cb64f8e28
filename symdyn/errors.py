"""Errors and warnings about robot descriptions and symdyn runs.

Every problem a user can cause is reported as one line naming the file, the
field path inside it and what is wrong, for example::

    robots/x.yaml: links[2].inertia.ixx: must be a number or expression, got [1, 2]
"""

from __future__ import annotations

__all__ = ["SymdynError", "SymdynWarning", "format_location"]


def format_location(file: str | None, path: str | None) -> str:
    """``file: path: `` prefix with empty parts left out."""
    parts = [p for p in (file, path) if p]
    return "".join(f"{p}: " for p in parts)


class SymdynError(Exception):
    """A problem with user input or a run, reported as one line.

    Attributes:
        file: the description file (or ``<string>`` for text input), may be None.
        path: the field path inside it, e.g. ``links[2].inertia.ixx``, may be empty.
        message: what is wrong.
        line: 1-based line in the file when known (not part of ``str()``).
    """

    def __init__(self, file: str | None, path: str | None, message: str, *, line: int | None = None):
        self.file = file
        self.path = path or ""
        self.message = message
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        return f"{format_location(self.file, self.path)}{self.message}"

    def __reduce__(self):  # picklable for worker processes
        return (_rebuild_error, (type(self), self.file, self.path, self.message, self.line))


def _rebuild_error(cls, file, path, message, line):
    return cls(file, path, message, line=line)


class SymdynWarning:
    """A suspicious but accepted construct (an error under ``--strict``). ``kind`` names warnings
    a command may settle (``"near_right_angle"``: numbers within ``value`` rad of multiples of pi/2,
    which a --tolerance of at least ``value`` takes as exact)."""

    __slots__ = ("file", "path", "message", "line", "kind", "value")

    def __init__(
        self,
        file: str | None,
        path: str | None,
        message: str,
        *,
        line: int | None = None,
        kind: str = "",
        value: float | None = None,
    ):
        self.file = file
        self.path = path or ""
        self.message = message
        self.line = line
        self.kind = kind
        self.value = value

    def __str__(self) -> str:
        return f"{format_location(self.file, self.path)}warning: {self.message}"

    def __repr__(self) -> str:
        return f"SymdynWarning({str(self)!r})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SymdynWarning) and str(self) == str(other)

    def __hash__(self) -> int:
        return hash(str(self))

    def as_error(self) -> SymdynError:
        return SymdynError(self.file, self.path, self.message, line=self.line)
