"""C99 backend: ``NAME_dynamics.h`` from ``templates/c/dynamics.h.j2``.

Printer: :class:`~symdyn.codegen.backends.c.printer.CPrinter` (math calls and literals through
the header's ``NAME_sin`` / ``NAME_R`` macros, so the scalar type is the header's choice);
arrays are flat and row-major (``q[0]``, ``M[i*n + j]``). The C++ backend renders the same
context (:func:`c_context`) through the same function macro.
"""

from __future__ import annotations

from ....errors import SymdynError
from ...body import Namer, body
from ...render import _common, _template, shared_context, unused_arguments
from .. import Backend
from .printer import CPrinter

__all__ = ["CPrinter", "c_context", "render_c", "BACKEND"]


def _namer(spec) -> Namer:
    cols = {a.name: a.cols for a in (*spec.inputs, *spec.locals, *spec.outputs)}

    def element(array: str, row: int, col: int, matrix: bool) -> str:
        return f"{array}[{row * cols[array] + col}]" if matrix else f"{array}[{row}]"  # flat, row-major

    return Namer(element, lambda name: f"p->{name}")


def c_context(dyn, spec) -> dict:
    """The template values of one function for the C header (and the C++ header's kernels)."""
    b = body(dyn, spec, lambda names: CPrinter(names, dyn.robot.name), _namer(spec))
    ctx = shared_context(dyn, spec)
    ctx.update({
        "assignments": [*b.assignments, *([b.check] if b.check else [])],
        "stores": list(b.stores),
        "solve": list(b.solve),
        "solve_stores": list(b.solve_stores),
        "solve_check_line": b.solve_check,
        "unused": unused_arguments(dyn, spec, b.reads),
        "uses_params": "p" in b.reads,
    })
    return ctx


def check_names(dyn, names=()) -> None:
    """A one-line SymdynError for a robot whose name makes one of the header's names (NAME_REAL,
    NAME_sign, NAME_params, ...) an identifier of the C or POSIX headers (``itimer``:
    ITIMER_REAL of <sys/time.h>)."""
    from ...stdlib_names import C_PREFIXES

    robot = dyn.robot
    if robot.name in C_PREFIXES:
        raise SymdynError(robot.source or "<robot>", "name", f"{robot.name!r} would make one of the C header's names "
                          f"({robot.name}_real, {robot.name.upper()}_REAL, {robot.name}_sign, ...) a name of the C or POSIX "
                          f"headers; rename the robot (e.g. {robot.name}_arm)")


def render_c(dyn, specs, contexts=None) -> str:
    ctx = _common(dyn, specs)
    ctx["functions"] = contexts if contexts is not None else [c_context(dyn, s) for s in specs]
    return _template("c/dynamics.h.j2").render(**ctx)


BACKEND = Backend("c", lambda name: f"{name}_dynamics.h", render_c, context=c_context, check=check_names, summary="C99 header")
