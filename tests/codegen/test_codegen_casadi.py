"""Emitted CasADi modules (``--targets casadi``, NAME_casadi.py): for every function a builder of a
``casadi.Function`` from the same optimised statements. Every function, built on SX and wrapped
for MX, agrees with the independent numeric references at random states (statuses included);
CasADi's automatic differentiation of the closed forms reproduces the emitted derivative
functions; singular configurations give NaN and status 1."""

import os
from functools import lru_cache

import numpy as np
import pytest
from support.shared import _WORK, generated, numpy_module, robot, tolerance

from symdyn.codegen.backends import backend
from symdyn.codegen.modules import load_module
from symdyn.verify import check as CHK
from symdyn.verify.runners import CasadiRunner

pytestmark = pytest.mark.casadi

SLOW = pytest.mark.slow
IN_CI = bool(os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"))
#: every convention and joint type, runtime parameters, closed and composed Cartesian forms
ROBOTS = [
    "planar_2r",
    *(pytest.param(n, marks=SLOW) for n in ("one_link", "rp_arm", "puma560", "stanford_arm", "spatial_urdf")),
]


def _casadi():
    try:
        import casadi
    except ImportError:
        if IN_CI:  # .ci/run installs the casadi extra: a skip there would hide the target
            pytest.fail("casadi is not installed in CI")
        pytest.skip("casadi not installed (pip install '.[casadi]')")
    return casadi


@lru_cache(maxsize=None)
def module(name: str):
    _casadi()
    gen, _, _ = generated(name)
    path = _WORK / name / f"{name}_casadi.py"
    path.write_text(backend("casadi").texts(gen.dynamics, gen.specs, None)[path.name])
    return load_module(path)


def _pvector(name):
    r = robot(name)
    values = CHK.check_values(r)
    return values, ([values[p.symbol] for p in r.parameters if p.kind != "constant"] or None)


@pytest.mark.parametrize("name", ROBOTS)
@pytest.mark.parametrize("kind", ["SX", "MX"])
def test_casadi_functions_match_the_references(name, kind):
    gen, _, _ = generated(name)
    r = robot(name)
    values, pvec = _pvector(name)
    inputs = CHK.random_inputs(r.dof, 6, seed=3)
    runner = CasadiRunner(module(name), {s.name: s for s in gen.specs}, kind)
    tol = tolerance(name, 1e-9)
    for spec in gen.specs:
        ref = CHK.reference(r, values, spec.name, inputs)
        outs, status = runner.call(spec.name, inputs, pvec)
        got = CHK.joined(outs)
        if not spec.inputs:
            got = np.broadcast_to(got, ref.shape)
        err = CHK.relative_error(np.asarray(got).reshape(ref.shape), ref)
        assert err <= tol, (spec.name, err)
        if spec.status:  # NaN rows of the reference are the singular ones
            flat = np.asarray(ref).reshape(len(status), -1)
            assert np.array_equal(status != 0, np.isnan(flat).any(axis=1)), spec.name


def test_casadi_status_matches_the_numpy_module_at_singular_and_indefinite_states():
    casadi = _casadi()
    mod, npm = module("planar_2r"), numpy_module("planar_2r")
    p = mod.param_vector()
    q = np.array([0.3, 0.0])  # q2 = 0: the arm is stretched, J singular
    Mx, status = mod.cartesian_mass_matrix()(q, p)
    assert int(status) == 1 and np.isnan(np.array(Mx)).all()
    assert npm.cartesian_mass_matrix(q)[1] == 1
    bad = mod.param_vector({"m2": -1.0, "m1": -1.0})  # M no longer positive definite
    qdd, status = mod.forward_dynamics()(q, [0.1, 0.2], [1.0, 2.0], bad)
    ref = npm.forward_dynamics(q, [0.1, 0.2], [1.0, 2.0], params={"m2": -1.0, "m1": -1.0})
    assert int(status) == ref[1] == 1 and np.isnan(np.array(qdd)).all()
    qdd, status = mod.forward_dynamics()(q, [0.1, 0.2], [1.0, 2.0], p)
    assert int(status) == 0 and np.allclose(
        np.array(qdd).ravel(), npm.forward_dynamics(q, [0.1, 0.2], [1.0, 2.0])[0], rtol=1e-13
    )
    inf, nan = float("inf"), float("nan")
    for x, v, u in ((q, [0.1, 0.2], [inf, 2.0]), (q, [-inf, 0.2], [1.0, 2.0]), ([nan, 0.0], [0.1, 0.2], [1.0, 2.0])):
        for kind in ("SX", "MX"):  # a diverged state: status 1 (C and numpy: 2), NaN, as the other targets
            qdd, status = mod.forward_dynamics(kind)(x, v, u, p)
            assert int(status) == 1 and np.isnan(np.array(qdd)).all(), (x, v, u, kind)
            *outs, status = mod.forward_dynamics_derivatives(kind)(x, v, u, p)
            assert int(status) == 1 and all(np.isnan(np.array(o)).all() for o in outs), (x, v, u, kind)
        assert npm.forward_dynamics(x, v, u)[1] == 2
    with pytest.raises(ValueError, match="unknown parameters"):
        mod.param_vector({"mass": 1.0})
    with pytest.raises(ValueError, match="kind must be"):
        mod.inverse_dynamics.__wrapped__("DM")
    assert isinstance(mod.inverse_dynamics("MX"), casadi.Function) and mod.inverse_dynamics() is mod.inverse_dynamics()


@pytest.mark.parametrize("name", ["planar_2r", pytest.param("puma560", marks=SLOW)])
def test_automatic_differentiation_of_the_closed_forms_equals_the_emitted_derivatives(name):
    """jacobian(tau, q) and jacobian(tau, qd) by CasADi's AD of inverse_dynamics() equal the
    emitted inverse_dynamics_derivatives; AD of forward_dynamics() equals forward_dynamics_derivatives."""
    casadi = _casadi()
    mod, npm = module(name), numpy_module(name)
    n = robot(name).dof
    _, pvec = _pvector(name)
    pv = {k: v for k, v in zip(mod.PARAM_NAMES, pvec or [])}
    q, qd, x = (casadi.SX.sym(s, n) for s in ("q", "qd", "x"))
    args = [q, qd, x] + ([casadi.SX(pvec)] if pvec else [])
    tau = mod.inverse_dynamics()(*args)
    qdd = mod.forward_dynamics()(*args)[0]
    ad = casadi.Function(
        "ad",
        [q, qd, x],
        [
            casadi.jacobian(tau, q),
            casadi.jacobian(tau, qd),
            casadi.jacobian(qdd, q),
            casadi.jacobian(qdd, qd),
            casadi.jacobian(qdd, x),
        ],
    )
    rng = np.random.default_rng(7)
    for _ in range(5):
        a, b, c = rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-2, 2, n)
        dq, dqd, fq, fqd, fu = (np.array(v) for v in ad(a, b, c))
        ref_q, ref_qd = npm.inverse_dynamics_derivatives(a, b, c, params=pv or None)
        assert CHK.relative_error(dq, ref_q) < 1e-11 and CHK.relative_error(dqd, ref_qd) < 1e-11
        Fq, Fqd, Minv, status = npm.forward_dynamics_derivatives(a, b, c, params=pv or None)
        assert status == 0
        for got, ref in ((fq, Fq), (fqd, Fqd), (fu, Minv)):
            assert CHK.relative_error(got, ref) < 1e-10
