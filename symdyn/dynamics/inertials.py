"""Link inertial parameters about the joint-frame origins, and the base parameters.

The customized recursion (:mod:`symdyn.dynamics.customized`) and the composite-body
recursions (:mod:`symdyn.dynamics.composite`) take each link as ten numbers about the
origin of its joint frame {i'}, in the axes of {i'}:

    m,   ms = m·P_C (first moment, 3×1),   J = ^C I + m (P_Cᵀ P_C 1 − P_C P_Cᵀ)   (6.25)

:func:`physical` gives them for the links as described. :func:`base` gives an equivalent
set with as many zeros as the joints allow: the same τ(Θ, Θ̇, Θ̈) for every state, the
same M, V, G, B, C (the Lagrangian is the same up to a constant), but fewer non-zero
parameters and so fewer operations in generated code. They are the *base inertial
parameters* of identification (Khalil and Kleinfinger 1987; Gautier and Khalil 1990),
obtained in closed form by two kinds of rule:

**Grouping.** For a revolute joint j, a body with inertia diag(a, a, 0) about the origin of
{j'}, first moment (0, 0, c) and mass μ (a body symmetric about the joint axis through that
origin) has the same kinetic and potential energy whether it turns with link j or is fixed to
its parent link p(j) (link j−1 in a chain): its energy involves neither the rotation about Z
nor θ̇_j. So link j keeps

    XX − YY, XY, XZ, YZ, ZZ, MX, MY      (YY, MZ and m become 0)

and the body (a = YY_j, c = MZ_j, μ = m_j) joins link p(j) at the joint frame's pose (R, P)
in {p(j)'} by the parallel-axis theorem. For a prismatic joint j the link does not turn
relative to link p(j), so its rotational inertia about the origin (J with no mass and no first
moment, the same about every point) joins link p(j) and link j keeps m and ms. Joints are
visited from the tips inward, so groupings accumulate; what a joint on the base would pass to
the base is dropped (the base does not move).

**No effect.** Some parameters cannot change any joint torque:

* a link that has not turned relative to the base (no revolute joint up to it) only
  translates: only m acts (ms and J shift the energy by constants);
* a link whose angular velocity always lies along its own joint axis (every revolute joint
  up to it parallel to its axis): only ZZ, MX, MY act (XX, XY, XZ and YZ only give moments
  about axes that no joint up to it measures), and m for a prismatic joint (MZ only shifts
  its potential energy by a constant);
* such a link that also turns about one fixed line (all joints up to it revolute and
  coaxial) has an origin that does not move: MX and MY act only through gravity, so they
  are dropped when gravity is parallel to that line.

Every rule is exact and holds for numbers and symbols alike (a symbolic angle is simply
not recognised as a right angle, so fewer zeros follow). The tests compare the τ of both sets
at random states and the count of non-zero base parameters with the numerical rank of the
regressor (:mod:`symdyn.identification`).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from ..canonical import canonical
from ..kinematics.frames import Chain, JointFrame
from ..kinematics.transforms import position, rotation
from ..simplify import expansion_terms

__all__ = [
    "Inertials",
    "physical",
    "base",
    "floating_base",
    "floating_physical",
    "nonzero_count",
    "joint_pose",
    "shifted_inertia",
]


def shifted_inertia(J_rotated: sp.Matrix, m, P: sp.Matrix, ms: sp.Matrix) -> sp.Matrix:
    """Inertia about a point B from the inertia about A (already in B's axes, ``J_rotated``),
    the mass m and first moment ms about A, with P the position of A relative to B
    (parallel-axis theorem, 6.25, for a first moment that is not zero):
    J_B = J_A + m (PᵀP 1 − P Pᵀ) + 2 (P · ms) 1 − (P msᵀ + ms Pᵀ)."""
    eye = sp.eye(3)
    return J_rotated + m * ((P.T * P)[0] * eye - P * P.T) + 2 * (P.T * ms)[0] * eye - (P * ms.T + ms * P.T)


@dataclass(frozen=True)
class Inertials:
    """Link parameters about the origin of {i'}, in {i'}: mass m, first moment m·P_C (3×1),
    inertia tensor about the origin (origin_inertia, 3×3, symmetric; J° in the recursions)."""

    m: sp.Expr
    first_moment: sp.ImmutableMatrix
    origin_inertia: sp.ImmutableMatrix

    def values(self) -> tuple[sp.Expr, ...]:
        """(m, MX, MY, MZ, XX, XY, XZ, YY, YZ, ZZ): the ten parameters in regressor order."""
        J = self.origin_inertia
        return (self.m, *self.first_moment, J[0, 0], J[0, 1], J[0, 2], J[1, 1], J[1, 2], J[2, 2])


def _number(e: sp.Expr) -> sp.Expr:
    """A constant: exact when rational, else a 30-digit float (cos 0.3 products would otherwise
    grow with every grouping step; the code generators fold constants to doubles anyway)."""
    e = sp.expand(e) if not e.is_Atom else e
    if e.is_Rational or e.is_Float:
        return e
    return sp.Float(sp.N(e, 30), 30)


#: parameter expressions whose expansion would have more terms than this are left as they are
EXPAND_TERMS = 200


def _tidy(e) -> sp.Expr:
    """Numbers folded; small parameter expressions expanded and their common factors taken out
    (l1 m1 + l1 m2 → l1 (m1 + m2)), so that grouping costs no extra products at run time;
    larger ones (a description may write (a + b)**20) are left unexpanded."""
    e = sp.sympify(e)
    if e.is_number:
        return _number(e)
    if expansion_terms(e) > EXPAND_TERMS:
        return canonical(e)
    return canonical(sp.factor_terms(sp.expand(e)))


def _make(m, ms, J) -> Inertials:
    return Inertials(_tidy(m), sp.ImmutableMatrix(ms).applyfunc(_tidy), sp.ImmutableMatrix(J).applyfunc(_tidy))


def physical(chain: Chain) -> tuple[Inertials, ...]:
    """The links as described: m, ms = m P_C, J = ^C I + m (P_Cᵀ P_C 1 − P_C P_Cᵀ) (6.25)."""
    out = []
    for f in chain.frames:
        m, c = f.mass, sp.Matrix(f.com)
        out.append(_make(m, m * c, shifted_inertia(sp.Matrix(f.inertia), m, c, sp.zeros(3, 1))))
    return tuple(out)


def joint_pose(frame: JointFrame) -> tuple[sp.Matrix, sp.Matrix]:
    """(R, P) of {i'} in its parent's {p(i)'} at q_i = 0, except that a revolute joint's rotation about Z is
    left out (R = pre_R): what is symmetric about the joint axis does not see it."""
    pre_R, pre_p = rotation(frame.pre), position(frame.pre)
    if frame.revolute:
        return pre_R, pre_R[:, 2] * frame.d + pre_p
    c, s = sp.cos(frame.theta), sp.sin(frame.theta)
    return pre_R * sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]]), pre_R[:, 2] * frame.d + pre_p


def _is_zero(e) -> bool:
    e = sp.sympify(e)
    if e.is_number or expansion_terms(e) <= EXPAND_TERMS:
        return sp.expand(e) == 0
    return e == 0


def _along_z(v: sp.MatrixBase) -> bool:
    """v is parallel to Z (its x and y components are identically zero)."""
    return _is_zero(v[0]) and _is_zero(v[1])


def base(chain: Chain) -> tuple[Inertials, ...]:
    """Base inertial parameters in closed form (grouping and no-effect rules of the module
    docstring): an equivalent parameter set with the fewest non-zero entries these rules give."""
    links = [[p.m, sp.Matrix(p.first_moment), sp.Matrix(p.origin_inertia)] for p in physical(chain)]
    _group(chain, links, None)
    # no effect, from the base outward: each link's state from its parent's (the joints up to it)
    #   turned: a revolute joint up to this link; fixed_axis: every revolute joint so far parallel
    #   to this link's Z; coaxial: every joint so far revolute and on one line; gravity in {j'}
    #   up to the rotation about Z
    states: list[tuple[bool, bool, bool, sp.Matrix]] = []
    for j, frame in enumerate(chain.frames):
        p_j = chain.parent(j)
        turned, fixed_axis, coaxial, gravity = (False, True, True, sp.Matrix(chain.gravity)) if p_j < 0 else states[p_j]
        pre_R = rotation(frame.pre)
        if p_j >= 0:
            if not _along_z(pre_R[:, 2]):
                fixed_axis = False
            if not _along_z(pre_R[:, 2] * frame.d + position(frame.pre)):
                coaxial = False
        gravity = pre_R.T * gravity  # gravity in {j'} up to the rotation about Z
        if frame.revolute:
            if not turned:  # this joint's axis starts the fixed-axis test
                fixed_axis = True
            turned = True
        else:
            coaxial = False
        m, ms, J = links[j]
        if not turned:
            links[j] = [m, sp.zeros(3, 1), sp.zeros(3, 3)]
        elif fixed_axis and not frame.revolute:  # J went inward; MZ only moves the energy by a constant
            links[j] = [m, sp.Matrix([ms[0], ms[1], 0]), sp.zeros(3, 3)]
        elif fixed_axis:
            keep_ms = not (coaxial and _along_z(gravity))
            links[j] = [m, sp.Matrix([ms[0], ms[1], 0]) if keep_ms else sp.zeros(3, 1), sp.diag(0, 0, J[2, 2])]
        states.append((turned, fixed_axis, coaxial, gravity))
    return tuple(_make(*p) for p in links)


def floating_physical(chain: Chain) -> Inertials:
    """The floating base body as described, about the origin of {0} (6.25)."""
    b = chain.floating
    c = sp.Matrix(b.com)
    return _make(b.mass, b.mass * c, shifted_inertia(sp.Matrix(b.inertia), b.mass, c, sp.zeros(3, 1)))


def floating_base(chain: Chain) -> tuple[Inertials, tuple[Inertials, ...]]:
    """(base body, links) base parameters of a floating-base chain: the grouping rule only, what a
    joint on the base passes going to the base body (which moves). No "no effect" rule holds: every
    link moves with the base's six degrees of freedom."""
    r = floating_physical(chain)
    root = [r.m, sp.Matrix(r.first_moment), sp.Matrix(r.origin_inertia)]
    links = [[p.m, sp.Matrix(p.first_moment), sp.Matrix(p.origin_inertia)] for p in physical(chain)]
    _group(chain, links, root)
    return _make(*root), tuple(_make(*p) for p in links)


def _group(chain: Chain, links: list, root: list | None) -> None:
    """The grouping rule (module docstring), from the tips inward, each link into its parent (into
    ``root``, the floating base body, for a link on the base; dropped on a fixed base, which does
    not move)."""
    for j in reversed(range(chain.dof)):
        frame = chain.frames[j]
        m, ms, J = links[j]
        if frame.revolute:
            mu, ms_s, Js = m, sp.Matrix([0, 0, ms[2]]), sp.diag(J[1, 1], J[1, 1], 0)
            links[j] = [sp.S.Zero, sp.Matrix([ms[0], ms[1], 0]), J - Js]
        else:
            mu, ms_s, Js = sp.S.Zero, sp.zeros(3, 1), J
            links[j] = [m, ms, sp.zeros(3, 3)]
        p_j = chain.parent(j)
        sink = links[p_j] if p_j >= 0 else root
        if sink is not None:
            R, P = joint_pose(frame)
            Rms = R * ms_s
            sink[0] = _tidy(sink[0] + mu)
            sink[1] = (sink[1] + Rms + mu * P).applyfunc(_tidy)
            sink[2] = (sink[2] + shifted_inertia(R * Js * R.T, mu, P, Rms)).applyfunc(_tidy)


def nonzero_count(params: tuple[Inertials, ...]) -> int:
    """How many of the 10n parameters are not identically zero."""
    return sum(1 for p in params for v in p.values() if not _is_zero(v))
