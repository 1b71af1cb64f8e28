"""The Christoffel-form Coriolis matrix by differentiating the recursion (O(n²) passes).

The velocity terms V(Θ, Θ̇) of the Newton–Euler recursion (no gravity, Θ̈ = 0, 6.59) are a
quadratic form in the rates, V_k = Θ̇ᵀ Γ_k Θ̇, whose symmetric coefficient matrices are the
Christoffel symbols of the first kind of M (Γ_kij = ½(∂M_ki/∂Θ_j + ∂M_kj/∂Θ_i − ∂M_ij/∂Θ_k),
6.63–6.65: B_k,(ij) = 2 Γ_kij, C_kj = Γ_kjj). Hence

    C_m = ½ ∂V/∂Θ̇,     (C_m)_kj = Σ_i Γ_kji Θ̇_i,     V = C_m Θ̇,     Ṁ − 2 C_m skew-symmetric,

the Christoffel-consistent factorisation (Exercise 6.17). Because ∂V/∂Θ̇ is linear in Θ̇,
½ ∂V/∂Θ̇ at Θ̇ equals ∂V/∂u at u = Θ̇/2: the recursion runs on the halved rates u and is
differentiated with respect to each u_j in forward mode through its named temporaries
(:func:`~symdyn.dynamics.temporaries.derivative`), so that no factor ½ is left in the code.

Column j's tangent pass starts at joint j (the links before it do not move with u_j) and runs
one loop out and one loop in, like the recursion itself: n passes of O(n), O(n²) in all, with
the primal recursion and every tangent shared through the pool, instead of the n²(n+1)/2
Christoffel symbols of the expanded B and C.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import sympy as sp

from .temporaries import Temporaries, derivative

__all__ = ["CoriolisTerms", "coriolis_terms", "coriolis_matrix"]


@dataclass(frozen=True)
class CoriolisTerms:
    """Cm (n×n, Christoffel form: V = Cm Θ̇, Ṁ − 2 Cm skew) and the Coriolis coefficients
    B (n × n(n−1)/2, columns Θ̇_iΘ̇_j for i < j in the order of
    :func:`~symdyn.decompose.joint_space.velocity_pairs`, 6.63–6.64), over the pool's temporaries."""

    Cm: sp.Matrix
    B: sp.Matrix


def coriolis_terms(
    velocity_terms: Callable[[list], sp.Matrix], qd: Sequence[sp.Symbol], pool: Temporaries
) -> CoriolisTerms:
    """Cm = ½ ∂V/∂Θ̇ (first derivatives of the recursion, at the halved rates u = Θ̇/2) and
    B_k,(ij) = ∂²V_k/∂Θ̇_i∂Θ̇_j = ∂(Cm)_kj/∂u_i (second derivatives: the tangent program
    differentiated once more, constant in the rates). ``velocity_terms(rates)``: the recursion
    with the given joint rates, Θ̈ = 0, no gravity, no friction (a quadratic form in the rates).

    The halved rates u_i = Θ̇_i/2 enter ``pool`` as temporaries of their own (``<prefix>u<i>``)."""
    cache: dict = {}
    Cm, u = _halved_jacobian(velocity_terms, qd, pool, cache)
    n = len(qd)
    pairs = [(i, j) for i in range(n) for j in range(i + 1, n)]
    B = sp.zeros(n, len(pairs))
    for c, (i, j) in enumerate(pairs):
        for k in range(n):
            B[k, c] = pool(derivative(pool, Cm[k, j], u[i], cache))
    return CoriolisTerms(Cm=Cm, B=B)


def coriolis_matrix(
    velocity_terms: Callable[[list], sp.Matrix], qd: Sequence[sp.Symbol], pool: Temporaries
) -> sp.Matrix:
    """C_m(Θ, Θ̇) (n×n) = ½ ∂V/∂Θ̇ alone (see :func:`coriolis_terms`)."""
    return _halved_jacobian(velocity_terms, qd, pool, {})[0]


def _halved_jacobian(velocity_terms, qd, pool: Temporaries, cache: dict) -> tuple[sp.Matrix, list[sp.Symbol]]:
    """(∂V/∂u at u = Θ̇/2, u): the rates enter the pool halved, as temporaries of their own."""
    n = len(qd)
    u = [pool.alias(sp.Symbol(f"{pool.prefix}u{i}", real=True), qd[i] / 2) for i in range(n)]
    V = sp.Matrix(velocity_terms(u))
    return sp.Matrix(n, n, lambda k, j: pool(derivative(pool, V[k], u[j], cache))), u
