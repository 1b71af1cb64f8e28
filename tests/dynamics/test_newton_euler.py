"""Symbolic Newton–Euler (6.45–6.53): textbook closed forms and agreement with the numeric recursion."""

import numpy as np
import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, dynamics, ev, parameter_values, random_states, rel_err, robot, tolerance, twin

from symdyn.dynamics.newton_euler import newton_euler, outward
from symdyn.dynamics.temporaries import Temporaries
from symdyn.kinematics.frames import chain_of
from symdyn.simplify import is_zero
from symdyn.verify import numeric_ne as NE


def equal(a, b) -> bool:
    return sp.simplify(sp.expand(a - b)) == 0


def test_planar_2r_tau_is_6_58():
    d = dynamics("planar_2r")
    r = robot("planar_2r")
    m1, m2, l1, l2, g = (r.symbol(x) for x in ("m1", "m2", "l1", "l2", "g"))
    (q1, q2), (qd1, qd2), (qdd1, qdd2) = d.q, d.qd, d.qdd
    s2, c2, c1, c12 = sp.sin(q2), sp.cos(q2), sp.cos(q1), sp.cos(q1 + q2)
    tau1 = (
        m2 * l2**2 * (qdd1 + qdd2)
        + m2 * l1 * l2 * c2 * (2 * qdd1 + qdd2)
        + (m1 + m2) * l1**2 * qdd1
        - m2 * l1 * l2 * s2 * qd2**2
        - 2 * m2 * l1 * l2 * s2 * qd1 * qd2
        + m2 * l2 * g * c12
        + (m1 + m2) * l1 * g * c1
    )
    tau2 = m2 * l1 * l2 * c2 * qdd1 + m2 * l1 * l2 * s2 * qd1**2 + m2 * l2 * g * c12 + m2 * l2**2 * (qdd1 + qdd2)
    assert equal(d.tau[0], tau1) and equal(d.tau[1], tau2)
    # the canonical form is the book's: exactly the terms of (6.58), expanded
    assert d.tau[1] == sp.expand(tau2)
    assert d.tau[0] == sp.expand(tau1)


def test_planar_2r_M_V_G_are_6_60_to_6_62():
    d = dynamics("planar_2r")
    r = robot("planar_2r")
    m1, m2, l1, l2, g = (r.symbol(x) for x in ("m1", "m2", "l1", "l2", "g"))
    (q1, q2), (qd1, qd2), _ = d.q, d.qd, d.qdd
    s2, c2 = sp.sin(q2), sp.cos(q2)
    M = sp.Matrix(
        [
            [l2**2 * m2 + 2 * l1 * l2 * m2 * c2 + l1**2 * (m1 + m2), l2**2 * m2 + l1 * l2 * m2 * c2],
            [l2**2 * m2 + l1 * l2 * m2 * c2, l2**2 * m2],
        ]
    )
    V = sp.Matrix([-m2 * l1 * l2 * s2 * qd2**2 - 2 * m2 * l1 * l2 * s2 * qd1 * qd2, m2 * l1 * l2 * s2 * qd1**2])
    G = sp.Matrix([m2 * l2 * g * sp.cos(q1 + q2) + (m1 + m2) * l1 * g * sp.cos(q1), m2 * l2 * g * sp.cos(q1 + q2)])
    assert (d.M - M).applyfunc(sp.simplify) == sp.zeros(2, 2)
    assert (d.V - V).applyfunc(sp.simplify) == sp.zeros(2, 1)
    assert (d.G - G).applyfunc(sp.simplify) == sp.zeros(2, 1)
    assert d.F == sp.zeros(2, 1)


def test_rp_arm_is_example_6_5():
    d = dynamics("rp_arm")
    r = robot("rp_arm")
    m1, m2, l1, g, Izz1, Izz2 = (r.symbol(x) for x in ("m1", "m2", "l1", "g", "Izz1", "Izz2"))
    (t1, d2), (t1d, d2d), (t1dd, d2dd) = d.q, d.qd, d.qdd
    M = sp.Matrix([[m1 * l1**2 + Izz1 + Izz2 + m2 * d2**2, 0], [0, m2]])
    V = sp.Matrix([2 * m2 * d2 * t1d * d2d, -m2 * d2 * t1d**2])
    G = sp.Matrix([(m1 * l1 + m2 * d2) * g * sp.cos(t1), m2 * g * sp.sin(t1)])
    assert (d.M - M).applyfunc(sp.simplify) == sp.zeros(2, 2)
    assert (d.V - V).applyfunc(sp.simplify) == sp.zeros(2, 1)
    assert (d.G - G).applyfunc(sp.simplify) == sp.zeros(2, 1)
    tau = M * sp.Matrix([t1dd, d2dd]) + V + G  # (6.88)
    assert (d.tau - tau).applyfunc(sp.simplify) == sp.zeros(2, 1)


def test_one_link_exercise_6_12_accelerations():
    r = robot("one_link")
    chain = chain_of(r)
    t, b, c = sp.symbols("t b c", real=True)
    theta_dot, theta_ddot = b + 2 * c * t, 2 * c  # θ(t) = b t + c t²
    pool = Temporaries()
    (link,) = outward(chain, [theta_dot], [theta_ddot], pool, gravity=False)
    wd = link.wd.applyfunc(pool.full)
    vcd = link.vcd.applyfunc(pool.full).applyfunc(sp.expand)
    assert wd == sp.Matrix([0, 0, 2 * c])
    assert (vcd - sp.Matrix([-2 * (b + 2 * c * t) ** 2, 4 * c, 0])).applyfunc(sp.expand) == sp.zeros(3, 1)
    # and the torque about the joint: (Izz + m |Pc|²) θ̈ = (2 + 4) 2c
    tau = newton_euler(chain, [theta_dot], [theta_ddot], pool, gravity=False)
    assert sp.expand(pool.full(tau[0])) == 12 * c


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_symbolic_tau_equals_numeric_newton_euler(name):
    d = dynamics(name)
    values = parameter_values(robot(name))
    chain = twin(name, values)
    q, qd, qdd = random_states(d.dof, 20, seed=3)
    tau = ev(d, d.tau, values, q, qd, qdd)[..., 0]
    ref = np.array([NE.inverse_dynamics(chain, *s) for s in zip(q, qd, qdd)])
    assert rel_err(tau, ref) < tolerance(name)
    # the terms, each against the numeric recursion
    checks = [
        (d.M, lambda s: NE.mass_matrix(chain, s[0])),
        (d.G, lambda s: NE.gravity_terms(chain, s[0])[:, None]),
        (d.V, lambda s: NE.velocity_terms(chain, s[0], s[1])[:, None]),
        (d.F, lambda s: NE.friction_terms(chain, s[1])[:, None]),
    ]
    for m, f in checks:
        got = ev(d, m, values, q, qd, qdd)
        want = np.array([f(s) for s in zip(q, qd, qdd)])
        assert rel_err(got, want) < tolerance(name)


@pytest.mark.parametrize("name", ["planar_2r", "spatial_4dof", "spatial_3dof_std"])
def test_tau_wrench_matches_numeric_tip_wrench(name):
    d = dynamics(name)
    values = parameter_values(robot(name))
    chain = twin(name, values)
    f = sp.symbols("f1:4", real=True)
    n = sp.symbols("n1:4", real=True)
    tw = d.tau_wrench(f, n)
    q, qd, qdd = random_states(d.dof, 10, seed=5)
    w = np.random.default_rng(6).normal(size=(10, 6))
    vals = {**values, **{s: w[:, k] for k, s in enumerate((*f, *n))}}
    got = ev(d, tw, vals, q, qd, qdd)[..., 0]
    ref = np.array([NE.inverse_dynamics(chain, *s, f_tip=wk) for s, wk in zip(zip(q, qd, qdd), w)])
    assert rel_err(got, ref) < 1e-12


def test_temporaries_are_a_straight_line_program():
    from symdyn.symbols import TIP_FORCE, TIP_MOMENT

    d = dynamics("spatial_4dof")
    seen = set(d.q + d.qd + d.qdd + TIP_FORCE + TIP_MOMENT) | {p.symbol for p in robot("spatial_4dof").parameters}
    for sym, definition in d.temporaries:
        assert definition.free_symbols <= seen  # refers only to inputs and earlier temporaries
        seen.add(sym)
    assert len({s for s, _ in d.temporaries}) == len(d.temporaries)


def test_no_expansion_in_temporaries_for_six_links():
    from support.chains import spatial_chain

    import symdyn

    d = symdyn.derive(symdyn.load_robot(spatial_chain(6, seed=2)))
    # every intermediate stays small: the recursion was not expanded into sums of products
    assert max(sp.count_ops(e) for _, e in d.temporaries) < 40
    assert is_zero(sp.S.Zero)
