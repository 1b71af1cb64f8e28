"""Bundles: several emitted functions evaluated at one state by one program.

A model-based controller needs M, h, G and a few Jacobians at every tick; called one by one, each
function computes the joint sines, the base rotation and the link velocities again. A bundle
``NAME=fn1,fn2,...`` (``symdyn derive --bundle``) is emitted as one more function, ``NAME``, whose
program is the members' programs merged (:func:`symdyn.optimize.merge_programs`): every
assignment two members share is computed once. It generalises ``dynamics_terms`` (M and h).

The contract, the same in every target:

- inputs: the union of the members' inputs, in the registry's order (q, qd, qdd, tau, f_tip, ...);
- outputs: every member's output arrays, member by member in the order given. A frame
  function's output is named with its frame's identifier (``J_FL_FOOT`` for
  ``frame_jacobian_FL_FOOT``, ``T_tool``, ``a_tool``); any other keeps its name (M, h, G, tau, ...)
  unless two members have an output of that name, in which case each is named after its member
  (``M_mass_matrix``, ``M_dynamics_terms``);
- members are functions without a status (forward dynamics, its derivatives and the functions
  that solve with M or J are not bundled).

The shipped default, emitted unless ``--functions`` leaves it out, is :data:`DEFAULT_BUNDLE`
(``all_terms``): what a whole-body controller reads at every tick, M and h (``dynamics_terms``),
G, and every operational frame's Jacobian and drift (:func:`default_bundle`).
"""

from __future__ import annotations

import re
from dataclasses import replace
from typing import Sequence

from ..description.schema import reserved_reason
from ..optimize import merge_programs
from .functions import DEFAULT_BUNDLE, FUNCTIONS, Bundle, default_bundle, default_members, family
from .spec import FunctionSpec

__all__ = [
    "Bundle",
    "parse_bundle",
    "bundle_problem",
    "bundles_problem",
    "bundle_spec",
    "input_order",
    "output_names",
    "DEFAULT_BUNDLE",
    "default_bundle",
    "default_members",
    "with_default",
]

_NAME = re.compile(r"[a-z][a-z0-9_]{0,47}")
#: the names the targets' modules define beside the functions (numpy and CasADi modules, the C++
#: namespace, MATLAB's NAME_model): a bundle may not take one
TARGET_NAMES = frozenset(
    {
        "frame_placement",
        "frame_jacobian",
        "frame_drift",
        "linearize",
        "param_vector",
        "dof",
        "nq",
        "nv",
        "joints",
        "frames",
        "detail",
        "params",
        "model",
        "math",
        "np",
        "ca",
        "functools",
    }
)


def with_default(
    bundles: Sequence[Bundle], known: Sequence[str], functions: Sequence[str] | None
) -> tuple[Bundle, ...]:
    """``bundles`` and, first, the default one (:func:`default_bundle`) when ``functions`` (the
    functions asked for; None: every one) does not leave it out and no bundle of ``bundles``
    takes its name."""
    if any(b.name == DEFAULT_BUNDLE for b in bundles) or (functions is not None and DEFAULT_BUNDLE not in functions):
        return tuple(bundles)
    made = default_bundle(known)
    return tuple(bundles) if made is None else (made, *bundles)


def parse_bundle(text: str) -> Bundle:
    """``NAME=fn1,fn2,...`` (the CLI's ``--bundle``); ValueError with the reason otherwise."""
    name, eq, rest = text.partition("=")
    name = name.strip()
    if not eq:
        raise ValueError(f"{text!r} is not NAME=fn1,fn2,...")
    members = tuple(x.strip() for x in rest.split(","))
    if not all(members):
        raise ValueError(f"{text!r} has an empty function name: separate the functions by single commas")
    return Bundle(name, members)


def bundle_problem(bundle: Bundle, known: Sequence[str], taken: Sequence[str] = ()) -> str | None:
    """Why ``bundle`` cannot be emitted for a robot whose functions are ``known`` (``taken``: names
    of other bundles), or None."""
    if not _NAME.fullmatch(bundle.name):
        return f"bundle name {bundle.name!r} is not a lower-case identifier (a-z, 0-9, _; at most 48 characters)"
    if bundle.name in known or bundle.name in taken:
        return f"bundle name {bundle.name!r} is already a function's name"
    why = reserved_reason(bundle.name) or (
        f"{bundle.name!r} is a name the generated modules define" if bundle.name in TARGET_NAMES else None
    )
    if why is not None:
        return f"bundle name {why}"
    if len(set(bundle.members)) != len(bundle.members):
        dup = next(m for m in bundle.members if bundle.members.count(m) > 1)
        return f"bundle {bundle.name}: {dup} is listed twice"
    for m in bundle.members:
        if m not in known:
            return f"bundle {bundle.name}: no function {m!r} for this robot"
        f = FUNCTIONS[family(m)[0]]
        if f.status:
            return (
                f"bundle {bundle.name}: {m} returns a status (it solves with M or J); bundles take the "
                "straight-line functions"
            )
    return None


def bundles_problem(bundles: Sequence[Bundle], known: Sequence[str]) -> str | None:
    """The first reason (:func:`bundle_problem`) one of ``bundles`` cannot be emitted beside the
    others for a robot whose functions are ``known``, or None."""
    for k, b in enumerate(bundles):
        why = bundle_problem(b, known, [o.name for o in bundles[:k]])
        if why is not None:
            return why
    return None


def input_order() -> list[str]:
    """Every input array name of the registry, in the order of first appearance (q, qd, qdd, tau, ...)."""
    out: list[str] = []
    for f in FUNCTIONS.values():
        out += [a for a in f.inputs if a not in out]
    return out


def output_names(members: Sequence[tuple[str, Sequence[str]]]) -> list[list[str]]:
    """The bundle's name of each member's outputs (``members``: (function name, its output names))."""
    count: dict[str, int] = {}
    for _, outs in members:
        for o in outs:
            count[o] = count.get(o, 0) + 1

    def named(fn: str, o: str) -> str:
        ident = family(fn)[1]
        if ident is not None:  # a frame function's: always with its frame
            return f"{o}_{ident}"
        return o if count[o] == 1 else f"{o}_{fn}"

    return [[named(fn, o) for o in outs] for fn, outs in members]


def bundle_spec(bundle: Bundle, specs: Sequence[FunctionSpec]) -> FunctionSpec:
    """The FunctionSpec of ``bundle`` from its members' specs (in the bundle's order)."""
    by_name = {s.name: s for s in specs}
    members = [by_name[m] for m in bundle.members]
    for s in members:
        assert s.solve is None and s.check is None and not s.status and s.extra is None, s.name
    names = output_names([(s.name, [a.name for a in s.outputs]) for s in members])
    order = input_order()
    inputs = {a.name: a for s in members for a in s.inputs}
    program = merge_programs(
        [(s.program, dict(zip((a.name for a in s.outputs), new))) for s, new in zip(members, names)]
    )
    outputs = tuple(replace(a, name=n) for s, new in zip(members, names) for a, n in zip(s.outputs, new))
    symmetric = tuple(n for s, new in zip(members, names) for a, n in zip(s.outputs, new) if a.name in s.symmetric)
    summary = (
        f"the bundle of {', '.join(bundle.members)}: their outputs at one state, one program sharing their "
        "subexpressions"
    )
    equation = "; ".join(dict.fromkeys(s.equation for s in members if s.equation))
    return FunctionSpec(
        bundle.name,
        summary,
        equation,
        tuple(inputs[n] for n in order if n in inputs),
        outputs,
        program,
        symmetric=symmetric,
        bundle=tuple(zip(bundle.members, (tuple(n) for n in names))),
    )
