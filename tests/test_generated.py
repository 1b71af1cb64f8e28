"""generated/ is exactly what `symdyn derive robots/*.yaml -o generated` writes; outputs are
deterministic (runs, PYTHONHASHSEED) and written atomically."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

import symdyn
from symdyn.codegen import files as F
from symdyn.codegen.emit import generate
from symdyn.errors import SymdynError

from conftest import ROOT, SHIPPED, generated

REGENERATE = (".venv/bin/symdyn derive robots/*.yaml -o generated --quiet && .venv/bin/symdyn derive robots/planar_2r.yaml "
              "robots/puma560.yaml -o generated --targets c,python,cpp,report --quiet")
#: shipped robots whose C++ header is committed too
WITH_CPP = ("planar_2r", "puma560")


@pytest.mark.parametrize("name", SHIPPED)
def test_committed_outputs_match_a_fresh_derivation(name):
    gen = generated(name)[0]  # the session's build of the robot (shared with the code tests of its worker)
    folder = ROOT / "generated" / name
    texts = dict(gen.texts)
    if name in WITH_CPP:
        from symdyn.codegen.backends.cpp import render_cpp

        texts[f"{name}_dynamics.hpp"] = render_cpp(gen.dynamics, gen.specs)
    for fname, text in texts.items():
        path = folder / fname
        assert path.exists(), f"{path} missing: regenerate with `{REGENERATE}`"
        assert path.read_text() == text, f"{path} is stale: regenerate with `{REGENERATE}`"
    assert {p.name for p in folder.iterdir()} == set(texts), f"stray files in {folder}"


def test_no_stray_generated_folders():
    folders = {p.name for p in (ROOT / "generated").iterdir() if p.is_dir()}
    assert folders == set(SHIPPED)


def _derive(out: Path, seed: str):
    env = dict(os.environ, PYTHONHASHSEED=seed)
    files = [str(ROOT / "robots" / "planar_2r.yaml"), str(ROOT / "tests" / "robots" / "spatial_4dof.yaml")]
    subprocess.run([sys.executable, "-m", "symdyn", "derive", *files, "-o", str(out), "--targets", "c,python,cpp,report", "--quiet"],
                   check=True, env=env, capture_output=True, cwd=ROOT)
    return {p.relative_to(out): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}


def test_outputs_are_byte_identical_across_runs_and_hash_seeds(tmp_path):
    a = _derive(tmp_path / "a", "0")
    c = _derive(tmp_path / "c", "4242")  # another process with another hash seed (the same seed again is the weaker case)
    assert a == c and len(a) == 8  # report.json too: it holds no timings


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
    assert sorted(p.name for p in (tmp_path / "one_link").iterdir()) == sorted(p.name for p in written)  # no temporaries left


def test_output_directory_errors(tmp_path):
    robot = symdyn.load_robot(ROOT / "robots" / "one_link.yaml")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(SymdynError, match="a file is in the way"):
        generate(robot, blocker)
