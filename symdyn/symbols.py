"""The symbols every symdyn output uses.

Joint variables are ``q1..qn``, rates ``qd1..qdn`` and accelerations
``qdd1..qddn`` (the same names in every output: sympy, C, numpy, LaTeX).
Parameters of a description are real symbols named as declared.
All symbols are created ``real=True`` so that ``symdyn.symbols.parameter("m1")``
is the very symbol a loaded robot uses.
"""

from __future__ import annotations

import re
from functools import lru_cache
from itertools import combinations

import sympy as sp

__all__ = [
    "q",
    "qd",
    "qdd",
    "joint_symbols",
    "parameter",
    "JOINT_NAME_RE",
    "is_joint_name",
    "Local",
    "local",
    "TIP_FORCE",
    "TIP_MOMENT",
    "velocity_pairs",
    "q_symbols",
    "BASE_GRAVITY",
    "DT",
]

#: names that look like joint variables (reserved for every n, not just the robot's dof)
JOINT_NAME_RE = re.compile(r"^(q|qd|qdd)[0-9]+$")


def is_joint_name(name: str) -> bool:
    return bool(JOINT_NAME_RE.fullmatch(name))


class Local(sp.Symbol):
    """A name the generated code makes for itself (``t0``, ``x3``, ``s1``, ``c12``, ``d0``, ...).

    sympy compares the class of symbols, so a Local is never the symbol of a description
    parameter with the same name: a parameter called ``c1`` or ``t0`` stays itself (printed
    ``p->c1`` in C, ``p_c1`` in numpy) however the code names its cosines and temporaries.
    """


@lru_cache(maxsize=None)
def local(name: str) -> Local:
    """The generated code's own real symbol ``name`` (see :class:`Local`); one object per name
    (sympy's own cache holds a thousand symbols, and each new one deduces its assumptions)."""
    return Local(name, real=True)


@lru_cache(maxsize=None)
def parameter(name: str) -> sp.Symbol:
    """The real symbol of a description parameter."""
    return sp.Symbol(name, real=True)


def q(i: int) -> sp.Symbol:
    """Joint variable of joint i (1-based): theta_i (revolute) or d_i (prismatic)."""
    return parameter(f"q{i}")


def qd(i: int) -> sp.Symbol:
    """Joint rate of joint i (1-based)."""
    return parameter(f"qd{i}")


def qdd(i: int) -> sp.Symbol:
    """Joint acceleration of joint i (1-based)."""
    return parameter(f"qdd{i}")


def joint_symbols(n: int) -> tuple[tuple[sp.Symbol, ...], tuple[sp.Symbol, ...], tuple[sp.Symbol, ...]]:
    """``(q, qd, qdd)`` tuples for an n-joint robot."""
    return (
        tuple(q(i) for i in range(1, n + 1)),
        tuple(qd(i) for i in range(1, n + 1)),
        tuple(qdd(i) for i in range(1, n + 1)),
    )


def q_symbols(n: int) -> tuple[sp.Symbol, ...]:
    """``(q1, ..., qn)``."""
    return tuple(q(i) for i in range(1, n + 1))


#: gravity in the floating base's frame, ^0g = Rᵀ g (temporaries of the derivation, a function of the quaternion)
BASE_GRAVITY = tuple(sp.Symbol(f"_gb{k}", real=True) for k in (1, 2, 3))

#: the time step of a floating base's integrate(q, qd, dt): read from the input array dt[0]
DT = sp.Symbol("dt", real=True)

#: placeholders for the tip wrench (force then moment, tool frame) in tau_wrench
TIP_FORCE = tuple(sp.Symbol(f"_f{k}", real=True) for k in (1, 2, 3))
TIP_MOMENT = tuple(sp.Symbol(f"_n{k}", real=True) for k in (1, 2, 3))


def velocity_pairs(n: int) -> list[tuple[int, int]]:
    """Index pairs of [Θ̇Θ̇] (6.64): (0,1), (0,2), ..., (0,n−1), (1,2), ... (0-based)."""
    return list(combinations(range(n), 2))
