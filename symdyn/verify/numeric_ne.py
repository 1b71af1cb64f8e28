"""Plain numeric recursive Newton-Euler inverse dynamics (Craig, *Introduction to Robotics*, ch. 6).

Independent reference implementation: numpy float64 only, no sympy.  Equation numbers
in comments refer to Craig, 3rd edition, chapter 6 (and 5 for velocities/Jacobians).

Conventions
-----------
* ``n`` = number of joints; every joint vector (q, qd, qdd, tau) has shape ``(n,)``.
* Vectors are ``(3,)``, rotations ``(3, 3)``, homogeneous transforms ``(4, 4)``.
* ``"modified_dh"`` (Craig 3.4): row i = (alpha_{i-1}, a_{i-1}, d_i, theta_i),
  ``T_{i-1,i} = Rx(alpha) Tx(a) Rz(theta) Tz(d)``; joint i moves about/along Z_i.
* ``"standard_dh"``: row i = (alpha_i, a_i, d_i, theta_i),
  ``T_{i-1,i} = Rz(theta) Tz(d) Tx(a) Rx(alpha)``; joint i moves about/along z_{i-1}.
* The joint variable is added to ``theta`` (revolute) or ``d`` (prismatic).

Standard DH handling: the recursion always runs in Craig-style *joint frames* {i'}
rigidly attached to link i with Z along joint i's axis.  For modified DH {i'} = {i}.
For standard DH {i'} = {i-1} Rz(theta_i + q) Tz(d_i) (still attached to link i, because
Rz/Tz are exactly the joint motion), and the link frame is {i} = {i'} Tx(a_i) Rx(alpha_i)
(a constant offset "post_i").  Then T_{(i-1)',i'} = Tx(a_{i-1}) Rx(alpha_{i-1})
Rz(theta_i) Tz(d_i), i.e. a modified-DH step, and Craig's equations apply verbatim after
re-expressing each link's com / inertia from {i} into {i'}.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping

import numpy as np
import sympy as sp

if TYPE_CHECKING:
    from ..model import Robot

__all__ = [
    "NumericLink",
    "NumericChain",
    "link_transforms",
    "tool_transform",
    "inverse_dynamics",
    "link_accelerations",
    "mass_matrix",
    "gravity_terms",
    "velocity_terms",
    "friction_terms",
    "kinetic_energy",
    "potential_energy",
    "jacobian",
    "forward_dynamics",
    "regressor",
    "frame_placements",
]

_JOINTS = ("revolute", "prismatic")
_CONVENTIONS = ("modified_dh", "standard_dh", "urdf")
_Z = np.array([0.0, 0.0, 1.0])


def cross(a, b):
    """a × b of two 3-vectors (np.cross's axis handling costs more than the product here)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _axis(chain, i):
    """Joint i's axis in its (joint) frame: Z for DH chains, the given axis for urdf."""
    return np.array(chain.links[i].axis) if chain.convention == "urdf" else _Z


def _finite_array(x, shape, what):
    try:
        arr = np.array(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what} must be numeric with shape {shape}: {exc}") from None
    if arr.shape != shape:
        raise ValueError(f"{what} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite, got {arr}")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class NumericLink:
    """One link + the joint that moves it.

    joint: "revolute" | "prismatic".  alpha, a, d, theta: DH constants (rad, m) in the
    chain's convention.  mass (kg).  com (3,): centre of mass in link frame {i} (m).
    inertia (3,3): inertia tensor about the com, axes parallel to {i} (kg m^2),
    ``[[Ixx, -Pxy, -Pxz], [-Pxy, Iyy, -Pyz], [-Pxz, -Pyz, Izz]]`` (Craig 6.16).
    viscous, coulomb: friction tau_f = viscous*qd + coulomb*sign(qd) (6.112);
    coulomb_negative: the Coulomb level for qd < 0 when it differs (tau_f = viscous*qd -
    coulomb_negative there); None = coulomb.
    armature: reflected rotor inertia of the drive, tau_i += armature*qdd_i (kg m^2 or kg).
    """

    joint: str
    alpha: float
    a: float
    d: float
    theta: float
    mass: float
    com: np.ndarray
    inertia: np.ndarray
    viscous: float = 0.0
    coulomb: float = 0.0
    xyz: tuple | None = None  # urdf: joint origin translation in the previous link frame
    rpy: tuple | None = None  # urdf: joint origin roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r))
    axis: tuple | None = None  # urdf: joint axis in the joint frame (normalised here)
    coulomb_negative: float | None = None
    armature: float = 0.0
    gamma: float = 0.0  # modified DH trees: Khalil-Kleinfinger's Rz(gamma) Tz(b) before Rx(alpha) Tx(a)
    b: float = 0.0

    def __post_init__(self):
        if self.xyz is not None or self.rpy is not None or self.axis is not None:
            xyz = _finite_array(self.xyz if self.xyz is not None else (0, 0, 0), (3,), "xyz")
            rpy = _finite_array(self.rpy if self.rpy is not None else (0, 0, 0), (3,), "rpy")
            axis = np.array(_finite_array(self.axis if self.axis is not None else (0, 0, 1), (3,), "axis"))
            if np.linalg.norm(axis) < 1e-12:
                raise ValueError("axis must not be zero")
            object.__setattr__(self, "xyz", tuple(xyz))
            object.__setattr__(self, "rpy", tuple(rpy))
            object.__setattr__(self, "axis", tuple(axis / np.linalg.norm(axis)))
        if self.joint not in _JOINTS:
            raise ValueError(f"joint must be one of {_JOINTS}, got {self.joint!r}")
        if self.coulomb_negative is None:
            object.__setattr__(self, "coulomb_negative", self.coulomb)
        for name in (
            "alpha",
            "a",
            "d",
            "theta",
            "gamma",
            "b",
            "mass",
            "viscous",
            "coulomb",
            "coulomb_negative",
            "armature",
        ):
            object.__setattr__(self, name, float(_finite_array(getattr(self, name), (), name)))
        if self.mass < 0.0:
            raise ValueError(f"mass must be >= 0, got {self.mass}")
        if self.armature < 0.0:
            raise ValueError(f"armature must be >= 0, got {self.armature}")
        object.__setattr__(self, "com", _finite_array(self.com, (3,), "com"))
        inertia = _finite_array(self.inertia, (3, 3), "inertia")
        if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12):
            raise ValueError(f"inertia tensor must be symmetric, got {inertia.tolist()}")
        object.__setattr__(self, "inertia", inertia)


@dataclass(frozen=True)
class NumericChain:
    """Serial chain: convention ("modified_dh" | "standard_dh"), links (n NumericLink),
    gravity (3,) gravity vector in {0} (m/s^2), tool (alpha, a, d, theta) of the tool
    frame {n+1} relative to {n} in the same convention (None = identity). For "urdf" each
    link gives xyz, rpy and axis, and the tool is (x, y, z, roll, pitch, yaw)."""

    convention: str
    links: tuple[NumericLink, ...]
    gravity: np.ndarray
    tool: tuple[float, float, float, float] | None = None
    #: each link's parent (0-based, -1 the base; None: a serial chain); the tool is on the last link
    parents: tuple[int, ...] | None = None
    #: mimic joints: per link (coordinate, multiplier, offset), q_link = multiplier*q[coordinate] + offset
    #: (None: every joint is a coordinate); the public functions take and return coordinates
    coupling: tuple[tuple[int, float, float], ...] | None = None

    @property
    def nv(self) -> int:
        """The number of coordinates (the links, less the mimic joints)."""
        return len(self.links) if self.coupling is None else 1 + max(c for c, _, _ in self.coupling)

    @property
    def G(self) -> np.ndarray:
        """(links, nv): q_links = G q + offsets."""
        if self.coupling is None:
            return np.eye(len(self.links))
        out = np.zeros((len(self.links), self.nv))
        for i, (c, k, _) in enumerate(self.coupling):
            out[i, c] = k
        return out

    def expand(self, q, rate: bool = False):
        """The links' joint values of coordinates q (rates and accelerations: ``rate``, no offset)."""
        if self.coupling is None:
            return q
        out = self.G @ np.asarray(q)
        return out if rate else out + np.array([o for _, _, o in self.coupling])

    @property
    def topology(self):
        from ..kinematics.topology import Topology

        return Topology.serial(len(self.links)) if self.parents is None else Topology(tuple(self.parents))

    def parent(self, i: int) -> int:
        return i - 1 if self.parents is None else self.parents[i]

    def __post_init__(self):
        if self.convention not in _CONVENTIONS:
            raise ValueError(f"convention must be one of {_CONVENTIONS}, got {self.convention!r}")
        links = tuple(self.links)
        if not links or not all(isinstance(lk, NumericLink) for lk in links):
            raise ValueError("links must be a non-empty sequence of NumericLink")
        object.__setattr__(self, "links", links)
        if self.coupling is not None:
            coupling = tuple((int(c), float(k), float(o)) for c, k, o in self.coupling)
            if len(coupling) != len(links) or sorted({c for c, _, _ in coupling}) != list(
                range(1 + max(c for c, _, _ in coupling))
            ):
                raise ValueError(f"coupling must give each link a coordinate (0, 1, ... each used), got {coupling}")
            object.__setattr__(self, "coupling", coupling)
        if self.parents is not None:
            parents = tuple(int(p) for p in self.parents)
            if len(parents) != len(links) or any(not (-1 <= p < i) for i, p in enumerate(parents)):
                raise ValueError(f"parents must give each link -1 or an earlier link, got {parents}")
            object.__setattr__(self, "parents", parents)
        object.__setattr__(self, "gravity", _finite_array(self.gravity, (3,), "gravity"))
        if self.tool is not None:
            size = 6 if self.convention == "urdf" else 4
            object.__setattr__(self, "tool", tuple(float(v) for v in _finite_array(self.tool, (size,), "tool")))


# ----------------------------------------------------------------------------- kinematics
def _rx(al):
    c, s = np.cos(al), np.sin(al)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(th):
    c, s = np.cos(th), np.sin(th)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _rot(axis, angle):
    """(4,4) rotation by angle about a unit axis (Rodrigues)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    t = np.eye(4)
    t[:3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    return t


def _urdf_origin(xyz, rpy):
    """(4,4) URDF origin: translation, then R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    t = _rot((0, 0, 1), y) @ _rot((0, 1, 0), p) @ _rot((1, 0, 0), r)
    t[:3, 3] = xyz
    return t


def _trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = (x, y, z)
    return t


def _dh(convention, alpha, a, d, theta):
    """(4,4) transform of one DH row in the given convention."""
    if convention == "modified_dh":
        return _rx(alpha) @ _trans(a, 0, 0) @ _rz(theta) @ _trans(0, 0, d)  # Craig (3.6)
    return _rz(theta) @ _trans(0, 0, d) @ _trans(a, 0, 0) @ _rx(alpha)


def _post(chain, i):
    """(4,4) constant transform from joint frame {i'} to link frame {i} (identity for modified DH and urdf)."""
    if chain.convention in ("modified_dh", "urdf"):
        return np.eye(4)
    lk = chain.links[i]
    return _trans(lk.a, 0, 0) @ _rx(lk.alpha)


def _vec(x, n, what):
    return _finite_array(x, (n,), what)


def _joint_steps(chain, q):
    """List of n (4,4) transforms T_{p(i)', i'}(q), each joint frame in its parent's ({0'} = {0})."""
    steps = []
    for i, lk in enumerate(chain.links):
        if chain.convention == "urdf":  # {i} = {i-1} origin Rot(axis, q) (or Trans(axis q))
            axis = np.array(lk.axis)
            motion = _rot(axis, q[i]) if lk.joint == "revolute" else _trans(*(axis * q[i]))
            steps.append(_urdf_origin(lk.xyz, lk.rpy) @ motion)
            continue
        qr, qp = (q[i], 0.0) if lk.joint == "revolute" else (0.0, q[i])
        if chain.convention == "modified_dh":
            pre = (
                _rz(lk.gamma) @ _trans(0, 0, lk.b) @ _rx(lk.alpha) @ _trans(lk.a, 0, 0)
            )  # Khalil-Kleinfinger's gamma, b
        else:  # pre_i = post_{p(i)} = Tx(a_{p(i)}) Rx(alpha_{p(i)}); identity on the base
            pre = _post(chain, chain.parent(i)) if chain.parent(i) >= 0 else np.eye(4)
        steps.append(pre @ _rz(lk.theta + qr) @ _trans(0, 0, lk.d + qp))
    return steps


def _tool_step(chain):
    """(4,4) transform of the tool frame in the last joint frame {n'}."""
    if chain.tool is None:
        tool = np.eye(4)
    elif chain.convention == "urdf":
        tool = _urdf_origin(chain.tool[:3], chain.tool[3:])
    else:
        tool = _dh(chain.convention, *chain.tool)
    return _post(chain, len(chain.links) - 1) @ tool


def _mass_props(chain):
    """Per link (mass, com (3,), inertia (3,3)) re-expressed in joint frame {i'}."""
    out = []
    for i, lk in enumerate(chain.links):
        e = _post(chain, i)
        r, t = e[:3, :3], e[:3, 3]
        out.append((lk.mass, r @ lk.com + t, r @ lk.inertia @ r.T))
    return out


def _joint_frames0(chain, q):
    """(4,4) poses of the joint frames {i'} in {0}, i = 1..n, out over the parents."""
    out = []
    for i, step in enumerate(_joint_steps(chain, q)):
        p = chain.parent(i)
        out.append(step if p < 0 else out[p] @ step)
    return out


def _link_transforms(chain, q):
    """List of n (4,4) transforms 0_T_i of link frames {i} (chain's convention) in {0}."""
    q = _vec(q, len(chain.links), "q")
    return [t @ _post(chain, i) for i, t in enumerate(_joint_frames0(chain, q))]


def _tool_transform(chain, q):
    """(4,4) transform of the tool frame {n+1} in {0}."""
    q = _vec(q, len(chain.links), "q")
    return _joint_frames0(chain, q)[-1] @ _tool_step(chain)


def _jacobian(chain, q, frame="tool"):
    """(6,n) geometric Jacobian of the tool-frame origin, rows (vx, vy, vz, wx, wy, wz),
    expressed in the tool frame (frame="tool") or in {0} (frame="base").  Built column by
    column from joint axes and origins in {0}, independently of the recursion."""
    if frame not in ("tool", "base"):
        raise ValueError(f"frame must be 'tool' or 'base', got {frame!r}")
    q = _vec(q, len(chain.links), "q")
    frames = _joint_frames0(chain, q)
    tt = frames[-1] @ _tool_step(chain)
    p_tool = tt[:3, 3]
    jac = np.zeros((6, len(chain.links)))
    support = chain.topology.support(len(chain.links) - 1)
    for i, (lk, t) in enumerate(zip(chain.links, frames)):
        if i not in support:
            continue
        z, o = t[:3, :3] @ _axis(chain, i), t[:3, 3]  # joint axis and a point on it, in {0}
        if lk.joint == "revolute":
            jac[:3, i], jac[3:, i] = cross(z, p_tool - o), z
        else:
            jac[:3, i] = z
    if frame == "tool":
        r = tt[:3, :3]
        jac = np.vstack([r.T @ jac[:3], r.T @ jac[3:]])
    return jac


# ----------------------------------------------------------------------------- dynamics
def _outward(chain, q, qd, qdd, vd0, w0=None, wd0=None):
    """Outward iterations (6.45-6.50, prismatic 6.33/6.35), all in joint frames {i'}; the base
    moves with angular velocity w0 and acceleration wd0 (0 for a fixed base) and its origin
    with acceleration vd0 (−g with gravity).

    Returns per link (w, wd, vd, vcd, F, N), each (3,): angular velocity, angular
    acceleration, origin acceleration, com acceleration, inertial force and moment."""
    out = []
    root = (np.zeros(3) if w0 is None else w0, np.zeros(3) if wd0 is None else wd0, vd0)
    for i, (step, (m, pc, ic)) in enumerate(zip(_joint_steps(chain, q), _mass_props(chain))):
        par = chain.parent(i)  # from the parent's motion
        w, wd, vd = root if par < 0 else out[par][:3]  # 0w0 = 0w0dot = 0 (fixed base), 0v0dot = vd0
        rt, p = step[:3, :3].T, step[:3, 3]  # {i'}_R_{p(i)'} and p(i)'P_{i'}
        vd_new = rt @ (cross(wd, p) + cross(w, cross(w, p)) + vd)  # (6.47) / (6.34)
        if chain.links[i].joint == "revolute":
            z = _axis(chain, i)
            w_new = rt @ w + qd[i] * z  # (6.45)
            wd_new = rt @ wd + cross(rt @ w, qd[i] * z) + qdd[i] * z  # (6.46)
        else:
            w_new = rt @ w  # (6.31), no joint term
            wd_new = rt @ wd  # (6.33)
            z = _axis(chain, i)
            vd_new = vd_new + 2.0 * cross(w_new, qd[i] * z) + qdd[i] * z  # (6.35)
        w, wd, vd = w_new, wd_new, vd_new
        vcd = cross(wd, pc) + cross(w, cross(w, pc)) + vd  # (6.48)
        out.append((w, wd, vd, vcd, m * vcd, ic @ wd + cross(w, ic @ w)))  # (6.49), (6.50)
    return out


def _state(chain, q, qd, qdd):
    n = len(chain.links)
    return _vec(q, n, "q"), _vec(qd, n, "qd"), _vec(qdd, n, "qdd")


def _inverse_dynamics(chain, q, qd, qdd, f_tip=None, *, gravity=True, friction=True):
    """Joint torques/forces tau (n,) for joint positions q, velocities qd, accelerations qdd (n,).

    f_tip (6,): force (first 3, N) and moment (last 3, N m) exerted BY the end effector ON the
    environment at the tool origin, in the tool frame (Craig's f_{n+1}, n_{n+1}); None = 0.
    gravity=True uses 0v0dot = -g (6.5 "Inclusion of gravity forces"); friction adds (6.112).
    """
    q, qd, qdd = _state(chain, q, qd, qdd)
    wrench = np.zeros(6) if f_tip is None else _finite_array(f_tip, (6,), "f_tip")
    vd0 = -chain.gravity if gravity else np.zeros(3)
    links = _outward(chain, q, qd, qdd, vd0)
    props = _mass_props(chain)
    n = len(chain.links)
    steps = _joint_steps(chain, q)
    # f, n of each link about its origin: its own inertial terms, then each child's (and the
    # tool's wrench on the last link) moved in by T_{i', c'}
    fs = [links[i][4].copy() for i in range(n)]
    ns = [links[i][5] + cross(props[i][1], links[i][4]) for i in range(n)]
    tool = _tool_step(chain)
    tr, tp = tool[:3, :3], tool[:3, 3]
    fs[-1] = fs[-1] + tr @ wrench[:3]
    ns[-1] = ns[-1] + tr @ wrench[3:] + cross(tp, tr @ wrench[:3])
    tau = np.zeros(n)
    for i in reversed(range(n)):  # inward iterations, children before parents
        f, nn = fs[i], ns[i]
        par = chain.parent(i)
        if par >= 0:
            r, p = steps[i][:3, :3], steps[i][:3, 3]  # p'_R_{i'} and p'P_{i'}
            rf = r @ f
            ns[par] = ns[par] + r @ nn + cross(p, rf)  # (6.52)
            fs[par] = fs[par] + rf  # (6.51)
        z = _axis(chain, i)
        tau[i] = nn @ z if chain.links[i].joint == "revolute" else f @ z  # (6.53) / (6.44)
    tau = tau + np.array([lk.armature for lk in chain.links]) * qdd  # drives' rotor inertia
    if friction:
        tau = tau + _friction_terms(chain, qd)  # (6.114)
    return tau


def _link_accelerations(chain, q, qd, qdd, gravity=False):
    """Per link i = 1..n a tuple (omega, omegadot, vdot, vcdot), each (3,) in link frame {i}:
    angular velocity, angular acceleration, acceleration of the origin of {i}, acceleration
    of the centre of mass.  gravity=True includes the fictitious base acceleration -g."""
    q, qd, qdd = _state(chain, q, qd, qdd)
    vd0 = -chain.gravity if gravity else np.zeros(3)
    result = []
    for i, (w, wd, vd, vcd, _, _) in enumerate(_outward(chain, q, qd, qdd, vd0)):
        e = _post(chain, i)  # {i} = {i'} e  (identity for modified DH)
        rt, t = e[:3, :3].T, e[:3, 3]
        vd_i = vd + cross(wd, t) + cross(w, cross(w, t))  # (6.12)
        result.append((rt @ w, rt @ wd, rt @ vd_i, rt @ vcd))
    return result


def _friction_terms(chain, qd):
    """F (n,) = viscous*qd + coulomb (qd > 0), - coulomb_negative (qd < 0), 0 at rest (6.112)."""
    qd = _vec(qd, len(chain.links), "qd")
    v = np.array([lk.viscous for lk in chain.links])
    cp = np.array([lk.coulomb for lk in chain.links])
    cn = np.array([lk.coulomb_negative for lk in chain.links])
    return v * qd + np.where(qd > 0, cp, 0.0) - np.where(qd < 0, cn, 0.0)


def mass_matrix(chain, q):
    """M (n,n): column j = inverse_dynamics(q, 0, e_j) without gravity and friction (6.59), armature included."""
    n = chain.nv
    zero = np.zeros(n)
    return np.column_stack(
        [inverse_dynamics(chain, q, zero, np.eye(n)[j], gravity=False, friction=False) for j in range(n)]
    )


def gravity_terms(chain, q):
    """G (n,): inverse_dynamics(q, 0, 0) with gravity, without friction (6.59)."""
    zero = np.zeros(chain.nv)
    return inverse_dynamics(chain, q, zero, zero, gravity=True, friction=False)


def velocity_terms(chain, q, qd):
    """V (n,): centrifugal + Coriolis terms, inverse_dynamics(q, qd, 0) without gravity/friction."""
    zero = np.zeros(chain.nv)
    return inverse_dynamics(chain, q, qd, zero, gravity=False, friction=False)


def forward_dynamics(chain, q, qd, tau):
    """qdd (n,) = M^{-1} (tau - V - G - F) (6.114), solved with numpy.linalg.solve."""
    n = chain.nv
    tau = _vec(tau, n, "tau")
    rhs = tau - velocity_terms(chain, q, qd) - gravity_terms(chain, q) - friction_terms(chain, qd)
    return np.linalg.solve(mass_matrix(chain, q), rhs)


def _kinetic_energy(chain, q, qd):
    """Kinetic energy (J) = sum 1/2 m v_c.v_c + 1/2 w.I w (6.69), from link velocities
    propagated outward (Craig ch. 5), not from M."""
    n = len(chain.links)
    q, qd = _vec(q, n, "q"), _vec(qd, n, "qd")
    k, vel = 0.0, []
    for i, (step, (m, pc, ic)) in enumerate(zip(_joint_steps(chain, q), _mass_props(chain))):
        par = chain.parent(i)
        w, v = (np.zeros(3), np.zeros(3)) if par < 0 else vel[par]
        rt, p = step[:3, :3].T, step[:3, 3]
        v = rt @ (v + cross(w, p))  # origin velocity (ch. 5 propagation)
        w = rt @ w
        if chain.links[i].joint == "revolute":
            w = w + qd[i] * _axis(chain, i)  # cf. (6.31)
        else:
            v = v + qd[i] * _axis(chain, i)  # sliding joint adds d_dot Z
        vel.append((w, v))
        vc = v + cross(w, pc)
        k += 0.5 * m * vc @ vc + 0.5 * w @ ic @ w  # (6.69)
        k += 0.5 * chain.links[i].armature * qd[i] ** 2  # the drive's rotor
    return float(k)


def _potential_energy(chain, q):
    """Potential energy (J) = -sum m_i g . 0P_Ci (6.73), reference constant 0."""
    q = _vec(q, len(chain.links), "q")
    u = 0.0
    for t, (m, pc, _) in zip(_joint_frames0(chain, q), _mass_props(chain)):
        u -= m * chain.gravity @ (t[:3, :3] @ pc + t[:3, 3])
    return float(u)


# ----------------------------------------------------------------------------- linear in the parameters
#: the ten inertial parameters of a link, in regressor order: m, m·P_C, the tensor about the
#: link-frame origin (elements, 6.25)
_UNIT_TENSOR = {4: (0, 0), 5: (0, 1), 6: (0, 2), 7: (1, 1), 8: (1, 2), 9: (2, 2)}


def _unit_parameters(k):
    """(m, ms (3,), J° (3,3)) of the unit parameter k (0..9) of a link, in its link frame {i}."""
    m, ms, J = 0.0, np.zeros(3), np.zeros((3, 3))
    if k == 0:
        m = 1.0
    elif k <= 3:
        ms[k - 1] = 1.0
    else:
        a, b = _UNIT_TENSOR[k]
        J[a, b] = J[b, a] = 1.0
    return m, ms, J


def _in_joint_frame(chain, i, m, ms, J):
    """(m, ms, J°) of link i moved from its link frame {i} to its joint frame {i'} (standard DH:
    {i} = {i'} post_i): first moment and origin tensor are linear in (m, ms, J°)."""
    e = _post(chain, i)
    r, t = e[:3, :3], e[:3, 3]
    rms = r @ ms
    J2 = (
        r @ J @ r.T
        + 2.0 * (t @ rms) * np.eye(3)
        - np.outer(rms, t)
        - np.outer(t, rms)
        + m * ((t @ t) * np.eye(3) - np.outer(t, t))
    )
    return m, rms + m * t, J2


def _regressor(chain, q, qd, qdd, drives=(), *, gravity=True, friction=True, magnitudes=False):
    """Y (n × (12n + len(drives))) with τ = Y π exactly (π of :func:`symdyn.verify.check.chain_parameters`:
    per link m, m·P_C, the tensor about the link-frame origin; fv, fc per joint; then the drives'
    ("Ia", i) armature and ("fcn", i) negative Coulomb levels).

    Column by column, each with one unit parameter and every other zero (so no mass is needed
    to divide a first moment by), through Newton–Euler in its first-moment form: about each
    joint frame's origin, F = m v̇ + ω̇ × ms + ω × (ω × ms) and N = J° ω̇ + ω × J° ω + ms × v̇
    (6.49–6.50 moved from the centre of mass to the origin), then (6.51)–(6.53) inward. The
    accelerations (6.45–6.47) do not depend on π and are propagated once.

    ``magnitudes``: each entry is instead the length of the moment (or force) vector that the
    torque (force) projects onto the joint axis, and friction and armature entries are absolute
    values: the size of the terms of τ, against which its rounding is judged (a torque that
    vanishes because the moment is normal to the axis still has the moment's size)."""
    q, qd, qdd = _state(chain, q, qd, qdd)
    n = len(chain.links)
    vd0 = -chain.gravity if gravity else np.zeros(3)
    kin = [(w, wd, vd) for (w, wd, vd, _, _, _) in _outward(chain, q, qd, qdd, vd0)]
    steps = _joint_steps(chain, q)
    topology = chain.topology
    asym = {i for kind, i in drives if kind == "fcn"}
    Y = np.zeros((n, 12 * n + len(drives)))
    for j in range(n):  # link j's parameters move only the joints that support it
        w, wd, vd = kin[j]
        for k in range(10):
            m, ms, J = _in_joint_frame(chain, j, *_unit_parameters(k))
            f = m * vd + cross(wd, ms) + cross(w, cross(w, ms))
            nn = J @ wd + cross(w, J @ w) + cross(ms, vd)
            below = j
            for i in reversed(topology.support(j)):
                if i < j:  # (6.51), (6.52) with link i's own parameters zero
                    r, p = steps[below][:3, :3], steps[below][:3, 3]
                    rf = r @ f
                    nn, f = r @ nn + cross(p, rf), rf
                    below = i
                z = _axis(chain, i)
                v = nn if chain.links[i].joint == "revolute" else f
                Y[i, 10 * j + k] = np.linalg.norm(v) if magnitudes else v @ z  # (6.53) / (6.44)
    if friction:
        for i in range(n):
            Y[i, 10 * n + 2 * i] = qd[i]
            Y[i, 10 * n + 2 * i + 1] = (1.0 if qd[i] > 0 else 0.0) if i in asym else float(np.sign(qd[i]))
    for c, (kind, i) in enumerate(drives):
        if kind == "Ia":
            Y[i, 12 * n + c] = qdd[i]
        elif friction:
            Y[i, 12 * n + c] = -1.0 if qd[i] < 0 else 0.0
    return np.abs(Y) if magnitudes else Y


# ----------------------------------------------------------------------------- coordinates (mimic joints)
# The functions above the coordinates of a chain with mimic joints: the links' joint values are
# q_links = G q + offsets (rates G q̇, accelerations G q̈), and by virtual work the coordinates'
# forces are Gᵀ times the links' (the leader's gains multiplier·τ_mimic).


def _coordinates(chain, *arrays):
    return [_vec(x, chain.nv, name) for x, name in zip(arrays, ("q", "qd", "qdd"))]


def inverse_dynamics(chain, q, qd, qdd, f_tip=None, *, gravity=True, friction=True):
    """Joint torques/forces tau (nv,) for joint positions q, velocities qd, accelerations qdd (nv,).

    f_tip (6,): force (first 3, N) and moment (last 3, N m) exerted BY the end effector ON the
    environment at the tool origin, in the tool frame (Craig's f_{n+1}, n_{n+1}); None = 0.
    gravity=True uses 0v0dot = -g (6.5 "Inclusion of gravity forces"); friction adds (6.112).
    Mimic joints: the links' torques projected, tau = Gᵀ tau_links(G q + o, G qd, G qdd)."""
    if chain.coupling is None:
        return _inverse_dynamics(chain, q, qd, qdd, f_tip, gravity=gravity, friction=friction)
    q, qd, qdd = _coordinates(chain, q, qd, qdd)
    return chain.G.T @ _inverse_dynamics(
        chain,
        chain.expand(q),
        chain.expand(qd, True),
        chain.expand(qdd, True),
        f_tip,
        gravity=gravity,
        friction=friction,
    )


def friction_terms(chain, qd):
    """F (nv,) = viscous*qd + coulomb (qd > 0), - coulomb_negative (qd < 0), 0 at rest (6.112);
    mimic joints' friction through Gᵀ."""
    if chain.coupling is None:
        return _friction_terms(chain, qd)
    (qd,) = _coordinates(chain, qd)
    return chain.G.T @ _friction_terms(chain, chain.expand(qd, True))


def link_accelerations(chain, q, qd, qdd, gravity=False):
    """Per link (omega, omegadot, vdot, vcdot) in its link frame (see _link_accelerations)."""
    if chain.coupling is None:
        return _link_accelerations(chain, q, qd, qdd, gravity)
    q, qd, qdd = _coordinates(chain, q, qd, qdd)
    return _link_accelerations(chain, chain.expand(q), chain.expand(qd, True), chain.expand(qdd, True), gravity)


def kinetic_energy(chain, q, qd):
    """Kinetic energy (J) = sum 1/2 m v_c.v_c + 1/2 w.I w (6.69) of the links, from their velocities."""
    if chain.coupling is None:
        return _kinetic_energy(chain, q, qd)
    q, qd = _coordinates(chain, q, qd)
    return _kinetic_energy(chain, chain.expand(q), chain.expand(qd, True))


def potential_energy(chain, q):
    """Potential energy (J) = -sum m_i g . 0P_Ci (6.73), reference constant 0."""
    if chain.coupling is None:
        return _potential_energy(chain, q)
    (q,) = _coordinates(chain, q)
    return _potential_energy(chain, chain.expand(q))


def link_transforms(chain, q):
    """List of (4,4) transforms 0_T_i of the link frames {i} (chain's convention) in {0}."""
    if chain.coupling is None:
        return _link_transforms(chain, q)
    (q,) = _coordinates(chain, q)
    return _link_transforms(chain, chain.expand(q))


def tool_transform(chain, q):
    """(4,4) transform of the tool frame {n+1} in {0}."""
    if chain.coupling is None:
        return _tool_transform(chain, q)
    (q,) = _coordinates(chain, q)
    return _tool_transform(chain, chain.expand(q))


def jacobian(chain, q, frame="tool"):
    """(6, nv) geometric Jacobian of the tool-frame origin, rows (vx, vy, vz, wx, wy, wz), in the
    tool frame or in {0} (see _jacobian); mimic joints: J_links G."""
    if chain.coupling is None:
        return _jacobian(chain, q, frame)
    (q,) = _coordinates(chain, q)
    return _jacobian(chain, chain.expand(q), frame) @ chain.G


def regressor(chain, q, qd, qdd, drives=(), *, gravity=True, friction=True, magnitudes=False):
    """Y (nv × (12 links + len(drives))) with τ = Y π (see _regressor); mimic joints: Gᵀ Y_links."""
    if chain.coupling is None:
        return _regressor(chain, q, qd, qdd, drives, gravity=gravity, friction=friction, magnitudes=magnitudes)
    q, qd, qdd = _coordinates(chain, q, qd, qdd)
    Y = _regressor(
        chain,
        chain.expand(q),
        chain.expand(qd, True),
        chain.expand(qdd, True),
        drives,
        gravity=gravity,
        friction=friction,
        magnitudes=magnitudes,
    )
    return (np.abs(chain.G.T) if magnitudes else chain.G.T) @ Y


# ----------------------------------------------------------------------------- floating base
def quaternion_rotation(quat) -> np.ndarray:
    """R (3, 3) of the unit quaternion (x, y, z, w), Pinocchio's order (taken as given: unit)."""
    x, y, z, w = (float(c) for c in quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def floating_inverse_dynamics(chain, base, q, v, a, *, gravity=True, friction=True):
    """τ (6 + n) of a floating-base tree in Pinocchio's free-flyer coordinates: the wrench on the
    base body (force, then moment about its origin, base axes), then the joint torques.

    ``base``: (mass, com (3,), inertia about the com (3, 3)) of the root body, in its frame; the
    links with parent −1 hang from it. q (7 + n) = base position in the world, unit quaternion
    (x, y, z, w), joints; v (6 + n) = the base's linear and angular velocity in its own axes,
    joint rates; a (6 + n) = v̇ (the base's spatial acceleration, so that the classical
    acceleration of its origin is a_lin + ω × v_lin). ``chain.gravity`` is in the world frame.
    One Newton–Euler pass with the base as the recursion's root (Featherstone's floating-base
    RNEA): ω_0 = ω, ω̇_0 = ω̇, v̇_0 = a_lin + ω × v_lin − Rᵀ g."""
    n = len(chain.links)
    q, v, a = (np.asarray(x, dtype=float) for x in (q, v, a))
    if q.shape != (7 + n,) or v.shape != (6 + n,) or a.shape != (6 + n,):
        raise ValueError(f"q, v, a must have {7 + n}, {6 + n}, {6 + n} entries, got {q.shape}, {v.shape}, {a.shape}")
    m0, c0, I0 = float(base[0]), np.asarray(base[1], dtype=float), np.asarray(base[2], dtype=float)
    R = quaternion_rotation(q[3:7])
    vl, w0, al, wd0 = v[:3], v[3:6], a[:3], a[3:6]
    vd0 = al + cross(w0, vl) - (R.T @ chain.gravity if gravity else 0.0)
    qj, qdj, qddj = q[7:], v[6:], a[6:]
    links = _outward(chain, qj, qdj, qddj, vd0, w0, wd0)
    props = _mass_props(chain)
    steps = _joint_steps(chain, qj)
    fs = [links[i][4].copy() for i in range(n)]
    ns = [links[i][5] + cross(props[i][1], links[i][4]) for i in range(n)]
    F0 = m0 * (cross(wd0, c0) + cross(w0, cross(w0, c0)) + vd0)  # the base body's own (6.48)-(6.50)
    f0, n0 = F0, I0 @ wd0 + cross(w0, I0 @ w0) + cross(c0, F0)
    tau = np.zeros(n)
    for i in reversed(range(n)):  # inward: children before parents, the roots into the base
        f, nn = fs[i], ns[i]
        r, p = steps[i][:3, :3], steps[i][:3, 3]
        rf = r @ f
        par = chain.parent(i)
        if par >= 0:
            ns[par] = ns[par] + r @ nn + cross(p, rf)  # (6.52)
            fs[par] = fs[par] + rf  # (6.51)
        else:
            n0 = n0 + r @ nn + cross(p, rf)
            f0 = f0 + rf
        z = _axis(chain, i)
        tau[i] = nn @ z if chain.links[i].joint == "revolute" else f @ z  # (6.53) / (6.44)
    tau = tau + np.array([lk.armature for lk in chain.links]) * qddj
    if friction:
        tau = tau + _friction_terms(chain, qdj)
    return np.concatenate([f0, n0, tau])


def _floating_bodies(chain, base, q, v=None):
    """Per body (the base first, then the links): (mass, world position of its com, world
    rotation of its frame, com in its frame, inertia about the com in its frame, ω and the com's
    velocity in its frame (None without v)), from the base pose q[:7] and the velocities v."""
    n = len(chain.links)
    Rw, pw = quaternion_rotation(q[3:7]), np.asarray(q[:3], dtype=float)
    props = _mass_props(chain)
    poses = _joint_frames0(chain, q[7:])
    vel = [None] * n
    w0 = v0 = None
    if v is not None:
        w0, v0 = np.asarray(v[3:6], float), np.asarray(v[:3], float)
        for i, (step, lk) in enumerate(zip(_joint_steps(chain, q[7:]), chain.links)):
            par = chain.parent(i)
            w, vo = (w0, v0) if par < 0 else vel[par]
            rt, p = step[:3, :3].T, step[:3, 3]
            z = _axis(chain, i)
            w_i = rt @ w + (v[6 + i] * z if lk.joint == "revolute" else 0.0)  # (6.45) / (6.31)
            v_i = rt @ (vo + cross(w, p)) + (v[6 + i] * z if lk.joint != "revolute" else 0.0)  # (6.30) / (6.34)
            vel[i] = (w_i, v_i)
    m0, c0, I0 = float(base[0]), np.asarray(base[1], float), np.asarray(base[2], float)
    out = [(m0, pw + Rw @ c0, Rw, c0, I0, None if v is None else (w0, v0 + cross(w0, c0)))]
    for i, (m, pc, ic) in enumerate(props):
        R = Rw @ poses[i][:3, :3]
        x = pw + Rw @ poses[i][:3, 3] + R @ pc
        motion = None if v is None else (vel[i][0], vel[i][1] + cross(vel[i][0], pc))
        out.append((m, x, R, pc, ic, motion))
    return out


def floating_center_of_mass(chain, base, q) -> np.ndarray:
    """The robot's centre of mass (3,) in the world frame (Pinocchio's centerOfMass)."""
    bodies = _floating_bodies(chain, base, np.asarray(q, float))
    total = sum(b[0] for b in bodies)
    return sum(b[0] * b[1] for b in bodies) / total


def floating_momentum(chain, base, q, v) -> np.ndarray:
    """h_g (6,): the linear momentum, then the angular momentum about the centre of mass, in world
    axes (Pinocchio's data.hg after ccrba)."""
    q, v = np.asarray(q, float), np.asarray(v, float)
    bodies = _floating_bodies(chain, base, q, v)
    c = floating_center_of_mass(chain, base, q)
    lin, ang = np.zeros(3), np.zeros(3)
    for m, x, R, _, ic, (w, vc) in bodies:
        p = m * (R @ vc)
        lin += p
        ang += R @ (ic @ w) + cross(x - c, p)
    return np.concatenate([lin, ang])


def centroidal_momentum_matrix(chain, base, q) -> np.ndarray:
    """A_g (6 x (6 + n)) with h_g = A_g v (Pinocchio's ccrba), column by column."""
    nv = 6 + len(chain.links)
    return np.column_stack([floating_momentum(chain, base, q, e) for e in np.eye(nv)])


def integrate_floating(q, v, dt) -> np.ndarray:
    """q ⊕ v dt on the manifold: the base pose times the SE(3) exponential of its body twist v dt
    (Pinocchio's integrate with a free-flyer, up to the quaternion's sign), the joints q + q̇ dt; the
    quaternion renormalised."""
    q, v = np.asarray(q, float), np.asarray(v, float)
    u, w = v[:3] * dt, v[3:6] * dt
    th = float(np.linalg.norm(w))
    W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    if th < 1e-8:  # series of the exponential's coefficients
        b, c = 0.5 - th**2 / 24, 1.0 / 6 - th**2 / 120
    else:
        b, c = (1 - np.cos(th)) / th**2, (th - np.sin(th)) / th**3
    V = np.eye(3) + b * W + c * W @ W
    R = quaternion_rotation(q[3:7])
    p = q[:3] + R @ (V @ u)
    # the quaternion: q ⊗ exp(w) with exp(w) = (sin(θ/2) w/θ, cos(θ/2)) (the sign kept along a motion;
    # Pinocchio converts the rotation matrix instead, so its quaternion may be the negative)
    half = 0.5 - th**2 / 48 if th < 1e-8 else np.sin(th / 2) / th
    ex, ey, ez, ew = half * w[0], half * w[1], half * w[2], np.cos(th / 2)
    x, y, z, r = q[3:7]
    quat = [
        r * ex + x * ew + y * ez - z * ey,
        r * ey - x * ez + y * ew + z * ex,
        r * ez + x * ey - y * ex + z * ew,
        r * ew - x * ex - y * ey - z * ez,
    ]
    quat = np.array(quat) / np.linalg.norm(quat)
    return np.concatenate([p, quat, q[7:] + v[6:] * dt])


def floating_mass_matrix(chain, base, q) -> np.ndarray:
    """M ((6 + n) x (6 + n)) of a floating-base tree: column j = τ(q, 0, e_j) without gravity."""
    nv = 6 + len(chain.links)
    zero = np.zeros(nv)
    return np.column_stack(
        [floating_inverse_dynamics(chain, base, q, zero, e, gravity=False, friction=False) for e in np.eye(nv)]
    )


def floating_forward_dynamics(chain, base, q, v, tau, *, gravity=True) -> np.ndarray:
    """a = v̇ (6 + n) = M⁻¹ (τ − h(q, v)): the base's spatial acceleration in its frame, then q̈ (a
    robot in flight: τ's base entries are the wrench applied to the base, normally 0)."""
    nv = 6 + len(chain.links)
    h = floating_inverse_dynamics(chain, base, q, v, np.zeros(nv), gravity=gravity)
    return np.linalg.solve(floating_mass_matrix(chain, base, q), np.asarray(tau, float) - h)


def floating_kinetic_energy(chain, base, q, v) -> float:
    """k = Σ ½ (m |v_C|² + ωᵀ I_C ω) over the base body and the links, from their velocities
    (6.69, 6.45/6.30 out from the base's twist), and the drives' ½ armature q̇²: Lagrange's M is
    its Hessian in v."""
    v = np.asarray(v, float)
    drives = sum(0.5 * lk.armature * v[6 + i] ** 2 for i, lk in enumerate(chain.links))  # the rotors' ½ I_a q̇²
    return float(
        drives
        + sum(
            0.5 * (m * vc @ vc + w @ ic @ w)
            for m, _, _, _, ic, (w, vc) in _floating_bodies(chain, base, np.asarray(q, float), v)
        )
    )


def floating_potential_energy(chain, base, q) -> float:
    """u = −Σ m gᵀ x_C over the base body and the links, world frame (6.73)."""
    return float(-sum(m * (chain.gravity @ x) for m, x, *_ in _floating_bodies(chain, base, np.asarray(q, float))))


def floating_frame_motion(chain, base, q, v, link: int, placement) -> tuple[np.ndarray, np.ndarray]:
    """(^WT_f (4, 4), [v; ω] (6,)) of a frame fixed to ``link`` (−1: the base body) at ``placement``
    in its link frame: its world pose and the velocity of its origin and its angular velocity in
    world axes (LOCAL_WORLD_ALIGNED), by the velocity recursion out from the base's twist."""
    q, v = np.asarray(q, float), np.asarray(v, float)
    Rw, pw = quaternion_rotation(q[3:7]), q[:3]
    w, vo, T0 = v[3:6], v[:3], np.eye(4)  # in {0}: the base's angular velocity and its origin's velocity
    if link >= 0:
        steps = _joint_steps(chain, q[7:])
        vel: list = [None] * len(chain.links)
        poses: list = [None] * len(chain.links)
        for i in chain_support(chain, link):
            par = chain.parent(i)
            wp, vp, Tp = (v[3:6], v[:3], np.eye(4)) if par < 0 else vel[par] + (poses[par],)
            rt, p = steps[i][:3, :3].T, steps[i][:3, 3]
            z = _axis(chain, i)
            rev = chain.links[i].joint == "revolute"
            vel[i] = (
                rt @ wp + (v[6 + i] * z if rev else 0.0),
                rt @ (vp + cross(wp, p)) + (0.0 if rev else v[6 + i] * z),
            )
            poses[i] = Tp @ steps[i]
        w, vo = vel[link]
        post = _post(chain, link)  # the link frame {link} in the joint frame
        T0 = poses[link] @ post
        w, vo = (
            post[:3, :3].T @ w,
            post[:3, :3].T @ (vo + cross(w, post[:3, 3])),
        )  # at the link frame's origin, in its axes
    P = np.asarray(placement, float)
    r = P[:3, 3]
    Rlink = Rw @ T0[:3, :3]
    Tw = np.eye(4)
    Tw[:3, :3], Tw[:3, 3] = Rw, pw
    return Tw @ T0 @ P, np.concatenate([Rlink @ (vo + cross(w, r)), Rlink @ w])


def chain_support(chain, i: int) -> list[int]:
    """Link i and its ancestors, from the base outward."""
    out = []
    while i >= 0:
        out.append(i)
        i = chain.parent(i)
    return out[::-1]


def frame_placements(robot: Robot, values: Mapping[sp.Symbol, float]) -> dict[str, tuple[int, np.ndarray]]:
    """Frame identifier -> (link, 4×4 placement in the link frame {link}) of every operational
    frame, numerically: the description's ``frames``, else the tool of a chain."""
    from ..kinematics.operational import frame_identifiers

    def f(e):
        return float(sp.sympify(e).xreplace(dict(values)))

    out = {}
    if robot.frames:
        for ident, fr in zip(frame_identifiers(fr.name for fr in robot.frames), robot.frames):
            out[ident] = (fr.link, _urdf_origin([f(c) for c in fr.origin.xyz], [f(c) for c in fr.origin.rpy]))
    elif robot.frame_names:
        tool = robot.tool
        if tool is None:
            T = np.eye(4)
        elif tool.origin is not None:
            T = _urdf_origin([f(c) for c in tool.origin.xyz], [f(c) for c in tool.origin.rpy])
        else:
            T = _dh(robot.convention, *(f(getattr(tool.dh, k)) for k in ("alpha", "a", "d", "theta")))
        out[frame_identifiers(robot.frame_names)[0]] = (robot.dof - 1, T)
    return out
