"""Operation counts on expression trees (never on printed strings).

The rules mirror exactly how :mod:`symdyn.codegen.printers` prints a tree
(see :func:`split_mul`), so the counts equal the operators in the emitted
code:

* an Add of k terms costs k−1 additions (a subtraction is an addition);
* a product prints as ``c*a*b/(d*e)``: one multiplication between each two
  numerator items, one between each two denominator items, one division;
  a coefficient of −1 is a unary minus (free), of 1 is dropped;
* an integer power x**k (k ≥ 2) prints as k−1 multiplications; x**½ is a
  ``sqrt`` call; other powers are ``pow`` calls;
* each function application is a call counted by name (sin, cos, sign, ...).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Iterable

import sympy as sp

__all__ = ["OpCount", "count_ops", "count_program", "split_mul", "negative_number", "power_kind", "craig_counts"]


@dataclass
class OpCount:
    """Multiplications, additions (subtractions included), divisions and calls by name."""

    mul: int = 0
    add: int = 0
    div: int = 0
    calls: Counter = field(default_factory=Counter)

    def __iadd__(self, other: "OpCount") -> "OpCount":
        self.mul += other.mul
        self.add += other.add
        self.div += other.div
        self.calls.update(other.calls)
        return self

    def as_dict(self) -> dict:
        return {"mul": self.mul, "add": self.add, "div": self.div, "calls": dict(sorted(self.calls.items()))}


def split_mul(expr: sp.Mul) -> tuple[bool, sp.Expr | None, list[sp.Expr], list[sp.Expr]]:
    """(negative, coefficient or None, numerator factors, denominator factors) of a product.

    Denominator factors are returned with positive exponents.
    """
    coeff, factors = expr.as_coeff_mul()
    negative = negative_number(coeff)
    coeff = -coeff if negative else coeff
    num: list[sp.Expr] = []
    den: list[sp.Expr] = []
    for f in factors:
        if f.is_Pow and f.exp.is_Rational and f.exp.p < 0:
            den.append(f.base if f.exp is sp.S.NegativeOne else sp.Pow(f.base, -f.exp, evaluate=False))
        else:
            num.append(f)
    return negative, (None if coeff is sp.S.One else coeff), num, den


def negative_number(c: sp.Expr) -> bool:
    """``c < 0`` for a number (a product's coefficient), read from its value: sympy's
    assumption system would deduce every fact of each new number first."""
    if c.is_Rational:
        return c.p < 0
    if c.is_Float:
        return float(c) < 0
    return bool(c.is_negative)


def power_kind(expr: sp.Pow) -> str:
    """How a power prints: 'mul' (x*x*...), 'recip' (1/(...)), 'sqrt', 'rsqrt' or 'pow'."""
    e = expr.exp
    if e.is_Rational:  # an Integer too
        if e.is_Integer and e.p >= 2:
            return "mul"
        if e.p < 0:
            return "recip"
    if e == sp.S.Half:
        return "sqrt"
    return "pow"


def count_ops(expr: sp.Expr) -> OpCount:
    """Operations needed to evaluate one expression as the printers print it."""
    c = OpCount()
    _count(sp.sympify(expr), c)
    return c


def _count(e: sp.Expr, c: OpCount) -> None:
    if e.is_Atom:
        return
    if e.is_Add:
        c.add += len(e.args) - 1
        for a in e.args:
            _count(a, c)
        return
    if e.is_Mul:
        _, coeff, num, den = split_mul(e)
        items = ([coeff] if coeff is not None else []) + num
        if items:
            c.mul += len(items) - 1
        for a in num:
            _count(a, c)
        if den:
            c.div += 1
            c.mul += len(den) - 1
            for a in den:
                _count(a, c)
        return
    if e.is_Pow:
        kind = power_kind(e)
        if kind == "mul":  # printed as base*base*...: the base's own cost is paid each time
            k = int(e.exp)
            c.mul += k - 1
            for _ in range(k):
                _count(e.base, c)
        elif kind == "recip":
            c.div += 1
            _count(sp.Pow(e.base, -e.exp, evaluate=False) if e.exp != -1 else e.base, c)
        elif kind == "sqrt":
            c.calls["sqrt"] += 1
            _count(e.base, c)
        else:
            c.calls["pow"] += 1
            _count(e.base, c)
        return
    if isinstance(e, sp.Function):
        c.calls[_function_name(e)] += 1
        for a in e.args:
            _count(a, c)
        return
    raise TypeError(f"cannot count operations of {type(e).__name__}")


def _function_name(e: sp.Function) -> str:
    return {"Abs": "fabs"}.get(type(e).__name__, type(e).__name__)


def count_program(exprs: Iterable[sp.Expr]) -> OpCount:
    """Total over the assignments and outputs of a straight-line program."""
    total = OpCount()
    for e in exprs:
        total += count_ops(e)
    return total


def craig_counts(n: int) -> tuple[int, int]:
    """Table 6.13 context: the general iterative Newton–Euler costs 126n − 99 mul and 106n − 92 add."""
    return 126 * n - 99, 106 * n - 92
