"""Torque tables for ``symdyn simulate --tau-file``: rows t, tau1..taun, read strictly.

Every cell must be a finite decimal number and every row must have n + 1 of them, separated
by commas; times must increase from row to row. Anything else is a one-line error naming the
line and the column: a cell that does not parse is never dropped or read as a gap to
interpolate over. Blank lines and lines starting with ``#`` are skipped, and the first row may
be a header of names (each starting with a letter: ``t, tau1, tau2``).
"""

from __future__ import annotations

import re
from array import array

import numpy as np

from ..errors import SymdynError
from ..inputs import NUMBER, read_limited

__all__ = ["read_torque_table", "interpolator", "MAX_TABLE_BYTES"]

#: a torque table larger than this is refused
MAX_TABLE_BYTES = 50_000_000
#: a header cell: a name (t, tau1, "tau_1 (N m)"), never something that looks like a number
_NAME = re.compile(r"\"?[A-Za-z_][^,\"]*\"?")


def read_torque_table(path: str, n: int) -> np.ndarray:
    """The rows (t, tau1..taun) of the CSV file ``path`` as an array (rows, n + 1)."""
    raw = read_limited(path, MAX_TABLE_BYTES, "torque table")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise SymdynError(path, "", "not valid UTF-8 text") from None
    width = n + 1
    number = NUMBER.pattern
    row = re.compile(rf"\s*(?:{number})\s*(?:,\s*(?:{number})\s*){{{n}}}")  # the fast path: a whole row of numbers
    values = array("d")
    last_line, last_t = 0, -np.inf
    first = True
    for line_no, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        if row.fullmatch(stripped):
            cells = [float(c) for c in stripped.split(",")]
            if not all(np.isfinite(cells)):
                _cells(path, line_no, stripped, width, n)  # names the cell
        else:
            if first and _header(stripped, width):
                first = False
                continue
            cells = _cells(path, line_no, stripped, width, n)
        first = False
        if not cells[0] > last_t:
            raise SymdynError(
                path,
                f"line {line_no}, column 1 (t)",
                f"time {cells[0]:g} s does not increase (line {last_line} has {last_t:g} s)",
            )
        last_line, last_t = line_no, cells[0]
        values.extend(cells)
    if not values:
        raise SymdynError(path, "", f"no rows: the table needs rows t,tau1..tau{n}")
    return np.frombuffer(values, dtype=float).reshape(-1, width).copy()


def _header(line: str, width: int) -> bool:
    """A first row of names: every cell a name, none a number; the wrong count is an error."""
    cells = [c.strip() for c in line.split(",")]
    return len(cells) == width and all(_NAME.fullmatch(c) and not NUMBER.fullmatch(c) for c in cells)


def _cells(path: str, line_no: int, line: str, width: int, n: int) -> list[float]:
    """The numbers of one row, or the one-line error that names what is wrong with it."""
    cells = [c.strip() for c in line.split(",")]
    where = f"line {line_no}"
    if len(cells) == 1 and width > 1:
        for sep, name in ((";", "semicolons"), ("\t", "tabs"), (" ", "spaces")):
            if sep in line:
                raise SymdynError(
                    path, where, f"the cells are separated by {name}: separate them by commas (t,tau1..tau{n})"
                )
    if len(cells) != width:
        if all(_NAME.fullmatch(c) and not NUMBER.fullmatch(c) for c in cells):
            raise SymdynError(
                path,
                where,
                f"the header has {len(cells)} column{'s' if len(cells) != 1 else ''}, the table "
                f"needs {width} (t, tau1..tau{n})",
            )
        raise SymdynError(
            path, where, f"{len(cells)} cell{'s' if len(cells) != 1 else ''}, expected {width} (t, tau1..tau{n})"
        )
    out = []
    for column, cell in enumerate(cells, start=1):
        what = "t" if column == 1 else f"tau{column - 1}"
        at = f"{where}, column {column} ({what})"
        if not cell:
            raise SymdynError(path, at, "empty cell: every row needs a number in each column")
        if not NUMBER.fullmatch(cell):
            raise SymdynError(path, at, f"{cell[:40]!r} is not a number")
        value = float(cell)
        if not np.isfinite(value):
            raise SymdynError(path, at, f"{cell!r} is not a finite number")
        out.append(value)
    return out


def interpolator(table: np.ndarray):
    """tau(t) from the rows (t, tau1..taun): linear between rows, the first row before the
    table and the last after it; one search and one blend of two rows a call, whatever the
    table's length."""
    times = np.ascontiguousarray(table[:, 0])
    rows = np.ascontiguousarray(table[:, 1:])

    def tau(t: float, q=None, qd=None) -> np.ndarray:
        if t <= times[0]:
            return rows[0].copy()
        if t >= times[-1]:
            return rows[-1].copy()
        k = int(np.searchsorted(times, t, side="right"))  # times[k - 1] <= t < times[k]
        w = (t - times[k - 1]) / (times[k] - times[k - 1])
        return rows[k - 1] + w * (rows[k] - rows[k - 1])

    return tau
