"""The C printer: C99 expressions whose math calls and literals go through the header's macros."""

from __future__ import annotations

from typing import Mapping

import sympy as sp
from sympy.printing.c import C99CodePrinter

from ...printers import Arithmetic, literal

__all__ = ["CPrinter"]


class CPrinter(Arithmetic, C99CodePrinter):
    """C99 expressions; math calls go through the header's ``PREFIX_sin`` ... macros."""

    def __init__(self, names: Mapping[sp.Symbol, str], prefix: str):
        super().__init__({"strict": False})
        self.names = names
        self.prefix = prefix

    def _call(self, name: str, arg: str) -> str:
        return f"{self.prefix}_{name}({arg})"

    def _literal(self, x) -> str:
        """``PREFIX_R(0.5)``: the literal in the scalar type (``0.5f`` under ``PREFIX_USE_FLOAT``),
        so a float build computes in float throughout."""
        text = literal(x)
        if text.startswith("-"):
            return f"-{self.prefix}_R({text[1:]})"
        return f"{self.prefix}_R({text})"
