"""The Coriolis matrix by differentiating the recursion (symdyn.dynamics.coriolis).

C_m = ½ ∂V/∂Θ̇ must be the Christoffel-form matrix: symbolically equal to the one built
from the Christoffel symbols of M (differentiated independently here, 6.63-6.65) on the small
arms with every parameter a symbol; numerically equal to the one built from the probed B and
C on spatial arms (dense, prismatic, both DH conventions, tilted gravity), with V = C_m Θ̇ and
Ṁ − 2 C_m skew-symmetric (Ṁ by central differences of M along Θ̇).
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from support.arms import COAXIAL, TILTED, _load
from support.chains import spatial_chain
from support.shared import robot

import symdyn
from symdyn import symbols as S
from symdyn.decompose.joint_space import christoffel_matrix
from symdyn.dynamics.coriolis import coriolis_matrix
from symdyn.dynamics.probe import probe
from symdyn.dynamics.temporaries import Temporaries, derivative
from symdyn.evaluate import evaluate_matrix
from symdyn.kinematics.frames import chain_of
from symdyn.optimize import build_program
from symdyn.symbols import TIP_FORCE, TIP_MOMENT


@pytest.mark.parametrize("name", ["planar_2r", "rp_arm", "planar_3r"])
def test_coriolis_matrix_is_christoffel_form_of_m_symbolically(name):
    r = robot(name)
    chain = chain_of(r, {})  # every parameter a symbol
    pool = Temporaries()
    js = probe(chain, pool)
    q, qd, _ = S.joint_symbols(r.dof)
    n = r.dof
    M = sp.Matrix(js.M).applyfunc(pool.full)
    Cm = sp.Matrix(js.Cm).applyfunc(pool.full)
    # Christoffel symbols of the first kind, straight from M
    for k in range(n):
        for j in range(n):
            want = (
                sum(
                    (sp.diff(M[k, j], q[i]) + sp.diff(M[k, i], q[j]) - sp.diff(M[i, j], q[k])) * qd[i] for i in range(n)
                )
                / 2
            )
            assert sp.simplify(sp.expand_trig(sp.expand(Cm[k, j] - want))) == 0, (k, j)


def _cases():
    return [
        ("dense", "structure"),
        ("panda", "robot"),
        ("stanford_arm", "robot"),
        ("scara_tilted", TILTED),
        ("coaxial", COAXIAL),
        ("spatial5_p", spatial_chain(5, seed=11, prismatic=(2,))),
        ("spatial4_std", spatial_chain(4, seed=5, convention="standard_dh")),
    ]


@pytest.mark.parametrize("name,doc", _cases(), ids=[c[0] for c in _cases()])
def test_coriolis_matrix_numerically(name, doc):
    r = _load(name, doc)
    chain = chain_of(r, r.constants())
    n = r.dof
    pool = Temporaries()
    js = probe(chain, pool)
    q, qd, qdd = S.joint_symbols(n)
    rng = np.random.default_rng(7)
    K = 6
    bind = (
        {s: rng.uniform(-np.pi, np.pi, K) for s in q}
        | {s: rng.uniform(-2, 2, K) for s in qd}
        | {s: np.zeros(K) for s in (*qdd, *TIP_FORCE, *TIP_MOMENT)}
    )
    ev = lambda m, b=bind: evaluate_matrix(sp.Matrix(m), b, temporaries=pool.definitions)  # noqa: E731
    Cm, Cm0, V = ev(js.Cm), ev(christoffel_matrix(js.B, js.C, qd)), ev(js.V)
    scale = max(1.0, float(np.abs(Cm0).max()))
    assert np.abs(Cm - Cm0).max() <= 1e-12 * scale
    rates = np.stack([bind[s] for s in qd], axis=-1)
    assert np.abs(np.einsum("...ij,...j->...i", Cm, rates) - V[..., 0]).max() <= 1e-12 * scale  # V = Cm Θ̇
    # Ṁ = dM/dt along Θ̇ by central differences (error O(h²))
    h = 1e-5

    def M_at(sign):
        moved = dict(bind)
        for i, s in enumerate(q):
            moved[s] = bind[s] + sign * h * bind[qd[i]]
        return evaluate_matrix(sp.Matrix(js.M), moved, temporaries=pool.definitions)

    Mdot = (M_at(1) - M_at(-1)) / (2 * h)
    N = Mdot - 2 * Cm
    assert np.abs(N + np.swapaxes(N, -1, -2)).max() <= 1e-7 * scale  # skew-symmetric
    assert np.abs(Mdot).max() > 1e-3  # (not trivially: M does change along Θ̇)


def test_halved_rates_give_half_the_jacobian_of_v():
    """The ½ is taken by running the recursion on Θ̇/2: the same matrix as ½ ∂V/∂Θ̇ at Θ̇."""
    r = robot("puma560")
    chain = chain_of(r, r.constants())
    pool = Temporaries()
    js = probe(chain, pool)
    n = r.dof
    q, qd, qdd = S.joint_symbols(n)
    cache: dict = {}
    half = sp.Matrix(n, n, lambda k, j: derivative(pool, js.V[k], qd[j], cache) / 2)
    rng = np.random.default_rng(3)
    bind = {s: rng.uniform(-3, 3, 5) for s in (*q, *qd, *qdd)} | {s: np.zeros(5) for s in (*TIP_FORCE, *TIP_MOMENT)}
    a = evaluate_matrix(sp.Matrix(js.Cm), bind, temporaries=pool.definitions)
    b = evaluate_matrix(half, bind, temporaries=pool.definitions)
    assert np.abs(a - b).max() <= 1e-12 * max(1.0, float(np.abs(b).max()))


def _probed_b(chain, pool):
    """B by probing the recursion at unit pair rates (SymPyBotics' way): NE(e_i + e_j) − C_i − C_j."""
    from symdyn.dynamics.customized import customized_newton_euler
    from symdyn.dynamics.inertials import base
    from symdyn.symbols import velocity_pairs

    n = chain.dof
    params = base(chain)
    zero = [sp.S.Zero] * n

    def ne(*idx):
        rates = [sp.S.One if k in idx else sp.S.Zero for k in range(n)]
        return sp.Matrix(customized_newton_euler(chain, params, rates, zero, pool, gravity=False))

    C = [ne(j) for j in range(n)]
    pairs = velocity_pairs(n)
    B = sp.zeros(n, len(pairs))
    for c, (i, j) in enumerate(pairs):
        B[:, c] = (ne(i, j) - C[i] - C[j]).applyfunc(pool)
    return B


@pytest.mark.parametrize("name,doc", _cases()[:4], ids=[c[0] for c in _cases()[:4]])
def test_coefficients_b_by_second_derivatives_equal_the_probed_ones(name, doc):
    r = _load(name, doc)
    chain = chain_of(r, r.constants())
    pool = Temporaries()
    js = probe(chain, pool)
    B0 = _probed_b(chain, pool)
    q, qd, qdd = S.joint_symbols(r.dof)
    rng = np.random.default_rng(11)
    bind = {s: rng.uniform(-np.pi, np.pi, 5) for s in (*q, *qd, *qdd)} | {
        s: np.zeros(5) for s in (*TIP_FORCE, *TIP_MOMENT)
    }
    a = evaluate_matrix(sp.Matrix(js.B), bind, temporaries=pool.definitions)
    b = evaluate_matrix(B0, bind, temporaries=pool.definitions)
    assert np.abs(a - b).max() <= 1e-12 * max(1.0, float(np.abs(b).max()))
    assert np.abs(b).max() > 1e-3


def test_recursion_costs_less_than_the_probed_christoffel_symbols():
    """On the PUMA: Cm from the recursion's derivatives under half the multiplications of Cm
    assembled from the probed B and C, and B by second derivatives under 0.6 of the probed B."""
    r = robot("puma560")
    chain = chain_of(r, r.constants())
    pool = Temporaries()
    js = probe(chain, pool)
    B0 = _probed_b(chain, pool)
    _, qd, _ = S.joint_symbols(r.dof)
    cost = lambda m: build_program([("X", list(m))], r.dof, tuple(pool.definitions)).ops()  # noqa: E731
    new, old = cost(js.Cm), cost(christoffel_matrix(B0, js.C, qd))
    assert new.mul < 0.5 * old.mul, (new, old)
    assert cost(js.B).mul < 0.6 * cost(B0).mul
    # and it is what derive emits
    from symdyn.codegen.spec import function_specs

    assert function_specs(symdyn.derive(r), ["coriolis_matrix"])[0].ops().mul == new.mul


def test_derivative_through_temporaries_is_deterministic_and_ordered():
    """Tangent temporaries are created in program order (each after what it uses), the same on every run."""
    x, y = sp.symbols("x y", real=True)
    runs = []
    for _ in range(2):
        pool = Temporaries()
        a = pool(sp.sin(x) * y + x**3)
        b = pool(a * a + y * x)
        d = derivative(pool, b * x, x, {})
        runs.append((tuple(pool.definitions), d))
        for k, (sym, e) in enumerate(pool.definitions):
            assert all(pool.position(s) < k for s in e.free_symbols if s in pool.index)
        assert sp.simplify(pool.full(d) - sp.diff(pool.full(b * x), x)) == 0
    assert runs[0] == runs[1]


def test_coriolis_matrix_function_takes_any_quadratic_recursion():
    """coriolis_matrix only needs V as a function of the rates: on V = (a u0 + b u1)^2 it gives
    ½ ∂V/∂Θ̇ exactly."""
    a, b = sp.symbols("a b", real=True)
    qd = sp.symbols("qd0 qd1", real=True)
    pool = Temporaries()
    Cm = coriolis_matrix(lambda u: sp.Matrix([pool((a * u[0] + b * u[1]) ** 2), pool(u[0] * u[1])]), list(qd), pool)
    V = sp.Matrix([(a * qd[0] + b * qd[1]) ** 2, qd[0] * qd[1]])
    want = V.jacobian(sp.Matrix(qd)) / 2
    assert (Cm.applyfunc(pool.full) - want).applyfunc(sp.expand) == sp.zeros(2, 2)


def test_alias_is_defined_once():
    x = sp.Symbol("x", real=True)
    pool = Temporaries()
    u = pool.alias(sp.Symbol("_tu0", real=True), x / 2)
    assert pool.alias(sp.Symbol("_tu0", real=True), x / 2) == u and len(pool) == 1
    with pytest.raises(ValueError, match="already defined"):
        pool.alias(sp.Symbol("_tu0", real=True), x / 3)
