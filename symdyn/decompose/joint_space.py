"""Joint-space structure of the dynamics: the Christoffel form and friction.

    V = C_m(Θ,Θ̇) Θ̇,  Ṁ − 2 C_m skew-symmetric                  (Exercise 6.17)
    F = v Θ̇ + c sgn(Θ̇)                                         (6.110–6.112)

The Christoffel symbols Γ_ijk = ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) are
symmetric in (i, j), so V_k = Σ_ij Γ_ijk q̇_i q̇_j gives them from B and C
(Γ_jjk = C_kj, Γ_ijk = ½ B_k,(ij) for i ≠ j), and C_m[k, j] = Σ_i Γ_ijk q̇_i.
The terms themselves (M, V, G, B, C) come from probing the recursion: :mod:`symdyn.dynamics.probe`.
"""

from __future__ import annotations

import sympy as sp

from .. import symbols as S
from ..kinematics.frames import Chain
from ..symbols import velocity_pairs

__all__ = ["christoffel_matrix", "friction_terms", "coulomb_term"]


def christoffel_matrix(B: sp.Matrix, C: sp.Matrix, qd) -> sp.Matrix:
    """C_m with V = C_m Θ̇ and Ṁ − 2 C_m skew (Christoffel symbols from B and C)."""
    n = C.shape[0]
    pairs = {pair: c for c, pair in enumerate(velocity_pairs(n))}
    Cm = sp.zeros(n, n)
    for k in range(n):
        for j in range(n):
            entry = C[k, j] * qd[j]
            for i in range(n):
                if i != j:
                    entry += B[k, pairs[(min(i, j), max(i, j))]] * qd[i] / 2
            Cm[k, j] = entry
    return Cm


def coulomb_term(positive: sp.Expr, negative: sp.Expr, rate: sp.Expr) -> sp.Expr:
    """Coulomb friction: ``positive`` for rate > 0, −``negative`` for rate < 0, 0 at rest
    (6.111); c sgn(θ̇) when the two levels are equal, else
    ½(c⁺ + c⁻) sgn(θ̇) + ½(c⁺ − c⁻) sgn(θ̇)²."""
    s = sp.sign(rate)
    if sp.expand(positive - negative) == 0:
        return positive * s
    return (positive + negative) / 2 * s + (positive - negative) / 2 * s**2


def friction_terms(chain: Chain) -> sp.Matrix:
    """F = v Θ̇ + Coulomb per joint (6.110–6.112, 6.114), asymmetric Coulomb levels allowed."""
    qd = S.joint_symbols(chain.nv)[1][chain.nv - chain.dof :]  # a floating base's joints after its six rates
    joints = [
        f.viscous * qd[i] + coulomb_term(f.coulomb, f.coulomb_negative, qd[i]) for i, f in enumerate(chain.frames)
    ]
    return sp.Matrix([*[sp.S.Zero] * (chain.nv - chain.dof), *joints])
