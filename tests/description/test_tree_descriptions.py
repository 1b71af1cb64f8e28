"""Kinematic trees in descriptions and the URDF importer (issue 29): topology, frames, mimic joints,
``import-urdf --tree``, ``--list`` and ``--frames``, and their one-line errors."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn.errors import SymdynError
from symdyn.importers.urdf import list_urdf, read_urdf
from symdyn.kinematics.topology import Topology
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain


def _tree(links, convention="urdf", **top):
    return {"symdyn": 1, "name": "t", "convention": convention, "gravity": [0, 0, -9.81], "links": links, **top}


def _link(name, **kw):
    base = {"name": name, "joint": "revolute", "mass": 1.0, "com": [0.1, 0.0, 0.0]}
    return {**base, **kw}


def test_topology_parents_children_ancestors_subtrees():
    t = Topology((-1, 0, 1, 0, 3, -1))
    assert t.children(-1) == (0, 5) and t.children(0) == (1, 3) and t.children(2) == ()
    assert t.support(4) == (0, 3, 4) and t.ancestors(4) == (0, 3) and t.subtree(0) == (0, 1, 2, 3, 4)
    assert t.related(0, 4) and t.related(4, 0) and not t.related(2, 4) and not t.related(5, 1)
    assert t.leaves == (2, 4, 5) and not t.is_serial and Topology.serial(3).is_serial
    with pytest.raises(ValueError):
        Topology((-1, 1))  # a parent must come first


def test_parent_is_read_and_the_default_is_the_link_before():
    r = symdyn.load_robot(_tree([_link("a"), _link("b"), _link("c", parent="a"), _link("d", parent="base")]))
    assert r.parents == (-1, 0, 0, -1) and r.is_tree and r.dof == 4
    assert not symdyn.load_robot(_tree([_link("a"), _link("b")])).is_tree


@pytest.mark.parametrize(
    "links, path, words",
    [
        ([_link("a"), _link("b", parent="c")], "links[1].parent", "unknown link 'c'"),
        (
            [_link("a"), _link("b", parent="c"), _link("c")],
            "links[1].parent",
            "listed after this link (links[2]): list links parents first",
        ),
        ([_link("a"), _link("b", parent="b")], "links[1].parent", "cannot hang from itself"),
        ([_link("a"), _link("b", parent=3)], "links[1].parent", "must be a link name or 'base'"),
        ([_link("arm"), _link("b", parent="amr")], "links[1].parent", "did you mean 'arm'?"),
    ],
)
def test_topology_errors_name_the_field(links, path, words):
    with pytest.raises(SymdynError) as exc:
        symdyn.load_robot(_tree(links))
    assert exc.value.path == path and words in exc.value.message and "\n" not in str(exc.value)


def test_standard_dh_refuses_siblings_and_names_the_conventions_to_use():
    links = [
        {"name": "a", "joint": "revolute", "mass": 1},
        {"name": "b", "joint": "revolute", "mass": 1},
        {"name": "c", "parent": "a", "joint": "revolute", "mass": 1},
    ]
    with pytest.raises(SymdynError) as exc:
        symdyn.load_robot(_tree(links, "standard_dh"))
    assert exc.value.path == "links[2].parent" and "modified_dh with gamma and b, or urdf" in exc.value.message
    with pytest.raises(SymdynError) as exc:
        symdyn.load_robot(_tree([_link("a", gamma=0.3, origin={"xyz": [0, 0, 0]})]))
    assert "gamma" in exc.value.message


def test_khalil_kleinfinger_gamma_and_b_place_siblings_apart():
    """Two children of one link in modified DH with gamma, b: the numeric references and the
    Pinocchio twin agree with the derivation."""
    links = [
        {
            "name": "a",
            "joint": "revolute",
            "mass": 1.2,
            "com": [0.1, 0.02, 0.0],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.015},
        },
        {
            "name": "b",
            "joint": "revolute",
            "alpha": "pi/2",
            "a": 0.3,
            "gamma": 0.4,
            "b": 0.05,
            "mass": 0.7,
            "com": [0.1, 0, 0.01],
        },
        {
            "name": "c",
            "parent": "a",
            "joint": "prismatic",
            "alpha": "-pi/2",
            "a": 0.2,
            "gamma": -1.1,
            "b": -0.02,
            "mass": 0.4,
            "com": [0, 0.03, 0.05],
        },
    ]
    r = symdyn.load_robot(_tree(links, "modified_dh"))
    dyn = symdyn.derive(r, cartesian=False)
    values = CHK.check_values(r)
    chain = numeric_chain(r, values)
    x = CHK.random_inputs(3, 4, seed=3)
    from support.shared import ev

    tau = ev(dyn, dyn.tau, values, x["q"], x["qd"], x["qdd"])[..., 0]
    assert (
        CHK.relative_error(tau, np.array([NE.inverse_dynamics(chain, *s) for s in zip(x["q"], x["qd"], x["qdd"])]))
        < 1e-12
    )
    assert dyn.M[1, 2] == 0 and dyn.M[2, 1] == 0  # siblings: an exact zero
    pin = pytest.importorskip("pinocchio")
    from symdyn.verify import pinocchio_twin as PT

    A = PT._Algorithms(PT.twin(r, values))
    assert (
        pin is not None
        and CHK.relative_error(tau, np.array([A.tau(*s) for s in zip(x["q"], x["qd"], x["qdd"])])) < 1e-12
    )


def test_frames_are_read_and_checked():
    r = symdyn.load_robot(
        _tree(
            [_link("a"), _link("b", parent="base")],
            frames=[{"name": "tip.a", "link": "a", "origin": {"xyz": [0.2, 0, 0]}}, {"name": "tip_b", "link": "b"}],
        )
    )
    assert r.frame_names == ("tip.a", "tip_b") and r.frames[0].link == 0 and r.frames[1].origin.xyz == (0, 0, 0)
    for frames, path, words in (
        ([{"name": "f", "link": "x"}], "frames[0].link", "unknown link 'x'"),
        ([{"name": "f", "link": "a"}, {"name": "f", "link": "b"}], "frames[1].name", "duplicate frame name"),
        ([{"link": "a"}], "frames[0].name", "missing"),
        ([{"name": "f g", "link": "a"}], "frames[0].name", "invalid frame name"),
    ):
        with pytest.raises(SymdynError) as exc:
            symdyn.load_robot(_tree([_link("a"), _link("b")], frames=frames))
        assert exc.value.path.startswith(path) and words in str(exc.value), str(exc.value)
    # a chain without frames: its tool is the one frame; a tree without frames or tool has none
    assert symdyn.load_robot(_tree([_link("a"), _link("b")])).frame_names == ("tool",)
    assert symdyn.load_robot(_tree([_link("a"), _link("b", parent="base")])).frame_names == ()


@pytest.mark.parametrize(
    "mimic, path, words",
    [
        ({"link": "x"}, "links[2].mimic.link", "unknown link"),
        ({"link": "c"}, "links[2].mimic.link", "cannot follow itself"),
        ({"link": "a", "multiplier": 0}, "links[2].mimic.multiplier", "must not be 0"),
        ({"multiplier": 2}, "links[2].mimic", "missing"),
    ],
)
def test_mimic_errors_name_the_field(mimic, path, words):
    with pytest.raises(SymdynError) as exc:
        symdyn.load_robot(_tree([_link("a"), _link("b"), _link("c", parent="a", mimic=mimic)]))
    assert exc.value.path.startswith(path) and words in str(exc.value), str(exc.value)
    with pytest.raises(SymdynError) as exc:  # a follower of a follower
        symdyn.load_robot(
            _tree([_link("a"), _link("b", mimic={"link": "a"}), _link("c", parent="a", mimic={"link": "b"})])
        )
    assert exc.value.path == "links[2].mimic.link" and "follow its leader" in exc.value.message


def test_a_mimic_joint_is_not_a_coordinate_and_its_force_reaches_the_leader():
    """q_c = 2 q_a + 0.3: tau_a gains 2 tau_c (virtual work), M = Gᵀ M_links G."""
    r = symdyn.load_robot(
        _tree(
            [
                _link("a", axis=[0, 1, 0]),
                _link("b", origin={"xyz": [0.3, 0, 0]}),
                _link(
                    "c",
                    parent="a",
                    origin={"xyz": [0, 0.2, 0]},
                    axis=[1, 0, 0],
                    mimic={"link": "a", "multiplier": 2, "offset": 0.3},
                ),
            ]
        )
    )
    assert r.dof == 2 and r.joint_names == ("joint1", "joint2") and r.coupling()[2] == (0, 2, sp.Rational(3, 10))
    dyn = symdyn.derive(r, cartesian=False)
    body = symdyn.derive(r.body_robot(), cartesian=False)
    values = CHK.check_values(r)
    from support.shared import ev

    q, qd, qdd = (np.array([[0.3, -0.4]]), np.array([[0.5, 0.7]]), np.array([[-1.0, 0.2]]))
    G = np.array([[1, 0], [0, 1], [2, 0]], float)
    tb = ev(body, body.tau, values, q @ G.T + [0, 0, 0.3], qd @ G.T, qdd @ G.T)[0, :, 0]
    assert np.allclose(ev(dyn, dyn.tau, values, q, qd, qdd)[0, :, 0], G.T @ tb, rtol=0, atol=1e-12)
    Mb = ev(body, body.M, values, q @ G.T + [0, 0, 0.3])[0]
    assert np.allclose(ev(dyn, dyn.M, values, q)[0], G.T @ Mb @ G, rtol=0, atol=1e-12)


def test_the_regressor_of_mimic_joints_is_the_links_projected_and_its_base_parameters_give_tau():
    """Y = Gᵀ Y_links(G q + o, G qd, G qdd) against the numeric regressor (the coupling applied by
    hand), and Y_b π_b = τ: a revolute follower (x2, +0.3) and a prismatic one (x -0.5), with
    friction, so that the leader's columns gain the followers' (fv1 + 4 fv3, fc2 + fc4/2)."""
    r = symdyn.load_robot(
        _tree(
            [
                _link("a", axis=[0, 1, 0], friction={"viscous": 0.2, "coulomb": 0.1}),
                _link("b", origin={"xyz": [0.3, 0, 0]}),
                _link(
                    "c",
                    parent="a",
                    origin={"xyz": [0, 0.2, 0]},
                    axis=[1, 0, 0],
                    mimic={"link": "a", "multiplier": 2, "offset": 0.3},
                ),
                _link(
                    "d",
                    parent="b",
                    joint="prismatic",
                    axis=[0, 0, 1],
                    friction={"viscous": 0.3, "coulomb": 0.2},
                    mimic={"link": "b", "multiplier": -0.5},
                ),
            ]
        )
    )
    dyn = symdyn.derive(r, cartesian=False)
    R = dyn.identification
    assert dyn.regressor.shape == (2, 48) and R.p == len(dyn.base_parameters)
    pi = {str(s): s for s in R.parameters}
    assert pi["fv1"] + 4 * pi["fv3"] in dyn.base_parameters and pi["fc2"] + pi["fc4"] / 2 in dyn.base_parameters
    values = CHK.check_values(r)
    chain = numeric_chain(r, values)
    from support.shared import ev

    pb = np.array([float(sp.sympify(e).xreplace(values)) for e in R.base_values])
    rng = np.random.default_rng(4)
    for _ in range(3):
        q, qd, qdd = rng.uniform(-1, 1, (3, 2))
        Y = ev(dyn, dyn.regressor, values, q[None], qd[None], qdd[None])[0]
        assert np.allclose(Y, NE.regressor(chain, q, qd, qdd), rtol=0, atol=1e-12)
        Yb = ev(dyn, dyn.base_regressor, values, q[None], qd[None], qdd[None])[0]
        assert np.allclose(Yb @ pb, NE.inverse_dynamics(chain, q, qd, qdd), rtol=0, atol=1e-12)


# -- the importer --------------------------------------------------------------------------------

# a backslash ending a line joins it to the next (no newline in the text)
HAND = """<?xml version="1.0"?>
<robot name="two_finger_hand">
  <link name="palm"><inertial><mass value="1"/>\
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="f1"><inertial><origin xyz="0 0 0.02"/><mass value="0.1"/>\
<inertia ixx="1e-4" iyy="1e-4" izz="5e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="f1_tip"><inertial><mass value="0.02"/>\
<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="f2"><inertial><origin xyz="0 0 0.02"/><mass value="0.1"/>\
<inertia ixx="1e-4" iyy="1e-4" izz="5e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="f2_tip"/>
  <link name="cam"><inertial><mass value="0.05"/>\
<inertia ixx="1e-6" iyy="1e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="j_b" type="revolute"><parent link="palm"/><child link="f2"/><origin xyz="0 -0.03 0.05"/>\
<axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/><mimic joint="j_a" multiplier="-1" offset="0.1"/></joint>
  <joint name="j_a" type="revolute"><parent link="palm"/><child link="f1"/><origin xyz="0 0.03 0.05"/>\
<axis xyz="1 0 0"/>
    <limit lower="0" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="t_a" type="fixed"><parent link="f1"/><child link="f1_tip"/><origin xyz="0 0 0.04"/></joint>
  <joint name="t_b" type="fixed"><parent link="f2"/><child link="f2_tip"/><origin xyz="0 0 0.04"/></joint>
  <joint name="cam_joint" type="fixed"><parent link="palm"/><child link="cam"/><origin xyz="0.05 0 0"/></joint>
</robot>
"""


@pytest.fixture()
def hand(tmp_path):
    path = tmp_path / "hand.urdf"
    path.write_text(HAND)
    return path


def test_tree_import_in_pinocchios_order_with_a_mimic_follower(hand):
    res = read_urdf(hand, tree=True)
    assert res.joints == ["j_a"] and res.link_joints == ["j_a", "j_b"]  # j_b mimics j_a: one coordinate
    assert res.frames == {"f1_tip": "f1_tip", "f2_tip": "f2_tip"}  # the leaves that move (cam is on the palm)
    r = symdyn.load_robot(res.text)
    assert r.dof == 1 and r.links[1].mimic.leader == 0 and r.links[1].parent == -1 and r.joint_names == ("j_a",)
    assert any("mimic:    j_b = -1 j_a + 0.1" in line for line in res.summary)
    with pytest.raises(SymdynError) as exc:  # the leader locked locks its follower too: nothing moves
        read_urdf(hand, tree=True, lock={"j_a": 0.2})
    assert "no moving" in exc.value.message


def test_tree_import_errors(hand):
    with pytest.raises(SymdynError) as exc:
        read_urdf(hand, tree=True, tip="f1")
    assert exc.value.path == "--tip" and "--frames" in exc.value.message
    with pytest.raises(SymdynError) as exc:
        read_urdf(hand, tree=True, frames=["cam"])
    assert exc.value.path == "--frames cam" and "fixed to the base" in exc.value.message
    with pytest.raises(SymdynError) as exc:
        read_urdf(hand, tree=True, frames=["nope"])
    assert exc.value.path == "--frames nope" and "no link named" in exc.value.message
    with pytest.raises(SymdynError) as exc:
        read_urdf(hand, frames=["f1"])
    assert "--tree" in exc.value.message
    with pytest.raises(SymdynError) as exc:  # a chain that branches: the ends are named, --tree and --list suggested
        read_urdf(hand, lock={}, drop=[])
    assert exc.value.message == (
        "the chain branches (ends: f2, f1): choose one end with --tip LINK, or import the whole tree "
        "with --tree (--list shows it)"
    ), exc.value.message


def test_list_prints_the_tree_and_writes_nothing(hand, tmp_path):
    text = list_urdf(hand)
    lines = text.splitlines()
    assert lines[0].startswith("robot two_finger_hand: 6 links, 5 joints (2 moving")
    assert lines[1] == "palm (1 kg)"
    assert "  j_a: revolute q1 axis (1, 0, 0) limits [0, 1.5] -> f1 (0.1 kg)" in lines
    assert any(
        line.startswith("  j_b: revolute axis (1, 0, 0)") and "mimics j_a (x -1 + 0.1)" in line for line in lines
    )
    assert "    t_b: fixed -> f2_tip (massless) [leaf]" in lines
    before = sorted(p.name for p in tmp_path.iterdir())
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "import-urdf", str(hand), "--list"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert done.returncode == 0 and done.stdout == text and sorted(p.name for p in tmp_path.iterdir()) == before


def test_validate_states_the_tree_the_mimic_joints_and_the_frames(tmp_path):
    import yaml

    path = tmp_path / "t.yaml"
    path.write_text(
        yaml.safe_dump(
            _tree(
                [_link("a"), _link("b", parent="base"), _link("c", parent="a", mimic={"link": "a", "multiplier": -1})],
                frames=[{"name": "tip", "link": "c"}],
            )
        )
    )
    done = subprocess.run([sys.executable, "-m", "symdyn", "validate", str(path)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert "  dof:         2 (RR)" in lines and "  tree:        3 links, 2 on the base (a, b)" in lines
    assert "  mimic:       c = -1 a + 0 (not coordinates)" in lines and "  frames:      tip" in lines
