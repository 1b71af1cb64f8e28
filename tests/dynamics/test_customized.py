"""The customized recursion (symdyn/dynamics/customized.py) and the base parameters (symdyn/dynamics/inertials.py).

The recursion about the link origins must give Craig's torques (6.45-6.53 about the centres of
mass) with the links as described, and the same torques again with the base parameters, whose
zeros are what makes the generated code short. The number of non-zero base parameters is held to
the numerical rank of the regressor: the closed-form rules find every reduction there is.
"""

import numpy as np
import pytest
import sympy as sp
from support.arms import COAXIAL, PRISMATIC_FIRST, ROBOTS, SCARA, TILTED, _load, _robots
from support.chains import spatial_chain
from support.shared import rel_err

import symdyn
from symdyn import symbols as S
from symdyn.dynamics import inertials as IN
from symdyn.dynamics.customized import customized_newton_euler, moment, u_matrix
from symdyn.dynamics.newton_euler import cross, newton_euler
from symdyn.dynamics.temporaries import Temporaries
from symdyn.evaluate import evaluate_matrix
from symdyn.kinematics.frames import chain_of
from symdyn.verify import check as CHK


def _tau(robot, chain, make, count=6, seed=3):
    """τ (no friction, no armature) of a recursion at random states, with the check's parameter values."""
    n = robot.dof
    q, qd, qdd = S.joint_symbols(n)
    pool = Temporaries()
    tau = sp.Matrix(make(chain, list(qd), list(qdd), pool))
    values = CHK.check_values(robot, seed=seed)
    x = CHK.random_inputs(n, count, seed=seed)
    bind = dict(values)
    for syms, key in ((q, "q"), (qd, "qd"), (qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = x[key][:, i]
    return evaluate_matrix(tau, bind, temporaries=pool.definitions)[..., 0]


@pytest.mark.parametrize("name,doc", _robots(), ids=[n for n, _ in _robots()])
def test_customized_recursion_and_base_parameters_give_craigs_torques(name, doc):
    robot = _load(name, doc)
    chain = chain_of(robot, robot.constants())
    craig = _tau(robot, chain, lambda c, qd, qdd, pool: newton_euler(c, qd, qdd, pool))
    described = _tau(robot, chain, lambda c, qd, qdd, pool: customized_newton_euler(c, IN.physical(c), qd, qdd, pool))
    grouped = _tau(robot, chain, lambda c, qd, qdd, pool: customized_newton_euler(c, IN.base(c), qd, qdd, pool))
    assert rel_err(described, craig) < 1e-12
    assert rel_err(grouped, craig) < 1e-12


def _rank(robot) -> int:
    """Numerical rank of the regressor's 10n inertial columns at random states."""
    from symdyn.identification import pivoted_rank
    from symdyn.verify.model import numeric_chain

    nchain = numeric_chain(robot, CHK.check_values(robot))
    rng = np.random.default_rng(0)
    n = robot.dof
    rows = [CHK.numeric_regressor(nchain, *rng.uniform(-2, 2, (3, n)))[:, : 10 * n] for _ in range(12 * n)]
    return pivoted_rank(np.vstack(rows))


REVOLUTE_DENSE = [
    ("dense", "structure"),
    ("coaxial", COAXIAL),
    pytest.param("spatial6", spatial_chain(6, seed=21), marks=pytest.mark.slow),
    pytest.param("spatial5_std", spatial_chain(5, seed=8, convention="standard_dh"), marks=pytest.mark.slow),
]
WITH_PRISMATIC = [
    ("scara", SCARA),
    ("scara_tilted", TILTED),
    ("gantry", PRISMATIC_FIRST),
    ("spatial5_p", spatial_chain(5, seed=11, prismatic=(2,))),
]


@pytest.mark.parametrize("name,doc", REVOLUTE_DENSE, ids=[getattr(p, "values", p)[0] for p in REVOLUTE_DENSE])
def test_base_parameters_of_revolute_arms_are_exactly_the_regressor_rank(name, doc):
    """Dense centres of mass and full tensors: the closed-form rules leave exactly as many
    non-zero parameters as the regressor has independent columns (nothing more to remove)."""
    robot = _load(name, doc)
    chain = chain_of(robot, robot.constants())
    assert IN.nonzero_count(IN.base(chain)) == _rank(robot) < IN.nonzero_count(IN.physical(chain))


@pytest.mark.parametrize("name,doc", WITH_PRISMATIC, ids=[n for n, _ in WITH_PRISMATIC])
def test_base_parameters_with_prismatic_joints_are_never_below_the_rank(name, doc):
    """With prismatic joints the rules are not complete (Khalil's special prismatic groupings are
    not applied), but they never remove more than the rank allows and always remove something."""
    robot = _load(name, doc)
    chain = chain_of(robot, robot.constants())
    count = IN.nonzero_count(IN.base(chain))
    assert _rank(robot) <= count < IN.nonzero_count(IN.physical(chain))


def test_grouping_rules_on_a_symbolic_arm():
    """The rules hold with symbols: planar 2R with point masses keeps ZZ1, MX1 (gravity in the
    plane) and link 2's own terms, and link 2's mass moves to link 1 at l1."""
    robot = symdyn.load_robot(ROBOTS / "planar_2r.yaml")
    chain = chain_of(robot, {})
    b = IN.base(chain)
    m1, m2, l1, l2 = (robot.symbol(x) for x in ("m1", "m2", "l1", "l2"))
    assert sp.simplify(b[0].origin_inertia[2, 2] - (m1 + m2) * l1**2) == 0
    assert sp.simplify(b[0].first_moment[0] - (m1 + m2) * l1) == 0
    assert b[0].m == 0 and b[1].m == 0 and b[0].first_moment[2] == 0
    assert sp.simplify(b[1].origin_inertia[2, 2] - m2 * l2**2) == 0 and sp.simplify(b[1].first_moment[0] - m2 * l2) == 0
    assert IN.nonzero_count(b) == 4


def test_u_matrix_and_moment_identities():
    w = sp.Matrix(sp.symbols("w1:4", real=True))
    wd = sp.Matrix(sp.symbols("wd1:4", real=True))
    P = sp.Matrix(sp.symbols("p1:4", real=True))
    a, b, c, d, e, f = sp.symbols("a b c d e f", real=True)
    J = sp.Matrix([[a, b, c], [b, d, e], [c, e, f]])
    pool = Temporaries()
    U, p = u_matrix(w, wd, pool)
    full = lambda m: m.applyfunc(lambda e: sp.expand(pool.full(e)))  # noqa: E731
    assert full(U * P - cross(wd, P) - cross(w, cross(w, P))) == sp.zeros(3, 1)  # (6.47)
    assert full(moment(J, wd, U, p) - J * wd - cross(w, J * w)) == sp.zeros(3, 1)  # (6.50)
    assert all(sp.expand(pool.full(p[k, l]) - w[k] * w[l]) == 0 for k in range(3) for l in range(3))


def test_the_base_parameter_recursion_is_cheaper_and_small_arms_keep_the_cheaper_variant():
    """Dense 6R arm: the customized recursion with base parameters against Craig's recursion with
    the links as described; a 2R arm with symbolic masses keeps Craig's where that is cheaper."""
    from support.arms import PUMA, _doubled

    from symdyn.optimize import build_program

    robot = symdyn.load_robot(_doubled(PUMA))
    chain = chain_of(robot, robot.constants())
    q, qd, qdd = S.joint_symbols(6)
    cost = {}
    for label, make in (
        ("craig", lambda pool: newton_euler(chain, list(qd), list(qdd), pool)),
        ("base", lambda pool: customized_newton_euler(chain, IN.base(chain), list(qd), list(qdd), pool)),
    ):
        pool = Temporaries()
        tau = make(pool)
        cost[label] = build_program([("tau", tau)], 6, tuple(pool.definitions)).ops().mul
    assert cost["base"] < 0.75 * cost["craig"], cost
    from symdyn.codegen.spec import _function_specs, function_specs

    dyn = symdyn.derive(symdyn.load_robot(ROBOTS / "planar_2r.yaml"))
    assert len(dyn.working.variants) == 1
    for name in ("inverse_dynamics", "mass_matrix", "gravity_terms"):
        chosen = function_specs(dyn, [name])[0].ops()
        own, other = _function_specs(dyn, [name])[0].ops(), _function_specs(dyn.working.variants[0], [name])[0].ops()
        assert chosen.mul + chosen.add == min(own.mul + own.add, other.mul + other.add)
