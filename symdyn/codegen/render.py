"""Render function specs through the Jinja2 templates of ``templates/``.

Python prepares data only (printed expressions, array sizes, names); the
templates own every file's layout. ``jinja2.StrictUndefined`` makes a missing
value an error instead of an empty string.
"""

from __future__ import annotations

import re

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import jinja2
import sympy as sp

from .._version import __version__
from .. import symbols as S
from ..cost import OpCount
from ..result import Dynamics
from .optimize import Program
from .printers import CPrinter, NumpyPrinter, literal
from .spec import FunctionSpec, wrench_names

__all__ = ["render_c", "render_python", "function_context", "template_dir", "format_count", "SINGULAR_TOL"]

#: |det J| / (|J|_F / sqrt n)^n below this is a singular configuration (free of the scale of J)
SINGULAR_TOL = 1e-6


def template_dir() -> Path:
    """templates/ of a source checkout, or the copy installed with the package."""
    package = Path(__file__).resolve().parent.parent
    for candidate in (package.parent / "templates", package / "_templates"):
        if (candidate / "c" / "dynamics.h.j2").is_file():
            return candidate
    raise FileNotFoundError(f"symdyn templates not found next to {package}")


@lru_cache(maxsize=None)
def _environment(path: str) -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(path),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )


def _template(name: str) -> jinja2.Template:
    return _environment(str(template_dir())).get_template(name)


def format_count(c: OpCount) -> str:
    calls = ", ".join(f"{k} {v}" for k, v in sorted(c.calls.items()))
    return f"{c.mul} mul, {c.add} add, {c.div} div" + (f", calls: {calls}" if calls else "")


@dataclass(frozen=True)
class _Statement:
    name: str
    expr: str
    dead: tuple[str, ...] = ()  # numpy: locals whose last use this is (deleted right after)


def _with_deletions(statements: list[_Statement], reads: list[set[str]], keep: set[str]) -> list[_Statement]:
    """numpy: free every local array right after its last use (``del``), so that a batched call
    holds only the live arrays instead of all of them (less memory, fewer page faults).
    ``reads``: the names each statement reads; ``keep``: names read after the statements."""
    last: dict[str, int] = {}
    for k, names in enumerate(reads):
        for nm in names:
            last[nm] = k
    defined = {st.name for st in statements}
    dies: dict[int, list[str]] = {}
    for nm, k in last.items():
        if nm in defined and nm not in keep:
            dies.setdefault(k, []).append(nm)
    return [_Statement(st.name, st.expr, tuple(sorted(dies.get(k, ())))) for k, st in enumerate(statements)]


@dataclass(frozen=True)
class _Store:
    array: str
    index: int
    expr: str
    py_index: str


def _param_list(dyn: Dynamics):
    out = []
    for p in dyn.robot.parameters:
        if p.kind in ("runtime", "symbolic"):
            out.append({"name": p.name, "kind": p.kind, "default": None if p.value is None else literal(p.value)})
    return out


def _comment_safe(text: str) -> str:
    """A file name as it may stand in a C comment and a Python docstring: letters, digits and
    ``._+-`` (a name holding a comment's end, triple quotes, a backslash or a newline cannot end
    the comment)."""
    safe = re.sub(r"[^A-Za-z0-9._+\-]", "_", text)[:120]
    return safe or "_"


def _structure_line(dyn: Dynamics) -> str:
    """Structure recovery and joint frames, for the header comment."""
    st = dyn.structure
    exact = (f"{len(st.snaps)} numbers taken as exact (largest change {st.largest:.2g}; tolerance {st.tolerance:g})"
             if st.snaps else f"no number changed (tolerance {st.tolerance:g})")
    return f"{exact}; joint frames: {dyn.joint_frames}"


def _common(dyn: Dynamics, specs) -> dict:
    r = dyn.robot
    return {
        "name": r.name,
        "NAME": r.name.upper(),
        "dof": r.dof,
        "joints": r.joint_letters,
        "version": __version__,
        "source": _comment_safe(Path(r.source).name) if r.source else "<string>",
        "sha256": r.sha256,
        "convention": r.convention,
        "method": dyn.method,
        "structure": _structure_line(dyn),
        "params": _param_list(dyn),
        "has_params": bool(_param_list(dyn)),
        "param_kinds": ", ".join(sorted({p["kind"] for p in _param_list(dyn)})),
        "has_task": r.task is not None,
        "composed": any(s.post for s in specs),
        "singular_tol": literal(SINGULAR_TOL),
    }


def _names(dyn: Dynamics, program: Program, target: str) -> dict[sp.Symbol, str]:
    n = dyn.dof
    names: dict[sp.Symbol, str] = {}
    q, qd, qdd = S.joint_symbols(n)
    for i in range(n):
        if target == "c":
            names[q[i]], names[qd[i]], names[qdd[i]] = f"q[{i}]", f"qd[{i}]", f"qdd[{i}]"
        else:
            names[q[i]], names[qd[i]], names[qdd[i]] = f"q{i + 1}", f"qd{i + 1}", f"qdd{i + 1}"
    for sym, (arr, k) in wrench_names().items():
        names[sym] = f"f_tip[{k}]" if target == "c" else f"f_tip{k}"
    for p in dyn.robot.parameters:
        if p.kind != "constant":
            names[p.symbol] = f"p->{p.name}" if target == "c" else f"p_{p.name}"
    for sym in program.locals:
        names[sym] = sym.name
    return names


def _solve_names(n: int, solve: Program, target: str) -> dict[sp.Symbol, str]:
    """Names inside the forward-dynamics solve: M entries, h, tau and the solve's locals."""
    names: dict[sp.Symbol, str] = {}
    for i in range(n):
        for j in range(i, n):
            names[sp.Symbol(f"_M{i}_{j}", real=True)] = f"M[{i * n + j}]" if target == "c" else f"M[..., {i}, {j}]"
        names[sp.Symbol(f"_h{i}", real=True)] = f"h[{i}]" if target == "c" else f"h[..., {i}]"
        names[sp.Symbol(f"_tau{i}", real=True)] = f"tau[{i}]" if target == "c" else f"tau[..., {i}]"
    for sym in solve.locals:
        names[sym] = sym.name
    return names


def function_context(dyn: Dynamics, spec: FunctionSpec) -> dict:
    """The template values of one function: its code printed for C and for numpy (plain
    strings, shared by both templates and sent between processes by parallel builds)."""
    program = spec.program
    cnames = _names(dyn, program, "c")
    pnames = _names(dyn, program, "py")
    cp = CPrinter(cnames, dyn.robot.name)
    npp = NumpyPrinter(pnames)
    free = set()
    for e in [e for _, e in program.assignments] + [e for _, es in program.outputs for e in es]:
        free |= e.free_symbols
    solve_c = solve_py = []
    solve_stores, solve_py_stores = [], []
    used_names = {cnames.get(s, "") for s in free}
    if spec.solve is not None:
        sc = _solve_names(dyn.dof, spec.solve, "c")
        sp_ = _solve_names(dyn.dof, spec.solve, "py")
        csolve, pysolve = CPrinter(sc, dyn.robot.name), NumpyPrinter(sp_)
        solve_c = [_Statement(sym.name, csolve.doprint(e)) for sym, e in spec.solve.assignments]
        solve_py = [_Statement(sym.name, pysolve.doprint(e)) for sym, e in spec.solve.assignments]
        solved = {a.name: a for a in (*spec.outputs, *spec.locals)}
        for name, entries in spec.solve.outputs:
            arr = solved[name]
            for k, e in enumerate(entries):
                i, j = divmod(k, arr.cols)
                py_index = f"[..., {i}, {j}]" if arr.is_matrix else f"[..., {k}]"
                solve_stores.append(_Store(name, k, csolve.doprint(e), py_index))
                solve_py_stores.append(_Store(name, k, pysolve.doprint(e), py_index))
        for _, e in spec.solve.assignments:
            used_names |= {sc.get(x, "") for x in e.free_symbols}
    used_inputs = {a.name for a in spec.inputs if any(nm.startswith(a.name + "[") for nm in used_names)}
    params = _param_list(dyn)
    uses_params = any(cnames.get(s, "").startswith("p->") for s in free)
    assignments = [_Statement(s.name, cp.doprint(e)) for s, e in program.assignments]
    py_assignments = [_Statement(s.name, npp.doprint(e)) for s, e in program.assignments]
    stores, py_stores = [], []
    outputs = dict(program.outputs)
    check = None
    if spec.check:
        (det,) = outputs.pop(spec.check)
        assignments.append(_Statement(spec.check, cp.doprint(det)))
        py_assignments.append(_Statement(spec.check, npp.doprint(det)))
        check = spec.check
    arrays = {a.name: a for a in (*spec.outputs, *spec.locals)}
    for name, entries in outputs.items():
        arr = arrays[name]
        for k, e in enumerate(entries):
            i, j = divmod(k, arr.cols)
            py_index = f"[..., {i}, {j}]" if arr.is_matrix else f"[..., {k}]"
            if name in spec.symmetric and j < i:
                mirror = j * arr.cols + i
                stores.append(_Store(name, k, f"{name}[{mirror}]", py_index))
                py_stores.append(_Store(name, k, f"{name}[..., {j}, {i}]", py_index))
            else:
                stores.append(_Store(name, k, cp.doprint(e), py_index))
                py_stores.append(_Store(name, k, npp.doprint(e), py_index))
    unpack = []
    local_set = set(program.locals)
    for sym in sorted(free, key=lambda s: pnames.get(s, s.name)):
        nm = pnames.get(sym)
        if nm is None or sym in local_set:
            continue
        if nm.startswith("p_"):
            unpack.append(_Statement(nm, f"p[{nm[2:]!r}]"))
        elif nm.startswith("f_tip"):
            unpack.append(_Statement(nm, f"f_tip[..., {int(nm[5:])}]"))
        else:
            base = nm.rstrip("0123456789")
            unpack.append(_Statement(nm, f"{base}[..., {int(nm[len(base):]) - 1}]"))
    # numpy liveness: unpacked inputs and locals die after their last use in the assignments
    py_names = lambda e: {pnames[x] for x in e.free_symbols if x in pnames}  # noqa: E731
    later: set[str] = set()
    for _, es in outputs.items():
        for e in es:
            later |= py_names(e)
    if check:
        later.add(check)
    if spec.solve is not None or spec.post:
        later |= {a.name for a in (*spec.outputs, *spec.locals)}
    statements = unpack + py_assignments
    reads = [set()] * len(unpack) + [py_names(e) for _, e in program.assignments]
    if check:
        reads.append(py_names(det))
    statements = _with_deletions(statements, reads, later)
    unpack, py_assignments = statements[: len(unpack)], statements[len(unpack):]
    unused = [a.name for a in spec.inputs if a.name not in used_inputs]
    if params and not uses_params:
        unused.append("p")
    unused += [a.name for a in spec.outputs if a.size == 0]
    return {
        "name": spec.name,
        "summary": spec.summary,
        "equation": spec.equation,
        "count": format_count(spec.ops()),
        "status": spec.status,
        "inputs": spec.inputs,
        "outputs": spec.outputs,
        "locals": [a for a in spec.locals if a.name != spec.check],
        "assignments": assignments,
        "stores": stores,
        "check": check,
        "post": spec.post,
        "post_base": spec.post[0] if spec.post else None,
        "unused": unused,
        "with_params": bool(params),
        "uses_params": uses_params,
        "py_assignments": py_assignments,
        "py_stores": py_stores,
        "py_unpack": unpack,
        "py_arrays": [a for a in (*spec.outputs, *spec.locals) if a.name != spec.check  # (the arrays a called function returns are its own)
                      and not any(a.name in {o.name for o in c.outputs} for c in spec.calls)
                      and not (spec.calls and a.name in ("dqdd_dq", "dqdd_dqd"))],
        "solve": solve_c,
        "solve_stores": solve_stores,
        "py_solve": solve_py,
        "py_solve_stores": solve_py_stores,
        "positive": list(spec.positive),
        "derivatives": spec.calls[0].name if spec.calls else None,
        "scalar": spec.scalar,
        "status_doc": spec.status_doc,
    }


def render_c(dyn: Dynamics, specs: list[FunctionSpec], contexts: list[dict] | None = None) -> str:
    ctx = _common(dyn, specs)
    ctx["functions"] = contexts if contexts is not None else [function_context(dyn, s) for s in specs]
    return _template("c/dynamics.h.j2").render(**ctx)


def render_python(dyn: Dynamics, specs: list[FunctionSpec], contexts: list[dict] | None = None) -> str:
    ctx = _common(dyn, specs)
    ctx["linearize"] = any(s.name == "forward_dynamics_derivatives" for s in specs)
    ctx["functions"] = contexts if contexts is not None else [function_context(dyn, s) for s in specs]
    return _template("python/dynamics.py.j2").render(**ctx)
