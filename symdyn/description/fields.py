"""Reading the fields of a description: shapes, expressions and numbers, with one-line errors.

:class:`FieldReader` holds what every field reader needs (the file, the parsed document with its
line numbers, the declared parameter names and values) and reads the generic shapes: a mapping
with known keys, an expression over the declared parameters (finite, real and in range once
their values are put in), a 3-vector. The robot loader (:mod:`symdyn.description.load`) builds
the robot's own fields on it.
"""

from __future__ import annotations

import difflib
import math
from typing import Any, Mapping

import sympy as sp

from ..errors import SymdynError, SymdynWarning
from .expressions import ExpressionError, number_to_sympy, parse_expression
from .yamlio import Document, join_path

__all__ = ["FieldReader", "kind", "MAX_MAGNITUDE"]

MAX_MAGNITUDE = 1e300  # any number (given or computed from the parameters) above this is refused


def kind(value: Any) -> str:
    """A value as an error message shows it (short)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return repr(value).lower()
    if isinstance(value, (list, tuple)):
        return repr(list(value)) if len(repr(value)) <= 40 else f"a list of {len(value)} items"
    if isinstance(value, Mapping):
        return "a mapping"
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


class FieldReader:
    """Generic field readers over one document; errors name the file, the field path and its line."""

    def __init__(self, file: str, doc: Document):
        self.file = file
        self.doc = doc
        self.warnings: list[SymdynWarning] = []
        self.names: dict[str, sp.Expr] = {}  # declared parameter names -> symbols
        self.values: dict[sp.Symbol, sp.Expr] = {}  # constants and runtime defaults
        self.used: set[str] = set()  # declared names that occur in some expression

    # -- reporting ----------------------------------------------------------
    def error(self, path: str, message: str) -> SymdynError:
        return SymdynError(self.file, path, message, line=self.doc.line(path))

    def warn(self, path: str, message: str, **kind) -> None:
        """A warning at ``path`` (``kind``/``value``: see :class:`~symdyn.errors.SymdynWarning`)."""
        self.warnings.append(SymdynWarning(self.file, path, message, line=self.doc.line(path), **kind))

    # -- generic shapes -----------------------------------------------------
    def mapping(
        self, value: Any, path: str, keys: tuple[str, ...], required: tuple[str, ...] = (), what: str = "a mapping"
    ) -> Mapping:
        if not isinstance(value, Mapping):
            raise self.error(path, f"must be {what}, got {kind(value)}")
        for key in value:
            if not isinstance(key, str):
                raise self.error(path, f"keys must be names, got {key!r}")
            if key not in keys:
                hint = difflib.get_close_matches(key, keys, n=1, cutoff=0.6)
                suggestion = f" (did you mean {hint[0]!r}?)" if hint else f" (allowed: {', '.join(keys)})"
                raise self.error(join_path(path, key), f"unknown key {key!r}{suggestion}")
        for key in required:
            if key not in value:
                raise self.error(join_path(path, key), "missing required field")
        return value

    def expr(self, value: Any, path: str) -> sp.Expr:
        """A number or an expression string over declared parameters (finite and real with the known values)."""
        e = self._expr(value, path)
        self.check_value(e, path)
        return e

    def check_value(self, e: sp.Expr, path: str) -> None:
        """Refuse an expression that is infinite or not real once the known values are put in."""
        v = e.xreplace(self.values) if self.values else e
        if v.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
            raise self.error(path, "not finite with the declared parameter values (division by zero?)")
        for number in v.atoms(sp.Number) | ({v} if v.is_number else set()):
            try:
                x = abs(complex(number))
            except (OverflowError, TypeError, ValueError):
                x = math.inf
            if not x <= MAX_MAGNITUDE:
                raise self.error(
                    path,
                    f"out of range: magnitude above {MAX_MAGNITUDE:g} (generated code computes in double precision)",
                )
        if v.is_number and (v.has(sp.I) or v.is_real is False or not v.is_extended_real):
            raise self.error(
                path, "not real with the declared parameter values (square root or power of a negative number?)"
            )

    def _expr(self, value: Any, path: str) -> sp.Expr:
        try:
            if isinstance(value, bool) or not isinstance(value, (int, float, str)):
                raise ExpressionError(f"must be a number or expression, got {kind(value)}")
            if isinstance(value, str):
                if not value.strip():
                    raise ExpressionError("must be a number or expression, got an empty string")
                return parse_expression(value, self.names, used=self.used)
            return number_to_sympy(value)
        except ExpressionError as exc:
            message = str(exc)
            if isinstance(value, str) and not message.startswith("must be"):
                shown = value if len(value) <= 40 else value[:37] + "..."
                message = f"invalid expression {shown!r}: {message}"
            raise self.error(path, message) from None

    def vector3(self, value: Any, path: str) -> sp.ImmutableMatrix:
        if not isinstance(value, (list, tuple)):
            raise self.error(path, f"must be a list of 3 numbers or expressions, got {kind(value)}")
        if len(value) != 3:
            raise self.error(path, f"must have length 3, got {len(value)} items")
        return sp.ImmutableMatrix([self.expr(v, join_path(path, i)) for i, v in enumerate(value)])

    def numeric(self, expr: sp.Expr) -> float | None:
        v = expr.xreplace(self.values) if self.values else expr
        if not v.is_number:
            return None
        try:
            return float(v)
        except (TypeError, ValueError):  # pragma: no cover - check_value refuses complex and infinite values first
            return None
