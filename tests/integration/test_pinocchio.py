"""Generated C and numpy code against Pinocchio (issue 7, verification).

For every robot in robots/ and tests/robots/ a Pinocchio twin is built joint by joint from
the description's rows (symdyn/verify/pinocchio_twin.py, independent of symdyn's
kinematics), and every emitted function is compared with Pinocchio's algorithms at 20
seeded random states to a relative error (max |a - b| / max(1, max |b|)) of 1e-12:
tau - friction vs rnea, M vs crba (upper triangle symmetrised), G vs
computeGeneralizedGravity, the Christoffel matrix vs computeCoriolisMatrix, V vs
rnea(q, qd, 0) - G and vs Cm qd, forward dynamics vs aba (friction subtracted from tau),
forward kinematics vs the tool frame's placement, the task Jacobian vs getFrameJacobian
(LOCAL for task frame 'tool', LOCAL_WORLD_ALIGNED for 'base'; rows linear then angular).
The shipped UR5 and Panda are also compared with their URDFs loaded by Pinocchio itself,
and the PUMA 560's frame change with the Robotics Toolbox's standard-DH data.

Pinocchio (pip ``pin``, the ``verify`` extra) is optional locally: without it this module
is skipped with a reason. In CI (environment variable ``CI`` set) it is required, and every
test here fails instead.
"""

from __future__ import annotations

import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest
from support import urdf_models as UM
from support.shared import ALL_ROBOTS, c_library, generated, numpy_module, robot, robot_path, tolerance

import symdyn
from symdyn.codegen.functions import CARTESIAN, IDENTIFICATION, names
from symdyn.verify import check as CHK
from symdyn.verify import pinocchio_twin as PT

pytestmark = pytest.mark.pinocchio

if os.environ.get("CI"):
    try:
        import pinocchio as pin
    except ImportError:  # reported by the autouse fixture below, as a failure of every test
        pin = None
else:
    pin = pytest.importorskip(
        "pinocchio", reason="Pinocchio not installed (pip install pin, the 'verify' extra); CI runs these tests"
    )


@pytest.fixture(autouse=True)
def _pinocchio_required_in_ci():
    if pin is None:
        pytest.fail("Pinocchio is required in CI (pip install '.[verify]'), but `import pinocchio` failed")


STATES = 20
SEED = 7
TOL = 1e-12
#: functions compared at TOL (the registry's, but the identification ones, which Pinocchio has not);
#: the Cartesian ones (numerically composed inverses) separately
JOINT_SPACE = tuple(f for f in names(True) if f not in CARTESIAN and f not in IDENTIFICATION)


@lru_cache(maxsize=None)
def _case(name: str):
    """(robot, values, inputs, twin, references by function name) of one robot."""
    r = robot(name)
    values = CHK.check_values(r, seed=SEED)
    inputs = CHK.random_inputs(r.dof, STATES, seed=SEED)
    t = PT.twin(r, values)
    gen, _, _ = generated(name)
    known = PT.functions(
        t
    )  # Pinocchio has no regressor in symdyn's parameter order: those are checked in test_identification
    refs = {s.name: PT.reference(r, values, s.name, inputs, twin_=t) for s in gen.specs if s.name in known}
    return r, values, inputs, t, refs


def _numpy_outputs(name, r, values, inputs):
    gen, _, _ = generated(name)
    module = numpy_module(name)
    pvals = {p.name: values[p.symbol] for p in r.parameters if p.kind != "constant"} or None
    out = {}
    for spec in gen.specs:
        got = getattr(module, spec.name)(*[inputs[a.name] for a in spec.inputs], params=pvals)
        if spec.status:  # (value, ..., status)
            *got, status = got
            if not spec.name.startswith("cartesian"):
                assert np.all(np.asarray(status) == 0), spec.name
        out[spec.name] = CHK.joined(got).astype(float)
    return out


def _c_outputs(name, r, values, inputs):
    gen, _, _ = generated(name)
    lib = c_library(name)
    params = lib.params(r, values)
    out = {}
    for spec in gen.specs:
        outs, status = lib.call(spec.name, inputs, params)
        got = CHK.joined(outs)
        if not spec.name.startswith("cartesian"):
            assert np.all(status == 0), spec.name
        out[spec.name] = got
    return out


OUTPUTS = {"numpy": _numpy_outputs, "c": _c_outputs}


@pytest.mark.parametrize("target", sorted(OUTPUTS))
@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_generated_code_matches_pinocchio(name, target):
    r, values, inputs, t, refs = _case(name)
    got = OUTPUTS[target](name, r, values, inputs)
    checked = [f for f in JOINT_SPACE if f in got]
    assert {
        "inverse_dynamics",
        "mass_matrix",
        "gravity_terms",
        "coriolis_matrix",
        "velocity_terms",
        "forward_dynamics",
        "forward_kinematics",
        "inverse_dynamics_derivatives",
        "forward_dynamics_derivatives",
    } <= set(checked)
    assert ("jacobian" in checked) == (r.task is not None)
    errors = {f: CHK.relative_error(got[f].reshape(refs[f].shape), refs[f]) for f in checked}
    # V also against Pinocchio's Christoffel matrix times qd
    cm_qd = np.einsum("kij,kj->ki", refs["coriolis_matrix"], inputs["qd"])
    errors["velocity_terms = Cm qd"] = CHK.relative_error(got["velocity_terms"].reshape(cm_qd.shape), cm_qd)
    # ∂q̈/∂x = −M⁻¹ ∂τ/∂x carries M's condition number (1e-12 would fail the Stanford arm's M⁻¹ by rounding alone):
    # the forward-dynamics derivatives are held to the 1e-10
    bad = {
        f: e
        for f, e in errors.items()
        if not e <= tolerance(name, 1e-10 if f == "forward_dynamics_derivatives" else TOL)
    }
    assert not bad, f"{name} ({target}) differs from Pinocchio: " + ", ".join(f"{f} {e:.3g}" for f, e in bad.items())


@pytest.mark.parametrize("name", [n for n in ALL_ROBOTS if robot(n).task is not None])
def test_cartesian_functions_match_pinocchio(name):
    """Mx, Vx, Gx, Bx, Cx composed from Pinocchio's M, V, G, J and J̇ (6.99, 6.105). Both
    sides solve with J, so each state is held to 1e-12 times the condition number of J
    there (the first-order error bound of a linear solve; observed: below 1e-14 cond)."""
    r, values, inputs, t, refs = _case(name)
    cond = np.array([np.linalg.cond(j) for j in refs["jacobian"]])
    tol = TOL * np.maximum(1.0, cond)
    for target, outputs in OUTPUTS.items():
        got = outputs(name, r, values, inputs)
        for f in CARTESIAN:
            ref = refs[f]
            mine = got[f].reshape(ref.shape)
            errors = np.array([CHK.relative_error(mine[k], ref[k]) for k in range(STATES)])
            k = int(np.argmax(errors / tol))
            assert errors[k] <= tol[k], f"{name} ({target}) {f}: {errors[k]:.3g} at cond(J) = {cond[k]:.3g}"


# -- the twin itself ------------------------------------------------------------------------------


def test_twin_matches_the_numeric_newton_euler():
    """The twin and symdyn's independent numeric Newton-Euler agree (both conventions, a
    prismatic joint, friction, a tool)."""
    for name in (
        "spatial_4dof",
        "spatial_3dof_std",
        "stanford_arm",
    ):  # (no code is built: the twin and the references only)
        r = robot(name)
        values = CHK.check_values(r, seed=SEED)
        inputs = CHK.random_inputs(r.dof, STATES, seed=SEED)
        t = PT.twin(r, values)
        for f in ("inverse_dynamics", "mass_matrix", "forward_kinematics"):
            got = PT.reference(r, values, f, inputs, twin_=t)
            assert CHK.relative_error(got, CHK.reference(r, values, f, inputs)) <= TOL, (name, f)


def test_twin_layout():
    r = robot("stanford_arm")
    t = PT.twin(r)
    m = t.model
    assert m.nq == m.nv == 6 and m.njoints == 7
    assert [j.shortname() for j in m.joints[1:]] == [
        "JointModelRZ",
        "JointModelRZ",
        "JointModelPZ",
        "JointModelRZ",
        "JointModelRZ",
        "JointModelRZ",
    ]
    assert m.frames[t.tool].name == PT.TOOL_FRAME and m.frames[t.tool].type == pin.FrameType.OP_FRAME
    assert np.allclose(m.gravity.linear, [0, 0, -9.81])
    assert abs(sum(Y.mass for Y in m.inertias) - 20.77) < 1e-12
    # standard DH: frame {6} is joint frame {6'} itself (a_6 = alpha_6 = 0), the tool 0.263 further along z
    assert np.allclose(m.frames[t.tool].placement.translation, [0, 0, 0.263])


def test_module_imports_without_pinocchio():
    code = (
        "import sys; sys.modules['pinocchio'] = None\n"  # `import pinocchio` now raises ImportError
        "import symdyn, symdyn.verify.pinocchio_twin as PT\n"
        "try:\n    PT.twin(symdyn.load_robot(sys.argv[1]))\nexcept ImportError as e:\n    print(e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(robot_path("one_link"))], capture_output=True, text=True, check=True
    )
    assert "needs Pinocchio" in out.stdout


# -- URDF models loaded by Pinocchio directly -----------------------------------------------------


def _urdf_or_skip(loader):
    try:
        return loader()
    except FileNotFoundError as exc:
        if os.environ.get("CI"):
            pytest.fail(f"example-robot-data is required in CI: {exc}")
        pytest.skip(f"example-robot-data not installed: {exc}")


URDF_CASES = {
    # robot: (URDF model loader, tool frame in the URDF, tolerance, why)
    "ur5_dh": (
        lambda: UM.ur5_urdf_model(exact_right_angles=True),
        "tool0",
        TOL,
        "URDF rpy snapped to exact multiples of pi/2",
    ),
    "ur5_dh raw": (
        UM.ur5_urdf_model,
        "tool0",
        1e-9,
        "the URDF writes pi/2 as 1.57079632679 (4.9e-12 short): differences ~1e-10",
    ),
    "panda": (UM.panda_arm_urdf_model, "panda_link8", TOL, "URDF without the Franka Hand"),
    # the importer's ur5.yaml (URDF joint frames; its last frame is wrist_3_link): it keeps the
    # URDF's 1.57079632679, which the derivation takes as pi/2 (structure recovery)
    "ur5": (
        lambda: UM.ur5_urdf_model(exact_right_angles=True),
        "wrist_3_link",
        TOL,
        "URDF rpy snapped to pi/2, as the derivation does",
    ),
    "ur5 raw": (
        UM.ur5_urdf_model,
        "wrist_3_link",
        1e-10,
        "the URDF's own 1.57079632679 (4.9e-12 short of pi/2): differences ~1e-11",
    ),
}
URDF_CASES = {k: v for k, v in URDF_CASES.items() if k.split()[0] in ALL_ROBOTS}


@pytest.mark.parametrize("case", sorted(URDF_CASES))
def test_shipped_robot_matches_its_urdf(case):
    """ur5_dh (UR's DH table, inertias re-expressed), panda (Franka's DH table) and the
    imported ur5 against example-robot-data's URDFs as Pinocchio loads them: same q, same
    {0}, same tool frame."""
    name = case.split()[0]
    loader, tool, tol, why = URDF_CASES[case]
    model = _urdf_or_skip(loader)
    r, values, inputs, _, _ = _case(name)
    assert model.nv == r.dof
    t = PT.PinocchioTwin.from_model(model, tool, r, values)
    refs = {f: PT.reference(r, values, f, inputs, twin_=t) for f in JOINT_SPACE if f in PT.functions(t)}
    for target, outputs in OUTPUTS.items():
        got = outputs(name, r, values, inputs)
        errors = {f: CHK.relative_error(got[f].reshape(refs[f].shape), refs[f]) for f in refs if f in got}
        bad = {f: e for f, e in errors.items() if not e <= tol}
        assert not bad, f"{case} ({target}, {why}): " + ", ".join(f"{f} {e:.3g}" for f, e in bad.items())


# -- PUMA 560: Craig's frames against the Robotics Toolbox's standard-DH data ----------------------

# Corke, Robotics Toolbox for Python, models/DH/Puma560.py (standard DH, Paul's frames):
# (d, a, alpha) per link, centre of mass r in the standard-DH link frame, (Ixx, Iyy, Izz)
# about it (products 0), mass. Link 1: a nominal 1 g and Ixx = Izz = Iyy/2 as in
# robots/puma560.yaml; link 3: Iyy = 0.066 (AKB) instead of 0.086, as there.
PUMA_RTB = [
    (0.0, 0.0, "pi/2", [0, 0, 0], (0.175, 0.35, 0.175), 0.001),
    (0.0, 0.4318, "0", [-0.3638, 0.006, 0.2275], (0.13, 0.524, 0.539), 17.4),
    (0.15005, 0.0203, "-pi/2", [-0.0203, -0.0141, 0.070], (0.066, 0.066, 0.0125), 4.8),
    (0.4318, 0.0, "pi/2", [0, 0.019, 0], (1.8e-3, 1.3e-3, 1.8e-3), 0.82),
    (0.0, 0.0, "-pi/2", [0, 0, 0], (0.3e-3, 0.4e-3, 0.3e-3), 0.34),
    (0.0, 0.0, "0", [0, 0, 0.032], (0.15e-3, 0.15e-3, 0.04e-3), 0.09),
]


def test_puma560_agrees_with_the_toolbox_standard_dh_model():
    """q_RTB = q - (0, pi, 0, 0, 0, 0); the Toolbox's base frame is Craig's {0} turned by pi
    about Z_0 (gravity is along that axis, so the joint-space dynamics are unchanged)."""
    rtb = symdyn.load_robot(
        {
            "symdyn": 1,
            "name": "puma560_rtb",
            "convention": "standard_dh",
            "gravity": [0, 0, -9.81],
            "links": [
                {
                    "joint": "revolute",
                    "d": d,
                    "a": a,
                    "alpha": al,
                    "mass": m,
                    "com": c,
                    "inertia": {"ixx": I[0], "iyy": I[1], "izz": I[2]},
                }
                for d, a, al, c, I, m in PUMA_RTB
            ],
        }
    )
    t = PT.twin(rtb)
    r, values, inputs, _, _ = _case("puma560")
    shifted = dict(inputs, q=inputs["q"] - np.array([0, np.pi, 0, 0, 0, 0]))
    turn = np.diag([-1.0, -1.0, 1.0, 1.0])
    got = _numpy_outputs("puma560", r, values, inputs)
    for f in ("inverse_dynamics", "mass_matrix", "gravity_terms", "coriolis_matrix", "forward_kinematics"):
        ref = PT.reference(rtb, {}, f, shifted, twin_=t)
        mine = got[f].reshape(ref.shape)
        if f == "forward_kinematics":  # wrist frame {6} is the same frame; bases differ by the turn
            mine = turn @ mine
        assert CHK.relative_error(mine, ref) <= TOL, f
