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

from conftest import ALL_ROBOTS, parameter_values, robot
from symdyn import symbols as S
from symdyn.decompose.joint_space import probed_mass_gravity
from symdyn.dynamics import composite as CB
from symdyn.dynamics.temporaries import Temporaries
from symdyn.kinematics.frames import chain_of
from symdyn.verify.evaluate import evaluate_matrix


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
