"""Emitted numpy modules: standalone, single and batched states, parameters, against the references."""

import ast

import numpy as np
import pytest
from support.shared import ALL_ROBOTS, generated, numpy_module, robot, symbolic_one_link, tolerance

from symdyn.codegen.modules import load_module
from symdyn.verify import check as CHK


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_numpy_functions_single_and_batched(name):
    gen, _, _ = generated(name)
    mod = numpy_module(name)
    r = robot(name)
    n = r.dof
    values = CHK.check_values(r, seed=3)
    params = {p.name: values[p.symbol] for p in r.parameters if p.kind != "constant"} or None
    count = 8
    inputs = CHK.random_inputs(n, count, seed=3)
    assert mod.DOF == n
    for spec in gen.specs:
        fn = getattr(mod, spec.name)
        args = [inputs[a.name] for a in spec.inputs]
        batch = fn(*args, params=params)
        if spec.status:  # (value, ..., status)
            *batch, status = batch
            batch = tuple(batch) if len(batch) > 1 else batch[0]
            assert status.shape == (count,)
            if spec.name.startswith(
                "cartesian_"
            ):  # a random state may be near a singularity: status 1 where the reference is NaN
                ref = CHK.reference(r, values, spec.name, inputs)
                assert list(status != 0) == list(np.isnan(ref.reshape(count, -1)).any(axis=1)), spec.name
            else:
                assert np.all(status == 0)
        if len(spec.outputs) > 1:  # dynamics_terms: (M, h)
            assert isinstance(batch, tuple) and [b.shape for b in batch] == [(count, *a.shape) for a in spec.outputs], (
                spec.name
            )
            single = fn(*[a[0] for a in args], params=params)
            if spec.status:
                *single, st = single
                assert st == 0 and isinstance(st, int)
            assert [x.shape for x in single] == [a.shape for a in spec.outputs]
            for x, b in zip(single, batch):
                np.testing.assert_array_equal(x, b[0])
            batch = CHK.joined(batch)
            ref = CHK.reference(r, values, spec.name, inputs)
            tol = (
                max(tolerance(name), 1e-10) if spec.name.endswith("_derivatives") else tolerance(name)
            )  # central differences
            assert CHK.relative_error(batch.reshape(ref.shape), ref) < tol, spec.name
            continue
        out_shape = () if spec.scalar else spec.outputs[0].shape
        if not spec.inputs:  # base_parameters(params): no state
            ref = CHK.reference(r, values, spec.name, inputs)[0]
            assert batch.shape == out_shape and CHK.relative_error(batch, ref) < tolerance(name), spec.name
            continue
        assert batch.shape == (count, *out_shape), spec.name
        ref = CHK.reference(r, values, spec.name, inputs)
        tol = 1e-9 if spec.name.startswith("cartesian_") else tolerance(name)
        assert CHK.relative_error(batch.reshape(ref.shape), ref) < tol, spec.name
        single = fn(*[a[0] for a in args], params=params)
        if spec.status:
            single, st = single
            assert st == status[0] and isinstance(st, int)
        assert single.shape == out_shape
        np.testing.assert_array_equal(single, batch[0])


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_module_imports_only_numpy_and_math(name):
    _, _, path = generated(name)
    tree = ast.parse(path.read_text())
    imported = {a.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import) for a in node.names}
    imported |= {node.module.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
    assert imported <= {"numpy", "math"}, name


def test_batches_are_vectorised_not_loops():
    _, _, path = generated("spatial_4dof")
    tree = ast.parse(path.read_text())
    loops = [node for node in ast.walk(tree) if isinstance(node, (ast.For, ast.While, ast.ListComp, ast.GeneratorExp))]
    # only the helper functions may iterate (over parameter names), never the dynamics functions
    for node in loops:
        parent = next(f for f in ast.walk(tree) if isinstance(f, ast.FunctionDef) and node in list(ast.walk(f)))
        assert parent.name.startswith("_"), parent.name


def test_params_defaults_and_errors():
    mod = numpy_module("planar_2r_steel")
    assert mod.PARAMS == {"g": 9.81}
    q, qd, qdd = np.zeros(2), np.zeros(2), np.zeros(2)
    g_default = mod.gravity_terms(q)
    g_zero = mod.gravity_terms(q, params={"g": 0.0})
    assert np.all(g_zero == 0) and np.all(np.abs(g_default) > 0)
    np.testing.assert_allclose(mod.gravity_terms(q, params={"g": 2 * 9.81}), 2 * g_default, rtol=1e-15)
    with pytest.raises(ValueError, match="unknown parameters"):
        mod.gravity_terms(q, params={"gg": 1.0})
    sym = load_module(symbolic_one_link()[2])
    with pytest.raises(ValueError, match="have no default"):
        sym.mass_matrix(np.zeros(1))
    assert sym.mass_matrix(np.zeros(1), params={"m1": 2.0}).shape == (1, 1)
    with pytest.raises(ValueError, match="must have shape"):
        mod.inverse_dynamics(np.zeros(3), qd, qdd)
    with pytest.raises(ValueError, match="different batch shapes"):
        mod.inverse_dynamics(np.zeros((4, 2)), np.zeros((3, 2)), qdd)


def test_singular_states_give_nan_and_status():
    mod = numpy_module("planar_2r")
    params = {"l1": 1.0, "l2": 0.5, "m1": 2.0, "m2": 1.0, "g": 9.81}
    q = np.array([[0.4, 0.0], [0.4, 0.5], [1.0, np.pi]])
    Mx, status = mod.cartesian_mass_matrix(q, params=params)
    assert list(status) == [1, 0, 1]
    assert np.all(np.isnan(Mx[[0, 2]])) and np.all(np.isfinite(Mx[1]))
    composed = numpy_module("spatial_4dof")
    Mx4, st4 = composed.cartesian_mass_matrix(np.zeros(4))
    assert st4 in (0, 1) and Mx4.shape == (4, 4)
