"""The customized recursion (symdyn/dynamics/customized.py) and the base parameters (symdyn/dynamics/inertials.py).

The recursion about the link origins must give Craig's torques (6.45-6.53 about the centres of
mass) with the links as described, and the same torques again with the base parameters, whose
zeros are what makes the generated code short. The number of non-zero base parameters is held to
the numerical rank of the regressor: the closed-form rules find every reduction there is.
"""

import copy
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn import symbols as S
from symdyn.dynamics import inertials as IN
from symdyn.dynamics.customized import customized_newton_euler, moment, u_matrix
from symdyn.dynamics.newton_euler import _cross, newton_euler
from symdyn.dynamics.temporaries import Temporaries
from symdyn.kinematics.frames import chain_of
from symdyn.verify import check as CHK
from symdyn.verify.chains import spatial_chain
from symdyn.verify.evaluate import evaluate_matrix

from conftest import rel_err

ROBOTS = Path(__file__).resolve().parent.parent / "robots"

SCARA = {  # parallel vertical axes, a prismatic joint, gravity along them: the fixed-axis rules
    "symdyn": 1, "name": "scara", "gravity": [0, 0, -9.81],
    "links": [
        {"joint": "revolute", "mass": 3, "com": [0.2, 0.01, 0.05], "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": 0.04, "ixy": 0.001, "ixz": 0.002, "iyz": -0.001}},
        {"joint": "revolute", "a": 0.4, "d": 0.1, "mass": 2, "com": [0.15, -0.02, 0.03], "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.025, "ixy": 0.002, "ixz": 0.001, "iyz": 0.003}},
        {"joint": "prismatic", "a": 0.3, "mass": 1, "com": [0.01, 0.02, -0.1], "inertia": {"ixx": 0.005, "iyy": 0.005, "izz": 0.001, "ixy": 0.0001}},
        {"joint": "revolute", "mass": 0.5, "com": [0.01, 0.005, 0.02], "inertia": {"ixx": 0.001, "iyy": 0.0012, "izz": 0.0008, "ixz": 0.0001}},
    ],
}
COAXIAL = {  # two revolute joints on one vertical line, then an elbow; gravity tilted
    "symdyn": 1, "name": "coaxial", "gravity": [0, 0, -9.81],
    "links": [
        {"joint": "revolute", "mass": 1, "com": [0.1, 0.02, 0.1], "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.03, "ixy": 0.001}},
        {"joint": "revolute", "d": 0.2, "mass": 1.5, "com": [0.05, -0.03, 0.02], "inertia": {"ixx": 0.02, "iyy": 0.02, "izz": 0.01, "iyz": 0.002}},
        {"joint": "revolute", "alpha": "pi/2", "a": 0.1, "mass": 2, "com": [0.2, 0.01, -0.02], "inertia": {"ixx": 0.01, "iyy": 0.03, "izz": 0.03, "ixz": 0.003}},
    ],
}
PRISMATIC_FIRST = {  # a gantry: two prismatic joints, then a wrist
    "symdyn": 1, "name": "gantry", "gravity": [0, 0, -9.81],
    "links": [
        {"joint": "prismatic", "mass": 5, "com": [0.1, 0.2, 0.3], "inertia": {"ixx": 0.1, "iyy": 0.2, "izz": 0.3, "ixy": 0.01}},
        {"joint": "prismatic", "alpha": "-pi/2", "mass": 3, "com": [0.05, 0.1, -0.2], "inertia": {"ixx": 0.05, "iyy": 0.06, "izz": 0.07, "iyz": 0.005}},
        {"joint": "revolute", "alpha": "pi/2", "a": 0.1, "mass": 1, "com": [0.02, 0.03, 0.1], "inertia": {"ixx": 0.01, "iyy": 0.012, "izz": 0.008, "ixy": 0.001, "ixz": 0.0005}},
        {"joint": "revolute", "alpha": "-pi/2", "d": 0.05, "mass": 0.5, "com": [0.01, 0.02, 0.03], "inertia": {"ixx": 0.002, "iyy": 0.003, "izz": 0.002, "iyz": 0.0002}},
    ],
}
TILTED = copy.deepcopy(SCARA) | {"name": "scara_tilted", "gravity": [0.5, 0.3, -9.8]}


def _robots():
    out = [("dense", "structure")]
    out += [(name, "robot") for name in ("puma560", "stanford_arm", "ur5", "panda", "rp_arm", "planar_3r", "puma560_drive")]
    out += [("scara", SCARA), ("scara_tilted", TILTED), ("coaxial", COAXIAL), ("gantry", PRISMATIC_FIRST)]
    out += [("spatial5_p", spatial_chain(5, seed=11, prismatic=(2,))), ("spatial4_std", spatial_chain(4, seed=5, convention="standard_dh"))]
    return out


def _load(name, doc):
    if doc == "structure":
        from test_structure import PUMA, _doubled

        return symdyn.load_robot(_doubled(PUMA))
    if doc == "robot":
        return symdyn.load_robot(ROBOTS / f"{name}.yaml")
    return symdyn.load_robot(doc)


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


REVOLUTE_DENSE = [("dense", "structure"), ("coaxial", COAXIAL), ("spatial6", spatial_chain(6, seed=21)),
                  ("spatial5_std", spatial_chain(5, seed=8, convention="standard_dh"))]
WITH_PRISMATIC = [("scara", SCARA), ("scara_tilted", TILTED), ("gantry", PRISMATIC_FIRST), ("spatial5_p", spatial_chain(5, seed=11, prismatic=(2,)))]


@pytest.mark.parametrize("name,doc", REVOLUTE_DENSE, ids=[n for n, _ in REVOLUTE_DENSE])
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
    assert sp.simplify(b[0].J[2, 2] - (m1 + m2) * l1**2) == 0
    assert sp.simplify(b[0].h[0] - (m1 + m2) * l1) == 0
    assert b[0].m == 0 and b[1].m == 0 and b[0].h[2] == 0
    assert sp.simplify(b[1].J[2, 2] - m2 * l2**2) == 0 and sp.simplify(b[1].h[0] - m2 * l2) == 0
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
    assert full(U * P - _cross(wd, P) - _cross(w, _cross(w, P))) == sp.zeros(3, 1)  # (6.47)
    assert full(moment(J, wd, U, p) - J * wd - _cross(w, J * w)) == sp.zeros(3, 1)  # (6.50)
    assert all(sp.expand(pool.full(p[k, l]) - w[k] * w[l]) == 0 for k in range(3) for l in range(3))


def test_the_base_parameter_recursion_is_cheaper_and_small_arms_keep_the_cheaper_variant():
    """Dense 6R arm: the customized recursion with base parameters against Craig's recursion with
    the links as described; a 2R arm with symbolic masses keeps Craig's where that is cheaper."""
    from symdyn.codegen.optimize import build_program
    from test_structure import PUMA, _doubled

    robot = symdyn.load_robot(_doubled(PUMA))
    chain = chain_of(robot, robot.constants())
    q, qd, qdd = S.joint_symbols(6)
    cost = {}
    for label, make in (("craig", lambda pool: newton_euler(chain, list(qd), list(qdd), pool)),
                        ("base", lambda pool: customized_newton_euler(chain, IN.base(chain), list(qd), list(qdd), pool))):
        pool = Temporaries()
        tau = make(pool)
        cost[label] = build_program([("tau", tau)], 6, tuple(pool.definitions)).ops().mul
    assert cost["base"] < 0.75 * cost["craig"], cost
    from symdyn.codegen.spec import _function_specs, function_specs

    dyn = symdyn.derive(symdyn.load_robot(ROBOTS / "planar_2r.yaml"))
    assert len(dyn.variants) == 1
    for name in ("inverse_dynamics", "mass_matrix", "gravity_terms"):
        chosen = function_specs(dyn, [name])[0].ops()
        own, other = _function_specs(dyn, [name])[0].ops(), _function_specs(dyn.variants[0], [name])[0].ops()
        assert chosen.mul + chosen.add == min(own.mul + own.add, other.mul + other.add)
