"""The customized Newton–Euler recursion (Khalil and Kleinfinger 1987) about the link origins.

The same iterations as Craig's (6.45–6.53), but each link's force and moment are taken
about the origin of its joint frame {i'}, with the parameters of
:mod:`symdyn.dynamics.inertials` (mass m, first moment ms = m P_C, inertia J about the
origin), so that the base parameters, many of them zero, can be used and the centre of
mass never appears. With U_i = [ω̇_i]× + [ω_i]×[ω_i]× (so that ω̇ × P + ω × (ω × P) = U P):

    outward, i : 0 → n−1 (with ^0v̇_0 = −g)
        ω_{i+1} = Rᵀ ω_i + θ̇ Ẑ,   ω̇_{i+1} = Rᵀ ω̇_i + Rᵀ ω_i × θ̇ Ẑ + θ̈ Ẑ        (6.45, 6.46)
        v̇_{i+1} = Rᵀ (v̇_i + U_i P)          [+ 2 ω_{i+1} × ḋ Ẑ + d̈ Ẑ prismatic]    (6.47, 6.35)
        F_{i+1} = m v̇_{i+1} + U_{i+1} ms                                          (6.49 about the origin)
        N_{i+1} = J ω̇ + ω × (J ω) + ms × v̇                                        (6.50 about the origin)
    inward, i : n → 1
        f_i = R f_{i+1} + F_i,   n_i = N_i + R n_{i+1} + P × R f_{i+1}            (6.51, 6.52)
        τ_i = n_i · Ẑ (revolute), f_i · Ẑ (prismatic)                             (6.53)

(R = ^{i}_{i+1}R and P = ^{i}P_{i+1} as in 6.45–6.53.) The moment J ω̇ + ω × (J ω) is
written with the six products p_kl = ω_k ω_l that U needs anyway: for J = [[a, b, c],
[b, d, e], [c, e, f]],

    N_x = a ω̇_1 + b (ω̇_2 − p_13) + c (ω̇_3 + p_12) + e (p_22 − p_33) + (f − d) p_23
    N_y = d ω̇_2 + b (ω̇_1 + p_23) + e (ω̇_3 − p_12) + c (p_33 − p_11) + (a − f) p_13
    N_z = f ω̇_3 + c (ω̇_1 − p_23) + e (ω̇_2 + p_13) + b (p_11 − p_22) + (d − a) p_12

whose brackets are entries of U or differences of its diagonal: at most 15 products instead
of the 24 of J ω̇, J ω and the cross product, and a zero parameter removes its products.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import sympy as sp

from ..kinematics.frames import Chain
from .inertials import Inertials
from .newton_euler import Z, cross, inward
from .temporaries import Temporaries

__all__ = ["customized_newton_euler", "outward", "link_wrench", "Motion", "u_matrix", "moment"]


def u_matrix(w: sp.Matrix, wd: sp.Matrix, pool: Temporaries) -> tuple[sp.Matrix, sp.Matrix]:
    """(U, p): U = [ω̇]× + [ω]×[ω]× (3×3) and the products p = ω ωᵀ (3×3, symmetric), through the pool."""
    p = sp.zeros(3, 3)
    for k in range(3):
        for l in range(k, 3):
            p[k, l] = p[l, k] = pool(w[k] * w[l])
    U = sp.Matrix(
        [
            [-(p[1, 1] + p[2, 2]), p[0, 1] - wd[2], p[0, 2] + wd[1]],
            [p[0, 1] + wd[2], -(p[0, 0] + p[2, 2]), p[1, 2] - wd[0]],
            [p[0, 2] - wd[1], p[1, 2] + wd[0], -(p[0, 0] + p[1, 1])],
        ]
    ).applyfunc(pool)
    return U, p


def moment(J: sp.MatrixBase, wd: sp.Matrix, U: sp.Matrix, p: sp.Matrix) -> sp.Matrix:
    """J ω̇ + ω × (J ω) from the entries of U and the products p (module docstring)."""
    a, b, c, d, e, f = J[0, 0], J[0, 1], J[0, 2], J[1, 1], J[1, 2], J[2, 2]
    d22_33, d33_11, d11_22 = U[1, 1] - U[2, 2], U[2, 2] - U[0, 0], U[0, 0] - U[1, 1]  # p22−p33, p33−p11, p11−p22
    return sp.Matrix(
        [
            a * wd[0] + b * -U[2, 0] + c * U[1, 0] + e * d22_33 + (f - d) * p[1, 2],
            d * wd[1] + b * U[2, 1] + e * -U[0, 1] + c * d33_11 + (a - f) * p[0, 2],
            f * wd[2] + c * -U[1, 2] + e * U[0, 2] + b * d11_22 + (d - a) * p[0, 1],
        ]
    )


@dataclass(frozen=True)
class Motion:
    """Outward-iteration results of link i in {i'}: ω, ω̇, v̇ (origin) (3×1), U and p = ω ωᵀ (3×3)."""

    w: sp.Matrix
    wd: sp.Matrix
    vd: sp.Matrix
    U: sp.Matrix
    p: sp.Matrix


def outward(
    chain: Chain,
    qd: Sequence[sp.Expr],
    qdd: Sequence[sp.Expr],
    pool: Temporaries,
    *,
    gravity: bool = True,
    root: Motion | None = None,
) -> list[Motion]:
    """Outward iterations i : 0 → n−1, each link from its parent (6.45–6.47 with U, 6.33/6.35 for
    prismatic joints). root: the motion of the base {0} (a floating base, :mod:`.floating`; gravity
    then already in its v̇); None: a fixed base, ^0ω_0 = ^0ω̇_0 = 0 and ^0v̇_0 = −g."""
    zero = sp.zeros(3, 1)
    if root is not None:
        base = (root.w, root.wd, root.vd, root.U)
    else:
        base = (
            zero,
            zero,
            -sp.Matrix(chain.gravity) if gravity else zero,
            sp.zeros(3, 3),
        )  # ^0ω_0 = ^0ω̇_0 = 0, ^0v̇_0 = −g
    out: list[Motion] = []
    for i, frame in enumerate(chain.frames):
        p_i = chain.parent(i)
        w, wd, vd, U = base if p_i < 0 else (out[p_i].w, out[p_i].wd, out[p_i].vd, out[p_i].U)
        R, P = frame.pose()
        Rt = R.T
        vd_next = Rt * (vd + U * P)  # (6.47) with U_i P = ω̇ × P + ω × (ω × P)
        Rt_w = pool.vector(Rt * w)
        if frame.revolute:  # (6.45), (6.46)
            w_next = Rt_w + qd[i] * Z
            wd_next = Rt * wd + cross(Rt_w, qd[i] * Z) + qdd[i] * Z
        else:  # (6.33), (6.35)
            w_next = Rt_w
            wd_next = Rt * wd
            vd_next = vd_next + 2 * cross(w_next, qd[i] * Z) + qdd[i] * Z
        w, wd, vd = pool.vector(w_next), pool.vector(wd_next), pool.vector(vd_next)
        U, p = u_matrix(w, wd, pool)
        out.append(Motion(w, wd, vd, U, p))
    return out


def link_wrench(
    motion: Motion, m, ms: sp.MatrixBase, J: sp.MatrixBase, pool: Temporaries
) -> tuple[sp.Matrix, sp.Matrix]:
    """(F, N) of one link about its origin: F = m v̇ + U ms (6.49), N = J ω̇ + ω × (J ω) + ms × v̇ (6.50)."""
    ms = sp.Matrix(ms)
    F = pool.vector(m * motion.vd + motion.U * ms)
    N = pool.vector(moment(J, motion.wd, motion.U, motion.p) + cross(ms, motion.vd))
    return F, N


def customized_newton_euler(
    chain: Chain,
    params: Sequence[Inertials],
    qd: Sequence[sp.Expr],
    qdd: Sequence[sp.Expr],
    pool: Temporaries,
    *,
    gravity: bool = True,
    tip_force: Sequence[sp.Expr] | None = None,
    tip_moment: Sequence[sp.Expr] | None = None,
) -> list[sp.Expr]:
    """Joint torques (forces for prismatic joints) without friction and armature.

    Args:
        chain: the robot in joint-frame form.
        params: per link (m, ms, J) about its joint-frame origin (:mod:`.inertials`).
        qd, qdd: joint rates and accelerations (symbols, or numbers for probing).
        pool: temporaries shared by every call of one derivation.
        gravity: include ^0v̇_0 = −g.
        tip_force, tip_moment: f_{n+1}, n_{n+1} in the tool frame.
    """
    motions = outward(chain, qd, qdd, pool, gravity=gravity)
    forces = [link_wrench(mo, p.m, p.first_moment, p.origin_inertia, pool) for mo, p in zip(motions, params)]
    return inward(chain, forces, pool, tip_force, tip_moment)  # (6.51)-(6.53) about the origins, over the children
