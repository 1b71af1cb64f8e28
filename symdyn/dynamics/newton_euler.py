"""Symbolic iterative Newton–Euler dynamics (Craig 6.45–6.53, prismatic 6.33/6.35).

One loop out (velocities and accelerations, then the inertial force and
moment of each link), one loop in (forces and moments of interaction, joint
torques). Every intermediate component goes through a :class:`Temporaries`
pool, so the result is a straight-line program rather than one huge
expression. Gravity enters as the base acceleration ^0v̇_0 = −g.

Calling the recursion with unit inputs ("probing") splits the torque:
qd = 0, qdd = e_j, no gravity gives column j of M, and so on
(:mod:`symdyn.decompose.joint_space`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import sympy as sp

from ..kinematics.frames import Chain
from ..kinematics.transforms import position, rotation
from .temporaries import Temporaries

__all__ = ["newton_euler", "outward", "LinkMotion", "Z"]

Z = sp.Matrix([0, 0, 1])


def _cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


@dataclass(frozen=True)
class LinkMotion:
    """Outward-iteration results of link i, in frame {i'} (3×1 each)."""

    w: sp.Matrix  # ω_i
    wd: sp.Matrix  # ω̇_i
    vd: sp.Matrix  # v̇_i (origin)
    vcd: sp.Matrix  # v̇_Ci (centre of mass)
    F: sp.Matrix  # inertial force (6.49)
    N: sp.Matrix  # inertial moment (6.50)


def outward(chain: Chain, qd: Sequence[sp.Expr], qdd: Sequence[sp.Expr], pool: Temporaries, *, gravity: bool = True) -> list[LinkMotion]:
    """Outward iterations i : 0 → n−1 (6.45–6.50 with 6.33/6.35 for prismatic joints)."""
    zero = sp.zeros(3, 1)
    w, wd = zero, zero  # ^0ω_0 = ^0ω̇_0 = 0
    vd = -sp.Matrix(chain.gravity) if gravity else zero  # ^0v̇_0 = −g
    out = []
    for i, frame in enumerate(chain.frames):
        R, p = frame.rotation()  # ^{i}_{i+1}R and ^{i}P_{i+1}
        Rt = R.T
        # (6.47): ^{i+1}v̇_{i+1} = R^T (ω̇_i × P + ω_i × (ω_i × P) + v̇_i)
        vd_next = Rt * (_cross(wd, p) + _cross(w, _cross(w, p)) + vd)
        Rt_w = pool.vector(Rt * w)
        if frame.revolute:
            # (6.45): ω_{i+1} = R^T ω_i + θ̇ Z ;  (6.46): ω̇_{i+1} = R^T ω̇_i + R^T ω_i × θ̇ Z + θ̈ Z
            w_next = Rt_w + qd[i] * Z
            wd_next = Rt * wd + _cross(Rt_w, qd[i] * Z) + qdd[i] * Z
        else:
            # (6.33): ω_{i+1} = R^T ω_i ;  ω̇_{i+1} = R^T ω̇_i
            w_next = Rt_w
            wd_next = Rt * wd
            # (6.35): + 2 ω_{i+1} × ḋ Z + d̈ Z
            vd_next = vd_next + 2 * _cross(w_next, qd[i] * Z) + qdd[i] * Z
        w, wd, vd = pool.vector(w_next), pool.vector(wd_next), pool.vector(vd_next)
        pc, Ic, m = sp.Matrix(frame.com), sp.Matrix(frame.inertia), frame.mass
        # (6.48): v̇_C = ω̇ × P_C + ω × (ω × P_C) + v̇
        vcd = pool.vector(_cross(wd, pc) + _cross(w, _cross(w, pc)) + vd)
        # (6.49) F = m v̇_C ;  (6.50) N = I ω̇ + ω × I ω
        F = pool.vector(m * vcd)
        Iw = pool.vector(Ic * w)
        N = pool.vector(Ic * wd + _cross(w, Iw))
        out.append(LinkMotion(w, wd, vd, vcd, F, N))
    return out


def newton_euler(
    chain: Chain,
    qd: Sequence[sp.Expr],
    qdd: Sequence[sp.Expr],
    pool: Temporaries,
    *,
    gravity: bool = True,
    tip_force: Sequence[sp.Expr] | None = None,
    tip_moment: Sequence[sp.Expr] | None = None,
) -> list[sp.Expr]:
    """Joint torques (forces for prismatic joints) without friction.

    Args:
        chain: the robot in joint-frame form.
        qd, qdd: joint rates and accelerations (symbols, numbers for probing).
        pool: temporaries shared by every call of one derivation.
        gravity: include ^0v̇_0 = −g.
        tip_force, tip_moment: f_{n+1}, n_{n+1}, the force and moment the
            end-effector exerts on the environment, in the tool frame.

    Returns:
        n expressions over q, the given rates and the pool's temporaries.
    """
    n = chain.dof
    zero = sp.zeros(3, 1)
    links = outward(chain, qd, qdd, pool, gravity=gravity)
    # ---- inward iterations: i : n → 1 --------------------------------------------------
    f = sp.Matrix(tip_force) if tip_force is not None else zero
    nn = sp.Matrix(tip_moment) if tip_moment is not None else zero
    nexts = [chain.frames[i + 1].rotation() for i in range(n - 1)] + [(rotation(chain.tool), position(chain.tool))]
    tau: list[sp.Expr] = [sp.S.Zero] * n
    for i in reversed(range(n)):
        R, p = nexts[i]  # ^{i}_{i+1}R, ^{i}P_{i+1}
        pc = sp.Matrix(chain.frames[i].com)
        F, N = links[i].F, links[i].N
        Rf = pool.vector(R * f)
        # (6.52): n_i = N_i + R n_{i+1} + P_C × F_i + P_{i+1} × R f_{i+1}
        nn = pool.vector(N + R * nn + _cross(pc, F) + _cross(p, Rf))
        # (6.51): f_i = R f_{i+1} + F_i
        f = pool.vector(Rf + F)
        # (6.53) τ_i = n_i · Z (revolute), (6.44) f_i · Z (prismatic)
        tau[i] = nn[2] if chain.frames[i].revolute else f[2]
    return tau
