"""symdyn grade: dimensional findings (Exercise 6.14), comparison with the derivation, bad input."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import symdyn
from symdyn.errors import SymdynError
from symdyn.grade import format_units, grade, parse_units, plain_equations

ROOT = Path(__file__).resolve().parent.parent

EXERCISE_6_14 = """\
# Exercise 6.14 (Craig): "The following equations were derived for a 2-DOF RP manipulator"
joint theta1 revolute
joint d2 prismatic
units m1=kg, m2=kg, d1=m
tau1 = m1*(d1^2 + d2)*theta1_ddot + m2*d2^2*theta1_ddot + 2*m2*d2*d2_dot*theta1_dot + \
g*cos(theta1)*(m1*(d1 + d2*theta1_dot) + m2*(d2 + d2_dot))
tau2 = m1*d2_dot*theta1_ddot + m2*d2_ddot - m1*d1*d2_dot - m2*d2*theta1_dot^2 + m2*(d2 + 1)*g*sin(theta1)
"""


def cli(*args, stdin=None):
    return subprocess.run(
        [sys.executable, "-m", "symdyn", *args], capture_output=True, text=True, cwd=ROOT, input=stdin, timeout=300
    )


def test_units_parse_and_print():
    assert parse_units("kg*m^2/s^2") == parse_units("N*m") == parse_units("kg*m**2*s^-2")
    assert format_units(parse_units("kg*m/s^3")) == "kg*m/s^3" and format_units(parse_units("rad")) == "1"
    with pytest.raises(ValueError, match="unknown unit 'furlong'"):
        parse_units("furlong/s")


def test_exercise_6_14_flags_every_inconsistent_term_and_nothing_else():
    found = {(f.equation, f.kind, f.term, f.found) for f in grade(EXERCISE_6_14, "ex614.txt")}
    expected = {
        # tau1 is a torque, kg*m^2/s^2
        ("tau1", "unlike-sum", "d1**2 + d2", "m + m^2"),  # m1 (d1^2 + d2): a length squared plus a length
        ("tau1", "units", "d2*m1*theta1_ddot", "kg*m/s^2"),  # ... so m1 d2 theta1_ddot is a force, not a torque
        ("tau1", "unlike-sum", "d1 + d2*theta1_dot", "m + m/s"),  # m1 (d1 + d2 theta1_dot): a length plus a velocity
        ("tau1", "units", "d2*g*m1*theta1_dot*cos(theta1)", "kg*m^2/s^3"),  # ... so g c1 m1 d2 theta1_dot is off by 1/s
        ("tau1", "unlike-sum", "d2 + d2_dot", "m + m/s"),  # m2 (d2 + d2_dot): a length plus a velocity
        ("tau1", "units", "d2_dot*g*m2*cos(theta1)", "kg*m^2/s^3"),  # ... so g c1 m2 d2_dot is off by 1/s
        # tau2 is a force, kg*m/s^2
        ("tau2", "units", "d2_dot*m1*theta1_ddot", "kg*m/s^3"),  # m1 d2_dot theta1_ddot: off by 1/s
        ("tau2", "units", "-d1*d2_dot*m1", "kg*m^2/s"),  # m1 d1 d2_dot: a momentum times a length
        ("tau2", "unlike-sum", "d2 + 1", "1 + m"),  # m2 (d2 + 1) g s1: a length plus a number
        ("tau2", "units", "d2*g*m2*sin(theta1)", "kg*m^2/s^2"),  # ... so m2 d2 g s1 is a torque, not a force
    }
    assert found == expected
    # the terms that are right are not flagged: m1 d1^2 theta1_ddot, m2 d2^2 theta1_ddot, 2 m2 d2 d2_dot theta1_dot,
    # g c1 m1 d1, g c1 m2 d2, m2 d2_ddot, m2 d2 theta1_dot^2, m2 g s1


def test_cli_exit_codes_and_json(tmp_path):
    path = tmp_path / "ex614.txt"
    path.write_text(EXERCISE_6_14)
    done = cli("grade", str(path))
    assert done.returncode == 3 and len(done.stdout.splitlines()) == 10
    assert "tau2: term d2_dot*m1*theta1_ddot has units kg*m/s^3, expected kg*m/s^2 (force)" in done.stdout
    data = json.loads(cli("grade", str(path), "--json").stdout)
    assert len(data) == 10 and set(data[0]) == {"equation", "term", "kind", "found", "expected"}
    good = tmp_path / "good.txt"
    good.write_text("joint theta1 revolute\nunits m1=kg, l1=m\ntau1 = m1*l1^2*theta1_ddot + m1*l1*g*cos(theta1)\n")
    done = cli("grade", str(good))
    assert (
        done.returncode == 0
        and done.stdout
        == f"{good}: every equation checked and found right: the units of tau1 (--robot also compares every term)\n"
    )
    assert cli("grade", str(good), "--json").stdout == "[]\n"
    assert cli("grade").returncode == 2
    assert cli("grade", str(good), "--rename", "nonsense").returncode == 2


def _variants(name: str):
    robot = symdyn.load_robot(ROOT / "robots" / f"{name}.yaml")
    text = plain_equations(symdyn.derive(robot, cartesian=False, fold_constants=False))
    return robot, text


@pytest.mark.parametrize("name", ["planar_2r", "rp_arm"])
def test_correct_equations_have_no_findings(name, tmp_path):
    robot, text = _variants(name)
    assert grade(text, "eq.txt", robot=robot) == []
    path = tmp_path / "eq.txt"
    path.write_text(text)
    done = cli("latex", f"robots/{name}.yaml", "--text")
    assert done.returncode == 0 and done.stdout == text
    assert cli("grade", str(path), "--robot", f"robots/{name}.yaml").returncode == 0


# (robot, replace this, by that, expected (equation, kind, term))
VARIANTS = [
    ("planar_2r", "- l1*l2*m2*qd2**2*sin(q2) ", " ", ("tau1", "missing", "qd2**2")),
    ("planar_2r", "2*l1*l2*m2*qdd1*cos(q2)", "3*l1*l2*m2*qdd1*cos(q2)", ("tau1", "coefficient", "qdd1")),
    ("planar_2r", "- l1*l2*m2*qd2**2*sin(q2)", "+ l1*l2*m2*qd2**2*sin(q2)", ("tau1", "sign", "qd2**2")),
    ("planar_2r", "tau2 = g*l2*m2*cos(q1 + q2)", "tau2 = g*m2*cos(q1 + q2)", ("tau2", "units", "g*m2*cos(q1 + q2)")),
    ("rp_arm", "+ 2*m2*q2*qd1*qd2", "", ("tau1", "missing", "qd1*qd2")),
    ("rp_arm", "- m2*q2*qd1**2", "- 2*m2*q2*qd1**2", ("tau2", "coefficient", "qd1**2")),
    ("rp_arm", "g*m2*sin(q1)", "-g*m2*sin(q1)", ("tau2", "sign", "g")),
    ("rp_arm", "+ m2*qdd2", "+ m2*q2*qdd2", ("tau2", "units", "m2*q2*qdd2")),
]


@pytest.mark.parametrize("name, old, new, want", VARIANTS)
def test_one_error_gives_exactly_the_right_finding(name, old, new, want):
    robot, text = _variants(name)
    assert old in text
    findings = grade(text.replace(old, new, 1), "eq.txt", robot=robot)
    assert [(f.equation, f.kind, f.term) for f in findings] == [want], [f.line() for f in findings]


def _in_theta_names(text: str, n: int = 2) -> str:
    """The derived equations written with the file's own names: theta1, theta1_dot, theta1_ddot."""
    import re

    for i in range(1, n + 1):
        text = re.sub(rf"\bqdd{i}\b", f"theta{i}_ddot", text)
        text = re.sub(rf"\bqd{i}\b", f"theta{i}_dot", text)
        text = re.sub(rf"\bq{i}\b", f"theta{i}", text)
    return "".join(f"joint theta{i} revolute\n" for i in range(1, n + 1)) + text


def test_renaming_carries_the_rates_and_findings_use_the_files_names(tmp_path):
    robot, text = _variants("planar_2r")
    own = _in_theta_names(text)
    assert "theta1_dot" in own and "theta2_ddot" in own and "qd1" not in own
    rename = {"theta1": "q1", "theta2": "q2"}
    assert grade(own, "hw.txt", robot=robot, rename=rename) == []
    assert grade(own, "hw.txt", robot=robot) == []  # the joint lines name the robot's joints in order
    planted = own.replace(
        "- l1*l2*m2*theta2_dot**2*sin(theta2)", "+ l1*l2*m2*theta2_dot**2*sin(theta2)", 1
    )  # one sign error
    assert planted != own
    findings = grade(planted, "hw.txt", robot=robot, rename=rename)
    assert [f.line() for f in findings] == [
        "tau1: sign error in the theta2_dot**2 term: found l1*l2*m2*sin(theta2), expected -l1*l2*m2*sin(theta2)"
    ]
    path = tmp_path / "hw.txt"
    path.write_text(planted)
    done = cli("grade", str(path), "--robot", "robots/planar_2r.yaml", "--rename", "theta1=q1,theta2=q2")
    assert done.returncode == 3 and done.stdout.splitlines() == [findings[0].line()], done.stdout
    with pytest.raises(SymdynError, match="declares 1 joint"):
        grade("joint theta1 revolute\ntau1 = 0\n", "hw.txt", robot=robot)
    with pytest.raises(SymdynError, match="theta2 is declared prismatic, but the robot's joint q2 is revolute"):
        grade("joint theta1 revolute\njoint theta2 prismatic\ntau1 = 0\n", "hw.txt", robot=robot)


def test_an_extra_term():
    robot, text = _variants("planar_2r")
    own = _in_theta_names(text).replace("tau1 = ", "tau1 = l1*l2*m2*theta1_dot^2*sin(theta2) + ", 1)
    findings = grade(own, "hw.txt", robot=robot)
    assert [(f.equation, f.kind, f.term, f.found) for f in findings] == [
        ("tau1", "extra", "theta1_dot**2", "l1*l2*m2*theta1_dot**2*sin(theta2)")
    ]


def test_a_sign_error_beside_a_unit_error_is_reported_too():
    """The comparison runs on every equation; the term with the unit error is reported once, as units."""
    robot, text = _variants("planar_2r")
    own = _in_theta_names(text)
    mixed = own.replace("2*l1*l2*m2*theta1_ddot*cos(theta2)", "2*l1*m2*theta1_ddot*cos(theta2)", 1)  # units: l2 lost
    mixed = mixed.replace("- l1*l2*m2*theta2_dot**2*sin(theta2)", "+ l1*l2*m2*theta2_dot**2*sin(theta2)", 1)  # sign
    mixed = mixed.replace("tau2 = g*l2*m2*cos(theta1 + theta2)", "tau2 = g*m2*cos(theta1 + theta2)", 1)  # units
    mixed = mixed.replace(
        "+ l2**2*m2*theta1_ddot + l2**2*m2*theta2_ddot\n", "+ l2**2*m2*theta1_ddot\n", 1
    )  # tau1: missing
    assert mixed.count("\n") == own.count("\n")
    found = [(f.equation, f.kind, f.term) for f in grade(mixed, "hw.txt", robot=robot)]
    assert sorted(found) == sorted(
        [
            ("tau1", "units", "2*l1*m2*theta1_ddot*cos(theta2)"),
            ("tau2", "units", "g*m2*cos(theta1 + theta2)"),
            ("tau1", "sign", "theta2_dot**2"),
            ("tau1", "coefficient", "theta2_ddot"),
        ]
    ), found


@pytest.mark.parametrize(
    "text, words",
    [
        ("joint theta1 revolute\ntau1 = m1*theta1_ddot\n", "line 2: tau1: undeclared symbol 'm1'"),
        ("joint theta1 revolute\nunits m1=pound\ntau1 = m1*theta1_ddot\n", "line 2: m1: unknown unit 'pound'"),
        ("joint theta1 revolute\nthis is not an equation\n", "line 2: malformed line"),
        ("joint theta1 revolute\ntau2 = theta1_ddot\n", "line 2: tau2: there is no joint 2 (1 joint declared)"),
        ("joint theta1 spherical\n", "line 1: malformed joint declaration"),
        ("joint theta1 revolute\ntau1 = __import__('os')\n", "line 2: tau1:"),
        ("joint theta1 revolute\ntau1 = theta1_ddot**999\n", "too large"),
    ],
)
def test_bad_input_is_one_line_with_the_line_number(tmp_path, text, words):
    with pytest.raises(SymdynError) as info:
        grade(text, "hw.txt")
    assert words in str(info.value) and "\n" not in str(info.value)
    path = tmp_path / "hw.txt"
    path.write_text(text)
    done = cli("grade", str(path))
    assert (
        done.returncode == 1
        and done.stderr.count("\n") == 1
        and words in done.stderr
        and "Traceback" not in done.stderr
    )


# -- completeness: an equation left out is a finding ------------------------------------------------


def test_a_file_with_missing_equations_does_not_pass(tmp_path):
    """An empty file, or one with tau1 only, graded against a robot: each absent tau_i is a finding
    (it used to exit 0 with no output)."""
    robot, text = _variants("planar_2r")
    assert [(f.equation, f.kind) for f in grade("", "hw.txt", robot=robot)] == [("tau1", "absent"), ("tau2", "absent")]
    only_tau1 = "\n".join(line for line in text.splitlines() if not line.startswith("tau2"))
    findings = grade(only_tau1, "hw.txt", robot=robot)
    assert [f.line() for f in findings] == ["tau2: no equation: the file gives none for tau2"]
    for body in ("", only_tau1):
        path = tmp_path / "hw.txt"
        path.write_text(body)
        done = cli("grade", str(path), "--robot", "robots/planar_2r.yaml")
        assert done.returncode == 3 and "tau2: no equation" in done.stdout, done.stdout
    # without a robot, the declared joints say which equations there must be
    assert [f.equation for f in grade("joint theta1 revolute\njoint d2 prismatic\ntau1 = 0\n", "hw.txt")] == ["tau2"]


def test_a_correct_file_says_in_one_line_that_every_equation_was_checked(tmp_path):
    path = tmp_path / "eq.txt"
    path.write_text(_variants("rp_arm")[1])
    done = cli("grade", str(path), "--robot", "robots/rp_arm.yaml")
    assert done.returncode == 0 and done.stdout.splitlines() == [
        f"{path}: every equation checked and found right: tau1, tau2, term by term against rp_arm's derivation"
    ]


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
def test_what_asks_for_mass_matrix_gravity_and_velocity_entries(tmp_path):
    """--what M,G (and V): each entry must be there (M_ji stands for M_ij) and is compared with the
    derivation, with its own units (M_ij: tau_i per unit of qdd_j)."""
    robot = symdyn.load_robot(ROOT / "robots" / "rp_arm.yaml")
    dyn = symdyn.derive(robot, cartesian=False, fold_constants=False)
    full = plain_equations(dyn, ("tau", "M", "V", "G"))
    assert "M12 = " in full and "M21" not in full and "G2 = " in full and "V1 = " in full
    what = ("tau", "M", "V", "G")
    assert grade(full, "hw.txt", robot=robot, what=what) == []
    # the lower-triangle name of the same entry is accepted; giving both is an error
    swapped = full.replace("M12 = ", "M21 = ")
    assert grade(swapped, "hw.txt", robot=robot, what=what) == []
    wrong21 = swapped.replace("M21 = ", "M21 = m2*q2 + ", 1)  # a finding names the file's M21, not M12
    assert [(f.equation, f.kind) for f in grade(wrong21, "hw.txt", robot=robot, what=what)] == [("M21", "extra")]
    with pytest.raises(SymdynError, match=r"line 12: M21 is given twice \(line 6 gives M12\)"):
        grade(full + "M21 = 0\n", "hw.txt", robot=robot, what=what)
    missing = "\n".join(line for line in full.splitlines() if not line.startswith(("M22", "G1")))
    assert sorted((f.equation, f.kind) for f in grade(missing, "hw.txt", robot=robot, what=what)) == [
        ("G1", "absent"),
        ("M22", "absent"),
    ]
    assert grade(missing, "hw.txt", robot=robot) == []  # tau alone asked for
    wrong = full.replace("M22 = m2", "M22 = 2*m2")
    assert [f.line() for f in grade(wrong, "hw.txt", robot=robot, what=what)] == [
        "M22: wrong value: found 2*m2, expected m2"
    ]
    units = full.replace("M22 = m2", "M22 = m2*q2")  # kg m, not kg (joint 2 is prismatic)
    assert [(f.equation, f.kind, f.found, f.expected) for f in grade(units, "hw.txt", robot=robot, what=what)] == [
        ("M22", "units", "kg*m", "kg")
    ]
    path = tmp_path / "hw.txt"
    path.write_text(missing)
    done = cli("grade", str(path), "--robot", "robots/rp_arm.yaml", "--what", "tau,M,G")
    assert done.returncode == 3 and sorted(done.stdout.splitlines()) == [
        "G1: no equation: the file gives none for G1",
        "M22: no equation: the file gives none for M22",
    ]
    assert cli("grade", str(path), "--what", "tau,Q").returncode == 2
    assert cli("grade", str(path), "--what", "tau,").returncode == 2
    done = cli("latex", "robots/rp_arm.yaml", "--text", "--what", "tau,M,V,G")
    assert done.returncode == 0 and done.stdout == full
