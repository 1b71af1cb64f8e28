"""Schema version 1 of robot descriptions: keys, allowed values, names.

The loader (:mod:`symdyn.description.load`) walks a document with these
tables; docs/description.md documents the same schema for users.
"""

from __future__ import annotations

import keyword
import re

from ..model import CONVENTIONS, JOINT_TYPES, TASK_COMPONENTS

SCHEMA_VERSION = 1

TOP_KEYS = (
    "symdyn",
    "name",
    "convention",
    "units",
    "tolerance",
    "gravity",
    "parameters",
    "base",
    "links",
    "tool",
    "task",
    "frames",
)
#: ``base:`` a floating base body (the root every link hangs from, joined to the world by a free-flyer)
BASE_KEYS = ("joint", "name", "mass", "com", "inertia")
BASE_REQUIRED = ("joint", "mass")
BASE_JOINTS = ("floating",)
#: the largest structure-recovery tolerance a description (or --tolerance) may give, rad
MAX_TOLERANCE = 0.1
TOP_REQUIRED = ("symdyn", "name", "links")
UNITS_KEYS = ("angle",)
ANGLE_UNITS = ("rad", "deg")
PARAMETER_KEYS = ("value", "runtime")
DH_KEYS = ("alpha", "a", "d", "theta")
#: Khalil–Kleinfinger's extra pair placing a child from its parent's frame in a tree (modified DH)
TREE_DH_KEYS = ("gamma", "b")
LINK_KEYS = (
    "name",
    "parent",
    "joint",
    "joint_name",
    "mimic",
    *DH_KEYS,
    *TREE_DH_KEYS,
    "mass",
    "com",
    "inertia",
    "friction",
    "armature",
    "limits",
)
URDF_LINK_KEYS = (
    "name",
    "parent",
    "joint",
    "joint_name",
    "mimic",
    "mimic",
    "joint_name",
    "origin",
    "axis",
    "mass",
    "com",
    "inertia",
    "friction",
    "armature",
    "limits",
)
#: ``links[i].parent`` naming the base
BASE_NAME = "base"
#: a joint's name (``links[i].joint_name``, the URDF's as written): printable, without quotes or backslashes
JOINT_NAME_RE = re.compile(r"^[^\x00-\x1f\x7f\"'\\]{1,128}$")
#: links[i].mimic: the joint follows link LINK's: q = multiplier·q_LINK + offset
MIMIC_KEYS = ("link", "multiplier", "offset")
FRAME_KEYS = ("name", "link", "origin")
FRAME_REQUIRED = ("name", "link")
MAX_FRAMES = 256
ORIGIN_KEYS = ("xyz", "rpy")
LIMIT_KEYS = ("lower", "upper", "velocity", "effort")
LINK_REQUIRED = ("joint", "mass")
TOOL_KEYS = DH_KEYS
TASK_KEYS = ("frame", "components")
TASK_FRAMES = ("tool", "base")
FRICTION_KEYS = ("viscous", "coulomb", "coulomb_negative")
INERTIA_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")
INERTIA_REQUIRED = ("ixx", "iyy", "izz")
PRIMITIVES = ("point", "box", "cylinder", "rod", "sphere")
PRIMITIVE_KEYS = {
    "box": (("x", "y", "z"), ()),
    "cylinder": (("radius", "length"), ("axis",)),
    "rod": (("length",), ("axis",)),
    "sphere": (("radius",), ()),
}
AXES = ("x", "y", "z")

ROBOT_NAME_RE = re.compile(r"^[a-z_][a-z0-9_]*$")
PARAMETER_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")
LINK_NAME_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")
MAX_NAME_LENGTH = 64
MAX_LINKS = 64

# Words a name may not be: it becomes a C identifier (robot prefix, params
# field) and a key in generated modules. Everything else is safe by construction: the
# generated code's own names are symdyn.symbols.Local symbols (never equal to a parameter's),
# parameters are read as p->NAME in C and p_NAME in numpy, and the C header sets aside any
# macro named like a parameter (#pragma push_macro / pop_macro).
C_KEYWORDS = frozenset(
    """auto break case char const continue default do double else enum extern float for goto if inline int long
    register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while
    _Bool _Complex _Imaginary _Alignas _Alignof _Atomic _Generic _Noreturn _Static_assert _Thread_local
    bool true false""".split()
)
CPP_KEYWORDS = frozenset(
    """alignas alignof and and_eq asm bitand bitor catch char8_t char16_t char32_t class compl concept consteval
    constexpr constinit const_cast co_await co_return co_yield decltype delete dynamic_cast explicit export friend
    mutable namespace new noexcept not not_eq nullptr operator or or_eq private protected public reinterpret_cast
    requires static_assert static_cast template this thread_local throw try typeid typename using virtual wchar_t
    xor xor_eq""".split()
)
FUNCTION_NAMES = frozenset({"sin", "cos", "tan", "sqrt", "pi", "sign"})


def reserved_reason(name: str) -> str | None:
    """Why a name cannot be a robot or parameter name, or None."""
    if name in FUNCTION_NAMES:
        return f"{name!r} is a function name"
    if name in C_KEYWORDS or name in CPP_KEYWORDS:
        return f"{name!r} is a C/C++ keyword"
    if keyword.iskeyword(name) or name in ("None", "True", "False"):
        return f"{name!r} is a Python keyword"
    if "__" in name:
        return f"{name!r} contains a double underscore (reserved in C and C++)"
    return None


__all__ = [n for n in dir() if n.isupper()] + ["reserved_reason", "CONVENTIONS", "JOINT_TYPES", "TASK_COMPONENTS"]
