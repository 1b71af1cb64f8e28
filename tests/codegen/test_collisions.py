"""Names cannot collide (issue 16): parameters named like the generated code's own locals, like
C macros, keywords of the targets or the header's own names give the same numbers as a twin with
neutral names, in numpy and in C compiled as C99, GNU C and C++ after other libc headers and the
including program's own macros."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pytest

import symdyn
from symdyn.codegen.backends import backend
from symdyn.codegen.backends.c import render_c
from symdyn.codegen.backends.cpp import render_cpp
from symdyn.codegen.backends.numpy import render_python
from symdyn.codegen.files import write_texts
from symdyn.codegen.functions import FUNCTIONS as REGISTRY
from symdyn.codegen.modules import load_module
from symdyn.codegen.spec import function_specs
from symdyn.codegen.stdlib_names import CXX_GLOBALS
from symdyn.verify import check as CHK

#: the generated code's locals (sines, cosines, temporaries, CSE and LDL locals), macros of the C
#: library and of GNU/C++ builds, the header's argument and helper names, numpy's
NAMES = [
    "s1",
    "c1",
    "s2",
    "c2",
    "s12",
    "c12",
    "s123",
    "sa0",
    "ca0",
    "t0",
    "t5",
    "t12",
    "x0",
    "x3",
    "x_0",
    "e1_0",
    "d0",
    "r0",
    "l1_0",
    "z0",
    "detJ",
    "NAN",
    "INFINITY",
    "HUGE_VAL",
    "FP_NAN",
    "MATH_ERRNO",
    "math_errhandling",
    "M_PI",
    "linux",
    "unix",
    "EOF",
    "EDOM",
    "ERANGE",
    "I",
    "M",
    "tau",
    "params",
    "out",
    "main",
    "errno",
    "NULL",
    "p",
    "q",
    "qd_",
    "h",
    "k",
    "u",
    "T",
    "J",
    "f_tip",
    "np",
    "math",
    "PARAMS",
    "DOF",
    "isfinite",
    "sinf",
    "fabs",
    "pow",
    "Mx",
    "Y",
]
STATE = (np.array([0.3, -0.7, 0.12, 0.9]), np.array([0.5, 1.1, -0.4, 0.2]), np.array([1.5, -2.0, 0.7, -0.3]))
FUNCTIONS = [
    "inverse_dynamics",
    "forward_dynamics",
    "mass_matrix",
    "gravity_terms",
    "coriolis_matrix",
    "kinetic_energy",
]
#: macros the including program defines, named like parameters, before the header (the header
#: sets them aside and gives them back)
USER_MACROS = ["t0 oops", "c1 +", "x0 1", "p *", "M 3", "tau", "detJ ]"]


def _doc(name: str, names: list[str]) -> dict:
    """A 4-joint arm in which every parameter enters: masses, centres of mass, lengths, inertia
    (4 joints: above 3 the code is not also tried in expanded form, which many symbols make slow)."""
    params = {"g": 9.81}
    for k, nm in enumerate(names):
        params[nm] = {"value": 0.05 + 0.01 * k, "runtime": True}
    third = len(names) // 3
    groups = [names[:third], names[third : 2 * third], names[2 * third :]]

    def combo(group, offset):
        return " + ".join([str(offset)] + [f"{0.1 + 0.01 * k}*{nm}" for k, nm in enumerate(group)])

    links = [
        {
            "joint": "revolute",
            "mass": combo(groups[0], 1),
            "com": [combo(groups[1], 0.1), 0, 0.02],
            "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": combo(groups[2], 0.01)},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "a": combo(groups[2], 0.05),
            "mass": combo(groups[1], 1),
            "com": [0.2, 0.01, combo(groups[0], 0)],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.02},
        },
        {
            "joint": "prismatic",
            "alpha": "pi/2",
            "a": combo(groups[0], 0.1),
            "mass": combo(groups[2], 0.5),
            "com": [0, combo(groups[1], 0), 0.05],
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "d": 0.1,
            "mass": 0.3,
            "com": [0.01, 0, 0.02],
            "inertia": {"ixx": 0.001, "iyy": 0.001, "izz": 0.002},
        },
    ]
    return {"symdyn": 1, "name": name, "gravity": [0, "-g", 0], "parameters": params, "links": links}


def _emit(robot, tmp_path):
    dyn = symdyn.derive(robot, cartesian=False)
    specs = function_specs(dyn, FUNCTIONS)
    header = tmp_path / f"{robot.name}_dynamics.h"
    header.write_text(render_c(dyn, specs))
    module = tmp_path / f"{robot.name}_dynamics.py"
    module.write_text(render_python(dyn, specs))
    if robot.name not in CXX_GLOBALS:  # the cpp target refuses those (tests/codegen/test_robot_names.py)
        (tmp_path / f"{robot.name}_dynamics.hpp").write_text(render_cpp(dyn, specs))
    for target in ("casadi", "matlab"):
        write_texts(tmp_path, backend(target).texts(dyn, specs, None))
    _SPECS[robot.name] = specs
    return header, load_module(module)


_SPECS: dict = {}


DRIVER = """\
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <errno.h>
{complex}
{macros}
#include "{header}"
{undefs}
int main(void)
{{
    {name}_params p = {name}_params_default();
    {name}_real q[4] = {{0.3, -0.7, 0.12, 0.9}}, qd[4] = {{0.5, 1.1, -0.4, 0.2}}, qdd[4] = {{1.5, -2.0, 0.7, -0.3}};
    {name}_real tau[4], M[16];
    {name}_inverse_dynamics(q, qd, qdd, &p, tau);
    {name}_mass_matrix(q, &p, M);
    printf("%.17g %.17g %.17g %.17g %.17g %.17g\\n", tau[0], tau[1], tau[2], tau[3], M[0], M[5]);
    return 0;
}}
"""


def _run_c(header, name, mode, tmp_path, macros=()) -> np.ndarray:
    if CHK.find_compiler(mode == "c++") is None:
        pytest.skip("no C/C++ compiler")
    src = tmp_path / f"drive_{mode.replace('+', 'x')}.{'cpp' if mode == 'c++' else 'c'}"
    src.write_text(
        DRIVER.format(
            complex="" if mode == "c++" else "#include <complex.h>",
            header=header.name,
            name=name,
            macros="\n".join(f"#define {m}" for m in macros),
            undefs="\n".join(f"#undef {m.split()[0]}" for m in macros),
        )
    )  # the program's macros are back after the header
    exe = tmp_path / f"drive_{mode.replace('+', 'x')}"
    flags = {"c99": ["-std=c99", "-pedantic"], "gnu": ["-std=gnu11"], "c++": ["-std=c++17", "-pedantic"]}[mode]
    cc = CHK.find_compiler(mode == "c++")
    done = subprocess.run(
        [cc, *flags, "-Wall", "-Wextra", "-Werror", f"-I{tmp_path}", str(src), "-o", str(exe), "-lm"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    return np.array([float(x) for x in out.split()])


@pytest.fixture(scope="module")
def pair(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("collisions")
    neutral = [f"n{k}" for k in range(len(NAMES))]
    a = symdyn.load_robot(_doc("clash", NAMES))
    b = symdyn.load_robot(_doc("plain", neutral))
    return tmp, a, b, _emit(a, tmp), _emit(b, tmp)


def test_numpy_gives_the_numbers_of_the_neutral_twin(pair):
    _, a, b, (_, ma), (_, mb) = pair
    x = CHK.random_inputs(4, 6, seed=1)
    for fn in FUNCTIONS:
        spec_inputs = REGISTRY[fn].inputs
        got, want = (getattr(m, fn)(*[x[k] for k in spec_inputs]) for m in (ma, mb))
        got, want = (CHK.joined(v) for v in (got, want))
        assert CHK.relative_error(got, want) < 1e-13, fn  # the same terms, summed in the names' order
    # and they are the numbers of the description: the numeric Newton-Euler
    from symdyn.verify import numeric_ne as NE
    from symdyn.verify.model import numeric_chain, parameter_values

    chain = numeric_chain(a, parameter_values(a))
    ref = np.array([NE.inverse_dynamics(chain, *s) for s in zip(x["q"], x["qd"], x["qdd"])])
    assert CHK.relative_error(ma.inverse_dynamics(x["q"], x["qd"], x["qdd"]), ref) < 1e-12
    assert set(ma.PARAMS) == set(NAMES)  # every runtime parameter a key, by its own name


@pytest.mark.casadi
@pytest.mark.octave
def test_casadi_and_octave_give_the_numbers_of_the_neutral_twin(pair):
    """Parameters named like the CasADi module's and the MATLAB functions' own names (p, q, M,
    tau, math, ...) change nothing: both targets give the numpy module's numbers."""
    from symdyn.verify.runners import CasadiRunner, OctaveRunner, find_octave

    tmp, a, _, (_, ma), _ = pair
    x = CHK.random_inputs(4, 3, seed=2)
    values = CHK.check_values(a)
    pv = [values[p.symbol] for p in a.parameters if p.kind != "constant"]
    ref = {}
    for spec in _SPECS["clash"]:
        got = getattr(ma, spec.name)(*[x[k.name] for k in spec.inputs])
        ref[spec.name] = CHK.joined(got[:-1] if spec.status else got)
    try:
        import casadi  # noqa: F401
    except ImportError:
        casadi = None
    if casadi is not None:
        runner = CasadiRunner(load_module(tmp / "clash_casadi.py"), {s.name: s for s in _SPECS["clash"]})
        for fn in FUNCTIONS:
            outs, _ = runner.call(fn, x, pv)
            got = CHK.joined(outs)
            assert CHK.relative_error(got.reshape(np.shape(ref[fn])), ref[fn]) < 1e-12, fn
    octave = find_octave()
    if octave is not None:
        results = OctaveRunner(tmp / "matlab", a, _SPECS["clash"], octave).run(x, values, tmp / "octave_clash")
        for fn in FUNCTIONS:
            got = CHK.joined(results[fn][0])
            assert CHK.relative_error(got.reshape(np.shape(ref[fn])), ref[fn]) < 1e-12, fn
    if casadi is None or octave is None:
        if os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"):
            pytest.fail("casadi and GNU Octave are installed in CI")
        pytest.skip("casadi or GNU Octave not installed")


@pytest.mark.compiler
@pytest.mark.parametrize("mode", ["c99", "gnu", "c++"])
def test_c_compiles_strictly_and_gives_the_same_numbers(pair, mode):
    tmp, a, b, (ha, ma), (hb, _) = pair
    got, want = _run_c(ha, "clash", mode, tmp, USER_MACROS), _run_c(hb, "plain", mode, tmp)
    assert CHK.relative_error(got, want) < 1e-13
    ref = ma.inverse_dynamics(*STATE)
    assert CHK.relative_error(got[:4], ref) < 1e-14


CPP_DRIVER = """\
#include <cmath>
#include <cstdio>
#include <vector>
#include <Eigen/Core>
{macros}
#include "{header}"
{undefs}
int main()
{{
    const Eigen::Vector4d q(0.3, -0.7, 0.12, 0.9), qd(0.5, 1.1, -0.4, 0.2), qdd(1.5, -2.0, 0.7, -0.3);
    const {name}::Params<double> p;
    const Eigen::Vector4d tau = {name}::inverse_dynamics(q, qd, qdd, p);
    const Eigen::Matrix4d M = {name}::mass_matrix(q, p);
    std::printf("%.17g %.17g %.17g %.17g %.17g %.17g\\n", tau(0), tau(1), tau(2), tau(3), M(0, 0), M(1, 1));
    return 0;
}}
"""


@pytest.mark.compiler
def test_cpp_header_compiles_strictly_and_gives_the_same_numbers(pair):
    """The C++ target with the same hostile names and the including program's macros."""
    tmp, a, b, (ha, ma), (hb, _) = pair
    eigen = CHK.find_eigen()
    if CHK.find_compiler(True) is None or eigen is None:
        pytest.skip("no C++ compiler or no Eigen")
    got = {}
    for name, macros in (("clash", USER_MACROS), ("plain", ())):
        src = tmp / f"drive_{name}_hpp.cpp"
        src.write_text(
            CPP_DRIVER.format(
                header=f"{name}_dynamics.hpp",
                name=name,
                macros="\n".join(f"#define {m}" for m in macros),
                undefs="\n".join(f"#undef {m.split()[0]}" for m in macros),
            )
        )
        exe = tmp / f"drive_{name}_hpp"
        done = subprocess.run(
            [
                CHK.find_compiler(True),
                "-std=c++17",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-isystem",
                str(eigen),
                f"-I{tmp}",
                str(src),
                "-o",
                str(exe),
            ],
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr[-3000:]
        got[name] = np.array(
            [float(x) for x in subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout.split()]
        )
    assert CHK.relative_error(got["clash"], got["plain"]) < 1e-13
    assert CHK.relative_error(got["clash"][:4], ma.inverse_dynamics(*STATE)) < 1e-14


@pytest.mark.compiler
@pytest.mark.parametrize("robot_name", ["linux", "unix", "main", "errno", "math", "np", "p", "i"])
def test_robot_names_like_macros_and_libraries_work(robot_name, tmp_path):
    doc = _doc(robot_name, ["la", "lb", "lc"])
    header, module = _emit(symdyn.load_robot(doc), tmp_path)
    got = _run_c(header, robot_name, "gnu", tmp_path)
    ref = module.inverse_dynamics(*STATE)
    assert CHK.relative_error(got[:4], ref) < 1e-14


@pytest.mark.parametrize(
    "doc, message",
    [
        ({"name": "_"}, "name: cannot be used as the robot name: '_' begins with an underscore (reserved in C)"),
        ({"name": "my__arm"}, "name: cannot be used as the robot name: 'my__arm' contains a double underscore"),
        (
            {"parameters": {"arm_DOF": 1}},
            (
                "parameters.arm_DOF: parameter name 'arm_DOF' is not allowed: names beginning with 'arm_' or 'ARM_' "
                "belong to the generated header"
            ),
        ),
        (
            {"parameters": {"ARM_SINGULAR_TOL": 1}},
            "parameters.ARM_SINGULAR_TOL: parameter name 'ARM_SINGULAR_TOL' is not allowed",
        ),
        (
            {"parameters": {"Arm_dynamics_H": 1}},
            "parameters.Arm_dynamics_H: parameter name 'Arm_dynamics_H' is not allowed",
        ),
        (
            {"parameters": {"a__b": 1}},
            "parameters.a__b: parameter name 'a__b' is not allowed: 'a__b' contains a double underscore",
        ),
    ],
)
def test_the_headers_own_names_are_refused(doc, message):
    base = {"symdyn": 1, "name": "arm", "links": [{"joint": "revolute", "mass": 1, "com": [0.1, 0, 0]}]}
    full = {**base, **doc}
    if "parameters" in doc:
        full["links"] = [{"joint": "revolute", "mass": 1, "com": [" + ".join(["0.1", *doc["parameters"]]), 0, 0]}]
    with pytest.raises(symdyn.SymdynError) as info:
        symdyn.load_robot(full)
    assert message in str(info.value)


def test_latex_keeps_parameters_apart_from_the_notation():
    from symdyn.latex.notation import symbol_names

    r = symdyn.load_robot(
        {
            "symdyn": 1,
            "name": "x",
            "parameters": {"s1": 1, "theta2": 1, "d3": 1, "m_1": 1, "m1": 1, "l1": 1, "c12": 1},
            "links": [{"joint": "revolute", "mass": "s1 + theta2 + d3 + m_1 + m1 + l1 + c12"}],
        }
    )
    names = {str(k): v for k, v in symbol_names(r).items()}
    assert names["s1"] == r"\mathrm{s1}" and names["c12"] == r"\mathrm{c12}" and names["theta2"] == r"\mathrm{theta2}"
    assert names["d3"] == r"\mathrm{d3}" and names["m1"] == r"\mathrm{m1}" and names["m_1"] == r"\mathrm{m\_1}"
    assert names["l1"] == "l_{1}"
