"""Floating-base dynamics: the base as a six-degree-of-freedom root of the recursion, in its own frame.

A floating-base robot (:class:`symdyn.model.FloatingBase`) is a tree whose root body, the base
with frame {0}, is joined to the world by a free-flyer. Its coordinates are Pinocchio's:

    q = [x, y, z, qx, qy, qz, qw, Θ…]      (NQ = 7 + n: base origin in the world, unit quaternion)
    v = [v_b; ω_b; Θ̇…]                     (NV = 6 + n: base velocity and angular velocity in {0})
    a = v̇,   τ = [f_0; n_0; τ_joints]       (the wrench on the base, force then moment about its origin, in {0})

With R = R(quaternion) the base orientation in the world and ^0g = Rᵀ g the gravity vector in
{0}, Featherstone's floating-base recursion is Craig's (6.45–6.53) with the base's motion as its
root instead of the fixed base's ω_0 = ω̇_0 = 0, v̇_0 = −g:

    ^0ω_0 = ω_b,   ^0ω̇_0 = ω̇_b,   ^0v̇_0 = v̇_b + ω_b × v_b − ^0g        (the classical acceleration
                                                                       of the base origin, 6.47)

one loop out over the parents, one loop in over the children, and the base body takes the links
on it as a link takes its children (6.51, 6.52): its f_0 and n_0 are τ's first six entries. The
dynamics depend on the base pose only through ^0g: M(Θ) depends on the joints alone, G(q) on the
joints and ^0g, so ^0g is held as three temporaries of the quaternion (``_gb1.._gb3``); that is
also what the tangent-space derivatives differentiate (:func:`orientation_derivative`).

The mass matrix is the composite-rigid-body recursion (:mod:`.composite`) with the composite body
of the whole robot at the root:

    M_bb = [[μ 1, −[ms]×], [[ms]×, J]]      (μ, ms, J: the whole robot's mass, first moment and
                                            inertia about the origin of {0}, in {0})
    M_bj = [f; n] of column j carried inward through every ancestor of link j to {0}
           (the force and moment that accelerate composite body j, 6.51–6.52)

and the centroidal quantities follow from M's base rows (the whole robot's momentum about the
base origin in {0} is M_b v):

    c = p + R ms/μ,     A_g = X M_b,     Ȧ_g v = X V_b,     X = [[R, 0], [−R [ms/μ]×, R]]

(Orin and Goswami's centroidal momentum matrix, Pinocchio's ``ccrba``: linear momentum, then
angular momentum about the centre of mass, world axes; V_b: the base rows of V, since the rate of
the centroidal momentum is the external wrench, whose gravity part has no moment about c).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import sympy as sp

from ..kinematics.frames import Chain
from ..symbols import BASE_GRAVITY, TIP_FORCE, TIP_MOMENT
from .composite import composite_bodies, gravity_terms, mass_matrix, parent_steps, with_children
from .coriolis import coriolis_matrix
from .customized import Motion, link_wrench, outward, u_matrix
from .inertials import Inertials, floating_base
from .newton_euler import cross, inward
from .temporaries import Temporaries

__all__ = ["FloatingTerms", "floating_probe", "quaternion_rotation", "base_gravity", "skew", "orientation_derivative"]


def skew(v) -> sp.Matrix:
    """[v]×, the cross-product matrix: [v]× w = v × w."""
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def quaternion_rotation(x, y, z, w) -> sp.Matrix:
    """R of the unit quaternion (x, y, z, w) (Eigen's, as Pinocchio's free-flyer; unit assumed)."""
    return sp.Matrix(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def base_gravity(chain: Chain, q: Sequence[sp.Symbol], pool: Temporaries) -> sp.Matrix:
    """^0g = Rᵀ g, the gravity vector in the base frame, as the temporaries ``_gb1.._gb3`` of the
    quaternion q[3:7] (an axis-aligned g costs one row of R)."""
    R = quaternion_rotation(*q[3:7])
    g = R.T * sp.Matrix(chain.gravity)
    return sp.Matrix([pool.alias(s, sp.expand(e)) for s, e in zip(BASE_GRAVITY, g)])


@dataclass(frozen=True)
class FloatingTerms:
    """What a floating base adds to the joint-space terms, over the pool's temporaries: the whole
    robot's mass (a constant) and first moment about the origin of {0} (3×1, in {0})."""

    mass: sp.Expr
    first_moment: sp.Matrix


def _root_composite(chain: Chain, pool: Temporaries, root: Inertials, mu, ms, J, *, inertia: bool = True):
    """(μ, ms, J) of the whole robot about the origin of {0}: the base body and the composite bodies on it."""
    J0 = sp.Matrix(root.origin_inertia) if inertia else None
    mu0, ms0, J0 = with_children(
        chain, pool, parent_steps(chain), -1, root.m, sp.Matrix(root.first_moment), J0, mu, ms, J
    )
    ms0 = pool.vector(ms0)
    if inertia:
        J0 = sp.Matrix(3, 3, lambda r, k: pool(J0[min(r, k), max(r, k)]))
    return sp.sympify(mu0), ms0, J0


def _mass_matrix(chain: Chain, pool: Temporaries, root: Inertials, params) -> tuple[sp.Matrix, sp.Expr, sp.Matrix]:
    """(M (NV×NV), μ, ms) by the composite-rigid-body recursion with the whole robot at the root (module docstring)."""
    from .newton_euler import Z

    n = chain.dof
    mu, ms, J = composite_bodies(chain, pool, params)
    mu0, ms0, J0 = _root_composite(chain, pool, root, mu, ms, J)
    Mj = mass_matrix(chain, pool, params)  # the joints' block, armature on its diagonal
    M = sp.zeros(6 + n, 6 + n)
    M[6:, 6:] = Mj
    S = skew(ms0)
    M[0:3, 0:3] = mu0 * sp.eye(3)
    M[0:3, 3:6] = -S
    M[3:6, 0:3] = S
    M[3:6, 3:6] = J0
    steps = parent_steps(chain)
    for j in range(n):
        if chain.frames[j].revolute:
            nn, f = J[j] * Z, cross(Z, ms[j])
        else:
            nn, f = cross(ms[j], Z), mu[j] * Z
        for k in reversed(chain.topology.support(j)):  # inward through link j and its ancestors to {0} (6.51-6.52)
            R, P = steps[k]
            f = pool.vector(R * f)
            nn = pool.vector(R * nn + cross(P, f))
        col = [*f, *nn]
        for r in range(6):
            M[r, 6 + j] = M[6 + j, r] = col[r]
    return M, mu0, ms0


def _gravity(chain: Chain, pool: Temporaries, root: Inertials, params, gb: sp.Matrix) -> sp.Matrix:
    """G(q) (NV): the base holds the whole robot, f_0 = −μ ^0g, n_0 = −ms × ^0g; the joints their
    composite bodies against ^0g (:func:`symdyn.dynamics.composite.gravity_terms`)."""
    mu, ms, _ = composite_bodies(chain, pool, params, inertia=False)
    mu0, ms0, _ = _root_composite(chain, pool, root, mu, ms, None, inertia=False)
    Gj = gravity_terms(chain, pool, params, gravity=gb)
    return sp.Matrix([*pool.vector(-mu0 * gb), *pool.vector(-cross(ms0, gb)), *Gj])


def floating_probe(
    chain: Chain, pool: Temporaries, q: Sequence[sp.Symbol], qd: Sequence[sp.Symbol], qdd: Sequence[sp.Symbol]
):
    """(JointSpace, FloatingTerms): every joint-space term of a floating-base chain (NV entries),
    by the customized recursion with the base parameters of :func:`~.inertials.floating_base`
    rooted at the base's motion (module docstring); M and G by the composite recursions, Cm by
    differentiating the recursion in the rates. B and C (NV × NV(NV−1)/2 and NV × NV) are not
    derived for a floating base (empty)."""
    from .probe import JointSpace

    n = chain.dof
    nv = 6 + n
    root, params = floating_base(chain)
    gb = base_gravity(chain, q, pool)
    zero = [sp.S.Zero] * nv

    def ne(rates, accels, gravity=False, tip=False) -> sp.Matrix:
        w0, wd0 = sp.Matrix(rates[3:6]), sp.Matrix(accels[3:6])
        vd0 = sp.Matrix(accels[0:3]) + cross(w0, sp.Matrix(rates[0:3])) - (gb if gravity else sp.zeros(3, 1))
        w0, wd0, vd0 = pool.vector(w0), pool.vector(wd0), pool.vector(vd0)
        U0, p0 = u_matrix(w0, wd0, pool)
        base = Motion(w0, wd0, vd0, U0, p0)
        motions = outward(chain, rates[6:], accels[6:], pool, root=base)
        forces = [link_wrench(mo, p.m, p.first_moment, p.origin_inertia, pool) for mo, p in zip(motions, params)]
        own = link_wrench(base, root.m, root.first_moment, root.origin_inertia, pool)
        kw = dict(tip_force=TIP_FORCE, tip_moment=TIP_MOMENT) if tip else {}
        tau = inward(chain, forces, pool, root=own, **kw)
        return sp.Matrix(tau) + sp.Matrix([*[0] * 6, *(f.armature * accels[6 + i] for i, f in enumerate(chain.frames))])

    rigid_tau = ne(list(qd), list(qdd), gravity=True)
    vg = ne(list(qd), zero, gravity=True)
    V = ne(list(qd), zero)
    M, mu0, ms0 = _mass_matrix(chain, pool, root, params)
    G = _gravity(chain, pool, root, params, gb)
    wrench = ne(zero, zero, tip=True) if chain.has_tool else sp.zeros(nv, 1)
    Cm = floating_coriolis(M, coriolis_matrix(lambda rates: ne(rates, zero), qd, pool), chain, q, qd, pool)
    js = JointSpace(
        rigid_tau=rigid_tau, vg=vg, M=M, V=V, G=G, B=sp.zeros(nv, 0), C=sp.zeros(nv, 0), wrench=wrench, Cm=Cm
    )
    return js, FloatingTerms(mass=mu0, first_moment=ms0)


def _crm(v) -> sp.Matrix:
    """v× on motions (linear first): [[ω×, v×], [0, ω×]] for v = (v_lin, ω)."""
    return sp.Matrix(sp.BlockMatrix([[skew(v[3:6]), skew(v[0:3])], [sp.zeros(3, 3), skew(v[3:6])]]))


def floating_coriolis(M: sp.Matrix, Cm: sp.Matrix, chain: Chain, q, qd, pool: Temporaries) -> sp.Matrix:
    """Pinocchio's Coriolis matrix C(q, v) of a floating base (``computeCoriolisMatrix``: C v = V
    and Ṁ − 2C skew), from Cm = ½ ∂V/∂v (which has V = Cm v but, the base's velocities being
    quasi-velocities, not the skew property) and Ṁ = Σ_j ∂M/∂Θ_j Θ̇_j (M depends on the joints
    alone; one forward-mode pass along the rates):

        C_bb = ½ (Ṁ_bb + v_b×* M_bb + M_bb v_b× + (M_b v)×̄*)     (Σ_i J_iᵀ (I_i J̇_i + B(I_i, v_i) J_i)
        C_jb = Ṁ_jb − Cm_bjᵀ,   C_bj = Cm_bj,   C_jj = Cm_jj        summed over the bodies, written
                                                                     with the whole robot's M_b)

    with v× the motion cross product, v×* = −(v×)ᵀ, and (h ×̄*) u = u ×* h; b the base's six rows
    and columns, j the joints'."""
    from .temporaries import derivative

    n = chain.dof
    t = sp.Symbol("_time", real=True)
    seeds = {q[7 + j]: qd[6 + j] for j in range(n)}
    cache: dict = {}
    Md = sp.Matrix(6 + n, 6, lambda r, c: pool(derivative(pool, M[r, c], t, cache, seeds)))
    vb = sp.Matrix(qd[0:6])
    crm = _crm(vb)
    h = pool.vector(M[0:6, :] * sp.Matrix(qd))
    hf, hn = h[0:3, :], h[3:6, :]
    bar = sp.Matrix(sp.BlockMatrix([[sp.zeros(3, 3), -skew(hf)], [-skew(hf), -skew(hn)]]))
    Mbb = M[0:6, 0:6]
    C = sp.Matrix(Cm)
    C[0:6, 0:6] = ((Md[0:6, :] - crm.T * Mbb + Mbb * crm + bar) / 2).applyfunc(pool)
    C[6:, 0:6] = (Md[6:, :] - sp.Matrix(Cm[0:6, 6:]).T).applyfunc(pool)
    return C


#: added to |ω dt|² so that the exponential's coefficients are finite at rest (0/0) in double and
#: float alike; it changes them by less than a unit in the last place for every other rate
TINY_ANGLE2 = sp.Float("1e-30")


def integrate(
    q: Sequence[sp.Expr], v: Sequence[sp.Expr], dt: sp.Expr, pool: Temporaries | None = None
) -> list[sp.Expr]:
    """q ⊕ v dt: the base pose (p, quaternion) times the SE(3) exponential of (u, w) = v[0:6] dt
    (Pinocchio's free-flyer integrate; the product keeps the quaternion's sign along a motion),
    the joints q + v dt. With θ² = |w|² (+ :data:`TINY_ANGLE2`), s = sin(θ/2)/θ and c = cos(θ/2),
    branch-free and accurate at every θ (no cancellation but in the last term, whose error stays
    below a unit of |u|):

        exp(w) = (s w, c)  (quaternion),   sin θ/θ = 2 s c,   (1 − cos θ)/θ² = 2 s²,
        t = u + 2 s² w × u + (1 − 2 s c)/θ² w × (w × u),    p' = p + R(quaternion) t,

    and the quaternion product renormalised (so that rounding does not accumulate). With ``pool``
    the intermediates are its temporaries (two square roots, two divisions)."""
    P = pool if pool is not None else (lambda e: e)
    u = [P(v[k] * dt) for k in range(3)]
    w = [P(v[3 + k] * dt) for k in range(3)]
    th2 = P(w[0] ** 2 + w[1] ** 2 + w[2] ** 2 + TINY_ANGLE2)
    th = P(sp.sqrt(th2))
    inv = P(1 / th)
    sh, ch = P(sp.sin(th / 2)), P(sp.cos(th / 2))
    s = P(sh * inv)
    e = [P(s * w[0]), P(s * w[1]), P(s * w[2]), ch]  # exp(w), (x, y, z, w)
    b, c = P(2 * s * s), P((1 - 2 * s * ch) * inv * inv)
    W, U = sp.Matrix(w), sp.Matrix(u)
    wu = W.cross(U)
    t = U + b * wu + c * W.cross(wu)
    x, y, z, r = q[3:7]
    R = quaternion_rotation(x, y, z, r)
    p = sp.Matrix(q[0:3]) + R * t
    ex, ey, ez, er = e  # q ⊗ e (Hamilton product, vector part first)
    prod = [
        r * ex + x * er + y * ez - z * ey,
        r * ey - x * ez + y * er + z * ex,
        r * ez + x * ey - y * ex + z * er,
        r * er - x * ex - y * ey - z * ez,
    ]
    prod = [P(k) for k in prod]
    inv_norm = P(1 / sp.sqrt(sum(k * k for k in prod)))
    return [*p, *(k * inv_norm for k in prod), *(q[7 + j] + v[6 + j] * dt for j in range(len(q) - 7))]


def orientation_derivative(dtau_dg: sp.Matrix, gb: sp.Matrix) -> sp.Matrix:
    """∂τ/∂δ (NV×3) in the tangent space of the base orientation (R → R exp([δ]×), Pinocchio's
    convention): ^0g = Rᵀ g turns to exp(−[δ]×) ^0g, so ∂^0g/∂δ = [^0g]× and ∂τ/∂δ = ∂τ/∂^0g [^0g]×."""
    return dtau_dg * skew(gb)
