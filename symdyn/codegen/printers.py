"""The arithmetic every expression printer shares (expressions only; templates own the layout).

Each backend's printer (``backends/<target>/printer.py`` or its package) subclasses
:class:`_Arithmetic` and a sympy printer; all print arithmetic by the same rules as
:mod:`symdyn.cost` counts it:
sums as ``a + b - c``, products as ``c*a*b/(d*e)``, integer powers as
repeated products (no ``pow`` for integer exponents), numbers as
round-trip float literals. Symbols print through a name map (joint
variables, parameters, temporaries).
"""

from __future__ import annotations

from typing import Callable, Mapping

import sympy as sp

from ..cost import negative_number, power_kind, split_mul

__all__ = ["literal", "ConstantOutOfRange", "Arithmetic"]


class ConstantOutOfRange(ValueError):
    """A folded constant of the generated code is not a finite double."""


def literal(x: sp.Expr) -> str:
    """Shortest round-trip decimal literal of a real number, always with a point or exponent."""
    try:
        text = repr(float(x))
    except OverflowError:
        text = "inf"
    if "inf" in text or "nan" in text:
        shown = str(x) if len(str(x)) <= 30 else f"about 1e{len(str(abs(sp.Integer(sp.floor(abs(x)))))) - 1}"
        raise ConstantOutOfRange(
            f"a constant of the generated code ({shown}) is beyond double precision range: "
            "check the magnitudes in the description"
        )
    return text


#: (printer class, expression class) -> the printing method sympy's dispatch would choose
_METHODS: dict[tuple[type, type], Callable] = {}


def _method_of(printer, expr) -> Callable | None:
    """The unbound ``_print_<Class>`` method sympy's :meth:`Printer._print` picks for ``expr``,
    or None when that choice may depend on more than the class (an object that prints itself,
    an undefined function, or the empty printer)."""
    from sympy.core.function import AppliedUndef, UndefinedFunction

    cls = type(expr)
    if (printer.printmethod and hasattr(cls, printer.printmethod)) or isinstance(expr, type):
        return None
    mro = cls.__mro__
    if AppliedUndef in mro or UndefinedFunction in mro:
        return None
    if sp.Function in mro:  # as sympy: a renamed subclass of a known function is not printed as it
        i = mro.index(sp.Function)
        mro = tuple(c for c in mro[:i] if c.__name__ == mro[0].__name__ or c.__name__.endswith("Base")) + mro[i:]
    for c in mro:
        method = getattr(type(printer), "_print_" + c.__name__, None)
        if method is not None:
            return method
    return None


class _Arithmetic:
    """Printing rules shared by the printers of every backend (a mixin before the sympy printer)."""

    names: Mapping[sp.Symbol, str]

    def _call(self, name: str, arg: str) -> str:  # pragma: no cover - overridden
        raise NotImplementedError

    def _literal(self, x) -> str:
        """A number of the generated code (the C printer gives it the scalar type)."""
        return literal(x)

    # -- dispatch -------------------------------------------------------------------
    def doprint(self, expr, assign_to=None):
        """The expression's text: sympy's ``doprint`` without its per-call rewrite of the whole
        tree (``re`` of ``UnevaluatedExpr``, which symdyn's expressions never hold) and
        bookkeeping; anything it would report (an unsupported node, a named constant, an
        assignment) goes through sympy's own path."""
        if assign_to is not None or not self._settings.get("human", True):
            return super().doprint(expr, assign_to)
        self._not_supported, self._number_symbols = set(), set()
        text = self._print(sp.sympify(expr))
        if self._not_supported or self._number_symbols:
            return super().doprint(expr)
        return "\n".join(self._format_code(text.splitlines()))

    def _print(self, expr, **kwargs) -> str:
        """sympy's dispatch (the printing method of the nearest class in the MRO), looked up once
        per class: the lookup walks the MRO on every node otherwise."""
        cls = type(expr)
        method = _METHODS.get((type(self), cls))
        if method is None:
            method = _method_of(self, expr)
            if method is None:
                return super()._print(expr, **kwargs)
            _METHODS[(type(self), cls)] = method
        self._print_level += 1
        try:
            return method(self, expr, **kwargs)
        finally:
            self._print_level -= 1

    # -- atoms ------------------------------------------------------------------
    def _print_Symbol(self, expr):
        try:
            return self.names[expr]
        except KeyError:
            raise KeyError(f"no name for symbol {expr}") from None

    def _print_Integer(self, expr):
        return self._literal(expr)

    _print_Rational = _print_Integer
    _print_Float = _print_Integer
    _print_Zero = _print_Integer
    _print_One = _print_Integer
    _print_NegativeOne = _print_Integer
    _print_Half = _print_Integer

    def _print_Pi(self, expr):
        return self._literal(sp.pi)

    # -- arithmetic ---------------------------------------------------------------
    def _print_Add(self, expr, order=None):
        parts = []
        for k, term in enumerate(expr.args):
            neg = negative_number(term.as_coeff_Mul()[0])
            if k == 0:
                parts.append(self._print(term))
            elif neg:
                parts.append(" - " + self._print_negated(term))
            else:
                parts.append(" + " + self._print(term))
        return "".join(parts)

    def _item(self, e) -> str:
        text = self._print(e)
        return f"({text})" if e.is_Add else text

    def _print_negated(self, term) -> str:
        """−term, printed without building it (a negation makes a new tree: slow and needless)."""
        if term.is_Mul:
            negative, coeff, num, den = split_mul(term)
            return self._mul_text(not negative, coeff, num, den)
        return self._print(-term)

    def _print_Mul(self, expr):
        return self._mul_text(*split_mul(expr))

    def _mul_text(self, negative, coeff, num, den) -> str:
        items = ([self._literal(coeff)] if coeff is not None else []) + [self._item(f) for f in num]
        text = "*".join(items) if items else self._literal(1)
        if den:
            if len(den) == 1 and not (den[0].is_Add or (den[0].is_Pow and power_kind(den[0]) == "mul")):
                text += "/" + self._print(den[0])
            else:
                text += "/(" + "*".join(self._item(f) for f in den) + ")"
        return ("-" + text) if negative else text

    def _print_Pow(self, expr, rational=False):
        kind = power_kind(expr)
        base = expr.base
        if kind == "mul":
            b = self._item(base)
            return "*".join([b] * int(expr.exp))
        if kind == "recip":
            inner = base if expr.exp == -1 else sp.Pow(base, -expr.exp, evaluate=False)
            text = self._print(inner)
            simple = inner.is_Atom or isinstance(inner, sp.Function) or (inner.is_Pow and power_kind(inner) == "sqrt")
            one = self._literal(1)
            return f"{one}/{text}" if simple else f"{one}/({text})"
        if kind == "sqrt":
            return self._call("sqrt", self._print(base))
        return self._call("pow", f"{self._print(base)}, {self._print(expr.exp)}")

    # -- functions -----------------------------------------------------------------
    def _print_sin(self, expr):
        return self._call("sin", self._print(expr.args[0]))

    def _print_cos(self, expr):
        return self._call("cos", self._print(expr.args[0]))

    def _print_tan(self, expr):
        return self._call("tan", self._print(expr.args[0]))

    def _print_sign(self, expr):
        return self._call("sign", self._print(expr.args[0]))

    def _print_Abs(self, expr):
        return self._call("fabs", self._print(expr.args[0]))


Arithmetic = _Arithmetic
