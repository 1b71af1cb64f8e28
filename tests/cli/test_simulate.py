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
    code, stdout, err = run("simulate", "robots/planar_3r.yaml", "--q0", "30,30,10", "--deg", "--tau", "0,0,0",
                            "--duration", "0.5", "--dt", "0.001", "--every", "0.1", "--csv", str(out))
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
    code, _, err = run("simulate", "robots/matlab_3r.yaml", "--q0", "-60,90,30", "--deg", "--tau-file", str(table),
                       "--duration", "0.2", "--gravity", "0,0,0", "--csv", str(out), "--method", "rk45", "--dt", "0.01")
    assert code == 0, err
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    np.testing.assert_allclose(data[:, 10:13], np.tile([20, 5, 1], (len(data), 1)))
    code2, _, err2 = run("simulate", "robots/matlab_3r.yaml", "--q0", "-60,90,30", "--deg", "--tau", "20,5,1",
                         "--duration", "0.2", "--set", "g=0", "--csv", str(tmp_path / "b.csv"), "--method", "rk45", "--dt", "0.01")
    assert code2 == 0, err2
    np.testing.assert_allclose(np.loadtxt(tmp_path / "b.csv", delimiter=",", skiprows=1), data, rtol=1e-12, atol=1e-12)


def test_plot(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "p.png"
    code, _, err = run("simulate", "robots/one_link.yaml", "--q0", "0", "--tau", "1", "--duration", "0.1", "--plot", str(png))
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_without_matplotlib_says_how_to_install(tmp_path):
    code, out, err = run("simulate", "robots/one_link.yaml", "--q0", "0", "--tau", "1", "--duration", "0.1", "--plot", str(tmp_path / "p.png"),
                         pre="import sys; sys.modules['matplotlib'] = None; ")
    assert code == 1 and out == ""
    assert err.strip() == "--plot: plotting needs matplotlib: pip install 'symdyn[plot]' (or pip install matplotlib)"


@pytest.mark.parametrize("args, fragment", [
    (("--q0", "0,0", "--tau", "1", "--duration", "1"), "--q0 needs 1 values"),
    (("--tau", "1", "--tau-file", "robots/one_link.yaml"), "give at most one of --tau and --tau-file"),
    (("--q0", "x", "--tau", "1", "--duration", "1"), "comma-separated numbers"),
    (("--q0", "0", "--tau", "1", "--duration", "1", "--set", "mass=2"), "unknown parameter 'mass'"),
])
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
    assert data.shape == (1001, 1 + 4 * n) and np.all(data[0, 1:1 + 2 * n] == 0) and np.all(data[:, -n:] == 0)
    frictionless = all(float(link.friction.viscous) == 0 and float(link.friction.coulomb) == 0 for link in robot.links)
    e0, e1 = float(m.group(1)), float(m.group(2))
    if frictionless:  # no torque, no friction: the energy is conserved (6.69-6.74)
        assert abs(e1 - e0) <= 1e-6 * max(1.0, abs(e0)), (e0, e1)
    moved = np.abs(data[-1, 1:1 + n]).max()
    has_gravity = any(str(c) != "0" for c in robot.gravity)
    assert (moved > 1e-3) == has_gravity, (moved, robot.gravity)  # falls under gravity, stays without it
