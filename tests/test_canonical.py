"""symdyn.canonical builds sympy's canonical forms directly: on every subexpression of random
canonical expressions (sums with and without a number, floats, π, functions, powers), its
negation and its re-sorting equal what sympy's constructors give, argument order included."""

from __future__ import annotations

import random

import pytest
import sympy as sp
from support.expressions import random_exprs

from symdyn.canonical import canonical, negated, resorted


def _exprs(seed: int, count: int = 40) -> list[sp.Expr]:
    extra = (sp.pi, sp.sqrt(2))
    return random_exprs(
        seed, count, names="a b c d e", extra=extra, coefficients=(1, -1, 2, -3, 0.5), terms=(2, 5), sums=0.45
    )


def _same(a: sp.Expr, b: sp.Expr) -> bool:
    return sp.srepr(a) == sp.srepr(b)


@pytest.mark.parametrize("seed", range(6))
def test_negation_equals_sympys(seed):
    sums = 0
    for e in _exprs(seed):
        for sub in sp.preorder_traversal(e):
            if isinstance(sub, sp.Expr):
                sums += sub.is_Add
                assert _same(negated(sub), -sub), sub
    assert sums > 50


@pytest.mark.parametrize("seed", range(6))
def test_renamed_arguments_resorted_equal_sympys(seed):
    rng = random.Random(seed)
    xs = sp.symbols("a b c d e", real=True)
    news = [sp.Symbol(f"t{k}", real=True) for k in rng.sample(range(30), len(xs))]
    names = dict(zip(xs, news))
    seen = 0
    for e in _exprs(seed):
        for sub in sp.preorder_traversal(e):
            if isinstance(sub, sp.Expr) and (sub.is_Add or sub.is_Mul):
                args = [a.xreplace(names) for a in sub.args]
                seen += 1
                assert _same(resorted(sub, args), sub.func(*args)), sub
    assert seen > 50


def test_canonical_distributes_an_unevaluated_number_times_a_sum():
    m = sp.Symbol("m")
    loose = sp.Mul(sp.Rational(1, 60000), 24 * m + 5203, evaluate=False)
    assert _same(canonical(loose), m / 2500 + sp.Rational(5203, 60000))
    hidden = sp.Add(sp.Mul(sp.Rational(-3, 10000), 3 * m + 10, evaluate=False), (9 * m - 10) / 10000)
    assert canonical(hidden) == sp.Rational(-1, 250)
    assert _same(negated(loose), -loose)  # not canonical: sympy's own negation
