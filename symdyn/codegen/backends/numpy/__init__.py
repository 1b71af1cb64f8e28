"""numpy backend: ``NAME_dynamics.py`` from ``templates/python/dynamics.py.j2``.

Printer: :class:`~symdyn.codegen.backends.numpy.printer.NumpyPrinter`; inputs are unpacked into
named columns (``q1 = q[..., 0]``), so every function is vectorised over leading batch axes, and
every local array is deleted right after its last use.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ...body import Line, Namer, body
from ...functions import FRAME_FUNCTIONS, frame_function
from ...render import common_context, shared_context, template
from .. import Backend
from .printer import NumpyPrinter

__all__ = ["NumpyPrinter", "numpy_context", "render_python", "BACKEND"]


@dataclass(frozen=True)
class Statement:
    """``name = expr``, then ``del`` of the locals whose last use it is (``dead``)."""

    name: str
    expr: str
    dead: tuple[str, ...] = ()


def _element(array: str, row: int, col: int, matrix: bool) -> str:
    if array in ("q", "qd", "qdd"):
        return f"{array}{row + 1}"  # unpacked columns
    if array == "f_tip":
        return f"f_tip{row}"
    if array == "dt":  # integrate's time step
        return "dt0"
    return f"{array}[..., {row}, {col}]" if matrix else f"{array}[..., {row}]"


NAMER = Namer(_element, lambda name: f"p_{name}")


def _unpack(name: str) -> str:
    if name.startswith("p_"):
        return f"p[{name[2:]!r}]"
    if name.startswith("f_tip"):
        return f"f_tip[..., {int(name[5:])}]"
    if name == "dt0":
        return "dt[..., 0]"
    base = name.rstrip("0123456789")
    return f"{base}[..., {int(name[len(base) :]) - 1}]"


def _with_deletions(statements: list[Statement], reads: list[frozenset], keep: set[str]) -> list[Statement]:
    """Free every local array right after its last use (``del``), so that a batched call holds
    only the live arrays instead of all of them (less memory, fewer page faults).
    ``reads``: the names each statement reads; ``keep``: names read after the statements."""
    last: dict[str, int] = {}
    for k, read in enumerate(reads):
        for nm in read:
            last[nm] = k
    defined = {st.name for st in statements}
    dies: dict[int, list[str]] = {}
    for nm, k in last.items():
        if nm in defined and nm not in keep:
            dies.setdefault(k, []).append(nm)
    return [replace(st, dead=tuple(sorted(dies.get(k, ())))) for k, st in enumerate(statements)]


def numpy_context(dyn, spec) -> dict:
    """The template values of one function for the numpy module."""
    b = body(dyn, spec, NumpyPrinter, NAMER)
    locals_ = {s.name for s in spec.program.locals}
    program_lines = [*b.assignments, *([b.check] if b.check else [])]
    solve_reads = frozenset().union(
        *(x.reads for x in (*b.solve, *b.solve_stores))
    )  # the solve may read inputs and locals
    read = frozenset().union(*(x.reads for x in (*program_lines, *b.stores))) | solve_reads
    solve_locals = {s.name for s in spec.solve.locals} if spec.solve is not None else set()
    inputs = sorted(nm for nm in read if nm not in locals_ and nm not in solve_locals and "[" not in nm)
    unpack = [Statement(nm, _unpack(nm)) for nm in inputs]
    later = (
        set().union(*(s.reads for s in b.stores)) | solve_reads
    )  # read by the stores and the solve, after the statements
    if b.check:
        later.add(b.check.name)
    if spec.solve is not None:
        later |= {a.name for a in (*spec.outputs, *spec.locals)}
    statements = _with_deletions(
        unpack + [Statement(x.name, x.expr) for x in program_lines],
        [frozenset()] * len(unpack) + [x.reads for x in program_lines],
        later,
    )
    ctx = shared_context(dyn, spec)
    ctx.update(
        {
            "unpack": statements[: len(unpack)],
            "assignments": statements[len(unpack) :],
            "stores": list(b.stores),
            "solve": [Line(x.name, x.expr) for x in b.solve],
            "solve_stores": list(b.solve_stores),
            "solve_check_line": b.solve_check,
            "uses_params": "p" in b.reads,
        }
    )
    return ctx


def render_python(dyn, specs, contexts=None) -> str:
    ctx = common_context(dyn, specs)
    ctx["linearize"] = any(s.name == "forward_dynamics_derivatives" for s in specs)
    ctx["scalar_inputs"] = any(
        a.name == "dt" for s in specs for a in s.inputs
    )  # integrate(q, qd, dt) takes dt as a number
    ctx["functions"] = contexts if contexts is not None else [numpy_context(dyn, s) for s in specs]
    built = {s.name for s in specs}  # frame_placement(q, frame) & co. dispatch to the frames whose functions are here
    ctx["dispatch"] = [
        f for f in ctx["frames"] if all(frame_function(fam, f["ident"]) in built for fam in FRAME_FUNCTIONS)
    ]
    return template("python/dynamics.py.j2").render(**ctx)


BACKEND = Backend(
    "python", lambda name: f"{name}_dynamics.py", render_python, context=numpy_context, summary="numpy module"
)
