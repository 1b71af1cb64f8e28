"""Symbolic iterative Newton–Euler dynamics (Craig 6.45–6.53, prismatic 6.33/6.35).

One loop out over the parents (velocities and accelerations, then the inertial
force and moment of each link), one loop in over the children (forces and moments of
interaction, joint torques); a chain is the tree whose parent of link i is link i − 1. Every
intermediate component goes through a :class:`Temporaries` pool, so the result is a straight-line
program rather than one huge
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

__all__ = ["newton_euler", "outward", "inward", "LinkMotion", "Z", "cross"]

Z = sp.Matrix([0, 0, 1])


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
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


def outward(
    chain: Chain, qd: Sequence[sp.Expr], qdd: Sequence[sp.Expr], pool: Temporaries, *, gravity: bool = True, root=None
) -> list[LinkMotion]:
    """Outward iterations i : 0 → n−1, each link from its parent p(i) (6.45–6.50 with 6.33/6.35
    for prismatic joints). root: (^0ω_0, ^0ω̇_0, ^0v̇_0) of a floating base (gravity already in
    v̇_0); None: a fixed base, 0, 0 and −g."""
    zero = sp.zeros(3, 1)
    base = (
        tuple(root) if root is not None else (zero, zero, -sp.Matrix(chain.gravity) if gravity else zero)
    )  # ^0ω_0 = ^0ω̇_0 = 0, ^0v̇_0 = −g
    out: list[LinkMotion] = []
    for i, frame in enumerate(chain.frames):
        p_i = chain.parent(i)
        w, wd, vd = base if p_i < 0 else (out[p_i].w, out[p_i].wd, out[p_i].vd)
        R, p = frame.pose()  # ^{p}_{i}R and ^{p}P_{i}
        Rt = R.T
        # (6.47): ^{i+1}v̇_{i+1} = R^T (ω̇_i × P + ω_i × (ω_i × P) + v̇_i)
        vd_next = Rt * (cross(wd, p) + cross(w, cross(w, p)) + vd)
        Rt_w = pool.vector(Rt * w)
        if frame.revolute:
            # (6.45): ω_{i+1} = R^T ω_i + θ̇ Z ;  (6.46): ω̇_{i+1} = R^T ω̇_i + R^T ω_i × θ̇ Z + θ̈ Z
            w_next = Rt_w + qd[i] * Z
            wd_next = Rt * wd + cross(Rt_w, qd[i] * Z) + qdd[i] * Z
        else:
            # (6.33): ω_{i+1} = R^T ω_i ;  ω̇_{i+1} = R^T ω̇_i
            w_next = Rt_w
            wd_next = Rt * wd
            # (6.35): + 2 ω_{i+1} × ḋ Z + d̈ Z
            vd_next = vd_next + 2 * cross(w_next, qd[i] * Z) + qdd[i] * Z
        w = pool.vector(w_next, label=("w", i))  # labels: the names of the equations (symdyn.latex.recursive)
        wd, vd = pool.vector(wd_next, label=("wd", i)), pool.vector(vd_next, label=("vd", i))
        pc, Ic, m = sp.Matrix(frame.com), sp.Matrix(frame.inertia), frame.mass
        # (6.48): v̇_C = ω̇ × P_C + ω × (ω × P_C) + v̇
        vcd = pool.vector(cross(wd, pc) + cross(w, cross(w, pc)) + vd, label=("vcd", i))
        # (6.49) F = m v̇_C ;  (6.50) N = I ω̇ + ω × I ω
        F = pool.vector(m * vcd, label=("F", i))
        Iw = pool.vector(Ic * w)
        N = pool.vector(Ic * wd + cross(w, Iw), label=("N", i))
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
            end-effector exerts on the environment, in the tool frame (on the last link).

    Returns:
        n expressions over q, the given rates and the pool's temporaries.
    """
    links = outward(chain, qd, qdd, pool, gravity=gravity)
    own = [
        (lk.F, lk.N + cross(sp.Matrix(f.com), lk.F)) for lk, f in zip(links, chain.frames)
    ]  # about the origin of {i'}
    return inward(chain, own, pool, tip_force, tip_moment)


def inward(chain: Chain, own, pool: Temporaries, tip_force=None, tip_moment=None, root=None) -> list[sp.Expr]:
    """The inward iterations i : n → 1 over the children (6.51–6.53): ``own[i]`` is link i's
    (F_i, N_i + P_Ci × F_i) about the origin of {i'}; each child's f, n join its parent's by the
    change of frame, the tip wrench (in the tool frame) the last link's.

    root: a floating base body's own (F_0, N_0) about the origin of {0}: the base then takes the
    links on it as a link takes its children, and its wrench (f_0 then n_0, in {0}) comes first
    in the result (6 + n entries)."""
    n = chain.dof
    zero = sp.zeros(3, 1)
    f: list = [None] * n
    nn: list = [None] * n
    tau: list[sp.Expr] = [sp.S.Zero] * n
    for i in reversed(range(n)):
        fi, ni = own[i]
        terms_f, terms_n = [fi], [ni]
        outboard = [(f[c], nn[c], chain.frames[c].pose()) for c in chain.children(i)]
        if i == n - 1 and (tip_force is not None or tip_moment is not None):
            tip = (
                sp.Matrix(tip_force) if tip_force is not None else zero,
                sp.Matrix(tip_moment) if tip_moment is not None else zero,
            )
            outboard.append((*tip, (rotation(chain.tool), position(chain.tool))))
        for fc, nc, (R, p) in outboard:  # ^{i}_{c}R, ^{i}P_{c}
            Rf = pool.vector(R * fc)
            # (6.52): n_i = N_i + P_C × F_i + Σ_c (R n_c + P_c × R f_c)
            terms_n.append(R * nc + cross(p, Rf))
            # (6.51): f_i = F_i + Σ_c R f_c
            terms_f.append(Rf)
        nn[i] = pool.vector(sum(terms_n[1:], terms_n[0]), label=("n", i))
        f[i] = pool.vector(sum(terms_f[1:], terms_f[0]), label=("f", i))
        # (6.53) τ_i = n_i · Z (revolute), (6.44) f_i · Z (prismatic)
        tau[i] = nn[i][2] if chain.frames[i].revolute else f[i][2]
    if root is None:
        return tau
    f0, n0 = sp.Matrix(root[0]), sp.Matrix(root[1])
    for c in chain.children(-1):  # (6.51), (6.52) once more, into the base body
        R, p = chain.frames[c].pose()
        Rf = pool.vector(R * f[c])
        f0 += Rf
        n0 += R * nn[c] + cross(p, Rf)
    return [*pool.vector(f0), *pool.vector(n0), *tau]
