"""The README's commands do what it says: the quickstart leaves a fresh clone clean, the next
steps run on the shipped robot, "Your own robot" goes from a URDF to a header with the names it
gives, and the printed examples (validate, its errors, the import summary) are real output."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from support.shared import ROOT

README = (ROOT / "README.md").read_text()


def blocks() -> list[tuple[int, str, str]]:
    """(offset, info string, text) of every fenced block of the README."""
    return [(m.start(), m.group(1), m.group(2)) for m in re.finditer(r"^```(\w*)\n(.*?)^```", README, re.M | re.S)]


def block_after(marker: str, info: str | None = None) -> str:
    at = README.index(marker)
    return next(text for start, kind, text in blocks() if start > at and (info is None or kind == info))


def commands(text: str) -> list[list[str]]:
    """The commands of a shell block, comments dropped, `.venv/bin/symdyn` and `$ symdyn` run
    with this interpreter."""
    out = []
    for line in text.splitlines():
        line = line.removeprefix("$ ").strip()
        if not line or line.startswith("#"):
            continue
        words = shlex.split(line, comments=True)
        if words[0] in (".venv/bin/symdyn", "symdyn"):
            words = [sys.executable, "-m", "symdyn", *words[1:]]
        out.append(words)
    return out


def run(words: list[str], cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run(words, cwd=cwd, capture_output=True, text=True, timeout=timeout)


def fresh_clone(tmp_path: Path) -> Path:
    """A clone of this checkout with its working tree as it is (uncommitted edits included) committed."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout")
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True, capture_output=True)
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                            capture_output=True, check=True).stdout.decode().split("\0")
    for name in filter(None, listed):
        src, dst = ROOT / name, clone / name
        if src.is_file():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
        elif dst.exists():  # deleted in the working tree
            dst.unlink()
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@example.com"]
    subprocess.run([*git, "add", "-A"], cwd=clone, check=True, capture_output=True)
    subprocess.run([*git, "commit", "-q", "--allow-empty", "-m", "working tree"], cwd=clone, check=True, capture_output=True)
    return clone


def porcelain(clone: Path) -> str:
    return subprocess.run(["git", "status", "--porcelain"], cwd=clone, capture_output=True, text=True, check=True).stdout


def test_the_readme_starts_with_the_two_commands():
    first, second = [text for _, kind, text in blocks()[:2]]
    assert README.index("```sh") < README.index("\n## ")
    assert first.strip().endswith(".venv/bin/symdyn derive robots/planar_2r.yaml -o generated")
    assert second.strip().endswith(".venv/bin/pytest -q") and "pip install" in second
    # .ci/run runs exactly the README's test command
    assert "\n.venv/bin/pytest -q\n" in (ROOT / ".ci" / "run").read_text()


def test_quickstart_leaves_a_fresh_clone_clean(tmp_path):
    clone = fresh_clone(tmp_path)
    assert porcelain(clone) == ""
    derive = commands(blocks()[0][2].split("&&")[-1])[0]
    done = run(derive, clone)
    assert done.returncode == 0, done.stderr
    assert "planar_2r_inverse_dynamics: 20 mul" in done.stdout and "planar_2r: optimize" in done.stderr
    assert porcelain(clone) == "", "the quickstart changed committed files"


@pytest.mark.slow
def test_quickstart_command_as_written_in_a_fresh_venv(tmp_path):
    """README command 1 exactly as written (a new .venv, pip install .), then the next steps with it."""
    clone = fresh_clone(tmp_path)
    done = subprocess.run(["bash", "-c", blocks()[0][2]], cwd=clone, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr[-3000:]
    assert porcelain(clone) == ""
    done = subprocess.run(["bash", "-ec", block_after("Next, with the same", "sh")], cwd=clone, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "planar_2r: ok" in done.stdout and r"\tau_{1}" in done.stdout
    assert porcelain(clone) == "", "the next steps changed the checkout"


def test_next_steps_run_on_the_shipped_robot(tmp_path):
    steps = commands(block_after("Next, with the same", "sh"))
    assert [w[3] for w in steps] == ["simulate", "check", "latex"]
    outputs = []
    for words in steps:  # in another directory: the robot by its path, the .tex written there
        words = [str(ROOT / w) if w.startswith("robots/") else w for w in words]
        done = run(words, tmp_path)
        assert done.returncode == 0, (words, done.stderr)
        outputs.append(done.stdout)
    sim, check, latex = outputs
    assert re.search(r"planar_2r: rk4, dt = 0.001 s, 1001 samples over 1 s; energy -?[\d.e+-]+ J -> -?[\d.e+-]+ J", sim)
    assert "planar_2r: ok" in check
    assert r"\tau_{1}" in latex and r"\ddot{\theta}_{1}" in latex


SMALL_ARM = """<?xml version="1.0"?>
<robot name="acme_arm_description">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0 0 0.15"/><mass value="2"/><inertia ixx="0.02" iyy="0.02" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.12 0 0"/><mass value="1"/><inertia ixx="0.002" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="flange"/>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="2" effort="40"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0 0 0.3" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="20"/></joint>
  <joint name="tool" type="fixed"><parent link="fore"/><child link="flange"/><origin xyz="0.25 0 0"/></joint>
</robot>
"""


def test_your_own_robot_goes_from_a_urdf_to_a_header_named_as_the_readme_says(tmp_path):
    (tmp_path / "my_arm.urdf").write_text(SMALL_ARM)
    steps = commands(block_after("## Your own robot", "sh"))
    assert all("robots/" not in w or "my_robots/" in w for step in steps for w in step)  # not into the shipped robots/
    assert [w[3] for w in steps] == ["import-urdf", "check", "derive"]
    outputs = []
    for words in steps:
        done = run(words, tmp_path)
        assert done.returncode == 0, (words, done.stderr)
        outputs.append(done)
    assert outputs[0].stdout.splitlines()[0] == "wrote my_robots/my_arm.yaml"
    assert "  chain:    base -> flange, 2 dof (RR): shoulder, elbow" in outputs[0].stdout
    assert "my_arm: ok" in outputs[1].stdout
    for name in ("my_arm_dynamics.h", "my_arm_dynamics.py", "report.json"):
        assert (tmp_path / "generated" / "my_arm" / name).is_file(), name
    assert "my_arm_inverse_dynamics(" in (tmp_path / "generated" / "my_arm" / "my_arm_dynamics.h").read_text()


def test_the_validate_example_is_real_output():
    block = block_after("## Validation")
    lines = block.splitlines()
    assert lines[0] == "$ symdyn validate robots/planar_3r.yaml"
    done = run(commands(lines[0])[0], ROOT)
    assert done.returncode == 0 and done.stdout.splitlines() == lines[1:]


def test_the_error_examples_are_real_output(tmp_path):
    """The three one-line errors under "Invalid input", made from planar_3r."""
    expected = block_after("Invalid input gives one line").splitlines()
    base = yaml.safe_load((ROOT / "robots" / "planar_3r.yaml").read_text())
    edits = [
        lambda d: d["links"][2].__setitem__("inertia", {"ixx": [1, 2], "iyy": 1, "izz": 1}),
        lambda d: d["links"][0].__setitem__("masss", d["links"][0].pop("mass")),
        lambda d: d["links"][1].__setitem__("inertia", {"ixx": -1, "iyy": 1, "izz": 3}),
    ]
    (tmp_path / "robots").mkdir()
    got = []
    for edit in edits:
        doc = yaml.safe_load(yaml.safe_dump(base))
        edit(doc)
        (tmp_path / "robots" / "x.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
        done = run([sys.executable, "-m", "symdyn", "validate", "robots/x.yaml"], tmp_path)
        assert done.returncode == 1 and done.stdout == ""
        got.append(done.stderr.strip())
    assert got == expected


def test_the_import_summary_example_is_real_output(tmp_path):
    block = block_after("After writing, it prints the chain it took").splitlines()
    words = commands(block[0])[0]
    from support import urdf_models as UM

    try:
        urdf = UM.example_robot_data_urdf("panda")
    except (ImportError, FileNotFoundError, OSError):
        if os.environ.get("CI"):
            pytest.fail("example-robot-data is required in CI")
        pytest.skip("example-robot-data not installed (pip install '.[verify]')")
    (tmp_path / "robots").mkdir()
    words = [str(urdf) if w == "panda.urdf" else w for w in words]
    done = run(words, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.splitlines() == block[1:]


def test_the_python_snippets_name_what_exists():
    """Every `symdyn.X`, `dyn.X`, `R.X`, `result.X`, `stepper.X`, `gen.X` and `report.X` the README's Python blocks use."""
    import numpy as np

    import symdyn

    text = "\n".join(t for _, kind, t in blocks() if kind == "python")
    robot = symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")
    dyn = symdyn.derive(robot)
    result = symdyn.simulate(robot, [0.5, 0.0], None, None, t_end=0.01, dt=1e-3)
    from symdyn.codegen.emit import build
    from symdyn.verify.check import CheckResult

    objects = {"symdyn": symdyn, "dyn": dyn, "R": dyn.identification, "result": result,
               "stepper": symdyn.Stepper(robot, np.zeros(2), dt=1e-3, method="euler"),
               "gen": build(dyn, targets=(), functions=["gravity_terms"]),
               "report": CheckResult(equal_methods="", errors={}, compiler=None, ok=True)}
    used = {(who, name) for who, name in re.findall(r"\b(symdyn|dyn|R|result|stepper|gen|report)\.(\w+)", text)}
    assert len(used) > 30
    missing = sorted(f"{who}.{name}" for who, name in used if not hasattr(objects[who], name))
    assert missing == []


@pytest.mark.slow
def test_the_tree_commands_of_the_readme_run(tmp_path):
    """"A hand, a dual-arm robot": the --list, --tree imports, check and derive as written."""
    pytest.importorskip("pinocchio")
    from support import urdf_models as UM

    block = block_after("**A hand, a dual-arm robot", "sh").replace("\\\n", " ")
    first, rest = block.split("\n", 1)
    assert first.startswith("R=") and first.split()[0].endswith("cmeel.prefix/share/example-robot-data/robots")
    steps = commands(rest.replace("$R", str(UM.example_robot_data_dir())))
    assert [w[3] for w in steps] == ["import-urdf", "import-urdf", "import-urdf", "check", "derive"]
    done = [run(words, tmp_path, timeout=900) for words in steps]
    for words, d in zip(steps, done):
        assert d.returncode == 0, (words, d.stderr[-2000:])
    assert "joint_15.0: revolute q8" in done[0].stdout and "[leaf]" in done[0].stdout
    assert (tmp_path / "my_robots" / "allegro.yaml").is_file() and (tmp_path / "my_robots" / "baxter.yaml").is_file()
    assert "allegro: ok" in done[3].stdout
    header = (tmp_path / "generated" / "allegro" / "allegro_dynamics.h").read_text()
    assert "allegro_frame_jacobian_link_3_0_tip(" in header and '#define ALLEGRO_JOINTS { "joint_0.0", "joint_1.0"' in header
