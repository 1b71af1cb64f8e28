"""Operational frames: placement, Jacobian and drift of frames fixed to links (feet, fingertips,
tools, sensors), in Pinocchio's LOCAL_WORLD_ALIGNED convention.

For a frame f fixed to link i at the constant pose ^{i'}T_f in the joint frame {i'}
(:class:`~symdyn.kinematics.frames.OperationalFrame`):

    ^0T_f = ^0T_{i'} ^{i'}T_f                                        (placement, 4×4)
    J_f = [v; ω] columns, one per joint j that supports link i (the others are 0):
        revolute j:   [ẑ_j × (p_f − o_j);  ẑ_j],   prismatic j:   [ẑ_j;  0]       (5.64–5.66)
    with ẑ_j, o_j the axis and origin of joint frame {j'} and p_f the frame's origin, all in {0}
    (the base's axes, at the frame's origin: LOCAL_WORLD_ALIGNED), and

    J̇_f q̇ = [⁰R_{i'} (v̇_i + ω̇_i × r + ω_i × (ω_i × r));  ⁰R_{i'} ω̇_i]   (6.47–6.48 at q̈ = 0)

the classical acceleration of the frame's origin and the angular acceleration at q̈ = 0, from
the outward Newton–Euler iterations without gravity (ω_i, ω̇_i, v̇_i in {i'}; r = ^{i'}P_f).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import sympy as sp

from .. import symbols as S
from .frames import Chain
from .transforms import position, rotation

__all__ = ["FrameTerms", "frame_terms", "frame_identifiers"]


@dataclass(frozen=True)
class FrameTerms:
    """One frame's kinematics over a pool's temporaries: placement (4×4 in {0}), jacobian
    (6×n, rows [v; ω] in the base's axes) and drift (6×1, J̇q̇ in the same axes)."""

    name: str
    ident: str
    link: int
    placement: sp.ImmutableMatrix
    jacobian: sp.ImmutableMatrix
    drift: sp.ImmutableMatrix


def frame_identifiers(names) -> tuple[str, ...]:
    """Identifier-safe, distinct forms of frame names for function names (``link_3.0_tip`` →
    ``link_3_0_tip``): other characters become ``_``, runs of ``_`` one (C++ reserves ``__``),
    and a clash gains ``_2``, ``_3``, ..."""
    out: list[str] = []
    for name in names:
        base = re.sub(r"_+", "_", re.sub(r"[^A-Za-z0-9_]", "_", name)).strip("_") or "frame"
        ident, k = base, 2
        while ident in out:
            ident, k = f"{base}_{k}", k + 1
        out.append(ident)
    return tuple(out)


def _cross(a, b) -> sp.Matrix:
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def frame_terms(chain: Chain, pool) -> tuple[FrameTerms, ...]:
    """The placement, Jacobian and drift of every operational frame of ``chain`` (module
    docstring), each intermediate a temporary of ``pool``."""
    from ..dynamics.newton_euler import outward

    n = chain.dof
    if not chain.operational:
        return ()
    qd = S.joint_symbols(n)[1]
    joints = chain.joint_transforms(pool)  # ^0T_{j'}
    motion = outward(chain, list(qd), [sp.S.Zero] * n, pool, gravity=False)  # ω, ω̇, v̇ at q̈ = 0
    out = []
    for ident, fr in zip(frame_identifiers(o.name for o in chain.operational), chain.operational):
        T0 = joints[fr.link]
        T = (T0 * sp.Matrix(fr.placement)).applyfunc(pool)
        p = position(T)
        J = sp.zeros(6, n)
        for j in chain.topology.support(fr.link):
            z, o = joints[j][:3, 2], position(joints[j])
            if chain.frames[j].revolute:
                J[:3, j] = pool.vector(_cross(z, p - o))
                J[3:, j] = z
            else:
                J[:3, j] = z
        lk = motion[fr.link]
        r = position(sp.Matrix(fr.placement))
        a_local = pool.vector(lk.vd + _cross(lk.wd, r) + _cross(lk.w, pool.vector(_cross(lk.w, r))))
        R0 = rotation(T0)
        drift = pool.vector(R0 * a_local).col_join(pool.vector(R0 * lk.wd))
        out.append(FrameTerms(fr.name, ident, fr.link, sp.ImmutableMatrix(T), sp.ImmutableMatrix(J), sp.ImmutableMatrix(drift)))
    return tuple(out)
