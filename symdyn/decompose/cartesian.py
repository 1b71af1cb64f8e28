"""Cartesian dynamics (Craig 6.91–6.109).

    Mx = J⁻ᵀ M J⁻¹,  Vx = J⁻ᵀ (V − M J⁻¹ J̇ Θ̇),  Gx = J⁻ᵀ G          (6.99)
    τ = Jᵀ Mx χ̈ + Bx[Θ̇Θ̇] + Cx[Θ̇²] + G,  Jᵀ Vx = Bx[Θ̇Θ̇] + Cx[Θ̇²]     (6.105)

J is the task Jacobian in the task frame; J⁻¹ = adj(J)/det(J). Bx and Cx are
the coefficients of the quadratic form Jᵀ Vx in Θ̇ (second derivatives).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import sympy as sp

from ..symbols import velocity_pairs

__all__ = ["CartesianTerms", "cartesian_closed", "quadratic_coefficients"]


@dataclass(frozen=True)
class CartesianTerms:
    Mx: sp.Matrix
    Vx: sp.Matrix
    Gx: sp.Matrix
    Bx: sp.Matrix
    Cx: sp.Matrix


def quadratic_coefficients(W: sp.Matrix, qd, simplify: Callable) -> tuple[sp.Matrix, sp.Matrix]:
    """(B, C) with W = B[Θ̇Θ̇] + C[Θ̇²] for W quadratic in Θ̇ (6.63–6.65)."""
    n = len(qd)
    pairs = velocity_pairs(n)
    B = sp.zeros(W.shape[0], len(pairs))
    C = sp.zeros(W.shape[0], n)
    for k in range(W.shape[0]):
        for j in range(n):
            C[k, j] = simplify(sp.diff(W[k], qd[j], 2) / 2)
        for c, (i, j) in enumerate(pairs):
            B[k, c] = simplify(sp.diff(W[k], qd[i], qd[j]))
    return B, C


def cartesian_closed(M, V, G, J, Jdot_qd, qd, simplify: Callable, finish: Callable = lambda e: e) -> CartesianTerms:
    """Closed forms of (6.99) and (6.105) for a square task Jacobian; ``finish`` writes each entry."""
    det = simplify(J.det())
    adj = J.adjugate().applyfunc(simplify)
    Jinv = adj / det
    JinvT = Jinv.T
    Mx = (JinvT * M * Jinv).applyfunc(simplify)
    W = (V - M * Jinv * Jdot_qd).applyfunc(simplify)  # = Jᵀ Vx
    Vx = (JinvT * W).applyfunc(simplify)
    Gx = (JinvT * G).applyfunc(simplify)
    Bx, Cx = quadratic_coefficients(W, qd, simplify)
    return CartesianTerms(*(m.applyfunc(finish) for m in (Mx, Vx, Gx, Bx, Cx)))
