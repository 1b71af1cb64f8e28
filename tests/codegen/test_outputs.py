"""Safe outputs: bad output directories, failures mid-emission, Ctrl-C, concurrent runs, --jobs.

Every file of a derivation is staged as a temporary file and renamed into place only when
all are written (symdyn/codegen/files.py), so readers and a second run see complete files,
and a failure leaves the previous outputs byte for byte.
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import symdyn
from symdyn.codegen import emit as E
from symdyn.codegen import files as F
from symdyn.codegen.spec import function_names, function_specs
from symdyn.errors import SymdynError

ROOT = Path(__file__).resolve().parents[2]


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=cwd or ROOT, timeout=600
    )


def snapshot(directory: Path) -> dict[str, bytes]:
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


def no_temporaries(directory: Path) -> bool:
    return not [p for p in directory.rglob("*") if p.name.startswith(".") or p.name.endswith(F.TEMP_SUFFIX)]


@pytest.fixture()
def previous(tmp_path) -> tuple[Path, dict[str, bytes]]:
    """An output directory holding the committed outputs of one_link and planar_2r."""
    out = tmp_path / "out"
    out.mkdir()
    for name in ("one_link", "planar_2r"):
        shutil.copytree(ROOT / "generated" / name, out / name)
    return out, snapshot(out)


# -- the output directory --------------------------------------------------------------------------


def test_missing_output_directory_parent_is_one_line_error(tmp_path):
    done = cli("derive", "robots/one_link.yaml", "-o", str(tmp_path / "no" / "such" / "dir"), "--quiet")
    assert done.returncode == 1 and done.stdout == "" and done.stderr.count("\n") == 1
    assert "output directory does not exist, nor does its parent" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "no").exists()


def test_missing_output_directory_with_a_parent_is_created(tmp_path):
    done = cli("derive", "robots/one_link.yaml", "-o", str(tmp_path / "new"), "--quiet")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "new" / "one_link" / "one_link_dynamics.h").is_file()


def test_file_in_the_way_is_one_line_error_and_nothing_changes(previous):
    out, before = previous
    (out / "rp_arm").write_text("not a directory")
    done = cli("derive", "robots/rp_arm.yaml", "-o", str(out), "--quiet")
    assert done.returncode == 1 and done.stderr.count("\n") == 1 and "a file is in the way" in done.stderr
    blocker = out / "plain_file"
    blocker.write_text("x")
    done = cli("derive", "robots/one_link.yaml", "-o", str(blocker), "--quiet")
    assert done.returncode == 1 and done.stderr.count("\n") == 1 and "a file is in the way" in done.stderr
    after = snapshot(out)
    assert {k: v for k, v in after.items() if k in before} == before


@pytest.mark.skipif(os.geteuid() == 0, reason="root ignores directory permissions")
def test_read_only_output_directory(previous):
    out, before = previous
    os.chmod(out / "one_link", 0o555)
    os.chmod(out, 0o555)
    try:
        done = cli("derive", "robots/one_link.yaml", "-o", str(out), "--quiet")
        assert done.returncode == 1 and done.stderr.count("\n") == 1 and "not writable" in done.stderr
        done = cli("derive", "robots/one_link.yaml", "-o", str(out / "one_link" / "x"), "--quiet")
        assert done.returncode == 1 and done.stderr.count("\n") == 1
    finally:
        os.chmod(out, 0o755)
        os.chmod(out / "one_link", 0o755)
    assert snapshot(out) == before


def test_not_writable_is_reported_before_any_work(tmp_path, monkeypatch):
    """The permission check itself (root cannot make a directory read-only for itself)."""
    monkeypatch.setattr(F.os, "access", lambda path, mode: False)
    with pytest.raises(SymdynError, match="output directory is not writable"):
        F.check_output_directory(tmp_path)
    with pytest.raises(SymdynError, match="cannot be created: .* is not writable"):
        F.check_output_directory(tmp_path / "new")


# -- failures mid-emission -------------------------------------------------------------------------


def test_failure_while_staging_the_second_target_keeps_the_first_and_the_old_files(previous, monkeypatch):
    """Disk full while writing the numpy module: the C header, a finished target, was written
    (each target goes into place as it finishes); the old module and report stay; no
    temporary is left."""
    out, before = previous
    (out / "planar_2r" / "planar_2r_dynamics.h").write_text("/* an older header */\n")
    robot = symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")
    real_stage = F._stage
    calls = []

    def failing_stage(path, text, *rest):
        calls.append(path.name)
        if path.name == "planar_2r_dynamics.py":
            raise OSError(28, "No space left on device")
        return real_stage(path, text, *rest)

    monkeypatch.setattr(F, "_stage", failing_stage)
    with pytest.raises(SymdynError, match="No space left on device"):
        symdyn.generate(robot, out, targets=("c", "python", "report"))
    assert calls[0] == "planar_2r_dynamics.h" and "planar_2r_dynamics.py" in calls and "report.json" not in calls
    assert snapshot(out) == before and no_temporaries(out)  # the header is the new one again, the rest untouched


def test_failure_while_rendering_writes_nothing(previous, monkeypatch):
    out, before = previous

    def broken(*args, **kwargs):
        raise RuntimeError("injected failure in the numpy emitter")

    import dataclasses

    from symdyn.codegen.backends import numpy as numpy_backend

    monkeypatch.setattr(numpy_backend, "BACKEND", dataclasses.replace(numpy_backend.BACKEND, render=broken))
    robot = symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")
    with pytest.raises(RuntimeError, match="injected"):
        symdyn.generate(robot, out)
    assert snapshot(out) == before and no_temporaries(out)


def test_ctrl_c_in_the_latex_target_keeps_the_finished_targets(tmp_path, monkeypatch):
    """Each target goes into place as it finishes: Ctrl-C while the document (the last) is
    written leaves the C header, the numpy module and the report complete, and no .tex."""
    import dataclasses

    from symdyn.codegen.backends import latex as latex_backend

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(latex_backend, "BACKEND", dataclasses.replace(latex_backend.BACKEND, render=interrupted))
    robot = symdyn.load_robot(ROOT / "robots" / "planar_2r.yaml")
    with pytest.raises(KeyboardInterrupt):
        symdyn.generate(robot, tmp_path, targets=("c", "python", "latex", "report"))
    files = snapshot(tmp_path / "planar_2r")
    assert sorted(files) == ["planar_2r_dynamics.h", "planar_2r_dynamics.py", "report.json"]
    for name in files:
        assert files[name] == (ROOT / "generated" / "planar_2r" / name).read_bytes(), name
    assert no_temporaries(tmp_path)


def test_interrupt_while_staging_removes_the_temporaries(previous, monkeypatch):
    out, before = previous
    real = F.os.fsync

    def interrupted(fd):
        real(fd)
        raise KeyboardInterrupt

    monkeypatch.setattr(F.os, "fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        symdyn.generate(symdyn.load_robot(ROOT / "robots" / "one_link.yaml"), out)
    assert snapshot(out) == before and no_temporaries(out)


# -- Ctrl-C and concurrent runs --------------------------------------------------------------------


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_ctrl_c_during_derive_leaves_no_partial_or_temporary_files(previous, jobs):
    out, before = previous
    shutil.copytree(ROOT / "generated" / "panda", out / "panda")
    before = snapshot(out)
    # Ctrl-C must reach the child even when this test runs in a worker that ignores SIGINT
    # (pytest-xdist's workers do, and an ignored signal stays ignored across exec)
    proc = subprocess.Popen(
        [sys.executable, "-m", "symdyn", "derive", "robots/panda.yaml", "-o", str(out), "--jobs", jobs],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + 120
    line = ""
    while "newton_euler" not in line and time.monotonic() < deadline:  # the derivation is under way
        line = proc.stderr.readline()
    time.sleep(1.0)  # into the optimisation (the Panda takes several seconds more)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "symdyn: interrupted" and "Traceback" not in err
    assert snapshot(out) == before and no_temporaries(out)
    if jobs == "2":
        time.sleep(0.5)
        leftover = subprocess.run(
            ["pgrep", "-f", f"symdyn derive robots/panda.yaml -o {out}"], capture_output=True, text=True
        )
        assert leftover.stdout.strip() == "", "worker processes left running"


@pytest.mark.slow  # several derivations in subprocesses: CI runs it
def test_concurrent_derives_into_one_directory_leave_complete_files(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    args = [
        sys.executable,
        "-m",
        "symdyn",
        "derive",
        "robots/planar_2r.yaml",
        "robots/rp_arm.yaml",
        "robots/one_link.yaml",
        "-o",
        str(out),
        "--quiet",
    ]
    procs = [subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE) for _ in range(3)]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    assert no_temporaries(out)
    reference = tmp_path / "ref"
    reference.mkdir()
    assert cli(*args[3:7], "-o", str(reference), "--quiet").returncode == 0
    assert snapshot(out) == snapshot(reference)


# -- derive --jobs ---------------------------------------------------------------------------------


@pytest.mark.slow  # several derivations in subprocesses: CI runs it
def test_jobs_give_identical_bytes(tmp_path):
    outs = {}
    for jobs in ("1", "3"):  # one process, and more workers than tasks in flight on two cores
        d = tmp_path / f"j{jobs}"
        d.mkdir()
        done = cli(
            "derive", "tests/robots/spatial_4dof.yaml", "robots/planar_2r.yaml", "-o", str(d), "--jobs", jobs, "--quiet"
        )
        assert done.returncode == 0, done.stderr
        outs[jobs] = snapshot(d)
    assert outs["1"] == outs["3"] and len(outs["1"]) == 6


def test_default_jobs_use_the_cores_above_four_dof(monkeypatch):
    monkeypatch.setattr(E.os, "cpu_count", lambda: 8)
    big = symdyn.load_robot(ROOT / "robots" / "puma560.yaml")
    small = symdyn.load_robot(ROOT / "tests" / "robots" / "spatial_4dof.yaml")
    assert E.default_jobs(big) == 8 and E.default_jobs(small) == 1


def test_function_names_list_the_specs_in_order():
    for name in ("planar_2r", "rp_arm"):
        dyn = symdyn.derive(symdyn.load_robot(ROOT / "robots" / f"{name}.yaml"))
        assert function_names(dyn) == [s.name for s in function_specs(dyn)]
        assert [s.name for s in function_specs(dyn, ["gravity_terms", "inverse_dynamics"])] == [
            "inverse_dynamics",
            "gravity_terms",
        ]
        with pytest.raises(KeyError, match="no emitted function 'nope'"):
            function_specs(dyn, ["nope"])


def test_write_texts_makes_the_folders_of_nested_names_and_refuses_names_that_leave(tmp_path):
    paths = F.write_texts(tmp_path / "w", {"a.h": "x\n", "matlab/r_mass_matrix.m": "y\n"})
    assert paths["matlab/r_mass_matrix.m"].read_text() == "y\n" and (tmp_path / "w" / "a.h").read_text() == "x\n"
    for bad in ("../escape.m", "/tmp/abs.m", "matlab/../../up.m"):
        with pytest.raises(ValueError, match="leaves"):
            F.write_texts(tmp_path / "w", {bad: "z"})
    assert not (tmp_path / "escape.m").exists() and not (tmp_path / "up.m").exists()
