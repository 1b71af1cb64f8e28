"""The C controller example compiles against the committed header and tracks its trajectory."""

import subprocess

import pytest

from symdyn.verify.check import C_FLAGS, find_compiler

from conftest import ROOT


def test_computed_torque_controller(tmp_path):
    cc = find_compiler()
    if cc is None:
        pytest.skip("no C compiler")
    exe = tmp_path / "computed_torque"
    src = ROOT / "examples" / "controller" / "computed_torque.c"
    build = subprocess.run([cc, *C_FLAGS, "-I", str(ROOT / "generated" / "planar_3r"), str(src), "-o", str(exe), "-lm"], capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout
    errors = [float(line.split()[1]) for line in run.stdout.splitlines()[2:-1]]
    assert errors[0] > 0.5 and errors[-1] < 1e-3 and errors[-1] < errors[0] / 1000
