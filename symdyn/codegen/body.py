"""A function's body as target-neutral lines: what a backend prints, in the order it runs.

:func:`body` walks a :class:`~symdyn.codegen.spec.FunctionSpec` once and returns its
temporaries, the entries stored into output (or local) arrays, the unrolled solve of forward
dynamics and the singularity check, each expression printed by the backend's printer through
the backend's names for the inputs (``q[0]``, ``q(1)``, ``p.m1`` ...). The layout of the file
(signatures, loops, status handling) stays in the backend's templates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import sympy as sp

from .. import symbols as S
from ..optimize import free_of
from ..result import Dynamics
from .spec import FunctionSpec, solve_entries, wrench_names

__all__ = ["Line", "Store", "Body", "body", "Namer", "names"]


@dataclass(frozen=True)
class Line:
    """A temporary: ``name = expr``; reads: the names (as printed) the expression reads."""

    name: str
    expr: str
    reads: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Store:
    """An entry of an array: ``array[row, col] = expr`` (``index`` = row * cols + col, row-major).
    ``mirror``: a symmetric matrix's lower entry, equal to entry (col, row) already stored."""

    array: str
    row: int
    col: int
    index: int
    expr: str
    matrix: bool
    mirror: bool = False
    reads: frozenset[str] = frozenset()
    #: a mirror's source entry (col, row) as a flat row-major index
    mirror_index: int = -1
    #: the entry is a number (the same for every state: a batch kernel writes it directly)
    constant: bool = False


@dataclass(frozen=True)
class Body:
    """assignments, then stores (outputs and locals), then the solve's assignments, its check and
    stores; check: the temporary holding det J of a closed Cartesian form, printed last of assignments."""

    assignments: tuple[Line, ...]
    stores: tuple[Store, ...]
    solve: tuple[Line, ...] = ()
    solve_stores: tuple[Store, ...] = ()
    check: Line | None = None
    #: the inputs the body reads: array names (``q``, ``tau`` ...) and ``p`` for a parameter
    reads: frozenset[str] = frozenset()
    #: the solve's singularity test (composed Cartesian forms): ``detJ``, printed after the solve's lines
    solve_check: Line | None = None


#: names a backend gives to inputs: element(array, row, col, is_matrix) and param(name)
@dataclass(frozen=True)
class Namer:
    element: Callable[[str, int, int, bool], str]
    param: Callable[[str], str]
    #: a temporary's name in the target (MATLAB identifiers cannot start with "_")
    local: Callable[[str], str] = lambda name: name


def names(dyn: Dynamics, spec: FunctionSpec, namer: Namer) -> dict[sp.Symbol, str]:
    """The backend's names of every symbol the program of ``spec`` reads (inputs, parameters, temporaries)."""
    names: dict[sp.Symbol, str] = {}
    for array, symbols in zip(("q", "qd", "qdd"), (dyn.q, dyn.qd, dyn.qdd)):
        for i, s in enumerate(symbols):
            names[s] = namer.element(array, i, 0, False)
    for sym, (arr, k) in wrench_names().items():
        names[sym] = namer.element(arr, k, 0, False)
    names[S.DT] = namer.element("dt", 0, 0, False)  # a floating base's integrate(q, qd, dt)
    for p in dyn.robot.parameters:
        if p.kind != "constant":
            names[p.symbol] = namer.param(p.name)
    for sym in spec.program.locals:
        names[sym] = namer.local(sym.name)
    return names


def _solve_names(dyn: Dynamics, spec: FunctionSpec, namer: Namer) -> dict[sp.Symbol, str]:
    """The backend's names of what ``spec.solve`` reads besides what the first program reads
    (:func:`names`): entries of the arrays the first program filled (and of the inputs), and its
    own temporaries."""
    names = {sym: namer.element(array, i, j, matrix) for sym, (array, i, j, matrix) in solve_entries(spec).items()}
    for sym in spec.solve.locals:
        names[sym] = namer.local(sym.name)
    return names


def reads_of(dyn: Dynamics, exprs) -> frozenset[str]:
    """The inputs ``exprs`` read: array names (``q``, ``qd``, ``qdd``, ``f_tip``) and ``p`` for a parameter."""
    free = set().union(*(free_of(e) for e in exprs)) if exprs else set()
    out = set()
    for array, symbols in zip(("q", "qd", "qdd"), (dyn.q, dyn.qd, dyn.qdd)):
        if free & set(symbols):
            out.add(array)
    if free & set(wrench_names()):
        out.add("f_tip")
    if S.DT in free:
        out.add("dt")
    if free & {p.symbol for p in dyn.robot.parameters if p.kind != "constant"}:
        out.add("p")
    return frozenset(out)


def _read(e: sp.Expr, names: Mapping[sp.Symbol, str]) -> frozenset[str]:
    return frozenset(names[x] for x in free_of(e) if x in names)


def _stores(outputs, arrays, symmetric, printer, names) -> list[Store]:
    out = []
    for name, entries in outputs:
        arr = arrays[name]
        for k, e in enumerate(entries):
            i, j = divmod(k, arr.cols)
            if name in symmetric and j < i:
                out.append(Store(name, i, j, k, "", arr.is_matrix, mirror=True, mirror_index=j * arr.cols + i))
            else:
                out.append(
                    Store(name, i, j, k, printer.doprint(e), arr.is_matrix, reads=_read(e, names), constant=e.is_number)
                )
    return out


def body(
    dyn: Dynamics,
    spec: FunctionSpec,
    printer: Callable[[Mapping[sp.Symbol, str]], object],
    namer: Namer,
    extra: Mapping[sp.Symbol, str] | None = None,
) -> Body:
    """The printed lines of ``spec``; ``printer(names)`` makes the backend's expression printer;
    ``extra``: names of symbols the backend put into the program itself (the C header's
    precomputed sines and cosines)."""
    program = spec.program
    names_ = {**names(dyn, spec, namer), **(extra or {})}
    pr = printer(names_)
    reads = reads_of(dyn, [e for _, e in program.assignments] + [e for _, es in program.outputs for e in es])
    arrays = {a.name: a for a in (*spec.outputs, *spec.locals)}
    outputs = dict(program.outputs)
    check = None
    if spec.check:
        (det,) = outputs.pop(spec.check)
        check = Line(spec.check, pr.doprint(det), _read(det, names_))
    assignments = tuple(Line(namer.local(s.name), pr.doprint(e), _read(e, names_)) for s, e in program.assignments)
    stores = tuple(_stores(list(outputs.items()), arrays, spec.symmetric, pr, names_))
    if spec.solve is None:
        return Body(assignments, stores, check=check, reads=reads)
    solve_names = {**names_, **_solve_names(dyn, spec, namer)}  # it may read the first program's locals
    sp_ = printer(solve_names)
    solve = tuple(Line(namer.local(s.name), sp_.doprint(e), _read(e, solve_names)) for s, e in spec.solve.assignments)
    solved = dict(spec.solve.outputs)
    solve_check = None
    if spec.solve_check:
        (det,) = solved.pop(spec.solve_check)
        solve_check = Line(namer.local(spec.solve_check), sp_.doprint(det), _read(det, solve_names))
    solve_stores = tuple(_stores(list(solved.items()), arrays, (), sp_, solve_names))
    free = spec.solve.free_symbols
    entries = solve_entries(spec)
    reads |= {entries[x][0] for x in free if x in entries and entries[x][0] in {a.name for a in spec.inputs}}
    reads |= reads_of(dyn, [e for _, e in spec.solve.assignments])
    return Body(assignments, stores, solve, solve_stores, check, reads, solve_check)
