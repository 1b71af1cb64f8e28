"""Whole real robots from example-robot-data's URDFs against Pinocchio (issue 15).

Each case is imported with ``read_urdf`` (the chain from the base to the tip moving, every other
joint below the base locked and its bodies merged, gravity from the base's orientation) and
compared with Pinocchio's own model of the same file, reduced with ``buildReducedModel`` (every
joint but the chain's locked at the same values), at seeded random states: inverse dynamics,
mass matrix, gravity, Christoffel matrix and forward dynamics, relative error (max |a - b| /
max(1, max |b|)) below 1e-10.

* ``test_import_matches_pinocchio``: symdyn's independent numeric Newton-Euler on the imported
  description (every case, every run).
* ``test_derivation_matches_pinocchio``: the symbolic derivation (structure recovery, the joint
  frames chosen) evaluated numerically: a few cases in the default run, all in CI (--slow).

Pinocchio and example-robot-data come with the ``verify`` extra; without them this module is
skipped, in CI (``CI`` set) it fails.
"""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np
import pytest

import symdyn
from symdyn.decompose.joint_space import christoffel_matrix
from symdyn.evaluate import evaluate_matrix
from symdyn.symbols import TIP_FORCE, TIP_MOMENT
from symdyn.verify import check as CHK

if os.environ.get("CI"):
    import pinocchio as pin
else:
    pin = pytest.importorskip("pinocchio", reason="Pinocchio not installed (the 'verify' extra); CI runs these tests")

from support import urdf_models as UM  # noqa: E402

from symdyn.verify import pinocchio_twin as PT  # noqa: E402

pytestmark = pytest.mark.pinocchio

CASES = UM.EXAMPLE_ROBOTS
#: derived symbolically in the default run (the others with --slow / in CI): modified-DH frames
#: (iCub), a tilted base, a gripper locked and merged (TIAGo and the human arm in the slow profile)
QUICK = ("panda_arm", "icub_left_arm_bent", "b1_z1")
STATES = 8
TOL = 1e-10
NAMES = ("inverse_dynamics", "mass_matrix", "gravity_terms", "coriolis_matrix", "forward_dynamics")


@lru_cache(maxsize=None)
def _case(name: str):
    robot, res, path = UM.example_robot(name)
    reduced = UM.urdf_reduced_model(path, res.joints, {**res.locked, **CASES[name][3]}, drop=res.dropped)
    return robot, res, reduced


def _pinocchio(reduced, robot, inputs) -> dict[str, np.ndarray]:
    """Pinocchio's values at every state, with symdyn's joint friction added by hand."""
    data = reduced.createData()
    values = CHK.check_values(robot)
    out = {k: [] for k in NAMES}
    for q, qd, qdd, tau in zip(inputs["q"], inputs["qd"], inputs["qdd"], inputs["tau"]):
        pq = UM.configuration(reduced, q)
        friction = PT.friction_torque(robot, values, qd)
        out["inverse_dynamics"].append(pin.rnea(reduced, data, pq, qd, qdd) + friction)
        M = pin.crba(reduced, data, pq)
        out["mass_matrix"].append(np.triu(M) + np.triu(M, 1).T)
        out["gravity_terms"].append(pin.computeGeneralizedGravity(reduced, data, pq).copy())
        out["coriolis_matrix"].append(pin.computeCoriolisMatrix(reduced, data, pq, qd).copy())
        out["forward_dynamics"].append(pin.aba(reduced, data, pq, qd, tau - friction).copy())
    return {k: np.array(v) for k, v in out.items()}


@pytest.mark.parametrize("name", sorted(CASES))
def test_import_matches_pinocchio(name):
    robot, res, reduced = _case(name)
    assert robot.dof == len(res.joints) == reduced.nv
    inputs = CHK.random_inputs(robot.dof, STATES, seed=5)
    want = _pinocchio(reduced, robot, inputs)
    values = CHK.check_values(robot)
    for fn in NAMES:
        got = CHK.reference(robot, values, fn, inputs)
        assert CHK.relative_error(got, want[fn]) < TOL, (fn, CHK.relative_error(got, want[fn]))


def _derived(dyn, inputs) -> dict[str, np.ndarray]:
    """The derivation's raw matrices evaluated at the states (forward dynamics by a dense solve)."""
    values = CHK.check_values(dyn.robot)
    bind = dict(values)
    for syms, key in ((dyn.q, "q"), (dyn.qd, "qd"), (dyn.qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = inputs[key][:, i]
    for s in TIP_FORCE + TIP_MOMENT:
        bind[s] = np.zeros(len(inputs["q"]))
    raw, tmp = dyn.working.raw, dyn.temporaries

    def ev(m):
        return evaluate_matrix(m, bind, temporaries=tmp)

    out = {
        "inverse_dynamics": ev(raw.rigid_tau + raw.F)[..., 0],
        "mass_matrix": ev(raw.M),
        "gravity_terms": ev(raw.G)[..., 0],
        "coriolis_matrix": ev(christoffel_matrix(raw.B, raw.C, dyn.qd)),
    }
    h = ev(raw.vg + raw.F)[..., 0]
    out["forward_dynamics"] = np.linalg.solve(out["mass_matrix"], (inputs["tau"] - h)[..., None])[..., 0]
    return out


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n in QUICK else pytest.mark.slow) for n in sorted(CASES)])
def test_derivation_matches_pinocchio(name):
    robot, res, reduced = _case(name)
    dyn = symdyn.derive(robot, cartesian=False)
    inputs = CHK.random_inputs(robot.dof, STATES, seed=6)
    want = _pinocchio(reduced, robot, inputs)
    got = _derived(dyn, inputs)
    for fn in NAMES:
        assert CHK.relative_error(got[fn], want[fn]) < TOL, (
            fn,
            CHK.relative_error(got[fn], want[fn]),
            dyn.structure.summary(),
        )
    assert dyn.structure.largest <= 1e-10
    if name in ("icub_left_arm_bent", "tiago_arm"):
        assert dyn.joint_frames == "modified_dh"


@pytest.mark.parametrize("name", ["icub_left_arm", "icub_left_arm_bent"])
def test_gravity_of_a_tilted_base_is_that_of_the_upright_robot(name):
    """iCub's arm from its chest (turned against the root link, the torso upright or bent): the
    gravity written is the root's -Z seen in the chest frame, by Pinocchio's placement of it."""
    _, res, _ = _case(name)
    rel, base, _, lock, *_ = CASES[name]
    model = pin.buildModelFromUrdf(str(UM.example_robot_data_dir() / rel))
    data = model.createData()
    q = pin.neutral(model)
    for joint, value in lock.items():
        q[model.joints[model.getJointId(joint)].idx_q] = value
    pin.framesForwardKinematics(model, data, q)
    R = data.oMf[model.getFrameId(base)].rotation
    np.testing.assert_allclose(res.gravity, R.T @ np.array([0.0, 0.0, -1.0]), atol=1e-15)
    assert abs(res.gravity[2]) < 0.99  # not [0, 0, -g]: the old importer's gravity was off by 436 %
