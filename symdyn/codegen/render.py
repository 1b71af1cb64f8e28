"""What every backend renders with: the Jinja2 environment of ``templates/`` and the values
shared by all targets (the robot's header values, a function's documentation and arrays).

Python prepares data only (printed expressions, array sizes, names); the templates own every
file's layout. ``jinja2.StrictUndefined`` makes a missing value an error instead of an empty
string. Each backend (:mod:`symdyn.codegen.backends`) adds its printed body
(:func:`symdyn.codegen.body.body`) to :func:`shared_context`.
"""

from __future__ import annotations

import re
from functools import lru_cache
from pathlib import Path

import jinja2

from .._version import __version__
from ..cost import OpCount
from ..result import Dynamics
from .printers import literal
from .spec import FunctionSpec

__all__ = [
    "shared_context",
    "unused_arguments",
    "template_dir",
    "template",
    "common_context",
    "param_list",
    "format_count",
    "SINGULAR_TOL",
]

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


def template(name: str) -> jinja2.Template:
    """The Jinja2 template ``name`` of ``templates/`` (StrictUndefined, trimmed blocks)."""
    return _environment(str(template_dir())).get_template(name)


def format_count(c: OpCount) -> str:
    calls = ", ".join(f"{k} {v}" for k, v in sorted(c.calls.items()))
    return f"{c.mul} mul, {c.add} add, {c.div} div" + (f", calls: {calls}" if calls else "")


def param_list(dyn: Dynamics) -> list[dict]:
    """The robot's parameters that generated code takes at run time: name, kind ("runtime" or
    "symbolic") and default literal (None without one), in description order."""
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
    exact = (
        f"{len(st.snaps)} numbers taken as exact (largest change {st.largest:.2g}; tolerance {st.tolerance:g})"
        if st.snaps
        else f"no number changed (tolerance {st.tolerance:g})"
    )
    return f"{exact}; joint frames: {dyn.joint_frames}"


def common_context(dyn: Dynamics, specs) -> dict:
    """The template values every target's file shares: the robot's names, source, structure,
    parameters and frames (the functions' own values come from :func:`shared_context`)."""
    r = dyn.robot
    return {
        "name": r.name,
        "NAME": r.name.upper(),
        "dof": dyn.dof,
        "floating": dyn.floating,
        "joints": r.joint_letters,
        "version": __version__,
        "source": _comment_safe(Path(r.source).name) if r.source else "<string>",
        "sha256": r.sha256,
        "convention": r.convention,
        "method": dyn.method,
        "structure": _structure_line(dyn),
        "params": param_list(dyn),
        "has_params": bool(param_list(dyn)),
        "param_kinds": ", ".join(sorted({p["kind"] for p in param_list(dyn)})),
        "has_task": r.task is not None,
        "singular_tol": literal(SINGULAR_TOL),
        **_model_constants(dyn),
    }


def c_string(text: str) -> str:
    """A C/C++ string literal of a joint or frame name (the loader admits no quote, backslash or
    control character; ``?`` is escaped so that no trigraph forms)."""
    return '"' + text.replace("?", "\\?") + '"'


def _model_constants(dyn: Dynamics) -> dict:
    """NQ, NV, JOINTS and FRAMES of every target: the sizes of q and of q̇ (equal on a fixed base:
    every joint is one coordinate, a continuous joint one angle; 7 + n and 6 + n on a floating
    base), the joints' names in coordinate order (the joints only: a floating base's seven
    coordinates come first) and the operational frames with their function identifiers."""
    from ..kinematics.operational import frame_identifiers

    frames = dyn.frames
    return {
        "nq": dyn.nq,
        "nv": dyn.nv,
        "joint_names": list(dyn.robot.joint_names),
        "frames": [
            {"name": f, "ident": i, "link": dyn.robot.link_name(t.link)}
            for f, i, t in zip(frames, frame_identifiers(frames), dyn.chain.operational)
        ],
        "c_joint_names": ", ".join(c_string(j) for j in dyn.robot.joint_names),
        "c_frame_names": ", ".join(c_string(f) for f in frames),
    }


def _filled(spec: FunctionSpec) -> list:
    """The arrays a function's programs fill: its outputs and locals, except the derivative blocks
    of q̈ that ``forward_dynamics_derivatives`` forms by products (``products``)."""
    return [
        a
        for a in (*spec.outputs, *spec.locals)
        if a.name != spec.check and not (spec.products and a.name in ("dqdd_dq", "dqdd_dqd"))
    ]


def shared_context(dyn: Dynamics, spec: FunctionSpec) -> dict:
    """The template values of one function that no target prints: its documentation, arrays,
    status and composition (every backend's context starts from these)."""
    return {
        "name": spec.name,
        "summary": spec.summary,
        "equation": spec.equation,
        "count": format_count(spec.ops()),
        "status": spec.status,
        "status_doc": spec.status_doc,
        "inputs": spec.inputs,
        "outputs": spec.outputs,
        "locals": [a for a in spec.locals if a.name != spec.check],
        "filled": _filled(spec),
        "check": spec.check,
        "positive": list(spec.positive),
        "solve_check": spec.solve_check,
        "products": spec.products,
        "scalar": spec.scalar,
        "with_params": bool(param_list(dyn)),
    }


def unused_arguments(dyn: Dynamics, spec: FunctionSpec, reads) -> list[str]:
    """Arguments a function does not read (C: cast to void): inputs, the parameters, empty outputs."""
    unused = [a.name for a in spec.inputs if a.name not in reads]
    if param_list(dyn) and "p" not in reads:
        unused.append("p")
    return unused + [a.name for a in spec.outputs if a.size == 0]
