"""A numeric twin of a loaded robot for the plain numeric Newton–Euler."""

from __future__ import annotations

from typing import Mapping

import numpy as np
import sympy as sp

from ..model import Robot
from .numeric_ne import NumericChain, NumericLink

__all__ = ["numeric_chain", "parameter_values"]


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
            extra = {"xyz": tuple(_f(c, values) for c in link.origin.xyz), "rpy": tuple(_f(c, values) for c in link.origin.rpy),
                     "axis": tuple(_f(c, values) for c in link.axis)}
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
    )
