"""The composite-body recursions (symdyn.dynamics.composite) give exactly the probed terms.

M[:, j] = NE(Θ̇ = 0, Θ̈ = e_j, no g) and G = NE(Θ̇ = Θ̈ = 0, g) define M and G (6.59, 6.62);
the composite-rigid-body algorithm and the composite first moments must reproduce them:
symbolically (general parameters, not folded) for the planar and RP arms, numerically at
random states for the spatial ones (both URDF-style and DH frames, prismatic joints).
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, parameter_values, robot

from symdyn import symbols as S
from symdyn.dynamics import composite as CB
from symdyn.dynamics.probe import probed_mass_gravity
from symdyn.dynamics.temporaries import Temporaries
from symdyn.evaluate import evaluate_matrix
from symdyn.kinematics.frames import chain_of


def _both(r, values):
    chain = chain_of(r, values)
    pool = Temporaries()
    M, G = CB.mass_matrix(chain, pool), CB.gravity_terms(chain, pool)
    M0, G0 = probed_mass_gravity(chain, pool)
    full = lambda m: sp.Matrix(m).applyfunc(pool.full)  # noqa: E731
    return full(M), full(G), full(M0), full(G0)


@pytest.mark.parametrize("name", ["planar_2r", "rp_arm", "planar_3r", "one_link"])
def test_composite_equals_probed_symbolically(name):
    r = robot(name)
    M, G, M0, G0 = _both(r, {})  # every parameter a symbol
    assert M.shape == (r.dof, r.dof) and M == M.T
    for a, b in zip([*M, *G], [*M0, *G0]):
        assert sp.simplify(sp.expand_trig(sp.expand(a - b))) == 0


@pytest.mark.parametrize("name", [n for n in ALL_ROBOTS if robot(n).dof > 2])
def test_composite_equals_probed_numerically(name):
    r = robot(name)
    values = parameter_values(r, seed=3)
    M, G, M0, G0 = _both(r, values)
    rng = np.random.default_rng(5)
    bind = dict(values)
    for s in S.joint_symbols(r.dof)[0]:
        bind[s] = rng.uniform(-np.pi, np.pi, 12)
    for a, b in ((M, M0), (G, G0)):
        got, want = evaluate_matrix(a, bind), evaluate_matrix(b, bind)
        assert np.max(np.abs(got - want)) <= 1e-12 * max(1.0, np.max(np.abs(want)))
    Ms = evaluate_matrix(M, bind)
    assert np.all(np.linalg.eigvalsh(Ms) > 0)  # positive definite at every state


def test_composite_bodies_sum_the_masses():
    r = robot("puma560")
    chain = chain_of(r, r.constants())
    mu, h, J = CB.composite_bodies(chain, Temporaries())
    masses = [float(f.mass) for f in chain.frames]
    assert [float(m) for m in mu] == pytest.approx([sum(masses[i:]) for i in range(len(masses))])
    assert all(j == j.T for j in J)


def _gravity_cases():
    from support.arms import _robots

    return _robots()


@pytest.mark.parametrize("name,doc", _gravity_cases(), ids=[n for n, _ in _gravity_cases()])
def test_gravity_with_scaled_moments_and_frames_chosen_per_joint_equals_newton_euler(name, doc):
    """G as derive builds it (base parameters, first moments scaled by the gravity's largest
    component, each joint held in the frame its cost picks) is Craig's recursion at rest, on
    tilted gravity, prismatic joints, SCARA/coaxial/gantry structure and both DH conventions."""
    from support.arms import _load

    from symdyn.dynamics import inertials as IN
    from symdyn.dynamics.newton_euler import newton_euler
    from symdyn.verify import check as CHK

    r = _load(name, doc)
    chain = chain_of(r, r.constants())
    n = r.dof
    zeros = [sp.S.Zero] * n
    pool = Temporaries()
    G = sp.Matrix(CB.gravity_terms(chain, pool, IN.base(chain)))
    G_physical = sp.Matrix(CB.gravity_terms(chain, pool, IN.physical(chain)))
    G0 = sp.Matrix(newton_euler(chain, zeros, zeros, pool))
    values = CHK.check_values(r, seed=4)
    x = CHK.random_inputs(n, 8, seed=4)
    bind = dict(values)
    for i, s in enumerate(S.joint_symbols(n)[0]):
        bind[s] = x["q"][:, i]
    want = evaluate_matrix(G0, bind, temporaries=pool.definitions)
    scale = max(1.0, float(np.max(np.abs(want))))
    for got in (G, G_physical):
        assert np.max(np.abs(evaluate_matrix(got, bind, temporaries=pool.definitions) - want)) <= 1e-12 * scale
