"""Hostile and broken robot files, through the command line, each in its own process.

Every case must end with exit code 1 and ONE line on stderr of the form
``FILE: FIELD.PATH: message`` (or ``FILE: line N: message`` where the YAML itself is at
fault), nothing on stdout and no traceback, within a time bound (20 s) and a memory bound
(an address-space limit of 2 GiB on the process). Nothing in a file is ever executed: the
tags and expressions below would run ``touch`` on a canary file if they were.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

BASE = "symdyn: 1\nname: h\nparameters:\n  l1: 1.0\nlinks:\n  - joint: revolute\n    a: {A}\n    mass: 1.0\n"
MEMORY = 2 * 1024**3
SECONDS = 20


def expr(text: str) -> str:
    return BASE.replace("{A}", "'" + text.replace("'", "''") + "'")


# (name, file content, field path or line in the message, words of the message)
CASES = [
    ("tag_os_system", "!!python/object/apply:os.system ['touch CANARY']\n", "line 1", "YAML tags are not allowed"),
    (
        "tag_python_name",
        "symdyn: 1\nname: h\nlinks:\n  - joint: !!python/name:os.system revolute\n    mass: 1\n",
        "links[0].joint",
        "tags are not allowed",
    ),
    ("tag_python_module", "symdyn: !!python/module:os 1\n", "symdyn", "tags are not allowed"),
    ("tag_custom", "symdyn: 1\nname: !secret h\n", "name", "tags are not allowed"),
    (
        "billion_laughs",
        "a: &a [x,x,x,x,x,x,x,x,x]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
        "d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]\ne: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: &f [*e,*e,*e,*e,*e,*e,*e,*e,*e]\n"
        "g: [*f,*f,*f,*f,*f,*f,*f,*f,*f]\n",
        "",
        "document too large",
    ),
    ("import", expr("__import__('os').system('touch CANARY')"), "links[0].a", "forbidden name '__import__'"),
    ("attribute", expr("l1.real"), "links[0].a", "attribute access is not allowed"),
    ("dunder_attribute", expr("(1).__class__.__bases__"), "links[0].a", "not allowed"),
    ("lambda", expr("(lambda: 1)()"), "links[0].a", "lambda expressions are not allowed"),
    ("comprehension", expr("[x for x in (1, 2)]"), "links[0].a", "not allowed"),
    ("generator", expr("sum(x for x in (1, 2))"), "links[0].a", "not allowed"),
    ("fstring", expr('f"{l1}"'), "links[0].a", "string literals are not allowed"),
    ("subscript", expr("l1[0]"), "links[0].a", "subscripts are not allowed"),
    ("keyword_call", expr("sin(x=1)"), "links[0].a", "keyword arguments are not allowed"),
    ("unknown_call", expr("exp(l1)"), "links[0].a", "call of 'exp' is not allowed"),
    ("eval_call", expr("eval('1')"), "links[0].a", "not allowed"),
    ("huge_exponent", expr("2**99999999"), "links[0].a", "too large"),
    ("float_exponent", expr("l1**1e9"), "links[0].a", "too large"),
    ("tower_exponent", expr("l1**64**64"), "links[0].a", "too large"),
    ("long_expression", expr("(" * 5000 + "l1" + ")" * 5000), "links[0].a", "too long"),
    ("many_tokens", expr("(" * 300 + "l1" + ")" * 300), "links[0].a", "too long"),
    ("deep_nesting", expr("(" * 45 + "l1" + ")" * 45), "links[0].a", "nested too deeply"),
    ("deep_unary", expr("-" * 60 + "l1"), "links[0].a", "nested too deeply"),
    ("deep_calls", expr("sin(" * 45 + "l1" + ")" * 45), "links[0].a", "nested too deeply"),
    ("nan_value", BASE.replace("{A}", ".nan"), "links[0].a", "must be finite"),
    ("inf_value", BASE.replace("{A}", "-.inf"), "links[0].a", "must be finite"),
    ("nan_parameter", BASE.replace("l1: 1.0", "l1: .nan").replace("{A}", "l1"), "parameters.l1", "must be finite"),
    ("overflow_product", expr("1e300*1e300"), "links[0].a", "out of range"),
    (
        "overflow_parameter",
        BASE.replace("l1: 1.0", "l1: 1e200").replace("{A}", "'l1*l1'"),
        "links[0].a",
        "out of range",
    ),
    ("division_by_zero", BASE.replace("l1: 1.0", "l1: 0").replace("{A}", "'1/l1'"), "links[0].a", "not finite"),
    ("negative_sqrt", BASE.replace("l1: 1.0", "l1: -1").replace("{A}", "'sqrt(l1)'"), "links[0].a", "not real"),
    ("c_keyword_int", BASE.replace("l1: 1.0", "int: 1.0").replace("{A}", "int"), "parameters.int", "C/C++ keyword"),
    (
        "c_keyword_double",
        BASE.replace("l1: 1.0", "double: {value: 1.0, kind: runtime}").replace("{A}", "double"),
        "parameters.double",
        "C/C++ keyword",
    ),
    (
        "name_underscore",
        "symdyn: 1\nname: _\nlinks:\n  - joint: revolute\n    mass: 1.0\n",
        "name",
        "begins with an underscore (reserved in C)",
    ),
    ("name_invalid_c", "symdyn: 1\nname: 2fast\nlinks:\n  - joint: revolute\n    mass: 1.0\n", "name", ""),
    ("undeclared", BASE.replace("{A}", "l2"), "links[0].a", "undeclared symbol 'l2'"),
    ("negative_mass", "symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: -1}\n", "links[0].mass", "negative"),
    (
        "negative_inertia",
        "symdyn: 1\nname: h\nlinks:\n  - {joint: revolute, mass: 1, inertia: {ixx: -1, iyy: 1, izz: 1}}\n",
        "links[0].inertia",
        "",
    ),
    ("duplicate_key", "symdyn: 1\nname: h\nname: g\nlinks:\n  - {joint: revolute, mass: 1}\n", "name", "duplicate"),
    ("not_a_mapping", "- 1\n- 2\n", "", ""),
    ("empty", "", "", ""),
    ("binary", "\x00\x01\x02", "", ""),
]


#: cases also run through ``symdyn derive`` (same loader; checks that nothing gets written)
THROUGH_DERIVE = {
    "tag_os_system",
    "billion_laughs",
    "import",
    "huge_exponent",
    "deep_nesting",
    "nan_value",
    "c_keyword_int",
    "undeclared",
    "overflow_product",
}


def run_limited(*args: str, cwd: Path) -> tuple[int, str, str, float]:
    def limits():  # in the child: address space and CPU time
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY, MEMORY))
        resource.setrlimit(resource.RLIMIT_CPU, (SECONDS, SECONDS))

    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "symdyn", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        preexec_fn=limits,
        timeout=SECONDS * 2,
        env={**os.environ, "SYMDYN_DEBUG": ""},
    )
    return done.returncode, done.stdout, done.stderr, time.perf_counter() - start


def _check(path: Path, field: str, words: str, code: int, out: str, err: str, seconds: float) -> None:
    assert code == 1, (code, err)
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert err.startswith(f"{path}: "), err
    if field:
        assert f": {field}:" in err, err
    assert words in err, err
    assert seconds < SECONDS


@pytest.mark.parametrize("name, text, field, words", CASES, ids=[c[0] for c in CASES])
def test_hostile_file_is_refused_in_one_line(tmp_path, name, text, field, words):
    path = tmp_path / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    for command in ("validate", "derive") if name in THROUGH_DERIVE else ("validate",):
        out_dir = tmp_path / "out"
        code, out, err, seconds = run_limited(
            command, str(path), *(("-o", str(out_dir)) if command == "derive" else ()), cwd=tmp_path
        )
        _check(path, field, words, code, out, err, seconds)
        assert not out_dir.exists()  # nothing written for a bad description
    assert not (tmp_path / "CANARY").exists()


@pytest.mark.parametrize(
    "name, data, words",
    [
        ("non_utf8", b"symdyn: 1\nname: \xff\xfe\n", "not valid UTF-8"),
        ("utf16_bom", "symdyn: 1\n".encode("utf-16"), ""),
        ("too_large", b"symdyn: 1\n# " + b"x" * 5_000_000 + b"\n", "file too large"),
    ],
)
def test_hostile_bytes_are_refused_in_one_line(tmp_path, name, data, words):
    path = tmp_path / f"{name}.yaml"
    path.write_bytes(data)
    code, out, err, seconds = run_limited("validate", str(path), cwd=tmp_path)
    _check(path, "", words, code, out, err, seconds)


def test_unused_parameter_is_a_warning_and_strict_makes_it_an_error(tmp_path):
    path = tmp_path / "unused.yaml"
    path.write_text(
        (
            "symdyn: 1\nname: h\nparameters:\n  l1: 1.0\n  spare: 2.0\nlinks:\n"
            "  - {joint: revolute, a: l1, mass: 1.0, com: [l1, 0, 0]}\n"
        )
    )
    code, out, err, _ = run_limited("validate", str(path), cwd=tmp_path)
    assert code == 0 and "parameters.spare" in err and "unused" in err and "Traceback" not in err
    code, out, err, _ = run_limited("validate", "--strict", str(path), cwd=tmp_path)
    assert code == 1 and err.count("\n") == 1 and "parameters.spare" in err
