"""Operation counts: rules on expression trees, and equality with the operators in the emitted C."""

import re

import pytest
import sympy as sp
from support.shared import ALL_ROBOTS, generated

from symdyn.cost import count_ops, craig_counts

x, y, z = sp.symbols("x y z", real=True)


@pytest.mark.parametrize(
    "expr, mul, add, div, calls",
    [
        (x + y - 2 * z, 1, 2, 0, {}),
        (-x * y / 2, 2, 0, 0, {}),
        (x**2 * y / z**3, 4, 0, 1, {}),
        (1 / (x + y), 0, 1, 1, {}),
        (sp.sqrt(x) + sp.sin(y) * sp.cos(y), 1, 1, 0, {"sqrt": 1, "sin": 1, "cos": 1}),
        ((x + y) ** 2, 1, 2, 0, {}),
        (x / (y * z), 1, 0, 1, {}),
        (sp.sign(x) * 3, 1, 0, 0, {"sign": 1}),
    ],
)
def test_count_rules(expr, mul, add, div, calls):
    c = count_ops(expr)
    assert (c.mul, c.add, c.div, dict(c.calls)) == (mul, add, div, calls)


def test_craig_table_6_13():
    assert craig_counts(2) == (153, 120)
    assert craig_counts(6) == (657, 544)


_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+\.\d*(?:e[-+]?\d+)?|\d+e[-+]?\d+|\d+)|(?P<name>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>->|[-+*/()\[\],=]))"
)


def _parse_counts(text: str, prefix: str) -> dict:
    """Independent count from C text: binary + and - are additions, * multiplications, / divisions,
    PREFIX_name( calls (PREFIX_R( wraps a literal); a leading or post-operator '-' is a unary minus."""
    mul = add = div = 0
    calls = {}
    prev = None  # kind of the previous token
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m or m.end() == pos:
            raise AssertionError(f"cannot tokenise {text[pos : pos + 20]!r}")
        pos = m.end()
        kind = m.lastgroup
        tok = m.group(kind)
        if kind == "name":
            nxt = text[pos:].lstrip()[:1]
            if nxt == "(" and tok.startswith(prefix + "_") and tok != prefix + "_R":  # PREFIX_R(0.5): a literal
                fn = tok[len(prefix) + 1 :]
                calls[fn] = calls.get(fn, 0) + 1
            prev = "operand"
        elif kind == "num":
            prev = "operand"
        elif tok in ("*",):
            mul += 1
            prev = "op"
        elif tok == "/":
            div += 1
            prev = "op"
        elif tok in ("+", "-"):
            if prev == "operand":
                add += 1
            prev = "op"
        elif tok in (")", "]"):
            prev = "operand"
        elif tok == "->":
            prev = "arrow"
        else:
            prev = "op"
    return {"mul": mul, "add": add, "div": div, "calls": calls}


def _function_bodies(header: str, prefix: str):
    pattern = re.compile(r"static inline (?:void|int) " + prefix + r"_(\w+)\(.*?\)\n\{\n(.*?)\n\}\n", re.S)
    return {m.group(1): m.group(2) for m in pattern.finditer(header)}


@pytest.mark.parametrize("name", ALL_ROBOTS)
def test_counts_equal_operators_in_emitted_c(name):
    gen, header, _ = generated(name)
    bodies = _function_bodies(header.read_text(), name)
    for spec in gen.specs:
        body = bodies[spec.name]
        rhs = []
        paired = 0  # PREFIX_sincos_(a_, sn_, cs_, K): the sine and the cosine of K angles
        for line in body.splitlines():
            line = line.strip()
            angles = re.match(r"const \w+ a_\[\d+\] = \{ (.*) \};$", line)
            if angles:  # the angles' own arithmetic (q[i] + offset)
                rhs += [a for a in angles.group(1).split(", ")]
                continue
            call = re.match(rf"{name}_sincos_\(a_, sn_, cs_, (\d+)\);$", line)
            if call:
                paired += int(call.group(1))
                continue
            m = re.match(r"(?:const \w+ )?[A-Za-z_]\w*(?:\[\d+\])? = (.*);$", line)
            if m and not re.match(r"^[A-Za-z_]\w*\[\d+\]$", m.group(1)):  # mirrored copies are not operations
                rhs.append(m.group(1))
        parsed = {"mul": 0, "add": 0, "div": 0, "calls": {"sin": paired, "cos": paired} if paired else {}}
        for text in rhs:
            c = _parse_counts(text, name)
            for k in ("mul", "add", "div"):
                parsed[k] += c[k]
            for fn, v in c["calls"].items():
                parsed["calls"][fn] = parsed["calls"].get(fn, 0) + v
        counted = spec.program.ops()  # the straight-line part (tests/codegen/test_executed_counts.py runs the whole)
        if spec.solve is not None:
            counted += spec.solve.ops()
        assert parsed == counted.as_dict(), spec.name


def test_report_json_has_the_counts():
    import json

    gen, header, _ = generated("planar_3r")
    report = json.loads(gen.texts["report.json"])
    assert report["robot"] == "planar_3r" and report["dof"] == 3 and report["method"] == "newton_euler"
    assert set(report) == {
        "robot",
        "dof",
        "nq",
        "nv",
        "joints",
        "frames",
        "symdyn_version",
        "method",
        "structure",
        "functions",
    }
    assert (report["nq"], report["nv"], report["joints"], report["frames"]) == (
        3,
        3,
        ["joint1", "joint2", "joint3"],
        ["tool"],
    )
    assert report["structure"] == {
        "tolerance": 1e-10,
        "exact": 0,
        "largest_change": 0.0,
        "largest_at": None,
        "joint_frames": "description",
    }
    for spec in gen.specs:
        entry = report["functions"][spec.name]
        c = spec.ops()
        assert (entry["mul"], entry["add"], entry["div"], entry["calls"]) == (
            c.mul,
            c.add,
            c.div,
            dict(sorted(c.calls.items())),
        )
        assert entry["temporaries"] == spec.temporaries
    assert f"{gen.specs[0].ops().mul} mul" in header.read_text()
