"""The straight-line programs' common-subexpression elimination (symdyn.optimize._cse) is
sympy's cse, found faster: on expressions with every form it meets (negated sums and products,
ties between as many negative as positive terms, shared arguments of sums and products,
negative powers, functions, unevaluated products), both give the same locals and the same
reduced expressions."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import sympy as sp
from support.expressions import random_exprs

from symdyn import symbols as S
from symdyn.optimize import _cse, build_program


def _random_exprs(seed: int, count: int = 30) -> list[sp.Expr]:
    return random_exprs(seed, count, names="a b c d e f g")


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


@pytest.mark.parametrize("seed", range(8))
def test_renaming_a_programs_symbols_equals_xreplace(seed):
    """The programs rename their temporaries by re-sorting sums and products instead of
    rebuilding them; the result is xreplace's, argument order included."""
    from symdyn.optimize import _renamed_all

    exprs = _random_exprs(seed)
    xs = sorted(set().union(*(e.free_symbols for e in exprs)), key=str)
    rng = random.Random(seed)
    targets = [S.local(f"t{k}") for k in rng.sample(range(40), len(xs))]
    names = dict(zip(xs, targets))
    got = _renamed_all(exprs, names)
    want = [e.xreplace(names) for e in exprs]
    assert [(g, g.args, str(g)) for g in got] == [(w, w.args, str(w)) for w in want]
    assert got != exprs


def test_renaming_onto_a_symbol_already_there_merges_as_sympy_does():
    a, b = sp.symbols("a b", real=True)
    t = S.local("t")
    exprs = [a + t, a * t * b]
    assert _renamed_all_of(exprs, {a: t}) == [2 * t, t**2 * b]


def _renamed_all_of(exprs, names):
    from symdyn.optimize import _renamed_all

    return _renamed_all(exprs, names)


def test_a_tie_between_signs_is_decided_as_sympy_decides_it():
    """Sums with as many negative as positive terms, of every shape the programs hold (products
    with coefficients, powers, functions, constants, π): the shortcut of the program's cse
    takes −e exactly when sympy's sort keys do."""
    from symdyn.optimize import _tie_negates

    rng = random.Random(5)
    xs = sp.symbols("a b c d", real=True)
    pieces = [
        *xs,
        sp.sin(xs[0]),
        xs[1] ** 2,
        xs[2] * xs[3],
        sp.cos(xs[0] - xs[1]),
        sp.Rational(3, 2),
        sp.pi,
        sp.sqrt(2),
    ]
    seen = 0
    for _ in range(400):
        k = rng.choice((2, 4))
        terms = rng.sample(pieces, k)
        signs = [1] * (k // 2) + [-1] * (k // 2)
        rng.shuffle(signs)
        e = sp.Add(*(s * rng.choice((1, 2, sp.Rational(1, 3), 0.5)) * t for s, t in zip(signs, terms)))
        if not e.is_Add or 2 * sum(1 for a in e.args if a.could_extract_minus_sign()) != len(e.args):
            continue
        seen += 1
        assert _tie_negates(e) == bool(e.sort_key() < (-e).sort_key()), e
    assert seen > 100


def test_renaming_an_unevaluated_product_equals_xreplace():
    """A number times a sum held unevaluated is rebuilt when renamed, as xreplace rebuilds it
    (sympy then distributes the number)."""
    a, m = sp.symbols("a m", real=True)
    t = S.local("t")
    loose = sp.Mul(sp.Rational(1, 60000), 24 * m + 5203, evaluate=False)
    exprs = [loose * a, loose]
    got = _renamed_all_of(exprs, {m: t})
    want = [e.xreplace({m: t}) for e in exprs]
    assert [(g, g.args) for g in got] == [(w, w.args) for w in want]


def test_the_derivations_inertials_are_canonical():
    """The link inertials of a robot with runtime parameters are sympy's canonical forms:
    rebuilding them changes nothing (factor_terms had left (24 m4 + 5203)/60000 unevaluated,
    which a worker process's unpickling distributes)."""
    import symdyn
    from symdyn.canonical import canonical
    from symdyn.dynamics.inertials import base
    from symdyn.kinematics.frames import chain_of

    robot = symdyn.load_robot(Path(__file__).resolve().parents[1] / "robots" / "spatial_4dof.yaml")
    entries = [e for link in base(chain_of(robot)) for e in link.values()]
    rebuilt = lambda e: e if e.is_Atom else e.func(*(rebuilt(a) for a in e.args))  # noqa: E731
    assert any(not e.is_number for e in entries)
    assert all(sp.srepr(rebuilt(e)) == sp.srepr(e) for e in entries)
    loose = sp.Mul(sp.Rational(1, 60000), 24 * sp.Symbol("m") + 5203, evaluate=False)
    assert canonical(loose).is_Add


@pytest.mark.parametrize("seed", range(4))
def test_renaming_sines_and_cosines_equals_xreplace(seed):
    """The placeholders of a program's trigonometry replace whole sines and cosines; the result
    is xreplace's, argument order included."""
    exprs = _random_exprs(seed)
    atoms = sorted(set().union(*(e.atoms(sp.sin, sp.cos) for e in exprs)), key=sp.default_sort_key)
    names = {a: sp.Dummy("trig") for a in atoms}
    got = _renamed_all_of(exprs, names)
    want = [e.xreplace(names) for e in exprs]
    assert [(g, g.args, str(g)) for g in got] == [(w, w.args, str(w)) for w in want]
    assert len(atoms) >= 2


def test_a_tie_with_numeric_factors_is_decided_as_sympy_decides_it():
    """Terms alike but for a numeric factor that is not a number (√2 x and x, π x, cos(1) x):
    the first-term shortcut does not apply, and the choice is sympy's."""
    from symdyn.optimize import _tie_negates

    x, y = sp.symbols("x y", real=True)
    cases = [
        x - sp.sqrt(2) * x,
        x - sp.pi * x,
        x - x * sp.cos(1),
        sp.sqrt(2) * x / 2 - sp.sqrt(3) * x / 2,
        y * sp.sqrt(5) - 2 * x * y,
    ]
    for e in cases:
        assert _tie_negates(e) == bool(e.sort_key() < (-e).sort_key()), e


def test_renaming_inside_a_sum_that_holds_an_unevaluated_product_equals_xreplace():
    """A sum holding a number times a sum unevaluated (sympy's Add keeps it): renamed, the
    product distributes, and the sum flattens it as xreplace does."""
    a, m = sp.symbols("a m", real=True)
    t, u = S.local("t"), S.local("u")
    loose = sp.Mul(sp.Rational(1, 60000), 24 * m + 5203, evaluate=False)
    exprs = [a + loose, a * (a + loose)]
    names = {m: t, a: u}
    got = _renamed_all_of(exprs, names)
    want = [e.xreplace(names) for e in exprs]
    assert [(g, g.args, str(g)) for g in got] == [(w, w.args, str(w)) for w in want]
