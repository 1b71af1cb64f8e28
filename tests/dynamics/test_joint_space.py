"""The structure of the equations (6.59–6.68) and its identities at random states."""

import numpy as np
import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, dynamics, ev, parameter_values, random_states, rel_err, robot, tolerance, twin

from symdyn.symbols import velocity_pairs
from symdyn.verify import numeric_ne as NE


def test_planar_2r_B_and_C_are_6_67_and_6_68():
    d = dynamics("planar_2r")
    r = robot("planar_2r")
    m2, l1, l2 = (r.symbol(x) for x in ("m2", "l1", "l2"))
    s2 = sp.sin(d.q[1])
    assert (d.B - sp.Matrix([-2 * m2 * l1 * l2 * s2, 0])).applyfunc(sp.simplify) == sp.zeros(2, 1)
    assert (d.C - sp.Matrix([[0, -m2 * l1 * l2 * s2], [m2 * l1 * l2 * s2, 0]])).applyfunc(sp.simplify) == sp.zeros(2, 2)


def test_velocity_pairs_order_is_6_64():
    assert velocity_pairs(4) == [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]


def test_shapes():
    d = dynamics("planar_3r")
    assert d.M.shape == (3, 3) and d.V.shape == (3, 1) and d.G.shape == (3, 1) and d.F.shape == (3, 1)
    assert d.B.shape == (3, 3) and d.C.shape == (3, 3) and d.coriolis_matrix.shape == (3, 3)
    assert d.tau.shape == (3, 1) and len(d.transforms) == 4
    d4 = dynamics("spatial_4dof")
    assert d4.B.shape == (4, 6)


def _Mdot(d, values, q, qd, h=1e-6):
    """Ṁ = Σ ∂M/∂q_k q̇_k: symbolic for small robots, central differences otherwise."""
    if d.dof <= 3:
        Mdot = sp.zeros(d.dof, d.dof)
        for k in range(d.dof):
            Mdot += d.M.diff(d.q[k]) * d.qd[k]
        return ev(d, Mdot, values, q, qd), 1e-12
    return (ev(d, d.M, values, q + h * qd) - ev(d, d.M, values, q - h * qd)) / (2 * h), 1e-6


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_identities_at_random_states(name):
    d = dynamics(name)
    values = parameter_values(robot(name))
    q, qd, qdd = random_states(d.dof, 20, seed=7)
    M = ev(d, d.M, values, q)
    # M symmetric positive definite
    assert np.allclose(M, np.swapaxes(M, 1, 2), rtol=0, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    V = ev(d, d.V, values, q, qd)[..., 0]
    Cm = ev(d, d.coriolis_matrix, values, q, qd)
    # V = Cm qd
    assert rel_err(np.einsum("kij,kj->ki", Cm, qd), V) < 1e-12
    # V = B[qd qd] + C[qd²]
    B, C = ev(d, d.B, values, q), ev(d, d.C, values, q)
    pairs = velocity_pairs(d.dof)
    prods = np.stack([qd[:, i] * qd[:, j] for i, j in pairs], axis=1) if pairs else np.zeros((20, 0))
    BC = (np.einsum("kij,kj->ki", B, prods) if pairs else 0) + np.einsum("kij,kj->ki", C, qd**2)
    assert rel_err(BC, V) < 1e-12
    # Ṁ − 2 Cm skew-symmetric (Exercise 6.17)
    Mdot, tol = _Mdot(d, values, q, qd)
    S = Mdot - 2 * Cm
    assert rel_err(S + np.swapaxes(S, 1, 2), np.zeros_like(S)) < tol
    # power: qdᵀ(M qdd + V) = d/dt(½ qdᵀ M qd) = qdᵀ M qdd + ½ qdᵀ Ṁ qd
    lhs = np.einsum("ki,kij,kj->k", qd, M, qdd) + np.einsum("ki,ki->k", qd, V)
    rhs = np.einsum("ki,kij,kj->k", qd, M, qdd) + 0.5 * np.einsum("ki,kij,kj->k", qd, Mdot, qd)
    assert rel_err(lhs, rhs) < tol
    # G = ∂u/∂q
    grad_u = sp.Matrix([sp.diff(d.potential_energy, qi) for qi in d.q])
    assert rel_err(ev(d, grad_u, values, q), ev(d, d.G, values, q)) < 1e-12
    # kinetic energy: ½ qdᵀ M qd equals the numeric link-velocity sum (6.69)
    chain = twin(name, values)
    k = ev(d, sp.Matrix([d.kinetic_energy]), values, q, qd)[:, 0, 0]
    assert rel_err(k, [NE.kinetic_energy(chain, a, b) for a, b in zip(q, qd)]) < tolerance(name)
    u = ev(d, sp.Matrix([d.potential_energy]), values, q)[:, 0, 0]
    assert rel_err(u, [NE.potential_energy(chain, a) for a in q]) < tolerance(name)
