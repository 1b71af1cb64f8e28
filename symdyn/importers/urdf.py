"""Import a serial chain from a URDF file into a symdyn description (convention: urdf).

The chain runs from the base link to the tip link through revolute, continuous
and prismatic joints. Fixed joints are merged: a link attached by fixed joints
is folded into the moving link it hangs from (masses added, centres of mass
combined, inertias moved with the parallel-axis theorem (6.26) and rotated into
the link frame), and the fixed transforms are composed into the next joint's
origin or into the tool. Inertial origins with rpy are rotated into the link
frame. Joint limits, damping (→ friction.viscous) and friction (→ coulomb) are
carried over. The XML is read with the standard library's parser.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..errors import SymdynError

__all__ = ["import_urdf", "UrdfChain"]

MOVING = ("revolute", "continuous", "prismatic")
SUPPORTED = ("revolute", "continuous", "prismatic", "fixed")


@dataclass
class _Inertial:
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # about the com, link axes

    def moved(self, T: np.ndarray) -> "_Inertial":
        """The same body seen from a frame in which this one sits at T (4×4)."""
        R, p = T[:3, :3], T[:3, 3]
        return _Inertial(self.mass, R @ self.com + p, R @ self.inertia @ R.T)

    def __add__(self, other: "_Inertial") -> "_Inertial":
        m = self.mass + other.mass
        if m == 0:
            return _Inertial()
        c = (self.mass * self.com + other.mass * other.com) / m
        total = np.zeros((3, 3))
        for body in (self, other):
            d = body.com - c
            total += body.inertia + body.mass * (d @ d * np.eye(3) - np.outer(d, d))  # (6.26)
        return _Inertial(m, c, total)


def _rpy(r: float, p: float, y: float) -> np.ndarray:
    cr, sr, cp, sp_, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return np.array([
        [cy * cp, cy * sp_ * sr - sy * cr, cy * sp_ * cr + sy * sr],
        [sy * cp, sy * sp_ * sr + cy * cr, sy * sp_ * cr - cy * sr],
        [-sp_, cp * sr, cp * cr],
    ])


def _transform(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = _rpy(*rpy)
    T[:3, 3] = xyz
    return T


def _to_rpy(R: np.ndarray) -> tuple[float, float, float]:
    """Fixed-axis roll, pitch, yaw of R = Rz(y) Ry(p) Rx(r)."""
    sp_ = -R[2, 0]
    if abs(sp_) < 1 - 1e-12:
        return (math.atan2(R[2, 1], R[2, 2]), math.asin(sp_), math.atan2(R[1, 0], R[0, 0]))
    # gimbal lock: yaw absorbs the roll
    p = math.copysign(math.pi / 2, sp_)
    return (0.0, p, math.atan2(-R[0, 1], R[1, 1]))


@dataclass
class UrdfChain:
    """The parsed chain: name, moving joints (with their child links' inertials) and the tool."""

    name: str
    joints: list[dict]
    tool: np.ndarray
    warnings: list[str]


class _Reader:
    def __init__(self, path: str):
        self.path = path

    def fail(self, where: str, message: str) -> SymdynError:
        return SymdynError(self.path, where, message)

    def numbers(self, el, attr: str, count: int, where: str, default=None) -> list[float]:
        text = el.get(attr) if el is not None else None
        if text is None:
            if default is None:
                raise self.fail(where, f"missing attribute {attr!r}")
            return list(default)
        parts = text.split()
        try:
            values = [float(x) for x in parts]
        except ValueError:
            raise self.fail(where, f"{attr}: malformed number in {text!r}") from None
        if len(values) != count:
            raise self.fail(where, f"{attr}: needs {count} numbers, got {len(values)} in {text!r}")
        if not all(math.isfinite(v) for v in values):
            raise self.fail(where, f"{attr}: numbers must be finite, got {text!r}")
        return values

    def number(self, el, attr: str, where: str, default=None) -> float | None:
        if el is None or el.get(attr) is None:
            return default
        return self.numbers(el, attr, 1, where)[0]

    def origin(self, el, where: str) -> np.ndarray:
        o = el.find("origin") if el is not None else None
        return _transform(self.numbers(o, "xyz", 3, f"{where} origin", (0, 0, 0)), self.numbers(o, "rpy", 3, f"{where} origin", (0, 0, 0)))

    def inertial(self, link, where: str) -> _Inertial | None:
        el = link.find("inertial")
        if el is None:
            return None
        T = self.origin(el, f"{where} inertial")
        mass_el = el.find("mass")
        mass = self.number(mass_el, "value", f"{where} inertial mass")
        if mass is None:
            raise self.fail(f"{where} inertial", "missing <mass value=...>")
        if mass < 0:
            raise self.fail(f"{where} inertial mass", f"must not be negative, got {mass:g}")
        ie = el.find("inertia")
        if ie is None:
            raise self.fail(f"{where} inertial", "missing <inertia>")
        v = {k: self.number(ie, k, f"{where} inertia", 0.0) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")}
        I = np.array([[v["ixx"], v["ixy"], v["ixz"]], [v["ixy"], v["iyy"], v["iyz"]], [v["ixz"], v["iyz"], v["izz"]]])
        R = T[:3, :3]
        return _Inertial(mass, T[:3, 3].copy(), R @ I @ R.T)


def _safe_name(name: str) -> str:
    n = re.sub(r"[^a-z0-9_]", "_", name.lower())
    if not n or not re.match(r"[a-z_]", n[0]):
        n = "robot_" + n
    return n


def parse_urdf(path: str | Path, base: str | None = None, tip: str | None = None) -> UrdfChain:
    """Parse a URDF into a serial chain of moving joints (fixed joints merged)."""
    path = str(path)
    reader = _Reader(path)
    try:
        root = ET.parse(path).getroot()
    except FileNotFoundError:
        raise SymdynError(path, "", "file not found") from None
    except ET.ParseError as exc:
        raise SymdynError(path, f"line {exc.position[0]}", f"XML syntax error: {exc}") from None
    if root.tag != "robot":
        raise SymdynError(path, "", f"not a URDF: the root element is <{root.tag}>, expected <robot>")
    links = {}
    for el in root.findall("link"):
        name = el.get("name")
        if not name:
            raise SymdynError(path, "link", "a <link> without a name")
        if name in links:
            raise SymdynError(path, f"link {name!r}", "defined twice")
        links[name] = el
    joints = {}
    parent_of: dict[str, str] = {}
    children: dict[str, list[str]] = {name: [] for name in links}
    for el in root.findall("joint"):
        jname = el.get("name") or "?"
        jtype = el.get("type")
        if jtype not in SUPPORTED:
            raise SymdynError(path, f"joint {jname!r}", f"unsupported joint type {jtype!r} (supported: {', '.join(SUPPORTED)}; floating, planar and spherical joints are not serial-arm joints)")
        p, c = el.find("parent"), el.find("child")
        if p is None or c is None or p.get("link") not in links or c.get("link") not in links:
            raise SymdynError(path, f"joint {jname!r}", "parent and child must name links of this file")
        child = c.get("link")
        if child in parent_of:
            raise SymdynError(path, f"joint {jname!r}", f"link {child!r} has two parent joints (a closed loop): symdyn handles serial chains")
        parent_of[child] = jname
        children[p.get("link")].append(jname)
        joints[jname] = el
    roots = [name for name in links if name not in parent_of]
    if base is None:
        if len(roots) != 1:
            raise SymdynError(path, "", f"{len(roots)} root links ({', '.join(roots)}): the file is not one tree")
        base = roots[0]
    elif base not in links:
        raise SymdynError(path, "--base", f"no link named {base!r}")
    # the path from base to tip
    if tip is None:
        node, route = base, []
        while True:
            moving_below = [j for j in children[node] if _has_moving(j, joints, children)]
            if not moving_below:
                break
            if len(moving_below) > 1:
                names = ", ".join(joints[j].find("child").get("link") for j in moving_below)
                raise SymdynError(path, f"link {node!r}", f"the chain branches (to {names}): choose the end with --tip LINK")
            route.append(moving_below[0])
            node = joints[moving_below[0]].find("child").get("link")
        # continue through a unique fixed tail (flange, tool) to the tip
        while True:
            fixed = [j for j in children[node] if joints[j].get("type") == "fixed"]
            if len(fixed) != 1:
                break
            route.append(fixed[0])
            node = joints[fixed[0]].find("child").get("link")
        tip = node
    elif tip not in links:
        raise SymdynError(path, "--tip", f"no link named {tip!r}")
    route = []
    node = tip
    while node != base:
        if node not in parent_of:
            raise SymdynError(path, "--tip", f"link {tip!r} is not below link {base!r}")
        j = parent_of[node]
        route.append(j)
        node = joints[j].find("parent").get("link")
    route.reverse()
    on_route = {joints[j].find("child").get("link") for j in route} | {base}
    warnings: list[str] = []

    def collect_fixed(link: str, T: np.ndarray) -> _Inertial:
        """Inertials of links hanging from ``link`` by fixed joints off the route, in the frame where link sits at T."""
        total = _Inertial()
        for j in children[link]:
            el = joints[j]
            child = el.find("child").get("link")
            if child in on_route:
                continue
            if el.get("type") != "fixed" or _has_moving(j, joints, children):
                warnings.append(f"link {child!r} (below joint {j!r}) is off the chain and is left out")
                continue
            Tc = T @ reader.origin(el, f"joint {j!r}")
            body = reader.inertial(links[child], f"link {child!r}")
            if body is not None:
                total = total + body.moved(Tc)
            total = total + collect_fixed(child, Tc)
        return total

    chain: list[dict] = []
    pending = np.eye(4)  # fixed transforms since the last moving link frame
    for j in route:
        el = joints[j]
        child = el.find("child").get("link")
        T = reader.origin(el, f"joint {j!r}")
        if el.get("type") == "fixed":
            pending = pending @ T
            if chain:  # merged into the moving link it hangs from
                body = reader.inertial(links[child], f"link {child!r}")
                if body is not None:
                    chain[-1]["inertial"] = chain[-1]["inertial"] + body.moved(pending)
                chain[-1]["inertial"] = chain[-1]["inertial"] + collect_fixed(child, pending)
            continue
        jtype = el.get("type")
        # the joint's own <origin> numbers are kept when no fixed transform is composed into it
        o = el.find("origin")
        raw = None
        if np.array_equal(pending, np.eye(4)):
            raw = (reader.numbers(o, "xyz", 3, f"joint {j!r} origin", (0, 0, 0)), reader.numbers(o, "rpy", 3, f"joint {j!r} origin", (0, 0, 0)))
        origin = pending @ T
        pending = np.eye(4)
        axis = np.array(reader.numbers(el.find("axis"), "xyz", 3, f"joint {j!r} axis", (1, 0, 0)))
        if np.linalg.norm(axis) < 1e-12:
            raise SymdynError(path, f"joint {j!r} axis", "must not be zero")
        body = reader.inertial(links[child], f"link {child!r}")
        if body is None:
            raise SymdynError(path, f"link {child!r}", f"moving link (child of joint {j!r}) has no <inertial>")
        limit, dyn = el.find("limit"), el.find("dynamics")
        limits = {}
        if limit is not None:
            for k in ("lower", "upper", "velocity", "effort"):
                if limit.get(k) is not None and not (jtype == "continuous" and k in ("lower", "upper")):
                    limits[k] = reader.number(limit, k, f"joint {j!r} limit")
        chain.append({
            "joint": j,
            "type": "revolute" if jtype in ("revolute", "continuous") else "prismatic",
            "link": child,
            "origin": origin,
            "axis": axis / np.linalg.norm(axis),
            "limits": limits,
            "damping": reader.number(dyn, "damping", f"joint {j!r} dynamics", 0.0) or 0.0,
            "friction": reader.number(dyn, "friction", f"joint {j!r} dynamics", 0.0) or 0.0,
            "inertial": body + collect_fixed(child, np.eye(4)),
            "raw_origin": raw,
        })
    if not chain:
        raise SymdynError(path, "", f"no moving joint between {base!r} and {tip!r}")
    for entry in chain:
        if entry["inertial"].mass <= 0:
            raise SymdynError(path, f"link {entry['link']!r}", "moving link has zero mass")
    return UrdfChain(name=_safe_name(root.get("name") or Path(path).stem), joints=chain, tool=pending, warnings=warnings)


def _has_moving(joint: str, joints: dict, children: dict) -> bool:
    el = joints[joint]
    if el.get("type") in MOVING:
        return True
    child = el.find("child").get("link")
    return any(_has_moving(j, joints, children) for j in children[child])


def _num(x: float) -> float | int:
    x = float(x)
    if abs(x) < 1e-15:
        return 0
    r = float(repr(round(x, 15)))
    return int(r) if r.is_integer() and abs(r) < 1e15 else r


def import_urdf(path: str | Path, *, base: str | None = None, tip: str | None = None, symbolic: bool = False, name: str | None = None) -> tuple[str, list[str]]:
    """A symdyn description (YAML text) of the URDF chain, and the importer's warnings."""
    chain = parse_urdf(path, base, tip)
    robot_name = _safe_name(name) if name else chain.name
    params: dict = {"g": 9.81}
    links = []
    for i, j in enumerate(chain.joints, start=1):
        T = j["origin"]
        body = j["inertial"]
        entry: dict = {
            "name": j["link"],
            "joint": j["type"],
            "origin": ({"xyz": [_num(v) for v in j["raw_origin"][0]], "rpy": [_num(v) for v in j["raw_origin"][1]]} if j["raw_origin"]
                       else {"xyz": [_num(v) for v in T[:3, 3]], "rpy": [_num(v) for v in _to_rpy(T[:3, :3])]}),
            "axis": [_num(v) for v in j["axis"]],
        }
        I = body.inertia
        if symbolic:
            keys = {"m": body.mass, "cx": body.com[0], "cy": body.com[1], "cz": body.com[2],
                    "Ixx": I[0, 0], "Iyy": I[1, 1], "Izz": I[2, 2], "Ixy": I[0, 1], "Ixz": I[0, 2], "Iyz": I[1, 2]}
            for k in keys:
                params[f"{k}{i}"] = None
            entry["mass"] = f"m{i}"
            entry["com"] = [f"cx{i}", f"cy{i}", f"cz{i}"]
            entry["inertia"] = {k.lower(): f"{k}{i}" for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
        else:
            entry["mass"] = _num(body.mass)
            entry["com"] = [_num(v) for v in body.com]
            entry["inertia"] = {"ixx": _num(I[0, 0]), "iyy": _num(I[1, 1]), "izz": _num(I[2, 2]),
                                "ixy": _num(I[0, 1]), "ixz": _num(I[0, 2]), "iyz": _num(I[1, 2])}
        if j["damping"] or j["friction"]:
            entry["friction"] = {"viscous": _num(j["damping"]), "coulomb": _num(j["friction"])}
        if j["limits"]:
            entry["limits"] = {k: _num(v) for k, v in j["limits"].items()}
        links.append(entry)
    doc = {
        "symdyn": 1,
        "name": robot_name,
        "convention": "urdf",
        "gravity": [0, 0, "-g"],
        "parameters": params,
        "links": links,
    }
    if not np.allclose(chain.tool, np.eye(4), atol=1e-15):
        doc["tool"] = {"xyz": [_num(v) for v in chain.tool[:3, 3]], "rpy": [_num(v) for v in _to_rpy(chain.tool[:3, :3])]}
    header = (
        f"# Imported by `symdyn import-urdf` from {Path(path).name}: the serial chain of\n"
        f"# {len(links)} moving joints ({', '.join(j['joint'] for j in chain.joints)}), fixed joints merged.\n"
        "# Joint origins, axes, centres of mass and inertias are in the URDF's link frames.\n"
    )
    text = header + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)
    return text, chain.warnings
