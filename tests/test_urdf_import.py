"""URDF import: chains, merged fixed joints, carried-over data, errors; convention urdf."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest
import yaml

import symdyn
from symdyn.importers.urdf import import_urdf
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values

from conftest import ROOT

INERTIAL = '<inertial><origin xyz="{c}" rpy="{r}"/><mass value="{m}"/><inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>'


def urdf(tmp_path, body: str, name="arm"):
    path = tmp_path / f"{name}.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{name}">\n{textwrap.dedent(body)}\n</robot>\n')
    return path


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
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0.05 0.2" rpy="1.5707963267948966 0 0"/><axis xyz="0 -1 0"/>
  <limit lower="-2" upper="2" velocity="3" effort="50"/></joint>
<joint name="fix_bracket" type="fixed"><parent link="l2"/><child link="bracket"/><origin xyz="0.3 0 0" rpy="0 0.5 0"/></joint>
<joint name="j3" type="prismatic"><parent link="bracket"/><child link="l3"/><origin xyz="0.05 0 0"/><axis xyz="1 0 0"/>
  <limit lower="0" upper="0.2" velocity="1" effort="100"/></joint>
<joint name="fix_cam" type="fixed"><parent link="l3"/><child link="camera"/><origin xyz="0 0 0.03"/></joint>
<joint name="fix_flange" type="fixed"><parent link="l3"/><child link="flange"/><origin xyz="0.1 0 0" rpy="0 0 0.2"/></joint>
"""


def test_import_merges_fixed_joints_and_carries_data(tmp_path):
    text, warnings = import_urdf(urdf(tmp_path, ARM), tip="flange")
    assert warnings == []
    doc = yaml.safe_load(text)
    r = symdyn.load_robot(text)
    assert r.convention == "urdf" and r.dof == 3 and r.joint_types == ("revolute", "revolute", "prismatic")
    assert doc["links"][0]["origin"]["xyz"] == [0, 0, 0.30000000000000004] or doc["links"][0]["origin"]["xyz"][2] == pytest.approx(0.3)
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
    path = urdf(tmp_path, ARM.replace('type="continuous"', 'type="revolute"').replace('<dynamics damping', '<limit lower="-3" upper="3" velocity="1" effort="1"/><dynamics damping'))  # pinocchio's continuous joints use (cos, sin)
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
        np.testing.assert_allclose(NE.inverse_dynamics(chain, q, v, a), pin.rnea(model, data, q, v, a) + friction, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(NE.mass_matrix(chain, q), _sym(pin.crba(model, data, q)), rtol=1e-12, atol=1e-12)
        fid = model.getFrameId("flange")
        pin.framesForwardKinematics(model, data, q)
        np.testing.assert_allclose(NE.tool_transform(chain, q), data.oMf[fid].homogeneous, atol=1e-12)


def _sym(M):
    return np.triu(M) + np.triu(M, 1).T


@pytest.mark.parametrize("body, fragment", [
    (f'<link name="a">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link><link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link>'
     '<link name="c">' + INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1) + '</link>'
     '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>'
     '<joint name="j2" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/></joint>', "the chain branches (to b, c): choose the end with --tip LINK"),
    ('<link name="a"/><link name="b"/><joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>', "unsupported joint type 'floating' (supported: revolute, continuous, prismatic, fixed"),
    ('<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>', "link 'b': moving link (child of joint 'j') has no <inertial>"),
    (f'<link name="a"/><link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link><joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 zero 0"/><axis xyz="0 0 1"/></joint>', "joint 'j' origin: xyz: malformed number in '0 zero 0'"),
    (f'<link name="a"/><link name="b">{INERTIAL.format(c="0 0 0", r="0 0 0", m=1, i=0.1)}</link><joint name="j1" type="revolute"><parent link="a"/><child link="b"/></joint><joint name="j2" type="revolute"><parent link="b"/><child link="b"/></joint>', "two parent joints (a closed loop)"),
])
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
    for args in (["import-urdf", str(path), "--tip", "flange", "-o", str(out)], ["validate", "--strict", str(out)],
                 ["derive", str(out), "-o", str(tmp_path / "gen"), "--quiet"]):
        proc = subprocess.run([sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT)
        assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "gen" / "arm" / "arm_dynamics.h").exists()


def test_urdf_convention_errors():
    base = {"symdyn": 1, "name": "u", "convention": "urdf", "links": [{"joint": "revolute", "mass": 1, "axis": [0, 0, 0]}]}
    with pytest.raises(symdyn.SymdynError, match=r"links\[0\].axis: joint axis must not be zero"):
        symdyn.load_robot(base)
    with pytest.raises(symdyn.SymdynError, match=r"links\[0\].alpha: unknown key 'alpha': convention urdf places joints with origin and axis"):
        symdyn.load_robot({**base, "links": [{"joint": "revolute", "mass": 1, "alpha": 0}]})
    with pytest.raises(symdyn.SymdynError, match=r"links\[0\].origin: unknown key 'origin': only convention urdf"):
        symdyn.load_robot({**base, "convention": "modified_dh", "links": [{"joint": "revolute", "mass": 1, "origin": {}}]})
    r = symdyn.load_robot({**base, "links": [{"joint": "revolute", "mass": 1, "axis": [0, 3, 4]}]})
    assert [float(a) for a in r.links[0].axis] == [0, 0.6, 0.8]


def test_ur5_from_urdf_agrees_with_ur5_dh():
    from conftest import numpy_module, robot as load

    if not (ROOT / "robots" / "ur5_dh.yaml").exists():
        pytest.skip("ur5_dh.yaml not shipped")
    a, b = numpy_module("ur5"), numpy_module("ur5_dh")
    rng = np.random.default_rng(3)
    q, qd, qdd = rng.uniform(-3, 3, (20, 6)), rng.uniform(-2, 2, (20, 6)), rng.uniform(-2, 2, (20, 6))
    np.testing.assert_allclose(a.inverse_dynamics(q, qd, qdd), b.inverse_dynamics(q, qd, qdd), rtol=1e-10, atol=1e-10)
    # the URDF writes pi/2 as 1.57079632679 (4.9e-12 short), the DH table has it exact
    np.testing.assert_allclose(a.mass_matrix(q), b.mass_matrix(q), rtol=1e-10, atol=1e-10)
    assert load("ur5").convention == "urdf" and load("ur5_dh").convention == "standard_dh"
