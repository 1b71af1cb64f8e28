"""The straight-line programs' common-subexpression elimination (symdyn.optimize._cse) is
sympy's cse, found faster: on expressions with every form it meets (negated sums and products,
ties between as many negative as positive terms, shared arguments of sums and products,
negative powers, functions, unevaluated products), both give the same locals and the same
reduced expressions."""

from __future__ import annotations

import random

import pytest
import sympy as sp

from symdyn import symbols as S
from symdyn.optimize import _cse, build_program


def _random_exprs(seed: int, count: int = 30) -> list[sp.Expr]:
    rng = random.Random(seed)
    xs = sp.symbols("a b c d e f g", real=True)
    atoms = [*xs, sp.sin(xs[0]), sp.cos(xs[1] + xs[2]), sp.Rational(3, 7), sp.Float(-0.25)]

    def term(depth: int) -> sp.Expr:
        if depth == 0 or rng.random() < 0.3:
            return rng.choice(atoms)
        kind = rng.random()
        if kind < 0.4:
            return sp.Add(*(rng.choice((1, -1, 2, -3)) * term(depth - 1) for _ in range(rng.randint(2, 4))))
        if kind < 0.8:
            return sp.Mul(*(term(depth - 1) for _ in range(rng.randint(2, 3))))
        if kind < 0.9:
            return sp.Pow(term(depth - 1), rng.choice((-2, -1, 2, 3)))
        return sp.cos(term(depth - 1))

    return [term(4) for _ in range(count)]


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("order", ["none", "canonical"])
def test_the_programs_cse_equals_sympys(seed, order):
    exprs = _random_exprs(seed)
    ours = _cse(exprs, (S.local(f"x{k}") for k in range(10**6)), order)
    theirs = sp.cse(exprs, symbols=(S.local(f"x{k}") for k in range(10**6)), order=order)
    assert ours[0] == theirs[0]
    assert ours[1] == theirs[1]
    assert any(ours[0]), "the expressions share nothing: the comparison would prove nothing"


def test_a_tie_of_signs_is_broken_as_sympy_breaks_it():
    """a − b and b − a (as many negative terms as positive): sympy writes one as −1 times the
    other, by sort keys; the program's cse makes the same choice, whichever comes first."""
    a, b, c = sp.symbols("a b c", real=True)
    for exprs in ([(a - b) * c, (b - a) * c**2, sp.sin(a - b)], [sp.sin(b - a), (a - b) / c, (b - a) * a]):
        gen = lambda: (S.local(f"x{k}") for k in range(100))  # noqa: E731
        assert _cse(exprs, gen(), "none") == tuple(sp.cse(exprs, symbols=gen(), order="none"))


def test_an_unevaluated_product_is_taken_as_sympy_takes_it():
    """A number times a sum written unevaluated (as the derivation can leave a parameter's
    expression) becomes, in sympy's cse, the sum it evaluates to; the program's cse agrees."""
    a, b, m = sp.symbols("a b m", real=True)
    loose = sp.Mul(sp.Rational(1, 60000), 24 * m + 5203, evaluate=False)
    exprs = [loose * a + b, loose * b - a, (m / 2500 + sp.Rational(5203, 60000)) * a * b, loose]
    gen = lambda: (S.local(f"x{k}") for k in range(100))  # noqa: E731
    assert _cse(exprs, gen(), "none") == tuple(sp.cse(exprs, symbols=gen(), order="none"))


def test_a_program_computes_its_outputs():
    """build_program's assignments, executed in order, give the outputs' values."""
    exprs = _random_exprs(99, 12)
    program = build_program([("y", exprs)], 0)
    values = {
        s: sp.Float(0.3 + 0.1 * k) for k, s in enumerate(sorted(set().union(*(e.free_symbols for e in exprs)), key=str))
    }
    env = dict(values)
    for sym, e in program.assignments:
        env[sym] = sp.sympify(e).xreplace(env)
    got = [complex(sp.sympify(e).xreplace(env).evalf()) for e in program.output("y")]
    want = [complex(e.xreplace(values).evalf()) for e in exprs]
    assert got == pytest.approx(want, rel=1e-12)
