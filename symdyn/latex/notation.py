"""The textbook's notation for LaTeX: s_{1}, c_{12}, θ̇1, ḋ2, m_{1}, I_{zz1}, Greek names as Greek."""

from __future__ import annotations

import re
from typing import Mapping

import sympy as sp
from sympy.printing.latex import LatexPrinter

from .. import symbols as S
from ..model import Robot

__all__ = [
    "TextbookPrinter",
    "DecimalPrinter",
    "parameter_latex",
    "symbol_names",
    "joint_angle_digits",
    "displayed_length",
]

GREEK = {
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "zeta",
    "eta",
    "theta",
    "iota",
    "kappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "rho",
    "sigma",
    "tau",
    "upsilon",
    "phi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
}


def parameter_latex(name: str) -> str:
    """m1 → m_{1}, Izz1 → I_{zz1}, rho → \\rho, rho2 → \\rho_{2}, m_a → m_{a}."""
    if "_" in name:
        base, sub = name.split("_", 1)
        return f"{parameter_latex(base)}_{{{sub.replace('_', ',')}}}"
    if name in GREEK:
        return f"\\{name}"
    for g in sorted(GREEK, key=len, reverse=True):
        if name.startswith(g) and len(name) > len(g) and re.match(r"^\d+[a-z]*$", name[len(g) :]):
            return f"\\{g}_{{{name[len(g) :]}}}"
    if len(name) == 1:
        return name
    rest = name[1:]
    if re.search(r"\d", rest) or len(rest) <= 3:
        return f"{name[0]}_{{{rest}}}"
    return f"\\mathit{{{name}}}"


#: renderings the notation claims for itself: s_{12}, c_{1} (sines and cosines), θ_{i} and d_{i}
#: (joint variables, with their dots)
_NOTATION = re.compile(r"^(s|c|d|\\theta|\\dot\{(d|\\theta)\}|\\ddot\{(d|\\theta)\})_\{[0-9,]+\}$")


def _upright(name: str) -> str:
    return "\\mathrm{" + name.replace("_", "\\_") + "}"


def symbol_names(robot: Robot) -> dict[sp.Symbol, str]:
    """LaTeX of the joint variables (θ or d by joint type) and of the parameters.

    A parameter whose usual rendering would read as the notation's own symbols (a parameter
    ``s1`` as s_{1}, the sine of θ1; ``theta2`` as θ_{2}; ``d3`` as d_{3}) or as another
    parameter (``m_1`` and ``m1``) is printed upright under its own name instead."""
    names: dict[sp.Symbol, str] = {}
    for link in robot.links:
        i = link.index
        var = "\\theta" if link.revolute else "d"
        names[S.q(i)] = f"{var}_{{{i}}}"
        names[S.qd(i)] = f"\\dot{{{var}}}_{{{i}}}"
        names[S.qdd(i)] = f"\\ddot{{{var}}}_{{{i}}}"
    taken: dict[str, int] = {}
    for p in robot.parameters:
        tex = parameter_latex(p.name)
        taken[tex] = taken.get(tex, 0) + 1
    for p in robot.parameters:
        tex = parameter_latex(p.name)
        names[p.symbol] = _upright(p.name) if _NOTATION.match(tex) or taken[tex] > 1 else tex
    return names


def joint_angle_digits(arg: sp.Expr, n: int) -> str | None:
    """'12' for q1 + q2 (unit coefficients, no constant), '1' for q1, else None."""
    q = S.joint_symbols(n)[0]
    terms = sp.Add.make_args(arg)
    idx = []
    for t in terms:
        if t not in q:
            return None
        idx.append(q.index(t) + 1)
    if len(set(idx)) != len(idx) or (n >= 10 and len(idx) > 1):
        return None
    return ",".join(map(str, sorted(idx))) if n >= 10 else "".join(map(str, sorted(idx)))


class TextbookPrinter(LatexPrinter):
    """sympy's LaTeX printer with Craig's abbreviations and the description's names."""

    def __init__(self, names: Mapping[sp.Symbol, str], dof: int, revolute: Mapping[int, bool]):
        super().__init__({"mul_symbol": None, "fold_short_frac": False, "long_frac_ratio": None})
        self.names = dict(names)
        self.dof = dof
        self.revolute = revolute

    def _print_Symbol(self, expr, style="plain"):
        if expr in self.names:
            return self.names[expr]
        return super()._print_Symbol(expr)

    def _trig(self, letter: str, func: str, expr) -> str:
        digits = joint_angle_digits(expr.args[0], self.dof)
        if digits is not None and all(self.revolute.get(int(d), True) for d in digits.replace(",", "")):
            return f"{letter}_{{{digits}}}"
        return f"\\{func}\\left({self._print(expr.args[0])}\\right)"

    def _print_sin(self, expr, exp=None):
        text = self._trig("s", "sin", expr)
        return f"{text}^{{{exp}}}" if exp else text

    def _print_cos(self, expr, exp=None):
        text = self._trig("c", "cos", expr)
        return f"{text}^{{{exp}}}" if exp else text

    def _print_sign(self, expr, exp=None):
        power = f"^{{{exp}}}" if exp else ""
        return f"\\operatorname{{sgn}}{power}\\left({self._print(expr.args[0])}\\right)"


class DecimalPrinter(TextbookPrinter):
    """The textbook printer for the recursive form: numbers as decimals of up to 10 significant
    digits (the description's own numbers exactly, their products rounded), and a thin space
    between factors, so that 17.4\\,{}^{2}\\dot{v}_{2} never reads as 17.4²."""

    def __init__(self, names: Mapping[sp.Symbol, str], dof: int, revolute: Mapping[int, bool]):
        super().__init__(names, dof, revolute)
        self._settings["mul_symbol_latex"] = "\\,"
        self._settings["mul_symbol_latex_numbers"] = "\\,"

    def doprint(self, expr) -> str:
        expr = sp.sympify(expr)
        fractions = {r: sp.Float(r, 15) for r in expr.atoms(sp.Rational) if not r.is_Integer}
        return super().doprint(expr.xreplace(fractions) if fractions else expr)

    def _print_Float(self, expr) -> str:
        text = f"{float(expr):.10g}"
        if "e" in text:
            mantissa, exponent = text.split("e")
            return f"{mantissa} \\cdot 10^{{{int(exponent)}}}"
        return text


_MARKUP = re.compile(r"\\(?:left|right|dot|ddot|hat|frac|,)|[{}^_&]")
_COMMAND = re.compile(r"\\[a-zA-Z]+")


def displayed_length(text: str) -> int:
    """About how many characters ``text`` takes when typeset: markup and braces take none, a
    command such as \\omega one."""
    return len(_COMMAND.sub("x", _MARKUP.sub("", text)))
