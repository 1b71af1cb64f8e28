"""Lagrange (6.69–6.77) against Newton–Euler: symbolically up to 3 dof, numerically above."""

import numpy as np
import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, dynamics, ev, parameter_values, random_states, rel_err, robot, tolerance

from symdyn.simplify import is_zero
from symdyn.symbols import TIP_FORCE, TIP_MOMENT

SMALL = [n for n in ALL_ROBOTS if robot(n).dof <= 3]
LARGE = [n for n in ALL_ROBOTS if robot(n).dof > 3]


@pytest.mark.parametrize("name", SMALL)
def test_newton_euler_equals_lagrange_symbolically(name):
    ne, la = dynamics(name), dynamics(name, "lagrange")
    for attr in ("tau", "M", "V", "G", "F", "B", "C", "coriolis_matrix"):
        a, b = getattr(ne, attr), getattr(la, attr)
        assert a.shape == b.shape
        assert all(is_zero(x - y) for x, y in zip(a, b)), attr
    assert is_zero(ne.kinetic_energy - la.kinetic_energy)
    # potential energies agree up to a constant: their gradients agree
    assert all(is_zero(sp.diff(ne.potential_energy - la.potential_energy, qi)) for qi in ne.q)


@pytest.mark.parametrize("name", LARGE)
def test_newton_euler_equals_numeric_lagrange_twin(name):
    from support.shared import twin

    from symdyn.verify import numeric_lagrange as NL

    ne = dynamics(name)
    values = parameter_values(robot(name))
    chain = twin(name, values)
    q, qd, qdd = random_states(ne.dof, 20, seed=12)
    tau = ev(ne, ne.tau, values, q, qd, qdd)[..., 0]
    want = np.array([NL.inverse_dynamics(chain, a, b, c) for a, b, c in zip(q, qd, qdd)])
    assert rel_err(tau, want) < tolerance(name, 1e-10)
    M = ev(ne, ne.M, values, q)
    assert rel_err(M, np.array([NL.mass_matrix(chain, a).real for a in q])) < tolerance(name)


@pytest.mark.parametrize("name", ["spatial_4dof"])
def test_newton_euler_equals_lagrange_numerically(name):
    ne, la = dynamics(name), dynamics(name, "lagrange")
    values = parameter_values(robot(name))
    q, qd, qdd = random_states(ne.dof, 20, seed=11)
    for attr in ("tau", "M", "G", "V"):
        a = ev(ne, getattr(ne, attr), values, q, qd, qdd)
        b = ev(la, getattr(la, attr), values, q, qd, qdd)
        assert rel_err(a, b) < 1e-10, attr


def test_planar_2r_by_lagrange_is_6_58():  # Exercise 6.20
    la = dynamics("planar_2r", "lagrange")
    r = robot("planar_2r")
    m2, l1, l2, g = (r.symbol(x) for x in ("m2", "l1", "l2", "g"))
    (q1, q2), (qd1, _), (qdd1, qdd2) = la.q, la.qd, la.qdd
    tau2 = (
        m2 * l1 * l2 * sp.cos(q2) * qdd1
        + m2 * l1 * l2 * sp.sin(q2) * qd1**2
        + m2 * l2 * g * sp.cos(q1 + q2)
        + m2 * l2**2 * (qdd1 + qdd2)
    )
    assert sp.simplify(la.tau[1] - tau2) == 0


def test_rp_arm_energies_are_6_81_and_6_84():
    la = dynamics("rp_arm", "lagrange")
    r = robot("rp_arm")
    m1, m2, l1, g, Izz1, Izz2 = (r.symbol(x) for x in ("m1", "m2", "l1", "g", "Izz1", "Izz2"))
    (t1, d2), (t1d, d2d), _ = la.q, la.qd, la.qdd
    k = sp.Rational(1, 2) * (m1 * l1**2 + Izz1 + Izz2 + m2 * d2**2) * t1d**2 + sp.Rational(1, 2) * m2 * d2d**2
    u = g * (m1 * l1 + m2 * d2) * sp.sin(t1)  # (6.84) without the constant reference terms
    assert sp.simplify(la.kinetic_energy - k) == 0
    assert sp.simplify(la.potential_energy - u) == 0
    # (6.85)-(6.86): ∂k/∂Θ̇ = [(...)θ̇1, m2 ḋ2] (the book's m2 d2 is a misprint), ∂k/∂Θ = [0, m2 d2 θ̇1²]
    dk = [sp.diff(la.kinetic_energy, v) for v in la.qd]
    assert sp.simplify(dk[1] - m2 * d2d) == 0
    assert sp.simplify(sp.diff(la.kinetic_energy, d2) - m2 * d2 * t1d**2) == 0


def test_lagrange_kinetic_energy_is_quadratic_form_of_M():
    la = dynamics("spatial_3dof_std", "lagrange")
    qd = sp.Matrix(la.qd)
    assert is_zero(la.kinetic_energy - (qd.T * la.M * qd)[0] / 2)


def test_unknown_method_is_an_error():
    import symdyn

    with pytest.raises(symdyn.SymdynError, match="unknown method 'hamilton'"):
        symdyn.derive(robot("one_link"), method="hamilton")


def _exact(dyn, name, state):
    """the raw term name evaluated exactly at a rational-circle state: cos q = (1 − t²)/(1 + t²),
    sin q = 2t/(1 + t²), rational rates and accelerations (exact arithmetic throughout)."""
    t, rates, accels = state
    trig = {}
    for qi, ti in zip(dyn.q, t):
        trig[sp.cos(qi)] = (1 - ti**2) / (1 + ti**2)
        trig[sp.sin(qi)] = 2 * ti / (1 + ti**2)
    env = dict(zip(dyn.qd, rates)) | dict(zip(dyn.qdd, accels))
    env.update({qi: ti for qi, ti, link in zip(dyn.q, t, dyn.robot.links) if not link.revolute})  # prismatic: q = t
    env.update({s: 0 for s in (*TIP_FORCE, *TIP_MOMENT)})
    env.update({s: sp.Rational(repr(v)) for s, v in parameter_values(dyn.robot).items()})  # runtime parameters, exactly
    for sym, e in dyn.temporaries:
        env[sym] = e.xreplace(trig).xreplace(env)
    return sp.Matrix(getattr(dyn.working.raw, name)).applyfunc(lambda e: e.xreplace(trig).xreplace(env))


@pytest.mark.parametrize("name", ["stanford_arm", "puma560"])
def test_lagrange_on_real_arms_equals_newton_euler_exactly(name):
    """Symbolic Lagrange above 3 dof (Christoffel symbols of M through named temporaries): τ, M,
    G, B and C equal Newton-Euler's exactly at rational-circle states."""
    import random

    ne, la = dynamics(name), dynamics(name, "lagrange")
    assert la.temporaries  # nested, not expanded
    rnd = random.Random(3)
    for _ in range(2):
        n = ne.dof
        state = (
            [sp.Rational(rnd.randint(-9, 9), rnd.randint(1, 9)) for _ in range(n)],
            [sp.Rational(rnd.randint(-9, 9), rnd.randint(1, 5)) for _ in range(n)],
            [sp.Rational(rnd.randint(-9, 9), rnd.randint(1, 5)) for _ in range(n)],
        )
        for attr in ("rigid_tau", "M", "G", "B", "C"):
            a, b = _exact(ne, attr, state), _exact(la, attr, state)
            assert all(x.is_Rational for x in a), attr  # exact: no floating point anywhere
            assert a == b, attr
