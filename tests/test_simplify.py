"""symdyn.simplify.equal: exact zero tests, and numeric identities at rounding level."""

from __future__ import annotations

import sympy as sp

from symdyn.simplify import equal, is_zero

q1, q2, qdd1 = sp.symbols("q1 q2 qdd1", real=True)


def test_an_exact_identity_is_shown_exactly():
    a = sp.sin(q1) * sp.cos(q2) + sp.cos(q1) * sp.sin(q2)
    result = equal(a, sp.sin(q1 + q2))
    assert result and result.exact and result.residual == 0.0


def test_a_folded_constant_against_an_exact_cosine_is_equal_at_rounding_level():
    """392 cos(3/5) written as a 30-digit float on one side (the derivation folds such constants)
    and exactly on the other: no exact test proves it, the numeric one does."""
    folded = sp.Float(sp.N(392 * sp.cos(sp.Rational(3, 5)), 30), 30)
    a = folded * qdd1 + sp.Rational(7, 40) * sp.sin(q2)
    b = 392 * sp.cos(sp.Rational(3, 5)) * qdd1 + sp.Rational(7, 40) * sp.sin(q2)
    assert not is_zero(a - b)
    result = equal(a, b)
    assert result and not result.exact and result.residual < 1e-28 and result.bound == 1e-26


def test_sums_of_angles_with_constants_are_split_before_the_comparison():
    """cos(q2 + 3/10) on one side, cos(q2) cos(3/10) - sin(q2) sin(3/10) with the constants folded
    on the other."""
    c, s = (sp.Float(sp.N(f(sp.Rational(3, 10)), 30), 30) for f in (sp.cos, sp.sin))
    assert equal(sp.cos(q2 + sp.Rational(3, 10)) * qdd1, (c * sp.cos(q2) - s * sp.sin(q2)) * qdd1)


def test_a_real_difference_is_found_even_far_below_the_size_of_the_terms():
    """A difference of 1e-20 relative is far above the rounding of 30-digit numbers (1e-26): not equal."""
    a = 392 * sp.cos(sp.Rational(3, 5)) * qdd1 + sp.cos(q1)
    b = sp.Float(sp.N(392 * sp.cos(sp.Rational(3, 5)), 30), 30) * (1 + sp.Rational(1, 10**20)) * qdd1 + sp.cos(q1)
    result = equal(a, b)
    assert not result and 1e-21 < result.residual < 1e-19
    assert not equal(a, a + sp.sin(q1) / 10**6)


def test_a_small_genuine_term_beside_a_large_one_is_found():
    """Each coefficient is held to its own rounding level: a term 1e-12 the size of the largest,
    present on one side only, is a difference even with 15-digit numbers (the largest coefficient
    alone used to set the scale, which hid it)."""
    x, y = sp.symbols("x y")
    assert not equal(sp.Float(1e9, 15) * x + sp.Float(1e-3, 15) * y, sp.Float(1e9, 15) * x)
    assert not equal(sp.Float("0.5", 3) * x, x)  # a 3-digit number does not make 0.5 equal to 1
