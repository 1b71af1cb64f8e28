"""Bundles (``symdyn derive --bundle NAME=fn1,fn2,...``): several functions at one state, one
program. Each bundle is checked in every target against its members' own references, its program
against its members' programs, and its refusals are one-line usage errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn import symbols as S
from symdyn.codegen.bundle import Bundle, bundle_problem, bundle_spec, output_names, parse_bundle
from symdyn.codegen.spec import function_names, function_specs
from symdyn.optimize import Program, merge_programs

ROOT = Path(__file__).resolve().parents[2]
BIPED = ROOT / "tests" / "robots" / "floating" / "floating_biped.yaml"


def _evaluate(program: Program, values: dict) -> dict[str, np.ndarray]:
    """A program run in floats, assignment by assignment (an independent reading of its meaning)."""
    env = {k: sp.Float(v, 30) for k, v in values.items()}
    for sym, e in program.assignments:
        env[sym] = sp.N(e.xreplace(env), 30)
    return {
        name: np.array([float(sp.N(sp.sympify(e).xreplace(env), 30)) for e in entries])
        for name, entries in program.outputs
    }


def test_merge_computes_a_shared_assignment_once_and_renames_a_clash():
    x, y = sp.symbols("x y", real=True)
    t0, t1 = S.local("t0"), S.local("t1")
    a = Program(assignments=((t0, sp.sin(x) * y), (t1, t0 + x)), outputs=(("u", (t1 * 2,)),))
    b = Program(assignments=((t0, sp.sin(x) * y), (t1, t0 * y)), outputs=(("u", (t1 + 1, t0)),))  # t1: another value
    merged = merge_programs([(a, {"u": "u_a"}), (b, {"u": "u_b"})])
    assert [s.name for s, _ in merged.assignments] == ["t0", "t1", "t1_1"]
    assert merged.ops().mul == a.ops().mul + b.ops().mul - 1  # sin(x)*y once
    got = _evaluate(merged, {x: 0.7, y: -1.3})
    want_a, want_b = _evaluate(a, {x: 0.7, y: -1.3})["u"], _evaluate(b, {x: 0.7, y: -1.3})["u"]
    assert np.array_equal(got["u_a"], want_a) and np.array_equal(got["u_b"], want_b)


def test_a_bundle_evaluates_to_its_members_and_costs_less():
    """The four feet Jacobians of the biped's two feet and its imu, M, h and G: the bundle's program
    gives the members' outputs to rounding, with the base rotation and the joint sines once."""
    robot = symdyn.load_robot(BIPED)
    dyn = symdyn.derive(robot)
    frames = [n for n in function_names(dyn) if n.startswith("frame_jacobian_")]
    members = ("dynamics_terms", "gravity_terms", *frames)
    specs = function_specs(dyn, members)
    spec = bundle_spec(Bundle("control", members), specs)
    assert [a.name for a in spec.inputs] == ["q", "qd"]
    assert [a.name for a in spec.outputs] == ["M", "h", "G", *(f"J_{f[len('frame_jacobian_') :]}" for f in frames)]
    assert spec.symmetric == ("M",)
    assert spec.ops().mul < sum(s.ops().mul for s in specs) and spec.ops().add < sum(s.ops().add for s in specs)
    rng = np.random.default_rng(4)
    quat = rng.normal(size=4)
    values = {
        s: float(v)
        for s, v in zip(dyn.q, [*rng.normal(size=3), *(quat / np.linalg.norm(quat)), *rng.normal(size=robot.dof)])
    }
    values.update({s: float(v) for s, v in zip(dyn.qd, rng.normal(size=len(dyn.qd)))})
    got = _evaluate(spec.program, values)
    for s in specs:
        want = _evaluate(s.program, values)
        for (name, _), new in zip(s.program.outputs, dict(spec.bundle)[s.name]):
            np.testing.assert_allclose(got[new], want[name], rtol=1e-12, atol=1e-12)


@pytest.mark.compiler
def test_bundles_in_every_target_match_the_references():
    """symdyn check with bundles on a floating base and on a fixed-base arm: C, C++, numpy, CasADi and
    MATLAB/Octave, each member's outputs against the member's own numeric reference."""
    from symdyn.verify.check import check_robot

    targets = ("c", "python", "cpp", "casadi", "matlab")
    robot = symdyn.load_robot(BIPED)
    frames = [
        n for n in symdyn.codegen.functions.emitted_names(robot) if n.startswith(("frame_jacobian_", "frame_drift_"))
    ]
    feet = Bundle("feet", tuple(frames))
    terms = Bundle(
        "terms", ("mass_matrix", "dynamics_terms", "center_of_mass", "centroidal_momentum_matrix", "integrate")
    )
    result = check_robot(robot, states=3, seed=5, targets=targets, bundles=(feet, terms))
    assert result.ok, {k: v for k, v in result.errors.items() if k in ("feet", "terms")}
    for name in ("feet", "terms"):
        row = result.errors[name]
        assert row["c"] is not None and row["python"] is not None
        assert all(v is None or v < 1e-9 for v in row.values()), row
    arm = symdyn.load_robot(ROOT / "robots" / "planar_3r.yaml")
    all4 = Bundle("all4", ("inverse_dynamics", "mass_matrix", "gravity_terms", "forward_kinematics", "kinetic_energy"))
    result = check_robot(arm, states=3, seed=6, targets=targets, bundles=(all4,))
    assert result.ok and all(v is None or v < 1e-9 for v in result.errors["all4"].values()), result.errors["all4"]


def test_output_names_follow_the_rule():
    assert output_names([("mass_matrix", ["M"]), ("dynamics_terms", ["M", "h"]), ("gravity_terms", ["G"])]) == [
        ["M_mass_matrix"],
        ["M_dynamics_terms", "h"],
        ["G"],
    ]
    assert output_names([("frame_jacobian_tool", ["J"])]) == [["J_tool"]]


@pytest.mark.parametrize(
    "text, known, problem",
    [
        ("Feet=inverse_dynamics", ["inverse_dynamics"], "lower-case identifier"),
        ("mass_matrix=inverse_dynamics", ["inverse_dynamics", "mass_matrix"], "already a function's name"),
        ("b=inverse_dynamics,inverse_dynamics", ["inverse_dynamics"], "listed twice"),
        ("b=inverse_dynamic", ["inverse_dynamics"], "no function 'inverse_dynamic'"),
        ("b=forward_dynamics", ["forward_dynamics"], "returns a status"),
        ("b=forward_dynamics_derivatives", ["forward_dynamics_derivatives"], "returns a status"),
        ("lambda=mass_matrix", ["mass_matrix"], "Python keyword"),
        ("new=mass_matrix", ["mass_matrix"], "C/C++ keyword"),
        ("linearize=mass_matrix", ["mass_matrix"], "the generated modules define"),
        ("a__b=mass_matrix", ["mass_matrix"], "double underscore"),
    ],
)
def test_refusals(text, known, problem):
    assert problem in bundle_problem(parse_bundle(text), known)


def test_parse_refuses_malformed_values():
    for text in ("feet", "feet=", "feet=a,,b", "feet=a,"):
        with pytest.raises(ValueError):
            parse_bundle(text)
    assert "lower-case identifier" in bundle_problem(parse_bundle("=a"), ["a"])


def test_cli_emits_a_bundle_and_refuses_a_bad_one(tmp_path):
    run = lambda *a: subprocess.run([sys.executable, "-m", "symdyn", *a], capture_output=True, text=True)  # noqa: E731
    out = run(
        "derive",
        str(ROOT / "robots" / "planar_2r.yaml"),
        "-o",
        str(tmp_path),
        "--quiet",
        "--functions",
        "mass_matrix",
        "--bundle",
        "ctl=mass_matrix,gravity_terms",
    )
    assert out.returncode == 0, out.stderr
    header = (tmp_path / "planar_2r" / "planar_2r_dynamics.h").read_text()
    assert (
        "planar_2r_ctl(const planar_2r_real q[2], const planar_2r_params *p, planar_2r_real M[4], planar_2r_real G[2])"
        in header
    )
    assert "planar_2r_gravity_terms(" not in header  # a member no one asked for is built, not emitted
    assert "  planar_2r_ctl: " in out.stdout
    bad = run(
        "derive",
        str(ROOT / "robots" / "planar_2r.yaml"),
        "-o",
        str(tmp_path / "x"),
        "--quiet",
        "--bundle",
        "ctl=forward_dynamics",
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert "planar_2r: bundle ctl: forward_dynamics returns a status" in bad.stderr
    assert not (tmp_path / "x").exists()


def test_all_terms_is_the_default_bundle():
    """Every build emits all_terms (M, h, G, every frame's Jacobian and drift) unless --functions
    leaves it out; naming it keeps it alone; a bundle of that name replaces it."""
    from symdyn.codegen.bundle import default_bundle
    from symdyn.codegen.emit import build

    robot = symdyn.load_robot(BIPED)
    dyn = symdyn.derive(robot)
    known = function_names(dyn)
    frames = [n for n in known if n.startswith(("frame_jacobian_", "frame_drift_"))]
    assert frames and default_bundle(known) == Bundle("all_terms", ("dynamics_terms", "gravity_terms", *frames))
    gen = build(dyn, targets=("c",), functions=("all_terms",))
    assert [s.name for s in gen.specs] == ["all_terms"]
    spec = gen.specs[0]
    idents = [f.split("_", 2)[2] for f in frames]
    assert [a.name for a in spec.outputs] == [
        "M",
        "h",
        "G",
        *(("J_" if f.startswith("frame_jacobian") else "a_") + i for f, i in zip(frames, idents)),
    ]
    assert (
        "static inline void floating_biped_all_terms(const floating_biped_real q["
        in gen.texts["floating_biped_dynamics.h"]
    )
    assert [s.name for s in build(dyn, targets=("c",), functions=("mass_matrix",)).specs] == ["mass_matrix"]
    mine = build(dyn, targets=("c",), functions=("mass_matrix",), bundles=("all_terms=gravity_terms",))
    assert [s.name for s in mine.specs] == ["mass_matrix", "all_terms"] and [a.name for a in mine.specs[1].outputs] == [
        "G"
    ]
    assert default_bundle(["mass_matrix"]) is None


def test_cli_functions_may_name_all_terms(tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "derive",
            str(ROOT / "robots" / "planar_2r.yaml"),
            "-o",
            str(tmp_path),
            "--quiet",
            "--functions",
            "mass_matrix,all_terms",
        ],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    assert [line.split(":")[0].strip() for line in out.stdout.splitlines() if line.startswith("  ")] == [
        "planar_2r_mass_matrix",
        "planar_2r_all_terms",
    ]
    header = (tmp_path / "planar_2r" / "planar_2r_dynamics.h").read_text()
    assert (
        "planar_2r_all_terms(const planar_2r_real q[2], const planar_2r_real qd[2], const planar_2r_params *p, "
        "planar_2r_real M[4], planar_2r_real h[2], planar_2r_real G[2], planar_2r_real J_tool[12], "
        "planar_2r_real a_tool[6])"
    ) in header
