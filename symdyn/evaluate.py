"""Numeric evaluation of sympy expressions by walking their trees (no lambdify, no exec).

Vectorised: every symbol may be bound to a numpy array of states, and the
straight-line program of the Newton–Euler temporaries is evaluated in order.
Shared subexpressions are evaluated once.
"""

from __future__ import annotations

from typing import Iterable, Mapping, Sequence

import numpy as np
import sympy as sp

__all__ = ["evaluate", "evaluate_matrix"]

_FUNCS = {
    sp.sin: np.sin,
    sp.cos: np.cos,
    sp.tan: np.tan,
    sp.sign: np.sign,
    sp.Abs: np.abs,
    sp.exp: np.exp,
    sp.log: np.log,
}


class _Evaluator:
    def __init__(self, values: Mapping[sp.Symbol, object]):
        self.values = {k: np.asarray(v, dtype=float) for k, v in values.items()}
        self.memo: dict[sp.Basic, np.ndarray] = {}

    def __call__(self, e: sp.Basic):
        hit = self.memo.get(e)
        if hit is not None:
            return hit
        value = self._eval(e)
        self.memo[e] = value
        return value

    def _eval(self, e: sp.Basic):
        if e.is_Symbol:
            try:
                return self.values[e]
            except KeyError:
                raise KeyError(f"no value for symbol {e}") from None
        if e.is_Number or e in (sp.pi, sp.E):
            return np.asarray(float(e))
        if e.is_Add:
            total = self(e.args[0])
            for a in e.args[1:]:
                total = total + self(a)
            return total
        if e.is_Mul:
            prod = self(e.args[0])
            for a in e.args[1:]:
                prod = prod * self(a)
            return prod
        if e.is_Pow:
            base, ex = self(e.args[0]), e.args[1]
            if ex.is_Integer:
                k = int(ex)
                if k >= 0:
                    return base**k
                return 1.0 / base ** (-k)
            if ex == sp.S.Half:
                return np.sqrt(base)
            return base ** self(ex)
        func = _FUNCS.get(e.func)
        if func is not None:
            return func(self(e.args[0]))
        raise TypeError(f"cannot evaluate {type(e).__name__}: {e}")


def evaluate(
    exprs: Iterable[sp.Expr],
    values: Mapping[sp.Symbol, object],
    temporaries: Sequence[tuple[sp.Symbol, sp.Expr]] = (),
) -> list[np.ndarray]:
    """Values of exprs with symbols bound to numbers or arrays (broadcast)."""
    ev = _Evaluator(values)
    for sym, definition in temporaries:
        ev.values[sym] = ev(definition)
    return [np.asarray(ev(sp.sympify(e)), dtype=float) for e in exprs]


def evaluate_matrix(m: sp.MatrixBase, values, temporaries=()) -> np.ndarray:
    """A sympy matrix evaluated to an array of shape (*state_shape, *m.shape).

    The state shape is the broadcast shape of all given values (e.g. (N,) for N states).
    """
    flat = evaluate(list(m), values, temporaries)
    shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()), *(v.shape for v in flat))
    if not flat:
        return np.zeros((*shape, *m.shape))
    arr = np.stack([np.broadcast_to(v, shape) for v in flat], axis=-1)
    return arr.reshape(*shape, *m.shape)
