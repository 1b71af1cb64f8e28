"""Identification: τ = Y π, the base parameters τ = Y_b π_b, and an identification round trip."""

from __future__ import annotations

import random

import numpy as np
import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, dynamics, robot, tolerance

from symdyn.dynamics.regressor import drive_columns
from symdyn.evaluate import evaluate_matrix
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain


def _Y(d, R, values, x):
    bind = dict(values)
    for syms, key in ((d.q, "q"), (d.qd, "qd"), (d.qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = x[key][:, i]
    bind.update({s: np.zeros(len(x["q"])) for s in sp.symbols("_f1:4 _n1:4", real=True)})
    return evaluate_matrix(R.raw, bind, temporaries=R.temporaries)


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_regressor_times_parameters_is_tau_and_base_form_too(name):
    r, d = robot(name), dynamics(name)
    R = d.identification
    n = r.dof
    values = CHK.check_values(r, seed=2)
    chain = numeric_chain(r, values)
    x = CHK.random_inputs(n, 40, seed=2)  # 40 n rows: enough for the rank of the stacked regressor
    Y = _Y(d, R, values, x)
    drives = drive_columns(r)
    assert Y.shape == (40, n, 12 * n + len(drives))
    tau = np.array([NE.inverse_dynamics(chain, *s) for s in zip(x["q"], x["qd"], x["qdd"])])
    pi = CHK.chain_parameters(chain, drives)
    assert CHK.relative_error(Y @ pi, tau) < tolerance(name)
    # any parameters, not only the description's (τ is linear in π): a perturbed chain
    rng = np.random.default_rng(3)
    pi2 = pi * rng.uniform(0.7, 1.3, pi.size) + rng.uniform(0.0, 0.01, pi.size)
    chain2 = CHK.chain_with_parameters(chain, pi2, drives)
    tau2 = np.array([NE.inverse_dynamics(chain2, *s) for s in zip(x["q"], x["qd"], x["qdd"])])
    assert CHK.relative_error(Y @ pi2, tau2) < tolerance(name, 1e-11)
    # base form: Y_b π_b = τ with π_b = β π
    beta = np.array(sp.Matrix(R.beta).xreplace(values).evalf(), dtype=float)
    Yb = Y[:, :, list(R.base)]
    assert CHK.relative_error(Yb @ (beta @ pi2), tau2) < 1e-9
    # the stacked regressor has rank p, and so has its base part
    W = Y.reshape(-1, Y.shape[-1])
    norms = np.linalg.norm(W, axis=0)
    acting = norms > 1e-9 * norms.max()  # columns of parameters that act at all (others are rounding noise)
    Wn = W[:, acting] / norms[acting]
    assert np.linalg.matrix_rank(Wn, tol=1e-7) == R.p
    assert np.linalg.matrix_rank(Yb.reshape(-1, R.p) / norms[list(R.base)], tol=1e-7) == R.p


def _count(name):
    R = dynamics(name).identification
    return R.p - 2 * robot(name).dof, R  # inertial base parameters (each joint adds fv, fc)


def test_base_parameter_counts_reasoned_by_hand():
    # one_link: a single link turning about its vertical axis Z0 with gravity along it: the
    # weight and the centrifugal forces have no moment about Z0, only Izz1 acts (1 inertial).
    assert _count("one_link")[0] == 1
    # planar_2r (Section 6.7): axes parallel, gravity in the plane. Each link acts through
    # its moment about its axis Izz and its first moments mx, my (gravity): 3 per link; m2 only
    # moves the point at l1 on link 1, so it groups into mx1 (+ l1 m2) and Izz1 (+ l1**2 m2);
    # m1 never acts (origin 1 fixed). 3 + 3 = 6.
    k, R = _count("planar_2r")
    assert k == 6
    pb = [sp.sympify(str(e)) for e in R.base_parameters]
    l1, m2, mx1, Izz1 = sp.symbols("l1 m2 mx1 Izz1")
    assert sp.expand(pb[0] - (mx1 + l1 * m2)) == 0 and sp.expand(pb[2] - (Izz1 + l1**2 * m2)) == 0
    # planar_3r: the same reasoning for each of three links: 3 + 3 + 3 = 9
    assert _count("planar_3r")[0] == 9


def test_base_parameter_count_of_a_six_revolute_arm():
    """The grouping rules of the base inertial parameters (Khalil and Dombre, Modeling,
    Identification and Control of Robots, 2002, ch. 12): for each revolute joint j the
    parameters YYj, MZj and Mj are grouped into others, leaving 7 per link; link 1, turning
    about a fixed axis along gravity, keeps only its ZZ1: 7 (n - 1) + 1 = 36 for six joints.
    The PUMA 560 has 36 base inertial parameters in that literature; with 2 friction
    parameters per joint, p = 48."""
    k, R = _count("puma560")
    assert k == 36 and R.p == 48 and R.exact


def test_base_parameters_hold_symbolically_for_the_planar_arm():
    d = dynamics("planar_2r")
    R = d.identification
    pi = sp.Matrix(R.parameters)
    lhs = sp.Matrix(R.Yb) * sp.Matrix(R.base_parameters)
    rhs = sp.Matrix(R.Y) * pi
    assert all(sp.simplify(e) == 0 for e in (lhs - rhs))


def test_identification_round_trip_recovers_base_parameters():
    """Simulated torques of a perturbed PUMA 560 with noise: least squares on Y_b recovers
    π_b = β π_true to within the noise."""
    name = "puma560"
    r, d = robot(name), dynamics(name)
    R = d.identification
    values = CHK.check_values(r)
    chain = numeric_chain(r, values)
    rng = np.random.default_rng(11)
    pi_true = CHK.chain_parameters(chain) * rng.uniform(0.8, 1.2, 72)
    pi_true[60:] = rng.uniform(0.05, 0.5, 12)  # friction of every joint
    true_chain = CHK.chain_with_parameters(chain, pi_true)
    x = CHK.random_inputs(r.dof, 150, seed=12)
    tau = np.array([NE.inverse_dynamics(true_chain, *s) for s in zip(x["q"], x["qd"], x["qdd"])])
    noisy = tau + rng.normal(0, 1e-4, tau.shape)
    Yb = _Y(d, R, values, x)[:, :, list(R.base)].reshape(-1, R.p)
    pb_hat = np.linalg.lstsq(Yb, noisy.ravel(), rcond=None)[0]
    beta = np.array(sp.Matrix(R.beta).evalf(), dtype=float)
    pb_true = beta @ pi_true
    assert np.max(np.abs(pb_hat - pb_true)) < 5e-3 * max(1.0, np.abs(pb_true).max())
    assert np.sqrt(np.mean((Yb @ pb_hat - noisy.ravel()) ** 2)) < 2e-4  # residual at the noise level


def test_regressor_command_prints_the_base_parameters():
    from click.testing import CliRunner

    from symdyn.cli import cli

    out = CliRunner().invoke(cli, ["regressor", "robots/planar_2r.yaml"])
    assert out.exit_code == 0, out.output
    lines = out.output.splitlines()
    assert lines[0].startswith("planar_2r: 10 base parameters of 24") and "exact" in lines[0]
    assert lines[1].split("=")[1].split("[")[0].strip() == "l1*m2 + mx1"
    tex = CliRunner().invoke(cli, ["regressor", "robots/planar_2r.yaml", "--latex"])
    assert (
        tex.exit_code == 0 and tex.output.startswith("\\begin{align*}") and "I_{zz,1} + l_{1}^{2} m_{2}" in tex.output
    )


def test_dynamics_attributes_of_the_contract():
    d = dynamics("planar_2r")
    n = d.dof
    assert d.regressor.shape == (n, 12 * n) and d.base_regressor.shape == (n, d.identification.p)
    assert d.base_parameters.shape == (d.identification.p, 1)
    pi = sp.Matrix(d.identification.parameters)
    assert [str(s) for s in pi[:10]] == ["m1", "mx1", "my1", "mz1", "Ixx1", "Ixy1", "Ixz1", "Iyy1", "Iyz1", "Izz1"]
    assert [str(s) for s in pi[20:]] == ["fv1", "fc1", "fv2", "fc2"]
    assert all(sp.simplify(e) == 0 for e in (d.base_regressor * d.base_parameters - d.regressor * pi))


def test_a_constant_joint_angle_keeps_the_base_parameters_exact():
    """planar_2r with theta2 = 0.7 (q2 + 7/10 in every sine): the exact solve samples that angle as
    one (it used to refuse the robot: 'base parameters depend on l1 in a way too large to state')."""
    import copy

    import yaml
    from support.shared import ROOT

    import symdyn

    doc = yaml.safe_load((ROOT / "robots" / "planar_2r.yaml").read_text())
    doc = copy.deepcopy(doc)
    doc["links"][1]["theta"] = 0.7
    r = symdyn.load_robot(doc)
    R = symdyn.derive(r, cartesian=False).identification
    assert R.exact and R.p == 10
    # pi_b = beta pi reproduces the torque through the base columns (numeric twin, random values of l1, m1, ...)
    values = CHK.check_values(r, seed=3)
    chain = numeric_chain(r, values)
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-2, 2, (3, 2))
    Y = CHK.numeric_regressor(chain, q, qd, qdd)
    beta = np.array(sp.Matrix(R.beta).xreplace(values).evalf(), dtype=float)
    pb = beta @ CHK.chain_parameters(chain)
    np.testing.assert_allclose(Y[:, list(R.base)] @ pb, NE.inverse_dynamics(chain, q, qd, qdd), rtol=1e-12, atol=1e-12)


def test_the_integer_solve_finds_beta_and_checks_every_row():
    """_solve_integer: W_b β = W_d from rows of fractions, exact; a row the chosen ones do not
    satisfy gives None."""
    from fractions import Fraction as Fr

    from symdyn.identification import _solve_integer

    rng = random.Random(3)
    beta = sp.Matrix(3, 2, [sp.Rational(rng.randint(-9, 9), rng.randint(1, 9)) for _ in range(6)])
    Wb = sp.Matrix(5, 3, [sp.Rational(rng.randint(-99, 99), rng.randint(1, 99)) for _ in range(15)])
    Wd = Wb * beta
    # base and dependent columns interleaved in W
    base, dep = [0, 2, 4], [1, 3]
    rows = []
    for r in range(5):
        row = [None] * 5
        for k, c in enumerate(base):
            row[c] = Fr(int(Wb[r, k].p), int(Wb[r, k].q))
        for k, c in enumerate(dep):
            row[c] = Fr(int(Wd[r, k].p), int(Wd[r, k].q))
        rows.append(row)
    assert _solve_integer(rows, base, dep, [0, 1, 2]) == beta
    rows[4][1] += Fr(1, 7)  # a row off the solution
    assert _solve_integer(rows, base, dep, [0, 1, 2]) is None
