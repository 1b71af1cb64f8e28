"""Load and validate a robot description (schema version 1) into a :class:`Robot`.

Every problem is reported as a :class:`SymdynError` naming the file, the field
path and what is wrong; suspicious values become :class:`SymdynWarning`
entries of ``Robot.warnings`` (errors under ``strict=True``).
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import re
from typing import Any, Mapping

import sympy as sp

from .. import symbols as S
from ..errors import SymdynError
from ..inputs import read_limited
from ..kinematics.structure import NEAR_MISS, near_right_angle, resolve_tolerance
from ..model import DH, FloatingBase, Frame, Friction, Limits, Link, Mimic, Origin, Parameter, Robot, Task, Tool
from . import inertia as inertia_lib
from . import schema as K
from .expressions import ExpressionError, parse_expression
from .fields import FieldReader
from .fields import kind as _kind
from .yamlio import MAX_FILE_BYTES, Document, decode, join_path, read_yaml

__all__ = ["read_robot", "read_description"]

TWO_PI = 2 * math.pi
LONG_LENGTH = 10.0  # metres; longer numeric lengths get a warning


def read_description(source: str | os.PathLike | bytes | Mapping) -> tuple[str, str | None, Any]:
    """Resolve ``load_robot``'s argument into (file label, text or None, data or None)."""
    if isinstance(source, Mapping):
        return "<dict>", None, source
    if isinstance(source, bytes):
        return "<string>", decode(source, "<string>"), None
    if isinstance(source, os.PathLike) or (isinstance(source, str) and _looks_like_path(source)):
        label = str(source)
        raw = read_limited(source, MAX_FILE_BYTES, "robot description")
        return label, decode(raw, label), None
    if isinstance(source, str):
        return "<string>", source, None
    raise TypeError(f"load_robot expects a path, YAML text, bytes or a mapping, got {type(source).__name__}")


def _looks_like_path(text: str) -> bool:
    """A one-line string naming an existing file or ending in .yaml/.yml is a path."""
    if "\n" in text or not text.strip():
        return False
    return text.endswith((".yaml", ".yml")) or os.path.isfile(text)


def read_robot(source: str | os.PathLike | bytes | Mapping, *, strict: bool = False) -> Robot:
    """Read a robot description from a path, YAML text, bytes or a mapping, with the checks of
    the description itself (schema, expressions, inertias). :func:`symdyn.load_robot` adds the
    checks that need the robot's numbers (a singular mass matrix).

    Raises:
        SymdynError: on any invalid input (and on warnings when ``strict``).
    """
    label, text, data = read_description(source)
    if data is None:
        _refuse_xml(label, text)
        doc = read_yaml(text, label)
    else:
        doc = Document(data)
    sha = hashlib.sha256((text if text is not None else repr(data)).encode("utf-8")).hexdigest()
    robot = _Loader(label, doc, sha).robot()
    if strict and robot.warnings:
        raise robot.warnings[0].as_error()
    return robot


def _refuse_xml(label: str, text: str) -> None:
    """A URDF (or xacro) given where a description is expected: say how to import it."""
    head = text.lstrip("\ufeff \t\r\n")[:4096]
    if not head.startswith("<"):
        return
    if "xmlns:xacro" in head or label.endswith(".xacro"):
        raise SymdynError(
            label,
            "",
            "is a xacro file, not a symdyn description: expand it (xacro FILE > arm.urdf), "
            "then import it with `symdyn import-urdf arm.urdf -o robots/NAME.yaml`",
        )
    if "<robot" in head or label.endswith(".urdf"):
        raise SymdynError(
            label,
            "",
            "is a URDF file, not a symdyn description: import it first with "
            "`symdyn import-urdf FILE --name NAME -o robots/NAME.yaml`",
        )
    raise SymdynError(label, "", "is XML, not a symdyn description (YAML)")


class _Loader(FieldReader):
    def __init__(self, file: str, doc: Document, sha256: str):
        super().__init__(file, doc)
        self.sha256 = sha256
        self.robot_prefix: str | None = None
        self.params: list[Parameter] = []
        self.angle_unit = "rad"
        self.convention = "modified_dh"
        self.tolerance: float | None = None
        self.base_name = K.BASE_NAME
        self.floating = False
        self.near_angles: list[tuple[str, float, float, str]] = []  # (path, angle, distance, the multiple of pi/2)

    # -- document -----------------------------------------------------------
    def robot(self) -> Robot:
        top = self.mapping(self.doc.data, "", K.TOP_KEYS, what="a mapping of robot description fields")
        self.version(top)
        for key in K.TOP_REQUIRED:
            if key not in top:
                raise self.error(key, "missing required field")
        name = self.robot_name(top["name"])
        convention = top.get("convention", "modified_dh")
        if convention not in K.CONVENTIONS:
            raise self.error(
                "convention", f"unknown convention {_kind(convention)} (allowed: {', '.join(K.CONVENTIONS)})"
            )
        self.convention = convention
        if "units" in top:
            units = self.mapping(top["units"], "units", K.UNITS_KEYS)
            self.angle_unit = units.get("angle", "rad")
            if self.angle_unit not in K.ANGLE_UNITS:
                raise self.error(
                    "units.angle", f"unknown angle unit {_kind(self.angle_unit)} (allowed: {', '.join(K.ANGLE_UNITS)})"
                )
        self.tolerance = self.tolerance_field(top["tolerance"]) if "tolerance" in top else None
        self.parameters(top.get("parameters"))
        gravity = self.vector3(top["gravity"], "gravity") if "gravity" in top else sp.ImmutableMatrix([0, 0, 0])
        base = self.floating_base(top["base"]) if top.get("base") is not None else None
        self.base_name = base.name if base is not None else K.BASE_NAME
        self.floating = base is not None
        links = self.links(top["links"])
        tool = self.tool(top["tool"]) if top.get("tool") is not None else None
        frames = self.frames(top["frames"], links) if top.get("frames") is not None else ()
        task = (
            self.task(top["task"], sum(1 for link in links if link.mimic is None))
            if top.get("task") is not None
            else None
        )
        if base is not None and tool is not None:
            raise self.error(
                "tool", "a floating base has no tool frame: declare the frames (feet, hands, sensors) under frames"
            )
        if base is not None and task is not None:
            raise self.error(
                "task", "a Cartesian task is not supported on a floating base (use frames: their Jacobians and drifts)"
            )
        if base is not None and any(link.mimic is not None for link in links):
            k = next(i for i, link in enumerate(links) if link.mimic is not None)
            raise self.error(f"links[{k}].mimic", "mimic joints are not supported on a floating base yet")
        for p in self.params:
            if p.name not in self.used:
                self.warn(join_path("parameters", p.name), f"parameter {p.name!r} is declared but never used")
        self.near_right_angle_warning(links)
        return Robot(
            name=name,
            convention=convention,
            links=links,
            gravity=gravity,
            parameters=tuple(self.params),
            tool=tool,
            task=task,
            frames=frames,
            angle_unit=self.angle_unit,
            tolerance=self.tolerance,
            source=self.file,
            sha256=self.sha256,
            warnings=tuple(self.warnings),
            base=base,
        )

    def floating_base(self, block: Any) -> FloatingBase:
        """``base``: the floating base body {joint: floating, name, mass, com, inertia} (in the base frame)."""
        block = self.mapping(
            block, "base", K.BASE_KEYS, K.BASE_REQUIRED, what="a mapping {joint: floating, name, mass, com, inertia}"
        )
        if block["joint"] not in K.BASE_JOINTS:
            raise self.error(
                "base.joint",
                f"unknown base joint {_kind(block['joint'])} (allowed: {', '.join(K.BASE_JOINTS)}; "
                "a fixed base is the default: leave 'base' out)",
            )
        name = block.get("name", K.BASE_NAME)
        if not isinstance(name, str) or not K.LINK_NAME_RE.fullmatch(name):
            raise self.error("base.name", f"invalid base name {_kind(name)} (letters, digits, '_', '-', '.')")
        mass = self.expr(block["mass"], "base.mass")
        m = self.numeric(mass)
        if m is not None and m <= 0:
            raise self.error("base.mass", f"a floating base must have a positive mass, got {m:g}")
        com = self.vector3(block["com"], "base.com") if "com" in block else sp.ImmutableMatrix([0, 0, 0])
        for k in range(3):
            self.check_length(com[k], f"base.com[{k}]")
        inertia = self.inertia(block.get("inertia", "point"), mass, "base.inertia")
        return FloatingBase(name=name, mass=mass, com=com, inertia=inertia)

    def version(self, top: Mapping) -> None:
        if "symdyn" not in top:
            raise self.error(
                "symdyn", f"missing required field (the schema version: write 'symdyn: {K.SCHEMA_VERSION}' first)"
            )
        v = top["symdyn"]
        if type(v) is not int or v != K.SCHEMA_VERSION:
            raise self.error(
                "symdyn", f"unsupported schema version {_kind(v)} (this symdyn reads version {K.SCHEMA_VERSION})"
            )

    def robot_name(self, name: Any) -> str:
        if not isinstance(name, str) or not K.ROBOT_NAME_RE.fullmatch(name):
            raise self.error(
                "name",
                f"must match [a-z_][a-z0-9_]* (lower case, digits, underscores; it is the C prefix), got {_kind(name)}",
            )
        if len(name) > K.MAX_NAME_LENGTH:
            raise self.error("name", f"too long ({len(name)} characters, at most {K.MAX_NAME_LENGTH})")
        reason = K.reserved_reason(name)
        if name.startswith("_"):
            reason = f"{name!r} begins with an underscore (reserved in C)"
        if reason:
            raise self.error("name", f"cannot be used as the robot name: {reason}")
        self.robot_prefix = name
        return name

    # -- parameters ---------------------------------------------------------
    def parameters(self, block: Any) -> None:
        if block is None:
            return
        if not isinstance(block, Mapping):
            raise self.error("parameters", f"must be a mapping of parameter names to values, got {_kind(block)}")
        for name, spec in block.items():
            path = join_path("parameters", str(name))
            self.check_parameter_name(name, path)
            runtime = False
            if isinstance(spec, Mapping):
                spec = self.mapping(spec, path, K.PARAMETER_KEYS)
                runtime = spec.get("runtime", False)
                if not isinstance(runtime, bool):
                    raise self.error(join_path(path, "runtime"), f"must be true or false, got {_kind(runtime)}")
                if "value" not in spec and not runtime:
                    raise self.error(
                        join_path(path, "value"), "missing required field (or write null for a symbolic parameter)"
                    )
                raw, vpath = spec.get("value"), join_path(path, "value")
            else:
                raw, vpath = spec, path
            if raw is None:
                param = Parameter(name, "symbolic", None)
            else:
                value = self.parameter_value(raw, vpath)
                param = Parameter(name, "runtime" if runtime else "constant", value)
                self.values[param.symbol] = value
            self.params.append(param)
            self.names[name] = param.symbol

    def check_parameter_name(self, name: Any, path: str) -> None:
        if not isinstance(name, str) or not K.PARAMETER_NAME_RE.fullmatch(name):
            raise self.error(
                path, f"invalid parameter name {_kind(name)} (letters, digits and underscores, starting with a letter)"
            )
        if len(name) > K.MAX_NAME_LENGTH:
            raise self.error(path, f"parameter name too long (at most {K.MAX_NAME_LENGTH} characters)")
        if S.is_joint_name(name):
            raise self.error(path, f"parameter name {name!r} is reserved for joint variables (q1.., qd1.., qdd1..)")
        reason = K.reserved_reason(name)
        prefix = self.robot_prefix
        if prefix and name.lower().startswith(prefix + "_"):
            reason = (
                f"names beginning with '{prefix}_' or '{prefix.upper()}_' belong to the generated header "
                f"({prefix.upper()}_DOF, {prefix}_params, ...)"
            )
        if reason:
            raise self.error(path, f"parameter name {name!r} is not allowed: {reason}")

    def parameter_value(self, raw: Any, path: str) -> sp.Expr:
        """A parameter value: a number, or an expression over constants declared before it."""
        constants = {p.name: p.value for p in self.params if p.kind == "constant"}
        if isinstance(raw, str):
            try:
                value = parse_expression(raw, self.names)
            except ExpressionError as exc:
                raise self.error(path, f"invalid expression {raw!r}: {exc}") from None
            value = value.xreplace({S.parameter(n): v for n, v in constants.items()})
            if not value.is_number:
                raise self.error(
                    path, f"value {raw!r} must be a number or an expression of constant parameters declared before it"
                )
            self.check_value(value, path)
            return value
        return self.expr(raw, path)

    # -- links --------------------------------------------------------------
    def links(self, block: Any) -> tuple[Link, ...]:
        if not isinstance(block, list):
            raise self.error("links", f"must be a list of links, got {_kind(block)}")
        if not block:
            raise self.error("links", "a robot needs at least one link")
        if len(block) > K.MAX_LINKS:
            raise self.error("links", f"too many links ({len(block)}, at most {K.MAX_LINKS})")
        links = []
        seen: dict[str, int] = {}
        for i, item in enumerate(block):
            link = self.link(item, i)
            if link.name in seen:
                raise self.error(
                    f"links[{i}].name", f"duplicate link name {link.name!r} (also links[{seen[link.name]}])"
                )
            if link.name == self.base_name and self.floating:
                raise self.error(f"links[{i}].name", f"link name {link.name!r} is the floating base's (base.name)")
            seen[link.name] = i
            if link.joint_name is not None:
                same = [k for k, other in enumerate(links) if other.joint_name == link.joint_name]
                if same:
                    raise self.error(
                        f"links[{i}].joint_name", f"duplicate joint name {link.joint_name!r} (also links[{same[0]}])"
                    )
            parent = self.parent(item, i, seen, block)
            if parent is not None:
                link = dataclasses.replace(link, parent=parent)
            links.append(link)
        self.tree_conventions(links)
        self.mimics(block, links)
        return tuple(links)

    def mimics(self, block: list, links: list[Link]) -> None:
        """``links[i].mimic: {link, multiplier, offset}``: joint i follows link LINK's joint, which
        must be a coordinate (not a mimic itself), another link of this file."""
        index = {link.name: k for k, link in enumerate(links)}
        for i, item in enumerate(block):
            if not isinstance(item, Mapping) or item.get("mimic") is None:
                continue
            path = f"links[{i}].mimic"
            spec = self.mapping(
                item["mimic"], path, K.MIMIC_KEYS, ("link",), what="a mapping of link, multiplier and offset"
            )
            leader = spec["link"]
            if not isinstance(leader, str) or leader not in index:
                raise self.error(
                    f"{path}.link", f"unknown link {_kind(leader)} (the link whose joint this one follows)"
                )
            k = index[leader]
            if k == i:
                raise self.error(f"{path}.link", "a joint cannot follow itself")
            other = block[k]
            if isinstance(other, Mapping) and other.get("mimic") is not None:
                raise self.error(f"{path}.link", f"link {leader!r} follows another joint itself: follow its leader")
            multiplier = self.expr(spec.get("multiplier", 1), f"{path}.multiplier")
            offset = self.expr(spec.get("offset", 0), f"{path}.offset")
            m = self.numeric(multiplier)
            if m is not None and m == 0:
                raise self.error(
                    f"{path}.multiplier",
                    "must not be 0 (a joint that does not move is a fixed one: merge it, or lock it in import-urdf)",
                )
            if self.numeric(offset) is not None and links[i].revolute:
                offset = self.angle(offset, spec.get("offset", 0), f"{path}.offset")
            links[i] = dataclasses.replace(links[i], mimic=Mimic(leader=k, multiplier=multiplier, offset=offset))

    def parent(self, item: Mapping, i: int, seen: Mapping[str, int], block: list) -> int | None:
        """``links[i].parent``: the 0-based index of a link listed before, −1 for ``base``, None
        when absent (the link listed before it)."""
        if "parent" not in item or item["parent"] is None:
            return None
        raw, path = item["parent"], f"links[{i}].parent"
        if not isinstance(raw, str):
            raise self.error(path, f"must be a link name or {K.BASE_NAME!r}, got {_kind(raw)}")
        if raw == K.BASE_NAME or raw == self.base_name:
            return -1
        name = item.get("name", f"link{i + 1}")
        if raw == name:
            raise self.error(path, f"link {raw!r} cannot hang from itself (a cycle)")
        if raw in seen and seen[raw] < i:
            return seen[raw]
        later = [
            k
            for k, other in enumerate(block)
            if isinstance(other, Mapping) and other.get("name", f"link{k + 1}") == raw
        ]
        if later:
            raise self.error(
                path, f"link {raw!r} is listed after this link (links[{later[0]}]): list links parents first"
            )
        import difflib

        hint = difflib.get_close_matches(raw, list(seen), n=1, cutoff=0.6)
        raise self.error(
            path,
            f"unknown link {raw!r}"
            + (f" (did you mean {hint[0]!r}?)" if hint else "")
            + f" (a link listed before, or {K.BASE_NAME!r})",
        )

    def tree_conventions(self, links: list[Link]) -> None:
        """A tree in standard DH: a child frame is placed from its parent's link frame, which
        standard DH ties to the parent's *one* child; siblings need another convention."""
        if self.convention != "standard_dh":
            return
        children: dict[int, list[int]] = {}
        for k, link in enumerate(links):
            children.setdefault(link.parent_index, []).append(k)
        for p, kids in children.items():
            if len(kids) > 1:
                raise self.error(
                    f"links[{kids[1]}].parent",
                    f"links[{kids[0]}] and links[{kids[1]}] hang from the same "
                    f"{'base' if p < 0 else 'link ' + repr(links[p].name)}: standard DH cannot place siblings "
                    "(use convention modified_dh with gamma and b, or urdf)",
                )

    # -- operational frames --------------------------------------------------
    def frames(self, block: Any, links: tuple[Link, ...]) -> tuple[Frame, ...]:
        """``frames: [{name, link, origin: {xyz, rpy}}]``: frames fixed to links."""
        if not isinstance(block, list):
            raise self.error("frames", f"must be a list of frames ({{name, link, origin}}), got {_kind(block)}")
        if len(block) > K.MAX_FRAMES:
            raise self.error("frames", f"too many frames ({len(block)}, at most {K.MAX_FRAMES})")
        index = {link.name: k for k, link in enumerate(links)}
        if self.floating:  # a frame may be fixed to the floating base body (link -1)
            index.setdefault(self.base_name, -1)
        out: list[Frame] = []
        seen: dict[str, int] = {}
        for j, item in enumerate(block):
            path = f"frames[{j}]"
            item = self.mapping(item, path, K.FRAME_KEYS, K.FRAME_REQUIRED, what="a mapping of name, link and origin")
            name = item["name"]
            if not isinstance(name, str) or not K.LINK_NAME_RE.fullmatch(name) or len(name) > K.MAX_NAME_LENGTH:
                raise self.error(f"{path}.name", f"invalid frame name {_kind(name)} (letters, digits, '_', '-', '.')")
            if name in seen:
                raise self.error(f"{path}.name", f"duplicate frame name {name!r} (also frames[{seen[name]}])")
            seen[name] = j
            link = item["link"]
            if not isinstance(link, str) or link not in index:
                import difflib

                hint = (
                    difflib.get_close_matches(str(link), list(index), n=1, cutoff=0.6) if isinstance(link, str) else []
                )
                raise self.error(
                    f"{path}.link", f"unknown link {_kind(link)}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                )
            origin = self.origin(item.get("origin"), f"{path}.origin")  # in the link frame {link}, every convention
            out.append(Frame(name=name, link=index[link], origin=origin))
        return tuple(out)

    def link(self, item: Any, i: int) -> Link:
        path = f"links[{i}]"
        urdf = self.convention == "urdf"
        self._link_keys(item, path)
        item = self.mapping(
            item, path, K.URDF_LINK_KEYS if urdf else K.LINK_KEYS, K.LINK_REQUIRED, what="a mapping of link fields"
        )
        name = item.get("name", f"link{i + 1}")
        if not isinstance(name, str) or not K.LINK_NAME_RE.fullmatch(name):
            raise self.error(f"{path}.name", f"invalid link name {_kind(name)} (letters, digits, '_', '-', '.')")
        joint = item["joint"]
        if joint not in K.JOINT_TYPES:
            raise self.error(
                f"{path}.joint", f"unknown joint type {_kind(joint)} (allowed: {', '.join(K.JOINT_TYPES)})"
            )
        dh = origin = axis = None
        if urdf:
            origin = self.origin(item.get("origin"), f"{path}.origin")
            axis = self.axis(item.get("axis", [0, 0, 1]), f"{path}.axis")
        else:
            dh = self.dh(item, path)
        limits = self.limits(item["limits"], f"{path}.limits") if item.get("limits") is not None else None
        mass, com, inertia = self._link_body(item, path)
        friction, armature = self._link_drive(item, path)
        joint_name = item.get("joint_name")
        if joint_name is not None and not (isinstance(joint_name, str) and K.JOINT_NAME_RE.fullmatch(joint_name)):
            raise self.error(
                f"{path}.joint_name",
                f"invalid joint name {_kind(joint_name)} (1 to 128 printable characters, no quotes or backslashes)",
            )
        return Link(
            index=i + 1,
            name=name,
            joint=joint,
            dh=dh,
            joint_name=joint_name,
            mass=mass,
            com=com,
            inertia=inertia,
            friction=friction,
            origin=origin,
            axis=axis,
            limits=limits,
            armature=armature,
        )

    def _link_keys(self, item: Any, path: str) -> None:
        """A link's keys of the other conventions refused: DH fields under convention urdf, origin
        and axis under the DH conventions."""
        urdf = self.convention == "urdf"
        if isinstance(item, Mapping):
            for key in item:
                if urdf and key in K.DH_KEYS:
                    raise self.error(
                        f"{path}.{key}", f"unknown key {key!r}: convention urdf places joints with origin and axis"
                    )
                if not urdf and key in ("origin", "axis"):
                    raise self.error(
                        f"{path}.{key}",
                        f"unknown key {key!r}: only convention urdf has origin and axis (this file uses "
                        f"{self.convention})",
                    )

    def _link_body(self, item: Mapping, path: str) -> tuple[sp.Expr, sp.ImmutableMatrix, sp.ImmutableMatrix]:
        """A link's (mass, centre of mass, inertia tensor): the mass not negative, the centre of mass
        of finite lengths (default the frame origin), a massless link's inertia zero."""
        mass = self.expr(item["mass"], f"{path}.mass")
        m = self.numeric(mass)
        if m is not None and m < 0:
            raise self.error(f"{path}.mass", f"mass must not be negative, got {m:g}")
        com = self.vector3(item["com"], f"{path}.com") if "com" in item else sp.ImmutableMatrix([0, 0, 0])
        for k in range(3):
            self.check_length(com[k], f"{path}.com[{k}]")
        inertia = self.inertia(item.get("inertia", "point"), mass, f"{path}.inertia")
        if m == 0:
            numeric = inertia.xreplace(self.values) if self.values else inertia
            if any(not (e.is_number and e == 0) for e in numeric):
                raise self.error(f"{path}.inertia", "a massless link (mass 0) must have a zero inertia tensor")
        return mass, com, inertia

    def _link_drive(self, item: Mapping, path: str) -> tuple[Friction, sp.Expr]:
        """A link's joint friction (viscous and Coulomb, 6.110-6.112) and armature (the drive's
        reflected rotor inertia), each coefficient non-negative; none by default."""
        friction = Friction()
        if item.get("friction") is not None:
            fr = self.mapping(item["friction"], f"{path}.friction", K.FRICTION_KEYS)
            friction = Friction(**{k: self.expr(fr[k], f"{path}.friction.{k}") for k in fr})
            for k in fr:
                v = self.numeric(getattr(friction, k))
                if v is not None and v < 0:
                    raise self.error(f"{path}.friction.{k}", f"friction coefficient must be non-negative, got {v:g}")
        armature = sp.S.Zero
        if item.get("armature") is not None:
            armature = self.expr(item["armature"], f"{path}.armature")
            v = self.numeric(armature)
            if v is not None and v < 0:
                raise self.error(
                    f"{path}.armature", f"armature (reflected rotor inertia) must be non-negative, got {v:g}"
                )
        return friction, armature

    def origin(self, block: Any, path: str) -> Origin:
        """{xyz: [x, y, z], rpy: [roll, pitch, yaw]} (URDF semantics), both optional."""
        if block is None:
            return Origin()
        block = self.mapping(block, path, K.ORIGIN_KEYS, what="a mapping {xyz: [x, y, z], rpy: [r, p, y]}")
        xyz = tuple(self.vector3(block["xyz"], f"{path}.xyz")) if "xyz" in block else Origin().xyz
        for k, v in enumerate(xyz):
            self.check_length(v, f"{path}.xyz[{k}]")
        rpy = Origin().rpy
        if "rpy" in block:
            raw = block["rpy"]
            rpy = tuple(
                self.angle(v, raw[k], f"{path}.rpy[{k}]") for k, v in enumerate(self.vector3(raw, f"{path}.rpy"))
            )
        return Origin(xyz=xyz, rpy=rpy)

    def axis(self, raw: Any, path: str) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
        """The joint axis, normalised; an error when it is zero."""
        v = self.vector3(raw, path)
        norm2 = sum(c**2 for c in v)
        x = self.numeric(norm2)
        if x is not None and not x > 1e-24:
            raise self.error(path, "joint axis must not be zero")
        if x is not None:  # components below double resolution of the axis are zero in any case
            big = max(abs(float(c.xreplace(self.values))) for c in v)
            v = sp.ImmutableMatrix([sp.S.Zero if abs(float(c.xreplace(self.values))) < 1e-16 * big else c for c in v])
            norm2 = sum(c**2 for c in v)
        if norm2 == 1:
            return tuple(v)
        norm = sp.sqrt(norm2)
        return tuple(c / norm for c in v)

    def limits(self, block: Any, path: str) -> Limits:
        block = self.mapping(block, path, K.LIMIT_KEYS)
        values = {}
        for k in block:
            x = self.numeric(self.expr(block[k], f"{path}.{k}"))
            if x is None:
                raise self.error(f"{path}.{k}", "limits must be numeric")
            values[k] = x
        if values.get("lower") is not None and values.get("upper") is not None and values["lower"] > values["upper"]:
            raise self.error(path, f"lower limit {values['lower']:g} is above the upper limit {values['upper']:g}")
        return Limits(**values)

    def dh(self, item: Mapping, path: str) -> DH:
        values = {}
        keys = K.DH_KEYS
        if path.startswith("links"):
            keys = K.DH_KEYS + K.TREE_DH_KEYS
            if self.convention != "modified_dh":
                for key in K.TREE_DH_KEYS:
                    if key in item:
                        raise self.error(
                            f"{path}.{key}",
                            f"{key} places a child from its parent's frame in convention modified_dh only "
                            f"(this file uses {self.convention}; in urdf each origin is given from the parent's frame)",
                        )
        for key in keys:
            if key not in item:
                values[key] = sp.S.Zero
                continue
            sub = f"{path}.{key}" if path else key
            v = self.expr(item[key], sub)
            if key in ("alpha", "theta", "gamma"):
                v = self.angle(v, item[key], sub)
            else:
                self.check_length(v, sub)
            values[key] = v
        return DH(**values)

    def angle(self, v: sp.Expr, raw: Any, path: str) -> sp.Expr:
        if self.angle_unit == "deg":
            if v.free_symbols:  # numeric angles are degrees; angles given by parameters are radians
                return v
            if v.has(sp.pi):
                self.warn(path, f"angle {raw!r} contains pi in a file whose angles are degrees")
            return v * sp.pi / 180
        x = self.numeric(v)
        if x is not None and abs(x) > TWO_PI + 1e-9:
            self.warn(path, f"angle {x:g} rad is larger than 2*pi: degrees? (set 'units: {{angle: deg}}')")
        elif x is not None:
            k, off = near_right_angle(x)
            if k != 0 and resolve_tolerance(None, self.tolerance) < off <= NEAR_MISS:
                exact = {1: "pi/2", -1: "-pi/2", 2: "pi", -2: "-pi"}.get(k, f"{k}*pi/2")
                self.near_angles.append((path, x, off, exact))  # one warning for them all (near_right_angle_warning)
        return v

    def tolerance_field(self, value: Any) -> float:
        """The description's structure-recovery tolerance (rad): a number in [0, 0.1), written as a
        number or as a numeric string (YAML reads ``1e-4``, without a point, as one)."""
        if isinstance(value, str) and value.strip():
            e = self._expr(value, "tolerance")
            value = float(e) if e.is_number and e.is_real else value
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value < K.MAX_TOLERANCE:
            raise self.error(
                "tolerance",
                f"must be a number of radians in [0, {K.MAX_TOLERANCE:g}) (numbers within it of exact "
                f"right angles, zeros and ones are taken as exact), got {_kind(value)}",
            )
        return float(value)

    def near_right_angle_warning(self, links) -> None:
        """One warning for every angle that is near a multiple of pi/2 but outside the tolerance
        (an imported URDF can have many: 1.5708 for pi/2), naming the links and the fix."""
        if not self.near_angles:
            return
        found = self.near_angles
        largest = max(off for _, _, off, _ in found)
        suggest = f"{10.0 ** math.ceil(math.log10(largest)):.0e}".replace("e-0", "e-")
        tolerance = resolve_tolerance(None, self.tolerance)
        fix = (
            f"take them as exact with 'tolerance: {suggest}' in the description (import-urdf --tolerance {suggest} "
            "writes it) "
            f"or --tolerance {suggest} on derive, check, count and latex"
        )
        if len(found) == 1:
            path, x, off, exact = found[0]
            self.warn(
                path,
                f"angle {x!r} is {off:.2g} rad from {exact} (angles within {tolerance:g} rad of a multiple of pi/2 "
                f"are taken as exact): write {exact} if that is meant, or {fix}",
                kind="near_right_angle",
                value=largest,
            )
            return
        names = []
        for path, *_ in found:
            m = re.match(r"links\[(\d+)\]", path)
            label = str(links[int(m.group(1))].name) if m and int(m.group(1)) < len(links) else path
            if label not in names:
                names.append(label)
        shown = ", ".join(names[:6]) + (f", ... ({len(names)} in all)" if len(names) > 6 else "")
        low = min(off for _, _, off, _ in found)
        spread = f"{low:.2g}" if f"{low:.2g}" == f"{largest:.2g}" else f"{low:.2g} to {largest:.2g}"
        self.warn(
            found[0][0],
            f"{len(found)} angles of {shown} are {spread} rad from multiples of pi/2 (such as 1.5708 for pi/2; "
            f"within {tolerance:g} rad they are taken as exact): they are used as written; write pi/2 where it "
            f"is meant, or {fix}",
            kind="near_right_angle",
            value=largest,
        )

    def check_length(self, v: sp.Expr, path: str) -> None:
        x = self.numeric(v)
        if x is not None and abs(x) > LONG_LENGTH:
            self.warn(path, f"length {x:g} m is longer than {LONG_LENGTH:g} m: millimetres or inches?")

    # -- inertia ------------------------------------------------------------
    def inertia(self, spec: Any, mass: sp.Expr, path: str) -> sp.ImmutableMatrix:
        if spec == "point" or spec is None:
            return inertia_lib.point()
        if isinstance(spec, str):
            raise self.error(
                path,
                f"unknown inertia primitive {spec!r} (allowed: {', '.join(K.PRIMITIVES)}, or the keys "
                f"{', '.join(K.INERTIA_KEYS)})",
            )
        if isinstance(spec, (list, tuple)):
            raise self.error(
                path,
                "must be a mapping {ixx, iyy, izz, ixy, ixz, iyz} or a primitive, not a list (element orders differ "
                "between tools)",
            )
        if not isinstance(spec, Mapping):
            raise self.error(
                path, f"must be a mapping of ixx, iyy, izz, ixy, ixz, iyz or a primitive, got {_kind(spec)}"
            )
        primitives = [k for k in spec if k in K.PRIMITIVE_KEYS]
        if primitives:
            if len(spec) != 1:
                raise self.error(
                    path, f"give either one primitive or the six elements, not both (found {', '.join(map(str, spec))})"
                )
            tensor = self.primitive(primitives[0], spec[primitives[0]], mass, f"{path}.{primitives[0]}")
        else:
            spec = self.mapping(spec, path, K.INERTIA_KEYS + tuple(K.PRIMITIVE_KEYS), K.INERTIA_REQUIRED)
            elems = {k: self.expr(spec[k], f"{path}.{k}") if k in spec else sp.S.Zero for k in K.INERTIA_KEYS}
            tensor = inertia_lib.tensor(**elems)
        self.check_tensor(tensor, path)
        return tensor

    def primitive(self, kind: str, spec: Any, mass: sp.Expr, path: str) -> sp.ImmutableMatrix:
        dims, optional = K.PRIMITIVE_KEYS[kind]
        spec = self.mapping(spec, path, dims + optional, dims, what=f"a mapping of {', '.join(dims + optional)}")
        values = {}
        for key in dims:
            v = self.expr(spec[key], f"{path}.{key}")
            x = self.numeric(v)
            if x is not None and not x > 0:
                raise self.error(f"{path}.{key}", f"dimension must be positive, got {x:g}")
            self.check_length(v, f"{path}.{key}")
            values[key] = v
        if "axis" in spec:
            if spec["axis"] not in K.AXES:
                raise self.error(f"{path}.axis", f"must be one of x, y, z, got {_kind(spec['axis'])}")
            values["axis"] = spec["axis"]
        return getattr(inertia_lib, kind)(mass, **values)

    def check_tensor(self, tensor: sp.ImmutableMatrix, path: str) -> None:
        numeric = tensor.xreplace(self.values) if self.values else tensor
        for k, e in enumerate(numeric):
            if e.has(sp.zoo, sp.oo, -sp.oo, sp.nan) or (e.is_number and not e.is_extended_real):
                raise self.error(path, "inertia tensor is not finite and real with the declared parameter values")
        if not all(e.is_number for e in numeric):
            return
        check = inertia_lib.check_physical(numeric)
        if not check.psd:
            moments = ", ".join(f"{x:.6g}" for x in check.principal)
            raise self.error(path, f"inertia tensor is not positive semidefinite (principal moments {moments})")
        if not check.triangle:
            moments = ", ".join(f"{x:.6g}" for x in check.principal)
            self.warn(path, f"principal moments {moments} violate the triangle inequality (no rigid body has them)")

    # -- tool and task ------------------------------------------------------
    def tool(self, block: Any) -> Tool:
        if self.convention == "urdf":
            return Tool(dh=None, origin=self.origin(block, "tool"))
        block = self.mapping(block, "tool", K.TOOL_KEYS, what="a mapping of alpha, a, d, theta")
        return Tool(self.dh(block, "tool"))

    def task(self, block: Any, dof: int) -> Task:
        block = self.mapping(block, "task", K.TASK_KEYS, ("components",))
        frame = block.get("frame", "tool")
        if frame not in K.TASK_FRAMES:
            raise self.error("task.frame", f"unknown task frame {_kind(frame)} (allowed: {', '.join(K.TASK_FRAMES)})")
        comps = block["components"]
        if not isinstance(comps, list):
            raise self.error(
                "task.components", f"must be a list of components ({', '.join(K.TASK_COMPONENTS)}), got {_kind(comps)}"
            )
        for j, c in enumerate(comps):
            if c not in K.TASK_COMPONENTS:
                raise self.error(
                    f"task.components[{j}]", f"unknown component {_kind(c)} (allowed: {', '.join(K.TASK_COMPONENTS)})"
                )
            if c in comps[:j]:
                raise self.error(f"task.components[{j}]", f"component {c!r} repeated")
        if len(comps) != dof:
            raise self.error("task.components", f"needs exactly {dof} components (one per joint), got {len(comps)}")
        return Task(frame, tuple(comps))
