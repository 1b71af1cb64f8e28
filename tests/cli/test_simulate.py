"""End-to-end `symdyn simulate`."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args, pre=""):
    code = pre + "from symdyn.cli import main; import sys; sys.argv = ['symdyn'] + sys.argv[1:]; main()"
    proc = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, cwd=ROOT)
    return proc.returncode, proc.stdout, proc.stderr


def test_csv_header_units_and_samples(tmp_path):
    out = tmp_path / "run.csv"
    code, stdout, err = run(
        "simulate",
        "robots/planar_3r.yaml",
        "--q0",
        "30,30,10",
        "--deg",
        "--tau",
        "0,0,0",
        "--duration",
        "0.5",
        "--dt",
        "0.001",
        "--every",
        "0.1",
        "--csv",
        str(out),
    )
    assert code == 0, err
    lines = out.read_text().splitlines()
    assert lines[0] == "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3"
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    assert data.shape == (6, 13)
    np.testing.assert_allclose(data[:, 0], [0, 0.1, 0.2, 0.3, 0.4, 0.5], atol=1e-12)
    np.testing.assert_allclose(data[0, 1:4], np.radians([30, 30, 10]), rtol=1e-15)  # CSV in radians
    assert "final q = [" in stdout and "(deg)" in stdout


def test_set_gravity_and_tau_file(tmp_path):
    table = tmp_path / "tau.csv"
    table.write_text("t,tau1,tau2,tau3\n0,20,5,1\n10,20,5,1\n")
    out = tmp_path / "run.csv"
    code, _, err = run(
        "simulate",
        "robots/matlab_3r.yaml",
        "--q0",
        "-60,90,30",
        "--deg",
        "--tau-file",
        str(table),
        "--duration",
        "0.2",
        "--gravity",
        "0,0,0",
        "--csv",
        str(out),
        "--integrator",
        "rk45",
        "--dt",
        "0.01",
    )
    assert code == 0, err
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 10:13], np.tile([20, 5, 1], (len(data), 1)))
    code2, _, err2 = run(
        "simulate",
        "robots/matlab_3r.yaml",
        "--q0",
        "-60,90,30",
        "--deg",
        "--tau",
        "20,5,1",
        "--duration",
        "0.2",
        "--set",
        "g=0",
        "--csv",
        str(tmp_path / "b.csv"),
        "--integrator",
        "rk45",
        "--dt",
        "0.01",
    )
    assert code2 == 0, err2
    np.testing.assert_allclose(np.loadtxt(tmp_path / "b.csv", delimiter=",", skiprows=1), data, rtol=1e-12, atol=1e-12)


def test_plot(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "p.png"
    code, _, err = run(
        "simulate", "robots/one_link.yaml", "--q0", "0", "--tau", "1", "--duration", "0.1", "--plot", str(png)
    )
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_without_matplotlib_says_how_to_install(tmp_path):
    code, out, err = run(
        "simulate",
        "robots/one_link.yaml",
        "--q0",
        "0",
        "--tau",
        "1",
        "--duration",
        "0.1",
        "--plot",
        str(tmp_path / "p.png"),
        pre="import sys; sys.modules['matplotlib'] = None; ",
    )
    assert code == 1 and out == ""
    assert err.strip() == "--plot: plotting needs matplotlib: pip install 'symdyn[plot]' (or pip install matplotlib)"


@pytest.mark.parametrize(
    "args, fragment",
    [
        (("--q0", "0,0", "--tau", "1", "--duration", "1"), "Invalid value for '--q0': needs 1 values"),
        (("--tau", "1", "--tau-file", "robots/one_link.yaml"), "give at most one of --tau and --tau-file"),
        (("--q0", "x", "--tau", "1", "--duration", "1"), "comma-separated numbers"),
        (("--q0", "0", "--tau", "1", "--duration", "1", "--set", "mass=2"), "unknown parameter 'mass'"),
    ],
)
def test_usage_and_input_errors(args, fragment):
    code, _, err = run("simulate", "robots/one_link.yaml", *args)
    assert code in (1, 2) and fragment in err and "Traceback" not in err


TEXTBOOK = ["one_link", "planar_2r", "planar_2r_steel", "planar_3r", "rp_arm", "matlab_3r", "stanford_arm"]


@pytest.mark.parametrize("name", TEXTBOOK)
def test_every_textbook_robot_simulates_with_no_flags(name, tmp_path):
    """From q = 0 at rest with no torque for 1 s: the defaults of the description and of the command."""
    import re

    import symdyn

    out = tmp_path / "run.csv"
    code, stdout, err = run("simulate", f"robots/{name}.yaml", "--csv", str(out), "--quiet")
    assert code == 0 and err == "", err
    m = re.search(rf"{name}: rk4, dt = 0.001 s, 1001 samples over 1 s; energy (\S+) J -> (\S+) J", stdout)
    assert m, stdout
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    robot = symdyn.load_robot(ROOT / "robots" / f"{name}.yaml")
    n = robot.dof
    assert data.shape == (1001, 1 + 4 * n) and np.all(data[0, 1 : 1 + 2 * n] == 0) and np.all(data[:, -n:] == 0)
    frictionless = all(float(link.friction.viscous) == 0 and float(link.friction.coulomb) == 0 for link in robot.links)
    e0, e1 = float(m.group(1)), float(m.group(2))
    if frictionless:  # no torque, no friction: the energy is conserved (6.69-6.74)
        assert abs(e1 - e0) <= 1e-6 * max(1.0, abs(e0)), (e0, e1)
    moved = np.abs(data[-1, 1 : 1 + n]).max()
    has_gravity = any(str(c) != "0" for c in robot.gravity)
    assert (moved > 1e-3) == has_gravity, (moved, robot.gravity)  # falls under gravity, stays without it


@pytest.mark.parametrize(
    "table, words",
    [
        ("t,tau1\n0,1\n0.5,5O\n1,0\n", "line 3, column 2 (tau1): '5O' is not a number"),  # a letter O
        ("0,1\n0.5,\n1,0\n", "line 2, column 2 (tau1): empty cell"),
        ("0,1\n0.5\n1,0\n", "line 2: 1 cell, expected 2 (t, tau1..tau1)"),
        ("O,1O\n0,1\n", "line 1, column 1 (t): 'O' is not a number"),  # letter-O typos are no header
        ("t;tau1\n0;1\n", "line 1: the cells are separated by semicolons: separate them by commas"),
        ("0\t1\n", "line 1: the cells are separated by tabs"),
        ("0,1\n0.5,nan\n1,0\n", "line 2, column 2 (tau1): 'nan' is not a finite number"),
        ("0,1\n0.5,inf\n", "line 2, column 2 (tau1): 'inf' is not a finite number"),
        ("0,1\n0.5,2\n0.5,3\n", "line 3, column 1 (t): time 0.5 s does not increase (line 2 has 0.5 s)"),
        ("0,1\n0.2,2\n0.1,3\n", "line 3, column 1 (t): time 0.1 s does not increase"),
        ("0,1,2\n", "line 1: 3 cells, expected 2"),
        ("t,tau1,tau2\n0,1\n", "line 1: the header has 3 columns, the table needs 2"),
        ("# nothing\n\n", "no rows"),
    ],
)
def test_a_torque_table_with_a_bad_cell_is_a_one_line_error_and_writes_nothing(tmp_path, table, words):
    """A cell that does not parse, a missing cell, a time that does not increase or a value that
    is not finite: one line naming the line and the column (such rows used to be dropped and
    interpolated over, exit 0)."""
    path = tmp_path / "tau.csv"
    path.write_text(table)
    out = tmp_path / "run.csv"
    code, stdout, err = run(
        "simulate", "robots/one_link.yaml", "--tau-file", str(path), "--duration", "1", "--csv", str(out)
    )
    assert code == 1 and err.count("\n") == 1 and f"{path}: {words}" in err and "Traceback" not in err, err
    assert not out.exists() and stdout == ""


def test_a_torque_table_that_ends_early_or_starts_late_is_held_with_a_warning(tmp_path):
    path = tmp_path / "tau.csv"
    path.write_text("\ufefft,tau1\r\n# a comment\r\n0.02,1\r\n\r\n0.05,2\r\n")  # a BOM and CRLF line ends too
    out = tmp_path / "run.csv"
    code, _, err = run(
        "simulate",
        "robots/one_link.yaml",
        "--tau-file",
        str(path),
        "--duration",
        "0.1",
        "--every",
        "0.01",
        "--csv",
        str(out),
    )
    assert (
        code == 0 and "the table ends at t = 0.05 s, before the end of the run (0.1 s): its last row is held" in err
    ), err
    assert "the table starts at t = 0.02 s, after the start of the run: its first row is held before" in err
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, -1], [1, 1, 1, 4 / 3, 5 / 3, 2, 2, 2, 2, 2, 2])  # held, linear, held


def test_rk45_past_its_step_bound_stops_with_one_line_naming_a_fixed_step_method():
    lowered = "import symdyn.simulation as S; S.RK45_MIN_STEPS = S.RK45_STEPS_PER_SECOND = 500; "  # a short test
    code, out, err = run(
        "simulate",
        "robots/planar_2r.yaml",
        "--tau",
        "1e6,0",
        "--integrator",
        "rk45",
        "--duration",
        "0.1",
        "--quiet",
        pre=lowered,
    )
    assert code == 1 and err.count("\n") == 1 and "Traceback" not in err, err
    assert "robots/planar_2r.yaml: rk45 took more than 500 steps (accepted and rejected)" in err
    assert "too fast or stiff for its tolerances" in err and "--integrator rk4" in err


@pytest.mark.parametrize(
    "args",
    [
        ["--duration", "-1"],
        ["--dt", "0"],
        ["--every", "-0.1"],
        ["--q0", "0,"],
        ["--tau", ",1"],
        ["--set", "l1=1,2"],
        ["--gravity", "0,0,"],
    ],
)
def test_bad_option_values_are_usage_errors(args):
    code, out, err = run("simulate", "robots/planar_2r.yaml", *args)
    assert code == 2 and err.startswith("Usage: symdyn simulate") and "Error: Invalid value for" in err and out == "", (
        err
    )


def test_outputs_are_never_an_input_nor_each_other(tmp_path):
    robot = tmp_path / "r.yaml"
    robot.write_text((ROOT / "robots" / "one_link.yaml").read_text())
    before = robot.read_bytes()
    code, _, err = run("simulate", str(robot), "--csv", str(robot))
    assert code == 1 and f"{robot}: --csv: is an input of this command" in err and robot.read_bytes() == before
    code, _, err = run("simulate", str(robot), "--csv", str(tmp_path / "x.out"), "--plot", str(tmp_path / "x.out"))
    assert code == 2 and "--csv and --plot name the same file" in err


@pytest.mark.slow  # (the default run stays within its 8 minutes; CI runs it)
def test_method_is_a_deprecated_alias_of_integrator(tmp_path):
    """simulate --integrator names the time integrator (elsewhere --method is the formulation);
    --method still works, says it is deprecated, and gives the same samples."""
    outs = []
    for flag in ("--integrator", "--method"):
        csv = tmp_path / f"{flag[2:]}.csv"
        code, out, err = run(
            "simulate", "robots/planar_2r.yaml", flag, "euler", "--duration", "0.01", "--csv", str(csv)
        )
        assert code == 0, err
        assert ("deprecated: use --integrator" in err) == (flag == "--method")
        outs.append(csv.read_text())
    assert outs[0] == outs[1] and "euler" in out
    code, _, err = run(
        "simulate",
        "robots/planar_2r.yaml",
        "--method",
        "euler",
        "--integrator",
        "rk45",
        "--duration",
        "0.01",
        "--quiet",
    )
    assert code != 0 and "disagree" in err and "Traceback" not in err


def test_a_robot_with_a_mimic_joint_simulates_in_its_coordinates(tmp_path):
    """A mimic joint is no coordinate: --q0 takes one angle per coordinate (--deg converts
    them), and the run and its CSV have the coordinates only."""
    import yaml

    link = {
        "joint": "revolute",
        "mass": 1.0,
        "com": [0.1, 0.0, 0.0],
        "inertia": {"ixx": 0.01, "iyy": 0.01, "izz": 0.01},
    }
    text = {
        "symdyn": 1,
        "name": "mimic_pair",
        "convention": "urdf",
        "gravity": [0, 0, -9.81],
        "links": [
            {"name": "a", **link, "axis": [0, 1, 0]},
            {"name": "b", "parent": "base", **link, "axis": [0, 1, 0]},
            {"name": "c", "parent": "a", **link, "axis": [0, 1, 0], "mimic": {"link": "a", "multiplier": -1}},
        ],
    }
    path = tmp_path / "mimic_pair.yaml"
    path.write_text(yaml.safe_dump(text))
    out = tmp_path / "run.csv"
    code, stdout, err = run(
        "simulate", str(path), "--q0", "30,-20", "--deg", "--duration", "0.02", "--dt", "0.001", "--csv", str(out)
    )
    assert code == 0, err
    header = out.read_text().splitlines()[0].split(",")
    assert len(header) == 1 + 4 * 2, header  # t, then q, qd, qdd and tau of the two coordinates
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[0, 1:3], np.radians([30, -20]), rtol=1e-15)
