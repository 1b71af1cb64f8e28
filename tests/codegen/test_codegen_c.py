"""Emitted C headers: compile under the contract's flags (C99, C++17, float) and agree with
the sympy expressions and the independent numeric Newton–Euler."""

import ctypes
import subprocess

import numpy as np
import pytest
import sympy as sp
from support.shared import (
    ALL_ROBOTS,
    ROOT,
    SHIPPED,
    c_library,
    dynamics,
    generated,
    numpy_module,
    robot,
    symbolic_one_link,
    tolerance,
)

from symdyn.codegen.functions import CARTESIAN, FUNCTIONS, closed_form
from symdyn.verify import check as CHK

pytestmark = pytest.mark.compiler

#: closed forms the symbolic engine gives only for small robots (expanding them above 3 dof is slow)
SMALL_ONLY = {"inverse_dynamics_derivatives", "regressor", "base_regressor"}


def symbolic(d, name: str):
    """The Dynamics matrix an emitted function implements, from the registry's attribute (None
    where there is no closed form)."""
    if name in SMALL_ONLY and d.dof > 3:
        return None
    return closed_form(d, name)


def sym_values(d, values, inputs, count):
    from support.shared import bind

    out = bind(d, values, inputs["q"][:count], inputs["qd"][:count], inputs["qdd"][:count])
    from symdyn.symbols import TIP_FORCE, TIP_MOMENT

    for k, s in enumerate(TIP_FORCE + TIP_MOMENT):
        out[s] = inputs["f_tip"][:count, k]
    return out


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_c_functions_match_sympy_and_numeric_newton_euler(name):
    gen, _, _ = generated(name)
    lib = c_library(name)
    r = robot(name)
    d = dynamics(name)
    values = CHK.check_values(r, seed=4)
    count = 10
    inputs = CHK.random_inputs(r.dof, count, seed=4)
    params = lib.params(r, values)
    from symdyn.evaluate import evaluate_matrix

    for spec in gen.specs:
        outs, status = lib.call(spec.name, inputs, params)
        out = CHK.joined(outs)
        ref = CHK.reference(r, values, spec.name, inputs)
        keep = np.ones(count, bool)
        if spec.name.startswith(
            "cartesian_"
        ):  # a random state may be near a singularity: status 1 where the reference is NaN
            keep = ~np.isnan(ref.reshape(count, -1)).any(axis=1)
            assert list(np.asarray(status) != 0) == list(~keep), spec.name
        else:
            assert np.all(status == 0), spec.name
        tol = (
            1e-9 if spec.name.startswith("cartesian_") else tolerance(name)
        )  # J^-1: conditioning, finite-difference Jdot
        if spec.name.endswith("_derivatives"):  # the reference is a fourth-order central difference (about 1e-12)
            tol = max(tol, 1e-10)
        assert CHK.relative_error(out.reshape(ref.shape)[keep], ref[keep]) < tol, spec.name
        m = symbolic(d, spec.name)
        if m is not None:
            want = evaluate_matrix(sp.Matrix(m), sym_values(d, values, inputs, count))
            assert CHK.relative_error(out.reshape(want.shape)[keep], want[keep]) < tol, spec.name


@pytest.mark.parametrize("name", ["planar_2r", "rp_arm", "spatial_4dof", "one_link", "puma560"])
def test_cxx_and_float_modes_compile_and_run(name):
    """C++ gives the same numbers; a float build (compiled with -Wdouble-promotion -Wfloat-conversion
    -Werror: float throughout) agrees with the double one to float precision."""
    r = robot(name)
    values = CHK.check_values(r, seed=1)
    inputs = CHK.random_inputs(r.dof, 5, seed=1)
    double = c_library(name)
    for lib, tol in ((c_library(name, cxx=True), 1e-15), (c_library(name, use_float=True), 2e-4)):
        assert lib.real is (ctypes.c_float if tol > 1e-6 else ctypes.c_double)
        for fname in ("inverse_dynamics", "mass_matrix", "gravity_terms", "forward_kinematics"):
            (a,), _ = lib.call(fname, inputs, lib.params(r, values))
            (b,), _ = double.call(fname, inputs, double.params(r, values))
            assert CHK.relative_error(a, b) <= tol


@pytest.mark.parametrize("name", SHIPPED)
@pytest.mark.parametrize("cxx", [False, True])
def test_every_shipped_header_is_float_throughout_under_use_float(name, cxx, tmp_path):
    """With NAME_USE_FLOAT no literal or constant is a double: no promotion, no narrowing."""
    cc = CHK.find_compiler(cxx)
    if cc is None:
        pytest.skip("no compiler")
    header = ROOT / "generated" / name / f"{name}_dynamics.h"
    src = tmp_path / ("main.cpp" if cxx else "main.c")
    src.write_text(f'#define {name.upper()}_USE_FLOAT\n#include "{header}"\nint main(void) {{ return 0; }}\n')
    flags = (CHK.CXX_FLAGS if cxx else CHK.C_FLAGS) + CHK.FLOAT_FLAGS
    done = subprocess.run([cc, *flags, "-fsyntax-only", str(src)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]


@pytest.mark.parametrize(
    "flags", [CHK.C_FLAGS, ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-DSPATIAL_4DOF_USE_FLOAT"]]
)
def test_header_compiles_standalone_without_warnings(tmp_path, flags):
    cc = CHK.find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    _, header, _ = generated("spatial_4dof")
    src = tmp_path / "main.c"
    src.write_text(
        f'#include "{header}"\n#include "{header}"\nint main(void) {{ return SPATIAL_4DOF_DOF == 4 ? 0 : 1; }}\n'
    )
    proc = subprocess.run([cc, *flags, str(src), "-o", str(tmp_path / "a.out"), "-lm"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert subprocess.run([str(tmp_path / "a.out")]).returncode == 0


def test_header_is_self_contained():
    _, header, _ = generated("spatial_4dof")
    text = header.read_text()
    includes = [line for line in text.splitlines() if line.startswith("#include")]
    assert includes == ["#include <math.h>", "#include <string.h>"]  # memcpy: the fast sines' quadrant bits
    assert "malloc" not in text and "static inline" in text and 'extern "C"' in text
    for word in ("\nstatic double", "\nstatic float", "\ndouble ", "\nfloat "):
        assert word not in text  # no globals or static state


@pytest.mark.parametrize("name", ["spatial_4dof", "planar_2r_steel"])
def test_runtime_parameter_changes_result_as_predicted(name):
    lib = c_library(name)
    r = robot(name)
    d = dynamics(name)
    runtime = [p for p in r.parameters if p.kind == "runtime"]
    assert runtime
    inputs = CHK.random_inputs(r.dof, 6, seed=8)
    base = CHK.check_values(r, seed=8)
    changed = dict(base)
    changed[runtime[0].symbol] = base[runtime[0].symbol] * 1.7 + 0.3
    from symdyn.evaluate import evaluate_matrix

    outs = []
    for vals in (base, changed):
        (out,), _ = lib.call("inverse_dynamics", inputs, lib.params(r, vals))
        want = evaluate_matrix(sp.Matrix(d.tau), sym_values(d, vals, inputs, 6))[..., 0]
        assert CHK.relative_error(out, want) < 1e-12
        outs.append(out)
    assert np.max(np.abs(outs[0] - outs[1])) > 1e-6
    # the defaults struct holds the file's defaults
    p = lib.lib.symdyn_params_default()
    assert getattr(p, runtime[0].name) == pytest.approx(float(runtime[0].value))


def test_parameter_defaults_symbolic_nan_runtime_given():
    if CHK.find_compiler() is None:
        pytest.skip("no C compiler on this machine")
    gen, header, _ = symbolic_one_link()
    sym = CHK.compile_library(header, gen.specs, gen.robot, header.parent / "c")
    p = sym.lib.symdyn_params_default()
    assert np.isnan(p.m1)  # symbolic: no value
    assert not hasattr(p, "g")  # a constant is folded, not a field
    p = c_library("planar_2r").lib.symdyn_params_default()
    assert (p.l1, p.l2, p.m1, p.m2, p.g) == (0.5, 0.4, 2.0, 1.0, 9.81)  # runtime: the description's defaults


def test_singular_configuration_returns_status_and_nan():
    lib = c_library("planar_2r")
    r = robot("planar_2r")
    values = CHK.check_values(r, seed=0)
    inputs = {
        "q": np.array([[0.3, 0.0], [0.3, 1e-13], [0.3, 0.7]]),
        "qd": np.ones((3, 2)),
        "qdd": np.zeros((3, 2)),
        "f_tip": np.zeros((3, 6)),
    }
    for fname in CARTESIAN:
        (out,), status = lib.call(fname, inputs, lib.params(r, values))
        assert list(status) == [1, 1, 0], fname
        assert np.all(np.isnan(out[:2])) and np.all(np.isfinite(out[2]))


@pytest.mark.parametrize("name", ["ur5_dh"])
def test_composed_cartesian_forms_are_singular_where_j_is_and_agree_with_numpy(name):
    """The composed forms (Householder QR of J, unrolled): status 1 and NaN at the wrist
    singularity (q5 = 0) and 1e-13 from it, status 0 and the numpy module's values elsewhere."""
    lib, mod, r = c_library(name), numpy_module(name), robot(name)
    values = CHK.check_values(r, seed=0)
    q = np.array([[0.3, -0.5, 0.8, 0.2, 0.0, 0.4], [0.3, -0.5, 0.8, 0.2, 1e-13, 0.4], [0.3, -0.5, 0.8, 0.2, 0.9, 0.4]])
    inputs = {"q": q, "qd": np.ones((3, 6)), "qdd": np.zeros((3, 6)), "f_tip": np.zeros((3, 6))}
    params = {str(k): v for k, v in values.items() if str(k) in mod.PARAMS}
    for fname in CARTESIAN:
        (out,), status = lib.call(fname, inputs, lib.params(r, values))
        assert list(status) == [1, 1, 0], fname
        assert np.all(np.isnan(out[:2])) and np.all(np.isfinite(out[2]))
        args = (q,) if "qd" not in FUNCTIONS[fname].inputs else (q, inputs["qd"])
        got, st = getattr(mod, fname)(*args, params=params or None)
        assert list(st) == [1, 1, 0] and np.allclose(got[2].ravel(), out[2].ravel(), rtol=1e-12, atol=1e-12), fname
