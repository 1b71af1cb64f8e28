"""MATLAB / GNU Octave backend: ``DIR/NAME/matlab/NAME_<function>.m``, one function per file.

Each file is one emitted function with the inputs and outputs of the C function: column vectors
(n x 1; a row vector is accepted), n x n matrices, a status as a second output where the C
function returns one (``[qdd, status] = NAME_forward_dynamics(q, qd, tau)``). Runtime and
symbolic parameters are a struct ``p``, the optional last argument, whose default
``NAME_params()`` gives (``NAME_params('g', 0)`` overrides by name). Templates:
``templates/matlab/function.m.j2`` and ``params.m.j2``.

Printer: :class:`MatlabPrinter` (scalar arithmetic; ``sin``, ``abs``, ``power``), inputs as
1-based elements (``q(1)``, ``M(1, 2)``, ``p.m1``).
"""

from __future__ import annotations

import re

from sympy.printing.octave import OctaveCodePrinter

from ....errors import SymdynError
from ...body import Namer, body
from ...printers import Arithmetic
from ...render import common_context, shared_context, template
from .. import Backend

__all__ = ["MatlabPrinter", "matlab_files", "BACKEND", "KEYWORDS"]

#: MATLAB's (and Octave's) keywords: they cannot name a struct field or a function
KEYWORDS = frozenset(
    {
        "break",
        "case",
        "catch",
        "classdef",
        "continue",
        "else",
        "elseif",
        "end",
        "for",
        "function",
        "global",
        "if",
        "otherwise",
        "parfor",
        "persistent",
        "return",
        "spmd",
        "switch",
        "try",
        "while",
        # Octave's own
        "do",
        "until",
        "unwind_protect",
        "unwind_protect_cleanup",
        "end_try_catch",
        "end_unwind_protect",
        "endfor",
        "endfunction",
        "endif",
        "endswitch",
        "endwhile",
        "endparfor",
        "endspmd",
        "methods",
        "properties",
        "events",
        "enumeration",
        "endclassdef",
        "endevents",
        "endmethods",
        "endproperties",
        "endenumeration",
        "__FILE__",
        "__LINE__",
    }
)
#: MATLAB's longest identifier (namelengthmax)
NAME_LENGTH_MAX = 63


class MatlabPrinter(Arithmetic, OctaveCodePrinter):
    """MATLAB/Octave scalar expressions."""

    _NAMES = {"sin": "sin", "cos": "cos", "tan": "tan", "sqrt": "sqrt", "sign": "sign", "fabs": "abs", "pow": "power"}

    def __init__(self, names):
        super().__init__({"inline": True})
        self.names = names

    def _call(self, name: str, arg: str) -> str:
        return f"{self._NAMES[name]}({arg})"


def _local(name: str) -> str:
    return f"v{name}" if name.startswith("_") else name


def _namer() -> Namer:
    def element(array: str, row: int, col: int, matrix: bool) -> str:
        return f"{array}({row + 1}, {col + 1})" if matrix else f"{array}({row + 1})"

    return Namer(element, lambda name: f"p.{name}", _local)


def check_names(dyn, names) -> None:
    """One-line SymdynErrors for names MATLAB cannot take: the robot's (a function-name prefix of
    at most 63 characters in all) and the parameters' (struct fields: no keyword)."""
    robot = dyn.robot
    source = robot.source or "<robot>"
    if not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", robot.name):
        raise SymdynError(
            source,
            "name",
            f"{robot.name!r} cannot begin the MATLAB function names of the matlab target "
            "(a MATLAB name starts with a letter)",
        )
    longest = max([f"{robot.name}_{name}" for name in names] + [f"{robot.name}_params"], key=len)
    if len(longest) > NAME_LENGTH_MAX:
        raise SymdynError(
            source,
            "name",
            f"{robot.name!r} makes the MATLAB function name {longest!r} longer than "
            f"MATLAB's {NAME_LENGTH_MAX} characters (matlab target): choose a shorter robot name",
        )
    for p in robot.parameters:
        if p.kind != "constant" and (p.name in KEYWORDS or p.name.startswith("_")):
            raise SymdynError(
                source,
                f"parameters.{p.name}",
                "the name cannot be a field of the MATLAB parameter struct "
                "of the matlab target (a MATLAB keyword, or a name starting with '_')",
            )


def matlab_context(dyn, spec) -> dict:
    """The template values of one function."""
    ctx = shared_context(dyn, spec)
    ctx["body"] = body(dyn, spec, MatlabPrinter, _namer())
    ctx["positive"] = [_local(d) for d in spec.positive]
    return ctx


def matlab_files(dyn, specs, contexts=None) -> dict[str, str]:
    """{``matlab/NAME_<function>.m``: text} for every function, and ``matlab/NAME_params.m``."""
    check_names(dyn, [s.name for s in specs])
    ctx = common_context(dyn, specs)
    name = dyn.robot.name
    files = {}
    for k, spec in enumerate(specs):
        f = contexts[k] if contexts is not None else matlab_context(dyn, spec)
        files[f"matlab/{name}_{spec.name}.m"] = template("matlab/function.m.j2").render(f=f, **ctx)
    if ctx["has_params"]:
        files[f"matlab/{name}_params.m"] = template("matlab/params.m.j2").render(**ctx)
    files[f"matlab/{name}_model.m"] = template("matlab/model.m.j2").render(**ctx)
    return files


BACKEND = Backend(
    "matlab",
    lambda name: f"matlab/{name}_*.m",
    None,
    context=matlab_context,
    check=check_names,
    summary="MATLAB/Octave functions, one per file",
    files=matlab_files,
)
