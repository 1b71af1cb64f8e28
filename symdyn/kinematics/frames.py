"""Joint frames: one normal form of a serial chain for every convention.

The dynamics algorithms run in *joint frames* {i'} that move with link i and
have their Z axis along joint i, so that Craig's recursion (6.45–6.53) applies
unchanged whatever the description's convention:

* modified DH (Craig 3.4): {i'} is the link frame {i};
  T_{(i-1)',i'} = Rx(alpha_{i-1}) Tx(a_{i-1}) · Rz(theta_i) Tz(d_i).
* standard DH: {i'} = {i-1} Rz(theta_i) Tz(d_i) (joint i moves about z_{i-1})
  and the link frame is {i} = {i'} Tx(a_i) Rx(alpha_i) ("post" offset), so
  T_{(i-1)',i'} = Tx(a_{i-1}) Rx(alpha_{i-1}) · Rz(theta_i) Tz(d_i).
* urdf: the joint frame is the link's <origin> in the parent link frame,
  turned by a constant rotation A that takes Z onto the joint axis; the link
  frame is {i} = {i'} Aᵀ, so that {i} = {i-1} · origin · Rot(axis, q).

In a tree "previous" is the parent: pre is given from the parent's joint frame (modified DH
adds Khalil–Kleinfinger's Rz(gamma) Tz(b) in front, so that siblings can be placed apart).
Each link's centre of mass and inertia tensor are re-expressed in {i'}.
The joint variable is added to theta (revolute) or d (prismatic).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import sympy as sp

from .. import symbols as S
from ..model import Robot
from .structure import DEFAULT_TOLERANCE, Recovery, Structure
from .topology import BASE, Topology
from .transforms import align_z, dh_transform, homogeneous, origin, position, rot_x, rot_z, rotation, trans

__all__ = ["JointFrame", "OperationalFrame", "FloatingBody", "Chain", "chain_of", "TOOL_FRAME"]

#: the name of a chain's one operational frame when the description declares none
TOOL_FRAME = "tool"


@dataclass(frozen=True)
class JointFrame:
    """Joint i (1-based) in its joint frame {i'}.

    pre: constant 4×4 transform from the parent's joint frame {p(i)'} (the base {0} for a link on
        the base) to the frame before the joint motion.
    theta, d: constant offsets; the motion is Rz(theta [+ q]) Tz(d [+ q]).
    post: constant 4×4 transform from {i'} to the link frame {i}.
    mass, com (3×1 in {i'}), inertia (3×3 tensor about the com, axes of {i'}).
    viscous, coulomb, coulomb_negative: friction (6.110–6.112; Coulomb level for qd > 0 and
    for qd < 0); armature: reflected rotor inertia (τ_i += armature·q̈_i).
    """

    index: int
    joint: str
    pre: sp.ImmutableMatrix
    theta: sp.Expr
    d: sp.Expr
    post: sp.ImmutableMatrix
    mass: sp.Expr
    com: sp.ImmutableMatrix
    inertia: sp.ImmutableMatrix
    viscous: sp.Expr
    coulomb: sp.Expr
    coulomb_negative: sp.Expr = sp.S.Zero
    armature: sp.Expr = sp.S.Zero

    @property
    def revolute(self) -> bool:
        return self.joint == "revolute"

    @property
    def q(self) -> sp.Symbol:
        return S.q(self.index)

    @property
    def angle(self) -> sp.Expr:
        """The rotation about Z of the joint motion (theta + q for a revolute joint)."""
        return self.theta + self.q if self.revolute else self.theta

    @property
    def offset(self) -> sp.Expr:
        """The translation along Z of the joint motion (d + q for a prismatic joint)."""
        return self.d if self.revolute else self.d + self.q

    def step(self) -> sp.Matrix:
        """T_{p(i)', i'}(q_i): the joint frame in its parent's (4×4)."""
        return sp.Matrix(self.pre) * rot_z(self.angle) * trans(0, 0, self.offset)

    def pose(self) -> tuple[sp.Matrix, sp.Matrix]:
        """(R, p) of :meth:`step` built without a 4×4 product: R = pre_R Rz, p = pre_R (0,0,offset) + pre_p."""
        pre_R = rotation(self.pre)
        c, s = sp.cos(self.angle), sp.sin(self.angle)
        Rz = sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        R = pre_R * Rz
        p = pre_R[:, 2] * self.offset + position(self.pre)
        return R, p


@dataclass(frozen=True)
class OperationalFrame:
    """A frame fixed to link ``link`` (0-based): ``placement`` is its constant 4×4 pose in the
    joint frame {link'}."""

    name: str
    link: int
    placement: sp.ImmutableMatrix


@dataclass(frozen=True)
class FloatingBody:
    """The floating base body of a chain in frame {0}: mass, com (3×1), inertia (3×3 about the com)."""

    name: str
    mass: sp.Expr
    com: sp.ImmutableMatrix
    inertia: sp.ImmutableMatrix


@dataclass(frozen=True)
class Chain:
    """A robot (a chain or a tree) in joint-frame form, ready for the dynamics algorithms.

    frames: the n joint frames; topology: each link's parent (:mod:`.topology`); tool: 4×4 tool
    frame in {n'} (the last link's joint frame); has_tool: the robot has a tool frame (every
    chain; a tree when its description sets ``tool``); operational: the frames of the frame
    functions (the description's ``frames``, else the tool of a chain); gravity: 3×1 in {0};
    structure: the numbers taken as exact right angles and unit axes (:mod:`.structure`);
    placement: where the joint frames sit: "description" (the description's own frames) or
    "modified_dh" (moved onto the common normals, :mod:`.reframe`); floating: the floating base
    body (None: a fixed base), whose frame is {0}: the joints' symbols are then q8.. and
    the rates qd7.. (after the free-flyer's, :class:`symdyn.model.FloatingBase`).
    """

    name: str
    convention: str
    frames: tuple[JointFrame, ...]
    tool: sp.ImmutableMatrix
    gravity: sp.ImmutableMatrix
    structure: Structure = Structure()
    placement: str = "description"
    topology: Topology | None = None
    has_tool: bool = True
    operational: tuple[OperationalFrame, ...] = ()
    floating: FloatingBody | None = None

    def __post_init__(self):
        if self.topology is None:
            object.__setattr__(self, "topology", Topology.serial(len(self.frames)))

    @property
    def dof(self) -> int:
        """The joints (the frames)."""
        return len(self.frames)

    @property
    def nv(self) -> int:
        """Velocity entries: 6 + dof on a floating base, else dof."""
        return self.dof + (6 if self.floating is not None else 0)

    @property
    def nq(self) -> int:
        """Configuration entries: 7 + dof on a floating base, else dof."""
        return self.dof + (7 if self.floating is not None else 0)

    def parent(self, i: int) -> int:
        """Link i's parent (0-based, −1 for the base)."""
        return self.topology.parents[i]

    def children(self, i: int) -> tuple[int, ...]:
        return self.topology.children(i)

    def joint_transforms(self, pool=None) -> list[sp.Matrix]:
        """^0T_{i'} of every joint frame, out over the parents (with ``pool``, each product's
        entries become pooled temporaries)."""
        out: list[sp.Matrix] = []
        for i, f in enumerate(self.frames):
            p = self.parent(i)
            T = f.step() if p == BASE else out[p] * f.step()
            out.append(T.applyfunc(pool) if pool is not None else T)
        return out


def _immutable(m) -> sp.ImmutableMatrix:
    return sp.ImmutableMatrix(m)


def exact_origin(rec: Recovery, xyz, rpy, where: str) -> sp.Matrix:
    """A URDF origin (4×4) with its angles, and then its rotation, made exact where they are
    within the tolerance of right angles and axis-aligned rotations."""
    T = origin(xyz, [rec.angle(a, f"{where}.rpy[{k}]") for k, a in enumerate(rpy)])
    return homogeneous(rec.rotation(rotation(T), f"{where}.rpy"), position(T))


@dataclass(frozen=True)
class _Values:
    """The parameter values substituted into a description's numbers (none: every parameter kept symbolic)."""

    subs: dict

    def __call__(self, e) -> sp.Expr:
        """A number or expression of the description, with the values substituted."""
        return sp.sympify(e).xreplace(self.subs) if self.subs else sp.sympify(e)

    def matrix(self, m):
        """A matrix of the description, with the values substituted."""
        return m.xreplace(self.subs) if self.subs else m


@dataclass(frozen=True)
class _Placement:
    """Where a joint frame {i'} sits: pre (from the parent's joint frame to the frame before the
    joint motion), post (from {i'} to the link frame {i}) and the motion's constant offsets."""

    pre: sp.Matrix
    post: sp.Matrix
    theta: sp.Expr
    d: sp.Expr


def chain_of(
    robot: Robot, values: Mapping[sp.Symbol, sp.Expr] | None = None, *, tolerance: float = DEFAULT_TOLERANCE
) -> Chain:
    """The joint-frame form of a robot, with ``values`` substituted.

    values: parameter substitution, by default the robot's constant parameters
        (folded, as in generated code); pass ``{}`` to keep every parameter symbolic.
    tolerance: numeric angles within this many radians of a multiple of π/2, axis components
        within it of 0 or ±1 and rotations within it of a signed permutation are taken as
        exact (:mod:`.structure`); 0 takes every number as given.
    """
    v = _Values(robot.constants() if values is None else dict(values))
    rec = Recovery(tolerance)
    offset = robot.nq - robot.dof  # a floating base's joints are q8, q9, ...
    topology = Topology(robot.parents)
    frames: list[JointFrame] = []
    posts: list[sp.Matrix] = []
    for i, link in enumerate(robot.links):
        parent = topology.parent(i)
        prev_post = posts[parent] if parent != BASE else sp.eye(4)
        placement = _placement(robot.convention, link, f"links[{i}]", prev_post, rec, v)
        frames.append(_joint_frame(link, link.index + offset, placement, v))
        posts.append(placement.post)
    tool = _tool_frame(robot, frames, rec, v)
    has_tool = (robot.tool is not None or topology.is_serial) and robot.base is None  # a floating base: frames only
    operational = _operational_frames(robot, frames, tool, has_tool, rec, v)
    floating = None
    if robot.base is not None:
        b = robot.base
        floating = FloatingBody(b.name, v(b.mass), _immutable(v.matrix(b.com)), _immutable(v.matrix(b.inertia)))
    return Chain(
        floating=floating,
        name=robot.name,
        convention=robot.convention,
        frames=tuple(frames),
        tool=_immutable(tool),
        gravity=_immutable(v.matrix(robot.gravity)),
        structure=rec.result(),
        topology=topology,
        has_tool=has_tool,
        operational=operational,
    )


def _placement(convention: str, link, where: str, prev_post: sp.Matrix, rec: Recovery, v: _Values) -> _Placement:
    """A link's joint frame by its convention (see the module docstring): urdf, the <origin>
    turned by A (Z onto the axis); modified DH, Rx(alpha) Tx(a) (Khalil-Kleinfinger's Rz(gamma)
    Tz(b) first); standard DH, the parent's post offset, then Tx(a) Rx(alpha) after the joint."""
    if convention == "urdf":
        A = align_z(rec.axis([v(c) for c in link.axis], f"{where}.axis"))
        origin_ = exact_origin(rec, [v(c) for c in link.origin.xyz], [v(c) for c in link.origin.rpy], f"{where}.origin")
        return _Placement(prev_post * origin_ * A, A.T, sp.S.Zero, sp.S.Zero)
    if convention not in ("modified_dh", "standard_dh"):  # pragma: no cover - the loader admits the conventions above
        raise ValueError(f"unsupported convention {convention!r}")
    dh = link.dh
    alpha, a, d = rec.angle(v(dh.alpha), f"{where}.alpha"), v(dh.a), v(dh.d)
    theta = rec.angle(v(dh.theta), f"{where}.theta")
    if convention == "standard_dh":
        return _Placement(prev_post, trans(a, 0, 0) * rot_x(alpha), theta, d)
    pre = rot_x(alpha) * trans(a, 0, 0)
    if dh.gamma != 0 or dh.b != 0:  # Khalil-Kleinfinger: Rz(gamma) Tz(b) first
        pre = rot_z(rec.angle(v(dh.gamma), f"{where}.gamma")) * trans(0, 0, v(dh.b)) * pre
    return _Placement(pre, sp.eye(4), theta, d)


def _joint_frame(link, index: int, placement: _Placement, v: _Values) -> JointFrame:
    """Joint ``index`` in its joint frame {i'}: the placement, and the link's mass, centre of mass
    and inertia re-expressed in {i'} (through post), friction and armature."""
    post = placement.post
    Rp, tp = rotation(post), position(post)
    com = Rp * v.matrix(link.com) + tp
    inertia = Rp * v.matrix(link.inertia) * Rp.T
    return JointFrame(
        index=index,
        joint=link.joint,
        pre=_immutable(placement.pre),
        theta=placement.theta,
        d=placement.d,
        post=_immutable(post),
        mass=v(link.mass),
        com=_immutable(com),
        inertia=_immutable(inertia.applyfunc(sp.expand)),
        viscous=v(link.friction.viscous),
        coulomb=v(link.friction.coulomb),
        coulomb_negative=v(link.friction.negative),
        armature=v(link.armature),
    )


def _tool_frame(robot: Robot, frames: list[JointFrame], rec: Recovery, v: _Values) -> sp.Matrix:
    """The tool frame in the last link's joint frame {n'}: the description's tool (an origin, or
    a DH step) after the last link frame (the identity without one)."""
    if robot.tool is not None and robot.tool.origin is not None:
        o = robot.tool.origin
        tool_dh = exact_origin(rec, [v(c) for c in o.xyz], [v(c) for c in o.rpy], "tool")
    elif robot.tool is not None:
        t = robot.tool.dh
        tool_dh = dh_transform(robot.convention)(
            rec.angle(v(t.alpha), "tool.alpha"), v(t.a), v(t.d), rec.angle(v(t.theta), "tool.theta")
        )
    else:
        tool_dh = sp.eye(4)
    return frames[-1].post * tool_dh if robot.dof else tool_dh


def _operational_frames(
    robot: Robot, frames: list[JointFrame], tool: sp.Matrix, has_tool: bool, rec: Recovery, v: _Values
) -> tuple[OperationalFrame, ...]:
    """The frames of the frame functions: the description's ``frames``, each placed in its
    link's joint frame, else the tool of a robot that has one."""
    operational = []
    for j, fr in enumerate(robot.frames):
        link_frame = sp.Matrix(frames[fr.link].post if fr.link >= 0 else sp.eye(4))
        placement = link_frame * exact_origin(
            rec, [v(c) for c in fr.origin.xyz], [v(c) for c in fr.origin.rpy], f"frames[{j}].origin"
        )
        operational.append(OperationalFrame(fr.name, fr.link, _immutable(placement)))
    if not operational and has_tool:
        operational.append(OperationalFrame(TOOL_FRAME, robot.dof - 1, _immutable(tool)))
    return tuple(operational)
