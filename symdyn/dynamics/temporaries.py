"""Named temporaries for recursion intermediates (as SymPyBotics and SYMORO keep them).

The Newton–Euler recursion is run on expressions in which every non-trivial
intermediate is replaced by a symbol ``_t<k>`` whose definition is recorded in
order. Nothing is expanded into sums of products, so derivation stays linear
in the number of links; identical intermediates share one temporary.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["Temporaries", "is_cheap"]


def is_cheap(expr: sp.Expr) -> bool:
    """Atoms, k*atom and sin/cos of a joint angle stay inline."""
    if expr.is_Atom:
        return True
    if expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number and expr.args[1].is_Atom:
        return True
    if isinstance(expr, (sp.sin, sp.cos)):
        arg = expr.args[0]
        return arg.is_Atom or (arg.is_Add and all(a.is_Atom for a in arg.args))
    if expr.is_Mul and len(expr.args) == 2 and expr.args[0].is_Number:
        return is_cheap(expr.args[1])
    return False


class Temporaries:
    """An ordered pool of temporaries ``(symbol, definition)``.

    Definitions refer only to earlier temporaries, so the list is a valid
    straight-line program.
    """

    def __init__(self, prefix: str = "_t"):
        self.prefix = prefix
        self.definitions: list[tuple[sp.Symbol, sp.Expr]] = []
        self._by_expr: dict[sp.Expr, sp.Symbol] = {}
        self.index: dict[sp.Symbol, sp.Expr] = {}  # symbol -> definition
        self._full: dict[sp.Symbol, sp.Expr] = {}

    def __len__(self) -> int:
        return len(self.definitions)

    def __call__(self, expr: sp.Expr) -> sp.Expr:
        """expr itself when cheap, otherwise a (possibly shared) temporary for it."""
        expr = sp.sympify(expr)
        if is_cheap(expr):
            return expr
        neg = -expr
        if neg in self._by_expr:  # -x reuses x's temporary
            return -self._by_expr[neg]
        sym = self._by_expr.get(expr)
        if sym is None:
            sym = sp.Symbol(f"{self.prefix}{len(self.definitions)}", real=True)
            self.definitions.append((sym, expr))
            self._by_expr[expr] = sym
            self.index[sym] = expr
        return sym

    def vector(self, v: sp.MatrixBase) -> sp.Matrix:
        return sp.Matrix([self(e) for e in v])

    def full(self, expr: sp.Expr) -> sp.Expr:
        """expr with every temporary replaced by its definition, recursively (no expansion)."""
        if len(self._full) < len(self.definitions):
            for sym, definition in self.definitions[len(self._full):]:
                self._full[sym] = definition.xreplace(self._full)
        return sp.sympify(expr).xreplace(self._full)
