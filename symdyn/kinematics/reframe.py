"""The same chain in other joint frames: modified DH frames (Khalil–Kleinfinger) for any chain.

A joint frame {i'} moves with link i and has its Z axis on joint i; it may still be turned
about that axis and slid along it, E_i = Rz(φ_i) Tz(δ_i), without changing the robot: E_i
commutes with the joint's motion Rz(θ_i + q_i) Tz(d_i), so the chain in the frames
{i''} = {i'} E_i has

    pre''_i = E_{p(i)}⁻¹ pre_i,   θ''_i = θ_i + φ_i,   d''_i = d_i + δ_i,
    post''_i = E_i⁻¹ post_i,      P''_Ci = E_i⁻¹ P_Ci,  I''_Ci = Rz(−φ_i) I_Ci Rz(φ_i),

with p(i) the parent of link i (i − 1 in a chain), {0} (and so gravity and the base-frame
outputs) and the tool frame unchanged (E_n = 1; operational frames on link i gain E_i⁻¹).
Choosing X_i along the common normal from joint axis i to the axis of its one child c, and the
origin of {i''} at its foot on axis i, makes that step Craig's modified-DH step (3.6)

    pre''_c = Rx(α_i) Tx(a_i),

(a link with no child, or with several, as a hand's palm, keeps its frame: E_i = 1),

two numbers and a rotation about X instead of a general placement: URDF files place their
link frames wherever the CAD model had them (offsets along parallel axes, frames turned
about the joint axis), which costs operations in every product of the recursion. For
parallel axes the normal is not unique; its foot is taken where frame i+1's origin projects
onto axis i; for axes within 1e-6 rad of parallel (but not parallel) the foot is
ill-conditioned and the frame keeps its placement. The angles found are then made exact where they are right angles
(:mod:`.structure`), and with a tolerance above 0 computed lengths below 1e-14 m (rounding) are 0.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import sympy as sp

from .frames import Chain, JointFrame
from .structure import Recovery, Structure
from .transforms import position, rot_x, rot_z, rotation, trans

__all__ = ["modified_dh_frames"]

#: computed lengths below this (m) are rounding of the frame computation (with a tolerance > 0)
LENGTH_EPS = 1e-14
#: |sin| of the angle between two joint axes below this: parallel
PARALLEL_EPS = 1e-12
#: ... and below this but not parallel: the common normal's foot is too far to use
NEAR_PARALLEL = 1e-6


def _floats(m) -> np.ndarray | None:
    try:
        return np.array(sp.Matrix(m).evalf(20).tolist(), dtype=float)
    except (TypeError, ValueError):
        return None


def _number(x: float) -> sp.Expr:
    """A computed length or angle as an exact decimal of its double (0 below rounding)."""
    return sp.S.Zero if x == 0 else sp.Rational(repr(float(x)))


@dataclasses.dataclass(frozen=True)
class _Moves:
    """The frame changes E_i = Rz(φ_i) Tz(δ_i): the angles φ_i (exact where right angles), the
    slides δ_i, the inverses E_i⁻¹, and which frames are placed on the common normal to their
    one child's axis."""

    phis: list[sp.Expr]
    delta: list[float]
    inverses: list[sp.Matrix]
    normal_form: list[bool]


def modified_dh_frames(chain: Chain, tolerance: float) -> Chain | None:
    """``chain`` in modified-DH joint frames (see the module docstring), or None when its
    geometry is not numeric (a length or angle given by a runtime or symbolic parameter)."""
    steps = _numeric_steps(chain.frames)
    if steps is None:
        return None
    rec = Recovery(tolerance)
    eps = LENGTH_EPS if tolerance > 0 else 0.0
    moves = _moves(chain, steps, rec, eps)
    out = []
    for i, f in enumerate(chain.frames):
        step = _step(f, i, chain.parent(i), moves, rec, eps)
        if step is None:  # pragma: no cover - the frames found make every step Rx(α) Tx(a)
            return None
        out.append(_moved_frame(f, *step, moves.inverses[i]))
    found = rec.result()
    structure = Structure(chain.structure.tolerance, chain.structure.snaps + found.snaps)
    operational = tuple(  # fixed to link i: E_i⁻¹ as its post (the base is not moved)
        dataclasses.replace(
            o,
            placement=sp.ImmutableMatrix(
                (moves.inverses[o.link] if o.link >= 0 else sp.eye(4)) * sp.Matrix(o.placement)
            ),
        )
        for o in chain.operational
    )
    return Chain(
        name=chain.name,
        convention=chain.convention,
        frames=tuple(out),
        tool=chain.tool,
        gravity=chain.gravity,
        structure=structure,
        placement="modified_dh",
        topology=chain.topology,
        has_tool=chain.has_tool,
        operational=operational,
        floating=chain.floating,
    )


def _numeric_steps(frames) -> list[np.ndarray] | None:
    """Every frame's pre as numbers, or None when a pre, theta or d is not numeric."""
    steps = []
    for f in frames:
        pre = _floats(f.pre)
        if pre is None or not (f.theta.is_number and f.d.is_number):
            return None
        steps.append(pre)
    return steps


def _moves(chain: Chain, steps: list[np.ndarray], rec: Recovery, eps: float) -> _Moves:
    """E_i of every frame with one child: X_i along the common normal to the child's axis, the
    origin at its foot on axis i (:func:`_normal_offset`); E_i = 1 for the others."""
    n = chain.dof
    phi = [0.0] * n
    delta = [0.0] * n
    normal_form = [False] * n  # frame i is placed on the common normal to its one child's axis
    for i in range(n):  # frame i from its axis and its one child's (0-based)
        kids = chain.children(i)
        if len(kids) != 1:
            continue
        offset = _normal_offset(steps[kids[0]], float(chain.frames[kids[0]].d), eps)
        if offset is None:
            continue  # nearly parallel axes: the normal's foot is ill-conditioned; this frame stays
        normal_form[i] = True
        phi[i], delta[i] = offset
    phis = [_angle(rec, phi[i], f"frame {i + 1} x axis") for i in range(n)]
    inverses = [trans(0, 0, -_number(delta[i])) * rot_z(-phis[i]) for i in range(n)]  # E_i⁻¹
    return _Moves(phis=phis, delta=delta, inverses=inverses, normal_form=normal_form)


def _normal_offset(step: np.ndarray, d_child: float, eps: float) -> tuple[float, float] | None:
    """(φ, δ) of a frame whose one child's pre is ``step``: the turn about Z putting X on the
    common normal to the child's axis and the slide along Z to its foot (parallel axes: towards
    the child frame's origin); None for axes nearly parallel but not parallel."""
    R, p = step[:3, :3], step[:3, 3]
    u = R[:, 2]  # the child's axis in frame i'
    P = p + u * d_child  # origin of frame (i+1)' at q = 0
    normal = np.cross([0.0, 0.0, 1.0], u)
    sine = float(np.linalg.norm(normal))
    if 0 < sine < NEAR_PARALLEL and not sine < PARALLEL_EPS:
        return None
    if sine < PARALLEL_EPS:
        return (math.atan2(P[1], P[0]) if math.hypot(P[0], P[1]) > eps else 0.0), P[2]
    phi = math.atan2(normal[1], normal[0])
    c, s = math.cos(phi), math.sin(phi)
    up = np.array([c * u[0] + s * u[1], -s * u[0] + c * u[1], u[2]])  # Rz(-phi) u, up[0] = 0
    Pp = np.array([c * P[0] + s * P[1], -s * P[0] + c * P[1], P[2]])
    along = Pp[1] / up[1]  # slide along the child's axis to the foot of the normal
    return phi, Pp[2] - along * up[2]


def _step(f: JointFrame, i: int, par: int, moves: _Moves, rec: Recovery, eps: float):
    """(pre, theta, d) of frame i in the new frames: E_{p(i)}⁻¹ pre_i and the offsets moved by
    E_i; after a frame on the common normal, Craig's modified-DH step Rx(α) Tx(a) (3.6), its
    Rz(θ0) Tz(s) merged into the joint's offsets (None if it is not one)."""
    E_prev_inv = moves.inverses[par] if par >= 0 else sp.eye(4)  # the base is not moved
    if par < 0 or not moves.normal_form[par]:
        return E_prev_inv * sp.Matrix(f.pre), f.theta + moves.phis[i], f.d + _number(moves.delta[i])
    # E_{i-1}⁻¹ pre_i, written Rx(α) Tx(a) · Rz(θ0) Tz(s), the last two merged into the joint's offsets
    M = _floats(E_prev_inv * sp.Matrix(f.pre))
    Rm, pm = M[:3, :3], M[:3, 3]
    alpha = math.atan2(-Rm[1, 2], Rm[2, 2])
    Rx_t = np.array([[1, 0, 0], [0, math.cos(alpha), math.sin(alpha)], [0, -math.sin(alpha), math.cos(alpha)]])
    Rz0 = Rx_t @ Rm  # a rotation about Z
    theta0 = math.atan2(Rz0[1, 0], Rz0[0, 0])
    u = Rm[:, 2]
    # pm = (a, 0, 0) + s u; u = (0, -sin α, cos α)
    s = pm[2] * u[2] + pm[1] * u[1]
    a = pm[0]
    rest = pm - np.array([a, 0.0, 0.0]) - s * u
    if np.abs(rest).max() > 1e-9 * max(1.0, np.abs(pm).max()):  # pragma: no cover - the frames above make it (a, 0, 0)
        return None
    a_exact = sp.S.Zero if abs(a) <= eps else _number(a)
    alpha_exact = _angle(rec, alpha, f"frame {i + 1} alpha")
    pre = rot_x(alpha_exact) * trans(a_exact, 0, 0)
    theta = f.theta + _angle(rec, theta0, f"frame {i + 1} theta") + moves.phis[i]
    s_total = s + moves.delta[i]
    d = f.d + (sp.S.Zero if abs(s_total) <= eps else _number(s_total))
    return pre, theta, d


def _moved_frame(f: JointFrame, pre, theta, d, E_inv: sp.Matrix) -> JointFrame:
    """Frame i moved to {i''} = {i'} E_i: its new pre and offsets, post''_i = E_i⁻¹ post_i, the
    centre of mass E_i⁻¹ P_Ci and the inertia Rz(−φ_i) I_Ci Rz(φ_i)."""
    Rinv = rotation(E_inv)
    com = Rinv * sp.Matrix(f.com) + position(E_inv)
    inertia = Rinv * sp.Matrix(f.inertia) * Rinv.T
    return JointFrame(
        index=f.index,
        joint=f.joint,
        pre=sp.ImmutableMatrix(pre),
        theta=sp.sympify(theta),
        d=sp.sympify(d),
        post=sp.ImmutableMatrix(E_inv * sp.Matrix(f.post)),
        mass=f.mass,
        com=sp.ImmutableMatrix(com.applyfunc(sp.expand)),
        inertia=sp.ImmutableMatrix(inertia.applyfunc(sp.expand)),
        viscous=f.viscous,
        coulomb=f.coulomb,
        coulomb_negative=f.coulomb_negative,
        armature=f.armature,
    )


def _angle(rec: Recovery, x: float, where: str) -> sp.Expr:
    """A computed angle: a right angle when it is one to rounding (then exact), else its decimal."""
    if x == 0:
        return sp.S.Zero
    return rec.angle(_number(x), where)
