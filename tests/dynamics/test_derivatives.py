"""Derivatives of the dynamics (symdyn.dynamics.derivatives and the emitted
inverse_dynamics_derivatives / forward_dynamics_derivatives / linearize).

- symbolically: ∂τ/∂Θ and ∂τ/∂Θ̇ equal sympy's derivatives of the expanded τ, and ∂τ/∂Θ̇ = 2 C_m + diag(v);
- against Pinocchio's computeRNEADerivatives / computeABADerivatives on random chains (revolute and
  prismatic, all three conventions, friction added to the reference), C and numpy, ≤ 1e-10
  (the shipped robots: tests/integration/test_pinocchio.py);
- against the complex step of the generated C inverse_dynamics and forward_dynamics (compiled in C++
  with a complex scalar type), which differentiates the emitted code exactly;
- linearize against finite differences of a simulation step; status and NaN outputs.
"""

from __future__ import annotations

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from support.chains import spatial_chain
from support.shared import c_library, dynamics, generated, numpy_module, robot

import symdyn
from symdyn.codegen.backends.c import render_c
from symdyn.codegen.backends.numpy import render_python
from symdyn.codegen.modules import load_module
from symdyn.codegen.spec import function_specs
from symdyn.verify import check as CHK

FUNCTIONS = ["inverse_dynamics", "forward_dynamics", "inverse_dynamics_derivatives", "forward_dynamics_derivatives"]


# -- symbolic ---------------------------------------------------------------------------------------


def _sign_free(e):
    """d/dx of sgn is 0 away from 0: sympy writes 2 DiracDelta(x)."""
    return e.replace(sp.DiracDelta, lambda *args: sp.S.Zero)


@pytest.mark.parametrize("name", ["planar_2r", "rp_arm", "one_link", "planar_3r"])
def test_symbolic_derivatives_are_the_derivatives_of_tau(name):
    d = dynamics(name)
    n = d.dof
    tau = d.tau
    for k in range(n):
        for j in range(n):
            assert sp.simplify(d.dtau_dq[k, j] - sp.diff(tau[k], d.q[j])) == 0, (k, j)
            assert sp.simplify(d.dtau_dqd[k, j] - _sign_free(sp.diff(tau[k], d.qd[j]))) == 0, (k, j)


def _with_friction(joints: str) -> dict:
    """A planar arm (R and P joints as given) with viscous and (asymmetric) Coulomb friction."""
    links = []
    for i, kind in enumerate(joints):
        link = {
            "joint": "revolute" if kind == "R" else "prismatic",
            "mass": f"m{i + 1}",
            "com": [0.2, 0.01 * (i + 1), 0],
            "inertia": {"ixx": 0.01, "iyy": 0.04, "izz": 0.05},
            "friction": {"viscous": f"v{i + 1}", "coulomb": 0.1 * (i + 1)},
        }
        if i:
            link["a"] = "l1"
        if kind == "P":
            link["alpha"] = "-pi/2"
        links.append(link)
    parameters = {
        "l1": 0.5,
        "m1": 2.0,
        "m2": 1.5,
        "v1": {"value": 0.3, "runtime": True},
        "v2": {"value": 0.2, "runtime": True},
    }
    return {"symdyn": 1, "name": f"friction_{joints.lower()}", "parameters": parameters, "links": links}


@pytest.mark.parametrize("joints", ["RR", "RP"])
def test_rate_derivative_is_twice_the_christoffel_matrix_plus_viscous(joints):
    """V = C_m Θ̇ with C_m linear in Θ̇ and Christoffel-symmetric: ∂V/∂Θ̇ = 2 C_m; F adds diag(v)."""
    d = symdyn.derive(symdyn.load_robot(_with_friction(joints)), cartesian=False)
    n = d.dof
    viscous = sp.diag(*[_sign_free(sp.diff(d.F[k], d.qd[k])) for k in range(n)])
    assert sp.Matrix(viscous) == sp.diag(*sp.symbols("v1:3", real=True)) or all(
        v != 0 for v in sp.Matrix(viscous).diagonal()
    )
    diff = sp.Matrix(d.dtau_dqd) - 2 * sp.Matrix(d.coriolis_matrix) - viscous
    assert all(sp.simplify(e) == 0 for e in diff)


def test_derivative_temporaries_extend_the_recursion_and_are_deterministic():
    r = robot("puma560")
    a = symdyn.derive(r, cartesian=False).derivatives
    b = symdyn.derive(r, cartesian=False).derivatives
    assert a.temporaries == b.temporaries and a.dtau_dq == b.dtau_dq and a.dtau_dqd == b.dtau_dqd
    d = dynamics("puma560")
    assert a.temporaries[: len(d.temporaries)] == d.temporaries  # the recursion's own program first, untouched
    assert all(str(s).startswith("_d") for s, _ in a.temporaries[len(d.temporaries) :])


# -- random chains against Pinocchio ------------------------------------------------------------------


def _urdf_chain(n: int, seed: int, prismatic: tuple[int, ...]) -> dict:
    """A random URDF-style chain: origins with offsets and rotations, tilted unit axes, dense centres
    of mass, full inertia tensors, friction, gravity tilted off the base's Z."""
    rng = np.random.default_rng(seed)
    base = spatial_chain(n, seed, prismatic=prismatic)
    links = []
    for i, lk in enumerate(base["links"]):
        axis = rng.normal(size=3) if i % 2 else np.eye(3)[int(rng.integers(0, 3))]
        axis = axis / np.linalg.norm(axis)
        links.append(
            {
                "name": lk["name"],
                "joint": lk["joint"],
                "mass": lk["mass"],
                "com": lk["com"],
                "inertia": lk["inertia"],
                "friction": lk["friction"],
                "axis": [float(round(x, 6)) for x in axis],
                "origin": {
                    "xyz": [float(round(x, 3)) for x in rng.uniform(-0.3, 0.3, 3)],
                    "rpy": [float(round(x, 3)) for x in rng.uniform(-math.pi, math.pi, 3)],
                },
            }
        )
    return {"symdyn": 1, "name": f"urdf_{n}", "convention": "urdf", "gravity": [1.2, -0.7, -9.7], "links": links}


CHAINS = [
    ("modified_dh", 6, 11, ()),
    ("modified_dh", 4, 12, (1,)),
    ("standard_dh", 5, 13, (2,)),
    ("standard_dh", 3, 14, (0, 2)),
    pytest.param("urdf", 3, 15, (1,), marks=pytest.mark.slow),  # URDF chains: the slow profile (and the fuzzer)
    pytest.param("urdf", 5, 16, (3,), marks=pytest.mark.slow),
]


def _build(description: dict, tmp: Path):
    r = symdyn.load_robot(description)
    dyn = symdyn.derive(r, cartesian=False)
    specs = function_specs(dyn, FUNCTIONS)
    (tmp / f"{r.name}_dynamics.py").write_text(render_python(dyn, specs))
    module = load_module(tmp / f"{r.name}_dynamics.py")
    lib = None
    if CHK.find_compiler() is not None:
        (tmp / f"{r.name}_dynamics.h").write_text(render_c(dyn, specs))
        lib = CHK.compile_library(tmp / f"{r.name}_dynamics.h", specs, r, tmp)
    return r, dyn, specs, module, lib


@pytest.mark.parametrize(
    "convention,n,seed,prismatic",
    CHAINS,
    ids=[f"{c[0]}-{c[1]}dof-{c[2]}" for c in (getattr(p, "values", p) for p in CHAINS)],
)
@pytest.mark.compiler
def test_random_chains_match_pinocchio_derivatives(convention, n, seed, prismatic, tmp_path):
    PT = pytest.importorskip("symdyn.verify.pinocchio_twin")
    pytest.importorskip("pinocchio")
    description = (
        _urdf_chain(n, seed, prismatic)
        if convention == "urdf"
        else spatial_chain(n, seed, convention=convention, prismatic=prismatic)
    )
    r, dyn, specs, module, lib = _build(description, tmp_path)
    values = CHK.check_values(r)
    x = CHK.random_inputs(n, 12, seed)
    t = PT.twin(r, values)
    for name in ("inverse_dynamics_derivatives", "forward_dynamics_derivatives"):
        ref = PT.reference(r, values, name, x, twin_=t)
        spec = next(s for s in specs if s.name == name)
        got = getattr(module, name)(*[x[a.name] for a in spec.inputs])
        if spec.status:
            *got, status = got
            assert np.all(status == 0)
        assert CHK.relative_error(CHK.joined(list(got)).reshape(ref.shape), ref) <= 1e-10, (name, "numpy")
        if lib is not None:
            outs, status = lib.call(name, x)
            assert np.all(status == 0)
            assert CHK.relative_error(CHK.joined(outs).reshape(ref.shape), ref) <= 1e-10, (name, "c")
    # the friction is in: the rate derivative is Pinocchio's rigid-body one plus the viscous diagonal
    import pinocchio as pin

    _, dqd = module.inverse_dynamics_derivatives(x["q"][0], x["qd"][0], x["qdd"][0])
    rigid = np.array(pin.computeRNEADerivatives(t.model, t.data, x["q"][0], x["qd"][0], x["qdd"][0])[1])
    assert np.any(t.viscous > 0) and np.abs(dqd - rigid - np.diag(t.viscous)).max() <= 1e-10 * max(
        1.0, np.abs(rigid).max()
    )


# -- complex step of the generated inverse and forward dynamics ----------------------------------------

COMPLEX_STEP = r"""
#include <cmath>
#include <complex>
#include <cstdio>

namespace cs {
/* a complex-step scalar: f(x + i h) = f(x) + i h f'(x) + O(h^2), exact to rounding for h = 1e-30 */
struct Real {
    std::complex<double> v;
    Real(double x = 0) : v(x, 0) {}
    Real(std::complex<double> x) : v(x) {}
};
inline Real operator+(Real a, Real b) { return a.v + b.v; }
inline Real operator-(Real a, Real b) { return a.v - b.v; }
inline Real operator*(Real a, Real b) { return a.v * b.v; }
inline Real operator/(Real a, Real b) { return a.v / b.v; }
inline Real operator-(Real a) { return -a.v; }
inline Real &operator+=(Real &a, Real b) { return a = a + b; }
inline Real &operator-=(Real &a, Real b) { return a = a - b; }
inline Real &operator*=(Real &a, Real b) { return a = a * b; }
inline bool operator<(Real a, Real b) { return a.v.real() < b.v.real(); }
inline bool operator>(Real a, Real b) { return a.v.real() > b.v.real(); }
inline bool operator<=(Real a, Real b) { return a.v.real() <= b.v.real(); }
inline bool operator>=(Real a, Real b) { return a.v.real() >= b.v.real(); }
inline bool operator==(Real a, Real b) { return a.v == b.v; }
inline bool operator!=(Real a, Real b) { return a.v != b.v; }
inline Real sin(Real a) { return std::sin(a.v); }
inline Real cos(Real a) { return std::cos(a.v); }
inline Real tan(Real a) { return std::tan(a.v); }
inline Real sqrt(Real a) { return std::sqrt(a.v); }
inline Real fabs(Real a) { return a.v.real() < 0 ? Real(-a.v) : a; }
inline Real pow(Real a, Real b) { return std::pow(a.v, b.v); }
inline Real sign(Real a) { return double((a.v.real() > 0) - (a.v.real() < 0)); }  /* constant: derivative 0 */
inline bool isfinite(Real a) { return std::isfinite(a.v.real()) && std::isfinite(a.v.imag()); }
}  // namespace cs
"""


def _complex_step_program(name: str, n: int, has_params: bool, states: dict) -> str:
    rows = lambda key, k: ", ".join(repr(float(v)) for v in states[key][k])  # noqa: E731
    count = len(states["q"])
    p = f"{name}_params p = {name}_params_default();" if has_params else ""
    pa = "&p, " if has_params else ""
    lines = [
        f"#define {name.upper()}_REAL cs::Real",
        COMPLEX_STEP,
        f'#include "{name}_dynamics.h"',
        "int main(void)",
        "{",
        f"    {p}",
    ]
    lines.append(f"    const double Q[{count}][{n}] = {{{', '.join('{' + rows('q', k) + '}' for k in range(count))}}};")
    lines.append(
        f"    const double QD[{count}][{n}] = {{{', '.join('{' + rows('qd', k) + '}' for k in range(count))}}};"
    )
    lines.append(
        f"    const double QDD[{count}][{n}] = {{{', '.join('{' + rows('qdd', k) + '}' for k in range(count))}}};"
    )
    lines.append(
        f"    const double TAU[{count}][{n}] = {{{', '.join('{' + rows('tau', k) + '}' for k in range(count))}}};"
    )
    # a backslash ending a line joins it to the next (no newline in the text)
    lines.append(f"""    const double h = 1e-30;
    double worst = 0, scale = 1;
    for (int s = 0; s < {count}; ++s) {{
        cs::Real q[{n}], qd[{n}], qdd[{n}], tau[{n}], out[{n}];
        cs::Real dq[{n * n}], dqd[{n * n}], fq[{n * n}], fqd[{n * n}], minv[{n * n}];
        for (int i = 0; i < {n}; ++i) {{ q[i] = Q[s][i]; qd[i] = QD[s][i]; qdd[i] = QDD[s][i]; tau[i] = TAU[s][i]; }}
        {name}_inverse_dynamics_derivatives(q, qd, qdd, {pa}dq, dqd);
        if ({name}_forward_dynamics_derivatives(q, qd, tau, {pa}fq, fqd, minv)) return 3;
        for (int k = 0; k < {n * n}; ++k) {{
            scale = std::fmax(scale, std::fabs(dq[k].v.real()));
            scale = std::fmax(scale, std::fabs(dqd[k].v.real()));
            scale = std::fmax(scale, std::fabs(fq[k].v.real()));
            scale = std::fmax(scale, std::fabs(fqd[k].v.real()));
        }}
        for (int j = 0; j < {n}; ++j) {{
            for (int which = 0; which < 4; ++which) {{  /* d tau/d q_j, d tau/d qd_j, d qdd/d q_j, d qdd/d qd_j */
                cs::Real a[{n}], b[{n}];
                for (int i = 0; i < {n}; ++i) {{ a[i] = Q[s][i]; b[i] = QD[s][i]; }}
                if (which % 2 == 0) a[j] = std::complex<double>(Q[s][j], h); \
else b[j] = std::complex<double>(QD[s][j], h);
                const cs::Real *want;
                if (which < 2) {{ {name}_inverse_dynamics(a, b, qdd, {pa}out); want = which == 0 ? dq : dqd; }}
                else {{ if ({name}_forward_dynamics(a, b, tau, {pa}out)) return 4; want = which == 2 ? fq : fqd; }}
                for (int i = 0; i < {n}; ++i)
                    worst = std::fmax(worst, std::fabs(out[i].v.imag() / h - want[i * {n} + j].v.real()));
            }}
        }}
    }}
    std::printf("%.17g %.17g\\n", worst, scale);
    return 0;
}}""")
    return "\n".join(lines)


@pytest.mark.compiler
@pytest.mark.parametrize(
    "name", ["planar_2r", "stanford_arm", "puma560", pytest.param("panda", marks=pytest.mark.slow)]
)
def test_derivatives_equal_the_complex_step_of_the_generated_code(name, tmp_path):
    cxx = CHK.find_compiler(cxx=True)
    if cxx is None:
        pytest.skip("no C++ compiler")
    from symdyn.codegen.emit import build

    r = robot(name)
    gen = build(dynamics(name), functions=FUNCTIONS, targets=("c",))  # the four functions only: a quick C++ build
    header = tmp_path / f"{name}_dynamics.h"
    header.write_text(gen.texts[header.name])
    x = CHK.random_inputs(r.dof, 4, seed=5)
    x["qd"] = np.where(np.abs(x["qd"]) < 0.05, 0.5, x["qd"])  # away from the Coulomb kink
    has_params = any(p.kind != "constant" for p in r.parameters)
    src = tmp_path / "complex_step.cpp"
    src.write_text(_complex_step_program(name, r.dof, has_params, x))
    exe = tmp_path / "complex_step"
    build = subprocess.run(
        [cxx, *CHK.CXX_FLAGS, "-O0", "-I", str(tmp_path), str(src), "-o", str(exe)], capture_output=True, text=True
    )
    assert build.returncode == 0, build.stderr[-3000:]
    run = subprocess.run([str(exe)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    worst, scale = map(float, run.stdout.split())
    assert worst <= 1e-11 * scale, (worst, scale)


# -- linearize, status, shapes ------------------------------------------------------------------------


def test_linearize_matches_finite_differences_of_a_simulation_step():
    from symdyn.simulation.integrators import rk4_step

    mod = numpy_module("puma560")
    n = 6
    rng = np.random.default_rng(3)
    q, qd, tau = rng.uniform(-1, 1, n), rng.uniform(0.2, 1.0, n), rng.uniform(-5, 5, n)
    A, B = mod.linearize(q, qd, tau)
    assert A.shape == (2 * n, 2 * n) and B.shape == (2 * n, n)
    dt, eps = 1e-5, 1e-6

    def step(x, u):
        accel = lambda t, a, b: mod.forward_dynamics(a, b, u)[0]  # noqa: E731
        qn, qdn = rk4_step(accel, 0.0, x[:n], x[n:], dt)
        return np.concatenate([qn, qdn])

    x0 = np.concatenate([q, qd])
    Phi = np.column_stack([(step(x0 + eps * e, tau) - step(x0 - eps * e, tau)) / (2 * eps) for e in np.eye(2 * n)])
    Gam = np.column_stack([(step(x0, tau + eps * e) - step(x0, tau - eps * e)) / (2 * eps) for e in np.eye(n)])
    # one step: Phi = I + dt A + O(dt^2), Gamma = dt B + O(dt^2)
    assert np.abs((Phi - np.eye(2 * n)) / dt - A).max() <= 1e-3 * max(1.0, np.abs(A).max())
    assert np.abs(Gam / dt - B).max() <= 1e-3 * max(1.0, np.abs(B).max())
    # batched: the same per state
    Ab, Bb = mod.linearize(np.stack([q, q]), np.stack([qd, qd]), np.stack([tau, tau]))
    assert Ab.shape == (2, 2 * n, 2 * n) and np.array_equal(Ab[1], A) and np.array_equal(Bb[0], B)


@pytest.mark.compiler
def test_forward_derivatives_status_and_nan():
    mod = numpy_module("planar_2r")
    lib = c_library("planar_2r")
    r = robot("planar_2r")
    values = CHK.check_values(r)
    q, qd, tau = np.array([0.3, 0.5]), np.array([0.1, -0.2]), np.array([1.0, 0.5])
    dq, dqd, Minv, status = mod.forward_dynamics_derivatives(q, qd, tau)
    assert status == 0 and isinstance(status, int)
    M = mod.mass_matrix(q)
    assert np.allclose(Minv @ M, np.eye(2), atol=1e-12)
    # a state that is not finite: status 2, every output NaN
    dq, dqd, Minv, status = mod.forward_dynamics_derivatives(np.array([np.nan, 0.5]), qd, tau)
    assert status == 2 and np.all(np.isnan(dq)) and np.all(np.isnan(dqd)) and np.all(np.isnan(Minv))
    A, B = mod.linearize(np.array([np.nan, 0.5]), qd, tau)
    assert np.all(np.isnan(A)) and np.all(np.isnan(B))
    # M not positive definite (massless links): status 1 and NaN, in numpy and in C
    massless = {"m1": 0.0, "m2": 0.0}
    *outs, status = mod.forward_dynamics_derivatives(q, qd, tau, params=massless)
    assert status == 1 and all(np.all(np.isnan(o)) for o in outs)
    p = lib.params(r, {**values, **{s.symbol: 0.0 for s in r.parameters if s.name in massless}})
    outs, status = lib.call("forward_dynamics_derivatives", {"q": q[None], "qd": qd[None], "tau": tau[None]}, p)
    assert list(status) == [1] and all(np.all(np.isnan(o)) for o in outs)
    outs, status = lib.call(
        "forward_dynamics_derivatives",
        {"q": np.array([[np.inf, 0.0]]), "qd": qd[None], "tau": tau[None]},
        lib.params(r, values),
    )
    assert list(status) == [2] and all(np.all(np.isnan(o)) for o in outs)


def test_derivative_functions_are_counted_with_what_they_call():
    gen, _, _ = generated("puma560")
    specs = {s.name: s for s in gen.specs}
    fdd, idd, fd = (
        specs["forward_dynamics_derivatives"],
        specs["inverse_dynamics_derivatives"],
        specs["forward_dynamics"],
    )
    total = fdd.ops()
    assert total.mul >= idd.ops().mul + fd.ops().mul + 2 * 6**3  # M^-1 products and the call included
    import json

    report = json.loads(gen.texts["report.json"])
    entry = (
        next(f for f in report["functions"] if f["name"] == "forward_dynamics_derivatives")
        if isinstance(report["functions"], list)
        else report["functions"]["forward_dynamics_derivatives"]
    )
    assert entry["mul"] == total.mul
    assert f"{total.mul} mul" in gen.texts["puma560_dynamics.h"]


@pytest.mark.compiler
def test_the_forward_derivatives_alone_are_self_contained(tmp_path):
    """forward_dynamics_derivatives computes d tau/d x in its own second program (no call of
    inverse_dynamics_derivatives, whose trigonometry it would repeat): emitted alone, it compiles
    and is right."""
    r = robot("planar_2r")
    from symdyn.codegen.emit import build

    gen = build(symdyn.derive(r), functions=["forward_dynamics_derivatives"], targets=("c", "python"))
    assert [s.name for s in gen.specs] == ["forward_dynamics_derivatives"]
    assert "planar_2r_inverse_dynamics_derivatives" not in gen.texts["planar_2r_dynamics.h"]
    header = tmp_path / "planar_2r_dynamics.h"
    header.write_text(gen.texts[header.name])
    lib = CHK.compile_library(header, gen.specs, r, tmp_path) if CHK.find_compiler() else None
    if lib is not None:
        x = CHK.random_inputs(2, 3, 1)
        outs, status = lib.call("forward_dynamics_derivatives", x, lib.params(r, CHK.check_values(r)))
        assert np.all(status == 0)
        ref = CHK.reference(r, CHK.check_values(r), "forward_dynamics_derivatives", x)
        assert CHK.relative_error(CHK.joined(outs).reshape(ref.shape), ref) < 1e-10
