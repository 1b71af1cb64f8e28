"""Floating-base robots from example-robot-data against Pinocchio's JointModelFreeFlyer (issue 30).

Each URDF is imported with ``read_urdf(..., tree=True, floating=True)`` (the root link floats,
every moving joint is a coordinate in Pinocchio's order), derived, and its generated numpy module
compared with ``buildModelFromUrdf(urdf, JointModelFreeFlyer())`` at seeded random base poses,
velocities and accelerations, relative error below 1e-10: rnea, crba, nonLinearEffects,
computeGeneralizedGravity, aba, computeCoriolisMatrix, centerOfMass, ccrba, the centroidal drift
(computeCentroidalMomentumTimeVariation at a = 0), computeRNEADerivatives and computeABADerivatives
(tangent space, NV columns), and every frame's oMf, LOCAL_WORLD_ALIGNED Jacobian and classical
acceleration. symdyn's friction (the URDFs' damping and friction) is taken off by hand where
Pinocchio has none. Slow profile (CI, ``--slow``).
"""

from __future__ import annotations

import os
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

import symdyn
from symdyn.codegen.backends.numpy import render_python
from symdyn.codegen.modules import load_module
from symdyn.codegen.spec import function_specs
from symdyn.importers.urdf import read_urdf

if os.environ.get("CI"):
    import pinocchio as pin
else:
    pin = pytest.importorskip("pinocchio", reason="Pinocchio not installed (the 'verify' extra); CI runs these tests")

from support import urdf_models as UM  # noqa: E402

pytestmark = [pytest.mark.pinocchio, pytest.mark.slow]

ROBOTS = {
    "solo12": "solo_description/robots/solo12.urdf",
    "anymal": "anymal_c_simple_description/urdf/anymal.urdf",
    "talos": "talos_data/robots/talos_reduced.urdf",
}
STATES = 4
#: each robot's tests in one worker, which derives it once
CASES = [pytest.param(name, marks=pytest.mark.xdist_group(f"floating-{name}")) for name in sorted(ROBOTS)]
TOL = 1e-10


@lru_cache(maxsize=None)
def _case(name: str):
    urdf = UM.example_robot_data_dir() / ROBOTS[name]
    res = read_urdf(urdf, tree=True, floating=True)
    robot = symdyn.load_robot(res.text)
    dyn = symdyn.derive(robot)
    specs = function_specs(dyn)
    folder = Path(tempfile.mkdtemp(prefix=f"symdyn-fb-{name}-"))
    path = folder / f"{robot.name}_dynamics.py"
    path.write_text(render_python(dyn, specs))
    model = pin.buildModelFromUrdf(str(urdf), pin.JointModelFreeFlyer())
    return robot, dyn, load_module(path), model


def _rel(got, ref) -> float:
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    return float(np.abs(got - ref).max() / max(1.0, np.abs(ref).max()))


def _states(model, seed: int):
    rng = np.random.default_rng(seed)
    for _ in range(STATES):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q[:3] = rng.uniform(-1.0, 1.0, 3)
        yield q, rng.uniform(-1.5, 1.5, model.nv), rng.uniform(-2.0, 2.0, model.nv), rng.uniform(-5.0, 5.0, model.nv)


def _sym(M):
    return np.triu(M) + np.triu(M, 1).T


@pytest.mark.parametrize("name", CASES)
def test_free_flyer_dynamics_match_pinocchio(name):
    robot, dyn, mod, model = _case(name)
    data = model.createData()
    assert (mod.NQ, mod.NV) == (model.nq, model.nv) and list(mod.JOINTS) == list(model.names[2:])
    for q, v, a, tau in _states(model, 30):
        F = mod.friction_terms(v)
        assert _rel(mod.inverse_dynamics(q, v, a) - F, pin.rnea(model, data, q, v, a)) < TOL
        M = _sym(pin.crba(model, data, q))
        assert _rel(mod.mass_matrix(q), M) < TOL
        Mh, h = mod.dynamics_terms(q, v)
        assert _rel(Mh, M) < TOL and _rel(h - F, pin.nonLinearEffects(model, data, q, v)) < TOL
        assert _rel(mod.gravity_terms(q), pin.computeGeneralizedGravity(model, data, q)) < TOL
        qdd, status = mod.forward_dynamics(q, v, tau)
        assert status == 0 and _rel(qdd, pin.aba(model, data, q, v, tau - F)) < TOL
        assert _rel(mod.coriolis_matrix(q, v), pin.computeCoriolisMatrix(model, data, q, v)) < TOL
        assert _rel(mod.center_of_mass(q), pin.centerOfMass(model, data, q)) < TOL
        assert _rel(mod.centroidal_momentum_matrix(q), pin.ccrba(model, data, q, v)) < TOL
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, np.zeros(model.nv))
        assert _rel(mod.centroidal_drift(q, v), data.dhg.vector) < TOL
        dq, dv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
        got_q, got_v = mod.inverse_dynamics_derivatives(q, v, a)
        viscous = np.diag(np.concatenate([np.zeros(6), [float(lk.friction.viscous) for lk in robot.links]]))
        assert _rel(got_q, dq) < TOL and _rel(got_v - viscous, dv) < TOL


@pytest.mark.parametrize("name", CASES)
def test_free_flyer_forward_dynamics_derivatives_match_pinocchio(name):
    """At tau − F(v) (Pinocchio has no friction), ∂q̈/∂v gaining −M⁻¹ diag(viscous)."""
    robot, dyn, mod, model = _case(name)
    data = model.createData()
    viscous = np.diag(np.concatenate([np.zeros(6), [float(lk.friction.viscous) for lk in robot.links]]))
    for q, v, _, tau in _states(model, 31):
        dq, dv, Minv, status = mod.forward_dynamics_derivatives(q, v, tau)
        pin.computeABADerivatives(model, data, q, v, tau - mod.friction_terms(v))
        minv = _sym(data.Minv)
        assert status == 0
        assert _rel(dq, data.ddq_dq) < TOL and _rel(dv, data.ddq_dv - minv @ viscous) < TOL and _rel(Minv, minv) < TOL


@pytest.mark.parametrize("name", CASES)
def test_free_flyer_frames_match_pinocchio(name):
    robot, dyn, mod, model = _case(name)
    data = model.createData()
    assert dyn.frames, "the feet or soles are frames"
    for q, v, _, _ in _states(model, 32):
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        for frame in dyn.frames:
            fid = model.getFrameId(frame)
            assert _rel(mod.frame_placement(q, frame), data.oMf[fid].homogeneous) < TOL
            J = mod.frame_jacobian(q, frame)
            assert _rel(J, pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)) < TOL
            acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).vector
            assert _rel(mod.frame_drift(q, v, frame), acc) < TOL
