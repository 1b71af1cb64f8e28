"""`symdyn check` never fails on correct code: numeric identities (a generic constant angle),
a symbolic proof past its time budget, a singular mass matrix and very heavy links; and bad
options are usage errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

import symdyn
from symdyn.verify.check import TOLERANCE, check_robot

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.compiler  # check compiles the C header


def _two_links(**second) -> dict:
    link2 = {
        "name": "link2",
        "joint": "revolute",
        "a": 0.3,
        "mass": 0.5,
        "com": [0.35, 0, 0],
        "inertia": "point",
        **second,
    }
    return {
        "symdyn": 1,
        "name": "two",
        "gravity": [0, 0, -9.81],
        "links": [{"name": "link1", "joint": "revolute", "mass": 1.0, "com": [0.3, 0, 0], "inertia": "point"}, link2],
    }


def _check(doc, **kw):
    said: list[str] = []
    result = check_robot(symdyn.load_robot(doc), states=kw.pop("states", 4), echo=said.append, **kw)
    return result, said


def _worst(result) -> float:
    return max(v for row in result.errors.values() for v in row.values() if v is not None)


@pytest.mark.parametrize(
    "alpha", [0.3, pytest.param(1, marks=pytest.mark.slow), pytest.param(7, marks=pytest.mark.slow)]
)
def test_a_generic_constant_angle_is_proved_at_rounding_level(alpha):
    """alpha 0.3 (also 1, 7): Newton-Euler writes cos(0.3) products as 30-digit constants, Lagrange
    keeps cos(3/5): they differ by 1e-32, which the exact test cannot prove (it used to be an
    internal error)."""
    result, said = _check(_two_links(alpha=alpha))
    assert result.ok and _worst(result) < 1e-10
    assert "symbolically" in result.equal_methods and "rounding level" in result.equal_methods, result.equal_methods


@pytest.mark.slow
def test_the_symbolic_proof_gives_way_to_the_numeric_one_past_its_budget(tmp_path):
    """The suite's GRIPPER URDF fixture (base chest, tip sensor, rpy 1.2 and 0.3): its Lagrange terms
    take more than a minute; past the budget check compares the two numerically and goes on."""
    sys.path.insert(0, str(ROOT / "tests" / "description"))
    from test_urdf_import import GRIPPER, urdf  # the fixture itself

    from symdyn.importers.urdf import read_urdf

    text = read_urdf(urdf(tmp_path, GRIPPER, "body"), base="chest", tip="sensor").text
    result, said = _check(text, states=3, budget=1.0)
    assert result.ok
    assert any("ran past its budget of 1 s (--budget)" in s for s in said), said
    assert result.equal_methods.startswith("numerically at 3 states"), result.equal_methods


def test_a_massless_tip_link_skips_forward_dynamics_and_checks_the_rest():
    """validate accepts it with a warning; check must not invert M: the two forward-dynamics
    functions are 'skipped: singular M', every other one is compared."""
    doc = _two_links(mass=0, com=[0, 0, 0])
    result, said = _check(doc)
    assert result.ok and set(result.skipped) == {"forward_dynamics", "forward_dynamics_derivatives"}
    assert all(v is not None for name, row in result.errors.items() if name not in result.skipped for v in row.values())
    assert any("skipped: singular M at every state" in s for s in said), said


def test_a_massless_tip_link_in_the_cli_table(tmp_path):
    path = tmp_path / "massless.yaml"
    path.write_text(
        "symdyn: 1\nname: massless\ngravity: [0, -9.81, 0]\nlinks:\n"
        "  - {joint: revolute, mass: 1.0, com: [0.3, 0, 0]}\n  - {joint: revolute, a: 0.3, mass: 0}\n"
    )
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "check", str(path), "--states", "3", "--quiet"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr
    rows = {line.split()[0]: line for line in done.stdout.splitlines() if line.strip()}
    assert rows["forward_dynamics"].split(None, 1)[1] == "skipped: singular M"
    assert "massless: ok" in done.stdout and "internal error" not in done.stderr


@pytest.mark.parametrize(
    "doc",
    [
        pytest.param(
            {
                **_two_links(mass=1e9),
                "links": [
                    {"joint": "revolute", "mass": 2e9, "com": [0.3, 0, 0]},
                    {"joint": "revolute", "a": 0.3, "mass": 1e9, "com": [0.35, 0, 0]},
                ],
            },
            id="1e9 kg planar",
        ),
        pytest.param(
            {
                **_two_links(),
                "links": [
                    {"joint": "revolute", "mass": 1e9, "com": [0.3, 0, 0]},
                    {"joint": "revolute", "a": 0.3, "alpha": "pi", "mass": 1e9, "com": [0.35, 0.1, 0]},
                ],
            },
            id="1e9 kg about vertical axes",
        ),
    ],
)
def test_heavy_links_pass(doc):
    """1e9 kg links: G and u of joints about vertical axes are exactly 0 in the generated code and
    cos(pi) rounding times 1e9 kg in the reference; the regressor must not lose digits to the
    parameters' size. Judged against the size of their terms, both are right."""
    result, _ = _check(doc)
    assert result.ok and _worst(result) < TOLERANCE, {
        k: v for k, v in result.errors.items() if max(x or 0 for x in v.values()) > 1e-9
    }


@pytest.mark.parametrize("args", [["--seed", "-1"], ["--budget", "-1"], ["--targets", "cpp,"]])
def test_bad_check_options_are_usage_errors(args):
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", "check", "robots/one_link.yaml", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 2 and done.stderr.startswith("Usage: symdyn check") and "Traceback" not in done.stderr, (
        done.stderr
    )


_MIXED_2 = {
    "symdyn": 1,
    "name": "mixed2",
    "gravity": [0, -9.81, 0],
    "links": [
        {"joint": "revolute", "mass": 1e9, "com": [0.5, 0, 0]},
        {"joint": "revolute", "a": 0.5, "mass": 1.0, "com": [0.4, 0, 0]},
    ],
    "tool": {"a": 0.4},
    "task": {"frame": "tool", "components": ["vx", "vy"]},
}


def _mixed_3(m1, m2, m3) -> dict:
    return {
        "symdyn": 1,
        "name": "mixed",
        "gravity": [0, 0, -9.81],
        "links": [
            {"joint": "revolute", "mass": m1, "com": [0.3, 0, 0]},
            {"joint": "revolute", "a": 0.3, "alpha": "pi/2", "mass": m2, "com": [0.35, 0, 0]},
            {"joint": "revolute", "a": 0.3, "mass": m3, "com": [0.2, 0.1, 0]},
        ],
        "tool": {"a": 0.2},
        "task": {"frame": "tool", "components": ["vx", "vy", "vz"]},
    }


@pytest.mark.parametrize(
    "doc",
    [
        pytest.param(_MIXED_2, id="planar 1e9 and 1 kg"),
        pytest.param(_mixed_3(1e9, 1.0, 1e-6), id="1e9-1-1e-6", marks=pytest.mark.slow),
        pytest.param(_mixed_3(1e6, 1.0, 1e-3), id="1e6-1-1e-3", marks=pytest.mark.slow),
    ],
)
def test_links_of_very_different_masses_pass(doc):
    """One heavy link beside light ones: the finite-difference derivatives of its large torque, and
    the Cartesian terms through a mass matrix of 1e9 kg m^2 entries, lose digits the exact code
    keeps (Cx of the planar arm does not depend on m1 at all); each entry is judged against the
    size of its own terms (it used to be FAILED)."""
    result, _ = _check(doc, states=6)
    assert result.ok, {k: v for k, v in result.errors.items() if max(x or 0 for x in v.values()) > 1e-9}


def test_term_scales_bound_each_output_and_stay_near_its_size():
    """The term sizes are at least each entry's size, and within a small factor of the largest
    terms of tau: a scale that is too large would hide real errors."""
    import numpy as np

    from symdyn.verify.check import TermScales, check_values, random_inputs, reference

    robot = symdyn.load_robot(ROOT / "robots" / "puma560.yaml")
    values, inputs = check_values(robot), random_inputs(6, 4, seed=2)
    scales = TermScales(robot, values, inputs)
    for name in (
        "inverse_dynamics",
        "mass_matrix",
        "gravity_terms",
        "velocity_terms",
        "coriolis_matrix",
        "kinetic_energy",
    ):
        ref = np.abs(reference(robot, values, name, inputs)).max(axis=0)
        terms = scales.of(name)
        assert np.all(terms >= ref * (1 - 1e-12)), name
        assert np.max(terms) <= 50 * max(
            1.0, float(np.max(np.abs(reference(robot, values, "inverse_dynamics", inputs))))
        ), name
