"""sympy's canonical forms, built directly where sympy's constructors would do needless work.

Every expression of a derivation is in sympy's canonical form: what ``e.func(*e.args)`` gives
back unchanged (sums and products flattened, their arguments sorted by ``_args_sortkey`` with
the number first, like terms and like factors merged). The link inertials are made so
(:func:`canonical`), and sympy's arithmetic keeps it. On such expressions an operation that
merges nothing only has to re-sort: -e of a sum negates its terms, renaming symbols to new
distinct ones changes no term's or factor's identity. The helpers here do that and give
exactly what sympy's constructors give (tests compare them with sympy).
"""

from __future__ import annotations

import sympy as sp

try:
    from sympy.core.basic import _args_sortkey as SORT_KEY  # the order sympy's Add and Mul keep
except ImportError:  # pragma: no cover - another sympy layout: sympy's constructors throughout
    SORT_KEY = None


def canonical(e: sp.Expr) -> sp.Expr:
    """``e`` rebuilt bottom-up with sympy's evaluation, as unpickling rebuilds it.

    ``factor_terms`` writes a number times a sum unevaluated, ``(24 m + 5203)/60000``, which
    sympy would distribute, and two such terms can hide a cancellation. Every expression the
    recursions start from is canonical, so a derivation built in a worker process (whose
    inputs were pickled) equals the one built in place, and the programs' cse may rely on
    sympy's canonical order (:mod:`symdyn.optimize`)."""
    return _canonical(e, {})


def _canonical(e: sp.Expr, memo: dict) -> sp.Expr:
    if e.is_Atom:
        return e
    hit = memo.get(e)
    if hit is None:
        hit = memo[e] = e.func(*(_canonical(a, memo) for a in e.args))
    return hit


def negated(e: sp.Expr) -> sp.Expr:
    """``-e`` as sympy makes it. For a canonical commutative sum, its terms negated (sympy's
    ``Mul.__neg__``, which only changes the coefficient) and re-sorted, the number first:
    negation merges no terms, so sympy's ``Add`` (which ``-e`` goes through, by way of
    ``Mul(-1, e)``) would only sort them again."""
    if not e.is_Add or SORT_KEY is None or not e.is_commutative:
        return -e
    terms = [-a for a in e.args]
    numbers = [t for t in terms if t.is_Number]
    if numbers and (len(numbers) > 1 or not numbers[0].is_finite or terms[0] is not numbers[0]):
        return -e  # not the canonical form (a number first, at most one), or an infinity
    return resorted(e, terms)


def resorted(e: sp.Expr, args: list) -> sp.Expr:
    """``e.func(*args)`` for a canonical commutative sum or product whose arguments were renamed
    to new, distinct symbols (nothing merges): the arguments sorted as sympy's constructor sorts
    them, the number first."""
    numbers = [a for a in args if a.is_Number]
    rest = sorted((a for a in args if not a.is_Number), key=SORT_KEY)
    return e.func._from_args(numbers + rest, True)
