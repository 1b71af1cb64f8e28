"""End-to-end runs of `symdyn validate`, `--version` and `--help` in a subprocess."""

import subprocess
import sys
from pathlib import Path

import pytest

import symdyn

ROOT = Path(__file__).resolve().parents[2]
ROBOTS = sorted((ROOT / "robots").glob("*.yaml"))


def run(*args, cwd=ROOT):
    proc = subprocess.run([sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=cwd)
    return proc.returncode, proc.stdout, proc.stderr


def test_version():
    code, out, _ = run("--version")
    assert code == 0 and out.strip() == f"symdyn {symdyn.__version__}"


def test_help_lists_validate():
    code, out, _ = run("--help")
    assert code == 0 and "validate" in out


def test_validate_planar_2r_summary():
    code, out, err = run("validate", "robots/planar_2r.yaml")
    assert code == 0, err
    assert out.splitlines() == [
        "robots/planar_2r.yaml: ok",
        "  name:        planar_2r",
        "  dof:         2 (RR)",
        "  joints:      revolute, revolute",
        "  convention:  modified_dh",
        "  parameters:  runtime: l1=0.5, l2=0.4, m1=2, m2=1, g=9.81",
        "  total mass:  3 kg",
        "  task:        vx, vy in the tool frame",
    ]
    assert err == ""


def test_validate_numeric_robot_prints_total_mass_and_kinds():
    code, out, _ = run("validate", "robots/planar_2r_steel.yaml")
    assert code == 0
    assert "  parameters:  constant: rho=7806, w=0.05, t=0.05, L1=1, L2=0.5; runtime: g=9.81" in out
    # 7806 kg/m^3 * (1.0 + 0.5) m * 0.05 m * 0.05 m
    assert f"  total mass:  {7806 * 1.5 * 0.05 * 0.05:.6g} kg" in out


def test_validate_every_shipped_robot_strict():
    code, out, err = run("validate", "--strict", *map(str, ROBOTS))
    assert code == 0, err
    assert out.count(": ok") == len(ROBOTS)


def test_invalid_file_one_line_exit_1(tmp_path):
    bad = tmp_path / "x.yaml"
    bad.write_text(
        "symdyn: 1\nname: x\nlinks:\n  - {joint: revolute, mass: 1, inertia: {ixx: [1, 2], iyy: 1, izz: 1}}\n"
    )
    code, out, err = run("validate", str(bad))
    assert code == 1 and out == ""
    assert err == f"{bad}: links[0].inertia.ixx: must be a number or expression, got [1, 2]\n"
    assert "Traceback" not in err


def test_mixed_files_report_each_and_fail(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("symdyn: 3\n")
    code, out, err = run("validate", "robots/one_link.yaml", str(bad), "missing.yaml")
    assert code == 1
    assert "robots/one_link.yaml: ok" in out
    assert err.splitlines() == [
        f"{bad}: symdyn: unsupported schema version 3 (this symdyn reads version 1)",
        "missing.yaml: file not found",
    ]


def test_warning_exit_0_but_strict_exit_1(tmp_path):
    f = tmp_path / "w.yaml"
    f.write_text("symdyn: 1\nname: w\nlinks:\n  - {joint: revolute, mass: 1, com: [1, 0, 0], theta: 90}\n")
    code, out, err = run("validate", str(f))
    assert code == 0 and ": ok" in out
    assert (
        err
        == f"{f}: links[0].theta: warning: angle 90 rad is larger than 2*pi: degrees? (set 'units: {{angle: deg}}')\n"
    )
    code, out, err = run("validate", "--strict", str(f))
    assert code == 1 and out == ""
    assert err == f"{f}: links[0].theta: angle 90 rad is larger than 2*pi: degrees? (set 'units: {{angle: deg}}')\n"


@pytest.mark.parametrize("args", [("validate",), ("validate", "--bogus", "robots/one_link.yaml"), ("nosuchcommand",)])
def test_usage_errors_exit_2(args):
    code, _, err = run(*args)
    assert code == 2 and "Usage:" in err


def test_a_closed_pipe_ends_quietly():
    """validate robots/*.yaml | head -1: the reader goes away after one line; symdyn stops without a
    message, with the status of a program ended by SIGPIPE (128 + 13), not as a failure (1)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "symdyn", "validate", *map(str, ROBOTS * 4)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=ROOT,
    )
    first = proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read()
    code = proc.wait(timeout=120)
    assert first.endswith(b": ok\n") and err == b"", err
    assert code in (0, 141), code  # 0 only when everything fitted in the pipe before it closed
