"""Drive-train terms: armature (reflected rotor inertia) and asymmetric Coulomb friction.

tau_i gains armature_i * qdd_i and M_ii gains armature_i (Pinocchio's model.armature); the
Coulomb term is `coulomb` for qd > 0 and -`coulomb_negative` for qd < 0 (6.110-6.112 with
two levels). Checked symbolically on the planar 2R, by both derivations, against the numeric
Newton-Euler, against a Pinocchio twin with model.armature set, through the regressor and
the simulation's energy balance; robots/puma560_drive.yaml against the Robotics Toolbox is in
tests/integration/test_toolbox.py, its generated C and numpy against Pinocchio in tests/integration/test_pinocchio.py.
"""

import copy

import numpy as np
import pytest
import sympy as sp
from support.shared import ROOT, rel_err

import symdyn
from symdyn.codegen.modules import load_module
from symdyn.simplify import is_zero
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values

PLANAR = {
    "symdyn": 1,
    "name": "drive_2r",
    "gravity": [0, "-g", 0],
    "parameters": {
        "l1": None,
        "l2": None,
        "m1": None,
        "m2": None,
        "g": None,
        "Ia1": None,
        "Ia2": None,
        "fc1": None,
        "fn1": None,
        "fv2": None,
    },
    "links": [
        {
            "joint": "revolute",
            "mass": "m1",
            "com": ["l1", 0, 0],
            "armature": "Ia1",
            "friction": {"coulomb": "fc1", "coulomb_negative": "fn1"},
        },
        {
            "joint": "revolute",
            "a": "l1",
            "mass": "m2",
            "com": ["l2", 0, 0],
            "armature": "Ia2",
            "friction": {"viscous": "fv2"},
        },
    ],
}


def _without_drives(doc):
    plain = copy.deepcopy(doc)
    for link in plain["links"]:
        link.pop("armature", None)
        link.pop("friction", None)
    for k in ("Ia1", "Ia2", "fc1", "fn1", "fv2"):
        plain["parameters"].pop(k, None)
    return plain


def test_armature_and_asymmetric_coulomb_in_closed_form():
    r = symdyn.load_robot(PLANAR)
    assert r.links[0].armature == r.symbol("Ia1") and r.links[0].friction.negative == r.symbol("fn1")
    assert r.links[1].friction.coulomb_negative is None and r.links[1].friction.negative == 0
    d, plain = symdyn.derive(r), symdyn.derive(symdyn.load_robot(_without_drives(PLANAR)))
    Ia1, Ia2, fc1, fn1, fv2 = (r.symbol(x) for x in ("Ia1", "Ia2", "fc1", "fn1", "fv2"))
    (qd1, qd2), (qdd1, qdd2) = d.qd, d.qdd
    assert sp.simplify(d.M - plain.M - sp.diag(Ia1, Ia2)) == sp.zeros(2, 2)
    assert sp.simplify(d.tau - plain.tau - sp.Matrix([Ia1 * qdd1, Ia2 * qdd2]) - d.F) == sp.zeros(2, 1)
    for name in ("V", "G", "B", "C", "coriolis_matrix"):  # the armature is inertia on the diagonal only
        assert sp.simplify(getattr(d, name) - getattr(plain, name)) == sp.zeros(*getattr(d, name).shape), name
    F1 = d.F[0]
    assert F1.subs(qd1, sp.Rational(3, 2)) == fc1 and F1.subs(qd1, -2) == -fn1 and F1.subs(qd1, 0) == 0
    assert sp.simplify(d.F[1] - fv2 * qd2) == 0  # no Coulomb term: coulomb defaults to 0
    assert is_zero(d.kinetic_energy - plain.kinetic_energy - (Ia1 * qd1**2 + Ia2 * qd2**2) / 2)


def test_lagrange_agrees_with_newton_euler_on_the_drive_terms():
    r = symdyn.load_robot(PLANAR)
    ne, la = symdyn.derive(r), symdyn.derive(r, method="lagrange")
    for attr in ("tau", "M", "V", "G", "F"):
        assert all(is_zero(x - y) for x, y in zip(getattr(ne, attr), getattr(la, attr))), attr


SPATIAL = {
    "symdyn": 1,
    "name": "drive_3",
    "gravity": [0, 0, "-g"],
    "parameters": {"g": 9.81},
    "links": [
        {
            "joint": "revolute",
            "mass": 2,
            "com": [0.1, 0.02, 0.05],
            "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": 0.025, "ixy": 0.001, "ixz": -0.002, "iyz": 0.0015},
            "armature": 0.7,
            "friction": {"viscous": 0.3, "coulomb": 0.5, "coulomb_negative": 0.2},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "a": 0.05,
            "mass": 1.5,
            "com": [0.2, 0.01, -0.03],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.015, "ixy": -0.001},
            "armature": 0.2,
            "friction": {"viscous": 0.1, "coulomb": 0.3},
        },
        {
            "joint": "prismatic",
            "alpha": "pi/2",
            "mass": 0,
            "armature": 0.1,
            "friction": {"coulomb": 0.1, "coulomb_negative": 0.4},
        },
    ],
}


@pytest.fixture(scope="module")
def spatial():
    r = symdyn.load_robot(SPATIAL)
    return r, CHK.check_values(r, seed=3), CHK.random_inputs(r.dof, 12, seed=3)


def test_numeric_newton_euler_has_the_drive_terms(spatial):
    r, values, x = spatial
    chain = numeric_chain(r, values)
    plain = numeric_chain(symdyn.load_robot(_without_drives(SPATIAL)), values)
    arm = np.array([0.7, 0.2, 0.1])
    for q, qd, qdd in zip(x["q"], x["qd"], x["qdd"]):
        F = NE.friction_terms(chain, qd)
        np.testing.assert_allclose(
            NE.inverse_dynamics(chain, q, qd, qdd), NE.inverse_dynamics(plain, q, qd, qdd) + arm * qdd + F, atol=1e-13
        )
        np.testing.assert_allclose(NE.mass_matrix(chain, q), NE.mass_matrix(plain, q) + np.diag(arm), atol=1e-14)
        assert NE.kinetic_energy(chain, q, qd) == pytest.approx(0.5 * qd @ NE.mass_matrix(chain, q) @ qd, rel=1e-12)
    levels = NE.friction_terms(chain, np.array([1.0, -1.0, -1.0])) - np.array([0.3, -0.1, 0.0])
    np.testing.assert_allclose(levels, [0.5, -0.3, -0.4])
    np.testing.assert_allclose(NE.friction_terms(chain, np.zeros(3)), 0.0)


def test_generated_code_with_drive_terms_matches_pinocchio(spatial, tmp_path):
    pytest.importorskip("pinocchio")
    from symdyn.verify import pinocchio_twin as PT

    r, values, x = spatial
    t = PT.twin(r, values)
    np.testing.assert_allclose(t.model.armature, [0.7, 0.2, 0.1])
    result = CHK.check_robot(r, states=12, seed=3, against="pinocchio", workdir=tmp_path)
    assert result.ok
    for name in (
        "inverse_dynamics",
        "forward_dynamics",
        "mass_matrix",
        "dynamics_terms",
        "friction_terms",
        "kinetic_energy",
    ):
        assert result.errors[name]["python"] < 1e-12 and result.errors[name]["c"] < 1e-12, name
    # Pinocchio's own algorithms with model.armature: rnea includes it, aba inverts it
    for q, qd, qdd in zip(x["q"], x["qd"], x["qdd"]):
        tau = PT.reference(
            r,
            values,
            "inverse_dynamics",
            {k: v[:1] for k, v in {"q": q[None], "qd": qd[None], "qdd": qdd[None]}.items()},
            twin_=t,
        )[0]
        chain = numeric_chain(r, values)
        assert rel_err(tau, NE.inverse_dynamics(chain, q, qd, qdd)) < 1e-13


def test_regressor_has_the_drive_columns(spatial):
    r, values, x = spatial
    d = symdyn.derive(r, cartesian=False)
    R = d.identification
    n = r.dof
    assert [str(s) for s in R.parameters[12 * n :]] == ["Ia1", "fcn1", "Ia2", "Ia3", "fcn3"]
    assert d.regressor.shape == (n, 12 * n + 5)
    chain = numeric_chain(r, values)
    from symdyn.dynamics.regressor import drive_columns

    drives = drive_columns(r)
    pi = CHK.chain_parameters(chain, drives)
    np.testing.assert_allclose(pi[12 * n :], [0.7, 0.2, 0.2, 0.1, 0.4])
    for q, qd, qdd in zip(x["q"], x["qd"], x["qdd"]):
        Y = CHK.numeric_regressor(chain, q, qd, qdd, drives)
        assert rel_err(Y @ pi, NE.inverse_dynamics(chain, q, qd, qdd)) < 1e-12
    assert any("Ia1" in str(e) for e in d.base_parameters) and any(str(e) == "fcn1" for e in d.base_parameters)


def test_energy_is_conserved_with_armature_and_no_friction(spatial):
    r, _, _ = spatial
    doc = copy.deepcopy(SPATIAL)
    for link in doc["links"]:
        link.pop("friction")
    robot = symdyn.load_robot(doc)
    result = symdyn.simulate(robot, [0.3, -0.5, 0.1], [1.0, -0.5, 0.2], np.zeros(3), 1.0, 1e-3, method="rk4")
    e = result.energy
    assert np.max(np.abs(e - e[0])) < 1e-8 * max(1.0, abs(e[0]))
    chain = numeric_chain(robot, parameter_values(robot))
    k0 = NE.kinetic_energy(chain, [0.3, -0.5, 0.1], [1.0, -0.5, 0.2])
    assert k0 > NE.kinetic_energy(
        numeric_chain(symdyn.load_robot(_without_drives(doc)), parameter_values(robot)),
        [0.3, -0.5, 0.1],
        [1.0, -0.5, 0.2],
    )


def test_massless_link_is_accepted_and_a_singular_mass_matrix_warns():
    doc = copy.deepcopy(SPATIAL)
    doc["links"][2].pop("armature")  # a massless prismatic end link without a rotor: M singular
    r = symdyn.load_robot(doc)
    assert r.links[2].mass == 0
    assert any("mass matrix is singular at a random configuration" in w.message for w in r.warnings)
    with pytest.raises(symdyn.SymdynError, match="singular"):
        symdyn.load_robot(doc, strict=True)
    assert not symdyn.load_robot(SPATIAL).warnings  # the armature makes it regular


def test_puma560_drive_is_puma560_plus_its_drives():
    # the committed modules (tests/codegen/test_generated.py holds them to a fresh derivation)
    a, b = (load_module(ROOT / "generated" / n / f"{n}_dynamics.py") for n in ("puma560_drive", "puma560"))
    r = symdyn.load_robot(ROOT / "robots" / "puma560_drive.yaml")
    arm = np.array([float(l.armature.xreplace(r.constants())) for l in r.links])
    np.testing.assert_allclose(arm, [0.78403, 2.32481, 0.57687, 0.19079, 0.17071, 0.19406], rtol=1e-4)
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-3, 3, (3, 30, 6))
    np.testing.assert_allclose(
        a.mass_matrix(q) - b.mass_matrix(q), np.broadcast_to(np.diag(arm), (30, 6, 6)), atol=1e-12
    )
    np.testing.assert_allclose(
        a.inverse_dynamics(q, qd, qdd) - b.inverse_dynamics(q, qd, qdd), arm * qdd + a.friction_terms(qd), atol=1e-11
    )
    # joint 2: Coulomb 107.815 * 0.126 = 13.58 N m for qd > 0, 107.815 * 0.071 = 7.65 N m for qd < 0
    F = a.friction_terms(np.array([[0, 1e-9, 0, 0, 0, 0], [0, -1e-9, 0, 0, 0, 0]]))
    assert F[0, 1] == pytest.approx(107.815 * 0.126, rel=1e-6) and F[1, 1] == pytest.approx(-107.815 * 0.071, rel=1e-6)
