"""End-to-end `symdyn derive`, `symdyn count` and `symdyn check`."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from symdyn.cost import craig_counts

ROOT = Path(__file__).resolve().parents[2]


def run(*args):
    proc = subprocess.run([sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT)
    return proc.returncode, proc.stdout, proc.stderr


def test_derive_writes_three_files_with_progress_and_summary(tmp_path):
    code, out, err = run("derive", "robots/planar_2r.yaml", "-o", str(tmp_path))
    assert code == 0, err
    folder = tmp_path / "planar_2r"
    assert sorted(p.name for p in folder.iterdir()) == ["planar_2r_dynamics.h", "planar_2r_dynamics.py", "report.json"]
    for name in ("planar_2r_dynamics.h", "planar_2r_dynamics.py", "report.json"):
        assert f"wrote {folder / name}" in out
    report = json.loads((folder / "report.json").read_text())
    for fn, c in report["functions"].items():
        assert f"planar_2r_{fn}: {c['mul']} mul, {c['add']} add, {c['div']} div" in out
    assert "planar_2r: newton_euler" in err and " s (elapsed " in err


def test_quiet_targets_and_method(tmp_path):
    code, out, err = run(
        "derive", "robots/rp_arm.yaml", "-o", str(tmp_path), "--targets", "c", "--quiet", "--method", "lagrange"
    )
    assert code == 0 and err == ""
    assert [p.name for p in (tmp_path / "rp_arm").iterdir()] == ["rp_arm_dynamics.h"]
    assert "method:      lagrange" in (tmp_path / "rp_arm" / "rp_arm_dynamics.h").read_text()


@pytest.mark.parametrize(
    "args",
    [
        ("derive", "robots/rp_arm.yaml", "--targets", "java"),
        ("derive", "robots/rp_arm.yaml", "--method", "hamilton"),
        ("derive",),
        ("derive", "robots/rp_arm.yaml", "--targets", "c,"),
        ("derive", "robots/rp_arm.yaml", "--targets", ",c"),
        ("latex", "robots/rp_arm.yaml", "--what", "tau,Q"),
        ("latex", "robots/rp_arm.yaml", "--what", "tau,"),
    ],
)
def test_usage_errors_exit_2(args):
    code, _, err = run(*args)
    assert code == 2 and "Usage:" in err


def test_bad_input_exit_1_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("symdyn: 1\nname: bad\nlinks:\n  - {joint: revolute, mass: -1}\n")
    code, out, err = run("derive", str(bad), "-o", str(tmp_path / "out"))
    assert code == 1 and out == ""
    assert err == f"{bad}: links[0].mass: mass must not be negative, got -1\n"
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    code, _, err = run("derive", "robots/one_link.yaml", "-o", str(blocker), "--quiet")
    assert code == 1 and err.count("\n") == 1 and "a file is in the way" in err


def test_count_table_beside_craig():
    code, out, err = run("count", "robots/planar_3r.yaml")
    assert code == 0, err
    lines = out.splitlines()
    assert lines[1].split() == ["function", "mul", "add", "div", "calls"]
    assert any(line.startswith("inverse_dynamics ") for line in lines)
    mul, add = craig_counts(3)
    assert f"{mul} mul, {add} add" in lines[-1]


def test_check_passes_and_prints_errors():
    code, out, err = run("check", "robots/planar_2r.yaml", "--states", "4", "--seed", "3")
    assert code == 0, out + err
    assert "Newton-Euler = Lagrange symbolically" in out
    rows = [
        line.split() for line in out.splitlines() if line.startswith(("inverse_dynamics ", "cartesian_mass_matrix "))
    ]
    assert len(rows) == 2 and all(float(r[1]) < 1e-9 and float(r[2]) < 1e-9 for r in rows)
    assert out.splitlines()[-1].startswith("planar_2r: ok, largest relative error")


def test_check_compares_the_chosen_targets_in_columns_of_their_own():
    """--targets all: C++ (compiled with Eigen), CasADi and Octave beside C and numpy; a column is
    "skipped" only where its tool is missing (and CI installs all three)."""
    code, out, err = run("check", "robots/one_link.yaml", "--states", "3", "--targets", "all", "--quiet")
    assert code == 0, out + err
    header = out.splitlines()[1].split()
    assert header == ["function", "C", "numpy", "C++", "CasADi", "Octave"]
    rows = [line.split() for line in out.splitlines() if line.startswith(("inverse_dynamics ", "forward_dynamics "))]
    assert len(rows) == 2
    for row in rows:
        cells = row[1:]
        assert len(cells) == 5 and all(c == "skipped" or float(c) < 1e-9 for c in cells)
        if os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"):
            assert "skipped" not in cells
    code, out, err = run("check", "robots/one_link.yaml", "--states", "2", "--targets", "c,python", "--quiet")
    assert code == 0 and out.splitlines()[1].split() == ["function", "C", "numpy"], out + err  # always compared
    code, out, err = run("check", "robots/one_link.yaml", "--targets", "fortran")
    assert code == 2 and "unknown target(s) fortran; choose from cpp, casadi, matlab or all" in err


def test_check_leaves_out_a_target_whose_tool_is_missing_and_says_how_to_install_it(monkeypatch):
    import symdyn
    from symdyn.verify import runners
    from symdyn.verify.check import check_robot

    monkeypatch.setattr(runners, "find_octave", lambda: None)
    monkeypatch.setitem(sys.modules, "casadi", None)  # import casadi raises ImportError
    said = []
    result = check_robot(
        symdyn.load_robot(ROOT / "robots" / "one_link.yaml"),
        states=2,
        echo=said.append,
        targets=("c", "python", "casadi", "matlab"),
    )
    assert "one_link: GNU Octave not found (apt-get install octave): skipping the Octave functions" in said
    assert "one_link: casadi is not installed (pip install 'symdyn[casadi]'): skipping the CasADi functions" in said
    assert result.ok and all(row["casadi"] is None and row["matlab"] is None for row in result.errors.values())
    assert all(row["python"] < 1e-9 for row in result.errors.values())
    assert list(runners.RUNNERS) == ["c", "python", *runners.EXTRA_TARGETS]


def test_targets_all_writes_every_target(tmp_path):
    code, out, err = run("derive", "robots/one_link.yaml", "-o", str(tmp_path), "--targets", "all", "--quiet")
    assert code == 0 and err == "", err
    folder = tmp_path / "one_link"
    assert sorted(p.name for p in folder.iterdir()) == [
        "matlab",
        "one_link_casadi.py",
        "one_link_dynamics.h",
        "one_link_dynamics.hpp",
        "one_link_dynamics.py",
        "one_link_dynamics.tex",
        "report.json",
    ]
    assert f"wrote {folder / 'matlab'}/ (" in out and (folder / "matlab" / "one_link_mass_matrix.m").is_file()
    code, out, err = run("derive", "robots/one_link.yaml", "-o", str(tmp_path), "--targets", "c,fortran")
    assert (
        code == 2
        and "unknown target(s) fortran; choose from c, python, cpp, casadi, matlab, report, latex or all" in err
    )


def test_no_output_overwrites_an_input(tmp_path):
    """latex -o r.yaml used to replace the description with LaTeX; a link to it is the same file."""
    robot = tmp_path / "r.yaml"
    robot.write_text((ROOT / "robots" / "one_link.yaml").read_text())
    before = robot.read_bytes()
    (tmp_path / "link.yaml").symlink_to(robot)
    for out in (robot, tmp_path / "link.yaml"):
        for args in (("latex", str(robot), "-o", str(out)), ("latex", str(robot), "--text", "-o", str(out))):
            code, _, err = run(*args)
            assert code == 1 and err.count("\n") == 1 and f"{out}: -o: is an input of this command ({robot})" in err, (
                err
            )
    folder = tmp_path / "out" / "one_link"
    folder.mkdir(parents=True)
    inside = folder / "one_link_dynamics.h"
    inside.write_text(robot.read_text())
    code, _, err = run("derive", str(inside), "-o", str(tmp_path / "out"), "--quiet")
    assert code == 1 and "derive would write one_link's one_link_dynamics.h here" in err, err
    assert inside.read_text() == robot.read_text()
    # an output that is a link to the input (it would be written through)
    inside.unlink()
    (folder / "one_link_dynamics.py").symlink_to(robot)
    code, _, err = run("derive", str(robot), "-o", str(tmp_path / "out"), "--quiet")
    assert code == 1 and "refusing to overwrite an input" in err and robot.read_bytes() == before, err
    # a file of another name in the folder is no output: derived, kept
    (folder / "one_link_dynamics.py").unlink()
    other = folder / "one_link_v2.yaml"
    other.write_text(robot.read_text())
    code, _, err = run("derive", str(other), "-o", str(tmp_path / "out"), "--quiet", "--targets", "python")
    assert code == 0 and other.read_text() == robot.read_text(), err


def test_every_command_creates_one_missing_folder_and_refuses_a_missing_tree(tmp_path):
    """One rule for every output: its folder is created when its parent exists; a deeper missing
    path is a one-line error naming it (a typo does not create a tree)."""
    cases = [
        (("latex", "robots/one_link.yaml", "-o"), "x.tex"),
        (("simulate", "robots/one_link.yaml", "--duration", "0.01", "--csv"), "x.csv"),
    ]
    for k, (args, name) in enumerate(cases):
        code, _, err = run(*args, str(tmp_path / f"new{k}" / name))
        assert code == 0 and (tmp_path / f"new{k}" / name).is_file(), err
        code, _, err = run(*args, str(tmp_path / f"a{k}" / "b" / name))
        assert (
            code == 1
            and err.count("\n") == 1
            and "does not exist, nor does that folder's parent (create it first)" in err
        ), err
        assert not (tmp_path / f"a{k}").exists()
    code, _, err = run("derive", "robots/one_link.yaml", "-o", str(tmp_path / "d" / "e"), "--quiet")
    assert code == 1 and "nor does its parent" in err and not (tmp_path / "d").exists()
    code, _, err = run("derive", "robots/one_link.yaml", "-o", str(tmp_path / "d"), "--quiet", "--targets", "python")
    assert code == 0 and (tmp_path / "d" / "one_link" / "one_link_dynamics.py").is_file(), err
