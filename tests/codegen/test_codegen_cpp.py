"""Emitted C++ headers (``--targets cpp``, NAME_dynamics.hpp): C++17 and Eigen, every function a
template on the scalar. They compile with -Wall -Wextra -Werror for double, float (with
-Wdouble-promotion -Wfloat-conversion) and Eigen::AutoDiffScalar; every function agrees with
the independent numeric references and with the C header; automatic differentiation through
the templated inverse and forward dynamics reproduces the emitted closed-form derivatives."""

import ctypes
import os
import subprocess
import sys
from functools import lru_cache

import numpy as np
import pytest
from support.shared import _WORK, c_library, generated, robot, tolerance

import symdyn
from symdyn.codegen.backends.cpp import render_cpp
from symdyn.verify import check as CHK

pytestmark = pytest.mark.compiler

#: robots of every convention and joint type, with and without runtime parameters and tasks
SLOW = pytest.mark.slow
CPP_ROBOTS = [
    "planar_2r",
    *(pytest.param(n, marks=SLOW) for n in ("one_link", "rp_arm", "puma560", "spatial_3dof_std", "spatial_urdf")),
]
IN_CI = bool(os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"))


def _toolchain():
    cxx, eigen = CHK.find_compiler(cxx=True), CHK.find_eigen()
    if cxx is None or eigen is None:
        if IN_CI:  # CI installs both (.ci/run): a skip there would hide the target
            pytest.fail("no C++ compiler or no Eigen in CI")
        pytest.skip("no C++ compiler or no Eigen (apt-get install g++ libeigen3-dev)")
    return cxx, eigen


@lru_cache(maxsize=None)
def header(name: str):
    gen, _, _ = generated(name)
    path = _WORK / name / f"{name}_dynamics.hpp"
    path.write_text(render_cpp(gen.dynamics, gen.specs))
    return path


@lru_cache(maxsize=None)
def cpp_library(name: str, use_float: bool = False):
    _toolchain()
    gen, _, _ = generated(name)
    return CHK.compile_library(
        header(name),
        gen.specs,
        robot(name),
        _WORK / name / ("cpp_float" if use_float else "cpp"),
        target="cpp",
        use_float=use_float,
    )


@pytest.mark.parametrize("name", CPP_ROBOTS)
def test_cpp_functions_match_the_references_and_the_c_header(name):
    gen, _, _ = generated(name)
    lib, clib = cpp_library(name), c_library(name)
    r = robot(name)
    values = CHK.check_values(r, seed=5)
    count = 8
    inputs = CHK.random_inputs(r.dof, count, seed=5)
    for spec in gen.specs:
        outs, status = lib.call(spec.name, inputs, lib.params(r, values))
        couts, cstatus = clib.call(spec.name, inputs, clib.params(r, values))
        assert list(status) == list(cstatus), spec.name
        out, cout = CHK.joined(outs), CHK.joined(couts)
        ok = status == 0
        assert CHK.relative_error(out[ok], cout[ok]) <= 1e-14, spec.name
        ref = CHK.reference(r, values, spec.name, inputs)
        tol = (
            1e-9
            if spec.name.startswith("cartesian_")
            else max(tolerance(name), 1e-10 if spec.name.endswith("_derivatives") else 0)
        )
        keep = ok & ~np.isnan(ref.reshape(count, -1)).any(axis=1)
        assert CHK.relative_error(out.reshape(ref.shape)[keep], ref[keep]) < tol, spec.name
        if spec.status:
            assert np.all(np.isnan(out[~ok])), spec.name  # a failed call gives NaN, as the C header does


@pytest.mark.parametrize("name", ["planar_2r", *(pytest.param(n, marks=SLOW) for n in ("puma560", "spatial_urdf"))])
def test_cpp_float_computes_in_float_and_agrees_with_double(name):
    """-Wdouble-promotion -Wfloat-conversion -Werror: no literal or constant of the float build is a double."""
    lib, double = cpp_library(name, use_float=True), cpp_library(name)
    assert lib.real is ctypes.c_float
    r = robot(name)
    values = CHK.check_values(r, seed=2)
    inputs = CHK.random_inputs(r.dof, 6, seed=2)
    for fname in ("inverse_dynamics", "mass_matrix", "gravity_terms", "forward_kinematics"):
        (a,), _ = lib.call(fname, inputs, lib.params(r, values))
        (b,), _ = double.call(fname, inputs, double.params(r, values))
        assert CHK.relative_error(a, b) <= 2e-4, fname


# a backslash ending a line joins it to the next (no newline in the text)
AUTODIFF = """
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>
#include <cstdio>
#include "HEADER"

constexpr int N = NAME::dof;
using Derivatives = DERIVATIVES;
using AD = Eigen::AutoDiffScalar<Derivatives>;

/* x, seeded with unit derivatives from column `first` of 3N (q, qd, then tau or qdd); unseeded:
 * zero derivatives, or none at all for a dynamic size (a constant, as AD(x) gives it) */
static Eigen::Matrix<AD, N, 1> seeded(const Eigen::Matrix<double, N, 1> &x, int first, bool seed)
{
    Eigen::Matrix<AD, N, 1> out;
    for (int i = 0; i < N; ++i) {
        out(i) = AD(x(i));
        if (seed) {
            out(i).derivatives() = Derivatives::Zero(3 * N);
            out(i).derivatives()(first + i) = 1;
        } else if (Derivatives::SizeAtCompileTime != Eigen::Dynamic) {
            out(i).derivatives().setZero();
        }
    }
    return out;
}

static Eigen::MatrixXd values(const Eigen::Matrix<AD, N, N> &m)
{
    Eigen::MatrixXd out(N, N);
    for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j)
            out(i, j) = m(i, j).value();
    return out;
}

static double relative(const Eigen::MatrixXd &a, const Eigen::MatrixXd &b)
{
    return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

int main()
{
    double worst = 0;
    for (int k = 0; k < 5; ++k) {
        Eigen::Matrix<double, N, 1> q, qd, x;
        for (int i = 0; i < N; ++i) {
            q(i) = std::sin(1.3 * k + 0.7 * i + 0.2);
            qd(i) = std::cos(0.9 * k - 0.4 * i);
            x(i) = 0.5 * std::sin(2.1 * k + i);
        }
        PARAMS_AD
        const auto qa = seeded(q, 0, true), qda = seeded(qd, N, true);
        /* inverse dynamics by AD against the emitted d tau / d q, d tau / d qd */
        const auto tau = NAME::inverse_dynamics(qa, qda, seeded(x, 2 * N, true) ARGS_AD);
        Eigen::MatrixXd J(N, 3 * N);
        for (int i = 0; i < N; ++i)
            J.row(i) = tau(i).derivatives().transpose();
        const auto [dq, dqd] = NAME::inverse_dynamics_derivatives(q, qd, x ARGS);
        worst = std::max({worst, relative(J.leftCols(N), dq), relative(J.middleCols(N, N), dqd),
                          relative(J.rightCols(N), NAME::mass_matrix(q ARGS))});
        /* forward dynamics by AD against the emitted d qdd / d q, d qdd / d qd and M^-1 */
        int status = -1;
        const auto qdd = NAME::forward_dynamics(qa, qda, seeded(x, 2 * N, true) ARGS_AD, &status);
        if (status != 0)
            return 2;
        for (int i = 0; i < N; ++i)
            J.row(i) = qdd(i).derivatives().transpose();
        const auto [aq, aqd, Minv] = NAME::forward_dynamics_derivatives(q, qd, x ARGS, &status);
        if (status != 0)
            return 3;
        worst = std::max({worst, relative(J.leftCols(N), aq), relative(J.middleCols(N, N), aqd), \
relative(J.rightCols(N), Minv)});
        /* derivatives by q only: qd and the last input are constants (and the parameters too) */
        const auto tq = NAME::inverse_dynamics(qa, seeded(qd, N, false), seeded(x, 2 * N, false) ARGS_AD);
        const auto aq_only = NAME::forward_dynamics(qa, seeded(qd, N, false), seeded(x, 2 * N, false) ARGS_AD, &status);
        if (status != 0)
            return 4;
        Eigen::MatrixXd K(N, 3 * N);
        for (int i = 0; i < N; ++i) {
            J.row(i) = tq(i).derivatives().transpose();
            K.row(i) = aq_only(i).derivatives().transpose();
        }
        worst = std::max({worst, relative(J.leftCols(N), dq), \
relative(J.rightCols(2 * N), Eigen::MatrixXd::Zero(N, 2 * N)),
                          relative(K.leftCols(N), aq), \
relative(values(NAME::mass_matrix(qa ARGS_AD)), NAME::mass_matrix(q ARGS))});
        if (NAME::forward_dynamics(qa, qda, seeded(x, 2 * N, true), &status).size() != N || status != 0)
            return 5;  /* the default parameters with a status */
    }
    std::printf("%.3e\\n", worst);
    return 0;
}
"""


@pytest.mark.parametrize(
    "derivatives", [pytest.param("fixed", marks=SLOW), "dynamic"]
)  # default: dynamic, the harder case
@pytest.mark.parametrize(
    "name", ["planar_2r", *(pytest.param(n, marks=SLOW) for n in ("rp_arm", "puma560", "spatial_urdf"))]
)
def test_autodiff_through_the_cpp_header_equals_the_emitted_derivatives(name, derivatives, tmp_path):
    """Eigen::AutoDiffScalar through the templated inverse and forward dynamics (friction and
    runtime parameters included) against the closed-form derivative functions of the same header;
    with fixed-size derivatives and with Eigen::VectorXd ones, where inputs and parameters given
    without derivatives are constants."""
    cxx, eigen = _toolchain()
    r = robot(name)
    params = [p for p in r.parameters if p.kind != "constant"]
    assign = (
        f"{name}::Params<double> p; {name}::Params<AD> pa; "
        + " ".join(f"pa.{p.name} = AD(p.{p.name});" for p in params)
        if params
        else ""
    )
    der = "Eigen::Matrix<double, 3 * N, 1>" if derivatives == "fixed" else "Eigen::VectorXd"
    src = (
        AUTODIFF.replace("HEADER", str(header(name)))
        .replace("NAME", name)
        .replace("PARAMS_AD", assign)
        .replace("DERIVATIVES", der)
        .replace("ARGS_AD", ", pa" if params else "")
        .replace("ARGS", ", p" if params else "")
    )
    (tmp_path / "ad.cpp").write_text(src)
    cmd = [cxx, *CHK.CXX_FLAGS, "-O1", "-isystem", str(eigen), str(tmp_path / "ad.cpp"), "-o", str(tmp_path / "ad")]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    run = subprocess.run([str(tmp_path / "ad")], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run
    assert float(run.stdout) < 1e-10, run.stdout


# a backslash ending a line joins it to the next (no newline in the text)
HYGIENE = """
#define l1 broken_l1
#include "H"
#include "HPP"
#if !defined(l1) || !defined(planar_2r_sin) || !defined(planar_2r_R)
#error "the including program's and the C header's macros were not restored"
#endif
#undef l1
int main()
{
    Eigen::Vector2d q(0.3, -0.2), qd(0.1, 0.4), qdd(-0.5, 0.2);
    double tau[2];
    planar_2r_params p = planar_2r_params_default();
    planar_2r_inverse_dynamics(q.data(), qd.data(), qdd.data(), &p, tau);
    const Eigen::Vector2d t = planar_2r::inverse_dynamics(q, qd, qdd);
    const Eigen::Vector2d s = planar_2r::inverse_dynamics(q + 0 * qd, qd.array().matrix(), Eigen::VectorXd(qdd));  \
// expressions, dynamic size
    return (t - Eigen::Map<Eigen::Vector2d>(tau)).norm() < 1e-14 && (s - t).norm() == 0 ? 0 : 1;
}
"""


@SLOW
def test_cpp_header_sits_beside_the_c_header_and_restores_the_including_programs_macros(tmp_path):
    cxx, eigen = _toolchain()
    _, h, _ = generated("planar_2r")
    src = HYGIENE.replace('"H"', f'"{h}"').replace('"HPP"', f'"{header("planar_2r")}"')
    (tmp_path / "h.cpp").write_text(src)
    cmd = [cxx, *CHK.CXX_FLAGS, "-isystem", str(eigen), str(tmp_path / "h.cpp"), "-o", str(tmp_path / "h")]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert subprocess.run([str(tmp_path / "h")]).returncode == 0


def test_names_the_cpp_header_takes_are_refused_with_one_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "symdyn: 1\nname: bad\nconvention: modified_dh\nparameters:\n  Scalar: {value: 2.0, runtime: true}\n"
        "links:\n  - {joint: revolute, mass: Scalar, com: [0.5, 0, 0], inertia: {ixx: 0.1, iyy: 0.1, izz: 0.1}}\n"
    )
    r = symdyn.load_robot(bad)
    from symdyn.codegen.emit import build

    assert "bad_dynamics.h" in build(symdyn.derive(r), targets=("c",)).texts  # C has no such name
    with pytest.raises(symdyn.SymdynError, match=r"parameters\.Scalar: the name is taken by the C\+\+ header"):
        build(symdyn.derive(r), targets=("cpp",))
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "derive",
            str(bad),
            "-o",
            str(tmp_path / "out"),
            "--targets",
            "c,cpp",
            "--quiet",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert proc.stderr.strip().count("\n") == 0 and "parameters.Scalar" in proc.stderr, proc.stderr
    assert not (tmp_path / "out" / "bad").exists()  # nothing half-written
