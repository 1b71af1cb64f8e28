"""Structure recovery (symdyn/kinematics/structure.py) and joint frames (symdyn/kinematics/reframe.py).

Numbers that stand for right angles are taken as exact (-1.5707963267948966, URDF's
1.57079632679), axis components within the tolerance of 0 too (a lone remaining one made ±1), rotations within it of a
signed permutation too; each change is recorded and reported. URDF chains are also tried in
modified-DH frames on the common normals and the cheaper frames are kept. Every variant must
give the same dynamics as the description's own numbers, to the size of the changes.
"""

import copy
import math

import numpy as np
import pytest
import sympy as sp
from support import urdf_models as UM
from support.arms import PUMA, _doubled
from support.shared import rel_err

import symdyn
from symdyn.codegen.spec import function_specs
from symdyn.evaluate import evaluate_matrix
from symdyn.kinematics.frames import chain_of
from symdyn.kinematics.reframe import modified_dh_frames
from symdyn.symbols import TIP_FORCE, TIP_MOMENT
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain

CORE = ("inverse_dynamics", "mass_matrix", "gravity_terms")


def _ops(dyn, names=CORE) -> dict:
    return {s.name: (s.ops().mul, s.ops().add) for s in function_specs(dyn, names=list(names))}


def _tau_error(dyn, robot, count=8, seed=4) -> float:
    """Largest relative difference of dyn.tau from the numeric Newton-Euler on the description's own numbers."""
    values = CHK.check_values(robot, seed=seed)
    x = CHK.random_inputs(robot.dof, count, seed=seed)
    bind = dict(values)
    for syms, key in ((dyn.q, "q"), (dyn.qd, "qd"), (dyn.qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = x[key][:, i]
    bind.update({s: np.zeros(count) for s in TIP_FORCE + TIP_MOMENT})
    got = evaluate_matrix(dyn.working.raw.rigid_tau + dyn.working.raw.F, bind, temporaries=dyn.temporaries)[..., 0]
    chain = numeric_chain(robot, values)
    want = np.array([NE.inverse_dynamics(chain, a, b, c) for a, b, c in zip(x["q"], x["qd"], x["qdd"])])
    return rel_err(got, want)


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
def test_doubles_near_pi_over_2_cost_what_exact_angles_cost():
    exact, doubled = symdyn.load_robot(PUMA), symdyn.load_robot(_doubled(PUMA))
    assert doubled.links[1].dh.alpha == sp.Rational("-1.5707963267948966")
    de, dd = symdyn.derive(exact, cartesian=False), symdyn.derive(doubled, cartesian=False)
    assert [s.where for s in dd.structure.snaps] == [
        "links[1].alpha",
        "links[3].alpha",
        "links[4].alpha",
        "links[5].alpha",
        "tool.theta",
    ]
    assert dd.structure.largest < 1e-16 and not de.structure.snaps
    assert dd.chain.frames == de.chain.frames and dd.chain.tool == de.chain.tool  # the same chain, exactly
    assert _ops(dd) == _ops(de)
    raw = symdyn.derive(doubled, cartesian=False, tolerance=0)
    assert not raw.structure.snaps
    slow, fast = _ops(raw), _ops(dd)
    assert all(slow[k][0] > fast[k][0] for k in CORE), (slow, fast)
    assert _tau_error(dd, doubled) < 1e-14 and _tau_error(raw, doubled) < 1e-14


def test_urdf_right_angles_axes_and_rotations_are_made_exact():
    doc = {
        "symdyn": 1,
        "name": "u",
        "convention": "urdf",
        "gravity": [0, 0, "-g"],
        "parameters": {"g": 9.81},
        "links": [
            {
                "joint": "revolute",
                "origin": {"xyz": [0, 0, 0.3], "rpy": [0, 0, 1.57079632679]},
                "axis": [1e-12, 0, 1],
                "mass": 2,
                "com": [0.01, 0.02, 0.1],
                "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": 0.01, "ixy": 0.001},
            },
            {
                "joint": "revolute",
                "origin": {"xyz": [0.05, 0.1, 0], "rpy": [0.3, 1.5707963267948966, 0.3]},
                "axis": [0, -1, 0],
                "mass": 1,
                "com": [0.2, 0, 0.01],
                "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.02},
            },
            {
                "joint": "prismatic",
                "origin": {"xyz": [0.3, 0, 0], "rpy": [-1.57079632679, 0, 0]},
                "axis": [0, 0.6, 0.8],
                "mass": 0.5,
                "com": [0, 0, 0.05],
                "inertia": {"ixx": 0.001, "iyy": 0.001, "izz": 0.002},
            },
        ],
    }
    r = symdyn.load_robot(doc)
    chain = chain_of(r)
    where = {s.where: s for s in chain.structure.snaps}
    assert where["links[0].origin.rpy[2]"].change == pytest.approx(abs(1.57079632679 - math.pi / 2), rel=1e-6)
    assert where["links[0].axis[0]"].exact == 0
    # (0.3, pi/2, 0.3) is at gimbal lock: Rz(0.3) Ry(pi/2) Rx(0.3) = Ry(pi/2), a permutation
    assert "links[1].origin.rpy" in where and where["links[1].origin.rpy"].change < 1e-15
    R = sp.Matrix(chain.frames[1].pre)[:3, :3]
    assert all(e in (0, 1, -1) for e in R)
    assert chain.structure.largest == pytest.approx(4.9e-12, rel=0.01)
    assert chain_of(r, tolerance=0).structure.snaps == ()
    d = symdyn.derive(r, cartesian=False)
    assert _tau_error(d, r) < 1e-10
    assert d.structure.as_dict()["exact"] == len(chain.structure.snaps)


def test_an_axis_tilted_off_z_by_more_than_the_tolerance_keeps_its_tilt():
    # [0, 1e-5, 0.99999]: z is within 1e-9 of 1 once normalised, but the 1e-5 tilt is real;
    # snapping z alone to 1 read the axis as Z (a fuzz-found 1.7e-6 error in tau)
    doc = {
        "symdyn": 1,
        "name": "tilt",
        "convention": "urdf",
        "gravity": [0.3, 0, -9.81],
        "links": [
            {
                "joint": "revolute",
                "origin": {"xyz": [0, 0, 0.3], "rpy": [0.2, 0, 0]},
                "axis": [0, 1e-5, 0.99999],
                "mass": 2,
                "com": [0.1, 0.02, 0.1],
                "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": 0.01, "ixy": 0.001},
            },
            {
                "joint": "prismatic",
                "origin": {"xyz": [0.05, 0.1, 0], "rpy": [0.3, 0.1, 0]},
                "axis": [3e-5, 0, -1],
                "mass": 1,
                "com": [0.2, 0, 0.01],
                "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.02},
            },
            {
                "joint": "revolute",
                "origin": {"xyz": [0.3, 0, 0], "rpy": [0, 0, 0]},
                "axis": [1e-12, 1, 1e-11],
                "mass": 0.5,
                "com": [0, 0.1, 0.05],
                "inertia": {"ixx": 0.001, "iyy": 0.001, "izz": 0.002},
            },
        ],
    }
    r = symdyn.load_robot(doc)
    where = {s.where: s for s in chain_of(r).structure.snaps}
    assert "links[0].axis[2]" not in where and "links[1].axis[2]" not in where
    assert where["links[2].axis[0]"].exact == 0 and where["links[2].axis[2]"].exact == 0
    d = symdyn.derive(r, cartesian=False)
    assert _tau_error(d, r) < 1e-12


def test_an_angle_just_outside_the_tolerance_warns_and_stays():
    doc = copy.deepcopy(PUMA)
    doc["links"][1]["alpha"] = -1.5708
    r = symdyn.load_robot(doc)
    assert [str(w) for w in r.warnings] == [
        "<dict>: links[1].alpha: warning: angle -1.5708 is 3.7e-06 rad from -pi/2 (angles within 1e-10 rad of a "
        "multiple of pi/2 are taken as exact): write -pi/2 if that is meant, or take them as exact with "
        "'tolerance: 1e-5' in the description (import-urdf --tolerance 1e-5 writes it) or --tolerance 1e-5 on "
        "derive, check, count and latex"
    ]
    assert not chain_of(r).structure.snaps
    looser = chain_of(r, tolerance=1e-5).structure
    assert [s.where for s in looser.snaps] == ["links[1].alpha"] and looser.largest == pytest.approx(3.67e-6, rel=1e-2)
    with pytest.raises(symdyn.SymdynError, match=r"tolerance: must be a number in \[0, 0.1\)"):
        symdyn.derive(r, tolerance=0.5)


def _awkward_urdf(rng):
    """A 5-joint URDF chain whose link frames sit anywhere on the joint axes: turned about them
    and slid along them, with offsets along parallel axes, as CAD exports place them."""
    links = []
    rpys = [[0, 0, 0.4], [-math.pi / 2, 0, 0.7], [0, 0, -1.1], [math.pi / 2, 0, 0.25], [-math.pi / 2, 0.0, 2.0]]
    xyzs = [[0, 0, 0.3], [0.02, 0.12, 0.05], [0.4, 0.03, -0.11], [0.05, 0.3, 0.02], [0.0, 0.01, 0.2]]
    for k in range(5):
        A = rng.normal(size=(3, 3))
        I = A @ A.T * 0.01 + np.eye(3) * 0.01
        links.append(
            {
                "joint": "revolute",
                "origin": {"xyz": xyzs[k], "rpy": rpys[k]},
                "axis": [0, 0, 1],
                "mass": float(rng.uniform(0.5, 3)),
                "com": [float(c) for c in rng.uniform(-0.1, 0.1, 3)],
                "inertia": {
                    "ixx": float(I[0, 0]),
                    "iyy": float(I[1, 1]),
                    "izz": float(I[2, 2]),
                    "ixy": float(I[0, 1]),
                    "ixz": float(I[0, 2]),
                    "iyz": float(I[1, 2]),
                },
            }
        )
    return {
        "symdyn": 1,
        "name": "awkward",
        "convention": "urdf",
        "gravity": [0, 0, "-g"],
        "parameters": {"g": 9.81},
        "links": links,
        "tool": {"xyz": [0.1, 0, 0.05], "rpy": [0, 0.3, 0]},
    }


def test_modified_dh_frames_give_the_same_dynamics():
    r = symdyn.load_robot(_awkward_urdf(np.random.default_rng(2)))
    chain = chain_of(r)
    mdh = modified_dh_frames(chain, 1e-9)
    assert mdh.placement == "modified_dh"
    for f in mdh.frames[1:]:  # every step is Rx(alpha) Tx(a): no y or z offset, rotation about X only
        pre = sp.Matrix(f.pre)
        assert pre[1, 3] == 0 and pre[2, 3] == 0 and pre[0, 1] == 0 and pre[0, 2] == 0 and pre[0, 0] == 1
    q = symdyn.symbols.joint_symbols(r.dof)[0]
    vals = dict(zip(q, np.random.default_rng(0).uniform(-2, 2, r.dof)))
    for T1, T2, f1, f2 in zip(chain.joint_transforms(), mdh.joint_transforms(), chain.frames, mdh.frames):
        A = np.array((T1 * sp.Matrix(f1.post)).xreplace(vals).evalf(30).tolist(), float)
        B = np.array((T2 * sp.Matrix(f2.post)).xreplace(vals).evalf(30).tolist(), float)
        assert np.abs(A - B).max() < 1e-14  # the link frames themselves do not move
    costs = {}
    for frames in ("description", "modified_dh", "auto"):
        d = symdyn.derive(r, cartesian=False, frames=frames)
        assert _tau_error(d, r) < 1e-13, frames
        costs[frames] = sum(sum(v) for v in _ops(d).values())
        assert d.joint_frames == ("modified_dh" if frames == "modified_dh" else d.joint_frames)
    assert costs["auto"] == min(costs["description"], costs["modified_dh"])
    assert costs["modified_dh"] < costs["description"]  # these CAD frames cost more than DH frames


def test_modified_dh_frames_need_numeric_geometry():
    doc = copy.deepcopy(_awkward_urdf(np.random.default_rng(2)))
    doc["parameters"]["h"] = {"value": 0.3, "runtime": True}
    doc["links"][0]["origin"]["xyz"][2] = "h"
    doc["links"][1]["origin"]["xyz"][2] = "h"
    r = symdyn.load_robot(doc)
    assert modified_dh_frames(chain_of(r), 1e-9) is None
    assert symdyn.derive(r, cartesian=False).joint_frames == "description"


@pytest.mark.slow  # two 7-dof derivations (panda is a robot of the slow profile)
def test_panda_from_its_urdf_costs_what_the_dh_panda_costs():
    """Issue 15's target: panda.urdf --tip panda_link8 --drop panda_hand within 1.05x of robots/panda.yaml."""
    pytest.importorskip("pinocchio")
    from support.shared import ROOT

    urdf = UM.example_robot("panda_arm")[0]
    assert urdf.dof == 7 and sum(float(link.mass) for link in urdf.links) == pytest.approx(16.0621, abs=1e-4)
    dh = symdyn.load_robot(ROOT / "robots" / "panda.yaml")
    a, b = _ops(symdyn.derive(urdf, cartesian=False)), _ops(symdyn.derive(dh, cartesian=False))
    for name in CORE:
        assert a[name][0] <= 1.05 * b[name][0] and a[name][1] <= 1.05 * b[name][1], (name, a, b)
