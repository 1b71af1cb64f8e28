"""Named temporaries for recursion intermediates (as SymPyBotics and SYMORO keep them).

The Newton–Euler recursion is run on expressions in which every non-trivial
intermediate is replaced by a symbol ``_t<k>`` whose definition is recorded in
order. Nothing is expanded into sums of products, so derivation stays linear
in the number of links; identical intermediates share one temporary.
"""

from __future__ import annotations

import sympy as sp

from ..canonical import negated

__all__ = ["Temporaries", "is_cheap", "derivative"]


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
        self._position: dict[sp.Symbol, int] = {}

    @classmethod
    def restored(cls, definitions, prefix: str = "_t") -> "Temporaries":
        """A pool holding the straight-line program ``definitions`` (as left by another pool, e.g.
        :attr:`symdyn.result.Dynamics.temporaries`), to extend with new temporaries named
        ``<prefix><k>``: pick a prefix the program does not use, so that the names never clash."""
        pool = cls(prefix)
        for sym, expr in definitions:
            if sym in pool.index:
                raise ValueError(f"temporary {sym} is defined twice")
            pool.definitions.append((sym, expr))
            pool.index[sym] = expr
            pool._by_expr.setdefault(expr, sym)
        return pool

    def __len__(self) -> int:
        return len(self.definitions)

    def __call__(self, expr: sp.Expr) -> sp.Expr:
        """expr itself when cheap, otherwise a (possibly shared) temporary for it."""
        expr = sp.sympify(expr)
        if is_cheap(expr):
            return expr
        neg = negated(expr)
        if neg in self._by_expr:  # -x reuses x's temporary
            return -self._by_expr[neg]
        sym = self._by_expr.get(expr)
        if sym is None:
            sym = sp.Symbol(f"{self.prefix}{len(self.definitions)}", real=True)
            self.definitions.append((sym, expr))
            self._by_expr[expr] = sym
            self.index[sym] = expr
        return sym

    def position(self, sym: sp.Symbol) -> int:
        """Where ``sym`` is defined in the program (its index in :attr:`definitions`)."""
        if len(self._position) < len(self.definitions):
            for k in range(len(self._position), len(self.definitions)):
                self._position[self.definitions[k][0]] = k
        return self._position[sym]

    def alias(self, sym: sp.Symbol, expr: sp.Expr) -> sp.Symbol:
        """Record ``sym`` as a temporary standing for ``expr`` even when expr is cheap (an input
        of a recursion, such as Θ̇/2, that is differentiated with respect to as a variable of its
        own: :func:`derivative` treats ``sym`` as independent of everything but itself)."""
        expr = sp.sympify(expr)
        if sym in self.index:  # defined once: the same again is that temporary, anything else a clash
            if self.index[sym] != expr:
                raise ValueError(f"temporary {sym} is already defined as {self.index[sym]}")
            return sym
        self.definitions.append((sym, expr))
        self.index[sym] = expr
        return sym

    def vector(self, v: sp.MatrixBase, label: tuple | None = None) -> sp.Matrix:
        """Each entry of ``v`` through the pool, as a column. label: what the recursion's
        equations call this quantity, e.g. ("w", i) for ^{i}ω_i; the program ignores it and a
        pool that writes the equations (:class:`symdyn.latex.recursive.Equations`) names it."""
        return sp.Matrix([self(e) for e in v])

    def quantity(self, expr: sp.Expr, label: tuple) -> sp.Expr:
        """A scalar the equations name (the composite mass μ_i) but the program keeps as it is."""
        return sp.sympify(expr)

    def full(self, expr: sp.Expr) -> sp.Expr:
        """expr with every temporary replaced by its definition, recursively (no expansion)."""
        if len(self._full) < len(self.definitions):
            for sym, definition in self.definitions[len(self._full) :]:
                self._full[sym] = definition.xreplace(self._full)
        return sp.sympify(expr).xreplace(self._full)


def derivative(pool: Temporaries, expr: sp.Expr, x: sp.Symbol, cache: dict, seeds: dict | None = None) -> sp.Expr:
    """∂expr/∂x through the pool's temporaries (forward mode, the chain rule on the straight-line
    program): each temporary's derivative is itself a pooled temporary, computed once (``cache``
    maps (temporary, x) to it) and in the order of the program, so that the new temporaries come
    in the same order on every run and no recursion deepens with the program.

    seeds: symbols that depend on x, with their derivatives (a directional derivative: x a time,
    seeds {q_j: q̇_j} gives d/dt along the rates); use one ``cache`` per x and seeds."""
    expr = sp.sympify(expr)
    needed, stack = set(), [s for s in expr.free_symbols if s != x and s in pool.index]
    while stack:
        s = stack.pop()
        if s in needed or (s, x) in cache:
            continue
        needed.add(s)
        stack.extend(a for a in pool.index[s].free_symbols if a != x and a in pool.index)
    for s in sorted(needed, key=pool.position):
        cache[(s, x)] = pool(_chain_rule(pool, pool.index[s], x, cache, seeds))
    return _chain_rule(pool, expr, x, cache, seeds)


def _chain_rule(pool: Temporaries, expr: sp.Expr, x: sp.Symbol, cache: dict, seeds: dict | None = None) -> sp.Expr:
    """Σ_s ∂expr/∂s · ds/dx over expr's symbols, with the temporaries' ds/dx already in
    ``cache``: the sum and product rules on the tree (a temporary's definition is a short sum of
    products), sympy's diff only inside functions."""

    def d(e):
        if e.is_Symbol:
            if e == x:
                return sp.S.One
            if seeds and e in seeds:
                return seeds[e]
            return cache[(e, x)] if e in pool.index else sp.S.Zero
        if e.is_Number:  # a subtree without the variables falls through to zero below
            return sp.S.Zero
        if e.is_Add:
            return sp.Add(*[d(a) for a in e.args])
        if e.is_Mul:
            args = e.args
            terms = []
            for k, a in enumerate(args):
                da = d(a)
                if da is not sp.S.Zero:
                    terms.append(sp.Mul(*args[:k], da, *args[k + 1 :]))
            return sp.Add(*terms)
        if e.is_Pow and e.exp.is_Integer:
            db = d(e.base)
            return sp.S.Zero if db is sp.S.Zero else e.exp * e.base ** (e.exp - 1) * db
        total = sp.S.Zero  # functions (sin, cos of joint angles, sign, ...), other powers
        for s in sorted(e.free_symbols, key=str):
            ds = d(s)
            if ds is not sp.S.Zero:
                total += sp.diff(e, s) * ds
        return total

    return d(sp.sympify(expr))
