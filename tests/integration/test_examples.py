"""The C controller example compiles against the committed header and tracks its trajectory."""

import subprocess

import pytest
from support.shared import ROOT

from symdyn.verify.check import C_FLAGS, find_compiler

pytestmark = pytest.mark.compiler


def test_computed_torque_controller(tmp_path):
    cc = find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    exe = tmp_path / "computed_torque"
    src = ROOT / "examples" / "controller" / "computed_torque.c"
    build = subprocess.run(
        [cc, *C_FLAGS, "-I", str(ROOT / "generated" / "planar_3r"), str(src), "-o", str(exe), "-lm"],
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    errors = [float(line.split()[1]) for line in run.stdout.splitlines()[2:-1]]
    assert errors[0] > 0.5 and errors[-1] < 1e-3 and errors[-1] < errors[0] / 1000


def test_ilqr_example_on_the_puma_converges(tmp_path):
    """examples/ilqr/puma_ilqr.c: iLQR with the committed PUMA header's forward dynamics and its
    closed-form derivatives reaches the goal (cost down by 100x or more, no failed call)."""
    cc = find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    exe = tmp_path / "puma_ilqr"
    src = ROOT / "examples" / "ilqr" / "puma_ilqr.c"
    build = subprocess.run(
        [cc, *C_FLAGS, "-I", str(ROOT / "generated" / "puma560"), str(src), "-o", str(exe), "-lm"],
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    costs = [
        float(line.split("cost ")[1].split()[0])
        for line in run.stdout.splitlines()
        if line.startswith("iteration") and "cost " in line
    ]
    assert len(costs) >= 3 and all(b <= a for a, b in zip(costs, costs[1:])) and costs[-1] < costs[0] / 100
    final = [float(v) for v in run.stdout.split("final q:")[1].split("(")[0].split()]
    assert max(abs(a - b) for a, b in zip(final, [0.3, -0.4, 0.5, 0.2, -0.3, 0.1])) < 1e-2


def test_standing_quadruped_example(tmp_path):
    """examples/standing/standing.c: the least-squares inverse dynamics of Solo-12 standing on four
    feet (floating-base M, h, feet Jacobians and drifts, forward dynamics, derived here with
    --functions) holds it: every acceleration below 1e-9 and the vertical contact forces summing
    to its weight."""
    import sys

    cc = find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    feet = ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")
    functions = ",".join(
        ["dynamics_terms", "forward_dynamics", *(f"frame_{k}_{f}" for k in ("jacobian", "drift") for f in feet)]
    )
    subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "derive",
            str(ROOT / "examples" / "standing" / "solo12.yaml"),
            "-o",
            str(tmp_path),
            "--targets",
            "c",
            "--functions",
            functions,
            "--quiet",
        ],
        check=True,
        capture_output=True,
        cwd=ROOT,
    )
    exe = tmp_path / "standing"
    build = subprocess.run(
        [
            cc,
            *C_FLAGS,
            "-I",
            str(tmp_path / "solo12"),
            str(ROOT / "examples" / "standing" / "standing.c"),
            "-o",
            str(exe),
            "-lm",
        ],
        capture_output=True,
        text=True,
    )
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    weight = float(run.stdout.split("vertical contact force ")[1].split()[0])
    import symdyn

    robot = symdyn.load_robot(ROOT / "examples" / "standing" / "solo12.yaml")
    mass = float(robot.base.mass) + sum(float(lk.mass) for lk in robot.links)
    assert abs(weight - 9.81 * mass) < 1e-9 * weight
    assert float(run.stdout.split("largest acceleration (base, joints, feet) ")[1].split()[0]) < 1e-9
