"""CasADi backend: ``NAME_casadi.py`` from ``templates/casadi/module.py.j2``.

For every emitted function a builder returning a ``casadi.Function`` made of the same optimised
statements as the C header (``inverse_dynamics()``, ``mass_matrix()``, ``forward_dynamics()``,
...): the expression graph is built on ``casadi.SX`` symbols, and ``kind="MX"`` wraps it in an
MX function, so CasADi/acados users get exact derivatives by automatic differentiation of the
closed forms. Runtime and symbolic parameters are one input vector ``p`` in the order of
``PARAM_NAMES``. Statuses are outputs (0, or 1 where the C function returns non-zero; the other
outputs are then NaN).

Printer: :class:`CasadiPrinter` (``ca.sin`` ..., integer powers as products, literals as
round-trip floats); inputs print as elements of the symbolic vectors (``q[0]``, ``M[0, 1]``,
``p[2]``).
"""

from __future__ import annotations

from sympy.printing.pycode import PythonCodePrinter

from ...body import Namer, body
from ...printers import Arithmetic
from ...render import common_context, param_list, shared_context, template
from .. import Backend

__all__ = ["CasadiPrinter", "render_casadi", "BACKEND"]


class CasadiPrinter(Arithmetic, PythonCodePrinter):
    """Python expressions over CasADi symbols (``ca.sin`` ...)."""

    _NAMES = {
        "sin": "ca.sin",
        "cos": "ca.cos",
        "tan": "ca.tan",
        "sqrt": "ca.sqrt",
        "sign": "ca.sign",
        "fabs": "ca.fabs",
        "pow": "ca.power",
    }

    def __init__(self, names):
        super().__init__({"fully_qualified_modules": False})
        self.names = names

    def _call(self, name: str, arg: str) -> str:
        return f"{self._NAMES[name]}({arg})"


def _namer(dyn) -> Namer:
    index = {p["name"]: k for k, p in enumerate(param_list(dyn))}

    def element(array: str, row: int, col: int, matrix: bool) -> str:
        return f"{array}[{row}, {col}]" if matrix else f"{array}[{row}]"

    return Namer(element, lambda name: f"p[{index[name]}]")


def casadi_context(dyn, spec) -> dict:
    """The template values of one function."""
    ctx = shared_context(dyn, spec)
    ctx["body"] = body(dyn, spec, CasadiPrinter, _namer(dyn))
    return ctx


def render_casadi(dyn, specs, contexts=None) -> str:
    ctx = common_context(dyn, specs)
    ctx["functions"] = contexts if contexts is not None else [casadi_context(dyn, s) for s in specs]
    return template("casadi/module.py.j2").render(**ctx)


BACKEND = Backend(
    "casadi",
    lambda name: f"{name}_casadi.py",
    render_casadi,
    context=casadi_context,
    summary="CasADi function builders (SX/MX)",
)
