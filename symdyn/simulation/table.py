"""Torque tables for ``symdyn simulate --tau-file``: rows t, tau1..taun, read strictly.

Every cell must be a finite decimal number and every row must have n + 1 of them; times must
increase from row to row. Anything else is a one-line error naming the line and the column:
a cell that does not parse is never dropped or read as a gap to interpolate over.
"""

from __future__ import annotations

import numpy as np

from ..errors import SymdynError
from ..inputs import NUMBER, read_limited

__all__ = ["read_torque_table", "MAX_TABLE_BYTES"]

#: a torque table larger than this is refused
MAX_TABLE_BYTES = 50_000_000


def read_torque_table(path: str, n: int) -> np.ndarray:
    """The rows (t, tau1..taun) of the CSV file ``path`` as an array (rows, n + 1).

    Blank lines and lines starting with ``#`` are skipped; the first row may be a header of
    names (no cell of it a number, n + 1 of them)."""
    raw = read_limited(path, MAX_TABLE_BYTES, "torque table")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise SymdynError(path, "", "not valid UTF-8 text") from None
    width = n + 1
    rows: list[list[float]] = []
    lines: list[int] = []
    header_allowed = True
    for number, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped or stripped.startswith("#"):
            continue
        cells = [c.strip() for c in stripped.split(",")]
        if header_allowed:
            header_allowed = False
            if not any(NUMBER.fullmatch(c) for c in cells):  # names: t, tau1, ...
                if len(cells) != width:
                    raise SymdynError(path, f"line {number}", f"the header has {len(cells)} columns, the table needs {width} "
                                                              f"(t, tau1..tau{n})")
                continue
        if len(cells) != width:
            raise SymdynError(path, f"line {number}", f"{len(cells)} cells, expected {width} (t, tau1..tau{n})"
                              + (f": column {len(cells)} is the last" if len(cells) < width else ""))
        values = []
        for column, cell in enumerate(cells, start=1):
            what = "t" if column == 1 else f"tau{column - 1}"
            if not cell:
                raise SymdynError(path, f"line {number}, column {column} ({what})", "empty cell: every row needs a number in each column")
            if not NUMBER.fullmatch(cell):
                raise SymdynError(path, f"line {number}, column {column} ({what})", f"{cell[:40]!r} is not a number")
            value = float(cell)
            if not np.isfinite(value):
                raise SymdynError(path, f"line {number}, column {column} ({what})", f"{cell!r} is not a finite number")
            values.append(value)
        if rows and not values[0] > rows[-1][0]:
            raise SymdynError(path, f"line {number}, column 1 (t)", f"time {values[0]:g} s does not increase "
                                                                     f"(line {lines[-1]} has {rows[-1][0]:g} s)")
        rows.append(values)
        lines.append(number)
    if not rows:
        raise SymdynError(path, "", f"no rows: the table needs rows t,tau1..tau{n}")
    return np.array(rows, dtype=float)
