"""Composite-body recursions: the mass matrix and the gravity terms without the full recursion.

Both run one loop inward over *composite bodies* (link i and its subtree, everything outboard
of it), kept about the origin of the joint frame {i'} and expressed in it, summing over the
children c of link i (one child, c = i + 1, in a chain):

    μ_i = m_i + Σ_c μ_c                                              (mass)
    ms_i = m_i P_Ci + Σ_c (R ms_c + μ_c P)                             (first moment, μ_i × centre)
    J_i = J°_i + Σ_c [R J_c Rᵀ + μ_c (PᵀP 1 − P Pᵀ)
              + 2 (P · R ms_c) 1 − (P (R ms_c)ᵀ + (R ms_c) Pᵀ)]       (inertia about the origin)

with R = ^{i}_{c}R, P = ^{i}P_{c} (the kinematics of 6.45–6.47) and
J°_i = ^{C}I_i + m_i (P_Cᵀ P_C 1 − P_C P_Cᵀ) (the parallel-axis theorem, 6.25).

Mass matrix (the composite-rigid-body algorithm; Walker and Orin 1982, Featherstone's
CRBA in 3-vector form). A unit acceleration of joint j, all other joints at rest and no
velocity (column j of M, 6.59), moves composite body j rigidly; the force and moment it
needs at the origin of {j'} are

    revolute:   n = J_j Ẑ,      f = Ẑ × h_j
    prismatic:  n = h_j × Ẑ,    f = μ_j Ẑ

and they pass inward unchanged except for the change of frame (6.51–6.52 without inertial
terms) to each ancestor i of j: f ← R f, n ← R n + P × (R f). M_ij = n · Ẑ (revolute i) or
f · Ẑ (prismatic i) for i an ancestor of j; M_ij is an exact zero, never computed, when
neither of i, j supports the other (the fingers of a hand on a fixed palm: M block diagonal).

Gravity terms (6.62): with ^{i}g = Rᵀ ^{p(i)}g the gravity vector in {i'}, the joints hold
the composite bodies against gravity:

    G_i = −(ms_i × ^{i}g) · Ẑ   (revolute),      G_i = −μ_i ^{i}g · Ẑ   (prismatic).

Both give exactly the probed Newton–Euler terms (NE with Θ̇ = 0, Θ̈ = e_j, no gravity, and
NE with Θ̇ = Θ̈ = 0), which the tests check; they are cheaper because nothing is
propagated outward per column.
"""

from __future__ import annotations

import sympy as sp

from ..kinematics.frames import Chain
from .inertials import Inertials, physical, shifted_inertia
from .newton_euler import Z as _Z
from .newton_euler import cross
from .temporaries import Temporaries

__all__ = ["composite_bodies", "mass_matrix", "gravity_terms", "parent_steps", "with_children"]


_UPPER = tuple((r, c) for r in range(3) for c in range(r, 3))  # xx, xy, xz, yy, yz, zz


def _symmetric(pool: Temporaries, m: sp.Matrix, label: tuple | None = None) -> sp.Matrix:
    """m (symmetric) entry by entry through the pool (xx, xy, xz, yy, yz, zz), the lower triangle mirrored."""
    upper = pool.vector(
        sp.Matrix([sp.expand(m[r, c]) if m[r, c].is_number else m[r, c] for r, c in _UPPER]), label=label
    )
    out = sp.zeros(3, 3)
    for (r, c), value in zip(_UPPER, upper):
        out[r, c] = out[c, r] = value
    return out


def rotated_about_z(J: sp.MatrixBase, c: sp.Expr, s: sp.Expr, pool: Temporaries) -> sp.Matrix:
    """Rz(θ) J Rz(θ)ᵀ for a symmetric J by the double angle (c = cos θ, s = sin θ):

        J'_xx = S + D cos 2θ − J_xy sin 2θ,   J'_yy = S − D cos 2θ + J_xy sin 2θ,
        J'_xy = D sin 2θ + J_xy cos 2θ,       J'_xz = c J_xz − s J_yz,   J'_yz = s J_xz + c J_yz,
        J'_zz = J_zz,   with S = (J_xx + J_yy)/2, D = (J_xx − J_yy)/2,

    8 products and the double angle once per joint, in two products with u = c + s:
    cos 2θ = (c − s) u and sin 2θ = u² − 1 (c² + s² = 1), instead of the 3×3 products."""
    a, b, d, e, f, g = J[0, 0], J[0, 1], J[1, 1], J[0, 2], J[1, 2], J[2, 2]
    u = pool(c + s)
    c2, s2 = pool((c - s) * u), pool(u * u - 1)
    S, D = pool((a + d) / 2), pool((a - d) / 2)
    Dc, Ds, bc, bs = pool(D * c2), pool(D * s2), pool(b * c2), pool(b * s2)
    xz, yz = pool(c * e - s * f), pool(s * e + c * f)
    return sp.Matrix([[S + Dc - bs, Ds + bc, xz], [Ds + bc, S - Dc + bs, yz], [xz, yz, g]])


def _rotated(frame, J: sp.MatrixBase, pool: Temporaries) -> sp.Matrix:
    """R J Rᵀ with R = ^{i}_{i+1}R = pre_R Rz(angle): the rotation about Z by the double angle,
    then the constant pre_R (a signed permutation for DH twists of 0 and ±90°: no products).
    A pool that writes the equations (``pool.plain``) takes the plain product instead."""
    from ..kinematics.transforms import rotation

    if getattr(pool, "plain", False):
        R, _ = frame.pose()
        return (R * J * R.T).applyfunc(pool)
    pre_R = rotation(frame.pre)
    inner = rotated_about_z(J, sp.cos(frame.angle), sp.sin(frame.angle), pool)
    return (pre_R * inner * pre_R.T).applyfunc(pool)


def parent_steps(chain: Chain) -> list[tuple[sp.Matrix, sp.Matrix]]:
    """(^{p(i)}_{i}R, ^{p(i)}P_{i}) of each link i in its parent's joint frame (0-based frames)."""
    return [f.pose() for f in chain.frames]


def composite_bodies(chain: Chain, pool: Temporaries, params=None, *, inertia: bool = True):
    """(μ_i, ms_i, J_i) of every composite body, in {i'} about its origin (J_i None without ``inertia``).

    params: each link's (m, ms, J) about its joint-frame origin (:mod:`.inertials`; by
    default the links as described, J°_i = ^C I_i + m_i (P_Cᵀ P_C 1 − P_C P_Cᵀ))."""

    n = chain.dof
    params = physical(chain) if params is None else params
    steps = parent_steps(chain)
    mu: list = [None] * n
    ms: list = [None] * n
    J: list = [None] * n
    for i in reversed(range(n)):  # one loop in, over the children
        J_i = sp.Matrix(params[i].origin_inertia) if inertia else None  # J°_i
        mu_i, ms_i, J_i = with_children(
            chain, pool, steps, i, params[i].m, sp.Matrix(params[i].first_moment), J_i, mu, ms, J
        )
        mu[i] = pool.quantity(mu_i, ("mu", i))
        ms[i] = pool.vector(ms_i, label=("ms", i))
        J[i] = _symmetric(pool, J_i, ("J", i)) if inertia else None
    return mu, ms, J


def with_children(
    chain: Chain, pool: Temporaries, steps, i: int, mu_i, ms_i: sp.Matrix, J_i: sp.Matrix | None, mu, ms, J
):
    """(μ, ms, J) of body i (the base −1 of a floating chain) and the composite bodies of its
    children joined to it (the sums of the module docstring); J_i None: masses and first moments only."""
    for c in chain.children(i):
        R, P = steps[c]
        Rms = pool.vector(R * ms[c])
        mu_i = mu_i + mu[c]
        ms_i = ms_i + Rms + mu[c] * P
        if J_i is not None:
            J_i = J_i + shifted_inertia(_rotated(chain.frames[c], J[c], pool), mu[c], P, Rms)
    return mu_i, ms_i, J_i


def mass_matrix(chain: Chain, pool: Temporaries, params=None) -> sp.Matrix:
    """M(Θ) (6.59–6.60) by the composite-rigid-body recursion, the drives' armature on the
    diagonal; symmetric by construction. params: as for :func:`composite_bodies`."""
    n = chain.dof
    mu, ms, J = composite_bodies(chain, pool, params)
    steps = parent_steps(chain)
    M = sp.zeros(n, n)
    for j in range(n):
        if chain.frames[j].revolute:
            nn, f = J[j] * _Z, cross(_Z, ms[j])
        else:
            nn, f = cross(ms[j], _Z), mu[j] * _Z
        M[j, j] = (nn[2] if chain.frames[j].revolute else f[2]) + chain.frames[j].armature  # + reflected rotor inertia
        k = j
        for i in reversed(chain.topology.ancestors(j)):  # inward to each ancestor: change of frame only (6.51-6.52)
            R, P = steps[k]
            f = pool.vector(R * f, label=("f_unit", i, j))
            nn = pool.vector(R * nn + cross(P, f), label=("n_unit", i, j))
            M[i, j] = M[j, i] = nn[2] if chain.frames[i].revolute else f[2]
            k = i
    return M


def gravity_terms(chain: Chain, pool: Temporaries, params=None, *, gravity=None) -> sp.Matrix:
    """G(Θ) (6.62) from the composite first moments and the gravity vector in each frame.
    params: as for :func:`composite_bodies`; gravity: the gravity vector in {0} (by default the
    chain's; a floating base's ^0g, :mod:`.floating`).

    Two savings, both exact:

    * when the gravity vector and every mass and first moment are numbers, g = k ĝ with k its
      largest component (in magnitude) and the masses and first moments scaled by k, so that
      ĝ has a unit component and no product by k is left in the code;
    * a joint may be held in the frame before its own rotation: with R = ^{i-1}_{i}R,
      (ms × Rᵀ g) · Ẑ = (R ms × g) · (R Ẑ), where R ms is the rotated first moment the composite
      recursion forms anyway and R Ẑ is a constant of the twist (g · Ẑ = g · R Ẑ likewise for a
      prismatic joint). Held so, the last joint never needs the gravity vector in the last
      frame. Each joint takes the form that, with the others', needs the fewest products
      (:func:`_cheapest`)."""

    n = chain.dof
    params = physical(chain) if params is None else params
    g = sp.Matrix(chain.gravity if gravity is None else gravity)
    k = _gravity_factor(g, params)
    if k != 1:
        g = g / k
        params = [Inertials(p.m * k, sp.ImmutableMatrix(p.first_moment * k), p.origin_inertia) for p in params]
    mu, ms, _ = composite_bodies(chain, pool, params, inertia=False)
    forms: list[tuple[sp.Expr, ...]] = []
    g0 = g
    gs: list[sp.Matrix] = []  # ^{i}g of each link
    for i, f in enumerate(chain.frames):  # ^{i}g = Rᵀ ^{p(i)}g, outward over the parents
        p_i = chain.parent(i)
        g = g0 if p_i < 0 else gs[p_i]
        R, _ = f.pose()
        axis = R * _Z  # Ẑ_i in {p(i)}
        if not f.revolute:
            forms.append((pool(-mu[i] * (g.T * axis)[0]),))
            gs.append(pool.vector(R.T * g))
            continue
        before = pool(-(cross(pool.vector(R * ms[i]), g).T * axis)[0]) if p_i >= 0 else None
        g = pool.vector(R.T * g)
        gs.append(g)
        own = pool(-(ms[i][0] * g[1] - ms[i][1] * g[0]))
        forms.append((own,) if before is None else (before, own))
    return sp.Matrix(_cheapest(forms, pool, n))


def _cheapest(forms: list[tuple[sp.Expr, ...]], pool: Temporaries, dof: int) -> list[sp.Expr]:
    """One expression per entry, chosen among its alternatives (the first preferred) so that
    the optimised program of all the entries costs the fewest multiplications, then additions:
    one entry at a time, each against the choice of the others, until nothing changes."""
    from ..optimize import build_program

    def cost(choice) -> tuple[int, int]:
        c = build_program([("G", choice)], dof, pool.definitions).ops()
        return c.mul, c.add

    choice = [f[0] for f in forms]
    if all(len(f) == 1 for f in forms):
        return choice
    best = cost(choice)
    for _ in range(2):
        changed = False
        for i, f in enumerate(forms):
            for e in f:
                if e is choice[i]:
                    continue
                trial = choice[:i] + [e] + choice[i + 1 :]
                c = cost(trial)
                if c < best:
                    choice, best, changed = trial, c, True
        if not changed:
            break
    return choice


def _gravity_factor(g: sp.Matrix, params) -> sp.Expr:
    """The largest component of g in magnitude when g, the masses and the first moments are
    all numbers (so that scaling them costs nothing at run time); 1 otherwise."""
    numbers = all(e.is_number for e in g) and all(
        sp.sympify(p.m).is_number and all(e.is_number for e in p.first_moment) for p in params
    )
    if not numbers or all(e == 0 for e in g):
        return sp.S.One
    return abs(max(g, key=lambda e: abs(float(e))))
