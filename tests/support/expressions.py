"""Random sympy expressions for the tests of symdyn's own constructions of sympy's forms
(symdyn.canonical, the programs' cse in symdyn.optimize): sums with numeric coefficients,
products, integer powers and cosines over a few symbols, sines and numbers."""

from __future__ import annotations

import random
from collections.abc import Sequence

import sympy as sp

__all__ = ["random_exprs"]


def random_exprs(
    seed: int,
    count: int,
    *,
    names: str,
    extra: Sequence[sp.Expr] = (),
    coefficients: Sequence = (1, -1, 2, -3),
    terms: tuple[int, int] = (2, 4),
    sums: float = 0.4,
) -> list[sp.Expr]:
    """``count`` expressions of depth at most 4 over the symbols ``names`` (real), sin of the
    first, cos of the second plus the third, 3/7, -0.25 and the ``extra`` atoms: a node is a sum
    of ``terms`` terms times one of the ``coefficients`` with probability ``sums``, else a
    product, an integer power or a cosine."""
    rng = random.Random(seed)
    xs = sp.symbols(names, real=True)
    atoms = [*xs, sp.sin(xs[0]), sp.cos(xs[1] + xs[2]), sp.Rational(3, 7), sp.Float(-0.25), *extra]

    def term(depth: int) -> sp.Expr:
        if depth == 0 or rng.random() < 0.3:
            return rng.choice(atoms)
        kind = rng.random()
        if kind < sums:
            return sp.Add(*(rng.choice(coefficients) * term(depth - 1) for _ in range(rng.randint(*terms))))
        if kind < 0.8:
            return sp.Mul(*(term(depth - 1) for _ in range(rng.randint(2, 3))))
        if kind < 0.9:
            return sp.Pow(term(depth - 1), rng.choice((-2, -1, 2, 3)))
        return sp.cos(term(depth - 1))

    return [term(4) for _ in range(count)]
