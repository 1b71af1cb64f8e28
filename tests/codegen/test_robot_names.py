"""Robot names against the C, C++ and MATLAB/Octave standard libraries.

The C++ header opens ``namespace NAME``: a robot named like a global of the standard headers
(``exp``, ``time``, ``size_t``, ``errno``, and ``linux`` under GNU C++) is refused at derive time
with one line, and every other name symdyn accepts compiles, under -std=c++17 and -std=gnu++17.
The C header's names are NAME_<suffix>: a name for which one of them is a C or POSIX name is
refused for the c target. No Octave function is named like a generated MATLAB file.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys

import pytest
from support import stdlib_names as STD

import symdyn
from symdyn.codegen.emit import build
from symdyn.codegen.functions import FUNCTIONS
from symdyn.codegen.stdlib_names import C_PREFIXES, CXX_GLOBALS
from symdyn.description.schema import C_KEYWORDS, CPP_KEYWORDS
from symdyn.verify import check as CHK
from symdyn.verify.runners import find_octave

IN_CI = bool(os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"))
#: the names of the issue that made g++ fail ('namespace exp' redeclared), and GNU's macros
REPORTED = (
    "exp abs fabs pow log floor round hypot atan2 tanh sinf time malloc printf div size_t int8_t ptrdiff_t errno isnan "
    "linux unix signbit"
).split()


def _toolchain():
    cxx, eigen = CHK.find_compiler(cxx=True), CHK.find_eigen()
    if cxx is None or eigen is None:
        if IN_CI:
            pytest.fail("no C++ compiler or no Eigen in CI")
        pytest.skip("no C++ compiler or no Eigen (apt-get install g++ libeigen3-dev)")
    return cxx, str(eigen)


def _arm(name: str, params: dict | None = None) -> dict:
    names = list(params or {})
    mass = " + ".join(["1", *names]) if names else 1
    return {
        "symdyn": 1,
        "name": name,
        "gravity": [0, 0, -9.81],
        "parameters": dict(params or {}),
        "links": [
            {
                "joint": "revolute",
                "mass": mass,
                "com": [0.2, 0.01, 0],
                "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.03},
                "friction": {"coulomb": 0.1},
            }
        ],
    }


def test_the_reported_names_are_refused_for_cpp_in_one_line_and_kept_for_c(tmp_path):
    assert set(REPORTED) <= CXX_GLOBALS
    robot = symdyn.load_robot(_arm("exp"))
    dyn = symdyn.derive(robot)
    assert "exp_dynamics.h" in build(dyn, targets=("c", "python")).texts  # C and numpy have no such clash
    with pytest.raises(
        symdyn.SymdynError, match=r"name: 'exp' is a global name of the C, C\+\+ or POSIX standard headers"
    ):
        build(dyn, targets=("cpp",))
    path = tmp_path / "time.yaml"
    path.write_text("symdyn: 1\nname: time\nlinks:\n  - {joint: revolute, mass: 1, com: [0.2, 0, 0]}\n")
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "derive",
            str(path),
            "-o",
            str(tmp_path / "out"),
            "--targets",
            "c,cpp",
            "--quiet",
        ],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 1 and done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    assert "name: 'time' is a global name" in done.stderr and "rename the robot (e.g. time_arm)" in done.stderr
    assert not (tmp_path / "out" / "time").exists()  # nothing written


def test_a_name_that_makes_a_c_header_name_a_posix_one_is_refused_for_c():
    assert "itimer" in C_PREFIXES  # ITIMER_REAL of <sys/time.h> would be the header's scalar switch
    dyn = symdyn.derive(symdyn.load_robot(_arm("itimer")))
    with pytest.raises(
        symdyn.SymdynError, match=r"name: 'itimer' would make one of the C header's names \(itimer_real, ITIMER_REAL"
    ):
        build(dyn, targets=("c",))
    assert "itimer_dynamics.py" in build(dyn, targets=("python",)).texts


@pytest.mark.compiler
def test_every_robot_name_symdyn_accepts_opens_a_namespace_that_compiles(tmp_path):
    """Every lower-case identifier of the standard headers (C++17, C, POSIX, Eigen) that symdyn
    does not refuse opens ``namespace NAME`` after all of them, as C++17 and GNU C++17."""
    cxx, eigen = _toolchain()
    text = STD._includes(STD.CXX_HEADERS + STD.C_HEADERS + STD.POSIX_HEADERS + STD.EIGEN_HEADERS)
    src = tmp_path / "names.cpp"
    src.write_text(text)
    names: set[str] = set()
    for std in STD.CXX_STANDARDS:
        pre = subprocess.run(
            [cxx, f"-std={std}", "-isystem", eigen, "-E", "-P", str(src)], capture_output=True, text=True, check=True
        )
        names |= {t for t in re.findall(r"\b[A-Za-z_]\w*\b", pre.stdout) if STD.ROBOT.fullmatch(t)}
    accepted = sorted(names - CXX_GLOBALS - C_KEYWORDS - CPP_KEYWORDS)
    assert len(accepted) > 3000 and {"vector", "string", "cout", "panda", "ur5"} & set(accepted) == {
        "vector",
        "string",
        "cout",
    }
    src.write_text(
        text
        + "".join(f"namespace {n} {{ inline int dof() {{ return 1; }} }}\n" for n in accepted)
        + "int main() { return vector::dof() - 1; }\n"
    )
    for std in STD.CXX_STANDARDS:
        proc = subprocess.run(
            [cxx, f"-std={std}", "-isystem", eigen, "-fsyntax-only", str(src)], capture_output=True, text=True
        )
        assert proc.returncode == 0, (std, proc.stderr[:3000])


@pytest.mark.compiler
@pytest.mark.parametrize("std", STD.CXX_STANDARDS)
def test_headers_named_like_library_names_and_parameters_named_like_eigens_macros_compile(std, tmp_path):
    """Whole headers: robots named like std:: names (accepted: they are not global), with
    parameters named like the macros of Eigen and of the C library, which the header sets aside."""
    cxx, eigen = _toolchain()
    params = {
        p: {"value": 0.1, "runtime": True}
        for p in (
            "eigen_assert",
            "eigen_internal_assert",
            "eigen_plain_assert",
            "EIGEN_ASSERT",
            "errno",
            "NAN",
            "EIGEN_STRONG_INLINE",
            "linux",
        )
    }
    programs = []
    for name in ("vector", "string", "cout"):
        out = build(symdyn.derive(symdyn.load_robot(_arm(name, params))), targets=("cpp",)).texts[
            f"{name}_dynamics.hpp"
        ]
        (tmp_path / f"{name}_dynamics.hpp").write_text(out)
        programs.append(name)
    body = (
        "".join(f'#include "{n}_dynamics.hpp"\n' for n in programs)
        + "#include <vector>\n#include <string>\n#include <iostream>\n"
    )
    body += "int main() {\n    Eigen::Matrix<double, 1, 1> q; q << 0.3;\n    double s = 0;\n"
    body += "".join(f"    s += {n}::inverse_dynamics(q, q, q)(0);\n" for n in programs)
    body += (
        '    std::vector<double> v{s}; std::string t = "ok"; std::cout << (v[0] != 0 ? t : t) << "\\n";\n'
        "    return 0;\n}\n"
    )
    (tmp_path / "main.cpp").write_text(body)
    proc = subprocess.run(
        [
            cxx,
            f"-std={std}",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-isystem",
            eigen,
            str(tmp_path / "main.cpp"),
            "-o",
            str(tmp_path / "main"),
        ],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr[:3000]
    assert subprocess.run([str(tmp_path / "main")], capture_output=True, text=True).stdout == "ok\n"


@pytest.mark.compiler
def test_the_cpp_header_uses_no_macro_a_parameter_could_set_aside(tmp_path):
    """Past the point where the header sets aside the macros named like a parameter, it uses no
    macro of the standard headers or Eigen (eigen_assert was one: a parameter of that name broke it)."""
    cxx, eigen = _toolchain()
    text = build(
        symdyn.derive(symdyn.load_robot(_arm("arm", {"k1": {"value": 0.1, "runtime": True}}))), targets=("cpp",)
    ).texts["arm_dynamics.hpp"]
    after = text[text.index('#pragma push_macro("k1")') :]
    src = tmp_path / "m.cpp"
    src.write_text(STD._includes(STD.CXX_HEADERS + STD.C_HEADERS + STD.POSIX_HEADERS + STD.EIGEN_HEADERS))
    macros = set(
        re.findall(
            r"^#define (\w+)",
            subprocess.run(
                [cxx, "-std=gnu++17", "-isystem", eigen, "-dM", "-E", str(src)],
                capture_output=True,
                text=True,
                check=True,
            ).stdout,
            re.M,
        )
    )
    used = set(re.findall(r"\b[A-Za-z_]\w*\b", re.sub(r"/\*.*?\*/", "", after, flags=re.S)))
    assert used & macros == set()


@pytest.mark.slow  # the probe compiles the standard headers four times
@pytest.mark.compiler
def test_the_committed_names_hold_every_collision_of_this_machines_libraries():
    """tests/support/stdlib_names.py read off this machine's glibc, libstdc++ and Eigen: every
    collision it finds is in symdyn/codegen/stdlib_names.py (refresh it with --write)."""
    cxx, eigen = _toolchain()
    assert STD.cxx_collisions(cxx, eigen) <= CXX_GLOBALS
    assert STD.c_collisions() <= C_PREFIXES


@pytest.mark.octave
def test_no_octave_function_is_named_like_a_generated_matlab_file():
    """The MATLAB target writes NAME_<function>.m and NAME_params.m: no function or keyword of
    GNU Octave ends like one, so no robot name can shadow or be shadowed by one."""
    octave = find_octave()
    if octave is None:
        if IN_CI:
            pytest.fail("GNU Octave not found in CI")
        pytest.skip("GNU Octave not found (apt-get install octave)")
    done = subprocess.run(
        [
            octave,
            "--no-gui",
            "--norc",
            "--quiet",
            "--eval",
            'f = [__list_functions__(); __builtins__(); iskeyword()]; printf("%s\\n", f{:});',
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    names = set(done.stdout.split())
    assert len(names) > 1000 and "exp" in names
    suffixes = [*FUNCTIONS, "params"]
    assert [n for n in names for s in suffixes if n.endswith("_" + s)] == []
