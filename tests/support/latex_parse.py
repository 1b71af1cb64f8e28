"""Parse symdyn's LaTeX back into sympy (test support): the subset the textbook printer emits."""

from __future__ import annotations

import re

import sympy as sp

from symdyn import symbols as S
from symdyn.latex.notation import symbol_names

#: the recursive form's names: {}^{2}\omega_{2,x}, {}^{3}\hat{f}_{5,y}, {}^{2}g_{x}, \bar{m}_{3}, ...
INTERMEDIATE = re.compile(
    r"\{\}\^\{\d+\}(?:\\dot\{\\omega\}|\\omega|\\dot\{v\}|\\hat\{[fn]\}|[FNfnhJg])"
    r"(?:_\{(?:[^{}]|\{[^{}]*\})*\})?|\\bar\{m\}_\{\d+\}"
)


class LatexParser:
    def __init__(self, robot):
        self.robot = robot
        self.names = {v: k for k, v in symbol_names(robot).items()}
        fixed = sorted(self.names, key=len, reverse=True)
        alternatives = (
            [
                INTERMEDIATE.pattern,
                r"\\frac",
                r"\\left\(",
                r"\\right\)",
                r"\\operatorname\{sgn\}",
                r"\\sin",
                r"\\cos",
                r"\\cdot",
                r"[sc]_\{[0-9,]+\}",
            ]
            + [re.escape(f) for f in fixed]
            + [r"\d+\.\d+|\d+", r"[{}^+\-]"]
        )
        self.token = re.compile(r"\s*(" + "|".join(alternatives) + r")")

    def parse(self, text: str) -> sp.Expr:
        text = text.replace("\\\\", " ").replace("&\\quad", " ").replace("&=", " ").replace("&", " ")
        text = text.replace("\\notag", " ").replace("\\,", " ")
        self.tokens = []
        pos = 0
        text = text.strip()
        while pos < len(text):
            m = self.token.match(text, pos)
            if not m:
                raise ValueError(f"cannot tokenise {text[pos : pos + 30]!r}")
            self.tokens.append(m.group(1))
            pos = m.end()
            while pos < len(text) and text[pos].isspace():
                pos += 1
        self.i = 0
        e = self.expr()
        if self.i != len(self.tokens):
            raise ValueError(f"trailing tokens {self.tokens[self.i :]}")
        return e

    def peek(self):
        return self.tokens[self.i] if self.i < len(self.tokens) else None

    def take(self, expected=None):
        tok = self.peek()
        if expected is not None and tok != expected:
            raise ValueError(f"expected {expected!r}, got {tok!r}")
        self.i += 1
        return tok

    def expr(self):
        sign = 1
        if self.peek() == "-":
            self.take()
            sign = -1
        total = sign * self.term()
        while self.peek() in ("+", "-"):
            op = self.take()
            t = self.term()
            total += t if op == "+" else -t
        return total

    def term(self):
        value = self.factor()
        while self.peek() not in (None, "+", "-", "}", "\\right)"):
            if self.peek() == "\\cdot":
                self.take()
            value *= self.factor()
        return value

    def factor(self):
        base = self.primary()
        if self.peek() == "^":
            self.take()
            self.take("{")
            e = self.expr()
            self.take("}")
            return base**e
        return base

    def group(self):
        self.take("{")
        e = self.expr()
        self.take("}")
        return e

    def primary(self):
        tok = self.take()
        if tok == "\\frac":
            return self.group() / self.group()
        if tok == "\\left(":
            e = self.expr()
            self.take("\\right)")
            return e
        if tok in ("\\sin", "\\cos", "\\operatorname{sgn}"):
            self.take("\\left(")
            arg = self.expr()
            self.take("\\right)")
            return {"\\sin": sp.sin, "\\cos": sp.cos, "\\operatorname{sgn}": sp.sign}[tok](arg)
        m = re.fullmatch(r"([sc])_\{([0-9,]+)\}", tok)
        if m and tok not in self.names:
            many = "," in m.group(2) or self.robot.dof >= 10  # s_{10} is θ10 from 10 joints on
            digits = m.group(2).split(",") if many else list(m.group(2))
            angle = sp.Add(*(S.q(int(d)) for d in digits))
            return sp.sin(angle) if m.group(1) == "s" else sp.cos(angle)
        if tok in self.names:
            return self.names[tok]
        if INTERMEDIATE.fullmatch(tok):  # a name of the recursive form: a symbol of that name
            return sp.Symbol(tok)
        if re.fullmatch(r"\d+(\.\d+)?", tok):
            return sp.Rational(tok)
        raise ValueError(f"unexpected token {tok!r}")


def entries(latex: str, lhs_pattern: str) -> dict[str, str]:
    """Right-hand sides of align rows whose left side matches, e.g. r"\\tau_\\{(\\d+)\\}"."""
    out = {}
    rows = re.split(r"\n", latex)
    current = None
    for row in rows:
        m = re.match(r"^(" + lhs_pattern + r") &= (.*)$", row)
        if m:
            current = m.group(1)
            out[current] = m.group(m.lastindex)
        elif current and row.startswith("&\\quad"):
            out[current] += " " + row
        else:
            current = None
    return {k: v.replace("\\\\", "") for k, v in out.items()}
