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


def cross(a, b) -> sp.Matrix:
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def frame_terms(chain: Chain, pool) -> tuple[FrameTerms, ...]:
    """The placement, Jacobian and drift of every operational frame of ``chain`` (module
    docstring), each intermediate a temporary of ``pool``."""
    from ..dynamics.newton_euler import outward

    n = chain.dof
    if not chain.operational:
        return ()
    if chain.floating is not None:
        return _floating_frame_terms(chain, pool)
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
                J[:3, j] = pool.vector(cross(z, p - o))
                J[3:, j] = z
            else:
                J[:3, j] = z
        lk = motion[fr.link]
        r = position(sp.Matrix(fr.placement))
        a_local = pool.vector(lk.vd + cross(lk.wd, r) + cross(lk.w, pool.vector(cross(lk.w, r))))
        R0 = rotation(T0)
        drift = pool.vector(R0 * a_local).col_join(pool.vector(R0 * lk.wd))
        out.append(
            FrameTerms(fr.name, ident, fr.link, sp.ImmutableMatrix(T), sp.ImmutableMatrix(J), sp.ImmutableMatrix(drift))
        )
    return tuple(out)


def _floating_frame_terms(chain: Chain, pool) -> tuple[FrameTerms, ...]:
    """The frames of a floating-base chain (:mod:`symdyn.dynamics.floating`), in the world: with
    the base at (R, p) (the quaternion's rotation and the position of q), ^0P_f = r the frame's
    origin in {0} and J⁰ its Jacobian in {0} (the fixed-base columns above),

        ^WT_f = [R p; 0 1] ^0T_f
        J_f = [[R, −R [r]×, R J⁰_v], [0, R, R J⁰_ω]]     (6 × NV: v_b, ω_b in {0}, then the joints)
        J̇_f v = [^WR_{i'} (v̇_i + ω̇_i × r_i + ω_i × (ω_i × r_i)); ^WR_{i'} ω̇_i]

    the outward iterations rooted at the base's motion at a = 0, ^0ω_0 = ω_b, ^0ω̇_0 = 0 and
    ^0v̇_0 = ω_b × v_b (the classical acceleration of its origin), no gravity; r_i = ^{i'}P_f.
    A frame fixed to the base body (link −1) has only the base's columns."""
    from ..dynamics.floating import quaternion_rotation, skew
    from ..dynamics.newton_euler import outward

    n, nv = chain.dof, chain.nv
    q = S.q_symbols(chain.nq)
    qd = S.joint_symbols(nv)[1]
    R = quaternion_rotation(*q[3:7]).applyfunc(pool)
    p_b = sp.Matrix(q[0:3])
    joints = chain.joint_transforms(pool)  # ^0T_{j'}
    w0 = sp.Matrix(qd[3:6])
    root = (w0, sp.zeros(3, 1), pool.vector(cross(w0, sp.Matrix(qd[0:3]))))
    motion = outward(chain, list(qd[6:]), [sp.S.Zero] * n, pool, gravity=False, root=root)
    out = []
    for ident, fr in zip(frame_identifiers(o.name for o in chain.operational), chain.operational):
        T0 = joints[fr.link] if fr.link >= 0 else sp.eye(4)
        T0f = (T0 * sp.Matrix(fr.placement)).applyfunc(pool)
        r = position(T0f)
        Rf = (R * rotation(T0f)).applyfunc(pool)
        T = sp.Matrix(
            4, 4, lambda i, j: (Rf[i, j] if j < 3 else pool((R * r + p_b)[i])) if i < 3 else (1 if j == 3 else 0)
        )
        J = sp.zeros(6, nv)
        J[:3, 0:3] = R
        J[:3, 3:6] = (-R * skew(r)).applyfunc(pool)
        J[3:, 3:6] = R
        if fr.link >= 0:
            for j in chain.topology.support(fr.link):
                z, o = joints[j][:3, 2], position(joints[j])
                Rz = pool.vector(R * z)
                if chain.frames[j].revolute:
                    J[:3, 6 + j] = pool.vector(cross(Rz, pool.vector(R * (r - o))))
                    J[3:, 6 + j] = Rz
                else:
                    J[:3, 6 + j] = Rz
            lk = motion[fr.link]
            w, wd, vd = lk.w, lk.wd, lk.vd
            RW = (R * rotation(T0)).applyfunc(pool)
            rl = position(sp.Matrix(fr.placement))
        else:
            w, wd, vd = root
            RW, rl = R, r
        a_local = pool.vector(vd + cross(wd, rl) + cross(w, pool.vector(cross(w, rl))))
        drift = pool.vector(RW * a_local).col_join(pool.vector(RW * wd))
        out.append(
            FrameTerms(fr.name, ident, fr.link, sp.ImmutableMatrix(T), sp.ImmutableMatrix(J), sp.ImmutableMatrix(drift))
        )
    return tuple(out)
