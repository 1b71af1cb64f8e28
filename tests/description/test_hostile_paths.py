"""Hostile input round two (issue 16): the paths around the description parser, through the CLI,
each in its own process under the limits of tests/description/test_hostile.py (2 GiB of address space, 20 s).

Every refusal is one line naming the file (and the field or element), exit code 1, no traceback,
nothing written. Former hangs (the exact base parameters of a symbolic arm with a tilted
gravity, of the PUMA with a runtime g) finish within the bound; an endless device is refused
after reading a bounded prefix.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from test_hostile import SECONDS, run_limited

ROOT = Path(__file__).resolve().parents[2]


def _one_line(code, out, err, *words, stdout_ok=False):
    assert code == 1, (code, err)
    assert stdout_ok or out == "", out
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    for w in words:
        assert w in err, err


@pytest.mark.parametrize(
    "args, words",
    [
        (["validate", "/dev/zero"], ["/dev/zero: file too large"]),
        (["derive", "/dev/zero"], ["/dev/zero: file too large"]),
        (["grade", "/dev/zero"], ["/dev/zero: file too large"]),
        (["import-urdf", "/dev/zero"], ["/dev/zero: file too large"]),
        (
            ["simulate", "robots/planar_3r.yaml", "--q0", "0,0,0", "--tau-file", "/dev/zero", "--duration", "1"],
            ["/dev/zero: file too large"],
        ),
    ],
)
def test_endless_inputs_are_refused(tmp_path, args, words):
    code, out, err, seconds = run_limited(*args, cwd=ROOT)
    _one_line(code, out, err, *words)
    assert seconds < SECONDS


@pytest.mark.parametrize(
    "extra, words",
    [
        (["--duration", "1e308"], ["would take", "steps"]),
        (["--duration", "1e20"], ["would take"]),
        (["--dt", "5e-324"], ["would take"]),
        (["--dt", "1e-9"], ["would take"]),
        (["--dt", "1e308"], ["is longer than the duration"]),
        (["--every", "nan"], ["'--every': must be a positive number"]),
        (["--every", "inf"], ["'--every': must be a positive number"]),
        (["--every", "1e308"], ["is longer than the duration"]),
        (["--duration", "-1"], ["'--duration': must be a positive number"]),
    ],
)
def test_simulation_bounds(tmp_path, extra, words):
    """Bad times are usage errors (exit 2, the usage line, the option named), before any work."""
    args = ["simulate", "robots/planar_3r.yaml", "--q0", "0.5,0,0", "--tau", "0,0,0", "--duration", "1"]
    for k in range(0, len(extra), 2):  # the last value of an option counts
        args += extra[k : k + 2]
    code, out, err, seconds = run_limited(*args, cwd=ROOT)
    assert code == 2 and out == "" and err.startswith("Usage: symdyn simulate") and "Traceback" not in err, (code, err)
    assert "Error: Invalid value for '--" in err and all(w in err for w in words), err
    assert seconds < SECONDS


def test_a_diverged_simulation_says_so(tmp_path):
    code, out, err, _ = run_limited(
        "simulate",
        "robots/planar_3r.yaml",
        "--q0",
        "0.5,0,0",
        "--tau",
        "1e150,0,0",
        "--duration",
        "1",
        "--integrator",
        "euler",
        "--dt",
        "0.01",
        cwd=ROOT,
    )
    _one_line(code, out, err, "the state diverged")


@pytest.mark.parametrize(
    "body, words",
    [
        (
            '<link name="a"/><link name="b"/><link name="c"/><joint name="j" type="revolute"><parent link="a"/>'
            '<child link="b"/></joint><joint name="j" type="revolute"><parent link="b"/><child link="c"/></joint>',
            ["joint 'j': defined twice"],
        ),
        (
            '<link name="a"/><link name="b"/><joint type="revolute"><parent link="a"/><child link="b"/></joint>',
            ["a <joint> without a name"],
        ),
        (
            '<link name="r"/><link name="a"/><link name="b"/><link name="c"/><joint name="j0" type="revolute">'
            '<parent link="r"/><child link="a"/></joint><joint name="j1" type="revolute"><parent link="b"/>'
            '<child link="c"/></joint><joint name="j2" type="revolute"><parent link="c"/><child link="b"/></joint>',
            ["the links form a cycle"],
        ),
        (
            '<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
            '<origin xyz="' + "1 " * 300000 + '"/></joint>',
            ["needs 3 numbers", "..."],
        ),
        (
            (
                '<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                '<origin xyz="1_0 0 0"/></joint>'
            ),
            ["malformed number in '1_0 0 0'"],
        ),
        (
            (
                '<link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/>'
                '<origin xyz="\u0663 0 0"/></joint>'
            ),
            ["malformed number"],
        ),
        (
            '<link name="'
            + "n" * 200000
            + '"/><link name="b"/><joint name="j" type="revolute"><parent link="x"/><child link="b"/></joint>',
            ["parent and child must name links"],
        ),
    ],
)
def test_hostile_urdf_is_refused_in_one_line(tmp_path, body, words):
    path = tmp_path / "h.urdf"
    path.write_text(f'<?xml version="1.0"?>\n<robot name="h">{body}</robot>\n', encoding="utf-8")
    code, out, err, seconds = run_limited("import-urdf", str(path), "-o", str(tmp_path / "out.yaml"), cwd=tmp_path)
    _one_line(code, out, err, str(path), *words)
    assert len(err) < 1000 and seconds < SECONDS
    assert not (tmp_path / "out.yaml").exists()


def test_unknown_xml_encoding_and_deep_fixed_chains(tmp_path):
    enc = tmp_path / "enc.urdf"
    enc.write_text('<?xml version="1.0" encoding="klingon"?><robot name="x"/>')
    code, out, err, _ = run_limited("import-urdf", str(enc), cwd=tmp_path)
    _one_line(code, out, err, "cannot decode the XML")
    n = 10000  # a chain of 10,000 fixed joints: no recursion
    parts = ['<robot name="deep"><link name="l0"/>']
    parts += [
        f'<link name="l{i}"><inertial><mass value="0.01"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-6"/></inertial></link>'
        for i in range(1, n + 2)
    ]
    parts.append('<joint name="j0" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>')
    parts += [
        f'<joint name="f{i}" type="fixed"><parent link="l{i}"/><child link="l{i + 1}"/>'
        '<origin xyz="0.001 0 0"/></joint>'
        for i in range(1, n + 1)
    ]
    deep = tmp_path / "deep.urdf"
    deep.write_text("".join(parts) + "</robot>")
    code, out, err, seconds = run_limited("import-urdf", str(deep), "-o", str(tmp_path / "deep.yaml"), cwd=tmp_path)
    assert code == 0 and "Traceback" not in err and seconds < SECONDS, err
    assert yaml.safe_load((tmp_path / "deep.yaml").read_text())["links"][0]["mass"] == pytest.approx(0.01 * (n + 1))


def test_yaml_cannot_be_injected_through_names(tmp_path):
    path = tmp_path / "evil.urdf"
    path.write_text(
        '<robot name="e&#10;tool: {xyz: [9, 9, 9]}"><link name="a"/><link name="b&#10;task: x">'
        '<inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1"/><origin xyz="0.1 0 0"/></inertial></link>'
        '<joint name="j&#10;task: {frame: tool, components: [vx]}" type="revolute"><parent link="a"/>'
        '<child link="b&#10;task: x"/></joint></robot>'
    )
    code, out, err, _ = run_limited("import-urdf", str(path), "-o", str(tmp_path / "e.yaml"), cwd=tmp_path)
    assert code == 0, err
    doc = yaml.safe_load((tmp_path / "e.yaml").read_text())
    assert set(doc) == {"symdyn", "name", "convention", "gravity", "parameters", "links"}
    assert all(
        line.startswith("#") or not line.startswith(("tool", "task"))
        for line in (tmp_path / "e.yaml").read_text().splitlines()
    )
    code, out, err, _ = run_limited("validate", "--strict", str(tmp_path / "e.yaml"), cwd=tmp_path)
    assert code == 0, err


@pytest.mark.parametrize(
    "text, words",
    [
        (
            "symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: 1_0, com: [1, 0, 0]}\n",
            ["links[0].mass: invalid number '1_0'"],
        ),
        ("symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: '1:30', com: [1, 0, 0]}\n", ["links[0].mass"]),
        (
            "symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: 1:30, com: [1, 0, 0]}\n",
            ["links[0].mass: invalid number '1:30'"],
        ),
        ("symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: 0x1f, com: [1, 0, 0]}\n", ["invalid number '0x1f'"]),
        (
            "symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: '\uff11', com: [1, 0, 0]}\n",
            ["unexpected character"],
        ),
        ("symdyn: 1\nname: _\nlinks:\n  - {joint: revolute, mass: 1, com: [1, 0, 0]}\n", ["begins with an underscore"]),
        (
            "symdyn: 1\nname: h\nparameters: {h_DOF: 1}\nlinks:\n  - {joint: revolute, mass: h_DOF, com: [1, 0, 0]}\n",
            ["belong to the generated header"],
        ),
    ],
)
def test_numbers_and_names_that_would_read_wrong(tmp_path, text, words):
    path = tmp_path / "n.yaml"
    path.write_text(text, encoding="utf-8")
    code, out, err, _ = run_limited("validate", str(path), cwd=tmp_path)
    _one_line(code, out, err, str(path), *words)


def test_grade_expansion_is_bounded(tmp_path):
    eq = tmp_path / "big.txt"
    eq.write_text(
        "joint q1 revolute\nunits m1=kg, m2=kg, m3=kg, m4=kg, m5=kg, m6=kg, m7=kg, m8=kg\n"
        "tau1 = (m1+m2+m3+m4+m5+m6+m7+m8)^64*q1_ddot\n"
    )
    code, out, err, seconds = run_limited("grade", str(eq), cwd=tmp_path)
    _one_line(code, out, err, "line 3: tau1: too large to grade")
    assert seconds < SECONDS
    eq.write_text(
        "joint q1 revolute\nunits m1=kg\ntau1 = "
        + " * ".join([f"(m1 + {k}*q1 + q1_dot + q1_ddot)" for k in range(1, 21)])
        + "\n"
    )
    code, out, err, seconds = run_limited("grade", str(eq), cwd=tmp_path)
    _one_line(code, out, err, "too large to grade")
    eq.write_text("joint q1 revolute\nunits m1=kg\ntau1 = m1*zz\n")
    code, out, err, _ = run_limited("grade", str(eq), cwd=tmp_path)
    _one_line(code, out, err, "undeclared symbol 'zz'", "'units' line")


@pytest.mark.parametrize(
    "edit",
    [
        lambda t: t.replace("gravity: [0, -g, 0]", "gravity: [0.5, -g, 0]"),  # symbolic planar 2R, tilted gravity
    ],
)
def test_former_identification_hangs_finish(tmp_path, edit):
    path = tmp_path / "planar_2r.yaml"
    path.write_text(edit((ROOT / "robots" / "planar_2r.yaml").read_text()))
    code, out, err, seconds = run_limited("derive", str(path), "-o", str(tmp_path / "out"), "--quiet", cwd=tmp_path)
    assert code == 0 and seconds < SECONDS, (code, err, seconds)


@pytest.mark.slow
def test_puma_with_a_runtime_g_derives_in_bounded_time(tmp_path):
    path = tmp_path / "puma.yaml"
    path.write_text(
        (ROOT / "robots" / "puma560.yaml").read_text().replace("  g: 9.81", "  g: {value: 9.81, runtime: true}")
    )
    code, out, err, seconds = run_limited(
        "derive", str(path), "-o", str(tmp_path / "out"), "--quiet", "--jobs", "1", cwd=tmp_path
    )
    assert code == 0 and seconds < 60, (code, err, seconds)


def test_outputs_keep_devices_links_and_modes(tmp_path):
    urdf = tmp_path / "a.urdf"
    urdf.write_text(
        '<robot name="a"><link name="a"/><link name="b"><inertial><mass value="1"/><origin xyz="0.1 0 0"/>'
        '<inertia ixx="0.1" iyy="0.1" izz="0.1"/></inertial></link><joint name="j" type="revolute"><parent link="a"/>'
        '<child link="b"/><axis xyz="0 0 1"/></joint></robot>'
    )
    code, out, err, _ = run_limited("import-urdf", str(urdf), "-o", "/dev/null", cwd=tmp_path)
    assert code == 0, err
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")  # still the device
    real = tmp_path / "real.yaml"
    real.write_text("old\n")
    real.chmod(0o600)
    (tmp_path / "link.yaml").symlink_to("real.yaml")
    code, out, err, _ = run_limited("import-urdf", str(urdf), "-o", str(tmp_path / "link.yaml"), cwd=tmp_path)
    assert code == 0, err
    assert (tmp_path / "link.yaml").is_symlink() and real.read_text().startswith("# Imported")
    assert (real.stat().st_mode & 0o777) == 0o600
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE, text=True)
    code, out, err, _ = run_limited("import-urdf", str(urdf), "-o", str(fifo), cwd=tmp_path)
    text, _ = reader.communicate(timeout=20)
    assert code == 0 and text.startswith("# Imported") and fifo.is_fifo()


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
def test_a_killed_derive_leaves_nothing_running_and_its_leftovers_are_cleaned(tmp_path):
    import signal
    import time

    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "symdyn", "derive", "robots/panda.yaml", "-o", str(out), "--jobs", "2", "--quiet"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    children: list[str] = []
    deadline = time.monotonic() + 90.0  # the workers start after the derivation (seconds on a loaded machine)
    while not children and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.5)
        children = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split()
    time.sleep(1.0)  # both workers running
    children = sorted(
        set(children)
        | set(subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout.split())
    )
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=20)
    time.sleep(1.0)

    def running(pid):  # a zombie (killed, not yet reaped by init) does not run
        try:
            return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] not in ("Z", "X")
        except OSError:
            return False

    alive = [c for c in children if running(c)]
    assert children and not alive, f"workers left running: {alive}"
    out.mkdir(exist_ok=True)
    stale = out / f".panda.{proc.pid}.abcd.tmp"  # what a writer killed while staging leaves
    stale.mkdir()
    code, _, err, _ = run_limited("derive", "robots/planar_2r.yaml", "-o", str(out), "--quiet", cwd=ROOT)
    assert code == 0, err
    assert not stale.exists()


def test_a_file_name_cannot_end_the_comments_of_the_generated_files(tmp_path):
    evil = tmp_path / 'x*\\ int"""\n*z.yaml'  # a file name cannot hold a slash, but quotes, backslashes, newlines
    evil.write_text((ROOT / "robots" / "planar_3r.yaml").read_text())
    code, out, err, _ = run_limited("derive", str(evil), "-o", str(tmp_path / "out"), "--quiet", cwd=tmp_path)
    assert code == 0, err
    header = (tmp_path / "out" / "planar_3r" / "planar_3r_dynamics.h").read_text()
    module = (tmp_path / "out" / "planar_3r" / "planar_3r_dynamics.py").read_text()
    assert "description: x___int_____z.yaml" in header and "description: x___int_____z.yaml" in module
    compile(module, "m.py", "exec")  # still one docstring


@pytest.mark.parametrize("value", ["1_0,0,0", "\u0661,0,0", "0x1,0,0"])
def test_command_line_numbers_are_plain(tmp_path, value):
    code, out, err, _ = run_limited(
        "simulate", "robots/planar_3r.yaml", "--q0", value, "--tau", "0,0,0", "--duration", "0.1", cwd=ROOT
    )
    assert code == 2 and "must be comma-separated numbers" in err and "Traceback" not in err, err
