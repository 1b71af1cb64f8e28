"""The numeric floating-base references (issue 30's independent path): Pinocchio's free-flyer
coordinates (q = [x, y, z, qx, qy, qz, qw, joints], v and a in the base frame) and its rnea, crba,
nonLinearEffects, computeGeneralizedGravity, centerOfMass, ccrba and integrate on
example-robot-data's solo12, at random base poses, velocities and accelerations; and, in free
flight without gravity, the centroidal momentum is constant."""

from __future__ import annotations

import numpy as np
import pytest
from support.urdf_models import example_robot_data_dir

import symdyn
from symdyn.importers.urdf import read_urdf
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain

try:
    import pinocchio as pin
except ImportError:  # pragma: no cover - the verify extra
    pin = pytest.importorskip("pinocchio", reason="Pinocchio not installed (the 'verify' extra); CI runs these tests")

pytestmark = [pytest.mark.pinocchio, pytest.mark.slow]  # the default run's 8 minutes: CI runs them


@pytest.fixture(scope="module")
def solo12():
    path = example_robot_data_dir() / "solo_description" / "robots" / "solo12.urdf"
    if not path.is_file():
        pytest.skip(f"{path} not found")
    res = read_urdf(path, tree=True, name="solo12")
    robot = symdyn.load_robot(res.text)
    chain = numeric_chain(robot, CHK.check_values(robot))
    model = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    assert [model.names[i] for i in range(2, model.njoints)] == list(res.joints)  # the same coordinate order
    body = model.inertias[1]  # the root body, the free-flyer's: from Pinocchio, the rest from symdyn's import
    return chain, (body.mass, np.array(body.lever), np.array(body.inertia)), model


def _relative(got, want):
    return np.abs(got - want).max() / max(1.0, np.abs(want).max())


def test_quaternion_rotation_is_pinocchios():
    rng = np.random.default_rng(3)
    for _ in range(5):
        quat = rng.normal(size=4)
        quat /= np.linalg.norm(quat)
        want = pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).toRotationMatrix()
        assert np.allclose(NE.quaternion_rotation(quat), want, rtol=0, atol=1e-15)


def test_floating_base_newton_euler_matches_pinocchio_free_flyer(solo12):
    chain, base, model = solo12
    data = model.createData()
    rng = np.random.default_rng(7)
    nv = model.nv
    for _ in range(10):
        q = pin.randomConfiguration(model, -3 * np.ones(model.nq), 3 * np.ones(model.nq))
        v, a = rng.uniform(-2, 2, nv), rng.uniform(-3, 3, nv)
        tau = NE.floating_inverse_dynamics(chain, base, q, v, a, friction=False)
        assert tau.shape == (nv,) and _relative(tau, pin.rnea(model, data, q, v, a)) < 1e-12
        h = NE.floating_inverse_dynamics(chain, base, q, v, np.zeros(nv), friction=False)
        assert _relative(h, pin.nonLinearEffects(model, data, q, v)) < 1e-12
        g = NE.floating_inverse_dynamics(chain, base, q, np.zeros(nv), np.zeros(nv), friction=False)
        assert _relative(g, pin.computeGeneralizedGravity(model, data, q)) < 1e-12
        # M by probing: column j = tau(q, 0, e_j) without gravity
        M = np.column_stack(
            [
                NE.floating_inverse_dynamics(chain, base, q, np.zeros(nv), e, gravity=False, friction=False)
                for e in np.eye(nv)
            ]
        )
        pin.crba(model, data, q)
        ref = np.triu(data.M) + np.triu(data.M, 1).T
        assert _relative(M, ref) < 1e-12 and np.allclose(M, M.T, rtol=0, atol=1e-13)


def test_the_base_position_does_not_enter_and_the_sizes_are_checked(solo12):
    chain, base, model = solo12
    rng = np.random.default_rng(9)
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    v, a = rng.uniform(-1, 1, model.nv), rng.uniform(-1, 1, model.nv)
    moved = q.copy()
    moved[:3] += [10.0, -3.0, 2.0]
    assert np.array_equal(
        NE.floating_inverse_dynamics(chain, base, q, v, a), NE.floating_inverse_dynamics(chain, base, moved, v, a)
    )
    with pytest.raises(ValueError, match="19, 18, 18 entries"):
        NE.floating_inverse_dynamics(chain, base, q[:-1], v, a)


def test_centre_of_mass_centroidal_momentum_matrix_and_integrate_match_pinocchio(solo12):
    chain, base, model = solo12
    data = model.createData()
    rng = np.random.default_rng(11)
    for _ in range(5):
        q = pin.randomConfiguration(model, -3 * np.ones(model.nq), 3 * np.ones(model.nq))
        v = rng.uniform(-2, 2, model.nv)
        assert np.allclose(
            NE.floating_center_of_mass(chain, base, q), pin.centerOfMass(model, data, q), rtol=0, atol=1e-14
        )
        pin.ccrba(model, data, q, v)
        assert _relative(NE.centroidal_momentum_matrix(chain, base, q), data.Ag) < 1e-13
        assert _relative(NE.floating_momentum(chain, base, q, v), np.array(data.hg)) < 1e-13
        for dt in (1e-9, 0.01, 0.7):
            got, want = NE.integrate_floating(q, v, dt), pin.integrate(model, q, v * dt)
            if got[6] * want[6] < 0:  # q and -q are the same rotation
                want[3:7] = -want[3:7]
            assert np.allclose(got, want, rtol=0, atol=1e-14) and abs(np.linalg.norm(got[3:7]) - 1) < 1e-15


def test_in_free_flight_without_gravity_the_centroidal_momentum_is_constant(solo12):
    """τ = 0, g = 0: no external wrench, so d h_g / dt = 0 along the motion (central differences
    of h_g along q ⊕ v t, v + a t, a = FD(q, v, 0), which match Pinocchio's aba)."""
    chain, base, model = solo12
    rng = np.random.default_rng(13)
    model_g0 = model.copy()
    model_g0.gravity.linear = np.zeros(3)
    data_g0 = model_g0.createData()
    for _ in range(3):
        q = pin.randomConfiguration(model, -2 * np.ones(model.nq), 2 * np.ones(model.nq))
        v = rng.uniform(-1, 1, model.nv)
        a = NE.floating_forward_dynamics(chain, base, q, v, np.zeros(model.nv), gravity=False)
        assert _relative(a, pin.aba(model_g0, data_g0, q, v, np.zeros(model.nv))) < 1e-10
        d = 1e-5
        h = [NE.floating_momentum(chain, base, NE.integrate_floating(q, v, t), v + a * t) for t in (-d, d)]
        scale = np.abs(NE.floating_momentum(chain, base, q, v)).max()
        assert np.abs(h[1] - h[0]).max() / (2 * d) < 1e-6 * max(1.0, scale)
        # with gravity the linear momentum changes at the total weight, the angular one not about the com
        a_g = NE.floating_forward_dynamics(chain, base, q, v, np.zeros(model.nv))
        h = [NE.floating_momentum(chain, base, NE.integrate_floating(q, v, t), v + a_g * t) for t in (-d, d)]
        total = base[0] + sum(lk.mass for lk in chain.links)
        assert np.allclose(
            (h[1] - h[0]) / (2 * d), np.concatenate([total * chain.gravity, np.zeros(3)]), rtol=0, atol=1e-5
        )
