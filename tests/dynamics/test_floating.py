"""Floating-base robots (issue 30): the model, the derivation, its identities and every emitted
function against the numeric free-flyer recursion.

The test robot (tests/robots/floating/floating_biped.yaml) has a base body with a dense centre
of mass and a full inertia tensor, two legs of two joints (one prismatic knee, one skew axis),
gravity off the z axis, friction, armature, and frames on both feet and on the base body.
Pinocchio's own free-flyer models of example-robot-data's solo12, ANYmal and TALOS are in
tests/integration/test_floating_base.py (slow profile).
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn.errors import SymdynError
from symdyn.evaluate import evaluate_matrix
from symdyn.model import Friction
from symdyn.verify import numeric_ne as NE
from symdyn.verify.floating import base_body, coriolis_matrix, floating_inputs
from symdyn.verify.model import numeric_chain, parameter_values

ROOT = Path(__file__).resolve().parents[2]
BIPED = ROOT / "tests" / "robots" / "floating" / "floating_biped.yaml"


@lru_cache(maxsize=None)
def _biped():
    robot = symdyn.load_robot(BIPED)
    return robot, symdyn.derive(robot)


def _at(dyn, x, k):
    values = parameter_values(dyn.robot)
    for syms, key in ((dyn.q, "q"), (dyn.qd, "qd"), (dyn.qdd, "qdd")):
        values.update(zip(syms, x[key][k]))
    return values


def _ev(m, values) -> np.ndarray:
    return np.asarray(evaluate_matrix(sp.Matrix(m), values), dtype=float)


def test_coordinates_follow_pinocchio():
    robot, dyn = _biped()
    assert (robot.nq, robot.nv, robot.dof) == (11, 10, 4)
    assert (dyn.nq, dyn.nv, dyn.dof) == (11, 10, 10)
    assert dyn.q[7] == symdyn.symbols.q(8) and dyn.qd[6] == symdyn.symbols.qd(7)
    # M depends on the joints alone; G on the joints and the quaternion, never on the base position
    full_M = dyn.M.free_symbols
    assert not full_M & set(dyn.q[:7]) and full_M & set(dyn.q[7:])
    assert not dyn.G.free_symbols & set(dyn.q[:3]) and dyn.G.free_symbols & set(dyn.q[3:7])


def test_terms_match_the_numeric_free_flyer_recursion():
    robot, dyn = _biped()
    vals = parameter_values(robot)
    chain, base = numeric_chain(robot, vals), base_body(robot, vals)
    x = floating_inputs(robot, 3, seed=11)
    for k in range(3):
        v = _at(dyn, x, k)
        q, qd, qdd = x["q"][k], x["qd"][k], x["qdd"][k]
        assert np.allclose(
            _ev(dyn.tau, v).ravel(), NE.floating_inverse_dynamics(chain, base, q, qd, qdd), rtol=0, atol=1e-11
        )
        M = _ev(dyn.M, v)
        assert np.allclose(M, NE.floating_mass_matrix(chain, base, q), rtol=0, atol=1e-12)
        assert np.linalg.eigvalsh(M).min() > 0 and np.array_equal(M, M.T)
        G = NE.floating_inverse_dynamics(chain, base, q, 0 * qd, 0 * qdd, friction=False)
        assert np.allclose(_ev(dyn.G, v).ravel(), G, rtol=0, atol=1e-11)
        assert np.allclose(_ev(dyn.center_of_mass, v).ravel(), NE.floating_center_of_mass(chain, base, q), atol=1e-13)
        assert np.allclose(
            _ev(dyn.centroidal_momentum_matrix, v), NE.centroidal_momentum_matrix(chain, base, q), atol=1e-12
        )
        assert np.isclose(
            float(_ev(sp.Matrix([dyn.kinetic_energy]), v)[0, 0]),
            NE.floating_kinetic_energy(chain, base, q, qd),
            atol=1e-12,
        )
        assert np.isclose(
            float(_ev(sp.Matrix([dyn.potential_energy]), v)[0, 0]),
            NE.floating_potential_energy(chain, base, q),
            atol=1e-12,
        )


def test_coriolis_matrix_is_pinocchios():
    """C v = V, Ṁ − 2C skew (Ṁ by differences along the motion), and C equal to the numeric
    formula of computeCoriolisMatrix."""
    robot, dyn = _biped()
    vals = parameter_values(robot)
    chain, base = numeric_chain(robot, vals), base_body(robot, vals)
    x = floating_inputs(robot, 2, seed=12)
    for k in range(2):
        v = _at(dyn, x, k)
        q, qd = x["q"][k], x["qd"][k]
        C = _ev(dyn.coriolis_matrix, v)
        V = NE.floating_inverse_dynamics(chain, base, q, qd, 0 * qd, gravity=False, friction=False)
        assert np.allclose(C @ qd, V, atol=1e-12)
        h = 1e-4
        Md = (
            NE.floating_mass_matrix(chain, base, NE.integrate_floating(q, qd, h))
            - NE.floating_mass_matrix(chain, base, NE.integrate_floating(q, qd, -h))
        ) / (2 * h)
        S = Md - 2 * C
        assert np.abs(S + S.T).max() < 1e-7
        assert np.allclose(C, coriolis_matrix(chain, base, q, qd), atol=1e-9)


def test_tangent_space_derivatives():
    """∂τ/∂q in Pinocchio's tangent space (q ⊕ δ): zero for the base position, NV columns."""
    robot, dyn = _biped()
    vals = parameter_values(robot)
    chain, base = numeric_chain(robot, vals), base_body(robot, vals)
    x = floating_inputs(robot, 1, seed=13)
    v = _at(dyn, x, 0)
    q, qd, qdd = x["q"][0], x["qd"][0], x["qdd"][0]
    dq = _ev(dyn.dtau_dq, v)
    assert dq.shape == (robot.nv, robot.nv) and np.all(dq[:, :3] == 0)
    h = 1e-6
    fd = np.column_stack(
        [
            (
                NE.floating_inverse_dynamics(chain, base, NE.integrate_floating(q, e * h, 1.0), qd, qdd)
                - NE.floating_inverse_dynamics(chain, base, NE.integrate_floating(q, -e * h, 1.0), qd, qdd)
            )
            / (2 * h)
            for e in np.eye(robot.nv)
        ]
    )
    assert np.abs(dq - fd).max() < 1e-6 * max(1.0, np.abs(fd).max())


@pytest.mark.slow  # (the default run stays within its 8 minutes; CI runs it)
def test_every_emitted_function_in_c_and_numpy():
    """symdyn check: C and numpy against the numeric free-flyer references, B, C and the
    identification family left out."""
    from symdyn.codegen.spec import function_names
    from symdyn.verify.check import check_robot

    robot, dyn = _biped()
    names = function_names(dyn)
    assert {"center_of_mass", "centroidal_momentum_matrix", "centroidal_drift", "frame_jacobian_imu"} <= set(names)
    assert not {"coriolis_coefficients", "centrifugal_coefficients", "regressor"} & set(names)
    result = check_robot(robot, states=4, seed=3)
    assert result.ok, result.errors
    assert set(result.errors) == {*names, "all_terms"}  # and the default bundle
    assert all(e["python"] < 1e-9 for e in result.errors.values())


def test_zero_gravity_flight_conserves_momentum_and_energy():
    """τ = 0 and no gravity (friction removed): the linear and angular momentum about the world
    origin and the energy stay constant, the quaternion unit (RKMK4 on the manifold)."""
    from symdyn.simulation import simulate, with_overrides

    robot, _ = _biped()
    free = with_overrides(robot, gravity=[0, 0, 0])
    free = dataclasses.replace(
        free, links=tuple(dataclasses.replace(lk, friction=Friction()) for lk in free.links), sha256="no friction"
    )
    rng = np.random.default_rng(2)
    quat = np.array([0.1, 0.2, -0.3, 0.9])
    q0 = np.concatenate([[0.1, -0.2, 0.3], quat / np.linalg.norm(quat), rng.uniform(-1, 1, 4)])
    v0 = rng.uniform(-1, 1, robot.nv)
    res = simulate(free, q0, v0, t_end=0.2, dt=2e-3)
    vals = parameter_values(free)
    chain, base = numeric_chain(free, vals), base_body(free, vals)
    h = np.array([NE.floating_momentum(chain, base, q, v) for q, v in zip(res.q, res.qd)])
    c = np.array([NE.floating_center_of_mass(chain, base, q) for q in res.q])
    L = h[:, 3:] + np.cross(c, h[:, :3])
    assert np.abs(h[:, :3] - h[0, :3]).max() < 1e-9 and np.abs(L - L[0]).max() < 1e-9
    assert np.abs(res.energy - res.energy[0]).max() < 1e-9
    assert np.abs(np.linalg.norm(res.q[:, 3:7], axis=1) - 1).max() < 1e-12
    assert res.q.shape == (len(res.t), robot.nq) and res.qd.shape == (len(res.t), robot.nv)


def _text(**base) -> str:
    fields = ", ".join(f"{k}: {v}" for k, v in base.items())
    return f"""symdyn: 1
name: fb
convention: urdf
base: {{{fields}}}
links:
  - {{name: l1, joint: revolute, axis: [1, 0, 0], mass: 1, com: [0, 0, -0.1]}}
frames:
  - {{name: f, link: {base.get("name", "base")}}}
"""


@pytest.mark.parametrize(
    "base,path,words",
    [
        ({"joint": "fixed", "mass": 1}, "base.joint", "unknown base joint"),
        ({"joint": "floating", "mass": 0}, "base.mass", "positive mass"),
        ({"joint": "floating"}, "base.mass", "missing"),
        ({"joint": "floating", "mass": 1, "color": 1}, "base.color", "unknown"),
        ({"joint": "floating", "mass": 1, "name": "l1"}, "links[0].name", "floating base"),
    ],
)
def test_bad_base_is_one_line(base, path, words):
    with pytest.raises(SymdynError) as exc:
        symdyn.load_robot(_text(**base))
    assert exc.value.path == path and words in exc.value.message


def test_frames_on_the_base_and_refusals():
    robot = symdyn.load_robot(_text(joint="floating", mass=2, name="pelvis"))
    assert robot.frames[0].link == -1 and robot.link_name(-1) == "pelvis"
    text = _text(joint="floating", mass=2)
    with pytest.raises(SymdynError, match="task"):
        symdyn.load_robot(text + "task: {frame: base, components: [vx]}\n")
    with pytest.raises(SymdynError, match="tool"):
        symdyn.load_robot(text + "tool: {xyz: [0, 0, 0.1]}\n")
    with pytest.raises(SymdynError, match="newton_euler"):
        symdyn.derive(symdyn.load_robot(text), method="lagrange")


# a backslash ending a line joins it to the next (no newline in the text)
URDF = """<robot name="hopper">
  <link name="trunk"><inertial><origin xyz="0.01 0 0.02"/><mass value="3"/>
    <inertia ixx="0.05" iyy="0.06" izz="0.04" ixy="0" ixz="0.001" iyz="0"/></inertial></link>
  <link name="battery"><inertial><origin xyz="0 0 0"/><mass value="1"/>\
<inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="bolt" type="fixed"><parent link="trunk"/><child link="battery"/>\
<origin xyz="0 0 -0.1" rpy="0 0 0"/></joint>
  <link name="thigh"><inertial><origin xyz="0 0 -0.1"/><mass value="0.5"/>\
<inertia ixx="0.002" iyy="0.002" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="trunk"/><child link="thigh"/><origin xyz="0.1 0 0" rpy="0 0 0"/>\
<axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="10"/></joint>
  <link name="foot"/>
  <joint name="ankle" type="fixed"><parent link="thigh"/><child link="foot"/><origin xyz="0 0 -0.2"/></joint>
</robot>
"""


def test_import_urdf_floating(tmp_path):
    """import-urdf --tree --floating: the root link and what is bolted to it are the base body,
    gravity is the world's, and a frame may be the base link itself."""
    from symdyn.importers.urdf import read_urdf

    path = tmp_path / "hopper.urdf"
    path.write_text(URDF)
    res = read_urdf(path, tree=True, floating=True, frames=["foot", "trunk"])
    robot = symdyn.load_robot(res.text)
    assert robot.is_floating and robot.base.name == "trunk" and float(robot.base.mass) == 4.0
    assert [float(c) for c in robot.base.com] == pytest.approx([0.0075, 0.0, -0.01])  # (3 * 0.02 + 1 * -0.1) / 4
    assert [float(g.xreplace(robot.constants())) for g in robot.gravity] == [0, 0, -9.81]
    assert robot.frame_names == ("foot", "trunk") and robot.frames[1].link == -1
    with pytest.raises(SymdynError, match="--tree"):
        read_urdf(path, floating=True)


def test_refused_for_a_floating_base(tmp_path):
    """LaTeX, the regressor and grading are not written for a floating base: one-line errors."""
    import subprocess
    import sys

    for args in (["derive", str(BIPED), "--targets", "latex", "-o", str(tmp_path)], ["regressor", str(BIPED)]):
        out = subprocess.run([sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT)
        lines = out.stderr.strip().splitlines()
        assert out.returncode == 1 and len(lines) == 1 and "floating base" in lines[0], out.stderr
    assert not list(tmp_path.iterdir())
