"""Canonical forms for closed-form dynamics.

``canonical`` expands an expression and rewrites every product and power of
sines and cosines as sines and cosines of sums (product-to-sum), so that
sin(q1)cos(q2) + cos(q1)sin(q2) becomes sin(q1 + q2): the collected form of
the textbook (s12, c12, ...). The form is unique for trigonometric
polynomials, so two expressions are equal exactly when the canonical form of
their difference is 0. It is applied only below a size bound; larger
expressions are left as nested temporaries (never ``simplify()`` on them).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
from mpmath.libmp import prec_to_dps
from sympy.simplify.fu import TR8

__all__ = [
    "canonical",
    "rational_canonical",
    "textbook_rational",
    "tidy",
    "is_zero",
    "equal",
    "Equality",
    "size",
    "TIDY_LIMIT",
]

#: expressions with more operations than this are not canonicalised
TIDY_LIMIT = 400
#: expressions whose full expansion would have more terms than this are not canonicalised
EXPANSION_LIMIT = 20000
#: expressions whose expansion has more terms than this are not canonicalised (the product-to-sum
#: rewriting takes seconds to minutes on a hundred dense terms of a tilted URDF arm; the textbook's
#: arms have at most 40)
TIDY_TERMS = 64
#: sums with more terms than this are not rewritten further into the textbook's form
TEXTBOOK_TERMS = 16
#: larger rational expressions are left as they are
TEXTBOOK_OPS = 600


def size(expr: sp.Expr) -> int:
    """Number of operations in the expression tree."""
    return int(sp.count_ops(expr, visual=False))


def canonical(expr: sp.Expr) -> sp.Expr:
    """Expanded, product-to-sum form of a trigonometric polynomial (rational functions: numerator and denominator)."""
    expr = sp.sympify(expr)
    if expr.is_Atom:
        return expr
    num, den = sp.fraction(sp.together(expr))
    num = _poly_canonical(num)
    if den == 1:
        return num
    den = _poly_canonical(den)
    return sp.cancel(num / den) if num != 0 else sp.S.Zero


def _poly_canonical(expr: sp.Expr) -> sp.Expr:
    expr = sp.expand(expr)
    if expr.has(sp.sin, sp.cos):
        expr = sp.expand(TR8(expr))
    return expr


def expansion_terms(expr: sp.Expr) -> float:
    """An upper bound of the number of terms of expand(expr), computed without expanding."""
    from math import comb

    if expr.is_Atom:
        return 1
    if expr.is_Add:
        return sum(expansion_terms(a) for a in expr.args)
    if expr.is_Mul:
        total = 1.0
        for a in expr.args:
            total *= expansion_terms(a)
        return total
    if expr.is_Pow and expr.exp.is_Integer and expr.exp > 0:
        m = expansion_terms(expr.base)
        return float(comb(int(min(m, 10**6)) + int(expr.exp) - 1, int(expr.exp)))
    if isinstance(expr, (sp.sin, sp.cos)):
        return 2  # product-to-sum can double terms
    return 1


def tidy(expr: sp.Expr, limit: int = TIDY_LIMIT) -> sp.Expr:
    """canonical(expr) when it is small enough (size and expansion bounded), else expr unchanged."""
    expr = sp.sympify(expr)
    if expr.is_Atom:
        return expr
    if size(expr) > limit or expansion_terms(expr) > EXPANSION_LIMIT:
        return expr
    num, _ = sp.fraction(sp.together(expr))
    if len(sp.Add.make_args(sp.expand(num))) > TIDY_TERMS:
        return expr
    return canonical(expr)


def is_zero(expr: sp.Expr) -> bool:
    """Exact zero test for trigonometric rational expressions."""
    num, _ = sp.fraction(sp.together(sp.sympify(expr)))
    return _poly_canonical(num) == 0


@dataclass(frozen=True)
class Equality:
    """The outcome of :func:`equal`. ``equal``: the two expressions are the same function;
    ``exact``: shown by the exact canonical form (else at rounding level: the largest
    coefficient of the difference relative to the largest of either side, ``residual``, is
    below ``bound``, the rounding level of the numbers they are written with)."""

    equal: bool
    exact: bool
    residual: float = 0.0
    bound: float = 0.0

    def __bool__(self) -> bool:
        return self.equal


#: digits of the closed numbers (cos(3/5), sqrt(2)) when they are evaluated for :func:`equal`
EVAL_DIGITS = 60


def equal(a: sp.Expr, b: sp.Expr) -> Equality:
    """Whether trigonometric rational expressions ``a`` and ``b`` are the same function.

    First exactly (:func:`is_zero` of the difference). A numeric identity such as
    392 cos(3/5) = 323.5315610445938925184533795904 (a 30-digit constant folded by the
    derivation against an exact cosine of the other side) is beyond that test: then both sides
    are brought to one normal form with every closed number evaluated to EVAL_DIGITS digits
    (sines and cosines of x + c split into those of x and of c, products of sines and cosines
    rewritten as sums), and their coefficients, monomial by monomial, must agree to the
    rounding level of the least precise number written in either side: 10^(4 - digits) of the
    coefficients' own size, plus 10^(2 - digits) of the largest coefficient for what rounding
    leaves of terms that cancel. ``residual``: the largest difference relative to the largest
    coefficient."""
    a, b = sp.sympify(a), sp.sympify(b)
    if is_zero(a - b):
        return Equality(True, True)
    na, da = sp.fraction(sp.together(a))
    nb, db = sp.fraction(sp.together(b))
    left, right = _numeric_form(na * db), _numeric_form(nb * da)
    # the least precise number written: a double's 15 digits at the least (a Float of 3 digits still holds a double)
    digits = max(15, min([EVAL_DIGITS] + [prec_to_dps(f._prec) for e in (a, b) for f in e.atoms(sp.Float)]))
    bound = 10.0 ** (4 - digits)
    noise = 100 * 10.0**-digits  # what rounding can leave of a coefficient that cancels, per unit of the largest
    scale = max([abs(float(c)) for c in (*left.values(), *right.values())], default=0.0)
    if scale == 0:
        return Equality(True, False, 0.0, bound)
    same, worst = True, 0.0
    for k in set(left) | set(right):
        x, y = float(left.get(k, 0)), float(right.get(k, 0))
        diff = abs(float(left.get(k, 0) - right.get(k, 0)))  # the difference in the high precision, then a double
        worst = max(worst, diff / scale)
        if diff > bound * (abs(x) + abs(y)) + noise * scale:  # each coefficient to its own rounding level
            same = False
    return Equality(same, False, worst, bound)


def _numeric_form(p: sp.Expr) -> dict[sp.Expr, sp.Float]:
    """{monomial: coefficient} of polynomial ``p`` of sines, cosines and symbols, with every
    closed number a Float of EVAL_DIGITS digits (the monomials hold no number)."""
    p = sp.expand(p)
    shifted = {
        f: sp.expand_trig(f)
        for f in p.atoms(sp.sin, sp.cos)
        if f.free_symbols and any(t.is_number for t in sp.Add.make_args(f.args[0]))
    }  # sin(x + c) = sin x cos c + cos x sin c
    p = sp.expand(p.xreplace(shifted)) if shifted else p
    closed = {
        f: sp.Float(f.evalf(EVAL_DIGITS), EVAL_DIGITS)
        for f in p.atoms(sp.Function, sp.Pow, sp.NumberSymbol)
        if f.is_number and not f.is_Rational
    }
    p = _poly_canonical(p.xreplace(closed)) if closed else _poly_canonical(p)
    out: dict[sp.Expr, sp.Float] = {}
    for term in sp.Add.make_args(p):
        coeff, rest = term.as_coeff_Mul()
        out[rest] = out.get(rest, 0) + sp.Float(coeff, EVAL_DIGITS)
    return out


def _trig_atoms(expr: sp.Expr) -> list[sp.Expr]:
    """Arguments of the sines and cosines of expr, sorted for determinism."""
    args = {f.args[0] for f in expr.atoms(sp.sin, sp.cos)}
    return sorted(args, key=sp.default_sort_key)


def rational_canonical(expr: sp.Expr, eliminate: str = "c") -> sp.Expr:
    """Canonical form of a rational function of sines and cosines (Cartesian terms).

    Sines and cosines of sums are expanded into those of single angles, which
    become polynomial variables s, c reduced modulo s² + c² = 1 (so c appears
    at most linearly); numerator and denominator are then cancelled. The
    result is a quotient of reduced polynomials in s_i, c_i, e.g.
    (−m1 l1² c2 − m2 l1 l2 s2²)/s2. ``eliminate`` says which of c² ("c") or s² ("s") is
    rewritten.
    """
    expr = sp.sympify(expr)
    if expr.is_Atom:
        return expr
    expr = sp.expand_trig(expr)
    angles = _trig_atoms(expr)
    if not angles:
        return sp.cancel(sp.together(expr))
    s_syms = [sp.Dummy(f"s{k}") for k in range(len(angles))]
    c_syms = [sp.Dummy(f"c{k}") for k in range(len(angles))]
    to_poly = {}
    for a, s, c in zip(angles, s_syms, c_syms):
        to_poly[sp.sin(a)] = s
        to_poly[sp.cos(a)] = c
    back = {v: k for k, v in to_poly.items()}
    e = expr.xreplace(to_poly)
    num, den = sp.fraction(sp.together(e))
    gens = [*c_syms, *s_syms] if eliminate == "c" else [*s_syms, *c_syms]
    ideal = [c**2 + s**2 - 1 for s, c in zip(s_syms, c_syms)]

    def reduce(p):
        p = sp.expand(p)
        if p == 0:
            return p
        return sp.reduced(p, ideal, *gens, order="lex")[1]

    num, den = reduce(num), reduce(den)
    if num == 0:
        return sp.S.Zero
    q = sp.cancel(num / den)
    num, den = sp.fraction(q)
    num, den = reduce(num), reduce(den)
    return (sp.expand(num) / sp.expand(den)).xreplace(back)


def textbook_rational(expr: sp.Expr) -> sp.Expr:
    """A rational trigonometric expression written as the book writes Cartesian terms (6.103):
    the canonical quotient split into its terms, each cancelled, and products of sines and
    cosines recombined into sines and cosines of sums, e.g. m1 g c1/s2 + m2 g s12."""
    from sympy.simplify.fu import TR10i

    if size(expr) > TEXTBOOK_OPS or expansion_terms(expr) > EXPANSION_LIMIT:
        return expr
    best = None
    for eliminate in ("c", "s"):
        num, den = sp.fraction(rational_canonical(expr, eliminate))
        numerators = [num] if len(sp.Add.make_args(num)) > TEXTBOOK_TERMS else [num, _poly_canonical(num)]
        for numerator in numerators:
            candidate = sp.Add(*(sp.cancel(t / den) for t in sp.Add.make_args(sp.expand(numerator))))
            cost = size(candidate)
            if best is None or cost < best[0]:
                best = (cost, candidate)
    result = best[1]
    if len(sp.Add.make_args(result)) <= TEXTBOOK_TERMS:  # recombine s1 c2 + c1 s2 into s12 (small sums only)
        combined = TR10i(result)
        if size(combined) <= best[0]:
            result = combined
    return result
