"""Joint-space terms by probing the Newton–Euler recursion with unit inputs.

    τ = M(Θ)Θ̈ + V(Θ,Θ̇) + G(Θ) + F(Θ,Θ̇)                     (6.59, 6.114)
    V = B(Θ)[Θ̇Θ̇] + C(Θ)[Θ̇²]                                (6.63–6.65)

The recursion is linear in Θ̈ and in g and quadratic in Θ̇, so unit inputs
isolate each term (SymPyBotics/SYMORO style):

    G        = NE(Θ̇ = 0,         Θ̈ = 0,   g)
    M[:, j]  = NE(Θ̇ = 0,         Θ̈ = e_j, no g)
    V + G    = NE(Θ̇,             Θ̈ = 0,   g)      (h = V + G + F with friction, for forward dynamics)
    V        = NE(Θ̇,             Θ̈ = 0,   no g)
    C[:, j]  = NE(Θ̇ = e_j,       Θ̈ = 0,   no g)
    B[:, jk] = NE(Θ̇ = e_j + e_k, Θ̈ = 0,   no g) − C[:, j] − C[:, k]

Drive armature (reflected rotor inertia) adds armature_i·Θ̈_i to τ_i and armature_i to
M_ii; it does not enter V, G, B or C.

M and G are the same quantities computed more cheaply by the composite-body recursions
of :mod:`symdyn.dynamics.composite` (no outward pass per column); the probed forms
(:func:`probed_mass_gravity`) stay as the definition the tests hold them to.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, Sequence

import sympy as sp

from .. import symbols as S
from ..kinematics.frames import Chain
from ..symbols import TIP_FORCE, TIP_MOMENT
from .composite import gravity_terms, mass_matrix
from .coriolis import coriolis_terms
from .customized import customized_newton_euler
from .inertials import Inertials, base, physical
from .newton_euler import newton_euler
from .temporaries import Temporaries

__all__ = ["JointSpace", "probe", "probed_mass_gravity", "armature_terms"]


@dataclass(frozen=True)
class JointSpace:
    """Raw outputs over the temporaries of one pool."""

    rigid_tau: sp.Matrix  # M Θ̈ + V + G (no friction)
    vg: sp.Matrix  # V + G (no friction; h = V + G + F is what forward dynamics solves with)
    M: sp.Matrix
    V: sp.Matrix
    G: sp.Matrix
    B: sp.Matrix
    C: sp.Matrix
    wrench: sp.Matrix  # τ contribution of the tip wrench placeholders: J_toolᵀ [f; n]
    Cm: sp.Matrix  # Christoffel-form Coriolis matrix, V = Cm Θ̇


def _unit(n: int, *idx: int) -> list[sp.Expr]:
    v = [sp.S.Zero] * n
    for k in idx:
        v[k] = sp.S.One
    return v


def probed_mass_gravity(chain: Chain, pool: Temporaries) -> tuple[sp.Matrix, sp.Matrix]:
    """(M, G) by probing: M[:, j] = NE(0, e_j, no g) + armature, G = NE(0, 0, g) (the definition)."""
    n = chain.dof
    zero = [sp.S.Zero] * n
    G = sp.Matrix(newton_euler(chain, zero, zero, pool, gravity=True))
    M = sp.zeros(n, n)
    for j in range(n):
        col = sp.Matrix(newton_euler(chain, zero, _unit(n, j), pool, gravity=False)) + armature_terms(
            chain, _unit(n, j)
        )
        for i in range(j + 1):  # upper triangle from column j, mirrored: symmetric by construction
            M[i, j] = M[j, i] = col[i]
    return M, G


def probe(
    chain: Chain,
    pool: Temporaries,
    params: Sequence[Inertials] | None = None,
    *,
    recursion: Literal["customized", "craig"] = "customized",
) -> JointSpace:
    """All joint-space terms of a chain: τ, V, C and the wrench term by probing a
    Newton–Euler recursion, M and G by the composite-body recursions, the Christoffel-form Cm
    and the Coriolis coefficients B by differentiating the recursion with respect to the rates
    (:mod:`symdyn.dynamics.coriolis`).

    recursion: "customized" (:mod:`symdyn.dynamics.customized`, about the link origins, with
        the link parameters ``params``, by default the base parameters of
        :func:`symdyn.dynamics.inertials.base`: the same terms with fewer operations) or
        "craig" (6.45–6.53 about the centres of mass, the links as described; ``params`` unused).
    """
    n = chain.dof
    _, qd, qdd = S.joint_symbols(n)
    zero = [sp.S.Zero] * n
    unit = lambda *idx: _unit(n, *idx)  # noqa: E731
    if recursion == "craig":
        params = physical(chain)
    else:
        params = base(chain) if params is None else tuple(params)

    def ne(rates, accels, gravity=False, **kw) -> sp.Matrix:
        if recursion == "craig":
            return sp.Matrix(newton_euler(chain, rates, accels, pool, gravity=gravity, **kw))
        return sp.Matrix(customized_newton_euler(chain, params, rates, accels, pool, gravity=gravity, **kw))

    rigid_tau = ne(list(qd), list(qdd), gravity=True) + armature_terms(chain, qdd)
    vg = ne(list(qd), zero, gravity=True)
    V = ne(list(qd), zero)
    M = mass_matrix(chain, pool, params)
    G = gravity_terms(chain, pool, params)
    C = sp.zeros(n, n)
    for j in range(n):
        C[:, j] = ne(unit(j), zero)
    wrench = ne(zero, zero, tip_force=TIP_FORCE, tip_moment=TIP_MOMENT)
    # Cm = ½ ∂V/∂Θ̇ and B = ∂²V/∂Θ̇_i∂Θ̇_j by differentiating the recursion (O(n²) passes)
    cor = coriolis_terms(lambda rates: ne(rates, zero), qd, pool)
    return JointSpace(rigid_tau=rigid_tau, vg=vg, M=M, V=V, G=G, B=cor.B, C=C, wrench=wrench, Cm=cor.Cm)


def armature_terms(chain: Chain, qdd) -> sp.Matrix:
    """τ of the drives' reflected rotor inertias: armature_i · q̈_i (Pinocchio's model.armature)."""
    return sp.Matrix([f.armature * qdd[i] for i, f in enumerate(chain.frames)])
