"""Kinematic trees from example-robot-data's URDFs against Pinocchio (issue 29).

Each robot is imported whole with ``read_urdf(..., tree=True)`` (every moving joint below the
base a coordinate, except the locked ones), derived, and its generated numpy module compared
with Pinocchio's own model of the same file (``buildModelFromUrdf``, the locked joints removed
by ``buildReducedModel``) at seeded random states, relative error below 1e-10:

inverse dynamics (rnea, symdyn's URDF damping and friction added by hand), M (crba), G, h
(nonLinearEffects), forward dynamics (aba), the Christoffel matrix, dtau/dq and dtau/dqd
(computeRNEADerivatives), and for every operational frame (the tree's leaves) its placement
(oMf), LOCAL_WORLD_ALIGNED Jacobian (getFrameJacobian) and drift (getFrameClassicalAcceleration
at qdd = 0). The coordinates are Pinocchio's, in its order (JOINTS), and M_ij is an exact zero
for joints on different branches.

Every robot runs in the slow profile (CI, ``--slow``); the default run fuzzes trees against the
Pinocchio twin (tests/integration/test_fuzz.py) and imports small trees
(tests/description/test_tree_descriptions.py).
"""

from __future__ import annotations

import os
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn.codegen.backends.numpy import render_python
from symdyn.codegen.modules import load_module
from symdyn.codegen.spec import function_specs
from symdyn.importers.urdf import read_urdf
from symdyn.kinematics.operational import frame_identifiers
from symdyn.kinematics.topology import Topology
from symdyn.verify import check as CHK
from symdyn.verify import pinocchio_twin as PT

if os.environ.get("CI"):
    import pinocchio as pin
else:
    pin = pytest.importorskip("pinocchio", reason="Pinocchio not installed (the 'verify' extra); CI runs these tests")

from support import urdf_models as UM  # noqa: E402

pytestmark = pytest.mark.pinocchio

TREES = UM.EXAMPLE_TREES
QUICK: tuple[str, ...] = ()  # every tree in the slow profile (CI): the default run fuzzes one tree against the twin
STATES = 6
TOL = 1e-10
FUNCTIONS = [
    "inverse_dynamics",
    "forward_dynamics",
    "inverse_dynamics_derivatives",
    "mass_matrix",
    "dynamics_terms",
    "gravity_terms",
    "friction_terms",
    "coriolis_matrix",
]


@lru_cache(maxsize=None)
def _case(name: str):
    robot, res, _ = UM.example_tree(name)
    path = UM.example_robot_data_dir() / TREES[name][0]
    reduced = UM.urdf_reduced_model(path, res.joints, res.locked)
    dyn = symdyn.derive(robot, cartesian=False)
    idents = dict(zip(robot.frame_names, frame_identifiers(robot.frame_names)))
    names = FUNCTIONS + [
        f"{fam}_{i}" for i in idents.values() for fam in ("frame_placement", "frame_jacobian", "frame_drift")
    ]
    with tempfile.TemporaryDirectory(prefix="symdyn-tree-") as tmp:
        file = Path(tmp) / f"{robot.name}_dynamics.py"
        file.write_text(render_python(dyn, function_specs(dyn, names)))
        module = load_module(file)
    return robot, res, reduced, dyn, module


def _params(robot) -> dict:
    return {p.name: p.default for p in robot.parameters if p.kind != "constant"} or None


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n in QUICK else pytest.mark.slow) for n in TREES])
def test_tree_matches_pinocchio_on_its_urdf(name):
    robot, res, reduced, dyn, m = _case(name)
    assert list(m.JOINTS) == list(res.joints) == [reduced.names[i] for i in range(1, reduced.njoints)]
    topo = Topology(robot.parents)  # joints on different branches: M_ij never computed, an exact 0
    assert all(
        dyn.working.raw.M[i, j] == 0 for i in range(robot.dof) for j in range(robot.dof) if not topo.related(i, j)
    )
    assert m.NQ == m.NV == reduced.nv == robot.dof
    data = reduced.createData()
    x = CHK.random_inputs(robot.dof, STATES, seed=29)
    viscous = np.array([float(link.friction.viscous) for link in robot.links])
    for q, qd, qdd, tau in zip(x["q"], x["qd"], x["qdd"], x["tau"]):
        pq = UM.configuration(reduced, q)
        F = m.friction_terms(qd)
        checks = {
            "inverse_dynamics": (m.inverse_dynamics(q, qd, qdd) - F, pin.rnea(reduced, data, pq, qd, qdd)),
            "mass_matrix": (
                m.mass_matrix(q),
                np.triu(pin.crba(reduced, data, pq)) + np.triu(pin.crba(reduced, data, pq), 1).T,
            ),
            "gravity_terms": (m.gravity_terms(q), pin.computeGeneralizedGravity(reduced, data, pq)),
            "h": (m.dynamics_terms(q, qd)[1] - F, pin.nonLinearEffects(reduced, data, pq, qd)),
            "forward_dynamics": (m.forward_dynamics(q, qd, tau)[0], pin.aba(reduced, data, pq, qd, tau - F)),
            "coriolis_matrix": (m.coriolis_matrix(q, qd), pin.computeCoriolisMatrix(reduced, data, pq, qd)),
        }
        dq, dv, _ = pin.computeRNEADerivatives(reduced, data, pq, qd, qdd)
        got_dq, got_dv = m.inverse_dynamics_derivatives(q, qd, qdd)
        checks["dtau_dq"] = (got_dq, dq)
        checks["dtau_dqd"] = (got_dv, dv + np.diag(viscous))
        pin.forwardKinematics(reduced, data, pq, qd, np.zeros(robot.dof))
        pin.computeJointJacobians(reduced, data, pq)
        pin.updateFramePlacements(reduced, data)
        LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        for frame, link in res.frames.items():
            fid = reduced.getFrameId(link)
            acc = pin.getFrameClassicalAcceleration(reduced, data, fid, LWA)
            checks[f"placement {frame}"] = (m.frame_placement(q, frame), data.oMf[fid].homogeneous)
            checks[f"jacobian {frame}"] = (m.frame_jacobian(q, frame), pin.getFrameJacobian(reduced, data, fid, LWA))
            checks[f"drift {frame}"] = (m.frame_drift(q, qd, frame), np.concatenate([acc.linear, acc.angular]))
        for what, (got, want) in checks.items():
            assert CHK.relative_error(got, np.asarray(want)) < TOL, (
                name,
                what,
                CHK.relative_error(got, np.asarray(want)),
            )


@pytest.mark.slow
@pytest.mark.parametrize("name", [n for n in TREES if TREES[n][3]])
def test_branches_give_exact_zeros_in_M(name):
    """M_ij of joints on different branches is never computed: an exact symbolic 0 (the fingers of a
    hand on a fixed palm make M block diagonal)."""
    robot, res, _, dyn, m = _case(name)
    topo = Topology(robot.parents)
    a, b = (res.joints.index(j) for j in TREES[name][3])
    assert not topo.related(a, b) and dyn.working.raw.M[a, b] == 0 and dyn.working.raw.M[b, a] == 0
    zeros = [(i, j) for i in range(robot.dof) for j in range(robot.dof) if not topo.related(i, j)]
    assert zeros and all(sp.sympify(dyn.working.raw.M[i, j]) == 0 for i, j in zeros)
    M = m.mass_matrix(np.random.default_rng(1).uniform(-1, 1, (3, robot.dof)))
    assert all(np.all(M[:, i, j] == 0.0) for i, j in zeros)


@pytest.mark.slow
def test_allegro_is_four_chains_on_a_palm():
    robot, res, _, dyn, _ = _case("allegro")
    assert robot.dof == 16 and robot.is_tree
    assert Topology(robot.parents).children(-1) == (0, 4, 8, 12)  # index, thumb, middle, ring (Pinocchio's order)
    assert set(res.frames.values()) == {"link_3.0_tip", "link_7.0_tip", "link_11.0_tip", "link_15.0_tip"}
    twin = PT.twin(robot, CHK.check_values(robot))
    assert list(twin.model.parents)[1:] == [0, 1, 2, 3, 0, 5, 6, 7, 0, 9, 10, 11, 0, 13, 14, 15]


@pytest.mark.slow
def test_panda_fingers_as_a_mimic_pair_match_pinocchio_with_the_coupling_by_hand():
    """panda.urdf with its fingers moving: panda_finger_joint2 mimics panda_finger_joint1, so the
    coordinates are 8 (the arm's 7 and the left finger) and q_links = G q + o. Pinocchio's own model
    of the file has 9 independent joints; applied by hand, tau = Gᵀ rnea(G q + o, G qd, G qdd),
    M = Gᵀ crba G, G = Gᵀ g, h = Gᵀ nonLinearEffects, Cm = Gᵀ C G, the frames' Jacobians J G."""
    path = UM.example_robot_data_dir() / "panda_description/urdf/panda.urdf"
    res = read_urdf(path, tree=True)
    robot = symdyn.load_robot(res.text)
    assert robot.dof == 8 and len(robot.links) == 9 and robot.is_coupled
    assert res.joints == [f"panda_joint{k}" for k in range(1, 8)] + ["panda_finger_joint1"]
    dyn = symdyn.derive(robot, cartesian=False)
    names = FUNCTIONS + [
        f"{fam}_{i}"
        for i in frame_identifiers(robot.frame_names)
        for fam in ("frame_placement", "frame_jacobian", "frame_drift")
    ]
    with tempfile.TemporaryDirectory(prefix="symdyn-tree-") as tmp:
        file = Path(tmp) / "panda_dynamics.py"
        file.write_text(render_python(dyn, function_specs(dyn, names)))
        m = load_module(file)
    assert list(m.JOINTS) == res.joints and m.NV == 8
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    assert [model.names[i] for i in range(1, model.njoints)] == res.link_joints
    G = np.zeros((9, 8))
    G[:8, :8] = np.eye(8)
    G[8, 7] = 1.0  # panda_finger_joint2 = 1 * panda_finger_joint1 + 0
    viscous = np.array([float(link.friction.viscous) for link in robot.links])
    x = CHK.random_inputs(8, STATES, seed=30)
    for q, qd, qdd, tau in zip(x["q"], x["qd"], x["qdd"], x["tau"]):
        qb, vb, ab = G @ q, G @ qd, G @ qdd
        F = m.friction_terms(qd)
        assert CHK.relative_error(F, G.T @ (viscous * vb)) < TOL
        M = pin.crba(model, data, qb)
        M = G.T @ (np.triu(M) + np.triu(M, 1).T) @ G
        h = G.T @ pin.nonLinearEffects(model, data, qb, vb)
        checks = {
            "inverse_dynamics": (m.inverse_dynamics(q, qd, qdd) - F, G.T @ pin.rnea(model, data, qb, vb, ab)),
            "mass_matrix": (m.mass_matrix(q), M),
            "gravity_terms": (m.gravity_terms(q), G.T @ pin.computeGeneralizedGravity(model, data, qb)),
            "h": (m.dynamics_terms(q, qd)[1] - F, h),
            "forward_dynamics": (m.forward_dynamics(q, qd, tau)[0], np.linalg.solve(M, tau - F - h)),
            "coriolis_matrix": (m.coriolis_matrix(q, qd), G.T @ pin.computeCoriolisMatrix(model, data, qb, vb) @ G),
        }
        pin.forwardKinematics(model, data, qb, vb, np.zeros(9))
        pin.computeJointJacobians(model, data, qb)
        pin.updateFramePlacements(model, data)
        LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        for frame, link in res.frames.items():
            fid = model.getFrameId(link)
            acc = pin.getFrameClassicalAcceleration(model, data, fid, LWA)
            checks[f"placement {frame}"] = (m.frame_placement(q, frame), data.oMf[fid].homogeneous)
            checks[f"jacobian {frame}"] = (m.frame_jacobian(q, frame), pin.getFrameJacobian(model, data, fid, LWA) @ G)
            checks[f"drift {frame}"] = (m.frame_drift(q, qd, frame), np.concatenate([acc.linear, acc.angular]))
        for what, (got, want) in checks.items():
            assert CHK.relative_error(got, np.asarray(want)) < TOL, (what, CHK.relative_error(got, np.asarray(want)))
