"""Structure recovery: the exact right angles and unit axes that numbers stand for.

Programs write π/2 as ``-1.5707963267948966`` (the double nearest −π/2) and URDF files as
``1.57079632679``; neither is π/2, so cos(α) is a tiny number rather than 0 and every rotation
of the chain becomes dense. Before the dynamics are derived, every numeric angle (DH α and θ
offsets, URDF roll–pitch–yaw, tool angles) within a tolerance of a multiple of π/2 is taken
as that multiple, every joint-axis component within the tolerance of 0 as exact (a lone remaining one as ±1), and a
constant rotation within the tolerance of a signed permutation as that permutation. The
changes are recorded (:class:`Structure`) so that the report can state the largest one.

The default tolerance, 1e-10 rad, is far above the rounding of any double near π/2 (about
2e-16) and of the 11- and 10-decimal π/2 of URDF files (1.57079632679 is 4.9e-12 from it,
1.5707963268 5.1e-11), and far below any angle an engineer means (1e-10 rad is 0.1 µm over
1 km). It is also the agreement symdyn keeps with Pinocchio and the Robotics Toolbox, which take
every number as written: a number farther from a right angle than that (the allegro hand's
-1.5707963259, 8.9e-10 from -π/2) is used as written, with a warning, unless the description's
``tolerance`` (or ``--tolerance``) says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import sympy as sp

__all__ = ["DEFAULT_TOLERANCE", "NEAR_MISS", "Snap", "Structure", "Recovery", "near_right_angle", "resolve_tolerance"]

#: angles within this many radians of a multiple of π/2 are taken as exact
DEFAULT_TOLERANCE = 1e-10
#: an angle this close to a non-zero multiple of π/2 but outside the tolerance is probably a rounded π/2
NEAR_MISS = 1e-3

_HALF_PI = math.pi / 2


def resolve_tolerance(given: float | None, description: float | None) -> float:
    """The tolerance a run uses: the one given (``--tolerance``), else the description's, else
    DEFAULT_TOLERANCE."""
    if given is not None:
        return given
    return description if description is not None else DEFAULT_TOLERANCE


@dataclass(frozen=True)
class Snap:
    """One number taken as exact: where (field path), the given value, the exact value, |change|."""

    where: str
    given: float
    exact: sp.Expr
    change: float


@dataclass(frozen=True)
class Structure:
    """The structure recovered for a derivation: the tolerance used and every change made."""

    tolerance: float = DEFAULT_TOLERANCE
    snaps: tuple[Snap, ...] = ()

    @property
    def largest(self) -> float:
        """The largest change (rad for angles, unitless for axis components and rotations), 0 if none."""
        return max((s.change for s in self.snaps), default=0.0)

    def summary(self) -> str | None:
        """One line for the user, or None when nothing was changed."""
        if not self.snaps:
            return None
        worst = max(self.snaps, key=lambda s: s.change)
        return (
            f"structure: {len(self.snaps)} number{'s' if len(self.snaps) != 1 else ''} taken as exact right angles, "
            f"unit axes or axis-aligned rotations (largest change {worst.change:.2g} at {worst.where}; tolerance "
            f"{self.tolerance:g})"
        )

    def as_dict(self) -> dict:
        worst = max(self.snaps, key=lambda s: s.change) if self.snaps else None
        return {
            "tolerance": self.tolerance,
            "exact": len(self.snaps),
            "largest_change": float(f"{self.largest:.3g}"),
            "largest_at": worst.where if worst else None,
        }


def _value(e: sp.Expr) -> float | None:
    e = sp.sympify(e)
    if not e.is_number:
        return None
    try:
        return float(e)
    except (TypeError, ValueError):
        return None


def near_right_angle(x: float) -> tuple[int, float]:
    """(k, |x − kπ/2|) for the nearest multiple of π/2."""
    k = round(x / _HALF_PI)
    return k, abs(x - k * _HALF_PI)


@dataclass
class Recovery:
    """Collects the changes of one derivation; ``tolerance`` ≤ 0 changes nothing."""

    tolerance: float = DEFAULT_TOLERANCE
    snaps: list[Snap] = field(default_factory=list)

    def result(self) -> Structure:
        return Structure(self.tolerance, tuple(self.snaps))

    def angle(self, e: sp.Expr, where: str) -> sp.Expr:
        """e, or the multiple of π/2 it is within the tolerance of."""
        x = _value(e)
        if x is None or self.tolerance <= 0:
            return e
        k, change = near_right_angle(x)
        if change > self.tolerance:
            return e
        exact = k * sp.pi / 2
        diff = sp.sympify(e) - exact
        if diff == 0:
            return exact
        change = abs(sp.N(diff, 30))  # the exact change, not its rounding
        if change < 1e-25 and sp.simplify(diff) == 0:  # (simplify only where the value is zero)
            return exact
        self.snaps.append(Snap(where, x, exact, float(change)))
        return exact

    def axis(self, components, where: str) -> tuple[sp.Expr, ...]:
        """A unit axis with components within the tolerance of 0 made exact, and a lone
        remaining component made ±1 (a coordinate axis).

        A component near ±1 is not snapped on its own: with ``[0, 1e-5, 0.99999999995]`` the
        1e-5 is real (far above the tolerance), and making z exactly 1 while keeping it would
        read the axis as Z and drop the tilt.
        """
        comps = [sp.sympify(c) for c in components]
        values = [_value(c) for c in comps]
        if self.tolerance <= 0 or any(v is None for v in values):
            return tuple(comps)
        out = list(comps)
        snaps = []
        for k, (c, v) in enumerate(zip(comps, values)):
            if abs(v) <= self.tolerance and c != 0:
                snaps.append(Snap(f"{where}[{k}]", v, sp.Integer(0), abs(v)))
                out[k] = sp.Integer(0)
        nonzero = [k for k, c in enumerate(out) if c != 0]
        if len(nonzero) == 1:  # a coordinate axis: exactly ±1
            k = nonzero[0]
            target = sp.Integer(1 if values[k] > 0 else -1)
            if comps[k] != target:
                snaps.append(Snap(f"{where}[{k}]", values[k], target, abs(values[k] - int(target))))
            out[k] = target
        self.snaps.extend(snaps)
        return tuple(out)

    def rotation(self, R: sp.MatrixBase, where: str) -> sp.Matrix:
        """R (3×3, numeric), or the signed permutation it is within the tolerance of."""
        R = sp.Matrix(R)
        if self.tolerance <= 0 or not all(e.is_number for e in R):
            return R
        try:
            values = [[float(R[i, j]) for j in range(3)] for i in range(3)]
        except (TypeError, ValueError):
            return R
        exact = sp.zeros(3, 3)
        change = 0.0
        for i in range(3):
            for j in range(3):
                v = values[i][j]
                t = min((0, 1, -1), key=lambda c: abs(v - c))
                change = max(change, abs(v - t))
                exact[i, j] = t
        if change > self.tolerance or abs(exact.det()) != 1 or exact * exact.T != sp.eye(3):
            return R
        if R != exact:
            self.snaps.append(Snap(where, float("nan"), exact, change))
        return exact
