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

from typing import Mapping

import sympy as sp

from ..cost import power_kind, split_mul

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


class _Arithmetic:
    """Printing rules shared by the printers of every backend (a mixin before the sympy printer)."""

    names: Mapping[sp.Symbol, str]

    def _call(self, name: str, arg: str) -> str:  # pragma: no cover - overridden
        raise NotImplementedError

    def _literal(self, x) -> str:
        """A number of the generated code (the C printer gives it the scalar type)."""
        return literal(x)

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
            neg = term.as_coeff_Mul()[0].is_negative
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
