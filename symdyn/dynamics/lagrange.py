"""Lagrangian dynamics (Craig 6.69–6.77), independent of the Newton–Euler recursion.

The frames are the description's joint frames (:func:`~symdyn.kinematics.frames.chain_of`,
whose Z is the joint axis in every convention; the recursion may run in re-framed ones), and
only the kinematics is shared with the Newton–Euler recursion (it is checked against the
numeric twin on its own): centre-of-mass velocities come from differentiating their
positions, angular velocities from the joint axes in {0}, the torque from the energies. Then

    k = Σ ½ m_i v_Ciᵀ v_Ci + ½ ω_iᵀ I_i ω_i = ½ Θ̇ᵀ M Θ̇           (6.69–6.71)
    u = −Σ m_i ⁰gᵀ ⁰P_Ci                                          (6.73–6.74)
    τ = d/dt ∂k/∂Θ̇ − ∂k/∂Θ + ∂u/∂Θ                               (6.77)

with M = Σ m J_vᵀ J_v + J_ωᵀ (⁰R I ⁰Rᵀ) J_ω + diag(armature), so that k is the quadratic form
(6.71) (the drives' reflected rotor inertias add ½ armature_i Θ̇_i² each).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import sympy as sp

from .. import symbols as S
from ..kinematics.frames import Chain, chain_of
from ..kinematics.structure import DEFAULT_TOLERANCE
from ..kinematics.transforms import position, rotation
from ..model import Robot
from .temporaries import Temporaries, derivative

__all__ = ["LagrangeTerms", "lagrange", "joint_frames"]


@dataclass(frozen=True)
class LagrangeTerms:
    """Energies and the torque of (6.77), without friction."""

    kinetic_energy: sp.Expr
    potential_energy: sp.Expr
    M: sp.Matrix
    G: sp.Matrix
    V: sp.Matrix
    tau: sp.Matrix  # M qdd + V + G
    B: sp.Matrix  # V = B[qd qd] + C[qd^2] (6.63-6.65), from the Christoffel symbols
    C: sp.Matrix
    temporaries: tuple = ()  # the straight-line program the terms are written over (empty: explicit)


def joint_frames(
    robot: Robot,
    values: Mapping[sp.Symbol, sp.Expr],
    tolerance: float = DEFAULT_TOLERANCE,
    pool: Temporaries | None = None,
) -> tuple[Chain, list[sp.Matrix]]:
    """The robot's joint frames in the description's convention (:func:`~symdyn.kinematics.frames.chain_of`,
    the one place the conventions are told apart; numeric right angles and unit axes within
    ``tolerance`` taken as exact) and ^0T_{i'} of each: its Z is joint i's axis, and link i's
    centre of mass and inertia are given in it. With ``pool``, each product's entries become
    pooled temporaries (no growth in n)."""
    chain = chain_of(robot, values, tolerance=tolerance)
    return chain, chain.joint_transforms(pool)  # out over the parents


def lagrange(
    robot: Robot,
    values: Mapping[sp.Symbol, sp.Expr],
    simplify: Callable[[sp.Expr], sp.Expr],
    tolerance: float = DEFAULT_TOLERANCE,
    pool: Temporaries | None = None,
) -> LagrangeTerms:
    """Derive the Lagrangian terms; ``simplify`` tidies intermediate entries; ``tolerance`` as in
    :func:`~symdyn.kinematics.frames.chain_of`.

    Every intermediate (frames, centres of mass, Jacobian columns, M's entries and their
    derivatives) goes through ``pool`` as a named temporary, so that nothing is expanded and
    the derivation stays polynomial in n; the returned terms are over those temporaries."""
    n = robot.dof
    q, qd, qdd = S.joint_symbols(n)
    pool = Temporaries(prefix="_l") if pool is None else pool
    cache: dict = {}

    def D(e, x):
        return derivative(pool, e, x, cache)

    chain, frames = _base_frames(robot, values, simplify, tolerance, pool)
    gravity = sp.Matrix(robot.gravity).xreplace(values)
    M, u = _mass_matrix_and_potential(chain, frames, gravity, q, simplify, pool, D)
    qdv, qddv = sp.Matrix(qd), sp.Matrix(qdd)
    k = (qdv.T * M * qdv)[0] / 2  # (6.71)
    u = pool(simplify(u))
    G = sp.Matrix([pool(simplify(D(u, qi))) for qi in q])  # ∂u/∂Θ
    B, C, V = _velocity_terms(M, q, qd, simplify, pool, D)
    tau = M * qddv + V + G
    terms = LagrangeTerms(
        kinetic_energy=k, potential_energy=u, M=M, G=G, V=V, tau=tau, B=B, C=C, temporaries=tuple(pool.definitions)
    )
    return _explicit(terms, pool.full, simplify) if n <= 3 else terms


def _base_frames(robot: Robot, values, simplify, tolerance: float, pool: Temporaries) -> tuple[Chain, list[sp.Matrix]]:
    """The joint frames and ^0T_{i'} of each (:func:`joint_frames`): small arms' explicit and tidied
    (the symbolic comparisons with Newton-Euler use them), larger ones' over ``pool``."""
    if robot.dof <= 3:
        chain, frames = joint_frames(robot, values, tolerance)
        return chain, [T.applyfunc(simplify) for T in frames]
    return joint_frames(robot, values, tolerance, pool)


def _mass_matrix_and_potential(chain: Chain, frames, gravity, q, simplify, pool: Temporaries, D):
    """(M, u): M = Σ m J_vᵀ J_v + J_ωᵀ (⁰R I ⁰Rᵀ) J_ω + diag(armature), the quadratic form of the
    kinetic energy (6.69-6.71), its entries pooled, and the potential energy u = −Σ m ⁰gᵀ ⁰P_C
    (6.73), with v_Ci = J_v Θ̇ from the centres of mass' positions and ω_i = J_ω Θ̇ from the
    joint axes in {0}."""
    n = len(q)
    pooled = lambda m: m.applyfunc(pool)  # noqa: E731
    axes = [T[:3, 2] for T in frames]  # joint i's axis in {0}: Z of its joint frame
    M = sp.zeros(n, n)
    u = sp.S.Zero
    for i, (f, T) in enumerate(zip(chain.frames, frames)):
        m = f.mass
        R0 = rotation(T)
        pc = pooled((R0 * sp.Matrix(f.com) + position(T)).applyfunc(simplify))
        support = chain.topology.support(i)  # the joints that move link i
        Jv = sp.Matrix(3, n, lambda r, c: pool(simplify(D(pc[r], q[c]))) if c in support else 0)  # v_Ci = J_v Θ̇
        Jw = sp.zeros(3, n)  # ω_i = J_ω Θ̇ (revolute joints up to i)
        for j in support:
            if chain.frames[j].revolute:
                Jw[:, j] = axes[j]
        I0 = pooled((R0 * sp.Matrix(f.inertia) * R0.T).applyfunc(simplify))
        M += m * Jv.T * Jv + Jw.T * I0 * Jw
        u += -m * (gravity.T * pc)[0]  # (6.73)
    for i, f in enumerate(chain.frames):  # the drives' reflected rotor inertia: k += ½ armature q̇²
        M[i, i] += f.armature
    return M.applyfunc(lambda e: pool(simplify(e))), u


def _velocity_terms(M: sp.Matrix, q, qd, simplify, pool: Temporaries, D):
    """(B, C, V) of (6.77): d/dt ∂k/∂Θ̇ − ∂k/∂Θ = M Θ̈ + V with V_k = Σ_ij Γ_ijk Θ̇_i Θ̇_j, the
    Christoffel symbols Γ_ijk = ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k): C[k, j] = Γ_jjk,
    B[k, (i, j)] = 2 Γ_ijk, so V = B [Θ̇Θ̇] + C [Θ̇²] (6.63-6.65)."""
    n = len(q)
    dM = [M.applyfunc(lambda e, x=x: pool(simplify(D(e, x)))) for x in q]  # ∂M/∂q_x
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    C = sp.Matrix(n, n, lambda kk, j: pool(simplify(dM[j][kk, j] - dM[kk][j, j] / 2)))
    B = sp.Matrix(
        n,
        len(pairs),
        lambda kk, c: pool(
            simplify(
                dM[pairs[c][1]][kk, pairs[c][0]] + dM[pairs[c][0]][kk, pairs[c][1]] - dM[kk][pairs[c][0], pairs[c][1]]
            )
        ),
    )
    V = sp.Matrix(
        [
            sum((B[kk, c] * qd[i] * qd[j] for c, (i, j) in enumerate(pairs)), sp.S.Zero)
            + sum((C[kk, j] * qd[j] ** 2 for j in range(n)), sp.S.Zero)
            for kk in range(n)
        ]
    )
    return B, C, V


def _explicit(terms: LagrangeTerms, full, simplify) -> LagrangeTerms:
    """Small arms' terms as explicit expressions, tidied (the symbolic comparisons use them): the
    pool's temporaries substituted (``full``), no straight-line program left."""
    M, G, V, B, C, tau = (
        m.applyfunc(lambda e: simplify(full(e))) for m in (terms.M, terms.G, terms.V, terms.B, terms.C, terms.tau)
    )
    k, u = simplify(full(terms.kinetic_energy)), simplify(full(terms.potential_energy))
    return LagrangeTerms(kinetic_energy=k, potential_energy=u, M=M, G=G, V=V, tau=tau, B=B, C=C, temporaries=())
