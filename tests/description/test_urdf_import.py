"""URDF import: chains, merged fixed joints, carried-over data, errors; convention urdf."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest
import yaml
from support.shared import ROOT

import symdyn
from symdyn.importers.urdf import import_urdf
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values

INERTIAL = (
    '<inertial><origin xyz="{c}" rpy="{r}"/><mass value="{m}"/>'
    '<inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>'
)


def urdf(tmp_path, body: str, name="arm"):
    path = tmp_path / f"{name}.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n{textwrap.dedent(body)}\n</robot>\n')
    return path


# Here and in the URDF strings below, a backslash ending a line joins it to the next (no newline in the text).
ARM = f"""
<link name="world"/>
<link name="base">{INERTIAL.format(c="0 0 0.05", r="0 0 0", m=5, i=0.1)}</link>
<link name="l1">{INERTIAL.format(c="0 0 0.1", r="0 0 0", m=2, i=0.02)}</link>
<link name="l2">{INERTIAL.format(c="0.15 0 0", r="0.3 0.2 0.1", m=1.5, i=0.01)}</link>
<link name="bracket">{INERTIAL.format(c="0.02 0 0", r="0 0 0", m=0.5, i=0.001)}</link>
<link name="l3">{INERTIAL.format(c="0.05 0 0", r="0 0 0", m=0.7, i=0.003)}</link>
<link name="camera">{INERTIAL.format(c="0 0.01 0", r="0 0 0", m=0.2, i=0.0005)}</link>
<link name="flange"/>
<joint name="fix_base" type="fixed"><parent link="world"/><child link="base"/><origin xyz="0 0 0.1"/></joint>
<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
  <dynamics damping="0.5" friction="0.2"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>\
<origin xyz="0 0.05 0.2" rpy="1.5707963267948966 0 0"/><axis xyz="0 -1 0"/>
  <limit lower="-2" upper="2" velocity="3" effort="50"/></joint>
<joint name="fix_bracket" type="fixed"><parent link="l2"/><child link="bracket"/>\
<origin xyz="0.3 0 0" rpy="0 0.5 0"/></joint>
<joint name="j3" type="prismatic"><parent link="bracket"/><child link="l3"/><origin xyz="0.05 0 0"/><axis xyz="1 0 0"/>
  <limit lower="0" upper="0.2" velocity="1" effort="100"/></joint>
<joint name="fix_cam" type="fixed"><parent link="l3"/><child link="camera"/><origin xyz="0 0 0.03"/></joint>
<joint name="fix_flange" type="fixed"><parent link="l3"/><child link="flange"/>\
<origin xyz="0.1 0 0" rpy="0 0 0.2"/></joint>
"""


def test_import_merges_fixed_joints_and_carries_data(tmp_path):
    text, warnings = import_urdf(urdf(tmp_path, ARM), tip="flange")
    assert warnings == []
    doc = yaml.safe_load(text)
    r = symdyn.load_robot(text)
    assert r.convention == "urdf" and r.dof == 3 and r.joint_types == ("revolute", "revolute", "prismatic")
    assert doc["links"][0]["origin"]["xyz"] == [0, 0, 0.30000000000000004] or doc["links"][0]["origin"]["xyz"][
        2
    ] == pytest.approx(0.3)
    assert doc["links"][0]["friction"] == {"viscous": 0.5, "coulomb": 0.2}
    assert doc["links"][1]["limits"] == {"lower": -2, "upper": 2, "velocity": 3, "effort": 50}
    assert "limits" not in doc["links"][0]  # continuous: no position limits
    assert doc["links"][1]["mass"] == pytest.approx(2.0)  # l2 + bracket
    assert doc["links"][2]["mass"] == pytest.approx(0.9)  # l3 + camera
    assert r.tool is not None
    assert r.links[1].limits.upper == 2


def _pin_or_skip():
    try:
        import pinocchio as pin
    except ImportError:
        import os

        if os.environ.get("CI"):
            pytest.fail("pinocchio is required in CI")
        pytest.skip("pinocchio not installed (pip install '.[verify]')")
    return pin


def test_imported_arm_matches_pinocchio_on_the_urdf(tmp_path):
    pin = _pin_or_skip()
    path = urdf(
        tmp_path,
        ARM.replace('type="continuous"', 'type="revolute"').replace(
            "<dynamics damping", '<limit lower="-3" upper="3" velocity="1" effort="1"/><dynamics damping'
        ),
    )  # pinocchio's continuous joints use (cos, sin)
    text, _ = import_urdf(path, tip="flange")
    r = symdyn.load_robot(text)
    chain = numeric_chain(r, parameter_values(r))
    model = pin.buildModelFromUrdf(str(path))
    model.gravity.linear = np.array([0, 0, -9.81])
    data = model.createData()
    rng = np.random.default_rng(0)
    for _ in range(10):
        q, v, a = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        friction = np.array([0.5 * v[0] + 0.2 * np.sign(v[0]), 0, 0])
        np.testing.assert_allclose(
            NE.inverse_dynamics(chain, q, v, a), pin.rnea(model, data, q, v, a) + friction, rtol=1e-12, atol=1e-12
        )
        np.testing.assert_allclose(NE.mass_matrix(chain, q), _sym(pin.crba(model, data, q)), rtol=1e-12, atol=1e-12)
        fid = model.getFrameId("flange")
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(NE.tool_transform(chain, q), data.oMf[fid].homogeneous, atol=1e-12)


def _sym(M):
    return np.triu(M) + np.triu(M, 1).T


@pytest.mark.parametrize(
    "body, fragment",
    [
        (
            f'<link name="a">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link>'
            f'<link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link>'
            '<link name="c">' + INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1) + "</link>"
            '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>'
            '<joint name="j2" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/></joint>',
            (
                "the chain branches (ends: b, c): choose one end with --tip LINK, or import the whole tree with --tree "
                "(--list shows it)"
            ),
        ),
        (
            (
                '<link name="a"/><link name="b"/><joint name="j" type="floating"><parent link="a"/>'
                '<child link="b"/></joint>'
            ),
            "no moving (revolute, continuous or prismatic) joint below link 'a'",
        ),
        (
            '<link name="a"/><link name="b"/><joint name="j" type="ball"><parent link="a"/><child link="b"/></joint>',
            (
                "joint 'j': unknown joint type 'ball' (URDF joint types: revolute, continuous, prismatic, fixed, "
                "floating, planar)"
            ),
        ),
        (
            '<link name="a"/><link name="b"/><link name="c"/><joint name="j" type="revolute"><parent link="a"/>'
            '<child link="b"/></joint><joint name="j" type="revolute"><parent link="b"/><child link="c"/></joint>',
            "joint 'j': defined twice (joint names must be unique)",
        ),
        (
            '<link name="a"/><link name="b"/><joint type="revolute"><parent link="a"/><child link="b"/></joint>',
            "joint: a <joint> without a name",
        ),
        (
            '<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
            '<child link="b"/></joint><joint name="k" type="revolute"><parent link="b"/><child link="a"/></joint>',
            "no root link: every link has a parent (a cycle)",
        ),
        (
            '<link name="a"/>'
            '<link name="b"><inertial><mass value="-1"/><inertia ixx="1" iyy="1" izz="1"/></inertial></link>'
            '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>',
            "link 'b' inertial mass: must not be negative, got -1",
        ),
        (
            f'<link name="a"/><link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link>'
            '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 zero 0"/>'
            '<axis xyz="0 0 1"/></joint>',
            "joint 'j' origin: xyz: malformed number in '0 zero 0'",
        ),
        (
            f'<link name="a"/><link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link>'
            '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/></joint>'
            '<joint name="j2" type="revolute"><parent link="b"/><child link="b"/></joint>',
            "two parent joints (a closed loop)",
        ),
    ],
)
def test_import_errors(tmp_path, body, fragment):
    with pytest.raises(symdyn.SymdynError) as info:
        import_urdf(urdf(tmp_path, body))
    assert fragment in str(info.value) and str(tmp_path) in str(info.value)


def test_symbolic_import(tmp_path):
    text, _ = import_urdf(urdf(tmp_path, ARM), tip="flange", symbolic=True)
    r = symdyn.load_robot(text)
    kinds = {p.name: p.kind for p in r.parameters}
    assert kinds["m1"] == "symbolic" and kinds["Izz3"] == "symbolic" and kinds["cx2"] == "symbolic"
    assert r.links[0].mass == r.symbol("m1")


def test_cli_import_validate_derive(tmp_path):
    path = urdf(tmp_path, ARM)
    out = tmp_path / "arm.yaml"
    for args in (
        ["import-urdf", str(path), "--tip", "flange", "-o", str(out)],
        ["validate", "--strict", str(out)],
        ["derive", str(out), "-o", str(tmp_path / "gen"), "--quiet"],
    ):
        proc = subprocess.run([sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT)
        assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "gen" / "arm" / "arm_dynamics.h").exists()


def test_urdf_convention_errors():
    base = {
        "symdyn": 1,
        "name": "u",
        "convention": "urdf",
        "links": [{"joint": "revolute", "mass": 1, "axis": [0, 0, 0]}],
    }
    with pytest.raises(symdyn.SymdynError, match=r"links\[0\].axis: joint axis must not be zero"):
        symdyn.load_robot(base)
    with pytest.raises(
        symdyn.SymdynError,
        match=r"links\[0\].alpha: unknown key 'alpha': convention urdf places joints with origin and axis",
    ):
        symdyn.load_robot({**base, "links": [{"joint": "revolute", "mass": 1, "alpha": 0}]})
    with pytest.raises(symdyn.SymdynError, match=r"links\[0\].origin: unknown key 'origin': only convention urdf"):
        symdyn.load_robot(
            {**base, "convention": "modified_dh", "links": [{"joint": "revolute", "mass": 1, "origin": {}}]}
        )
    r = symdyn.load_robot({**base, "links": [{"joint": "revolute", "mass": 1, "axis": [0, 3, 4]}]})
    assert [float(a) for a in r.links[0].axis] == [0, 0.6, 0.8]


@pytest.mark.slow  # two 6-dof derivations of the slow profile's robots (SLOW_ROBOTS)
def test_ur5_from_urdf_agrees_with_ur5_dh():
    from support.shared import numpy_module
    from support.shared import robot as load

    if not (ROOT / "robots" / "ur5_dh.yaml").exists():
        pytest.skip("ur5_dh.yaml not shipped")
    a, b = numpy_module("ur5"), numpy_module("ur5_dh")
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-3, 3, (20, 6)), rng.uniform(-2, 2, (20, 6)), rng.uniform(-2, 2, (20, 6))
    np.testing.assert_allclose(a.inverse_dynamics(q, qd, qdd), b.inverse_dynamics(q, qd, qdd), rtol=1e-10, atol=1e-10)
    # the URDF writes pi/2 as 1.57079632679 (4.9e-12 short), the DH table has it exact
    np.testing.assert_allclose(a.mass_matrix(q), b.mass_matrix(q), rtol=1e-10, atol=1e-10)
    assert load("ur5").convention == "urdf" and load("ur5_dh").convention == "standard_dh"


# -- the whole robot: locked joints, merged bodies, tilted bases, massless links ----------------

GRIPPER = f"""
<link name="world"/>
<link name="torso">{INERTIAL.format(c="0 0 0.2", r="0 0 0", m=10, i=0.5)}</link>
<link name="chest">{INERTIAL.format(c="0 0 0.1", r="0 0 0", m=4, i=0.1)}</link>
<link name="head">{INERTIAL.format(c="0 0 0.1", r="0 0 0", m=2, i=0.01)}</link>
<link name="virtual"/>
<link name="upper">{INERTIAL.format(c="0.15 0 0", r="0 0 0", m=1.5, i=0.01)}</link>
<link name="fore">{INERTIAL.format(c="0.1 0.01 0", r="0.1 0 0", m=1.0, i=0.005)}</link>
<link name="sensor">{INERTIAL.format(c="0 0 0.01", r="0 0 0", m=0.2, i=0.0001)}</link>
<link name="palm">{INERTIAL.format(c="0 0 0.03", r="0 0 0", m=0.4, i=0.0005)}</link>
<link name="finger_l">{INERTIAL.format(c="0 0.01 0.02", r="0 0 0", m=0.05, i=0.00001)}</link>
<link name="finger_r">{INERTIAL.format(c="0 -0.01 0.02", r="0 0 0", m=0.05, i=0.00001)}</link>
<link name="camera">{INERTIAL.format(c="0 0 0", r="0 0 0", m=0.3, i=0.0002)}</link>
<joint name="float" type="floating"><parent link="world"/><child link="torso"/></joint>
<joint name="waist" type="revolute"><parent link="torso"/><child link="chest"/><origin xyz="0 0 0.4" rpy="0 0.2 0"/>\
<axis xyz="0 1 0"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="neck" type="revolute"><parent link="chest"/><child link="head"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>\
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="shoulder_z" type="revolute"><parent link="chest"/><child link="virtual"/>\
<origin xyz="0 0.2 0.2" rpy="1.2 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="shoulder_x" type="revolute"><parent link="virtual"/><child link="upper"/><axis xyz="1 0 0"/>\
<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.3 0 0" rpy="0 0 0.3"/>\
<axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="ft" type="fixed"><parent link="fore"/><child link="sensor"/>\
<origin xyz="0.25 0 0" rpy="0 1.5707963267948966 0"/></joint>
<joint name="wrist" type="fixed"><parent link="sensor"/><child link="palm"/><origin xyz="0 0 0.02"/></joint>
<joint name="grip" type="prismatic"><parent link="palm"/><child link="finger_l"/><origin xyz="0 0 0.06"/>\
<axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
<joint name="grip_mimic" type="prismatic"><parent link="palm"/><child link="finger_r"/><origin xyz="0 0 0.06"/>\
<axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/>
  <mimic joint="grip" multiplier="1" offset="0"/></joint>
<joint name="cam" type="fixed"><parent link="chest"/><child link="camera"/><origin xyz="0.1 0 0.3"/></joint>
"""


def _reduced_pinocchio(path, chain_joints, locked):
    """Pinocchio's model of the URDF with every joint but the chain's locked (buildReducedModel)."""
    pin = _pin_or_skip()
    model = pin.buildModelFromUrdf(str(path))
    q = pin.neutral(model)
    lock = []
    for jid in range(1, model.njoints):
        name = model.names[jid]
        if name in chain_joints:
            continue
        lock.append(jid)
        if name in locked and model.joints[jid].nq == 1:
            q[model.joints[jid].idx_q] = locked[name]
    return pin.buildReducedModel(model, lock, q)


def test_whole_robot_import_locks_merges_and_tilts_gravity(tmp_path):
    from symdyn.importers.urdf import read_urdf

    path = urdf(tmp_path, GRIPPER, "body")
    res = read_urdf(path, base="chest", tip="sensor", lock={"waist": 0.3, "grip": 0.02})
    assert res.joints == ["shoulder_z", "shoulder_x", "elbow"]
    assert res.locked == {"grip": 0.02, "grip_mimic": 0.02, "neck": 0.0}
    assert res.merged == {"sensor": "fore", "palm": "fore", "finger_l": "fore", "finger_r": "fore"}
    assert res.mass == pytest.approx(1.5 + 1.0 + 0.2 + 0.4 + 0.1)
    assert res.ignored == ["float", "waist"]
    # the chest is tilted by the waist (0.2 + 0.3 rad about y): gravity in the chest frame
    assert np.allclose(res.gravity, [np.sin(0.5), 0, -np.cos(0.5)], atol=1e-15)  # Ry(0.5)ᵀ (0, 0, -1)
    text = "\n".join(res.summary)
    assert "locked:   neck=0, grip=0.02, grip_mimic=0.02 (follows grip)" in text  # in the order of the file
    assert "merged:   sensor, palm, finger_l, finger_r into fore" in text
    assert "2 joints above the base (float, waist)" in text and "bodies fixed to the base (head, camera)" in text
    r = symdyn.load_robot(res.text)
    assert r.links[0].mass == 0 and r.links[0].name == "virtual"  # a massless virtual link
    assert not r.warnings
    red = _reduced_pinocchio(path, set(res.joints), {"waist": 0.3, "grip": 0.02, "grip_mimic": 0.02})
    pin = _pin_or_skip()
    data = red.createData()
    chain = numeric_chain(r, parameter_values(r))
    rng = np.random.default_rng(4)
    for _ in range(10):
        q, v, a = rng.uniform(-2, 2, (3, 3))
        np.testing.assert_allclose(
            NE.inverse_dynamics(chain, q, v, a), pin.rnea(red, data, q, v, a), rtol=1e-12, atol=1e-12
        )
        np.testing.assert_allclose(NE.mass_matrix(chain, q), _sym(pin.crba(red, data, q)), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            NE.gravity_terms(chain, q), pin.computeGeneralizedGravity(red, data, q), rtol=1e-12, atol=1e-12
        )


def test_drop_leaves_a_subtree_out_and_the_lock_and_drop_errors(tmp_path):
    from symdyn.importers.urdf import read_urdf

    path = urdf(tmp_path, GRIPPER, "body")
    res = read_urdf(path, base="chest", tip="sensor", drop=["palm"])
    assert res.dropped == ["palm"] and "finger_l" not in res.merged and res.mass == pytest.approx(2.7)
    assert "grip" not in res.locked
    cases = [
        (dict(lock={"nope": 1}), "--lock nope: no joint named 'nope'"),
        (dict(lock={"elbow": 1}), "--lock elbow: joint 'elbow' is on the chain from the base to the tip"),
        (
            dict(lock={"grip_mimic": 0.01}),
            "--lock grip_mimic: joint 'grip_mimic' follows joint 'grip' (mimic): lock 'grip' instead",
        ),
        (dict(lock={"cam": 0.1}), "--lock cam: joint 'cam' is fixed"),
        (dict(drop=["torso"]), "--drop torso: link 'torso' is not below the base 'chest'"),
        (dict(drop=["upper"]), "--drop upper: link 'upper' is on the chain from 'chest' to 'sensor'"),
        (dict(drop=["hand"]), "--drop hand: no link named 'hand'"),
        (dict(task=["vx", "vy"]), "--task: needs exactly 3 components (one per joint of the chain), got 2"),
        (dict(task=["vx", "vy", "vq"]), "--task: unknown component 'vq'"),
    ]
    for kw, fragment in cases:
        with pytest.raises(symdyn.SymdynError) as info:
            read_urdf(path, base="chest", tip="sensor", **kw)
        assert fragment in str(info.value) and str(path) in str(info.value), (kw, str(info.value))
    res = read_urdf(path, base="chest", tip="sensor", lock={"grip": 0.5}, task=["vx", "vy", "vz"])
    assert res.warnings == ["--lock grip=0.5 is outside the joint's limits [0, 0.04]"]
    assert symdyn.load_robot(res.text).task.components == ("vx", "vy", "vz")
    with pytest.raises(symdyn.SymdynError, match="a floating joint is on the chain"):
        read_urdf(path, base="world", tip="sensor")


def test_numbers_are_written_to_the_last_digit(tmp_path):
    from symdyn.importers.urdf import read_urdf

    one = urdf(
        tmp_path,
        '<link name="a"/><link name="b"><inertial><mass value="0.123456789012345678"/>'
        '<inertia ixx="1.74209664e-07" iyy="1e-7" izz="2.0000000000000004e-07"/></inertial></link>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>'
        '<origin xyz="0.1 0.2 0.30000000000000004"/></joint>',
        "one",
    )
    d = yaml.safe_load(read_urdf(one).text)["links"][0]
    assert (
        d["mass"] == 0.123456789012345678
        and d["inertia"]["ixx"] == 1.74209664e-07
        and d["inertia"]["izz"] == 2.0000000000000004e-07
    )
    assert d["origin"]["xyz"] == [0.1, 0.2, 0.30000000000000004]
    # composed values (a fixed joint folded into the next origin) keep every digit of their double
    res = read_urdf(urdf(tmp_path, ARM), tip="flange")
    T = yaml.safe_load(res.text)["links"][2]["origin"]
    from symdyn.importers.urdf import _rpy

    R = _rpy(0.0, 0.5, 0.0)
    want = np.array([0.3, 0, 0]) + R @ np.array([0.05, 0, 0])
    assert T["xyz"] == [float(x) for x in want] and T["rpy"][0] == 0 == T["rpy"][2] and abs(T["rpy"][1] - 0.5) <= 1e-16


def test_rpy_extraction_is_exact_near_gimbal_lock():
    from symdyn.importers.urdf import _rpy, rpy_of

    rng = np.random.default_rng(9)
    worst = 0.0
    for _ in range(2000):
        r, y = rng.uniform(-np.pi, np.pi, 2)
        p = rng.choice([-1, 1]) * (np.pi / 2 - 10.0 ** rng.uniform(-16, -2))
        R = _rpy(r, p, y)
        worst = max(worst, np.abs(_rpy(*rpy_of(R)) - R).max())
    assert worst < 1e-15
    R = _rpy(0.3, np.pi / 2, 0.7)  # exactly at gimbal lock
    assert np.abs(_rpy(*rpy_of(R)) - R).max() < 1e-15


def test_names_cannot_inject_yaml(tmp_path):
    from symdyn.importers.urdf import read_urdf

    body = (
        ARM.replace('name="j1"', 'name="j1&#10;tool: {xyz: [9, 9, 9]}&#10;task: x"')
        .replace('name="l2"', 'name="l2: [1]&#10;x"')
        .replace('link="l2"', 'link="l2: [1]&#10;x"')
    )
    res = read_urdf(urdf(tmp_path, body, "evil"), tip="flange")
    doc = yaml.safe_load(res.text)
    assert set(doc) == {"symdyn", "name", "convention", "gravity", "parameters", "links", "tool"}
    assert doc["tool"]["xyz"] != [9, 9, 9]
    assert all(
        line.startswith("#") or not line.startswith(("tool", "task")) or line.startswith("tool:")
        for line in res.text.splitlines()
    )
    header = [line for line in res.text.splitlines() if line.startswith("#")]
    assert len(header) == 4 and all("\n" not in h for h in header)
    assert doc["links"][1]["name"] == "l2___1__x"
    r = symdyn.load_robot(res.text)
    assert r.links[1].name == "l2___1__x" and any("is written as" in w for w in res.warnings)


def test_massless_links_and_a_floating_root(tmp_path):
    from symdyn.importers.urdf import read_urdf

    body = (
        '<link name="world"/><link name="base"/><link name="v1"/><link name="v2"/><link name="arm">'
        + INERTIAL.format(c="0.2 0 0", r="0 0 0", m=1, i=0.01)
        + "</link>"
        '<joint name="free" type="floating"><parent link="world"/><child link="base"/></joint>'
        '<joint name="z" type="revolute"><parent link="base"/><child link="v1"/><axis xyz="0 0 1"/></joint>'
        '<joint name="x" type="revolute"><parent link="v1"/><child link="v2"/><axis xyz="1 0 0"/></joint>'
        '<joint name="y" type="revolute"><parent link="v2"/><child link="arm"/><axis xyz="0 1 0"/></joint>'
    )
    res = read_urdf(urdf(tmp_path, body, "ball"), base="base")
    r = symdyn.load_robot(res.text)
    assert [float(l.mass) for l in r.links] == [0, 0, 1] and res.ignored == ["free"]
    # a spherical shoulder of massless virtual links: M is singular only where the axes align
    assert not any("singular" in w.message for w in r.warnings)
    end = urdf(
        tmp_path,
        body.replace(
            '<link name="arm">' + INERTIAL.format(c="0.2 0 0", r="0 0 0", m=1, i=0.01) + "</link>", '<link name="arm"/>'
        ),
        "empty",
    )
    r2 = symdyn.load_robot(read_urdf(end, base="base").text)
    assert any("mass matrix is singular" in w.message for w in r2.warnings)


def test_cli_import_prints_what_it_did(tmp_path):
    path = urdf(tmp_path, GRIPPER, "body")
    out = tmp_path / "arm.yaml"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "import-urdf",
            str(path),
            "--base",
            "chest",
            "--tip",
            "sensor",
            "--lock",
            "grip=0.01",
            "--lock",
            "waist=pi/10",
            "--task",
            "vx,vy,vz",
            "-o",
            str(out),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0] == f"wrote {out}" and lines[1].startswith(
        "  chain:    chest -> sensor, 3 dof (RRR): shoulder_z, shoulder_x, elbow"
    )
    assert "  locked:   neck=0, grip=0.01, grip_mimic=0.01 (follows grip)" in lines
    tilt = 0.2 + np.pi / 10  # the waist's origin pitch and its lock value
    assert f"  gravity:  g * [{np.sin(tilt):.6g}, 0, {-np.cos(tilt):.6g}] in chest" in lines
    assert symdyn.load_robot(out).task.components == ("vx", "vy", "vz")
    for args, message in (
        (["--lock", "nope=1"], "--lock nope: no joint named 'nope'"),
        (["--drop", "torso"], "--drop torso: link 'torso' is not below the base 'chest'"),
        (["--lock", "grip"], "needs JOINT=VALUE"),
    ):
        proc = subprocess.run(
            [
                sys.executable,
                "-m",
                "symdyn",
                "import-urdf",
                str(path),
                "--base",
                "chest",
                "--tip",
                "sensor",
                *args,
                "-o",
                str(tmp_path / "bad.yaml"),
            ],
            capture_output=True,
            text=True,
            cwd=ROOT,
        )
        assert proc.returncode in (1, 2) and message in proc.stderr and "Traceback" not in proc.stderr, proc.stderr
        assert not (tmp_path / "bad.yaml").exists()


def test_a_cycle_apart_from_the_tree_is_refused_when_used(tmp_path):
    from symdyn.importers.urdf import read_urdf

    body = (
        f'<link name="r"/><link name="a">{INERTIAL.format(c="0.1 0 0", r="0 0 0", m=1, i=0.01)}</link>'
        '<link name="b"/><link name="c"/>'
        '<joint name="j0" type="revolute"><parent link="r"/><child link="a"/></joint>'
        '<joint name="j1" type="revolute"><parent link="b"/><child link="c"/></joint>'
        '<joint name="j2" type="revolute"><parent link="c"/><child link="b"/></joint>'
    )
    path = urdf(tmp_path, body, "cyc")
    for base in ("r", "b"):  # a closed loop anywhere in the file is refused, as docs/urdf.md promises
        with pytest.raises(symdyn.SymdynError, match="link 'b': the links form a cycle"):
            read_urdf(path, base=base)


GRIPPER_ARM = f"""
<link name="base"/>
<link name="l1">{INERTIAL.format(c="0 0 0.1", r="0 0 0", m=2, i=0.02)}</link>
<link name="l2">{INERTIAL.format(c="0.15 0 0", r="0 0 0", m=1.5, i=0.01)}</link>
<link name="gripper_stator">{INERTIAL.format(c="0.02 0 0", r="0 0 0", m=0.5, i=0.001)}</link>
<link name="gripper_mover">{INERTIAL.format(c="0.05 0 0", r="0 0 0", m=0.2, i=0.0005)}</link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>\
<limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>\
<limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
<joint name="fix" type="fixed"><parent link="l2"/><child link="gripper_stator"/><origin xyz="0.3 0 0"/></joint>
<joint name="jointGripper" type="revolute"><parent link="gripper_stator"/><child link="gripper_mover"/>\
<origin xyz="0.05 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="0" velocity="1" effort="1"/></joint>
"""


def test_a_default_chain_ending_in_a_gripper_joint_gets_a_hint(tmp_path):
    path = urdf(tmp_path, GRIPPER_ARM, name="my_arm_description")
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "import-urdf", str(path), "-o", str(tmp_path / "a.yaml")],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines()[0] == f"wrote {tmp_path / 'a.yaml'}"
    assert "  chain:    base -> gripper_mover, 3 dof (RRR): j1, j2, jointGripper" in done.stdout
    assert (
        "  hint:     the chain ends in joint jointGripper (revolute), which looks like a gripper or tool joint: "
        "to model the arm with it locked and its bodies merged, give --tip gripper_stator"
    ) in done.stdout
    assert symdyn.load_robot(tmp_path / "a.yaml").name == "my_arm_description"
    # following the hint: 2 dof, the gripper locked and merged; --name names the robot
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "import-urdf",
            str(path),
            "--tip",
            "gripper_stator",
            "--name",
            "my_arm",
            "-o",
            str(tmp_path / "b.yaml"),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 0 and "hint:" not in done.stdout and "locked:   jointGripper=0" in done.stdout
    r = symdyn.load_robot(tmp_path / "b.yaml")
    assert r.name == "my_arm" and r.dof == 2 and float(r.links[1].mass) == pytest.approx(1.5 + 0.5 + 0.2)
    # a chain chosen with --tip gets no hint, nor does one ending in an ordinary joint
    plain = (
        GRIPPER_ARM.replace("jointGripper", "j3").replace("gripper_mover", "l3").replace("gripper_stator", "bracket")
    )
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "import-urdf", str(urdf(tmp_path, plain, name="x"))],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 0 and "hint:" not in done.stderr


def test_a_urdf_in_millimetres_is_warned_about(tmp_path):
    mm = ARM
    for xyz in ('xyz="0 0 0.1"', 'xyz="0 0 0.2"', 'xyz="0 0.05 0.2"', 'xyz="0.3 0 0"', 'xyz="0.05 0 0"'):
        x = " ".join(f"{1000 * float(v):g}" for v in xyz[5:-1].split())
        mm = mm.replace(f"<origin {xyz}", f'<origin xyz="{x}"')
    assert mm != ARM
    _, warnings = import_urdf(urdf(tmp_path, mm), tip="flange")
    assert any("add up to" in w and "is the file in millimetres?" in w for w in warnings), warnings
    _, warnings = import_urdf(urdf(tmp_path, ARM), tip="flange")
    assert not any("millimetres" in w for w in warnings)


@pytest.mark.parametrize(
    "text, words",
    [
        (
            '<?xml version="1.0"?>\n<robot name="a"><link name="b"/></robot>\n',
            "is a URDF file, not a symdyn description: import it first with `symdyn import-urdf",
        ),
        ('<robot name="a" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="b"/></robot>\n', "is a xacro file"),
    ],
)
def test_validate_of_a_urdf_points_to_the_importer(tmp_path, text, words):
    path = tmp_path / "arm.urdf"
    path.write_text(text)
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "validate", str(path)], capture_output=True, text=True, cwd=ROOT, timeout=60
    )
    assert (
        done.returncode == 1
        and done.stderr.count("\n") == 1
        and words in done.stderr
        and "Traceback" not in done.stderr
    )
    assert done.stderr.startswith(f"{path}: ")


def _cli(*args, **kw):
    return subprocess.run(
        [sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT, timeout=120, **kw
    )


def test_import_urdf_of_a_symdyn_description_points_to_validate():
    done = _cli("import-urdf", "robots/planar_2r.yaml")
    assert done.returncode == 1 and done.stderr.count("\n") == 1 and "XML syntax error" not in done.stderr
    assert (
        "robots/planar_2r.yaml: this is a symdyn description (YAML), not a URDF: check it with 'symdyn validate"
        in done.stderr
    )


def test_an_origin_of_1e308_gives_the_one_line_error_alone(tmp_path):
    """Only the error: no numpy RuntimeWarning, no 'add up to inf m' warning before it."""
    body = GRIPPER.replace('<origin xyz="0.3 0 0" rpy="0 0 0.3"/>', '<origin xyz="1e308 1e308 0" rpy="0 0 0.3"/>')
    assert body != GRIPPER
    done = _cli(
        "import-urdf",
        str(urdf(tmp_path, body, "body")),
        "--base",
        "chest",
        "--tip",
        "sensor",
        "-o",
        str(tmp_path / "b.yaml"),
    )
    assert done.returncode == 1 and done.stderr.count("\n") == 1, done.stderr
    assert (
        "joint 'elbow' origin: xyz: out of range: magnitude above 1e+300" in done.stderr
        and not (tmp_path / "b.yaml").exists()
    )


def test_a_name_that_changes_case_is_said_in_the_summary(tmp_path):
    path = urdf(tmp_path, GRIPPER, "body")
    done = _cli(
        "import-urdf",
        str(path),
        "--base",
        "chest",
        "--tip",
        "sensor",
        "--name",
        "Panda",
        "-o",
        str(tmp_path / "p.yaml"),
    )
    assert done.returncode == 0 and symdyn.load_robot(tmp_path / "p.yaml").name == "panda"
    assert (
        "  name:     panda (from --name 'Panda': a robot name starts with a letter and has lower case letters"
        in done.stdout
    )
    done = _cli(
        "import-urdf",
        str(path),
        "--base",
        "chest",
        "--tip",
        "sensor",
        "--name",
        "panda",
        "-o",
        str(tmp_path / "p.yaml"),
    )
    assert done.returncode == 0 and "name:" not in done.stdout


@pytest.mark.parametrize("task", ["vx,vy,vz,", ",vx,vy,vz", "vx,,vz"])
def test_a_task_with_an_empty_component_is_a_usage_error(tmp_path, task):
    done = _cli(
        "import-urdf", str(urdf(tmp_path, GRIPPER, "body")), "--base", "chest", "--tip", "sensor", "--task", task
    )
    assert done.returncode == 2 and "Invalid value for '--task'" in done.stderr and "empty item" in done.stderr, (
        done.stderr
    )
    from symdyn.importers.urdf import read_urdf

    with pytest.raises(symdyn.SymdynError, match="--task: an empty component"):
        read_urdf(urdf(tmp_path, GRIPPER, "body"), base="chest", tip="sensor", task=task.split(","))


def test_an_output_that_is_the_input_is_refused(tmp_path):
    path = urdf(tmp_path, GRIPPER, "body")
    before = path.read_bytes()
    link = tmp_path / "same.urdf"
    link.hardlink_to(path)
    for out in (path, link):
        done = _cli("import-urdf", str(path), "--base", "chest", "--tip", "sensor", "-o", str(out))
        assert done.returncode == 1 and f"{out}: -o: is an input of this command" in done.stderr, done.stderr
    assert path.read_bytes() == before


NEAR = f"""
<link name="world"/>
<link name="base">{INERTIAL.format(c="0 0 0.05", r="0 0 0", m=5, i=0.1)}</link>
<link name="l1">{INERTIAL.format(c="0.1 0 0", r="0 0 0", m=2, i=0.02)}</link>
<link name="l2">{INERTIAL.format(c="0.1 0 0", r="0 0 0", m=1, i=0.01)}</link>
<link name="l3">{INERTIAL.format(c="0.05 0 0", r="0 0 0", m=0.5, i=0.005)}</link>
<joint name="fix" type="fixed"><parent link="world"/><child link="base"/></joint>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1" rpy="1.5708 0 -1.5708"/>\
<axis xyz="0 0 1"/></joint>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0" rpy="-1.5708 0 0"/>\
<axis xyz="0 0 1"/></joint>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.2 0 0" rpy="0 1.5708 0"/>\
<axis xyz="0 0 1"/></joint>
"""


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
def test_near_right_angles_are_one_warning_that_names_the_option(tmp_path):
    """A URDF written with 1.5708 for pi/2 (iCub has seven): one warning for them all, naming the
    links and the tolerance that takes them as exact; with it, no warning and the angles are exact."""
    from click.testing import CliRunner

    from symdyn.cli import cli

    def run(*args):  # in this process: five commands in a second
        return CliRunner().invoke(cli, list(args))

    path = urdf(tmp_path, NEAR, "near")
    out = tmp_path / "near.yaml"
    done = run("import-urdf", str(path), "-o", str(out))
    assert done.exit_code == 0
    warned = [line for line in done.stderr.splitlines() if "warning" in line]
    assert len(warned) == 1, done.stderr
    assert "4 angles of l1, l2, l3 are 3.7e-06 rad from multiples of pi/2" in warned[0]
    assert (
        "'tolerance: 1e-5' in the description (import-urdf --tolerance 1e-5 writes it) or --tolerance 1e-5" in warned[0]
    )
    done = run("validate", str(out))
    assert done.exit_code == 0 and done.stderr.count("warning") == 1
    done = run("count", str(out), "--tolerance", "1e-5")  # the command's tolerance settles the warning
    assert done.exit_code == 0 and "warning" not in done.stderr and "4 numbers taken as exact" in done.stderr, (
        done.stderr
    )
    done = run("import-urdf", str(path), "-o", str(out), "--tolerance", "1e-5")
    assert done.exit_code == 0 and "warning" not in done.stderr, done.stderr
    r = symdyn.load_robot(out)
    assert r.tolerance == 1e-5 and not r.warnings
    done = run("validate", str(out))
    assert done.exit_code == 0 and done.stderr == "" and "  tolerance:   1e-05 rad" in done.stdout
    snaps = symdyn.derive(r, cartesian=False).structure.snaps  # the description's tolerance is derive's default
    assert sorted(s.where for s in snaps if "rpy" in s.where) == [
        "links[0].origin.rpy[0]",
        "links[0].origin.rpy[2]",
        "links[1].origin.rpy[0]",
        "links[2].origin.rpy[1]",
    ]
    for bad in (0.5, -1e-3, True, "pi", float("nan")):
        with pytest.raises(symdyn.SymdynError, match=r"tolerance: must be a number of radians in \[0, 0.1\)"):
            symdyn.load_robot({"symdyn": 1, "name": "a", "tolerance": bad, "links": [{"joint": "revolute", "mass": 1}]})
    # YAML reads 1e-5 (no point), as the warning writes it, as a string: a number all the same
    assert (
        symdyn.load_robot("symdyn: 1\nname: a\ntolerance: 1e-5\nlinks:\n  - {joint: revolute, mass: 1}\n").tolerance
        == 1e-5
    )
