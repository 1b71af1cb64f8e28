"""The registry of emitted functions (symdyn/codegen/functions.py) is what every part reads: the
specs of every robot are its entries (inputs, outputs, status, summary, equation), in its order;
every entry has a numeric reference and, where it names one, a closed form on Dynamics; the
Pinocchio twin, the targets and the function table of docs/generated-code.md name no other function."""

import re

import numpy as np
import pytest
import sympy as sp
from support.shared import ROOT, dynamics, generated, robot

from symdyn.codegen.functions import CARTESIAN, FRAME_FUNCTIONS, FUNCTIONS, IDENTIFICATION, closed_form, function, names
from symdyn.codegen.spec import function_names
from symdyn.verify import check as CHK


@pytest.mark.parametrize("name", ["planar_2r", "one_link"])
def test_every_spec_is_its_registry_entry_in_registry_order(name):
    gen, _, _ = generated(name)
    has_task = robot(name).task is not None
    # the registry's functions in its order, then the default bundle all_terms (symdyn.codegen.bundle)
    assert (
        [s.name for s in gen.specs]
        == [*names(has_task, True, ("tool",)), "all_terms"]
        == [*function_names(gen.dynamics), "all_terms"]
    )
    assert {f"{fam}_tool" for fam in FRAME_FUNCTIONS} <= {s.name for s in gen.specs}  # a chain's one frame: its tool
    for s in gen.specs:
        if s.bundle:
            continue
        f = function(s.name)
        assert (tuple(a.name for a in s.inputs), tuple(a.name for a in s.outputs), s.status) == (
            f.inputs,
            f.outputs,
            f.status,
        )
        assert s.equation == f.equation
        assert s.summary.startswith(f.summary.split("$")[0]) and "$" not in s.summary
    assert set(names(False)) == set(names(True)) - set(CARTESIAN) - {"jacobian"}
    assert set(IDENTIFICATION) <= set(names(False)) <= set(FUNCTIONS)


@pytest.mark.parametrize("name", ["planar_2r", "puma560", "panda"])
def test_each_angle_gets_one_sine_and_one_cosine_per_function(name):
    """Issue 31: a function evaluates sin and cos once per distinct argument, its second program
    (the forward-dynamics derivatives' solve, which used to call the inverse-dynamics derivatives
    and their trigonometry again) included: the counted calls are the distinct arguments."""
    gen, _, _ = generated(name)

    def arguments(s, fn) -> set:
        exprs = [
            e
            for p in (s.program, s.solve)
            if p is not None
            for e in (*(e for _, e in p.assignments), *(e for _, es in p.outputs for e in es))
        ]
        return {a.args[0] for e in exprs for a in e.atoms(fn)}

    for s in gen.specs:
        for fn in (sp.sin, sp.cos):
            assert s.ops().calls.get(fn.__name__, 0) == len(arguments(s, fn)), (s.name, fn)
    spec = {s.name: s for s in gen.specs}
    fdd, fd, idd = spec["forward_dynamics_derivatives"], spec["forward_dynamics"], spec["inverse_dynamics_derivatives"]
    for fn in (sp.sin, sp.cos):  # the angles of forward dynamics and of the derivatives, each once
        assert arguments(fdd, fn) == arguments(fd, fn) | arguments(idd, fn)


def test_every_function_has_a_reference_and_its_closed_form_is_the_emitted_value():
    """check.reference answers for every registered function; closed_form(dyn, name), where the
    registry names an attribute, evaluates to the same numbers."""
    from symdyn.evaluate import evaluate_matrix

    r, d = robot("planar_2r"), dynamics("planar_2r")
    values = CHK.check_values(r)
    inputs = CHK.random_inputs(r.dof, 3, seed=2)
    from support.shared import bind

    from symdyn.symbols import TIP_FORCE, TIP_MOMENT

    at = bind(d, values, inputs["q"], inputs["qd"], inputs["qdd"])
    at.update({s: inputs["f_tip"][:, k] for k, s in enumerate(TIP_FORCE + TIP_MOMENT)})
    for name, f in FUNCTIONS.items():
        if f.kind == "floating":  # a floating base's own: tests/dynamics/test_floating.py
            continue
        if name in FRAME_FUNCTIONS:  # emitted once per frame: planar_2r's one frame is its tool
            name = f"{name}_tool"
        ref = CHK.reference(r, values, name, inputs)
        assert ref.shape[0] == 3 and np.isfinite(ref).any(), name
        form = closed_form(d, name)
        assert (form is None) == (f.attribute is None and f.kind != "frame"), name
        if form is not None:
            got = evaluate_matrix(sp.Matrix(form), at)
            assert CHK.relative_error(got.reshape(ref.shape), ref) < 1e-9, name


def test_the_pinocchio_twin_and_the_docs_name_registered_functions_only():
    import inspect

    from symdyn.verify import pinocchio_twin as PT

    source = inspect.getsource(PT.functions)
    keys = set(re.findall(r'^\s+"([a-z_]+)": lambda', source, re.M))
    assert keys and keys <= set(FUNCTIONS)
    assert {fam for fam in FRAME_FUNCTIONS if f'table[f"{fam}_{{ident}}"]' in source} == set(FRAME_FUNCTIONS)
    docs = (ROOT / "docs" / "generated-code.md").read_text()  # the function table's home
    listed = set(re.findall(r"`NAME_([a-z_]+)\(", docs)) | set(re.findall(r"`NAME_(frame_[a-z]+)_FRAME\(", docs))
    helpers = {
        "params",
        "params_default",
        "model",
        "all_terms",
    }  # the MATLAB and C parameter helpers, MATLAB's NAME_model(), the default bundle
    assert set(FUNCTIONS) <= listed, set(FUNCTIONS) - listed
    assert listed - set(FUNCTIONS) <= helpers, listed - set(FUNCTIONS)


def test_the_docs_function_table_gives_each_function_its_registry_arguments():
    """Each row of the table in docs/generated-code.md writes a function as NAME_fn(inputs, outputs)
    in the registry's order (sizes such as f_tip[6] and the optional [p,] aside)."""
    docs = (ROOT / "docs" / "generated-code.md").read_text()
    start = docs.index("\n## Functions\n")
    rows = [line for line in docs[start : docs.index("\n### ", start)].splitlines() if line.startswith("| ")]
    seen = set()
    for row in rows:
        for name, args in re.findall(r"`NAME_([a-z_]+?)(?:_FRAME)?\(([^)]*)\)`", row.split(" | ")[0]):
            args = re.sub(r"\[p,\]\s*", "", args)
            got = tuple(re.sub(r"\[\d+\]", "", a.strip()) for a in args.split(",") if a.strip())
            entry = function(name)
            assert got == (*entry.inputs, *entry.outputs), (name, got)
            seen.add(name)
    assert seen == set(FUNCTIONS)
