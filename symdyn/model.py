"""The robot model: frozen data read from a description, separate from results.

Every quantity is a sympy expression over the declared parameter symbols
(see :mod:`symdyn.symbols`); angles are in radians whatever the file's unit.
Constant parameters are *not* substituted here: the model keeps the general
form (for LaTeX), and :meth:`Robot.constants` gives the values to fold in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Mapping, get_args

import sympy as sp

from . import symbols as S
from .errors import SymdynWarning

__all__ = [
    "Parameter",
    "DH",
    "Origin",
    "Limits",
    "Friction",
    "Link",
    "Mimic",
    "Frame",
    "Tool",
    "Task",
    "FloatingBase",
    "Robot",
    "JOINT_TYPES",
    "CONVENTIONS",
    "TASK_COMPONENTS",
    "JointType",
    "Convention",
    "FREE_FLYER_NQ",
    "FREE_FLYER_NV",
]

#: a joint's type
JointType = Literal["revolute", "prismatic"]
#: how a description places the link frames: Craig's modified DH, standard DH, or URDF origins and axes
Convention = Literal["modified_dh", "standard_dh", "urdf"]
JOINT_TYPES: tuple[JointType, ...] = get_args(JointType)
CONVENTIONS: tuple[Convention, ...] = get_args(Convention)
TASK_COMPONENTS = ("vx", "vy", "vz", "wx", "wy", "wz")
#: a parameter folded into the code as a number, a field of the parameter struct, or a symbol without a value
ParameterKind = Literal["constant", "runtime", "symbolic"]
PARAMETER_KINDS: tuple[ParameterKind, ...] = get_args(ParameterKind)


@dataclass(frozen=True)
class Parameter:
    """A declared parameter.

    kind:
        ``constant``: has a value that is folded into generated code;
        ``runtime``: a field of the generated params struct, with a default value;
        ``symbolic``: no value; a params field without default, a symbol in LaTeX.
    value: exact sympy number (None for symbolic parameters).
    """

    name: str
    kind: ParameterKind
    value: sp.Expr | None = None

    @property
    def symbol(self) -> sp.Symbol:
        return S.parameter(self.name)

    @property
    def default(self) -> float | None:
        """The value as a float (None for symbolic parameters)."""
        return None if self.value is None else float(self.value)


@dataclass(frozen=True)
class DH:
    """One Denavit–Hartenberg row (radians, lengths).

    modified_dh (Craig 3.4): alpha_{i-1}, a_{i-1}, d_i, theta_i,
        T = Rx(alpha) Tx(a) Rz(theta) Tz(d);
    standard_dh: alpha_i, a_i, d_i, theta_i, T = Rz(theta) Tz(d) Tx(a) Rx(alpha).
    In a tree "previous" is the parent link's frame.
    For a joint row theta (revolute) or d (prismatic) is the constant offset
    to which the joint variable is added.
    """

    alpha: sp.Expr = sp.S.Zero
    a: sp.Expr = sp.S.Zero
    d: sp.Expr = sp.S.Zero
    theta: sp.Expr = sp.S.Zero
    #: Khalil–Kleinfinger's extra pair of a tree (modified DH only): the joint frame is placed from
    #: its parent's frame by Rz(gamma) Tz(b) Rx(alpha) Tx(a) Rz(theta) Tz(d) (0, 0 for a chain)
    gamma: sp.Expr = sp.S.Zero
    b: sp.Expr = sp.S.Zero


@dataclass(frozen=True)
class Origin:
    """A frame relative to another, URDF style: translation xyz, then fixed-axis roll–pitch–yaw
    (R = Rz(yaw) Ry(pitch) Rx(roll))."""

    xyz: tuple[sp.Expr, sp.Expr, sp.Expr] = (sp.S.Zero, sp.S.Zero, sp.S.Zero)
    rpy: tuple[sp.Expr, sp.Expr, sp.Expr] = (sp.S.Zero, sp.S.Zero, sp.S.Zero)


@dataclass(frozen=True)
class Limits:
    """Joint limits carried over from URDF (informational: not used by the dynamics)."""

    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None


@dataclass(frozen=True)
class Friction:
    """Joint friction (6.110–6.112): tau_f = viscous·qd + coulomb for qd > 0,
    viscous·qd − coulomb_negative for qd < 0, 0 at rest.

    coulomb_negative: the Coulomb level for negative rates (asymmetric friction, as the
    Robotics Toolbox's Tc = [Tc+, Tc−] reflected to the joint); None means equal to coulomb.
    """

    viscous: sp.Expr = sp.S.Zero
    coulomb: sp.Expr = sp.S.Zero
    coulomb_negative: sp.Expr | None = None

    @property
    def negative(self) -> sp.Expr:
        """The Coulomb level for qd < 0 (coulomb unless coulomb_negative is given)."""
        return self.coulomb if self.coulomb_negative is None else self.coulomb_negative


@dataclass(frozen=True)
class Mimic:
    """A joint that follows another (URDF ``<mimic>``): q_i = multiplier·q_leader + offset. It is
    not a coordinate; the leader's generalised force includes the follower's through the
    multiplier (τ_leader += multiplier·τ_i)."""

    leader: int  # 0-based index into Robot.links of a link that is not itself a mimic
    multiplier: sp.Expr = sp.S.One
    offset: sp.Expr = sp.S.Zero


@dataclass(frozen=True)
class Link:
    """Link i (1-based) and the joint that moves it.

    com: 3×1 centre of mass in frame {i}.
    inertia: 3×3 inertia tensor about the centre of mass, axes parallel to
        frame {i}; off-diagonal elements are tensor elements (``ixy`` =
        −Craig's product of inertia I_xy of 6.17).
    dh: the DH row (modified_dh, standard_dh); origin and axis (urdf): the joint
        frame in the previous link frame and the unit joint axis in it; the link
        frame {i} is the joint frame moved by the joint.
    armature: reflected rotor inertia of the joint's drive (J_m G², kg·m² for a revolute
        joint, kg for a prismatic one): tau_i gains armature·qdd_i and M_ii gains
        armature, as Pinocchio's ``model.armature``.
    A link of mass 0 is massless (its inertia is zero).
    """

    index: int
    name: str
    joint: JointType
    dh: DH | None
    mass: sp.Expr
    com: sp.ImmutableMatrix
    inertia: sp.ImmutableMatrix
    friction: Friction = field(default_factory=Friction)
    origin: Origin | None = None
    axis: tuple[sp.Expr, sp.Expr, sp.Expr] | None = None
    limits: Limits | None = None
    armature: sp.Expr = sp.S.Zero
    #: the link it hangs from (0-based index into Robot.links, -1 for the base); None: the link
    #: listed before it (a serial chain)
    parent: int | None = None
    #: the name of the joint that moves the link (a URDF's joint name; None: ``joint{index}``)
    joint_name: str | None = None
    #: the joint follows another link's (not a coordinate); None: the joint is a coordinate
    mimic: Mimic | None = None

    @property
    def revolute(self) -> bool:
        return self.joint == "revolute"

    @property
    def prismatic(self) -> bool:
        return self.joint == "prismatic"

    @property
    def parent_index(self) -> int:
        """The 0-based index of the parent link (−1: the base)."""
        return self.index - 2 if self.parent is None else self.parent


@dataclass(frozen=True)
class Frame:
    """An operational frame fixed to a link (a foot, fingertip, tool or sensor): its origin in
    the link frame {link} (URDF style), link a 0-based index into Robot.links (−1: the floating
    base body, in the base frame {0})."""

    name: str
    link: int
    origin: Origin = field(default_factory=Origin)


@dataclass(frozen=True)
class Tool:
    """Frame {n+1} (the tool) relative to frame {n}, in the robot's convention
    (a DH row, or an Origin for urdf)."""

    dh: DH | None = field(default_factory=DH)
    origin: Origin | None = None


@dataclass(frozen=True)
class Task:
    """Cartesian task: the frame the task is written in and its components."""

    frame: str  # "tool" | "base"
    components: tuple[str, ...]


#: configuration and velocity entries of a free-flyer: q = [x, y, z, qx, qy, qz, qw], v = [vx, vy, vz, wx, wy, wz]
FREE_FLYER_NQ, FREE_FLYER_NV = 7, 6


@dataclass(frozen=True)
class FloatingBase:
    """The root body of a floating-base robot (``base: {joint: floating, ...}``), joined to the world
    by a free-flyer; every link hangs from it. Its frame is the base frame {0} of the links.

    Coordinates follow Pinocchio's JointModelFreeFlyer: q = [x, y, z, qx, qy, qz, qw, joints…]
    (the base origin in the world, then the unit quaternion of its orientation, NQ = 7 + n) and
    v = [vx, vy, vz, wx, wy, wz, q̇…] (the base's linear and angular velocity, both in the base
    frame, NV = 6 + n); the generalised force's first six entries are the wrench on the base
    (force then moment about its origin, base frame). The quaternion is taken as given: it must
    be unit.

    mass, com (3×1 in {0}), inertia (3×3 tensor about the centre of mass, axes of {0}).
    """

    name: str
    mass: sp.Expr
    com: sp.ImmutableMatrix
    inertia: sp.ImmutableMatrix


@dataclass(frozen=True)
class Robot:
    """A manipulator, a chain or a tree, on a fixed base or on a floating base (``base``), as described
    by a file (see README, schema version 1)."""

    name: str
    convention: Convention
    links: tuple[Link, ...]
    gravity: sp.ImmutableMatrix  # 3×1 gravity vector in {0}
    parameters: tuple[Parameter, ...] = ()
    tool: Tool | None = None
    task: Task | None = None
    #: operational frames (``frames:``); none declared: the tool frame of a chain is the one frame
    frames: tuple[Frame, ...] = ()
    angle_unit: str = "rad"
    #: structure recovery's tolerance given by the description (rad; None: the default 1e-10):
    #: the default of derive's and the commands' --tolerance
    tolerance: float | None = None
    source: str | None = None  # file name (or <string>)
    sha256: str = ""  # of the description text
    warnings: tuple[SymdynWarning, ...] = ()
    #: the floating base body (None: the links hang from a fixed base)
    base: FloatingBase | None = None

    # -- joints -------------------------------------------------------------
    @property
    def dof(self) -> int:
        """The number of coordinates (NQ = NV): one per joint that does not mimic another."""
        return sum(1 for link in self.links if link.mimic is None)

    @property
    def is_floating(self) -> bool:
        """The robot has a floating base (a free-flyer root, :class:`FloatingBase`)."""
        return self.base is not None

    @property
    def nq(self) -> int:
        """Configuration entries: 7 + dof on a floating base (position, quaternion), else dof."""
        return self.dof + (FREE_FLYER_NQ if self.is_floating else 0)

    @property
    def nv(self) -> int:
        """Velocity entries (and generalised forces): 6 + dof on a floating base, else dof."""
        return self.dof + (FREE_FLYER_NV if self.is_floating else 0)

    @property
    def is_coupled(self) -> bool:
        """Some joint mimics another (the coordinates are fewer than the links)."""
        return any(link.mimic is not None for link in self.links)

    @property
    def coordinate_links(self) -> tuple[int, ...]:
        """The links whose joints are the coordinates, in coordinate order (0-based)."""
        return tuple(i for i, link in enumerate(self.links) if link.mimic is None)

    def coupling(self) -> tuple[tuple[int, sp.Expr, sp.Expr], ...]:
        """Per link (coordinate index, multiplier, offset): q_link = multiplier·q[coordinate] + offset
        (1 and 0 for a coordinate's own link)."""
        index = {link: c for c, link in enumerate(self.coordinate_links)}
        return tuple(
            (index[i], sp.S.One, sp.S.Zero)
            if link.mimic is None
            else (index[link.mimic.leader], sp.sympify(link.mimic.multiplier), sp.sympify(link.mimic.offset))
            for i, link in enumerate(self.links)
        )

    def body_robot(self) -> "Robot":
        """The same robot with every joint a coordinate (no mimic, no task): what a coupled robot's
        dynamics are derived from before the coupling is applied (:mod:`symdyn.coupling`)."""
        import dataclasses

        return dataclasses.replace(
            self, links=tuple(dataclasses.replace(link, mimic=None) for link in self.links), task=None
        )

    @property
    def parents(self) -> tuple[int, ...]:
        """Each link's parent (0-based, −1 for the base): the topology (:mod:`symdyn.kinematics.topology`)."""
        return tuple(link.parent_index for link in self.links)

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The coordinates' names in order (``JOINTS`` of generated code): each link's
        ``joint_name``, else ``joint{i}``."""
        return tuple(self.links[i].joint_name or f"joint{self.links[i].index}" for i in self.coordinate_links)

    @property
    def frame_names(self) -> tuple[str, ...]:
        """The operational frames' names (``FRAMES``): the description's ``frames``, else the
        tool of a chain."""
        if self.frames:
            return tuple(f.name for f in self.frames)
        if self.is_floating:  # no tool on a floating base: its frames are declared
            return ()
        return ("tool",) if (self.tool is not None or not self.is_tree) else ()

    def link_name(self, i: int) -> str:
        """The name of link i (0-based; −1: the floating base body's, else ``base``)."""
        if i < 0:
            return self.base.name if self.base is not None else "base"
        return self.links[i].name

    @property
    def is_tree(self) -> bool:
        """Some link hangs from another than the one listed before it."""
        return any(p != i - 1 for i, p in enumerate(self.parents))

    @property
    def joint_types(self) -> tuple[str, ...]:
        """The coordinates' joint types."""
        return tuple(self.links[i].joint for i in self.coordinate_links)

    @property
    def joint_letters(self) -> str:
        """e.g. ``RRP`` (the coordinates' joints)."""
        return "".join("R" if t == "revolute" else "P" for t in self.joint_types)

    @property
    def q(self) -> tuple[sp.Symbol, ...]:
        """The configuration symbols q1..q_NQ (on a floating base q1..q7 are x, y, z, qx, qy, qz, qw)."""
        return S.q_symbols(self.nq)

    @property
    def qd(self) -> tuple[sp.Symbol, ...]:
        """The velocity symbols qd1..qd_NV (on a floating base qd1..qd6 are the base twist)."""
        return S.joint_symbols(self.nv)[1]

    @property
    def qdd(self) -> tuple[sp.Symbol, ...]:
        return S.joint_symbols(self.nv)[2]

    @property
    def joint_q(self) -> tuple[sp.Symbol, ...]:
        """The joints' own configuration symbols (after the free-flyer's seven on a floating base)."""
        return self.q[self.nq - self.dof :]

    # -- parameters ---------------------------------------------------------
    def parameter(self, name: str) -> Parameter:
        for p in self.parameters:
            if p.name == name:
                return p
        raise KeyError(name)

    def symbol(self, name: str) -> sp.Symbol:
        """The symbol of a declared parameter."""
        return self.parameter(name).symbol

    def parameters_of_kind(self, kind: ParameterKind) -> tuple[Parameter, ...]:
        return tuple(p for p in self.parameters if p.kind == kind)

    def constants(self) -> dict[sp.Symbol, sp.Expr]:
        """Substitution folding the constant parameters."""
        return {p.symbol: p.value for p in self.parameters if p.kind == "constant"}

    def defaults(self) -> dict[sp.Symbol, sp.Expr]:
        """Substitution with every known value: constants and runtime defaults."""
        return {p.symbol: p.value for p in self.parameters if p.value is not None}

    @property
    def total_mass(self) -> sp.Expr:
        return sp.Add(*(link.mass for link in self.links))

    def numeric(self, expr: sp.Expr, values: Mapping[sp.Symbol, sp.Expr] | None = None) -> float | None:
        """Float value of expr with known values substituted, or None if symbolic."""
        values = self.defaults() if values is None else values
        v = sp.sympify(expr).xreplace(dict(values))
        return float(v) if v.is_number else None
