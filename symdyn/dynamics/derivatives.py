"""Partial derivatives of the inverse dynamics, ∂τ/∂Θ and ∂τ/∂Θ̇, through the recursion.

    τ(Θ, Θ̇, Θ̈) = M(Θ)Θ̈ + V(Θ,Θ̇) + G(Θ) + F(Θ̇)                        (6.59, 6.114)

    (∂τ/∂Θ)_kj  = ∂τ_k/∂Θ_j          n×n, row k = joint torque, column j = joint variable
    (∂τ/∂Θ̇)_kj = ∂τ_k/∂Θ̇_j         n×n; = 2 C_m + diag(v) (V = C_m Θ̇ is quadratic in Θ̇)
    ∂τ/∂Θ̈       = M

Each column is one tangent pass of forward-mode differentiation over the recursion's named
temporaries (:func:`~symdyn.dynamics.temporaries.derivative`): the pass for Θ_j starts at joint j
(the links before it do not move with Θ_j, so their temporaries have no tangent) and runs one
loop out and one loop in, as the recursion does; sin Θ_j and cos Θ_j differentiate to cos Θ_j and
−sin Θ_j, already computed. The 2n passes share the primal recursion and one another's tangents
through the pool, and the code optimiser shares everything between them: O(n²) in all, with no
expanded expression anywhere.

Friction (6.110–6.112): the viscous term v_j Θ̇_j adds v_j to the diagonal of ∂τ/∂Θ̇; the Coulomb
term c sgn(Θ̇_j) is constant away from Θ̇_j = 0, where its derivative is 0 (at Θ̇_j = 0 it has none).
Forward dynamics follows (:mod:`symdyn.codegen.spec`): at Θ̈ = FD(Θ, Θ̇, τ),
∂Θ̈/∂x = −M⁻¹ ∂τ/∂x for x = Θ, Θ̇, and ∂Θ̈/∂τ = M⁻¹.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import sympy as sp

from .temporaries import Temporaries, derivative

__all__ = ["TorqueDerivatives", "torque_derivatives", "friction_rate_derivative"]


@dataclass(frozen=True)
class TorqueDerivatives:
    """∂τ/∂Θ and ∂τ/∂Θ̇ (n×n each, friction included) over the temporaries of ``pool``."""

    dtau_dq: sp.Matrix
    dtau_dqd: sp.Matrix
    pool: Temporaries

    @property
    def temporaries(self) -> tuple[tuple[sp.Symbol, sp.Expr], ...]:
        """The straight-line program the two matrices are written over (the recursion's
        temporaries, then the tangents)."""
        return tuple(self.pool.definitions)


def friction_rate_derivative(F: sp.MatrixBase, qd: Sequence[sp.Symbol]) -> sp.Matrix:
    """∂F/∂Θ̇ (n×n, diagonal): each joint's friction differentiated with its sgn(Θ̇_j) held
    constant (the Coulomb levels do not change away from rest): v_j for F_j = v_j Θ̇_j + c sgn Θ̇_j."""
    n = len(qd)
    out = sp.zeros(n, n)
    for k in range(n):
        held = {s: sp.Dummy(f"sgn{k}") for s in sp.sympify(F[k]).atoms(sp.sign)}
        frozen = sp.sympify(F[k]).xreplace(held)
        for j in range(n):
            out[k, j] = sp.diff(frozen, qd[j])
    return out


def torque_derivatives(
    rigid_tau: sp.MatrixBase, F: sp.MatrixBase, q: Sequence[sp.Symbol], qd: Sequence[sp.Symbol], pool: Temporaries
) -> TorqueDerivatives:
    """∂τ/∂Θ and ∂τ/∂Θ̇ of τ = ``rigid_tau`` + ``F`` (rigid_tau over ``pool``'s temporaries: M Θ̈ + V +
    G with the drives' armature, F the friction): one tangent pass per joint variable and rate.
    The tangents enter ``pool`` as temporaries of their own. On a floating base (q with one entry
    more than qd: position, quaternion, joints) ∂τ/∂q is in the tangent space, NV columns, as
    Pinocchio's computeRNEADerivatives."""
    n = len(qd)
    cache: dict = {}
    tau = sp.Matrix(rigid_tau)
    dq, dqd = sp.zeros(n, n), sp.zeros(n, n)
    floating = len(q) == n + 1  # a free-flyer's q has one entry more than v (the quaternion)
    first = 6 if floating else 0
    if floating:
        # tangent space (Pinocchio's): τ does not depend on the base position (columns 0-2 are 0)
        # and on its orientation only through ^0g = Rᵀ g: ∂τ/∂δ = ∂τ/∂^0g [^0g]× (columns 3-5)
        from ..symbols import BASE_GRAVITY
        from .floating import orientation_derivative

        gb = sp.Matrix(BASE_GRAVITY)
        Dg = sp.Matrix(n, 3, lambda k, m: pool(derivative(pool, tau[k], gb[m], cache)))
        dq[:, 3:6] = orientation_derivative(Dg, gb).applyfunc(pool)
    for j in range(n):  # column by column: each pass reuses the earlier ones' tangents
        if j >= first:
            for k in range(n):
                dq[k, j] = pool(derivative(pool, tau[k], q[j + (1 if floating else 0)], cache))
        for k in range(n):
            dqd[k, j] = pool(derivative(pool, tau[k], qd[j], cache))
    dqd += friction_rate_derivative(F, qd)
    return TorqueDerivatives(dtau_dq=dq, dtau_dqd=dqd, pool=pool)
