"""Numeric helpers of the checks: the comparison of outputs (:func:`relative_error`), the
finite-difference Jacobian, the singularity tests the generated code applies, and the error
raised when the two formulations disagree. No symbolic engine and no compiler here."""

from __future__ import annotations

import numpy as np

from ..errors import SymdynError

__all__ = ["relative_error", "central_jacobian", "singular_jacobian", "singular_matrix", "MethodsDiffer"]


def singular_jacobian(J) -> bool:
    """The generated code's test: |det J| below SINGULAR_TOL (|J|_F / sqrt n)^n."""
    from ..codegen.render import SINGULAR_TOL

    J = np.asarray(J, float)
    n = J.shape[0]
    return not abs(np.linalg.det(J)) >= SINGULAR_TOL * (np.linalg.norm(J) / np.sqrt(n)) ** n


def relative_error(got, ref, terms=0.0) -> float:
    """max over entries of |got − ref| / max(1, max |ref|, the entry's terms), NaN-aware (NaN where
    ref is NaN is agreement).

    ``terms``: the size of the terms that make up each entry (:class:`TermScales`: an array of one
    state's output shape, broadcast over the states, or a number), so that an entry that cancels
    to about 0 (G of a vertical joint, cos(pi/2) times 1e9 kg) is judged against the rounding of
    its terms, not against its own size."""
    got, ref = np.asarray(got, float), np.asarray(ref, float)
    both_nan = np.isnan(got) & np.isnan(ref)
    diff = np.where(both_nan, 0.0, np.abs(got - ref))
    if np.any(np.isnan(diff)):
        return float("inf")
    scale = max(1.0, float(np.max(np.abs(np.where(np.isnan(ref), 0.0, ref)), initial=0.0)))
    terms = np.asarray(terms, float)
    if terms.ndim and ref.ndim and terms.shape != ref.shape[1:]:
        terms = np.asarray(float(terms.max(initial=0.0)))  # shapes differ: the largest, for every entry
    if not diff.size:
        return 0.0
    return float(np.max(diff / np.maximum(scale, terms)))


def central_jacobian(f, x: np.ndarray, h: float = 1e-3, kinks: np.ndarray | None = None) -> np.ndarray:
    """∂f/∂x (m × n) by the fourth-order central difference
    (f(x − 2h) − 8 f(x − h) + 8 f(x + h) − f(x + 2h)) / 12h per column: truncation O(h⁴),
    about 1e-12 relative with h = 1e-3 on the dynamics' smooth trigonometric terms. ``kinks``:
    where column j's function has a kink at 0 (Coulomb friction's sgn of the rates), the step
    stays within a quarter of |kinks_j| so that the stencil never crosses it."""
    x = np.asarray(x, float)
    cols = []
    for j in range(len(x)):
        hj = h if kinks is None else min(h, abs(float(kinks[j])) / 4) or h
        e = np.zeros_like(x)
        e[j] = hj
        cols.append((f(x - 2 * e) - 8 * f(x - e) + 8 * f(x + e) - f(x + 2 * e)) / (12 * hj))
    return np.column_stack(cols)


def singular_matrix(M: np.ndarray) -> bool:
    """M is singular: its smallest eigenvalue is at most 1e-10 of the largest in size (a massless
    tip link, a point mass on its own axis), where forward dynamics has no answer. A matrix that
    is not finite is left to the comparison (False)."""
    if not np.all(np.isfinite(M)):
        return False
    eig = np.linalg.eigvalsh((M + M.T) / 2)
    return not eig.min() > 1e-10 * max(float(np.abs(eig).max()), 1e-300)


class MethodsDiffer(SymdynError):
    """Newton–Euler and Lagrange give different dynamics (a defect of symdyn: please report it)."""
