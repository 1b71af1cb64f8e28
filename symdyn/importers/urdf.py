"""Import a robot from a URDF file into a symdyn description (convention: urdf), whole.

The moving chain runs from the base link to the tip link through revolute, continuous and
prismatic joints. Everything else of the robot below the base is kept as rigid mass:

* every joint of the base's subtree that is not on the base→tip route is *locked* (at 0, at
  its ``--lock`` value, or, for a mimic joint, at ``multiplier·leader + offset``), and the
  bodies it carries are merged into the chain link they are then rigidly attached to
  (masses added, centres of mass combined, inertias moved with the parallel-axis theorem
  (6.26) and rotated into that link's frame), like the links on fixed joints;
* ``drop`` leaves the subtree at a link out on purpose (e.g. a gripper the user models as a
  payload);
* joints above the base, of any type (floating and planar included), are ignored; the
  base's orientation in the root frame, with those joints at 0 (or their ``--lock``
  values), sets the gravity vector written into the description (URDF's root frame has
  gravity along −Z);
* links without ``<inertial>`` or with zero mass are massless.

Fixed transforms between moving joints are composed into the next joint's origin or into
the tool. Joint limits, damping (→ friction.viscous) and friction (→ friction.coulomb) are
carried over. Numbers are written as the shortest decimal that reads back as the same
double. The XML is read with the standard library's parser; the description is written by
the YAML emitter (no text is formatted into YAML), so no name can inject keys.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..description.fields import MAX_MAGNITUDE
from ..description.inertia import NEGLIGIBLE_INERTIA
from ..errors import SymdynError
from ..inputs import read_limited
from ..model import TASK_COMPONENTS

__all__ = ["import_urdf", "read_urdf", "list_urdf", "UrdfImport", "URDF_JOINT_TYPES", "rpy_of", "where_in_urdf"]

MOVING = ("revolute", "continuous", "prismatic")
URDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
#: URDF root frames have gravity along -Z
ROOT_GRAVITY = np.array([0.0, 0.0, -1.0])
MAX_FILE_BYTES = 50_000_000
#: a number of a URDF attribute: ASCII digits, a point, an exponent
_URDF_NUMBER = re.compile(r"[-+]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?")


@dataclass
class _Inertial:
    """A rigid body: mass, centre of mass and inertia about it (in some frame's axes)."""

    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))

    def moved(self, T: np.ndarray) -> "_Inertial":
        """The same body seen from a frame in which this one's frame sits at T (4×4)."""
        R, p = T[:3, :3], T[:3, 3]
        return _Inertial(self.mass, R @ self.com + p, R @ self.inertia @ R.T)

    def __add__(self, other: "_Inertial") -> "_Inertial":
        if other.mass == 0:
            return self
        if self.mass == 0:
            return other
        m = self.mass + other.mass
        c = (self.mass * self.com + other.mass * other.com) / m
        total = np.zeros((3, 3))
        for body in (self, other):
            d = body.com - c
            total += body.inertia + body.mass * (d @ d * np.eye(3) - np.outer(d, d))  # (6.26)
        return _Inertial(m, c, total)


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    """URDF fixed-axis roll, pitch, yaw: R = Rz(y) Ry(p) Rx(r)."""
    return _rz(y) @ _ry(p) @ _rx(r)


def _transform(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = _rpy(*rpy)
    T[:3, 3] = xyz
    return T


def rpy_of(R: np.ndarray) -> tuple[float, float, float]:
    """Fixed-axis roll, pitch, yaw with R = Rz(y) Ry(p) Rx(r), accurate everywhere.

    The pitch comes from atan2(−R20, ‖(R00, R10)‖), exact to rounding even at ±π/2; the roll
    from the last row (cos p times that of the roll: near gimbal lock the roll carries an
    error δ of about 1e-16 / cos p); the yaw is then fitted to the whole matrix (Rz(y) = R
    Rx(r)ᵀ Ry(p)ᵀ), which absorbs δ but for a residual of about δ cos p ≈ 1e-16, so the rebuilt
    rotation matches R to rounding.
    """
    R = np.asarray(R, float)
    cp = math.hypot(R[0, 0], R[1, 0])
    p = math.atan2(-R[2, 0], cp)
    r = (
        math.atan2(R[2, 1], R[2, 2]) if (R[2, 1], R[2, 2]) != (0.0, 0.0) else 0.0
    )  # ill-conditioned near lock, but the yaw fit absorbs it
    M = R @ _rx(r).T @ _ry(p).T
    y = math.atan2(M[1, 0], M[0, 0])
    return (r, p, y)


def _motion(kind: str, axis: np.ndarray, value: float) -> np.ndarray:
    """The joint's motion (4×4) at ``value``: a rotation about or a translation along ``axis``."""
    T = np.eye(4)
    if value == 0 or kind not in MOVING:
        return T
    if kind == "prismatic":
        T[:3, 3] = axis * value
        return T
    K = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    T[:3, :3] = np.eye(3) + math.sin(value) * K + (1 - math.cos(value)) * (K @ K)
    return T


@dataclass
class _Joint:
    name: str
    kind: str
    parent: str
    child: str
    origin: np.ndarray  # 4×4
    raw_origin: tuple[list[float], list[float]]  # the file's xyz and rpy numbers
    axis: np.ndarray
    element: ET.Element
    mimic: tuple[str, float, float] | None = None  # (leader, multiplier, offset)


@dataclass
class UrdfImport:
    """What :func:`read_urdf` made of a URDF.

    text: the description (YAML); warnings: one line each; summary: lines for the user
    (chain, locked, merged, dropped, ignored, gravity); the other fields are the data behind
    the summary: the chain's joints, locked joints with their values, merged and dropped
    links, ignored joints, the total moving mass and the gravity direction in the base.
    """

    text: str
    warnings: list[str]
    summary: list[str]
    name: str
    base: str
    tip: str
    joints: list[str]
    locked: dict[str, float]
    merged: dict[str, str]
    dropped: list[str]
    ignored: list[str]
    mass: float
    gravity: tuple[float, float, float]
    #: tree mode: the operational frames (name -> URDF link) written into ``frames``
    frames: dict[str, str] = field(default_factory=dict)
    tree: bool = False
    #: the joint of each description link, in order (``joints`` and the mimic joints that follow them)
    link_joints: list[str] = field(default_factory=list)


class _Reader:
    def __init__(self, path: str):
        self.path = path

    def fail(self, where: str, message: str) -> SymdynError:
        return SymdynError(self.path, where, message)

    def numbers(self, el, attr: str, count: int, where: str, default=None) -> list[float]:
        text = el.get(attr) if el is not None else None
        if text is None:
            if default is None:
                raise self.fail(where, f"missing attribute {_q(attr)}")
            return list(default)
        parts = text.split()
        if not all(_URDF_NUMBER.fullmatch(x) for x in parts):  # float() would take 1_0, ٣ or ｜１ too
            raise self.fail(where, f"{attr}: malformed number in {_shown(text)}")
        values = [float(x) for x in parts]
        if len(values) != count:
            raise self.fail(where, f"{attr}: needs {count} numbers, got {len(values)} in {_shown(text)}")
        if not all(math.isfinite(v) for v in values):
            raise self.fail(where, f"{attr}: numbers must be finite, got {_shown(text)}")
        if not all(
            abs(v) <= MAX_MAGNITUDE for v in values
        ):  # the description's own bound, said here before any arithmetic
            raise self.fail(
                where,
                f"{attr}: out of range: magnitude above {MAX_MAGNITUDE:g} in {_shown(text)} "
                "(generated code computes in double precision)",
            )
        return values

    def number(self, el, attr: str, where: str, default=None) -> float | None:
        if el is None or el.get(attr) is None:
            return default
        return self.numbers(el, attr, 1, where)[0]

    def origin(self, el, where: str) -> tuple[np.ndarray, tuple[list[float], list[float]]]:
        o = el.find("origin") if el is not None else None
        xyz = self.numbers(o, "xyz", 3, f"{where} origin", (0, 0, 0))
        rpy = self.numbers(o, "rpy", 3, f"{where} origin", (0, 0, 0))
        return _transform(xyz, rpy), (xyz, rpy)

    def inertial(self, link: ET.Element, where: str, warnings: list[str]) -> _Inertial:
        """The link's body in its own frame; massless (zero) without <inertial> or with mass 0."""
        el = link.find("inertial")
        if el is None:
            return _Inertial()
        T, _ = self.origin(el, f"{where} inertial")
        mass = self.number(el.find("mass"), "value", f"{where} inertial mass")
        if mass is None:
            raise self.fail(f"{where} inertial", "missing <mass value=...>")
        if mass < 0:
            raise self.fail(f"{where} inertial mass", f"must not be negative, got {mass:g}")
        ie = el.find("inertia")
        v = {k: self.number(ie, k, f"{where} inertia", 0.0) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        I = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]])
        if mass == 0:
            if np.any(I != 0):
                warnings.append(f"{where} has mass 0 and a non-zero inertia: taken as massless")
            return _Inertial()
        if ie is None:
            raise self.fail(f"{where} inertial", "missing <inertia>")
        eig = np.linalg.eigvalsh(I)
        if np.abs(eig).max() <= NEGLIGIBLE_INERTIA:  # rounding noise: a point mass
            I = np.zeros((3, 3))
        elif eig.min() < -max(1e-9 * np.abs(eig).max(), NEGLIGIBLE_INERTIA):
            raise self.fail(
                f"{where} inertia",
                f"inertia tensor is not positive semidefinite (principal moments {', '.join(f'{x:.6g}' for x in eig)})",
            )
        R = T[:3, :3]
        return _Inertial(mass, T[:3, 3].copy(), R @ I @ R.T)


def _shown(text: str) -> str:
    text = text if len(text) <= 40 else text[:37] + "..."
    return repr(text)


def _safe_name(name: str) -> str:
    """A robot name: [a-z][a-z0-9_]*, no double underscores (reserved in C and C++)."""
    n = re.sub(r"_+", "_", re.sub(r"[^a-z0-9_]", "_", name.lower())).strip("_")
    if not n or not re.match(r"[a-z]", n[0]):
        n = "robot_" + n
    return n[:64].rstrip("_")


_LINK_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-]*")


def _link_name(name: str, taken: set[str]) -> str:
    """A description link name (letters, digits, '_', '-', '.'), unique."""
    n = name if _LINK_NAME.fullmatch(name) and len(name) <= 64 else re.sub(r"[^A-Za-z0-9_.\-]", "_", name)[:64]
    if not n or not re.match(r"[A-Za-z_]", n[0]):
        n = "link_" + n
    base, k = n, 2
    while n in taken:
        n = f"{base}_{k}"
        k += 1
    taken.add(n)
    return n


def _q(name) -> str:
    """A name quoted for an error message, cut when long (a URDF may hold megabytes in an attribute)."""
    text = repr(str(name))
    return text if len(text) <= 60 else text[:50] + "...'"


def _plain(text: str) -> str:
    """A name as it may appear in a comment line: printable, one line, bounded."""
    s = "".join(ch if ch.isprintable() else "?" for ch in str(text))
    return s if len(s) <= 80 else s[:77] + "..."


def _num(x: float) -> float | int:
    """The double itself (YAML writes its shortest round-trip repr); integers as ints."""
    x = float(x)
    if x == 0:
        return 0
    return int(x) if x.is_integer() and abs(x) < 1e15 else x


def _snap_rotation(R: np.ndarray) -> np.ndarray:
    """Entries within rounding (1e-15) of 0 or ±1 made exact: composed rotations stay clean."""
    out = R.copy()
    for target in (0.0, 1.0, -1.0):
        out[np.abs(out - target) < 1e-15] = target
    return out


def _symdyn_description(raw: bytes) -> bool:
    """The bytes look like a symdyn description, in YAML or JSON (a BOM and comments allowed):
    not XML, with a ``symdyn`` or ``links`` key."""
    text = raw[:65536].decode("utf-8", "replace").lstrip("\ufeff")
    body = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#")).lstrip()
    if not body or body.startswith("<"):
        return False
    return re.search(r'(?:^|[{,])\s*"?(?:symdyn|links)"?\s*:', body, re.M) is not None


def _robot_element(path: str, raw: bytes) -> ET.Element:
    """The file's <robot> element; an XML error, or a symdyn description given for a URDF, said as such."""
    try:
        root = ET.fromstring(raw)
    except ET.ParseError as exc:
        if _symdyn_description(raw):
            raise SymdynError(
                path,
                "",
                "this is a symdyn description (YAML), not a URDF: check it with "
                f"'symdyn validate {path}', derive it with 'symdyn derive {path}'",
            ) from None
        raise SymdynError(path, f"line {exc.position[0]}", f"XML syntax error: {_plain(str(exc))}") from None
    except (LookupError, ValueError) as exc:  # an unknown encoding declared in the XML header
        raise SymdynError(path, "", f"cannot decode the XML ({_plain(str(exc))})") from None
    if root.tag != "robot":
        raise SymdynError(path, "", f"not a URDF: the root element is <{_plain(root.tag)}>, expected <robot>")
    return root


class _Urdf:
    """The parsed file: links, joints, and the tree between them."""

    def __init__(self, path: str):
        self.path = path
        self.reader = _Reader(path)
        p = Path(path)
        root = _robot_element(path, read_limited(p, MAX_FILE_BYTES, "URDF file"))
        self.robot_name = root.get("name") or p.stem
        self.links: dict[str, ET.Element] = self._read_links(root)
        self.joints: dict[str, _Joint] = {}
        self.parent_joint: dict[str, str] = {}
        self.children: dict[str, list[str]] = {name: [] for name in self.links}
        for el in root.findall("joint"):
            self._add_joint(el)
        self._check_leaders()
        self.roots = [name for name in self.links if name not in self.parent_joint]
        if not self.roots:
            raise SymdynError(path, "", "no root link: every link has a parent (a cycle)")
        self._check_rooted()

    def _read_links(self, root: ET.Element) -> dict[str, ET.Element]:
        """The <link> elements by name (each one named, and once)."""
        links: dict[str, ET.Element] = {}
        for el in root.findall("link"):
            name = el.get("name")
            if not name:
                raise SymdynError(self.path, "link", "a <link> without a name")
            if name in links:
                raise SymdynError(self.path, f"link {_q(name)}", "defined twice")
            links[name] = el
        return links

    def _add_joint(self, el: ET.Element) -> None:
        """A <joint> read and added to the tree: its name (unique), type, parent and child links
        (a child has one parent), origin, axis (a unit vector for a moving joint) and mimic relation."""
        path = self.path
        jname = el.get("name")
        if not jname:
            raise SymdynError(path, "joint", "a <joint> without a name")
        where = f"joint {_q(jname)}"
        if jname in self.joints:
            raise SymdynError(path, where, "defined twice (joint names must be unique)")
        kind = el.get("type")
        if kind not in URDF_JOINT_TYPES:
            raise SymdynError(
                path, where, f"unknown joint type {_shown(str(kind))} (URDF joint types: {', '.join(URDF_JOINT_TYPES)})"
            )
        pe, ce = el.find("parent"), el.find("child")
        parent = pe.get("link") if pe is not None else None
        child = ce.get("link") if ce is not None else None
        if parent not in self.links or child not in self.links:
            raise SymdynError(path, where, "parent and child must name links of this file")
        if child in self.parent_joint:
            raise SymdynError(
                path,
                where,
                f"link {_q(child)} has two parent joints (a closed loop): symdyn handles tree-shaped robots",
            )
        if child == parent:
            raise SymdynError(path, where, f"link {_q(child)} is its own parent")
        T, raw = self.reader.origin(el, where)
        axis = self._joint_axis(el, kind, where)
        mimic = self._joint_mimic(el, kind, where)
        self.parent_joint[child] = jname
        self.children[parent].append(jname)
        self.joints[jname] = _Joint(jname, kind, parent, child, T, raw, axis, el, mimic)

    def _joint_axis(self, el: ET.Element, kind: str, where: str) -> np.ndarray:
        """The joint's <axis> (default x), normalised for a moving joint (which must not have a zero one)."""
        axis = np.array(self.reader.numbers(el.find("axis"), "xyz", 3, f"{where} axis", (1, 0, 0)))
        if kind in MOVING:
            norm = float(np.linalg.norm(axis))
            if not norm > 1e-12:
                raise SymdynError(self.path, f"{where} axis", "must not be zero")
            axis = axis / norm
        return axis

    def _joint_mimic(self, el: ET.Element, kind: str, where: str) -> tuple[str, float, float] | None:
        """A moving joint's <mimic>: (leader, multiplier (default 1), offset (default 0)), or None."""
        me = el.find("mimic")
        if me is None or kind not in MOVING:
            return None
        leader = me.get("joint")
        if not leader:
            raise SymdynError(self.path, f"{where} mimic", "missing attribute 'joint'")
        return (
            leader,
            self.reader.number(me, "multiplier", f"{where} mimic", 1.0),
            self.reader.number(me, "offset", f"{where} mimic", 0.0),
        )

    def _check_leaders(self) -> None:
        """Every mimic joint follows a joint of the file."""
        for jname, j in self.joints.items():
            if j.mimic and j.mimic[0] not in self.joints:
                raise SymdynError(self.path, f"joint {_q(jname)} mimic", f"no joint named {_q(j.mimic[0])} to follow")

    def _check_rooted(self) -> None:
        """Every link hangs from a root: a cycle anywhere is a closed loop, refused."""
        state: dict[str, int] = {r: 2 for r in self.roots}  # 1 on the current walk, 2 reaches a root
        for start in self.links:
            walk, node = [], start
            while state.get(node) is None:
                state[node] = 1
                walk.append(node)
                node = self.joints[self.parent_joint[node]].parent
            if state[node] == 1:
                raise SymdynError(
                    self.path,
                    f"link {_q(node)}",
                    "the links form a cycle (a closed loop): symdyn handles tree-shaped robots",
                )
            for w in walk:
                state[w] = 2

    def ancestors(self, link: str) -> list[str]:
        """Joints from the root down to ``link`` (root first); cycles are refused."""
        route, seen, node = [], set(), link
        while node in self.parent_joint:
            if node in seen:
                raise SymdynError(self.path, f"link {_q(node)}", "the links form a cycle")
            seen.add(node)
            j = self.parent_joint[node]
            route.append(j)
            node = self.joints[j].parent
        route.reverse()
        return route

    def subtree(self, link: str) -> list[str]:
        """Links below ``link`` (itself first), depth first; cycles are refused."""
        out, stack, seen = [], [link], set()
        while stack:
            node = stack.pop()
            if node in seen:
                raise SymdynError(self.path, f"link {_q(node)}", "the links form a cycle")
            seen.add(node)
            out.append(node)
            stack.extend(self.joints[j].child for j in reversed(self.children[node]))
        return out

    def pinocchio_order(self, link: str) -> list[str]:
        """Links below ``link`` (itself first), depth first with each link's children in the
        order of their joints' names: the order in which Pinocchio's URDF parser (urdfdom keeps
        child joints sorted by name) numbers the joints, and so the coordinate order of a tree."""
        out, stack = [], [link]
        while stack:
            node = stack.pop()
            out.append(node)
            stack.extend(self.joints[j].child for j in sorted(self.children[node], reverse=True))
        return out

    def has_moving(self, joint: str) -> bool:
        return any(self.joints[j].kind in MOVING for j in self._joints_from(joint))

    def _joints_from(self, joint: str) -> list[str]:
        out, stack = [], [joint]
        while stack:
            j = stack.pop()
            out.append(j)
            stack.extend(self.children[self.joints[j].child])
        return out


#: a chain whose joint offsets add up to more than this (m) is probably written in millimetres
MILLIMETRE_REACH = 50.0
_END_EFFECTOR_WORDS = ("gripper", "finger", "hand", "jaw", "claw", "grip", "tool", "suction", "ee_", "_ee", "effector")


def _looks_like_end_effector(u: _Urdf, joint: str) -> bool:
    """A gripper or tool joint: its name or its child link's says so."""
    j = u.joints[joint]
    words = f"{joint} {j.child}".lower()
    return any(w in words for w in _END_EFFECTOR_WORDS)


def _default_tip(u: _Urdf, base: str) -> str:
    """The end of the unique chain of moving joints below ``base``, then its unique fixed tail."""
    node = base
    while True:
        moving_below = [j for j in u.children[node] if u.has_moving(j)]
        if not moving_below:
            break
        if len(moving_below) > 1:
            ends = [leaf for j in moving_below for leaf in _branch_ends(u, u.joints[j].child)]
            raise SymdynError(
                u.path,
                f"link {_q(node)}",
                f"the chain branches (ends: {_listing([_plain(e) for e in ends], 6)}): "
                "choose one end with --tip LINK, or import the whole tree with --tree (--list shows it)",
            )
        node = u.joints[moving_below[0]].child
    while True:  # a unique fixed tail (flange, tool) to the tip
        fixed = [j for j in u.children[node] if u.joints[j].kind == "fixed"]
        if len(fixed) != 1 or len(u.children[node]) != 1:
            break
        node = u.joints[fixed[0]].child
    return node


def _followers(u: _Urdf, joints, coordinates: set[str]) -> dict[str, tuple[str, float, float]]:
    """Mimic joints among ``joints`` whose (ultimate) leader is a coordinate: name -> (leader,
    multiplier, offset), the multipliers and offsets of a mimic of a mimic composed."""
    out = {}
    for name in joints:
        j = u.joints[name]
        if j.kind not in MOVING or j.mimic is None:
            continue
        k, o, node, seen = 1.0, 0.0, name, set()
        while u.joints[node].mimic is not None:
            if node in seen or len(seen) >= 64:
                raise SymdynError(u.path, f"joint {_q(name)} mimic", "mimic joints follow each other in a cycle")
            seen.add(node)
            leader, mult, off = u.joints[node].mimic
            k, o = k * mult, k * off + o  # q_node = mult q_leader + off, composed
            node = leader
        if node in coordinates:
            out[name] = (node, k, o)
    return out


def _branch_ends(u: _Urdf, link: str) -> list[str]:
    """The deepest links below ``link`` reached through moving joints (the ends of its branches)."""
    out = []
    for node in u.subtree(link):
        if not any(u.has_moving(j) for j in u.children[node]) and (
            node == link or u.joints[u.parent_joint[node]].kind in MOVING
        ):
            out.append(node)
    return out


def _lock_values(
    u: _Urdf, locks: dict[str, float], route: set[str], relevant: set[str], warnings: list[str]
) -> dict[str, float]:
    """The value of every ``relevant`` joint that does not move with the chain: 0, its --lock
    value, or for a mimic joint multiplier·leader + offset."""
    for name, value in locks.items():
        if name not in u.joints:
            raise SymdynError(u.path, f"--lock {name}", f"no joint named {_q(name)}{_close(name, u.joints)}")
        j = u.joints[name]
        if name in route:
            raise SymdynError(
                u.path,
                f"--lock {name}",
                f"joint {_q(name)} is on the chain from the base to the tip: it moves (choose another --base or --tip "
                "to lock it)",
            )
        if j.kind not in MOVING:
            raise SymdynError(
                u.path,
                f"--lock {name}",
                f"joint {_q(name)} is {j.kind}: only revolute, continuous and prismatic joints take a lock value",
            )
        if j.mimic is not None:
            raise SymdynError(
                u.path,
                f"--lock {name}",
                f"joint {_q(name)} follows joint {_q(j.mimic[0])} (mimic): lock {_q(j.mimic[0])} instead",
            )
        if not math.isfinite(value):
            raise SymdynError(u.path, f"--lock {name}", f"value must be finite, got {_q(value)}")
        if name not in relevant and not any(u.joints[m].mimic and u.joints[m].mimic[0] == name for m in relevant):
            warnings.append(
                f"--lock {name}: the joint is neither below nor above the base (or is dropped): the value has no effect"
            )
        limit = j.element.find("limit")
        if j.kind != "continuous" and limit is not None:
            lo = u.reader.number(limit, "lower", f"joint {_q(name)} limit")
            hi = u.reader.number(limit, "upper", f"joint {_q(name)} limit")
            if lo is not None and hi is not None and lo <= hi and not (lo - 1e-12 <= value <= hi + 1e-12):
                warnings.append(f"--lock {name}={value:g} is outside the joint's limits [{lo:g}, {hi:g}]")
    values: dict[str, float] = {}

    def value_of(name: str, stack: tuple[str, ...] = ()) -> float:
        if name in values:
            return values[name]
        j = u.joints[name]
        if j.mimic is None:
            v = locks.get(name, 0.0)
        else:
            leader = j.mimic[0]
            if leader in route:
                raise SymdynError(
                    u.path,
                    f"joint {_q(name)} mimic",
                    f"follows joint {_q(leader)} of the chain: coupled joints are not supported (leave it out with "
                    f"--drop {j.child})",
                )
            if leader in stack or leader == name:
                raise SymdynError(u.path, f"joint {_q(name)} mimic", "mimic joints follow each other in a cycle")
            if len(stack) >= 64:
                raise SymdynError(u.path, f"joint {_q(name)} mimic", "more than 64 mimic joints follow each other")
            v = j.mimic[1] * value_of(leader, stack + (name,)) + j.mimic[2]
        values[name] = v
        return v

    for name in sorted(relevant):
        if name not in route and u.joints[name].kind in MOVING:
            value_of(name)
    return values


def _has_mass(link: ET.Element) -> bool:
    """The link declares a positive mass (read leniently: bodies on the base are only listed)."""
    mass = link.find("inertial/mass")
    try:
        return mass is not None and float(mass.get("value", "0")) > 0
    except ValueError:
        return False


def _close(name: str, known) -> str:
    import difflib

    hint = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f" (did you mean {_q(hint[0])}?)" if hint else ""


@dataclass(frozen=True)
class _Selection:
    """What of the URDF moves: ``route`` is the joints from ``base`` to ``tip`` in order (a tree:
    its coordinates and the mimic joints that follow one, in Pinocchio's order; its tip is the
    base), ``moving`` its revolute, continuous and prismatic ones (chain link k is the child of
    moving[k - 1], ``index`` maps each to its k); ``above``: the joints from the root down to the
    base; ``followers``: mimic joint -> (leader, multiplier, offset)."""

    base: str
    tip: str
    tip_given: bool
    above: list[str]
    route: list[str]
    route_links: set[str]
    followers: dict[str, tuple[str, float, float]]
    dropped: list[str]
    moving: list[str]
    index: dict[str, int]
    tree: bool
    floating: bool

    @property
    def coordinates(self) -> list[str]:
        """The moving joints that are coordinates (not mimic joints)."""
        return [j for j in self.moving if j not in self.followers]


@dataclass(frozen=True)
class _Placed:
    """The bodies below the base: each link's owner (0 = the base, k = chain link k) and its frame
    in the owner's frame; the body of each chain link (0: the base's), the links merged into a
    chain link (link -> chain link) and the links with mass fixed to a fixed base (not used)."""

    owner: dict[str, int]
    frame: dict[str, np.ndarray]
    bodies: list[_Inertial]
    merged: dict[str, str]
    on_base: list[str]


def read_urdf(
    path: str | Path,
    *,
    base: str | None = None,
    tip: str | None = None,
    lock: dict[str, float] | None = None,
    drop: list[str] | tuple[str, ...] = (),
    task: list[str] | tuple[str, ...] | None = None,
    symbolic: bool = False,
    name: str | None = None,
    tolerance: float | None = None,
    tree: bool = False,
    frames: list[str] | tuple[str, ...] | None = None,
    floating: bool = False,
) -> UrdfImport:
    """The whole robot below ``base`` as a symdyn description: the base→tip chain moving,
    every other joint locked and its bodies merged (see the module docstring); with ``tree``,
    every moving joint below the base that is not locked moves (a kinematic tree).

    Args:
        path: the URDF file.
        base, tip: links; default the root link and the end of the unique moving chain.
        lock: joint name → value (rad or m) for joints that do not move with the chain.
        drop: links whose whole subtree is left out.
        task: Cartesian task components (vx vy vz wx wy wz) in the tool frame.
        symbolic: masses, centres of mass and inertias as declared symbolic parameters.
        name: the robot name (default: the URDF's robot name, made a C identifier).
        tolerance: written as the description's ``tolerance`` (structure recovery, rad): the
            URDF's near right angles (1.5708 for pi/2) within it are taken as exact.
        tree: every revolute, continuous and prismatic joint below the base is a coordinate,
            except the ``lock``ed ones, in Pinocchio's order (depth first, siblings by joint
            name); the links carry ``parent``; there is no tool (``tip`` and ``task`` are refused).
        frames: tree mode: links made operational frames (default: the tree's leaves, the
            fingertips, feet and tool links).
        floating: tree mode: the base link becomes a floating base body (``base: {joint:
            floating}``), joined to the world by a free-flyer, with the links fixed to it merged
            into it; gravity is the world's −Z (the joints above the base are ignored).
    """
    path = str(path)
    u = _Urdf(path)
    warnings: list[str] = []
    base = _base_link(u, base)
    _check_modes(path, tip, task, frames, tree, floating)
    sel = _selected(u, base, tip, drop, lock, tree, floating)
    below = _joints_below(u, base, sel.dropped)
    values = _lock_values(u, dict(lock or {}), set(sel.route), below | set(sel.above), warnings)
    _require_moving(u, sel)
    placed = _placed_bodies(u, sel, values, warnings)
    read = _Read(u=u, sel=sel, below=below, values=values, placed=placed, gdir=_gravity_direction(u, sel, values))
    described = _description(read, name, symbolic, tolerance, frames, task, warnings)
    return _report(read, described, name, warnings)


@dataclass(frozen=True)
class _Read:
    """The URDF as the import reads it: the parsed file, what moves (``sel``), the joints below the
    base that are not dropped, the locked (and mimic) joints' values, the bodies placed on the
    chain links and gravity's direction in the base frame."""

    u: _Urdf
    sel: _Selection
    below: set[str]
    values: dict[str, float]
    placed: _Placed
    gdir: np.ndarray


@dataclass(frozen=True)
class _Described:
    """The description made of the URDF: its fields (``doc``, written as YAML), the robot's name and
    the operational frames (frame name -> URDF link)."""

    doc: dict
    robot_name: str
    frame_links: dict[str, str]


def _description(read: _Read, name: str | None, symbolic: bool, tolerance, frames, task, warnings) -> _Described:
    """The description's fields: format, name, tolerance, gravity and parameters, a floating base's
    body, the links, a tree's operational frames and the Cartesian task."""
    u, sel, placed = read.u, read.sel, read.placed
    written = _written_names(u, sel, warnings)
    params: dict = {"g": 9.81}
    links = _link_entries(u, sel, placed, written, symbolic, params, warnings)
    robot_name = _safe_name(name) if name else _safe_name(u.robot_name)
    doc = _document(robot_name, tolerance, read.gdir, params)
    if sel.floating:
        doc["base"] = _floating_entry(placed.bodies[0], written[0], symbolic, params, u.path)
    doc["links"] = links
    frame_links = _operational_frames(doc, u, sel, placed, written, frames)
    if task is not None:
        doc["task"] = {"frame": "tool", "components": _task_components(u.path, task, len(sel.moving))}
    return _Described(doc=doc, robot_name=robot_name, frame_links=frame_links)


def _report(read: _Read, described: _Described, name: str | None, warnings: list[str]) -> UrdfImport:
    """The import's result: the description's text (its header, then the YAML), what was locked,
    merged, dropped and ignored, the summary lines and the warnings."""
    u, sel, placed = read.u, read.sel, read.placed
    route = set(sel.route)
    locked = {
        jn: read.values.get(jn, 0.0)
        for jn in u.joints
        if jn in read.below and jn not in route and u.joints[jn].kind != "fixed"
    }
    ignored = _ignored_joints(u, sel.base, sel.above)
    mass = float(sum(b.mass for b in (placed.bodies if sel.floating else placed.bodies[1:])))
    coordinates = sel.coordinates
    summary = _summary(
        u,
        sel.base,
        sel.tip,
        coordinates,
        locked,
        placed.merged,
        sel.dropped,
        sel.above,
        placed.on_base,
        mass,
        read.gdir,
        len(ignored) - len(sel.above),
        described.frame_links if sel.tree else None,
        sel.floating,
    )
    _summary_notes(summary, u, sel, name, described.robot_name)
    _warn_millimetres(u, sel, warnings)
    text = _header(u, sel, u.path, len(locked), len(placed.merged)) + yaml.safe_dump(
        described.doc, sort_keys=False, default_flow_style=None, width=100, allow_unicode=False
    )
    return UrdfImport(
        text=text,
        warnings=warnings,
        summary=summary,
        name=described.robot_name,
        base=sel.base,
        tip=sel.tip,
        joints=coordinates,
        locked=locked,
        merged=placed.merged,
        dropped=sel.dropped,
        ignored=ignored,
        mass=mass,
        gravity=tuple(float(c) for c in read.gdir),
        frames=described.frame_links,
        tree=sel.tree,
        link_joints=list(sel.moving),
    )


def _base_link(u: _Urdf, base: str | None) -> str:
    """The base link: the one given (a link of the file), else the file's only root."""
    if base is None:
        if len(u.roots) != 1:
            raise SymdynError(
                u.path,
                "",
                f"{len(u.roots)} root links ({', '.join(u.roots[:5])}"
                f"{', ...' if len(u.roots) > 5 else ''}): the file is not one tree "
                "(choose --base LINK)",
            )
        return u.roots[0]
    if base not in u.links:
        raise SymdynError(u.path, "--base", f"no link named {_q(base)}{_close(base, u.links)}")
    return base


def _check_modes(path: str, tip, task, frames, tree: bool, floating: bool) -> None:
    """The options that go with --tree only (--frames, --floating) or with a chain only (--tip, --task)."""
    if frames is not None and not tree:
        raise SymdynError(
            path, "--frames", "operational frames are for trees: give --tree (a chain's frame is its --tip)"
        )
    if tree and tip is not None:
        raise SymdynError(
            path,
            "--tip",
            "with --tree every joint below the base moves and there is no tool: name the frames with --frames",
        )
    if tree and task is not None:
        raise SymdynError(path, "--task", "a tree has no tool frame for a Cartesian task (use the frame Jacobians)")
    if floating and not tree:
        raise SymdynError(path, "--floating", "a floating base is imported with the whole tree: give --tree as well")


def _selected(u: _Urdf, base: str, tip: str | None, drop, lock, tree: bool, floating: bool) -> _Selection:
    """What moves below ``base``: a tree's coordinates and mimic joints, or the chain to ``tip``
    (default: the end of the unique moving chain); the route's joints and the dropped links checked."""
    tip_given = tip is not None
    below_base = set(u.subtree(base))
    above = u.ancestors(base)
    if tree:
        tip = base
        route, followers = _tree_route(u, base, below_base, drop, lock)
    else:
        tip = _chain_tip(u, base, tip, below_base)
        route, followers = u.ancestors(tip)[len(above) :], {}
    route_links = {base} | {u.joints[j].child for j in route}
    _check_route(u, route, base, tip, tree)
    dropped = _dropped_links(u, drop, base, tip, below_base, route_links, tree)
    moving = [j for j in route if u.joints[j].kind in MOVING]
    return _Selection(
        base=base,
        tip=tip,
        tip_given=tip_given,
        above=above,
        route=route,
        route_links=route_links,
        followers=followers,
        dropped=dropped,
        moving=moving,
        index={j: k for k, j in enumerate(moving, start=1)},
        tree=tree,
        floating=floating,
    )


def _tree_route(
    u: _Urdf, base: str, below_base: set[str], drop, lock
) -> tuple[list[str], dict[str, tuple[str, float, float]]]:
    """A tree's route, in Pinocchio's order: its coordinates (the moving joints below the base,
    outside the dropped subtrees, that are neither locked nor mimic joints) and the mimic joints
    that follow one of them (returned too, with their leaders)."""
    kept = set(below_base)
    for link in drop:  # checked again below; a dropped subtree has no coordinates
        if link in u.links and link in kept and link != base:
            kept -= set(u.subtree(link))
    joints = [u.parent_joint[link] for link in u.pinocchio_order(base)[1:] if link in kept]
    coordinates = [
        j for j in joints if u.joints[j].kind in MOVING and j not in (lock or {}) and u.joints[j].mimic is None
    ]
    followers = _followers(u, joints, set(coordinates))
    return [j for j in joints if j in coordinates or j in followers], followers


def _chain_tip(u: _Urdf, base: str, tip: str | None, below_base: set[str]) -> str:
    """A chain's tip: the link given (below the base), else the end of the unique moving chain."""
    if tip is None:
        tip = _default_tip(u, base)
    elif tip not in u.links:
        raise SymdynError(u.path, "--tip", f"no link named {_q(tip)}{_close(tip, u.links)}")
    if tip not in below_base:
        raise SymdynError(u.path, "--tip", f"link {_q(tip)} is not below link {_q(base)}")
    return tip


def _check_route(u: _Urdf, route: list[str], base: str, tip: str, tree: bool) -> None:
    """No floating or planar joint on the route, and no mimic joint on a chain's."""
    for j in route:
        kind = u.joints[j].kind
        if kind in ("floating", "planar"):
            raise SymdynError(
                u.path,
                f"joint {_q(j)}",
                f"a {kind} joint is on the chain from {_q(base)} to {_q(tip)}: "
                "symdyn handles revolute and prismatic joints "
                "(choose a --base below it)",
            )
        if u.joints[j].mimic is not None and not tree:
            leader = u.joints[j].mimic[0]
            raise SymdynError(
                u.path,
                f"joint {_q(j)}",
                f"follows joint {_q(leader)} (mimic) and is on the chain: "
                "coupled joints are not supported on a chain "
                "(import the robot with --tree)",
            )
        if tree and kind not in MOVING:  # pragma: no cover - the tree's coordinates are moving joints
            raise AssertionError(j)


def _dropped_links(
    u: _Urdf, drop, base: str, tip: str, below_base: set[str], route_links: set[str], tree: bool
) -> list[str]:
    """The --drop links, checked: links of the file below the base, and not on a chain's route."""
    dropped: list[str] = []
    for link in drop:
        if link not in u.links:
            raise SymdynError(u.path, f"--drop {link}", f"no link named {_q(link)}{_close(link, u.links)}")
        if link not in below_base or link == base:
            raise SymdynError(u.path, f"--drop {link}", f"link {_q(link)} is not below the base {_q(base)}")
        if link in route_links and not tree:
            raise SymdynError(
                u.path,
                f"--drop {link}",
                f"link {_q(link)} is on the chain from {_q(base)} to {_q(tip)} (choose a --tip above it)",
            )
        dropped.append(link)
    return dropped


def _require_moving(u: _Urdf, sel: _Selection) -> None:
    """At least one joint moves (in a tree, one that is not locked)."""
    if sel.moving:
        return
    if sel.tree:
        raise SymdynError(
            u.path,
            "",
            f"no moving (revolute, continuous or prismatic) joint below link {_q(sel.base)} that is not locked",
        )
    if not sel.tip_given:
        raise SymdynError(u.path, "", f"no moving (revolute, continuous or prismatic) joint below link {_q(sel.base)}")
    raise SymdynError(u.path, "", f"no moving joint between {_q(sel.base)} and {_q(sel.tip)}")


def _link_frames(u: _Urdf, sel: _Selection, values: dict[str, float]) -> tuple[dict[str, int], dict[str, np.ndarray]]:
    """One walk down the subtree: each link's owner (0 = the base, k = chain link k) and its frame
    in the owner's frame, with the locked joints at their values (the dropped subtrees left out)."""
    owner: dict[str, int] = {sel.base: 0}
    frame: dict[str, np.ndarray] = {sel.base: np.eye(4)}
    skipped: set[str] = set()
    for link in u.subtree(sel.base):
        if link in skipped:
            continue
        for jname in u.children[link]:
            j = u.joints[jname]
            if j.child in sel.dropped:
                skipped.update(u.subtree(j.child))
                continue
            if jname in sel.index:
                owner[j.child], frame[j.child] = sel.index[jname], np.eye(4)
            else:
                T = frame[link] @ j.origin @ _motion(j.kind, j.axis, values.get(jname, 0.0))
                T[:3, :3] = _snap_rotation(T[:3, :3])
                owner[j.child], frame[j.child] = owner[link], T
    return owner, frame


def _placed_bodies(u: _Urdf, sel: _Selection, values: dict[str, float], warnings: list[str]) -> _Placed:
    """Every link below the base placed in its owner's frame, its body added to the owner's
    (masses added, centres of mass combined, inertias moved with the parallel-axis theorem
    (6.26)); a floating base's body is the base link's and those fixed to it."""
    owner, frame = _link_frames(u, sel, values)
    bodies = [_Inertial() for _ in range(len(sel.moving) + 1)]
    merged: dict[str, str] = {}
    on_base: list[str] = []
    for link in u.subtree(sel.base):
        if link not in owner or link == sel.base:
            continue
        k = owner[link]
        if k == 0 and not sel.floating:  # fixed to the base: it never moves, and its data are not used (nor checked)
            if link not in sel.route_links and _has_mass(u.links[link]):
                on_base.append(link)
            continue
        body = u.reader.inertial(u.links[link], f"link {_q(link)}", warnings)
        bodies[k] = bodies[k] + body.moved(frame[link])
        chain_link = u.joints[sel.moving[k - 1]].child if k else sel.base
        if link != chain_link:
            merged[link] = chain_link
    if sel.floating:  # the base body: the base link and what is fixed to it
        bodies[0] = u.reader.inertial(u.links[sel.base], f"link {_q(sel.base)}", warnings) + bodies[0]
    return _Placed(owner=owner, frame=frame, bodies=bodies, merged=merged, on_base=on_base)


def _gravity_direction(u: _Urdf, sel: _Selection, values: dict[str, float]) -> np.ndarray:
    """Gravity's direction in the base: the base's orientation in the root frame, the joints above
    it at their values (URDF's root frame has gravity along −Z); a floating base: the world's −Z."""
    R_base = np.eye(3)
    for jname in sel.above:
        j = u.joints[jname]
        R_base = R_base @ (j.origin @ _motion(j.kind, j.axis, values.get(jname, 0.0)))[:3, :3]
    R_base = _snap_rotation(R_base)
    gdir = ROOT_GRAVITY if sel.floating else R_base.T @ ROOT_GRAVITY  # a floating base: the world's
    return np.where(np.abs(gdir) < 1e-15, 0.0, gdir)


def _written_names(u: _Urdf, sel: _Selection, warnings: list[str]) -> dict[int, str]:
    """Chain link k -> its name in the description (0: a floating base), every name made before
    the links are written: a mimic joint may come before its leader."""
    taken: set[str] = set()
    written: dict[int, str] = {}
    if sel.floating:
        written[0] = _link_name(sel.base, taken)
    for k, jname in enumerate(sel.moving, start=1):
        child = u.joints[jname].child
        written[k] = _link_name(child, taken)
        if written[k] != child:
            warnings.append(
                f"link {_plain(child)!r} is written as {_q(written[k])} "
                "(description link names are letters, digits, '_', '-', '.')"
            )
    return written


def _link_entries(
    u: _Urdf,
    sel: _Selection,
    placed: _Placed,
    written: dict[int, str],
    symbolic: bool,
    params: dict,
    warnings: list[str],
) -> list[dict]:
    """The description's links, one per moving joint: its name, in a tree its parent, joint name
    and mimic relation, then its joint, the merged body, friction and limits."""
    links = []
    for k, jname in enumerate(sel.moving, start=1):
        j = u.joints[jname]
        parent = placed.owner[j.parent]
        if parent != k - 1 and not sel.tree:  # pragma: no cover - the route is a path
            raise AssertionError(jname)
        entry: dict = {"name": written[k]}
        if sel.tree:
            entry |= _tree_fields(sel, written, jname, parent, k)
        entry |= _joint_fields(j, placed.frame[j.parent])
        entry |= _body_fields(placed.bodies[k], k, symbolic, params)
        entry |= _friction_fields(u, j)
        entry |= _limit_fields(u, j, warnings)
        links.append(entry)
    return links


def _tree_fields(sel: _Selection, written: dict[int, str], jname: str, parent: int, k: int) -> dict:
    """A tree's link k: the link it hangs from (when not the one before), the name of its joint
    and, for a mimic joint, what it follows (q = multiplier·q_leader + offset: not a coordinate)."""
    out: dict = {}
    if parent != k - 1:  # the link it hangs from, when not the one before
        out["parent"] = (written[0] if sel.floating else "base") if parent == 0 else written[parent]
    out["joint_name"] = jname  # the coordinate's name (JOINTS of the generated code), as the URDF writes it
    if jname in sel.followers:
        leader, mult, off = sel.followers[jname]
        out["mimic"] = {"link": written[sel.index[leader]], "multiplier": _num(mult), "offset": _num(off)}
    return out


def _joint_fields(j: _Joint, parent_frame: np.ndarray) -> dict:
    """The joint's type, its origin in the frame of the chain link it hangs from (the file's own
    numbers when that is its parent link's frame) and its axis."""
    if np.array_equal(parent_frame, np.eye(4)):
        xyz, rpy = j.raw_origin  # the file's own numbers
    else:
        T = parent_frame @ j.origin
        xyz, rpy = T[:3, 3], rpy_of(T[:3, :3])
    return {
        "joint": "prismatic" if j.kind == "prismatic" else "revolute",
        "origin": {"xyz": [_num(v) for v in xyz], "rpy": [_num(v) for v in rpy]},
        "axis": [_num(v) for v in j.axis],
    }


def _body_fields(body: _Inertial, k: int, symbolic: bool, params: dict) -> dict:
    """Chain link k's mass, centre of mass and inertia: its merged body's numbers, or with
    ``symbolic`` the parameters m{k}, cx{k}, ..., Iyz{k}, declared in ``params``."""
    I = body.inertia
    if symbolic:
        for key in ("m", "cx", "cy", "cz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"):
            params[f"{key}{k}"] = None
        return {
            "mass": f"m{k}",
            "com": [f"cx{k}", f"cy{k}", f"cz{k}"],
            "inertia": {key.lower(): f"{key}{k}" for key in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")},
        }
    return {
        "mass": _num(body.mass),
        "com": [_num(v) for v in body.com] if body.mass > 0 else [0, 0, 0],
        "inertia": {
            "ixx": _num(I[0, 0]),
            "iyy": _num(I[1, 1]),
            "izz": _num(I[2, 2]),
            "ixy": _num(I[0, 1]),
            "ixz": _num(I[0, 2]),
            "iyz": _num(I[1, 2]),
        },
    }


def _friction_fields(u: _Urdf, j: _Joint) -> dict:
    """The joint's friction from its <dynamics>: damping as viscous, friction as Coulomb (none when both are 0)."""
    dyn = j.element.find("dynamics")
    damping = u.reader.number(dyn, "damping", f"joint {_q(j.name)} dynamics", 0.0) or 0.0
    friction = u.reader.number(dyn, "friction", f"joint {_q(j.name)} dynamics", 0.0) or 0.0
    if damping < 0 or friction < 0:
        raise SymdynError(u.path, f"joint {_q(j.name)} dynamics", "damping and friction must not be negative")
    if damping or friction:
        return {"friction": {"viscous": _num(damping), "coulomb": _num(friction)}}
    return {}


def _limit_fields(u: _Urdf, j: _Joint, warnings: list[str]) -> dict:
    """The joint's limits from its <limit> (a continuous joint has no lower and upper ones; both
    are left out, with a warning, when the lower is above the upper)."""
    limit = j.element.find("limit")
    limits = {}
    if limit is not None:
        for key in ("lower", "upper", "velocity", "effort"):
            if limit.get(key) is not None and not (j.kind == "continuous" and key in ("lower", "upper")):
                limits[key] = _num(u.reader.number(limit, key, f"joint {_q(j.name)} limit"))
        if "lower" in limits and "upper" in limits and limits["lower"] > limits["upper"]:
            warnings.append(f"joint {_plain(j.name)!r}: lower limit above the upper limit, limits left out")
            limits = {key: v for key, v in limits.items() if key not in ("lower", "upper")}
    return {"limits": limits} if limits else {}


def _document(robot_name: str, tolerance: float | None, gdir: np.ndarray, params: dict) -> dict:
    """The description's first fields: format, name, convention, tolerance, gravity and parameters."""
    return {
        "symdyn": 1,
        "name": robot_name,
        "convention": "urdf",
        **({"tolerance": float(tolerance)} if tolerance is not None else {}),
        "gravity": [_gravity_component(c) for c in gdir],
        "parameters": params,
    }


def _operational_frames(
    doc: dict, u: _Urdf, sel: _Selection, placed: _Placed, written: dict[int, str], frames
) -> dict[str, str]:
    """A tree's operational frames written into ``doc`` (and returned: frame name -> URDF link),
    or a chain's tool: the tip's frame in the last chain link's, when it is not the identity."""
    if not sel.tree:
        tool = placed.frame[sel.tip]
        if not np.array_equal(tool, np.eye(4)):
            doc["tool"] = {"xyz": [_num(v) for v in tool[:3, 3]], "rpy": [_num(v) for v in rpy_of(tool[:3, :3])]}
        return {}
    frame_links = _tree_frames(u, sel.base, frames, placed.owner, sel.dropped, u.path, sel.floating)
    items = []
    for fname, link in frame_links.items():
        T = placed.frame[link]
        item: dict = {"name": fname, "link": written[placed.owner[link]]}
        if not np.array_equal(T, np.eye(4)):
            item["origin"] = {"xyz": [_num(v) for v in T[:3, 3]], "rpy": [_num(v) for v in rpy_of(T[:3, :3])]}
        items.append(item)
    if items:
        doc["frames"] = items
    return frame_links


def _task_components(path: str, task, dof: int) -> list[str]:
    """The --task components, checked: known, none repeated, one per joint of the chain."""
    comps = [c.strip() for c in task]
    if not all(comps):
        raise SymdynError(path, "--task", f"an empty component in {','.join(task)!r} (write e.g. vx,vy,vz)")
    for c in comps:
        if c not in TASK_COMPONENTS:
            raise SymdynError(path, "--task", f"unknown component {_q(c)} (allowed: {', '.join(TASK_COMPONENTS)})")
    if len(set(comps)) != len(comps):
        raise SymdynError(path, "--task", "a component is repeated")
    if len(comps) != dof:
        raise SymdynError(
            path, "--task", f"needs exactly {dof} components (one per joint of the chain), got {len(comps)}"
        )
    return comps


def _ignored_joints(u: _Urdf, base: str, above: list[str]) -> list[str]:
    """The joints left out: those above the base, then those outside its subtree."""
    everything_below = _joints_below(u, base, [])
    return list(above) + [jn for jn in u.joints if jn not in above and jn not in everything_below]


def _summary_notes(summary: list[str], u: _Urdf, sel: _Selection, name: str | None, robot_name: str) -> None:
    """The summary's notes: a tree's mimic joints, a hint when a chain found by default ends in a
    gripper or tool joint, and the robot name when it is not the one given."""
    if sel.tree and sel.followers:
        summary.insert(
            2,
            "  mimic:    "
            + _listing([f"{_plain(m)} = {k:g} {_plain(ld)} + {o:g}" for m, (ld, k, o) in sel.followers.items()]),
        )
    moving = sel.moving
    if not sel.tree and not sel.tip_given and len(moving) > 1 and _looks_like_end_effector(u, moving[-1]):
        last = u.joints[moving[-1]]
        summary.append(
            f"  hint:     the chain ends in joint {_plain(moving[-1])} ({last.kind}), which looks like a gripper or "
            "tool "
            f"joint: to model the arm with it locked and its bodies merged, give --tip {_plain(last.parent)}"
        )
    given = name if name else u.robot_name
    if robot_name != given:  # robot names are lower case: say so rather than change it silently
        where = f"--name {given!r}" if name else f"the URDF's robot name {_q(given)}"
        summary.append(
            f"  name:     {robot_name} (from {where}: a robot name starts with a letter and has lower case letters, "
            "digits and single underscores, the prefix of its generated C names and files)"
        )


def _warn_millimetres(u: _Urdf, sel: _Selection, warnings: list[str]) -> None:
    """A warning when the joint origins from the base to the tip add up to more than
    MILLIMETRE_REACH metres: a file written in millimetres?"""
    reach = sum(math.hypot(*u.joints[j].origin[:3, 3]) for j in sel.route)  # hypot: no overflow in the squares
    if reach > MILLIMETRE_REACH:
        warnings.append(
            f"the joint origins from {_q(sel.base)} to {_q(sel.tip)} add up to {reach:.4g} m: "
            "URDF lengths are metres (is the file in millimetres? scale xyz by 0.001, inertias by 1e-6)"
        )


def _header(u: _Urdf, sel: _Selection, path: str, locked: int, merged: int) -> str:
    """The description's comment lines: how and from what it was imported, what moves, how many
    joints were locked and links merged, what was dropped and where gravity points."""
    base, tip, tree, floating = sel.base, sel.tip, sel.tree, sel.floating
    coordinates, followers = sel.coordinates, sel.followers
    names = ", ".join(_plain(j) for j in coordinates)
    root = u.joints[sel.above[0]].parent if sel.above else base
    what = (
        f"# the tree below {_plain(base)}: {len(coordinates)} coordinates ({names})"
        + (f" and {len(followers)} mimic joints.\n" if followers else ".\n")
        if tree
        else f"# the chain {_plain(base)} -> {_plain(tip)} of {len(sel.moving)} moving joints ({names}).\n"
    )
    return (
        f"# Imported by `symdyn import-urdf{' --tree' if tree else ''}{' --floating' if floating else ''}` "
        f"from {_plain(Path(path).name)} (robot {_plain(u.robot_name)}):\n"
        + what
        + f"# {locked} joints locked, {merged} links merged into the chain links, dropped: "
        f"{', '.join(_plain(d) for d in sel.dropped) or 'none'}; gravity: "
        + (f"-Z of the world ({_plain(base)} floats).\n" if floating else f"-Z of the root link {_plain(root)}.\n")
        + "# Joint origins, axes, centres of mass and inertias are in the URDF's link frames.\n"
    )


def _tree_frames(
    u: _Urdf, base: str, names, owner: dict[str, int], dropped, path: str, floating: bool = False
) -> dict[str, str]:
    """Frame name -> URDF link of a tree's operational frames: the links named by ``names``
    (``--frames``), by default the leaves below the base (links without children) that move
    (on a floating base a named frame may be fixed to the base: an IMU, the base link itself)."""
    if names is None:
        leaves = [
            link
            for link in u.pinocchio_order(base)
            if link in owner and link != base and not any(u.joints[j].child in owner for j in u.children[link])
        ]
        chosen = [link for link in leaves if owner[link] != 0]
    else:
        chosen = []
        for link in names:
            if link not in u.links:
                raise SymdynError(path, f"--frames {link}", f"no link named {_q(link)}{_close(link, u.links)}")
            if link not in owner:
                raise SymdynError(
                    path, f"--frames {link}", f"link {_q(link)} is not below the base {_q(base)} or is dropped"
                )
            if owner[link] == 0 and not floating:
                raise SymdynError(path, f"--frames {link}", f"link {_q(link)} is fixed to the base: it does not move")
            if link in chosen:
                raise SymdynError(path, f"--frames {link}", "named twice")
            chosen.append(link)
    out: dict[str, str] = {}
    taken: set[str] = set()
    for link in chosen:
        out[_link_name(link, taken)] = link
    return out


def _floating_entry(body: "_Inertial", name: str, symbolic: bool, params: dict, path: str) -> dict:
    """The description's ``base``: the floating base body (the base link and what is fixed to it)."""
    entry: dict = {"joint": "floating", "name": name}
    I = body.inertia
    if body.mass <= 0:
        raise SymdynError(
            path,
            "--floating",
            f"the base link {_q(name)} and the links fixed to it have no mass: a floating base needs one",
        )
    if symbolic:
        for key in ("m", "cx", "cy", "cz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"):
            params[f"{key}0"] = None
        return entry | {
            "mass": "m0",
            "com": ["cx0", "cy0", "cz0"],
            "inertia": {key.lower(): f"{key}0" for key in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")},
        }
    return entry | {
        "mass": _num(body.mass),
        "com": [_num(v) for v in body.com],
        "inertia": {
            "ixx": _num(I[0, 0]),
            "iyy": _num(I[1, 1]),
            "izz": _num(I[2, 2]),
            "ixy": _num(I[0, 1]),
            "ixz": _num(I[0, 2]),
            "iyz": _num(I[1, 2]),
        },
    }


def _joints_below(u: _Urdf, base: str, dropped) -> set[str]:
    out: set[str] = set()
    skip: set[str] = set()
    for link in u.subtree(base):
        if link in skip:
            continue
        for j in u.children[link]:
            if u.joints[j].child in dropped:
                skip.update(u.subtree(u.joints[j].child))
            else:
                out.add(j)
    return out


def _gravity_component(c: float):
    """A component of the gravity direction times g, as an expression string or 0."""
    if c == 0:
        return 0
    if c == 1:
        return "g"
    if c == -1:
        return "-g"
    return f"{float(c)!r}*g"


def _summary(
    u: _Urdf,
    base,
    tip,
    moving,
    locked,
    merged,
    dropped,
    above,
    on_base,
    mass,
    gdir,
    outside,
    frames=None,
    floating: bool = False,
) -> list[str]:
    kinds = "".join("P" if u.joints[j].kind == "prismatic" else "R" for j in moving)
    if frames is not None:
        lines = [
            f"  tree:     below {_plain(base)}, {len(moving)} dof ({kinds}): "
            f"{_listing([_plain(j) for j in moving], 12)}",
            f"  frames:   {_listing([_plain(f) for f in frames], 12) if frames else 'none'}",
        ]
    else:
        lines = [
            f"  chain:    {_plain(base)} -> {_plain(tip)}, {len(moving)} dof ({kinds}): "
            f"{', '.join(_plain(j) for j in moving)}"
        ]
    lines.append(
        f"  mass:     {mass:.6g} kg moving" + (f" (the floating base {_plain(base)} included)" if floating else "")
    )
    if locked:
        items = []
        for jn, v in locked.items():
            j = u.joints[jn]
            how = f" (follows {_plain(j.mimic[0])})" if j.mimic else ""
            items.append(f"{_plain(jn)}={v:g}{how}" if j.kind in MOVING else f"{_plain(jn)} ({j.kind}, at its origin)")
        lines.append(f"  locked:   {_listing(items)}")
    else:
        lines.append("  locked:   none")
    if merged:
        by_target: dict[str, list[str]] = {}
        for link, target in merged.items():
            by_target.setdefault(target, []).append(link)
        lines.append(
            "  merged:   "
            + "; ".join(f"{_listing([_plain(x) for x in links_])} into {_plain(t)}" for t, links_ in by_target.items())
        )
    else:
        lines.append("  merged:   none")
    lines.append(f"  dropped:  {_listing([_plain(d) for d in dropped]) if dropped else 'none'}")
    ignored = []
    if above:
        ignored.append(f"{len(above)} joints above the base ({_listing([_plain(j) for j in above])})")
    if on_base:
        ignored.append(f"bodies fixed to the base ({_listing([_plain(x) for x in on_base])})")
    if outside:
        ignored.append(f"{outside} joints outside the base's subtree")
    lines.append(f"  ignored:  {'; '.join(ignored) if ignored else 'none'}")
    g = ", ".join("0" if c == 0 else f"{c:.6g}" for c in gdir)
    lines.append(f"  gravity:  g * [{g}] in {'the world (a floating base)' if floating else _plain(base)}")
    return lines


def _listing(items: list[str], limit: int = 8) -> str:
    if len(items) <= limit:
        return ", ".join(items)
    return ", ".join(items[:limit]) + f", ... ({len(items)} in all)"


def where_in_urdf(result: UrdfImport, path: str) -> str:
    """A description field path of an imported robot (``links[2].inertia``) as the URDF element
    it came from (``joint 'j3' (link 'l3') inertia``)."""
    m = re.match(r"links\[(\d+)\]\.?(.*)", path or "")
    joints = result.link_joints or result.joints
    if m and int(m.group(1)) < len(joints):
        k = int(m.group(1))
        joint = joints[k]
        rest = m.group(2)
        return f"joint {_q(joint)}" + (f" ({rest})" if rest else "")
    return {"tool": f"link {_q(result.tip)}", "gravity": f"link {_q(result.base)} (gravity)"}.get(path, path or "")


def import_urdf(
    path: str | Path,
    *,
    base: str | None = None,
    tip: str | None = None,
    symbolic: bool = False,
    name: str | None = None,
    lock: dict[str, float] | None = None,
    drop=(),
    task=None,
) -> tuple[str, list[str]]:
    """A symdyn description (YAML text) of the URDF robot, and the importer's warnings (see :func:`read_urdf`)."""
    result = read_urdf(path, base=base, tip=tip, lock=lock, drop=drop, task=task, symbolic=symbolic, name=name)
    return result.text, result.warnings


def _mass_text(link: ET.Element) -> str:
    mass = link.find("inertial/mass")
    if mass is None:
        return "massless"
    try:
        return f"{float(mass.get('value', '0')):.6g} kg"
    except ValueError:
        return "mass ?"


def _vector_text(v) -> str:
    return "(" + ", ".join(f"{float(x):.6g}" for x in v) + ")"


def list_urdf(path: str | Path, *, base: str | None = None) -> str:
    """The tree of a URDF as text, one line per link and joint (``import-urdf --list``): links
    with their masses, joints with type, axis, limits and mimic relation, leaves marked; the
    coordinates of ``--tree`` are numbered in their order (Pinocchio's)."""
    path = str(path)
    u = _Urdf(path)
    roots = u.roots if base is None else [base]
    if base is not None and base not in u.links:
        raise SymdynError(path, "--base", f"no link named {_q(base)}{_close(base, u.links)}")
    moving = [j for j in u.joints.values() if j.kind in MOVING]
    kinds = {k: sum(1 for j in moving if j.kind == k) for k in MOVING}
    lines = [
        f"robot {_plain(u.robot_name)}: {len(u.links)} links, {len(u.joints)} joints ({len(moving)} moving: "
        + ", ".join(f"{v} {k}" for k, v in kinds.items())
        + f"); root{'s' if len(u.roots) > 1 else ''} "
        + ", ".join(_plain(r) for r in u.roots)
    ]
    for root in roots:
        number = {
            u.parent_joint[link]: k
            for k, link in enumerate(
                [
                    x
                    for x in u.pinocchio_order(root)[1:]
                    if u.joints[u.parent_joint[x]].kind in MOVING and u.joints[u.parent_joint[x]].mimic is None
                ],
                start=1,
            )
        }
        lines.append(f"{_plain(root)} ({_mass_text(u.links[root])})")
        depth = {root: 0}
        for link in u.pinocchio_order(root)[1:]:
            j = u.joints[u.parent_joint[link]]
            depth[link] = depth[j.parent] + 1
            parts = [f"{'  ' * depth[link]}{_plain(j.name)}: {j.kind}"]
            if j.kind in MOVING:
                parts.append(f"q{number[j.name]}" if j.name in number else "")
                parts.append(f"axis {_vector_text(j.axis)}")
                limit = j.element.find("limit")
                if limit is not None and j.kind != "continuous":
                    lo, hi = limit.get("lower"), limit.get("upper")
                    if lo is not None or hi is not None:
                        parts.append(f"limits [{_plain(lo or '-')}, {_plain(hi or '-')}]")
                if j.mimic is not None:
                    parts.append(f"mimics {_plain(j.mimic[0])} (x {j.mimic[1]:g} + {j.mimic[2]:g})")
            leaf = " [leaf]" if not u.children[link] else ""
            parts.append(f"-> {_plain(link)} ({_mass_text(u.links[link])}){leaf}")
            lines.append(" ".join(p for p in parts if p))
    lines.append(
        "import the whole tree with: symdyn import-urdf FILE --tree [--lock JOINT=VALUE] [--frames LINK,...] -o "
        "FILE.yaml"
    )
    return "\n".join(lines) + "\n"
