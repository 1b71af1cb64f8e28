"""generated/ is exactly what `symdyn derive robots/*.yaml -o generated` writes; outputs are
deterministic (runs, PYTHONHASHSEED) and written atomically."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from support.shared import ROOT, SHIPPED, generated, robot_path

import symdyn
from symdyn.codegen import files as F
from symdyn.codegen.backends import backend
from symdyn.errors import SymdynError
from symdyn.pipeline import generate

REGENERATE = (
    ".venv/bin/symdyn derive robots/*.yaml -o generated --quiet && .venv/bin/symdyn derive robots/planar_2r.yaml "
    "robots/puma560.yaml -o generated --targets c,python,cpp,casadi,matlab,report --quiet && .venv/bin/symdyn derive "
    "robots/planar_2r_steel.yaml robots/matlab_3r.yaml -o generated --targets c,python,matlab,report --quiet"
)
#: shipped robots whose outputs of other targets are committed too (the MATLAB exercises use the matlab ones)
EXTRA_TARGETS = {
    "planar_2r": ("cpp", "casadi", "matlab"),
    "puma560": ("cpp", "casadi", "matlab"),
    "planar_2r_steel": ("matlab",),
    "matlab_3r": ("matlab",),
}


@pytest.mark.parametrize("name", SHIPPED)
def test_committed_outputs_match_a_fresh_derivation(name):
    gen = generated(name)[0]  # the session's build of the robot (shared with the code tests of its worker)
    folder = ROOT / "generated" / name
    texts = dict(gen.texts)
    for target in EXTRA_TARGETS.get(name, ()):
        texts.update(backend(target).texts(gen.dynamics, gen.specs, None))
    for fname, text in texts.items():
        path = folder / fname
        assert path.exists(), f"{path} missing: regenerate with `{REGENERATE}`"
        assert path.read_text() == text, f"{path} is stale: regenerate with `{REGENERATE}`"
    assert {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()} == set(texts), (
        f"stray files in {folder}"
    )


def test_no_stray_generated_folders():
    folders = {p.name for p in (ROOT / "generated").iterdir() if p.is_dir()}
    assert folders == set(SHIPPED)


DETERMINISM_ROBOTS = ("planar_2r", "spatial_4dof")
ALL_TARGETS = "c,python,cpp,casadi,matlab,report"


def _derive(out: Path, seed: str):
    env = dict(os.environ, PYTHONHASHSEED=seed)
    files = [str(robot_path(name)) for name in DETERMINISM_ROBOTS]
    subprocess.run(
        [sys.executable, "-m", "symdyn", "derive", *files, "-o", str(out), "--targets", ALL_TARGETS, "--quiet"],
        check=True,
        env=env,
        capture_output=True,
        cwd=ROOT,
    )
    return {p.relative_to(out).as_posix(): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


@pytest.mark.slow  # (the default run compares the committed files, written by another process, in-process)
@pytest.mark.xdist_group("spatial_4dof")  # beside the robot's other tests, which derive it once
def test_outputs_are_byte_identical_across_runs_and_hash_seeds(tmp_path):
    """A process with PYTHONHASHSEED=4242 writes what this one (another seed: random, or the
    environment's) builds, for every target."""
    assert os.environ.get("PYTHONHASHSEED") != "4242"
    other = _derive(tmp_path / "a", "4242")
    here = {}
    for name in DETERMINISM_ROBOTS:
        gen = generated(name)[0]
        texts = dict(gen.texts)  # c, python, report
        for target in ("cpp", "casadi", "matlab"):
            texts.update(backend(target).texts(gen.dynamics, gen.specs, None))
        here.update({f"{name}/{fname}": text for fname, text in texts.items()})
    assert (
        sorted(other) == sorted(here) and len([p for p in here if "/matlab/" not in p]) == 10
    )  # report.json: no timings
    assert (
        len([p for p in here if "/matlab/" in p]) == 2 * 31
    )  # one file per function (25, 3 of the tool frame, all_terms), the params and NAME_model
    for path, text in here.items():
        assert other[path] == text.encode(), path


def test_failed_write_leaves_previous_output_intact(tmp_path, monkeypatch):
    robot = symdyn.load_robot(ROOT / "robots" / "one_link.yaml")
    _, written = generate(robot, tmp_path)
    before = {p: p.read_bytes() for p in written}

    def broken_fsync(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(F.os, "fsync", broken_fsync)
    other = symdyn.load_robot((ROOT / "robots" / "one_link.yaml").read_text().replace("mass: 1", "mass: 2"))
    with pytest.raises(SymdynError, match="cannot write output .No space left on device."):
        generate(other, tmp_path)
    assert {p: p.read_bytes() for p in written} == before
    assert sorted(p.name for p in (tmp_path / "one_link").iterdir()) == sorted(
        p.name for p in written
    )  # no temporaries left


def test_output_directory_errors(tmp_path):
    robot = symdyn.load_robot(ROOT / "robots" / "one_link.yaml")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(SymdynError, match="a file is in the way"):
        generate(robot, blocker)


def test_a_targets_folder_is_written_as_part_of_the_set_and_keeps_the_users_files(tmp_path):
    """The matlab target's files live in DIR/NAME/matlab/: they are staged and switched in with the
    others; files of the user's beside them (and in NAME/) stay, and a folder of the user's
    inside makes the write go file by file instead."""
    robot = symdyn.load_robot(ROOT / "robots" / "one_link.yaml")
    _, written = generate(robot, tmp_path, targets=("c", "matlab"), functions=["mass_matrix"])
    folder = tmp_path / "one_link"
    assert {p.relative_to(folder).as_posix() for p in written} == {
        "one_link_dynamics.h",
        "matlab/one_link_mass_matrix.m",
        "matlab/one_link_model.m",
    }
    (folder / "mine.txt").write_text("mine")
    (folder / "matlab" / "mine.m").write_text("% mine")
    old_inode = (folder / "matlab" / "one_link_mass_matrix.m").stat().st_ino
    old_text = (folder / "matlab" / "one_link_mass_matrix.m").read_text()
    other = symdyn.load_robot((ROOT / "robots" / "one_link.yaml").read_text().replace("mass: 1", "mass: 2"))
    generate(other, tmp_path, targets=("c", "matlab"), functions=["mass_matrix"])
    assert (folder / "mine.txt").read_text() == "mine" and (folder / "matlab" / "mine.m").read_text() == "% mine"
    assert (folder / "matlab" / "one_link_mass_matrix.m").stat().st_ino != old_inode  # replaced, not edited in place
    assert (folder / "matlab" / "one_link_mass_matrix.m").read_text() != old_text
    (folder / "matlab" / "sub").mkdir()
    (folder / "matlab" / "sub" / "x.m").write_text("% x")
    generate(robot, tmp_path, targets=("c", "matlab"), functions=["mass_matrix"])
    assert (folder / "matlab" / "sub" / "x.m").read_text() == "% x" and (folder / "mine.txt").exists()
    assert not [p for p in tmp_path.rglob("*") if p.name.endswith(F.TEMP_SUFFIX)]
