"""Emitted MATLAB/Octave functions (``--targets matlab``, DIR/NAME/matlab/NAME_<function>.m), run in
GNU Octave: every function agrees with the independent numeric references (statuses included),
inputs are checked with one-line errors, the parameter struct takes overrides by name, names
MATLAB cannot take are refused at generation, and the chapter's MATLAB exercises 6A-6C
(examples/matlab/) reproduce the results of independent computations."""

import os
import subprocess
import sys
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from support.shared import _WORK, ROOT, generated, robot, symbolic_one_link, tolerance

import symdyn
from symdyn.codegen.backends import backend
from symdyn.codegen.emit import build
from symdyn.codegen.files import write_texts
from symdyn.codegen.modules import load_module
from symdyn.errors import SymdynError
from symdyn.verify import check as CHK
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values
from symdyn.verify.runners import OctaveRunner, find_octave

pytestmark = pytest.mark.octave

SLOW = pytest.mark.slow
IN_CI = bool(os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"))
ROBOTS = [
    "planar_2r",
    *(pytest.param(n, marks=SLOW) for n in ("one_link", "rp_arm", "puma560", "stanford_arm", "spatial_urdf")),
]


def _octave() -> str:
    octave = find_octave()
    if octave is None:
        if IN_CI:  # .ci/run installs Octave: a skip there would hide the target
            pytest.fail("GNU Octave is not installed in CI")
        pytest.skip("GNU Octave not installed (apt-get install octave)")
    return octave


def run_octave(code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [_octave(), "--no-gui", "--no-window-system", "--norc", "--quiet", "--eval", code],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
        env=dict(os.environ, DISPLAY=""),
    )


@lru_cache(maxsize=None)
def folder(name: str) -> Path:
    gen, _, _ = generated(name)
    write_texts(_WORK / name, backend("matlab").texts(gen.dynamics, gen.specs, None))
    return _WORK / name / "matlab"


@pytest.mark.parametrize("name", ROBOTS)
def test_matlab_functions_match_the_references_in_octave(name, tmp_path):
    octave = _octave()
    gen, _, _ = generated(name)
    r = robot(name)
    values = CHK.check_values(r)
    inputs = CHK.random_inputs(r.dof, 8, seed=5)
    results = OctaveRunner(folder(name), r, gen.specs, octave).run(inputs, values, tmp_path)
    tol = tolerance(name, 1e-9)
    for spec in gen.specs:
        ref = CHK.reference(r, values, spec.name, inputs)
        outs, status = results[spec.name]
        got = CHK.joined(outs)
        if not spec.inputs:
            got = np.broadcast_to(got, ref.shape)
        err = CHK.relative_error(np.asarray(got).reshape(ref.shape), ref)
        assert err <= tol, (spec.name, err)
        if spec.status:
            flat = np.asarray(ref).reshape(len(status), -1)
            assert np.array_equal(status != 0, np.isnan(flat).any(axis=1)), spec.name


def test_matlab_inputs_parameters_and_statuses(tmp_path):
    """Row vectors are taken, a wrong size is a one-line error naming the argument, parameters
    are overridden by name (unknown names refused), and the statuses are those of the C header."""
    path = folder("planar_2r")
    done = run_octave(
        f"addpath('{path}');"
        "[qdd, s] = planar_2r_forward_dynamics([0.1 0.2], [0.3; 0.4], [1 2]); printf('fd %.17g %.17g %d\\n', qdd, s);"
        "[Mx, s] = planar_2r_cartesian_mass_matrix([0.3 0]); printf('mx %d %d\\n', all(isnan(Mx(:))), s);"
        "[qdd, s] = planar_2r_forward_dynamics([0.1 0.2], [0 0], [1 2], planar_2r_params('m1', -1, 'm2', -1)); "
        "printf('pd %d %d\\n', all(isnan(qdd)), s);"
        "[qdd, s] = planar_2r_forward_dynamics([0.1 NaN], [0 0], [1 2]); printf('nan %d %d\\n', all(isnan(qdd)), s);"
        "p = planar_2r_params('g', 0); printf('g %.17g\\n', p.g);"
        "try, planar_2r_mass_matrix([1 2 3]); catch err, printf('size %s\\n', err.message); end;"
        "try, planar_2r_params('mass', 1); catch err, printf('param %s\\n', err.message); end;"
        "try, planar_2r_inverse_dynamics([1 2], [1 2]); catch err, printf('nargin %s\\n', err.message); end;"
        "try, planar_2r_inverse_dynamics([1 2], [1 2], {1, 2}); catch err, printf('cell %s\\n', err.message); end;"
        "try, planar_2r_inverse_dynamics([1 2], [1 2], [1 2], 5); catch err, printf('notp %s\\n', err.message); end;"
        "try, planar_2r_inverse_dynamics([1 2], [1 2], [1 2], struct('g', 1)); "
        "catch err, printf('lacks %s\\n', err.message); end;"
        "p = planar_2r_params(); p.G = 1;"
        "try, planar_2r_inverse_dynamics([1 2], [1 2], [1 2], p); catch err, printf('typo %s\\n', err.message); end;",
        tmp_path,
    )
    assert done.returncode == 0, done.stderr
    lines = {ln.split()[0]: ln.split(maxsplit=1)[1] for ln in done.stdout.splitlines() if ln.strip()}
    npm = load_module(generated("planar_2r")[2])
    qdd, status = npm.forward_dynamics([0.1, 0.2], [0.3, 0.4], [1.0, 2.0])
    got = [float(x) for x in lines["fd"].split()]
    assert np.allclose(got[:2], qdd, rtol=1e-14, atol=0) and got[2] == status == 0
    assert lines["mx"] == "1 1" and lines["pd"] == "1 1" and lines["nan"] == "1 2" and lines["g"] == "0"
    assert lines["size"] == "planar_2r_mass_matrix: q must have 2 elements, it has 3"
    assert lines["param"] == "planar_2r_params: unknown parameter mass (known: l1, l2, m1, m2, g)"
    assert lines["cell"] == "planar_2r_inverse_dynamics: qdd must be a real numeric vector of 2 elements, it is a cell"
    assert lines["notp"] == "planar_2r_inverse_dynamics: p must be a parameter struct, as planar_2r_params() returns"
    assert lines["lacks"] == "planar_2r_inverse_dynamics: p lacks the parameter l1 (make p with planar_2r_params)"
    assert lines["typo"] == "planar_2r_inverse_dynamics: p has the unknown field G (known: l1, l2, m1, m2, g)"
    assert "takes 3 arguments" in lines["nargin"]


def test_a_symbolic_parameter_must_be_given(tmp_path):
    gen, _, _ = symbolic_one_link()
    write_texts(tmp_path, backend("matlab").texts(gen.dynamics, gen.specs, None))
    values = {"m1": 1.5}
    npm = load_module(symbolic_one_link()[2])
    done = run_octave(
        f"addpath('{tmp_path / 'matlab'}');"
        "try, sym_link_mass_matrix(0.3); catch err, printf('%s\\n', err.message); end;"
        "M = sym_link_mass_matrix(0.3, sym_link_params('m1', 1.5)); printf('%.17g\\n', M);",
        tmp_path,
    )
    assert done.returncode == 0, done.stderr
    first, second = done.stdout.splitlines()
    assert first == "sym_link_params: the symbolic parameter m1 has no default: give it"
    assert float(second) == pytest.approx(float(npm.mass_matrix([0.3], params=values)[0, 0]), rel=1e-15)


@pytest.mark.parametrize(
    "yaml_edit, message",
    [
        (
            {"parameters": {"end": {"value": 1.0, "runtime": True}}},
            "parameters.end: the name cannot be a field of the MATLAB parameter struct",
        ),
        ({"name": "a" * 55}, "choose a shorter robot name"),
    ],
)
def test_names_matlab_cannot_take_are_refused_with_one_line(yaml_edit, message, tmp_path, monkeypatch):
    import yaml

    data = {
        "symdyn": 1,
        "name": "one",
        "gravity": [0, 0, -9.81],
        "parameters": {"m": 1.0},
        "links": [
            {"joint": "revolute", "mass": "m", "com": [0.1, 0, 0], "inertia": {"ixx": 0.1, "iyy": 0.1, "izz": 0.1}}
        ],
    }
    for key, value in yaml_edit.items():
        data[key] = {**data[key], **value} if isinstance(value, dict) else value
    if "end" in data["parameters"]:
        data["links"][0]["mass"] = "m*end"
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(data))
    from symdyn.codegen import emit

    def no_work(*args, **kwargs):
        raise AssertionError("functions were built before the names were checked")

    dyn = symdyn.derive(symdyn.load_robot(bad))
    with monkeypatch.context() as m:
        m.setattr(emit, "function_specs", no_work)  # refused before any function is built
        with pytest.raises(SymdynError, match=message):
            build(dyn, targets=("c", "matlab"), functions=["mass_matrix"])
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "derive",
            str(bad),
            "-o",
            str(tmp_path / "out"),
            "--targets",
            "c,matlab",
            "--quiet",
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1 and message in proc.stderr
    assert not (tmp_path / "out" / data["name"]).exists()  # nothing half-written


def _exercise(letter: str, tmp_path: Path) -> None:
    script = ROOT / "examples" / "matlab" / f"exercise_6{letter}.m"
    done = run_octave(f"out_dir = '{tmp_path}'; symdyn_generated = '{ROOT / 'generated'}'; run('{script}');", tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(f"6{letter.upper()}")


def test_matlab_exercise_6a_resolved_rate_inverse_dynamics(tmp_path):
    """6A in Octave: the joint path, the tip's straight line at 0.5 m/s and the torques equal the
    same scheme computed here with the numeric Newton-Euler."""
    _exercise("a", tmp_path)
    r = symdyn.load_robot(ROOT / "robots" / "planar_2r_steel.yaml")
    for case, g in (("nogravity", 0.0), ("gravity", 9.81)):
        data = np.loadtxt(tmp_path / f"exercise_6a_{case}.csv", delimiter=",")
        assert data.shape == (101, 12)
        values = parameter_values(r)
        values = {s: (g if s.name == "g" else v) for s, v in values.items()}
        chain = numeric_chain(r, values)
        L1, L2 = 1.0, 0.5
        for row in data[::10]:
            th, thd, thdd, pose, tau = row[1:3], row[3:5], row[5:7], row[7:10], row[10:12]
            J = np.array(
                [
                    [-L1 * np.sin(th[0]) - L2 * np.sin(th.sum()), -L2 * np.sin(th.sum())],
                    [L1 * np.cos(th[0]) + L2 * np.cos(th.sum()), L2 * np.cos(th.sum())],
                ]
            )
            assert np.allclose(J @ thd, [0.0, 0.5], atol=1e-12)  # the commanded tip velocity
            assert np.allclose(
                pose[:2],
                [L1 * np.cos(th[0]) + L2 * np.cos(th.sum()), L1 * np.sin(th[0]) + L2 * np.sin(th.sum())],
                atol=1e-12,
            )
            assert np.allclose(NE.inverse_dynamics(chain, th, thd, thdd), tau, rtol=1e-10, atol=1e-10)
        # theta_ddot = -J^-1 Jdot theta_dot keeps the tip velocity constant: the tip climbs 0.5 m in 1 s
        assert data[-1, 8] - data[0, 8] == pytest.approx(0.5, abs=5e-3)


def test_matlab_exercise_6b_snapshot_torques(tmp_path):
    _exercise("b", tmp_path)
    tau, G = np.loadtxt(tmp_path / "exercise_6b.csv", delimiter=",")
    r = symdyn.load_robot(ROOT / "robots" / "matlab_3r.yaml")
    chain = numeric_chain(r, parameter_values(r))
    th = np.radians([10.0, 20.0, 30.0])
    assert np.allclose(tau, NE.inverse_dynamics(chain, th, [1.0, 2.0, 3.0], [0.5, 1.0, 1.5]), rtol=1e-12, atol=1e-10)
    assert np.allclose(G, NE.inverse_dynamics(chain, th, np.zeros(3), np.zeros(3)), rtol=1e-12, atol=1e-10)


def test_matlab_exercise_6c_forward_dynamics_without_gravity(tmp_path):
    """6C in Octave (gravity cancelled by tau + G) follows symdyn.simulate on the arm with g = 0
    (the same RK4 steps), and its kinetic energy equals the work of the torques."""
    from symdyn.simulation import with_overrides

    _exercise("c", tmp_path)
    data = np.loadtxt(tmp_path / "exercise_6c.csv", delimiter=",")
    assert data.shape == (401, 8)
    r = with_overrides(symdyn.load_robot(ROOT / "robots" / "matlab_3r.yaml"), {"g": 0.0})
    sim = symdyn.simulate(
        r, np.radians([-60.0, 90.0, 30.0]), None, [20.0, 5.0, 1.0], t_end=4.0, dt=1e-3, method="rk4", every=0.01
    )
    assert np.allclose(data[:, 0], sim.t, atol=1e-12)
    assert np.allclose(data[:, 1:4], sim.q, atol=1e-8) and np.allclose(data[:, 4:7], sim.qd, atol=1e-8)
    power = data[:, 4:7] @ np.array([20.0, 5.0, 1.0])
    work = np.concatenate([[0.0], np.cumsum((power[1:] + power[:-1]) * np.diff(data[:, 0]) / 2)])
    assert np.allclose(data[:, 7], work, atol=2e-3 * max(1.0, work.max()))
