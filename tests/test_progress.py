"""Progress on stderr (symdyn/progress.py): stages, steps, the heartbeat, the terminal status
line, silence by default and with --quiet, and the longest quiet gap of a real 6-dof derive."""

from __future__ import annotations

import io
import re
import subprocess
import sys
import time

import pytest
from support.shared import ROOT

from symdyn import progress
from symdyn.progress import Progress, reporting


def test_library_calls_are_silent_and_stages_are_still_timed(capsys):
    times: dict[str, float] = {}
    with progress.stage("work", times=times):
        progress.step("part")
        time.sleep(0.01)
    assert times["work"] >= 0.01
    assert capsys.readouterr() == ("", "")


def test_plain_lines_for_stages_and_steps():
    out = io.StringIO()
    with reporting(Progress("arm", out, tty=False)):
        with progress.stage("optimize", total=3):
            for name in ("inverse_dynamics", "mass_matrix", "gravity_terms"):
                progress.step(name)
        with progress.stage("emit_c"):
            pass
    lines = out.getvalue().splitlines()
    assert [re.sub(r"\(elapsed .*\)", "", line).strip() for line in lines[:3]] == [
        "arm: optimize 1/3 inverse_dynamics",
        "arm: optimize 2/3 mass_matrix",
        "arm: optimize 3/3 gravity_terms",
    ]
    assert re.fullmatch(r"arm: optimize \d+\.\d\d s \(elapsed \d+\.\d\d s\)", lines[3])
    assert lines[4].startswith("arm: emit_c ") and len(lines) == 5
    assert "\r" not in out.getvalue()


def test_a_long_step_gets_heartbeat_lines():
    out = io.StringIO()
    with reporting(Progress("arm", out, tty=False, heartbeat=0.2)):
        with progress.stage("compile"):
            time.sleep(1.0)
    lines = out.getvalue().splitlines()
    beats = [line for line in lines if "so far" in line]
    assert len(beats) >= 3, lines  # one every 0.2 s of silence
    assert all(line.startswith("arm: compile ") for line in beats)
    assert lines[-1].startswith("arm: compile ") and "so far" not in lines[-1]


def test_no_heartbeat_between_stages():
    out = io.StringIO()
    with reporting(Progress("arm", out, tty=False, heartbeat=0.1)):
        with progress.stage("a"):
            pass
        time.sleep(0.5)  # nothing running: nothing to report
    assert len(out.getvalue().splitlines()) == 1


def test_terminal_status_line_is_redrawn_in_place_and_cleared():
    out = io.StringIO()
    with reporting(Progress("arm", out, tty=True)):
        with progress.stage("optimize", total=4):
            progress.step("inverse_dynamics")
            status = out.getvalue().rsplit("\r", 1)[-1]
            assert status.startswith("arm: optimize [#####...............] 1/4 after inverse_dynamics")
            progress.step("mass_matrix")
    text = out.getvalue()
    assert "\r" in text and "[##########..........] 2/4 after mass_matrix" in text
    # finished lines are whole lines; the status line is wiped at the end
    assert re.search(r"arm: optimize \d+\.\d\d s \(elapsed", text)
    assert text.rsplit("\n", 1)[-1].strip() == ""  # no status line left behind


def test_an_exception_leaves_no_line_for_the_stage():
    out = io.StringIO()
    with pytest.raises(KeyError):
        with reporting(Progress("arm", out, tty=False)):
            with progress.stage("optimize"):
                raise KeyError("x")
    assert out.getvalue() == ""


def _timed_lines(args: list[str]) -> tuple[list[tuple[float, str]], int]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "symdyn", *args], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    start = time.monotonic()
    lines = [(0.0, "")]
    for line in proc.stderr:
        lines.append((time.monotonic() - start, line.rstrip("\n")))
    proc.wait(timeout=300)
    lines.append((time.monotonic() - start, "<exit>"))
    return lines, proc.returncode


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
def test_a_6_dof_derive_never_goes_quiet_for_10_s(tmp_path):
    """The PUMA 560 (cheap: about 6 s) with one process: every stage and every function is reported."""
    lines, rc = _timed_lines(["derive", "robots/puma560.yaml", "-o", str(tmp_path), "--jobs", "1"])
    assert rc == 0
    gaps = [b[0] - a[0] for a, b in zip(lines, lines[1:])]
    assert max(gaps) < 10.0, (max(gaps), lines)
    text = [line for _, line in lines]
    steps = [line for line in text if re.match(r"puma560: optimize \d+/\d+ ", line)]
    total = int(re.match(r"puma560: optimize \d+/(\d+)", steps[0]).group(1))
    assert len(steps) == total >= 15 and any("inverse_dynamics" in s for s in steps)
    for stage in ("kinematics", "newton_euler", "optimize", "emit_c", "emit_python"):
        assert any(re.match(rf"puma560: {stage}(: [^0-9]+)? \d+\.\d\d s", line) for line in text), stage


def test_quiet_derive_and_check_print_no_progress(tmp_path):
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "derive", "robots/planar_2r.yaml", "-o", str(tmp_path), "--quiet"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0 and done.stderr == ""
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "check", "robots/one_link.yaml", "--quiet", "--states", "3"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0 and done.stderr == "" and "one_link: ok" in done.stdout


def test_check_reports_its_stages():
    lines, rc = _timed_lines(["check", "robots/planar_2r.yaml", "--states", "3"])
    assert rc == 0
    text = [line for _, line in lines]
    for stage in ("derive", "Newton-Euler = Lagrange", "build", "compile", "compare"):
        assert any(re.match(rf"planar_2r: {stage} \d+\.\d\d s", line) for line in text), (stage, text)
    assert any(re.match(r"planar_2r: compare \d+/\d+ mass_matrix", line) for line in text)


def test_no_stage_is_listed_twice_without_saying_why():
    """A URDF chain is probed in its own frames and in modified-DH frames, a small symbolic arm
    also by Craig's recursion: each stage line says which part it is, and every line is one of a
    kind; the times still add up under the stage's name."""
    import symdyn

    urdf_arm = {
        "symdyn": 1,
        "name": "u",
        "convention": "urdf",
        "gravity": [0, 0, -9.81],
        "links": [
            {
                "joint": "revolute",
                "origin": {"xyz": [0, 0, 0.1], "rpy": [0, 0, 0]},
                "axis": [0, 0, 1],
                "mass": 1,
                "com": [0.1, 0, 0],
            },
            {
                "joint": "revolute",
                "origin": {"xyz": [0.3, 0, 0], "rpy": [1.5707963267948966, 0, 0]},
                "axis": [0, 0, 1],
                "mass": 1,
                "com": [0.1, 0, 0],
            },
        ],
    }
    for robot in (symdyn.load_robot(urdf_arm), symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")):
        out = io.StringIO()
        with reporting(Progress(robot.name, out, tty=False)):
            dyn = symdyn.derive(robot)
        names = [re.sub(r" \d+\.\d\d s \(elapsed .*\)$", "", line) for line in out.getvalue().splitlines()]
        assert len(names) == len(set(names)), names
        assert sum(1 for n in names if n.startswith(f"{robot.name}: newton_euler")) == 2, names
        assert {"kinematics", "newton_euler"} <= set(dyn.stage_seconds)
