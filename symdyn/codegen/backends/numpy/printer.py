"""The numpy printer: expressions vectorised over leading batch axes."""

from __future__ import annotations

from typing import Mapping

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from ...printers import Arithmetic

__all__ = ["NumpyPrinter"]


class NumpyPrinter(Arithmetic, NumPyPrinter):
    """numpy expressions (``np.sin`` ...), vectorised over leading batch axes."""

    _NAMES = {
        "sin": "np.sin",
        "cos": "np.cos",
        "tan": "np.tan",
        "sqrt": "np.sqrt",
        "sign": "np.sign",
        "fabs": "np.abs",
        "pow": "np.power",
    }

    def __init__(self, names: Mapping[sp.Symbol, str]):
        super().__init__({"fully_qualified_modules": False})
        self.names = names

    def _call(self, name: str, arg: str) -> str:
        return f"{self._NAMES[name]}({arg})"
