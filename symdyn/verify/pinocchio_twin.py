"""Pinocchio twins of symdyn robots, and Pinocchio references for every emitted function.

Pinocchio (the ``pin`` package, ``import pinocchio``) is the reference rigid-body library of
the field; it is an optional dependency (the ``verify`` extra). This module imports it only
inside its functions, so ``import symdyn.verify.pinocchio_twin`` works without it.

A *twin* is a ``pinocchio.Model`` built joint by joint from a robot's description rows
(DH rows, or URDF-style origins), **not** from symdyn's kinematics modules, so that it is
an independent check of them:

* ``modified_dh`` (Craig 3.4): the Pinocchio joint frame of joint i is Craig's link frame
  {i}. Its placement in joint frame i-1 is ``Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``
  with the *constant* offsets theta_i, d_i; the joint variable is added by the joint
  itself (``JointModelRZ`` rotates about Z after the placement, ``JointModelPZ``
  translates along Z, and Rz, Tz commute). The link's centre of mass and inertia are
  given in {i} and used as they are.
* ``standard_dh``: joint i moves about/along z_{i-1}, so the Pinocchio joint frame of
  joint i is {i'} = {i-1} Rz(theta_i) Tz(d_i) (attached to link i, Z on joint i's axis),
  and the link frame is {i} = {i'} Tx(a_i) Rx(alpha_i). The placement of joint i in
  joint frame i-1 is therefore ``Tx(a_{i-1}) Rx(alpha_{i-1}) Rz(theta_i) Tz(d_i)`` (for
  i = 1 just ``Rz(theta_1) Tz(d_1)``), and the centre of mass and inertia of link i are
  re-expressed from {i} into {i'}: ``c' = R c + p``, ``I' = R I R^T`` with
  ``(R, p) = Tx(a_i) Rx(alpha_i)``.
* ``urdf`` (joint placements given as ``origin: {xyz, rpy}`` and a unit ``axis``): the
  joint frame of joint i is placed by ``origin`` in the link frame of joint i-1 and moves
  about/along ``axis`` (``JointModelRevoluteUnaligned``/``JointModelPrismaticUnaligned``);
  the link frame is the moving joint frame, as in URDF and Pinocchio.

The tool frame {n+1} (frame {n} when the robot has none) is added as an ``OP_FRAME``
named ``"tool"`` on the last joint; every link frame {i} is added as an ``OP_FRAME``
named ``"link<i>"``. Gravity is ``model.gravity.linear`` = the robot's gravity vector in
{0} (numeric). The drives' armature (reflected rotor inertia) is ``model.armature``, which
Pinocchio's ``rnea``, ``crba``, ``aba`` and kinetic energy include. Joint friction is not part
of Pinocchio's dynamics (``rnea`` ignores ``model.damping``/``model.friction``):
:func:`friction_torque` computes symdyn's ``viscous * qd`` plus the Coulomb level
(``coulomb`` for qd > 0, ``-coulomb_negative`` for qd < 0) so that it can be added by hand.

:func:`reference` gives, for every function symdyn emits, the value computed with
Pinocchio's algorithms (``rnea``, ``crba``, ``aba``, ``computeGeneralizedGravity``,
``computeCoriolisMatrix``, ``getFrameJacobian``, ...), with the signature of
:func:`symdyn.verify.check.reference`, so that generated code can be checked against
Pinocchio in the same way as against the numeric Newton–Euler. Its table of functions
(:func:`functions`) is checked against the registry :data:`symdyn.codegen.functions.FUNCTIONS`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
import sympy as sp

from ..model import Robot
from ..symbols import velocity_pairs

__all__ = ["PinocchioTwin", "twin", "twin_model", "friction_torque", "reference", "functions", "TOOL_FRAME"]

TOOL_FRAME = "tool"
_ROWS = {"vx": 0, "vy": 1, "vz": 2, "wx": 3, "wy": 4, "wz": 5}


def _pin():
    try:
        import pinocchio
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("symdyn.verify.pinocchio_twin needs Pinocchio: pip install pin (the 'verify' extra)") from exc
    return pinocchio


# -- numbers ---------------------------------------------------------------------------------------


def _values(robot: Robot, values=None, overrides=None) -> dict:
    if values is None:
        from .model import parameter_values

        return parameter_values(robot, overrides)
    return dict(values)


def _f(expr, values) -> float:
    v = sp.sympify(sp.sympify(expr).xreplace(values))
    if not v.is_number:
        raise KeyError(f"no value for {sorted(map(str, v.free_symbols))} in {expr}")
    return float(v)


def _rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _T(R=None, p=None) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def _Rx(a):
    return _T(R=_rx(a))


def _Rz(a):
    return _T(R=_rz(a))


def _Tx(a):
    return _T(p=[a, 0.0, 0.0])


def _Tz(d):
    return _T(p=[0.0, 0.0, d])


def _dh(row, values):
    """(alpha, a, d, theta) of a DH row as floats."""
    return tuple(_f(getattr(row, k), values) for k in ("alpha", "a", "d", "theta"))


def _origin(origin, values) -> np.ndarray:
    """URDF origin: translation xyz, rotation Rz(yaw) Ry(pitch) Rx(roll)."""
    xyz = [_f(x, values) for x in origin.xyz]
    r, p, y = (_f(x, values) for x in origin.rpy)
    return _T(R=_rz(y) @ _ry(p) @ _rx(r), p=xyz)


def _se3(T):
    pin = _pin()
    return pin.SE3(np.array(T[:3, :3]), np.array(T[:3, 3]))


# -- the twin --------------------------------------------------------------------------------------


@dataclass
class PinocchioTwin:
    """A Pinocchio model of a symdyn robot.

    model: the ``pinocchio.Model`` (one joint per link, in order; nq = nv = n);
    data: a ``pinocchio.Data`` for it; tool: frame id of the tool frame;
    links: frame ids of the link frames {1}..{n}; task_frame: "tool" | "base" | None;
    task_rows: rows (of linear-then-angular) of the task components;
    viscous, coulomb, coulomb_negative: friction coefficients per joint (not in the Pinocchio
    model; coulomb_negative None means equal to coulomb).
    """

    model: object
    data: object
    tool: int
    links: tuple[int, ...]
    task_frame: str | None
    task_rows: tuple[int, ...]
    viscous: np.ndarray
    coulomb: np.ndarray
    coulomb_negative: np.ndarray | None = None
    #: operational frame identifier (as in ``frame_placement_IDENT``) -> Pinocchio frame id
    frames: dict = field(default_factory=dict)
    #: mimic joints, applied by hand: (G, offsets) with the model's q = G q_coordinates + offsets
    #: (the model has one joint per link); None: the model's joints are the coordinates
    coupling: tuple | None = None
    #: the links in the model's joint order, when it is not theirs: Pinocchio's crba and aba take
    #: each subtree's velocities to be contiguous (a depth-first order), which a description's
    #: parents-first order need not be (a tree written breadth-first); None: the same order
    order: tuple[int, ...] | None = None

    @property
    def dof(self) -> int:
        return self.model.nv if self.coupling is None else self.coupling[0].shape[1]

    @classmethod
    def from_model(
        cls, model, tool: str | int, robot: Robot | None = None, values: Mapping[sp.Symbol, float] | None = None
    ) -> "PinocchioTwin":
        """Wrap any Pinocchio model (e.g. ``pinocchio.buildModelFromUrdf``) with the tool frame ``tool``
        (name or id) so that :func:`reference` can use it; the task and the friction are
        taken from ``robot`` (with parameter ``values``) when given, else none, and so is the
        armature (set into ``model.armature``)."""
        tool_id = model.getFrameId(tool) if isinstance(tool, str) else int(tool)
        if tool_id >= len(model.frames):
            raise KeyError(f"no frame {tool!r} in the model")
        n = model.nv
        viscous = coulomb = negative = np.zeros(n)
        task_frame, rows = None, ()
        if robot is not None:
            if robot.dof != n:
                raise ValueError(f"{robot.name} has {robot.dof} joints, the model {n}")
            values = _values(robot, values)
            viscous, coulomb, negative = _friction(robot, values)
            armature = np.array([_f(link.armature, values) for link in robot.links], float)
            if np.any(armature):
                model.armature = armature
            if robot.task is not None:
                task_frame, rows = robot.task.frame, tuple(_ROWS[c] for c in robot.task.components)
        return cls(
            model=model,
            data=model.createData(),
            tool=tool_id,
            links=(),
            task_frame=task_frame,
            task_rows=rows,
            viscous=viscous,
            coulomb=coulomb,
            coulomb_negative=negative,
        )

    def friction(self, qd) -> np.ndarray:
        """symdyn's friction torque (6.110-6.112): viscous*qd, plus coulomb for qd > 0 and
        -coulomb_negative for qd < 0 (of the coordinates: Gᵀ F(G qd) with mimic joints)."""
        qd = np.asarray(qd, float)
        if self.coupling is not None:
            G = self.coupling[0]
            return G.T @ dataclasses.replace(self, coupling=None).friction(G @ qd)
        negative = self.coulomb if self.coulomb_negative is None else self.coulomb_negative
        return self.viscous * qd + np.where(qd > 0, self.coulomb, 0.0) - np.where(qd < 0, negative, 0.0)


def _friction(robot: Robot, values) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(viscous, coulomb, coulomb_negative) per joint as floats (a floating base's six velocities first, without
    friction)."""
    rows = [(0.0, 0.0, 0.0)] * (6 if robot.is_floating else 0)
    rows += [
        (_f(link.friction.viscous, values), _f(link.friction.coulomb, values), _f(link.friction.negative, values))
        for link in robot.links
    ]
    return tuple(np.array(col, float).reshape(len(rows)) for col in zip(*rows)) if rows else (np.zeros(0),) * 3


def twin_model(
    robot: Robot, values: Mapping[sp.Symbol, float] | None = None, *, overrides: Mapping[str, float] | None = None
):
    """``(pinocchio.Model, tool frame id)`` of ``robot`` (see the module docstring).

    values: every parameter's value (symbol -> float), e.g. from
    :func:`symdyn.verify.model.parameter_values` or :func:`symdyn.verify.check.check_values`;
    without it the robot's defaults are used, with ``overrides`` (name -> float), which
    symbolic parameters need.
    """
    t = twin(robot, values, overrides=overrides)
    return t.model, t.tool


def _link_placements(robot: Robot, values) -> tuple[list[np.ndarray], list[np.ndarray], np.ndarray]:
    """Placements of each joint frame in its parent's joint frame, of each link frame {i} in
    its joint frame, and of the tool frame in the last joint frame (4x4 arrays)."""
    conv = robot.convention
    joint_in_parent, link_in_joint = [], []
    if conv == "modified_dh":
        for link in robot.links:
            alpha, a, d, theta = _dh(link.dh, values)
            kk = _Rz(_f(link.dh.gamma, values)) @ _Tz(_f(link.dh.b, values))  # Khalil-Kleinfinger's gamma, b (trees)
            joint_in_parent.append(kk @ _Rx(alpha) @ _Tx(a) @ _Rz(theta) @ _Tz(d))
            link_in_joint.append(np.eye(4))
        tool = np.eye(4)
        if robot.tool is not None:
            alpha, a, d, theta = _dh(robot.tool.dh, values)
            tool = _Rx(alpha) @ _Tx(a) @ _Rz(theta) @ _Tz(d)
    elif conv == "standard_dh":
        post = np.eye(4)
        for link in robot.links:  # {p(i)} in {p(i)'}: Tx(a_p) Rx(alpha_p); identity for {0}
            alpha, a, d, theta = _dh(link.dh, values)
            pre = link_in_joint[link.parent_index] if link.parent_index >= 0 else np.eye(4)
            joint_in_parent.append(pre @ _Rz(theta) @ _Tz(d))
            post = _Tx(a) @ _Rx(alpha)
            link_in_joint.append(post)
        tool = post.copy()
        if robot.tool is not None:
            alpha, a, d, theta = _dh(robot.tool.dh, values)
            tool = post @ _Rz(theta) @ _Tz(d) @ _Tx(a) @ _Rx(alpha)
    elif conv == "urdf":
        for link in robot.links:
            joint_in_parent.append(_origin(link.origin, values))
            link_in_joint.append(np.eye(4))
        tool = np.eye(4)
        if robot.tool is not None and getattr(robot.tool, "origin", None) is not None:
            tool = _origin(robot.tool.origin, values)
    else:
        raise ValueError(f"unsupported convention {conv!r}")
    return joint_in_parent, link_in_joint, tool


def _joint_model(robot: Robot, link, values):
    pin = _pin()
    if robot.convention == "urdf":
        axis = np.array([_f(x, values) for x in link.axis], float)
        axis = axis / np.linalg.norm(axis)
        for k, e in enumerate(np.eye(3)):
            if np.array_equal(axis, e):
                return (
                    (pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ)[k]()
                    if link.revolute
                    else (pin.JointModelPX, pin.JointModelPY, pin.JointModelPZ)[k]()
                )
        return pin.JointModelRevoluteUnaligned(axis) if link.revolute else pin.JointModelPrismaticUnaligned(axis)
    return pin.JointModelRZ() if link.revolute else pin.JointModelPZ()


def twin(
    robot: Robot, values: Mapping[sp.Symbol, float] | None = None, *, overrides: Mapping[str, float] | None = None
) -> PinocchioTwin:
    """A :class:`PinocchioTwin` of ``robot`` with parameter ``values`` (see :func:`twin_model`)."""
    pin = _pin()
    values = _values(robot, values, overrides)
    joint_in_parent, link_in_joint, tool = _link_placements(robot, values)
    model = pin.Model()
    model.name = robot.name
    root = 0  # the universe, or a floating base's free-flyer (Pinocchio's root_joint)
    if robot.is_floating:
        b = robot.base
        root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
        inertia = np.array([[_f(b.inertia[r, c], values) for c in range(3)] for r in range(3)], float)
        model.appendBodyToJoint(
            root,
            pin.Inertia(_f(b.mass, values), np.array([_f(c, values) for c in b.com], float), inertia),
            pin.SE3.Identity(),
        )
    order = depth_first(robot)
    jids = [0] * len(robot.links)
    link_frames = [0] * len(robot.links)
    for k in order:  # the joints depth first (each subtree's velocities contiguous, as crba needs)
        link, placement, post, i = robot.links[k], joint_in_parent[k], link_in_joint[k], k + 1
        parent = root if link.parent_index < 0 else jids[link.parent_index]  # the base, or the parent's joint
        jid = model.addJoint(parent, _joint_model(robot, link, values), _se3(placement), f"joint{i}")
        jids[k] = jid
        m = _f(link.mass, values)
        com = np.array([_f(c, values) for c in link.com], float)
        inertia = np.array([[_f(link.inertia[r, c], values) for c in range(3)] for r in range(3)], float)
        R, p = post[:3, :3], post[:3, 3]
        model.appendBodyToJoint(jid, pin.Inertia(m, R @ com + p, R @ inertia @ R.T), pin.SE3.Identity())
        link_frames[k] = model.addFrame(pin.Frame(f"link{i}", jid, _se3(post), pin.FrameType.OP_FRAME), False)
    tool_id = model.addFrame(pin.Frame(TOOL_FRAME, jids[-1], _se3(tool), pin.FrameType.OP_FRAME), False)
    from ..kinematics.operational import frame_identifiers

    frames = {}
    for ident, fr in zip(frame_identifiers(fr.name for fr in robot.frames), robot.frames):  # fixed to their link frames
        if fr.link < 0:  # fixed to the floating base body
            frames[ident] = model.addFrame(
                pin.Frame(f"frame:{fr.name}", root, _se3(_origin(fr.origin, values)), pin.FrameType.OP_FRAME), False
            )
            continue
        frames[ident] = model.addFrame(
            pin.Frame(
                f"frame:{fr.name}",
                jids[fr.link],
                _se3(link_in_joint[fr.link] @ _origin(fr.origin, values)),
                pin.FrameType.OP_FRAME,
            ),
            False,
        )
    if not robot.frames and robot.frame_names:  # a chain's one frame: its tool
        frames[frame_identifiers(robot.frame_names)[0]] = tool_id
    model.gravity.linear = np.array([_f(g, values) for g in robot.gravity], float)
    model.armature = np.array(
        [0.0] * (6 if robot.is_floating else 0) + [_f(robot.links[k].armature, values) for k in order], float
    )
    task = robot.task
    viscous, coulomb, negative = _friction(robot, values)
    return PinocchioTwin(
        model=model,
        data=model.createData(),
        tool=tool_id,
        links=tuple(link_frames),
        task_frame=task.frame if task else None,
        task_rows=tuple(_ROWS[c] for c in task.components) if task else (),
        viscous=viscous,
        coulomb=coulomb,
        coulomb_negative=negative,
        frames=frames,
        coupling=_coupling(robot, values),
        order=None if list(order) == list(range(len(order))) else tuple(order),
    )


def depth_first(robot: Robot) -> list[int]:
    """The links in depth-first order (each link, then its subtrees one after another, children in
    the description's order): the description's own order for a chain or a tree written so."""
    children: dict[int, list[int]] = {}
    for k, link in enumerate(robot.links):
        children.setdefault(link.parent_index, []).append(k)
    out: list[int] = []
    stack = list(reversed(children.get(-1, [])))
    while stack:
        k = stack.pop()
        out.append(k)
        stack.extend(reversed(children.get(k, [])))
    return out


def _coupling(robot: Robot, values):
    """(G, offsets) of a robot with mimic joints (one model joint per link), or None."""
    if not robot.is_coupled:
        return None
    coupling = robot.coupling()
    G = np.zeros((len(robot.links), robot.dof))
    for i, (c, k, _) in enumerate(coupling):
        G[i, c] = _f(k, values)
    return G, np.array([_f(o, values) for _, _, o in coupling], float)


def friction_torque(robot: Robot, values: Mapping[sp.Symbol, float], qd) -> np.ndarray:
    """symdyn's joint friction: viscous*qd plus coulomb (qd > 0) or -coulomb_negative (qd < 0)
    (Pinocchio's dynamics have none)."""
    v, c, cn = _friction(robot, values)
    qd = np.asarray(qd, float)
    return v * qd + np.where(qd > 0, c, 0.0) - np.where(qd < 0, cn, 0.0)


# -- references ------------------------------------------------------------------------------------


class _Algorithms:
    """Pinocchio evaluations for one twin (each at one state)."""

    def __init__(self, t: PinocchioTwin):
        self.t, self.pin = t, _pin()
        self.m, self.d = t.model, t.data
        self.n = t.dof
        # mimic joints applied by hand: the model's (one joint per link) q = G q + offsets,
        # v = G qd, a = G qdd, and the coordinates' forces are Gᵀ times the model's
        self.G, self.o = t.coupling if t.coupling is not None else (None, None)
        # the model's joints depth first (PinocchioTwin.order): its coordinates are the links'
        # permuted (a floating base's 7 and 6 first, unmoved); qp, vp pick them, vi puts them back
        self.qp = self.vp = self.vi = None
        if t.order is not None:
            base_q, base_v = (7, 6) if self.m.nq == self.m.nv + 1 else (0, 0)
            self.qp = np.array([*range(base_q), *(base_q + k for k in t.order)])
            self.vp = np.array([*range(base_v), *(base_v + k for k in t.order)])
            self.vi = np.argsort(self.vp)

    def _q(self, q):
        q = q if self.G is None else self.G @ np.asarray(q, float) + self.o
        return q if self.qp is None else np.asarray(q, float)[self.qp]

    def _v(self, v):
        v = v if self.G is None else self.G @ np.asarray(v, float)
        return v if self.vp is None else np.asarray(v, float)[self.vp]

    def _a(self, a):
        """A vector of the model's velocity space (accelerations, forces) in the links' order."""
        return a if self.vi is None else np.asarray(a)[self.vi]

    def _f(self, f):
        f = self._a(f)
        return f if self.G is None else self.G.T @ np.asarray(f)

    def _MM(self, M):
        """A matrix over the model's velocities (rows and columns) in the links' order."""
        return M if self.vi is None else np.asarray(M)[np.ix_(self.vi, self.vi)]

    def _M(self, M):
        M = self._MM(M)
        return M if self.G is None else self.G.T @ np.asarray(M) @ self.G

    def _J(self, J):
        J = J if self.vi is None else np.asarray(J)[:, self.vi]
        return J if self.G is None else np.asarray(J) @ self.G

    def tau(self, q, qd, qdd, f_tip=None):
        pin = self.pin
        friction = self.t.friction(qd)  # of the coordinates
        q, qd, qdd = self._q(q), self._v(qd), self._v(qdd)
        if f_tip is None:
            tau = pin.rnea(self.m, self.d, q, qd, qdd)
        else:
            # the end effector applies (f, moment) at the tool-frame origin, in tool-frame
            # axes, on the environment: the environment applies the opposite on the last body
            frame = self.m.frames[self.t.tool]
            wrench = frame.placement.act(pin.Force(-np.asarray(f_tip[:3], float), -np.asarray(f_tip[3:], float)))
            fext = [pin.Force.Zero() for _ in range(self.m.njoints)]
            fext[frame.parentJoint] = wrench
            tau = pin.rnea(self.m, self.d, q, qd, qdd, fext)
        return self._f(np.array(tau)) + friction

    def M(self, q):
        M = np.array(self.pin.crba(self.m, self.d, self._q(q)))
        return self._M(np.triu(M) + np.triu(M, 1).T)  # crba fills the upper triangle

    def g(self, q):
        return self._f(np.array(self.pin.computeGeneralizedGravity(self.m, self.d, self._q(q))))

    def V(self, q, qd):
        return self._f(np.array(self.pin.rnea(self.m, self.d, self._q(q), self._v(qd), np.zeros(self.m.nv)))) - self.g(
            q
        )

    def Cm(self, q, qd):
        return self._M(np.array(self.pin.computeCoriolisMatrix(self.m, self.d, self._q(q), self._v(qd))))

    def C(self, q):
        eye = np.eye(self.n)
        return np.column_stack([self.V(q, eye[j]) for j in range(self.n)]) if self.n else np.zeros((0, 0))

    def B(self, q):
        eye, n = np.eye(self.n), self.n
        cols = [self.V(q, eye[i] + eye[j]) - self.V(q, eye[i]) - self.V(q, eye[j]) for i, j in velocity_pairs(n)]
        return np.column_stack(cols) if cols else np.zeros((n, 0))

    def fd(self, q, qd, tau):
        if self.G is not None:  # coupled: M q̈ = τ − h in the coordinates (Pinocchio's M and h, projected)
            h = self._f(np.array(self.pin.nonLinearEffects(self.m, self.d, self._q(q), self._v(qd))))
            return np.linalg.solve(self.M(q), np.asarray(tau, float) - self.t.friction(qd) - h)
        return self._a(
            np.array(
                self.pin.aba(
                    self.m, self.d, self._q(q), self._v(qd), self._v(np.asarray(tau, float) - self.t.friction(qd))
                )
            )
        )

    def _viscous(self):
        return np.diag(self.t.viscous) if self.G is None else self.G.T @ np.diag(self.t.viscous) @ self.G

    def tau_derivatives(self, q, qd, qdd):
        """(∂τ/∂q, ∂τ/∂qd) by computeRNEADerivatives, symdyn's viscous friction on the diagonal
        of ∂τ/∂qd (the Coulomb term's derivative is 0 away from qd = 0); coupled: Gᵀ (·) G."""
        dq, dv, _ = self.pin.computeRNEADerivatives(self.m, self.d, self._q(q), self._v(qd), self._v(qdd))
        return self._M(np.array(dq)), self._M(np.array(dv)) + self._viscous()

    def fd_derivatives(self, q, qd, tau):
        """(∂qdd/∂q, ∂qdd/∂qd, M⁻¹) by computeABADerivatives at tau − F(qd) (symdyn's friction:
        ∂qdd/∂qd gains −M⁻¹ diag(viscous)); coupled: −M⁻¹ ∂τ/∂x at q̈ = FD, all projected."""
        if self.G is not None:
            qdd = self.fd(q, qd, tau)
            minv = np.linalg.inv(self.M(q))
            dq, dv = self.tau_derivatives(q, qd, qdd)
            return -minv @ dq, -minv @ dv, minv
        dq, dv, minv = self.pin.computeABADerivatives(
            self.m, self.d, self._q(q), self._v(qd), self._v(np.asarray(tau, float) - self.t.friction(qd))
        )
        minv = np.array(minv)
        minv = self._MM(np.triu(minv) + np.triu(minv, 1).T)  # the upper triangle is the one filled
        return self._MM(np.array(dq)), self._MM(np.array(dv)) - minv @ np.diag(self.t.viscous), minv

    def fk(self, q):
        self.pin.framesForwardKinematics(self.m, self.d, self._q(q))
        return np.array(self.d.oMf[self.t.tool].homogeneous)

    def _ref_frame(self):
        pin = self.pin
        return pin.ReferenceFrame.LOCAL if self.t.task_frame == "tool" else pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def J6(self, q):
        """6 x n frame Jacobian of the tool, rows linear then angular, in the task frame."""
        pin = self.pin
        pin.computeJointJacobians(self.m, self.d, self._q(q))
        pin.updateFramePlacements(self.m, self.d)
        return self._J(np.array(pin.getFrameJacobian(self.m, self.d, self.t.tool, self._ref_frame())))

    def J(self, q):
        return self.J6(q)[list(self.t.task_rows)]

    def Jdot_qd(self, q, qd):
        """d/dt (J(q(t))) qd of the task Jacobian (rows of the task, in the task frame)."""
        pin = self.pin
        pin.computeJointJacobiansTimeVariation(self.m, self.d, self._q(q), self._v(qd))
        pin.updateFramePlacements(self.m, self.d)
        dJ = np.array(pin.getFrameJacobianTimeVariation(self.m, self.d, self.t.tool, self._ref_frame()))
        return (dJ @ self._v(qd))[list(self.t.task_rows)]

    def frame_placement(self, frame: int, q):
        self.pin.framesForwardKinematics(self.m, self.d, self._q(q))
        return np.array(self.d.oMf[frame].homogeneous)

    def frame_jacobian(self, frame: int, q):
        """getFrameJacobian in LOCAL_WORLD_ALIGNED: rows [v; w] of the frame's origin, base axes."""
        pin = self.pin
        pin.computeJointJacobians(self.m, self.d, self._q(q))
        pin.updateFramePlacements(self.m, self.d)
        return self._J(np.array(pin.getFrameJacobian(self.m, self.d, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)))

    def frame_drift(self, frame: int, q, qd):
        """getFrameClassicalAcceleration at qdd = 0 in LOCAL_WORLD_ALIGNED: J̇ q̇ of the frame's origin."""
        pin = self.pin
        pin.forwardKinematics(self.m, self.d, self._q(q), self._v(qd), np.zeros(self.m.nv))
        pin.updateFramePlacements(self.m, self.d)
        a = pin.getFrameClassicalAcceleration(self.m, self.d, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return np.concatenate([np.array(a.linear), np.array(a.angular)])

    def centroidal_drift(self, q, qd):
        """Ȧ_g v: computeCentroidalMomentumTimeVariation's dhg at a = 0."""
        self.pin.computeCentroidalMomentumTimeVariation(self.m, self.d, self._q(q), self._v(qd), np.zeros(self.m.nv))
        return np.array(self.d.dhg.vector)

    def kinetic(self, q, qd):
        return float(self.pin.computeKineticEnergy(self.m, self.d, self._q(q), self._v(qd)))

    def potential(self, q):
        return float(self.pin.computePotentialEnergy(self.m, self.d, self._q(q)))

    def cartesian(self, q, qd, what):
        n = self.n
        Jq = self.J(q)
        from .numerics import singular_jacobian

        if singular_jacobian(Jq):
            size = {"Mx": (n, n), "Vx": (n,), "Gx": (n,), "Bx": (n, len(velocity_pairs(n))), "Cx": (n, n)}[what]
            return np.full(size, np.nan)
        Ji = np.linalg.inv(Jq)
        M = self.M(q)
        if what == "Mx":
            return Ji.T @ M @ Ji
        if what == "Gx":
            return Ji.T @ self.g(q)

        def W(v):  # Jᵀ Vx at rates v, quadratic in v (6.99)
            return self.V(q, v) - M @ Ji @ self.Jdot_qd(q, v)

        if what == "Vx":
            return Ji.T @ W(qd)
        # Bx, Cx are the joint-space coefficients of (6.105): Jᵀ Vx = Bx[Θ̇Θ̇] + Cx[Θ̇²]
        eye = np.eye(n)
        if what == "Cx":
            return np.column_stack([W(eye[j]) for j in range(n)])
        return np.column_stack([W(eye[i] + eye[j]) - W(eye[i]) - W(eye[j]) for i, j in velocity_pairs(n)])


def functions(t: PinocchioTwin) -> dict:
    """Emitted function name -> callable(k-th state of ``inputs``) factory; see :func:`reference`."""
    A = _Algorithms(t)
    table = {
        "inverse_dynamics": lambda s: A.tau(s["q"], s["qd"], s["qdd"]),
        "inverse_dynamics_wrench": lambda s: A.tau(s["q"], s["qd"], s["qdd"], s["f_tip"]),
        "forward_dynamics": lambda s: A.fd(s["q"], s["qd"], s["tau"]),
        "inverse_dynamics_derivatives": lambda s: np.concatenate(
            [d.ravel() for d in A.tau_derivatives(s["q"], s["qd"], s["qdd"])]
        ),
        "forward_dynamics_derivatives": lambda s: np.concatenate(
            [d.ravel() for d in A.fd_derivatives(s["q"], s["qd"], s["tau"])]
        ),
        "mass_matrix": lambda s: A.M(s["q"]),
        "dynamics_terms": lambda s: np.concatenate(
            [A.M(s["q"]).ravel(), A.tau(s["q"], s["qd"], np.zeros_like(s["qd"]))]
        ),
        "velocity_terms": lambda s: A.V(s["q"], s["qd"]),
        "gravity_terms": lambda s: A.g(s["q"]),
        "friction_terms": lambda s: t.friction(s["qd"]),
        "coriolis_coefficients": lambda s: A.B(s["q"]),
        "centrifugal_coefficients": lambda s: A.C(s["q"]),
        "coriolis_matrix": lambda s: A.Cm(s["q"], s["qd"]),
        "forward_kinematics": lambda s: A.fk(s["q"]),
        "kinetic_energy": lambda s: A.kinetic(s["q"], s["qd"]),
        "potential_energy": lambda s: A.potential(s["q"]),
    }
    if t.model.nq == t.model.nv + 1:  # a floating base: the centroidal functions
        table.update(
            {
                "center_of_mass": lambda s: np.array(A.pin.centerOfMass(A.m, A.d, A._q(s["q"]))),
                "centroidal_momentum_matrix": lambda s: A._J(
                    np.array(A.pin.ccrba(A.m, A.d, A._q(s["q"]), A._v(s["qd"])))
                ),
                "centroidal_drift": lambda s: A.centroidal_drift(s["q"], s["qd"]),
            }
        )
    for ident, fid in t.frames.items():
        table[f"frame_placement_{ident}"] = lambda s, fid=fid: A.frame_placement(fid, s["q"])
        table[f"frame_jacobian_{ident}"] = lambda s, fid=fid: A.frame_jacobian(fid, s["q"])
        table[f"frame_drift_{ident}"] = lambda s, fid=fid: A.frame_drift(fid, s["q"], s["qd"])
    if t.task_frame is not None:
        table.update(
            {
                "jacobian": lambda s: A.J(s["q"]),
                "cartesian_mass_matrix": lambda s: A.cartesian(s["q"], s["qd"], "Mx"),
                "cartesian_velocity_terms": lambda s: A.cartesian(s["q"], s["qd"], "Vx"),
                "cartesian_gravity_terms": lambda s: A.cartesian(s["q"], s["qd"], "Gx"),
                "cartesian_coriolis_coefficients": lambda s: A.cartesian(s["q"], s["qd"], "Bx"),
                "cartesian_centrifugal_coefficients": lambda s: A.cartesian(s["q"], s["qd"], "Cx"),
            }
        )
    return table


def reference(
    robot: Robot,
    values: Mapping[sp.Symbol, float],
    name: str,
    inputs: Mapping[str, np.ndarray],
    *,
    twin_: PinocchioTwin | None = None,
) -> np.ndarray:
    """Pinocchio's value of emitted function ``name`` at every state of ``inputs``.

    Same signature and result shapes as :func:`symdyn.verify.check.reference`: ``inputs``
    holds arrays ``q``, ``qd``, ``qdd``, ``tau`` (count, n) and ``f_tip`` (count, 6), as made
    by :func:`symdyn.verify.check.random_inputs`; the result has shape (count, ...).
    Friction is added by hand (``inverse_dynamics``) or subtracted from tau
    (``forward_dynamics``). The Cartesian functions are composed from Pinocchio's mass
    matrix, velocity and gravity terms, task Jacobian and its time variation as
    (6.99) and (6.105) (Bx, Cx are the coefficients of Jᵀ Vx, as symdyn emits them); at a
    singular Jacobian (:func:`symdyn.verify.check.singular_jacobian`, the generated code's test) they are NaN.
    """
    t = twin_ or twin(robot, values)
    table = functions(t)
    if name not in table:
        raise KeyError(f"no Pinocchio reference for {name!r}")
    fn = table[name]
    return np.array(
        [fn({key: np.asarray(arr[k], float) for key, arr in inputs.items()}) for k in range(len(inputs["q"]))]
    )
