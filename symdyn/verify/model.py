"""A numeric twin of a loaded robot for the plain numeric Newton–Euler."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import sympy as sp

from ..errors import SymdynWarning
from ..model import Robot
from .numeric_ne import NumericChain, NumericLink

__all__ = ["numeric_chain", "parameter_values", "singular_mass_matrix"]


def parameter_values(robot: Robot, overrides: Mapping[str, float] | None = None) -> dict[sp.Symbol, float]:
    """Float values of every parameter: defaults, then overrides (required for symbolic ones)."""
    overrides = dict(overrides or {})
    values: dict[sp.Symbol, float] = {}
    for p in robot.parameters:
        if p.name in overrides:
            values[p.symbol] = float(overrides.pop(p.name))
        elif p.value is not None:
            values[p.symbol] = float(p.value)
        else:
            raise KeyError(f"symbolic parameter {p.name!r} needs a value")
    if overrides:
        raise KeyError(f"unknown parameters {sorted(overrides)}")
    return values


def _f(e, values) -> float:
    return float(sp.sympify(e).xreplace(values))


def numeric_chain(robot: Robot, values: Mapping[sp.Symbol, float]) -> NumericChain:
    """NumericChain of ``robot`` with all parameters given by ``values`` (symbol -> float)."""
    links = []
    urdf = robot.convention == "urdf"
    for link in robot.links:
        dh = link.dh
        extra = {}
        if urdf:
            extra = {
                "xyz": tuple(_f(c, values) for c in link.origin.xyz),
                "rpy": tuple(_f(c, values) for c in link.origin.rpy),
                "axis": tuple(_f(c, values) for c in link.axis),
            }
        links.append(
            NumericLink(
                joint=link.joint,
                alpha=0.0 if urdf else _f(dh.alpha, values),
                a=0.0 if urdf else _f(dh.a, values),
                d=0.0 if urdf else _f(dh.d, values),
                theta=0.0 if urdf else _f(dh.theta, values),
                mass=_f(link.mass, values),
                com=np.array([_f(c, values) for c in link.com]),
                inertia=np.array([[_f(link.inertia[i, j], values) for j in range(3)] for i in range(3)]),
                viscous=_f(link.friction.viscous, values),
                coulomb=_f(link.friction.coulomb, values),
                coulomb_negative=_f(link.friction.negative, values),
                armature=_f(link.armature, values),
                **({} if urdf else {"gamma": _f(dh.gamma, values), "b": _f(dh.b, values)}),
                **extra,
            )
        )
    tool = None
    if robot.tool is not None and robot.tool.origin is not None:
        o = robot.tool.origin
        tool = tuple(_f(x, values) for x in (*o.xyz, *o.rpy))
    elif robot.tool is not None:
        t = robot.tool.dh
        tool = tuple(_f(x, values) for x in (t.alpha, t.a, t.d, t.theta))
    return NumericChain(
        convention=robot.convention,
        links=tuple(links),
        gravity=np.array([_f(g, values) for g in robot.gravity]),
        tool=tool,
        parents=robot.parents if robot.is_tree else None,
        coupling=tuple((c, _f(k, values), _f(o, values)) for c, k, o in robot.coupling()) if robot.is_coupled else None,
    )


def singular_mass_matrix(robot: Robot) -> SymdynWarning | None:
    """A warning when M(q) is singular at a random configuration (massless links at the end of
    the chain, a point mass on its own joint axis, ...): forward dynamics then fails. Only for
    robots whose parameters all have values."""
    from .numeric_ne import mass_matrix

    if any(p.value is None for p in robot.parameters):
        return None
    values = {p.symbol: float(p.value) for p in robot.parameters}
    try:
        with np.errstate(all="ignore"):  # huge or tiny numbers: no numpy warnings, the answer is all that counts
            chain = numeric_chain(robot, values)
            q = np.random.default_rng(20261215).uniform(-1.0, 1.0, robot.dof)
            M = mass_matrix(chain, q)
            eig = np.linalg.eigvalsh((M + M.T) / 2) if np.all(np.isfinite(M)) else np.array([np.nan])
    except (ValueError, ArithmeticError, np.linalg.LinAlgError):  # pragma: no cover - values were checked
        return None
    if not np.all(np.isfinite(eig)):
        return None
    scale = max(float(np.abs(eig).max()), 1e-300)
    if eig.min() > 1e-10 * scale:
        return None
    k = int(np.argmin(eig))
    return SymdynWarning(
        robot.source,
        "links",
        f"the mass matrix is singular at a random configuration (eigenvalue {eig[k]:.3g} of "
        f"{scale:.3g}): forward dynamics and simulation will fail; massless links at the end of the chain, "
        "or a point mass on its own joint axis?",
    )
