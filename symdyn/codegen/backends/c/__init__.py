"""C99 backend: ``NAME_dynamics.h`` from ``templates/c/dynamics.h.j2``.

Printer: :class:`~symdyn.codegen.backends.c.printer.CPrinter` (math calls and literals through
the header's ``NAME_sin`` / ``NAME_R`` macros, so the scalar type is the header's choice);
arrays are flat and row-major (``q[0]``, ``M[i*n + j]``). The C++ backend renders the same
context (:func:`c_context`) through the same function macro.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

import sympy as sp

from ....errors import SymdynError
from ...body import Namer, body, names, reads_of
from ...functions import BATCHED
from ...render import common_context, shared_context, template, unused_arguments
from .. import Backend
from .printer import CPrinter

__all__ = ["CPrinter", "c_context", "render_c", "BACKEND"]


def _namer(spec) -> Namer:
    cols = {a.name: a.cols for a in (*spec.inputs, *spec.locals, *spec.outputs)}

    def element(array: str, row: int, col: int, matrix: bool) -> str:
        return f"{array}[{row * cols[array] + col}]" if matrix else f"{array}[{row}]"  # flat, row-major

    return Namer(element, lambda name: f"p->{name}")


def paired_angles(dyn, spec) -> list[sp.Expr]:
    """The joint angles whose sine and cosine a function's program both computes, in order of
    first use: the C and C++ headers compute them together at the function's start, by one call
    of ``NAME_sincos_`` (a loop the compiler vectorises, for double; libm's sin and cos
    otherwise). Only plain joint angles: an angle that costs arithmetic (q1 + q2, q2 + θ) keeps
    its own calls, so that the header's operation counts stay the executed ones."""
    program = spec.program
    joints = set(dyn.q)
    seen: dict[sp.Expr, set[str]] = {}
    for e in [e for _, e in program.assignments] + [e for _, es in program.outputs for e in es]:
        for f in _trig_atoms(e):
            if f.args[0] in joints:
                seen.setdefault(f.args[0], set()).add(f.func.__name__)
    return [a for a, kinds in seen.items() if kinds == {"sin", "cos"}]


@lru_cache(maxsize=1 << 16)
def _trig_atoms(e: sp.Expr) -> tuple[sp.Expr, ...]:
    """The sines and cosines in ``e``, sorted (remembered: the programs of one robot share most
    of their assignments, and every header prints each function in more than one form)."""
    return tuple(sorted(e.atoms(sp.sin, sp.cos), key=sp.default_sort_key))


def _with_angles(dyn, spec):
    """(spec with sin(a_k), cos(a_k) of :func:`paired_angles` read from the precomputed arrays,
    the angles, their symbols' names)."""
    angles = paired_angles(dyn, spec)
    if not angles:
        return spec, [], {}
    swap, extra = {}, {}
    for k, a in enumerate(angles):
        sn, cs = sp.Symbol(f"_sn{k}", real=True), sp.Symbol(f"_cs{k}", real=True)
        swap[sp.sin(a)], swap[sp.cos(a)] = sn, cs
        extra[sn], extra[cs] = f"sn_[{k}]", f"cs_[{k}]"
    program = spec.program

    def swapped(e: sp.Expr) -> sp.Expr:  # (xreplace only where a swapped sine or cosine is)
        return e.xreplace(swap) if any(f in swap for f in _trig_atoms(e)) else e

    program = dataclasses.replace(
        program,
        assignments=tuple((s, swapped(e)) for s, e in program.assignments),
        outputs=tuple((name, tuple(swapped(e) for e in es)) for name, es in program.outputs),
    )
    return dataclasses.replace(spec, program=program), angles, extra


def printed_angles(dyn, spec, angles=None) -> list[str]:
    """The C expressions (``q[1]``, ...) of the angles whose sines and cosines ``spec`` computes
    at its start (:func:`paired_angles` unless given)."""
    pr = CPrinter(names(dyn, spec, _namer(spec)), dyn.robot.name)
    return [pr.doprint(a) for a in (paired_angles(dyn, spec) if angles is None else angles)]


def c_context(dyn, spec) -> dict:
    """The template values of one function for the C header (and the C++ header's kernels)."""
    printed, angles, extra = _with_angles(dyn, spec)
    namer = _namer(spec)
    b = body(dyn, printed, lambda names: CPrinter(names, dyn.robot.name), namer, extra)
    reads = b.reads | reads_of(dyn, angles)
    ctx = shared_context(dyn, spec)
    ctx.update(
        {
            "assignments": [*b.assignments, *([b.check] if b.check else [])],
            "stores": list(b.stores),
            "solve": list(b.solve),
            "solve_stores": list(b.solve_stores),
            "solve_check_line": b.solve_check,
            "angles": printed_angles(dyn, spec, angles),
            "unused": unused_arguments(dyn, spec, reads),
            "uses_params": "p" in reads,
        }
    )
    if spec.name in BATCHED:  # the batch kernel's lane-private arrays (templates/c/function.j2, batch)
        arrays = {a.name: a for a in (*spec.outputs, *spec.locals)}
        solved = [arrays[n] for n in dict.fromkeys(s.array for s in b.solve_stores)]
        # what leaves the lane loop: the outputs, or (products) the arrays the products read
        lane_out = (
            [a for a in solved if a in spec.outputs or a.name in ("dtau_dq", "dtau_dqd")]
            if spec.products
            else list(spec.outputs)
        )
        ctx.update(
            {
                "batch": True,
                "lane_outputs": lane_out,
                "lane_plan": [_lane_plan(a, (*b.stores, *b.solve_stores)) for a in lane_out],
                "lane_locals": [a for a in spec.locals if a not in lane_out and a.name != spec.check],
                "lane_unused": [
                    v for v in unused_arguments(dyn, spec, b.reads) if v not in {a.name for a in spec.outputs}
                ],
            }
        )
    else:
        ctx["batch"] = False
    return ctx


#: entries of an array a batch kernel writes per loop over its states: GCC vectorises a loop
#: whose stores are this many consecutive entries of each state (a transpose in registers)
LANE_GROUP = 4


def _lane_plan(array, stores) -> dict:
    """How an array leaves a batch kernel's loop over its states. ``rows``: the entries that vary
    by state, each once (a mirrored entry of a symmetric M is its source, a number is no row),
    copied out of the lane loop as rows of the kernel's structure of arrays; ``groups``: every
    entry (index, row or None, the number when no row), LANE_GROUP consecutive ones per group."""
    of = {s.index: s for s in stores if s.array == array.name}
    assert sorted(of) == list(range(array.size)), (array.name, sorted(of))
    row_of: dict[int, int] = {}  # source entry -> its row
    entries = []
    for k in range(array.size):
        s = of[k]
        while s.mirror:
            s = of[s.mirror_index]
        if s.constant:
            entries.append({"index": k, "row": None, "value": s.expr})
        else:
            entries.append({"index": k, "row": row_of.setdefault(s.index, len(row_of)), "value": None})
    groups = [entries[k : k + LANE_GROUP] for k in range(0, len(entries), LANE_GROUP)]
    return {"name": array.name, "size": array.size, "rows": list(row_of), "groups": groups}


def check_names(dyn, names=()) -> None:
    """A one-line SymdynError for a robot whose name makes one of the header's names (NAME_REAL,
    NAME_sign, NAME_params, ...) an identifier of the C or POSIX headers (``itimer``:
    ITIMER_REAL of <sys/time.h>)."""
    from ...stdlib_names import C_PREFIXES

    robot = dyn.robot
    if robot.name in C_PREFIXES:
        raise SymdynError(
            robot.source or "<robot>",
            "name",
            f"{robot.name!r} would make one of the C header's names "
            f"({robot.name}_real, {robot.name.upper()}_REAL, {robot.name}_sign, ...) a name of the C or POSIX "
            f"headers; rename the robot (e.g. {robot.name}_arm)",
        )


def render_c(dyn, specs, contexts=None) -> str:
    ctx = common_context(dyn, specs)
    ctx["functions"] = contexts if contexts is not None else [c_context(dyn, s) for s in specs]
    ctx["uses_angles"] = any(f["angles"] for f in ctx["functions"])
    return template("c/dynamics.h.j2").render(**ctx)


BACKEND = Backend(
    "c", lambda name: f"{name}_dynamics.h", render_c, context=c_context, check=check_names, summary="C99 header"
)
