"""Cartesian dynamics (6.91–6.109): Example 6.6/6.7 closed forms and the identity (6.104)."""

import numpy as np
import pytest
import sympy as sp
from support.shared import dynamics, ev, parameter_values, random_states, rel_err, robot, twin

from symdyn.kinematics.jacobian import COMPONENT_ROWS
from symdyn.verify import numeric_ne as NE


@pytest.fixture(scope="module")
def two_link():
    d = dynamics("planar_2r")
    r = robot("planar_2r")
    syms = {x: r.symbol(x) for x in ("m1", "m2", "l1", "l2", "g")}
    return d, syms


def zero(m) -> bool:
    return sp.Matrix(m).applyfunc(sp.simplify) == sp.zeros(*sp.Matrix(m).shape)


def test_jacobian_and_derivative_are_6_100_and_6_102(two_link):
    d, s = two_link
    (_, q2), (qd1, qd2), _ = d.q, d.qd, d.qdd
    l1, l2 = s["l1"], s["l2"]
    assert zero(d.J - sp.Matrix([[l1 * sp.sin(q2), 0], [l1 * sp.cos(q2) + l2, l2]]))
    Jdot = sp.Matrix([[l1 * sp.cos(q2) * qd2, 0], [-l1 * sp.sin(q2) * qd2, 0]])
    assert zero(d.Jdot_qd - Jdot * sp.Matrix([qd1, qd2]))
    assert d.cartesian == "closed"


def test_Mx_Vx_Gx_are_6_103(two_link):
    d, s = two_link
    (q1, q2), (qd1, qd2), _ = d.q, d.qd, d.qdd
    m1, m2, l1, l2, g = (s[k] for k in ("m1", "m2", "l1", "l2", "g"))
    s2, c2 = sp.sin(q2), sp.cos(q2)
    Mx = sp.Matrix([[m2 + m1 / s2**2, 0], [0, m2]])
    Vx = sp.Matrix(
        [
            -(m2 * l1 * c2 + m2 * l2) * qd1**2
            - m2 * l2 * qd2**2
            - (2 * m2 * l2 + m2 * l1 * c2 + m1 * l1 * c2 / s2**2) * qd1 * qd2,
            m2 * l1 * s2 * qd1**2 + l1 * m2 * s2 * qd1 * qd2,
        ]
    )
    Gx = sp.Matrix([m1 * g * sp.cos(q1) / s2 + m2 * g * sp.sin(q1 + q2), m2 * g * sp.cos(q1 + q2)])
    assert zero(d.Mx - Mx) and zero(d.Vx - Vx) and zero(d.Gx - Gx)


def test_Bx_and_Cx_are_6_108_corrected_and_6_109(two_link):
    d, s = two_link
    m1, m2, l1, l2 = (s[k] for k in ("m1", "m2", "l1", "l2"))
    s2, c2 = sp.sin(d.q[1]), sp.cos(d.q[1])
    # (6.108) prints +m1 l1² c2/s2; deriving it from (6.103) gives the minus sign
    Bx = sp.Matrix([-m1 * l1**2 * c2 / s2 - m2 * l1 * l2 * s2, m2 * l1 * l2 * s2])
    Cx = sp.Matrix([[0, -m2 * l1 * l2 * s2], [m2 * l1 * l2 * s2, 0]])
    assert zero(d.Bx - Bx) and zero(d.Cx - Cx)
    assert sp.simplify(d.Bx[0] - (m1 * l1**2 * c2 / s2 - m2 * l1 * l2 * s2)) != 0


@pytest.mark.parametrize("name", ["planar_2r", "planar_2r_steel", "spatial_3dof_std"])
def test_cartesian_identities(name):
    d = dynamics(name)
    values = parameter_values(robot(name))
    chain = twin(name, values)
    q, qd, qdd = random_states(d.dof, 20, seed=9)
    J = ev(d, d.J, values, q)
    rows = [COMPONENT_ROWS[c] for c in robot(name).task.components]
    Jref = np.array([NE.jacobian(chain, a, frame=robot(name).task.frame)[rows] for a in q])
    assert rel_err(J, Jref) < 1e-12
    xdd = np.einsum("kij,kj->ki", J, qdd) + ev(d, d.Jdot_qd, values, q, qd)[..., 0]  # (6.96)
    Mx, Vx, Gx = (ev(d, m, values, q, qd) for m in (d.Mx, d.Vx, d.Gx))
    Fx = np.einsum("kij,kj->ki", Mx, xdd) + Vx[..., 0] + Gx[..., 0]
    tau = np.einsum("kji,kj->ki", J, Fx)  # (6.104) τ = Jᵀ(Mx χ̈ + Vx + Gx)
    rigid = np.array([NE.inverse_dynamics(chain, *s, friction=False) for s in zip(q, qd, qdd)])
    assert rel_err(tau, rigid) < 1e-9
    # (6.105): Jᵀ Vx = Bx[qd qd] + Cx[qd²]
    Bx, Cx = ev(d, d.Bx, values, q), ev(d, d.Cx, values, q)
    from symdyn.symbols import velocity_pairs

    prods = np.stack([qd[:, i] * qd[:, j] for i, j in velocity_pairs(d.dof)], axis=1)
    lhs = np.einsum("kji,kj->ki", J, Vx[..., 0])
    assert rel_err(lhs, np.einsum("kij,kj->ki", Bx, prods) + np.einsum("kij,kj->ki", Cx, qd**2)) < 1e-9


def test_large_robot_keeps_cartesian_composed():
    d = dynamics("spatial_4dof")
    assert d.cartesian == "composed" and d.Mx is None and d.Bx is None
    assert d.J.shape == (4, 4) and d.Jdot_qd.shape == (4, 1)


def test_no_task_no_cartesian():
    d = dynamics("planar_3r")
    assert d.cartesian is None and d.J is None and d.Mx is None


def test_the_cartesian_choice_is_one_type():
    """derive(cartesian=...) takes the values of Dynamics.cartesian ("closed", "composed") or
    "auto"; the former flag's True and False still mean "auto" and "composed"."""
    import symdyn
    from symdyn.errors import SymdynError

    r = robot("planar_2r")
    assert symdyn.derive(r).cartesian == symdyn.derive(r, cartesian=True).cartesian == "closed"
    assert symdyn.derive(r, cartesian="closed").cartesian == "closed"
    assert symdyn.derive(r, cartesian="composed").cartesian == symdyn.derive(r, cartesian=False).cartesian == "composed"
    with pytest.raises(SymdynError, match="unknown Cartesian form"):
        symdyn.derive(r, cartesian="open")
    with pytest.raises(SymdynError, match="no closed Cartesian forms"):  # 6 dof: composed only
        symdyn.derive(robot("stanford_arm"), cartesian="closed")
