"""Whitelist parser for the expression strings of robot descriptions.

Robot files are data.  An expression string is tokenised and parsed here by a
small recursive-descent parser that builds sympy objects directly; no file
text ever reaches ``eval``, ``exec``, ``sympify`` or ``parse_expr``.

Accepted: decimal numbers (kept exact: ``0.5`` is 1/2), declared names, ``pi``,
binary ``+ - * / **``, unary ``+``/``-``, parentheses and one-argument calls of
``sin cos tan sqrt``.  Everything else is refused with a message saying what
was found.  Size, nesting depth, exponents and numeric magnitudes are bounded,
so that no input can exhaust time or memory.
"""

from __future__ import annotations

import difflib
import math
import re
from dataclasses import dataclass, field
from typing import Callable, Mapping

import sympy as sp

__all__ = ["ExpressionError", "ExpressionRules", "DEFAULT_RULES", "FUNCTIONS", "parse_expression", "number_to_sympy"]

#: functions allowed in descriptions (name -> sympy constructor)
FUNCTIONS: Mapping[str, Callable[[sp.Expr], sp.Expr]] = {
    "sin": sp.sin,
    "cos": sp.cos,
    "tan": sp.tan,
    "sqrt": sp.sqrt,
}

#: Python/C words that signal an attempt at code rather than a formula
_CODE_WORDS = {
    "lambda": "lambda expressions are not allowed",
    "for": "comprehensions are not allowed",
    "in": "comprehensions are not allowed",
    "if": "conditional expressions are not allowed",
    "else": "conditional expressions are not allowed",
    "import": "import is not allowed",
    "and": "boolean operators are not allowed",
    "or": "boolean operators are not allowed",
    "not": "boolean operators are not allowed",
    "yield": "yield is not allowed",
    "await": "await is not allowed",
}


def close_name(name: str, names: list[str]) -> str | None:
    """The declared name the user most likely meant: the same name in another case first
    (``L1`` for ``l1``), then the closest spelling."""
    same = [n for n in names if n.lower() == name.lower()]
    if same:
        return same[0]
    hint = difflib.get_close_matches(name, names, n=1, cutoff=0.5)
    return hint[0] if hint else None


class ExpressionError(ValueError):
    """An expression string that is not accepted; ``str()`` is the reason."""


@dataclass(frozen=True)
class ExpressionRules:
    """What the parser accepts and its bounds."""

    functions: Mapping[str, Callable[[sp.Expr], sp.Expr]] = field(default_factory=lambda: dict(FUNCTIONS))
    caret_power: bool = False  # accept ``^`` as a power (equation files of ``symdyn grade``)
    max_length: int = 2000  # characters
    max_tokens: int = 500
    max_depth: int = 40  # nesting of parentheses, calls, unary signs and powers
    max_exponent: int = 64  # |exponent| of any power
    max_literal_exponent: int = 300  # |e| in 1e300
    max_magnitude_digits: int = 400  # |log10| of any numeric power result
    declare_hint: str = "declare it under 'parameters'"  # how an undeclared name is fixed


DEFAULT_RULES = ExpressionRules()

_TOKEN_RE = re.compile(
    r"""
    (?P<ws>\s+)
  | (?P<number>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
  | (?P<name>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op>\*\*|[-+*/^(),])
    """,
    re.VERBOSE,
)

_FORBIDDEN_CHARS = {
    ".": "attribute access is not allowed",
    "[": "subscripts are not allowed",
    "]": "subscripts are not allowed",
    "{": "braces are not allowed",
    "}": "braces are not allowed",
    "'": "string literals are not allowed",
    '"': "string literals are not allowed",
    "=": "assignments, comparisons and keyword arguments are not allowed",
    "<": "comparisons are not allowed",
    ">": "comparisons are not allowed",
    "!": "comparisons are not allowed",
    "%": "operator '%' is not allowed",
    "@": "operator '@' is not allowed",
    "&": "bitwise operators are not allowed",
    "|": "bitwise operators are not allowed",
    "~": "bitwise operators are not allowed",
    ":": "slices and annotations are not allowed",
    ";": "statements are not allowed",
    "\\": "backslashes are not allowed",
    "#": "comments are not allowed in expressions",
    "`": "backquotes are not allowed",
    "$": "'$' is not allowed",
    "?": "'?' is not allowed",
}


@dataclass(frozen=True)
class _Token:
    kind: str  # number | name | op | end
    text: str
    pos: int


def number_to_sympy(value: int | float | str, *, rules: ExpressionRules = DEFAULT_RULES) -> sp.Expr:
    """Exact sympy number for a YAML number or a decimal literal.

    Floats are converted through their shortest repr, so ``0.1`` becomes 1/10.
    """
    if isinstance(value, bool):
        raise ExpressionError(f"must be a number, got {value!r}")
    if isinstance(value, int):
        if abs(value) >= 10**rules.max_literal_exponent:
            raise ExpressionError("number out of range")
        return sp.Integer(value)
    if isinstance(value, float):  # a double already: any finite one is fine
        if not math.isfinite(value):
            raise ExpressionError(f"must be finite, got {value!r}")
        return sp.Rational(repr(value))
    text = str(value)
    mant, _, exp = text.lower().partition("e")
    if exp and abs(int(exp)) > rules.max_literal_exponent:
        raise ExpressionError(f"number {text} out of range")
    if len(mant) > 60:
        raise ExpressionError(f"number {text[:20]}... has too many digits")
    return sp.Rational(text)


def _magnitude_digits(x: sp.Expr) -> float:
    """|log10 |x|| for a nonzero finite numeric value, cheaply."""
    if x.is_Rational:
        p, q = abs(int(x.p)), int(x.q)
        return abs(_log10_int(p) - _log10_int(q))
    try:
        v = abs(complex(sp.N(x, 15)))
    except (TypeError, ValueError):  # pragma: no cover - defensive
        return 0.0
    return abs(math.log10(v)) if v > 0 else 0.0


def _log10_int(n: int) -> float:
    if n == 0:
        return 0.0
    bits = n.bit_length()
    if bits < 1000:
        return math.log10(n)
    return bits * math.log10(2)


class _Parser:
    def __init__(self, text: str, names: Mapping[str, sp.Expr], rules: ExpressionRules, used: set[str] | None):
        self.text = text
        self.names = names
        self.rules = rules
        self.used = used
        self.tokens = self._tokenise(text)
        self.i = 0

    # -- lexing -------------------------------------------------------------
    def _tokenise(self, text: str) -> list[_Token]:
        tokens: list[_Token] = []
        pos = 0
        while pos < len(text):
            m = _TOKEN_RE.match(text, pos)
            if not m:
                ch = text[pos]
                reason = _FORBIDDEN_CHARS.get(ch)
                if reason is None:
                    reason = f"unexpected character {ch!r}"
                raise ExpressionError(f"{reason} (at position {pos + 1})")
            kind = m.lastgroup
            tok = m.group()
            if kind == "op" and tok == "^" and not self.rules.caret_power:
                raise ExpressionError("'^' is not a power here: write '**'")
            if kind == "number":
                nxt = text[m.end() : m.end() + 1]
                if nxt and (nxt.isalpha() or nxt == "_"):
                    raise ExpressionError(f"malformed number {text[pos : m.end() + 8].split()[0]!r}")
                if nxt == ".":
                    raise ExpressionError(f"attribute access is not allowed (at position {m.end() + 1})")
            if kind == "name":
                where = f"(at position {pos + 1})"
                if tok in _CODE_WORDS:
                    raise ExpressionError(f"{_CODE_WORDS[tok]} {where}")
                if tok.startswith("__"):
                    raise ExpressionError(f"forbidden name {tok!r} {where}")
            if kind != "ws":
                tokens.append(_Token(kind, tok, pos))
                if len(tokens) > self.rules.max_tokens:
                    raise ExpressionError(f"expression too long (more than {self.rules.max_tokens} tokens)")
            pos = m.end()
        tokens.append(_Token("end", "", len(text)))
        return tokens

    # -- helpers ------------------------------------------------------------
    def peek(self) -> _Token:
        return self.tokens[self.i]

    def take(self) -> _Token:
        tok = self.tokens[self.i]
        self.i += 1
        return tok

    def expect(self, text: str) -> None:
        tok = self.take()
        if tok.text != text:
            found = "end of expression" if tok.kind == "end" else repr(tok.text)
            raise ExpressionError(f"expected {text!r}, found {found} (at position {tok.pos + 1})")

    def check_depth(self, depth: int) -> None:
        if depth > self.rules.max_depth:
            raise ExpressionError(f"expression nested too deeply (more than {self.rules.max_depth} levels)")

    # -- grammar ------------------------------------------------------------
    def parse(self) -> sp.Expr:
        if self.peek().kind == "end":
            raise ExpressionError("empty expression")
        expr = self.sum(0)
        tok = self.peek()
        if tok.kind != "end":
            if tok.text == "(":
                raise ExpressionError(f"calls of expressions are not allowed (at position {tok.pos + 1})")
            if tok.text == ",":
                raise ExpressionError(f"tuples are not allowed (at position {tok.pos + 1})")
            raise ExpressionError(f"expected an operator before {tok.text!r} (at position {tok.pos + 1})")
        return expr

    def sum(self, depth: int) -> sp.Expr:
        terms = [self.term(depth)]
        while self.peek().text in ("+", "-"):
            op = self.take().text
            rhs = self.term(depth)
            terms.append(rhs if op == "+" else -rhs)
        return sp.Add(*terms) if len(terms) > 1 else terms[0]

    def term(self, depth: int) -> sp.Expr:
        value = self.unary(depth)
        while self.peek().text in ("*", "/"):
            op = self.take()
            rhs = self.unary(depth)
            if op.text == "*":
                value = value * rhs
            else:
                if rhs.is_zero:
                    raise ExpressionError(f"division by zero (at position {op.pos + 1})")
                value = value / rhs
        return value

    def unary(self, depth: int) -> sp.Expr:
        self.check_depth(depth)
        tok = self.peek()
        if tok.text in ("+", "-"):
            self.take()
            operand = self.unary(depth + 1)
            return -operand if tok.text == "-" else operand
        return self.power(depth)

    def power(self, depth: int) -> sp.Expr:
        base = self.atom(depth)
        tok = self.peek()
        if tok.text in ("**", "^"):
            self.take()
            exponent = self.unary(depth + 1)  # right-associative; 2**-1 allowed
            return self.make_power(base, exponent, tok.pos)
        return base

    def make_power(self, base: sp.Expr, exponent: sp.Expr, pos: int) -> sp.Expr:
        where = f"(at position {pos + 1})"
        if not exponent.is_number:
            raise ExpressionError(f"exponent must be a number {where}")
        if not exponent.is_real:
            raise ExpressionError(f"exponent must be real {where}")
        if abs(exponent) > self.rules.max_exponent:
            raise ExpressionError(f"exponent {exponent} too large (at most {self.rules.max_exponent}) {where}")
        if not exponent.is_Rational:
            raise ExpressionError(f"exponent must be a rational number {where}")
        if base.is_number:
            if base.is_zero and exponent.is_negative:
                raise ExpressionError(f"division by zero {where}")
            if not base.is_zero:
                digits = _magnitude_digits(base) * float(abs(exponent))
                if digits > self.rules.max_magnitude_digits:
                    raise ExpressionError(f"numeric value too large {where}")
        return sp.Pow(base, exponent)

    def atom(self, depth: int) -> sp.Expr:
        self.check_depth(depth)
        tok = self.take()
        if tok.kind == "number":
            return number_to_sympy(tok.text, rules=self.rules)
        if tok.text == "(":
            if self.peek().text == ")":
                raise ExpressionError(f"empty parentheses (at position {tok.pos + 1})")
            inner = self.sum(depth + 1)
            self.expect(")")
            return inner
        if tok.kind == "name":
            return self.name(tok, depth)
        if tok.kind == "end":
            raise ExpressionError("unexpected end of expression")
        raise ExpressionError(f"unexpected {tok.text!r} (at position {tok.pos + 1})")

    def name(self, tok: _Token, depth: int) -> sp.Expr:
        name = tok.text
        where = f"(at position {tok.pos + 1})"
        if self.peek().text == "(":
            return self.call(tok, depth)
        if name in self.rules.functions:
            raise ExpressionError(f"function {name!r} must be called with one argument {where}")
        if name == "pi":
            return sp.pi
        if name in self.names:
            if self.used is not None:
                self.used.add(name)
            return self.names[name]
        from ..symbols import is_joint_name  # local: keep this module free of package imports at load

        if is_joint_name(name):
            raise ExpressionError(f"{name!r} is a joint variable; descriptions may not use joint variables")
        hint = close_name(name, list(self.names))
        suggestion = f" (did you mean {hint!r}?)" if hint else ""
        raise ExpressionError(f"undeclared symbol {name!r}{suggestion}; {self.rules.declare_hint}")

    def call(self, tok: _Token, depth: int) -> sp.Expr:
        name = tok.text
        where = f"(at position {tok.pos + 1})"
        if name not in self.rules.functions:
            allowed = ", ".join(sorted(self.rules.functions))
            raise ExpressionError(f"call of {name!r} is not allowed (allowed functions: {allowed}) {where}")
        self.expect("(")
        if self.peek().text == ")":
            raise ExpressionError(f"{name} takes exactly one argument {where}")
        # keyword arguments are refused by the lexer ('=' is not a token)
        arg = self.sum(depth + 1)
        if self.peek().text == ",":
            raise ExpressionError(f"{name} takes exactly one argument {where}")
        self.expect(")")
        return self.rules.functions[name](arg)


def parse_expression(
    text: str,
    names: Mapping[str, sp.Expr],
    *,
    rules: ExpressionRules = DEFAULT_RULES,
    used: set[str] | None = None,
) -> sp.Expr:
    """Parse one expression string into a sympy expression.

    Args:
        text: the string from the file.
        names: declared names and the sympy objects they stand for.
        rules: what is accepted and the bounds.
        used: if given, the declared names that occur are added to it.

    Raises:
        ExpressionError: with a one-line reason.
    """
    if not isinstance(text, str):
        raise ExpressionError(f"must be a number or expression, got {text!r}")
    if len(text) > rules.max_length:
        raise ExpressionError(f"expression too long ({len(text)} characters, at most {rules.max_length})")
    if not text.isascii():
        bad = next(ch for ch in text if not ch.isascii())
        raise ExpressionError(f"unexpected character {bad!r} in expression")
    expr = _Parser(text, names, rules, used).parse()
    if expr.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
        raise ExpressionError("expression is not finite (division by zero or a pole)")
    if expr.has(sp.I):
        raise ExpressionError("expression is not real (square root of a negative number?)")
    return expr
