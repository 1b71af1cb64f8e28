"""The whitelist expression parser: what it builds and what it refuses."""

import time

import pytest
import sympy as sp

from symdyn.description.expressions import (
    DEFAULT_RULES,
    ExpressionError,
    ExpressionRules,
    number_to_sympy,
    parse_expression,
)

l1, l2, m1, g = sp.symbols("l1 l2 m1 g", real=True)
NAMES = {"l1": l1, "l2": l2, "m1": m1, "g": g}


def parse(text, **kw):
    return parse_expression(text, NAMES, **kw)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("l1", l1),
        ("0.5", sp.Rational(1, 2)),
        ("1e-3", sp.Rational(1, 1000)),
        ("2.5E2", sp.Integer(250)),
        (".25", sp.Rational(1, 4)),
        ("l1 + l2*m1", l1 + l2 * m1),
        ("l1 - l2 - m1", l1 - l2 - m1),  # left-associative
        ("l1/l2/m1", l1 / l2 / m1),
        ("-l1**2", -(l1**2)),  # power binds tighter than unary minus, as in Python
        ("2**3**2", sp.Integer(512)),  # right-associative
        ("l1**-1", 1 / l1),
        ("(l1 + l2)*m1", (l1 + l2) * m1),
        ("sin(pi/2)", sp.Integer(1)),
        ("cos(l1)**2 + sin(l1)**2", sp.cos(l1) ** 2 + sp.sin(l1) ** 2),
        ("sqrt(l1**2)", sp.Abs(l1)),
        ("tan(l1)", sp.tan(l1)),
        ("+m1", m1),
        ("--m1", m1),
        ("l1**0.5", sp.sqrt(l1)),
        ("  g *\tm1 ", g * m1),
    ],
)
def test_builds_exact_sympy(text, expected):
    assert sp.simplify(parse(text) - expected) == 0


def test_decimals_are_exact_rationals():
    assert parse("0.1") + parse("0.2") == parse("0.3")
    assert number_to_sympy(0.1) == sp.Rational(1, 10)
    assert number_to_sympy(7806) == sp.Integer(7806)


def test_used_names_are_reported():
    used = set()
    parse("l1*sin(m1) + 2", used=used)
    assert used == {"l1", "m1"}


@pytest.mark.parametrize(
    "text, fragment",
    [
        ("", "empty expression"),
        ("l1 +", "unexpected end of expression"),
        ("(l1", "expected ')'"),
        ("l1)", "expected an operator before ')'"),
        ("2 l1", "expected an operator before 'l1'"),
        ("l3", "undeclared symbol 'l3' (did you mean 'l"),
        ("L1", "undeclared symbol 'L1' (did you mean 'l1'?)"),  # the same name in another case first
        ("M1", "undeclared symbol 'M1' (did you mean 'm1'?)"),
        ("mass", "undeclared symbol 'mass'"),
        ("q1", "'q1' is a joint variable"),
        ("qdd12", "'qdd12' is a joint variable"),
        ("l1.real", "attribute access is not allowed"),
        ("(1).__class__", "attribute access is not allowed"),
        ("__import__('os')", "forbidden name '__import__'"),
        ("__builtins__", "forbidden name '__builtins__'"),
        ("exp(l1)", "call of 'exp' is not allowed (allowed functions: cos, sin, sqrt, tan)"),
        ("eval(l1)", "call of 'eval' is not allowed"),
        ("lambda: 1", "lambda expressions are not allowed"),
        ("[x for x in l1]", "subscripts are not allowed"),
        ("l1 for", "comprehensions are not allowed"),
        ("l1[0]", "subscripts are not allowed"),
        ("sin(x=1)", "keyword arguments are not allowed"),
        ("sin(l1, l2)", "sin takes exactly one argument"),
        ("sin()", "sin takes exactly one argument"),
        ("sin", "function 'sin' must be called with one argument"),
        ("f'{l1}'", "string literals are not allowed"),
        ("'abc'", "string literals are not allowed"),
        ("l1 % 2", "operator '%' is not allowed"),
        ("l1 // 2", "unexpected '/'"),
        ("l1 ^ 2", "'^' is not a power here: write '**'"),
        ("l1 == 2", "comparisons and keyword arguments are not allowed"),
        ("l1 if l2 else m1", "conditional expressions are not allowed"),
        ("(l1)(l2)", "calls of expressions are not allowed"),
        ("l1, l2", "tuples are not allowed"),
        ("1/0", "division by zero"),
        ("0**-1", "division by zero"),
        ("tan(pi/2)", "not finite"),
        ("sqrt(-1)", "not real"),
        ("l1**l2", "exponent must be a number"),
        ("2**99999999", "exponent 99999999 too large"),
        ("l1**1e9", "exponent 1000000000 too large"),
        ("(10**60)**60", "numeric value too large"),
        ("1e99999", "out of range"),
        ("0x1f", "malformed number"),
        ("1_000", "malformed number"),
        ("l1 ∗ 2", "unexpected character"),
        ("2j", "malformed number"),
    ],
)
def test_refuses_with_reason(text, fragment):
    with pytest.raises(ExpressionError) as info:
        parse(text)
    assert fragment in str(info.value)


def test_deep_nesting_is_refused_by_bound_not_recursion_error():
    deep = "(" * 5000 + "l1" + ")" * 5000
    with pytest.raises(ExpressionError, match="too long|nested too deeply"):
        parse(deep)
    nested = "(" * (DEFAULT_RULES.max_depth + 5) + "l1" + ")" * (DEFAULT_RULES.max_depth + 5)
    with pytest.raises(ExpressionError, match="nested too deeply"):
        parse(nested)
    unary = "-" * 300 + "l1"
    with pytest.raises(ExpressionError, match="nested too deeply"):
        parse(unary)
    calls = "sin(" * 60 + "l1" + ")" * 60
    with pytest.raises(ExpressionError, match="nested too deeply"):
        parse(calls)


def test_size_bounds_keep_time_bounded():
    start = time.perf_counter()
    for text in ["l1+" * 2000 + "l1", "9" * 5000, "2**64**64**64", "(9e300)**64"]:
        with pytest.raises(ExpressionError):
            parse(text)
    assert time.perf_counter() - start < 5.0


def test_caret_power_when_enabled():
    rules = ExpressionRules(caret_power=True)
    assert parse("l1^2", rules=rules) == l1**2


def test_extra_function_when_enabled():
    rules = ExpressionRules(functions={**DEFAULT_RULES.functions, "sign": sp.sign})
    assert parse("sign(l1)", rules=rules) == sp.sign(l1)
    with pytest.raises(ExpressionError, match="call of 'sign' is not allowed"):
        parse("sign(l1)")


def test_non_string_input():
    with pytest.raises(ExpressionError, match="must be a number or expression"):
        parse_expression([1, 2], NAMES)
    with pytest.raises(ExpressionError, match="finite"):
        number_to_sympy(float("nan"))
    with pytest.raises(ExpressionError, match="finite"):
        number_to_sympy(float("inf"))
