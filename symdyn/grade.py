"""``symdyn grade``: find the wrong terms of hand-derived equations (Exercise 6.14, homework).

Equation file (plain text, one statement a line, ``#`` starts a comment)::

    joint theta1 revolute          # declares theta1, theta1_dot, theta1_ddot
    joint d2 prismatic
    units m1=kg, m2=kg, d1=m       # kg m s rad N, integer powers: kg*m^2, m/s^2; g is m/s^2
    tau1 = m1*(d1^2 + d2)*theta1_ddot + ...
    tau2 = ...
    M11 = ...                      # entries of M (M1_12 above 9 joints), V and G: V1 = ..., G2 = ...

1. Dimensional check (always): every additive term of every equation, after products of
   sums are expanded, must have the units of the joint's generalised force (kg m^2/s^2 for a
   revolute joint, kg m/s^2 for a prismatic one); the arguments of sin, cos and tan must be
   dimensionless; every sum of unlike units is reported where it occurs. Radians are
   dimensionless (SI), so θ̇ is 1/s.
2. With a robot description: each τ_i is compared with the derived one after a canonical
   normalisation (trigonometric functions of sums expanded, products expanded, terms
   collected by their q̈, q̇ and g factors): missing terms, extra terms and wrong
   coefficients (a sign error when the coefficient is exactly negated). A term with a unit
   error is reported once, as units: it and the q̈/q̇/g monomial it falls under are left out
   of the comparison, which still covers every other monomial of the equation. The file's
   ``joint`` lines name the robot's joints in order (or as ``--rename`` maps them), with
   their ``_dot``/``_ddot``. An entry M_ij has the units of τ_i per unit of q̈_j and is
   compared whole; M_ji stands for M_ij (M is symmetric).
3. Completeness: every equation the grading asks for (``what``: τ by default; M, V, G) must be
   in the file: each one absent is a finding.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Mapping

import sympy as sp

from .description.expressions import FUNCTIONS, ExpressionError, ExpressionRules, parse_expression
from .errors import SymdynError

__all__ = [
    "Units",
    "parse_units",
    "format_units",
    "EquationFile",
    "Entry",
    "read_equations",
    "Finding",
    "grade",
    "plain_equations",
    "grading",
    "Grading",
    "KINDS",
]

#: (kg, m, s) exponents
Units = tuple[Fraction, Fraction, Fraction]
ONE: Units = (Fraction(0), Fraction(0), Fraction(0))
_BASE = {"kg": (1, 0, 0), "m": (0, 1, 0), "s": (0, 0, 1), "rad": (0, 0, 0), "N": (1, 1, -2), "1": (0, 0, 0)}
TORQUE: Units = (Fraction(1), Fraction(2), Fraction(-2))
FORCE: Units = (Fraction(1), Fraction(1), Fraction(-2))
RULES = ExpressionRules(
    functions={**FUNCTIONS, "sign": sp.sign},
    caret_power=True,
    max_length=20000,
    max_tokens=5000,
    declare_hint="declare it on a 'units' line (a parameter) or a 'joint' line (a joint variable), or use --robot",
)


#: an equation whose expansion (products of sums, trigonometric functions of sums) could have more
#: terms than this is refused before anything is expanded
MAX_EXPANDED_TERMS = 20000


def expansion_bound(expr: sp.Expr) -> float:
    """An upper bound of the terms of expand(expand_trig(expr)), computed without expanding:
    products multiply, integer powers of sums are multinomial, sin/cos of a sum of k terms
    give up to 2^(k-1) products of sines and cosines of the terms."""
    from math import comb

    if expr.is_Atom:
        return 1.0
    if expr.is_Add:
        return sum(expansion_bound(a) for a in expr.args)
    if expr.is_Mul:
        total = 1.0
        for a in expr.args:
            total *= expansion_bound(a)
            if total > 1e300:
                return float("inf")
        return total
    if expr.is_Pow:
        base = expansion_bound(expr.base)
        if expr.exp.is_Integer and expr.exp > 0:
            k = int(expr.exp)
            return float(comb(int(min(base, 10**6)) + k - 1, k)) if base < 10**6 else float("inf")
        return base
    if isinstance(expr, (sp.sin, sp.cos, sp.tan)):
        arg = expr.args[0]
        k = len(sp.Add.make_args(arg))
        return 2.0 ** min(k - 1, 1000) * max(1.0, expansion_bound(arg)) if k > 1 else max(1.0, expansion_bound(arg))
    return max([1.0] + [expansion_bound(a) for a in expr.args])


def _mul(a: Units, b: Units, k: Fraction | int = 1) -> Units:
    return tuple(x + k * y for x, y in zip(a, b))  # type: ignore[return-value]


def parse_units(text: str) -> Units:
    """'kg*m^2/s^2' → (1, 2, −2); factors kg m s rad N (or 1) with integer powers (^ or **)."""
    t = text.strip()
    if not t:
        raise ValueError("empty unit")
    if not re.fullmatch(r"[A-Za-z0-9_*/^ .()-]+", t):
        raise ValueError(f"unknown unit {text.strip()!r}")
    out = ONE
    for sign, part in re.findall(r"([*/]?)\s*([^*/]+)", t.replace("**", "^")):
        if not part.strip():
            raise ValueError(f"malformed unit {text.strip()!r}")
        name, _, power = part.strip().partition("^")
        name = name.strip()
        if name not in _BASE:
            raise ValueError(f"unknown unit {name!r} (allowed: kg, m, s, rad, N)")
        try:
            k = int(power) if power else 1
        except ValueError:
            raise ValueError(f"unit power must be an integer, got {power!r}") from None
        out = _mul(out, tuple(Fraction(v) for v in _BASE[name]), -k if sign == "/" else k)
    return out


def format_units(u: Units) -> str:
    """(1, 2, −2) → 'kg*m^2/s^2'; dimensionless → '1'."""

    def part(name, k):
        return name if k == 1 else f"{name}^{k}" if k.denominator == 1 else f"{name}^({k})"

    num = [part(n, k) for n, k in zip(("kg", "m", "s"), u) if k > 0]
    den = [part(n, -k) for n, k in zip(("kg", "m", "s"), u) if k < 0]
    text = "*".join(num) if num else "1"
    if den:
        text += "/" + ("*".join(den) if len(den) == 1 else "(" + "*".join(den) + ")")
    return text


def _expected_name(u: Units) -> str:
    return {TORQUE: "torque", FORCE: "force"}.get(u, "")


#: the kinds of equation a file may give: joint torques, mass-matrix entries, velocity and gravity terms
KINDS = ("tau", "M", "V", "G")


@dataclass(frozen=True)
class Entry:
    """One equation of a file: kind "tau", "V" or "G" of joint i, or "M" entry (i, j), 1-based
    (an M entry is kept with i <= j: M is symmetric)."""

    kind: str
    i: int
    j: int = 0

    def key(self) -> tuple[int, int, int]:
        """Sort key: tau, M, V, G, each by joint."""
        return (KINDS.index(self.kind), self.i, self.j)

    @property
    def name(self) -> str:
        if self.kind != "M":
            return f"{self.kind}{self.i}"
        return f"M{self.i}{self.j}" if self.i < 10 and self.j < 10 else f"M{self.i}_{self.j}"

    def derived(self, dyn) -> sp.Expr:
        """The same entry of a derivation."""
        if self.kind == "M":
            return dyn.M[self.i - 1, self.j - 1]
        return {"tau": dyn.tau, "V": dyn.V, "G": dyn.G}[self.kind][self.i - 1]


def entries_of(what: tuple[str, ...], n: int) -> list[Entry]:
    """Every equation of the kinds ``what`` for n joints, in order."""
    out = []
    for kind in KINDS:
        if kind in what:
            out += (
                [Entry("M", i, j) for i in range(1, n + 1) for j in range(i, n + 1)]
                if kind == "M"
                else [Entry(kind, i) for i in range(1, n + 1)]
            )
    return out


@dataclass
class EquationFile:
    """joints: name → "revolute" | "prismatic" (in order); units: symbol name → Units;
    equations: :class:`Entry` → (expression, line number, text), in the order of the file;
    symbols: name → symbol; aliases: a robot's name → the file's name for it (from the
    renaming), used in findings."""

    path: str
    joints: dict[str, str] = field(default_factory=dict)
    units: dict[str, Units] = field(default_factory=dict)
    equations: dict[Entry, tuple[sp.Expr, int, str]] = field(default_factory=dict)
    symbols: dict[str, sp.Symbol] = field(default_factory=dict)
    aliases: dict[str, str] = field(default_factory=dict)
    #: the name each equation has in the file (M21 for the entry M12), used in findings
    labels: dict[Entry, str] = field(default_factory=dict)

    def label(self, entry: Entry) -> str:
        return self.labels.get(entry, entry.name)


def _error(path: str, line: int, message: str) -> SymdynError:
    return SymdynError(path, f"line {line}", message)


def read_equations(
    text: str,
    path: str = "<equations>",
    *,
    declared: Mapping[str, tuple[sp.Symbol, Units | None]] | None = None,
    joints: Mapping[str, str] | None = None,
    rename: Mapping[str, str] | None = None,
) -> EquationFile:
    """Parse an equation file. ``declared``/``joints`` pre-declare names (from a robot);
    ``rename`` maps names of the file to declared ones (a joint's _dot/_ddot follow it)."""
    eq = _predeclared(path, declared, joints)
    pending = _read_statements(eq, text, joints)
    names = _equation_names(eq, joints, rename)
    _parse_equations(eq, pending, names)
    eq.symbols = names
    return eq


def _predeclared(path: str, declared, joints) -> EquationFile:
    """An equation file holding the names declared beforehand (a robot's), and g (m/s^2) unless given."""
    eq = EquationFile(path)
    for name, kind in (joints or {}).items():
        eq.joints[name] = kind
    for name, (sym, unit) in (declared or {}).items():
        eq.symbols[name] = sym
        if unit is not None:
            eq.units[name] = unit
    if "g" not in eq.units and "g" not in eq.symbols:
        eq.symbols["g"] = sp.Symbol("g")
        eq.units["g"] = (Fraction(0), Fraction(1), Fraction(-2))
    return eq


def _read_statements(eq: EquationFile, text: str, joints) -> list[tuple[int, str, str, str]]:
    """The file's lines: its joint and units declarations made in ``eq``; its equations returned
    as (line number, kind, digits, expression), parsed once every name is known."""
    pending: list[tuple[int, str, str, str]] = []
    declared_here: set[str] = set()
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        words = line.split(None, 1)
        if words[0] == "joint":
            _declare_joint(eq, number, line, joints, declared_here)
        elif words[0] == "units":
            _declare_units(eq, number, words[1] if len(words) > 1 else "")
        elif re.match(r"(tau|M|V|G)[0-9_]+\s*=", line):
            m = re.match(r"(tau|M|V|G)([0-9_]+)\s*=(.*)$", line)
            pending.append((number, m.group(1), m.group(2), m.group(3)))
        else:
            raise _error(
                eq.path,
                number,
                f"malformed line {line[:40]!r} (expected 'joint', 'units', 'tauN = ...', "
                "'MIJ = ...', 'VN = ...' or 'GN = ...')",
            )
    return pending


def _declare_joint(eq: EquationFile, number: int, line: str, joints, declared_here: set[str]) -> None:
    """A ``joint NAME revolute|prismatic`` line: the joint, its _dot and _ddot, with their units
    (a robot's own joint, declared again with its kind, is the same joint)."""
    m = re.fullmatch(r"joint\s+([A-Za-z][A-Za-z0-9_]*)\s+(revolute|prismatic)", line)
    if not m:
        raise _error(eq.path, number, f"malformed joint declaration {line!r} (write: joint NAME revolute|prismatic)")
    name, kind = m.groups()
    if (joints or {}).get(name) == kind and name not in declared_here:
        declared_here.add(name)  # the robot's own joint name, declared again: the same joint
        return
    if name in eq.joints or name in eq.symbols:
        raise _error(eq.path, number, f"{name!r} is declared twice")
    eq.joints[name] = kind
    unit = (Fraction(0),) * 3 if kind == "revolute" else (Fraction(0), Fraction(1), Fraction(0))
    for suffix, ds in (("", 0), ("_dot", 1), ("_ddot", 2)):
        eq.symbols[name + suffix] = sp.Symbol(name + suffix)
        eq.units[name + suffix] = _mul(unit, (Fraction(0), Fraction(0), Fraction(1)), -ds)


def _declare_units(eq: EquationFile, number: int, body: str) -> None:
    """A ``units NAME=UNIT, ...`` line: each name's units (the name declared, if it was not)."""
    for item in filter(None, (x.strip() for x in body.split(","))):
        name, eqs, unit = item.partition("=")
        name = name.strip()
        if not eqs or not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name):
            raise _error(eq.path, number, f"malformed units declaration {item!r} (write: units NAME=UNIT, ...)")
        try:
            eq.units[name] = parse_units(unit)
        except ValueError as exc:
            raise _error(eq.path, number, f"{name}: {exc}") from None
        eq.symbols.setdefault(name, sp.Symbol(name))


def _equation_names(eq: EquationFile, joints, rename) -> dict[str, sp.Symbol]:
    """Name -> symbol for the equations: the declared names, with the file's own joints mapped
    onto the robot's (:func:`_map_file_joints`) and the names ``rename`` maps."""
    names = dict(eq.symbols)
    mapping = dict(rename or {})
    robot_joints = list(joints or {})
    file_joints = [j for j in eq.joints if j not in robot_joints]
    if robot_joints and file_joints:
        _map_file_joints(eq, mapping, robot_joints, file_joints)
    for old, new in mapping.items():
        _rename(eq, names, old, new)
    return names


def _map_file_joints(
    eq: EquationFile, mapping: dict[str, str], robot_joints: list[str], file_joints: list[str]
) -> None:
    """With a robot, the file's own joint lines name the robot's joints in order (tau1 is joint 1)
    unless --rename maps them (into ``mapping``); their kinds must agree."""
    path = eq.path
    if len(file_joints) != len(robot_joints):
        raise SymdynError(
            path,
            "joint",
            f"the file declares {len(file_joints)} "
            f"joint{'s' if len(file_joints) != 1 else ''} "
            f"({', '.join(file_joints)}), the robot has {len(robot_joints)}",
        )
    for k, fj in enumerate(file_joints):
        target = mapping.setdefault(fj, robot_joints[k])
        if target in eq.joints and eq.joints[target] != eq.joints[fj]:
            raise SymdynError(
                path,
                "joint",
                f"{fj} is declared {eq.joints[fj]}, but the robot's joint {target} is {eq.joints[target]}",
            )
        del eq.joints[fj]


def _rename(eq: EquationFile, names: dict[str, sp.Symbol], old: str, new: str) -> None:
    """The file's name ``old`` stands for the robot's ``new`` (a joint's _dot and _ddot follow it)."""
    if new not in names:
        raise SymdynError(eq.path, "--rename", f"{old}={new}: {new!r} is not a name of the robot")
    names[old] = names[new]
    eq.aliases[names[new].name] = old
    if new in eq.units:
        eq.units[old] = eq.units[new]
    m = re.fullmatch(r"q(\d+)", new)
    if m:  # theta1=q1 also maps theta1_dot -> qd1 and theta1_ddot -> qdd1, over the file's own
        for suffix, rate in (("_dot", f"qd{m.group(1)}"), ("_ddot", f"qdd{m.group(1)}")):
            if rate in names:
                names[old + suffix] = names[rate]
                eq.aliases[names[rate].name] = old + suffix
                if rate in eq.units:
                    eq.units[old + suffix] = eq.units[rate]


def _parse_equations(eq: EquationFile, pending: list[tuple[int, str, str, str]], names: dict[str, sp.Symbol]) -> None:
    """Each equation parsed into ``eq``: the entry it names (each once), its expression (not empty,
    not too large to expand and grade)."""
    path = eq.path
    n = len(eq.joints)
    for number, kind, digits, body in pending:
        entry = _entry(path, number, kind, digits, n)
        label = f"{kind}{digits}"
        if entry in eq.equations:
            first = eq.equations[entry][1]
            raise _error(
                path,
                number,
                f"{label} is given twice (line {first} gives {entry.name})"
                if label != entry.name or kind == "M"
                else f"{label} is given twice",
            )
        if not body.strip():
            raise _error(path, number, f"{label}: empty expression")
        try:
            expr = parse_expression(body, names, rules=RULES)
        except ExpressionError as exc:
            raise _error(path, number, f"{label}: {exc}") from None
        terms = expansion_bound(expr)
        if terms > MAX_EXPANDED_TERMS:
            raise _error(
                path,
                number,
                f"{label}: too large to grade: expanding it gives up to {terms:.3g} terms "
                f"(at most {MAX_EXPANDED_TERMS}; a joint torque of an arm has a few hundred)",
            )
        eq.equations[entry] = (expr, number, body.strip())
        eq.labels[entry] = label if kind != "tau" else entry.name


def _entry(path: str, number: int, kind: str, digits: str, n: int) -> Entry:
    """The entry a line names: tau3, V3, G3; M12 (up to 9 joints), M1_12; M21 is M12."""
    joints = f"{n} joint{'s' if n != 1 else ''} declared"
    if kind != "M":
        if not digits.isdigit():
            raise _error(path, number, f"malformed name {kind}{digits} (write {kind}N with the joint number N)")
        i = int(digits)
        if not 1 <= i <= n:
            raise _error(path, number, f"{kind}{digits}: there is no joint {i} ({joints})")
        return Entry(kind, i)
    m = re.fullmatch(r"([0-9]+)_([0-9]+)", digits) or (re.fullmatch(r"([0-9])([0-9])", digits) if n <= 9 else None)
    if not m:
        raise _error(
            path,
            number,
            f"malformed name M{digits} (write MIJ for the entry in row I, column J, or MI_J"
            f"{' above 9 joints' if n > 9 else ''})",
        )
    i, j = int(m.group(1)), int(m.group(2))
    for k in (i, j):
        if not 1 <= k <= n:
            raise _error(path, number, f"M{digits}: there is no joint {k} ({joints})")
    return Entry("M", min(i, j), max(i, j))


@dataclass(frozen=True)
class Finding:
    equation: str
    term: str
    kind: str  # "units" | "unlike-sum" | "angle" | "missing" | "extra" | "coefficient" | "sign" | "absent"
    found: str
    expected: str

    def line(self) -> str:
        if self.kind == "absent":
            return f"{self.equation}: no equation: the file gives none for {self.equation}"
        if self.term == "1" and self.kind in ("coefficient", "sign"):  # a term free of rates and g (an M entry)
            what = "sign error" if self.kind == "sign" else "wrong value"
            return f"{self.equation}: {what}: found {self.found}, expected {self.expected}"
        if self.kind == "units":
            return f"{self.equation}: term {self.term} has units {self.found}, expected {self.expected}"
        if self.kind == "unlike-sum":
            return f"{self.equation}: sum {self.term} adds unlike units ({self.found}); {self.expected}"
        if self.kind == "angle":
            return f"{self.equation}: argument of {self.term} has units {self.found}, expected {self.expected}"
        if self.kind == "missing":
            return f"{self.equation}: missing term {self.expected}"
        if self.kind == "extra":
            return f"{self.equation}: extra term {self.found} (not in the derived equation)"
        if self.kind == "sign":
            return f"{self.equation}: sign error in the {self.term} term: found {self.found}, expected {self.expected}"
        return (
            f"{self.equation}: wrong coefficient of the {self.term} term: found {self.found}, expected {self.expected}"
        )

    def as_dict(self) -> dict:
        return {
            "equation": self.equation,
            "term": self.term,
            "kind": self.kind,
            "found": self.found,
            "expected": self.expected,
        }


class _Dims:
    """Units of expressions; records sums of unlike units and non-dimensionless angles."""

    def __init__(self, units: Mapping[sp.Symbol, Units], equation: str):
        self.units = units
        self.equation = equation
        self.findings: list[Finding] = []

    def of(self, e: sp.Expr) -> Units | None:
        if e.is_zero:  # 0 has every unit
            return None
        if e.is_Number or e in (sp.pi, sp.E):
            return ONE
        if e.is_Symbol:
            return self.units.get(e)
        if e.is_Mul:
            out = ONE
            for a in e.args:
                u = self.of(a)
                if u is None:
                    return None
                out = _mul(out, u)
            return out
        if e.is_Pow:
            u = self.of(e.base)
            if u is None or not e.exp.is_Rational:
                return None if u is None else ONE
            return _mul(ONE, u, Fraction(int(e.exp.p), int(e.exp.q)))
        if e.is_Add:
            parts = [self.of(a) for a in e.args]
            known = [u for u in parts if u is not None]
            if len(set(known)) > 1:
                shown = " + ".join(format_units(u) for u in dict.fromkeys(known))
                self.findings.append(
                    Finding(self.equation, str(e), "unlike-sum", shown, "the terms of a sum must have the same units")
                )
            return known[0] if known else None
        if isinstance(e, (sp.sin, sp.cos, sp.tan)):
            u = self.of(e.args[0])
            if u is not None and u != ONE:
                self.findings.append(
                    Finding(self.equation, str(e.func), "angle", format_units(u), "1 (an angle in rad)")
                )
            return ONE
        if isinstance(e, sp.sign):
            self.of(e.args[0])
            return ONE
        return None


def _expected_units(eq: EquationFile, entry: Entry) -> Units:
    """The units of an entry: joint i's generalised force (kg m^2/s^2 or kg m/s^2); for M_ij
    that force per unit of q̈_j (kg m^2, kg m or kg)."""
    kinds = list(eq.joints.values())
    force = TORQUE if kinds[entry.i - 1] == "revolute" else FORCE
    if entry.kind != "M":
        return force
    accel = (Fraction(0), Fraction(0) if kinds[entry.j - 1] == "revolute" else Fraction(1), Fraction(-2))
    return _mul(force, accel, -1)


def _dimensional(eq: EquationFile) -> tuple[list[Finding], dict[Entry, list[sp.Expr]]]:
    """The unit findings of every equation, and per equation the expanded terms that have the
    wrong units or a trigonometric function of a dimensioned argument (left out of the
    comparison: they are reported already)."""
    units = {eq.symbols[name]: u for name, u in eq.units.items() if name in eq.symbols}
    out: list[Finding] = []
    inconsistent: dict[Entry, list[sp.Expr]] = {}
    for entry in sorted(eq.equations, key=Entry.key):
        expr, _, _ = eq.equations[entry]
        name = eq.label(entry)
        expected = _expected_units(eq, entry)
        dims = _Dims(units, name)
        for sub in sp.Add.make_args(expr):  # sums inside each unexpanded term (the terms themselves are judged below)
            dims.of(sub)
        bad = inconsistent.setdefault(entry, [])
        for term in sp.Add.make_args(sp.expand(expr)):
            term_dims = _Dims(units, name)
            u = term_dims.of(term)
            if u is not None and u != expected:
                kind = _expected_name(expected)
                out.append(
                    Finding(
                        name,
                        str(term),
                        "units",
                        format_units(u),
                        f"{format_units(expected)}{f' ({kind})' if kind else ''}",
                    )
                )
            if (u is not None and u != expected) or any(f.kind == "angle" for f in term_dims.findings):
                bad.append(term)
        seen = set()
        for f in dims.findings:
            if (f.kind, f.term) not in seen:
                seen.add((f.kind, f.term))
                out.append(f)
    return out, inconsistent


def _absent(eq: EquationFile, what: tuple[str, ...]) -> list[Finding]:
    """A finding for every equation of the kinds ``what`` that the file does not give."""
    return [
        Finding(e.name, "", "absent", "", f"an equation {e.name} = ...")
        for e in entries_of(what, len(eq.joints))
        if e not in eq.equations
    ]


# -- comparison with a derivation ------------------------------------------------------------------


def _normal(e: sp.Expr) -> sp.Expr:
    return sp.expand(sp.expand_trig(sp.expand(e)))


def _by_rates(e: sp.Expr, rates: list[sp.Symbol]) -> dict[sp.Expr, sp.Expr]:
    """e = Σ key·coefficient with key a monomial of q̇, q̈ and g (1 for the rest)."""
    out: dict[sp.Expr, sp.Expr] = {}
    for term in sp.Add.make_args(_normal(e)):
        key, coeff = sp.S.One, sp.S.One
        for factor in sp.Mul.make_args(term):
            base = factor.base if factor.is_Pow else factor
            if base in rates or (isinstance(base, sp.sign) and base.args[0] in rates):
                key *= factor
            else:
                coeff *= factor
        out[key] = out.get(key, sp.S.Zero) + coeff
    return {k: v for k, v in out.items() if sp.simplify(v) != 0}


def _compare(
    eq: EquationFile, dyn, rates: list[sp.Symbol], inconsistent: Mapping[Entry, list[sp.Expr]] | None = None
) -> list[Finding]:
    """Missing, extra, wrong and sign-flipped terms, by q̇/q̈/g monomial. The terms with unit
    errors (``inconsistent``) are reported as units already: they and the monomials they fall
    under are left out, every other monomial of the equation is compared."""
    out = []
    for entry in sorted(eq.equations, key=Entry.key):
        name = eq.label(entry)
        bad = (inconsistent or {}).get(entry, [])
        expr = sp.expand(eq.equations[entry][0])
        skip = set()
        for term in bad:
            expr -= term
            skip.update(_by_rates(term, rates))
        got = _by_rates(expr, rates)
        want = _by_rates(entry.derived(dyn), rates)
        for key in sorted((set(got) | set(want)) - skip, key=sp.default_sort_key):
            g, w = got.get(key), want.get(key)
            if g is None:
                out.append(Finding(name, str(key), "missing", "0", str(sp.factor_terms(w * key))))
            elif w is None:
                out.append(Finding(name, str(key), "extra", str(sp.factor_terms(g * key)), "0"))
            elif sp.simplify(g - w) != 0:
                kind = "sign" if sp.simplify(g + w) == 0 else "coefficient"
                out.append(Finding(name, str(key), kind, str(sp.factor_terms(g)), str(sp.factor_terms(w))))
    return out


def robot_names(robot, dyn) -> tuple[dict[str, tuple[sp.Symbol, Units | None]], dict[str, str]]:
    """Names a robot declares for an equation file: q1, qd1, qdd1, … and its non-constant
    parameters, with units from their roles (masses kg, lengths m, inertias kg m^2, angles)."""
    declared: dict[str, tuple[sp.Symbol, Units | None]] = {}
    joints: dict[str, str] = {}
    for i, link in enumerate(robot.links):
        kind = link.joint
        joints[f"q{i + 1}"] = kind
        base = ONE if kind == "revolute" else (Fraction(0), Fraction(1), Fraction(0))
        for sym, ds in ((dyn.q[i], 0), (dyn.qd[i], 1), (dyn.qdd[i], 2)):
            declared[sym.name] = (sym, _mul(base, (Fraction(0), Fraction(0), Fraction(1)), -ds))
    roles: dict[sp.Symbol, Units] = {}

    def role(expr, unit):
        e = sp.sympify(expr)
        if e.is_Symbol:
            roles.setdefault(e, unit)
        elif e.is_Mul and len(e.args) == 2 and e.args[0].is_Number and e.args[1].is_Symbol:
            roles.setdefault(e.args[1], unit)

    kgm2 = (Fraction(1), Fraction(2), Fraction(0))
    metre = (Fraction(0), Fraction(1), Fraction(0))
    for link in robot.links:
        role(link.mass, (Fraction(1), Fraction(0), Fraction(0)))
        for c in link.com:
            role(c, metre)
        for e in link.inertia:
            role(e, kgm2)
        if link.dh is not None:
            role(link.dh.a, metre)
            role(link.dh.d, metre)
            role(link.dh.alpha, ONE)
            role(link.dh.theta, ONE)
    for gcomp in robot.gravity:
        role(gcomp, (Fraction(0), Fraction(1), Fraction(-2)))
    for p in robot.parameters:
        declared[p.name] = (p.symbol, roles.get(p.symbol))
    return declared, joints


@dataclass(frozen=True)
class Grading:
    """What grading a file found (``findings``) and which of its equations it checked
    (``checked``: names in order), against which robot (``robot``: its name, or None)."""

    path: str
    findings: list[Finding]
    checked: tuple[str, ...]
    robot: str | None = None

    def verdict(self) -> str:
        """The one line for a file with no findings: which equations were checked, and how."""
        names = list(self.checked)
        shown = ", ".join(names) if len(names) <= 8 else f"{', '.join(names[:6])}, ... ({len(names)} equations)"
        if self.robot is None:
            return (
                f"{self.path}: every equation checked and found right: the units of {shown} (--robot also compares "
                "every term)"
            )
        return (
            f"{self.path}: every equation checked and found right: {shown}, term by term against {self.robot}'s "
            "derivation"
        )


def grading(
    text: str, path: str, *, robot=None, rename: Mapping[str, str] | None = None, what: tuple[str, ...] = ("tau",)
) -> Grading:
    """Grade the equation file ``text``: dimensional findings, and with ``robot`` the comparison
    with its derivation; each equation of the kinds ``what`` (:data:`KINDS`) that the file
    leaves out is a finding too."""
    unknown = [w for w in what if w not in KINDS]
    if unknown or not what:
        raise SymdynError(
            None, "--what", f"unknown kind {unknown[0] if unknown else '(none)'!r} (choose from {', '.join(KINDS)})"
        )
    if robot is None:
        eq = read_equations(text, path)
        if not eq.joints:
            raise SymdynError(path, "", "no joint declared (write: joint NAME revolute|prismatic)")
        findings = _dimensional(eq)[0] + _absent(eq, what)
    else:
        from .derive import derive

        dyn = derive(robot, cartesian="composed", fold_constants=False)  # parameters stay names, with units
        declared, joints = robot_names(robot, dyn)
        eq = read_equations(text, path, declared=declared, joints=joints, rename=rename)
        found, inconsistent = _dimensional(eq)
        rates = list(dyn.qd) + list(dyn.qdd) + [p.symbol for p in robot.parameters if p.name == "g"]
        findings = [
            _in_file_names(f, eq.aliases) for f in found + _compare(eq, dyn, rates, inconsistent) + _absent(eq, what)
        ]
    return Grading(
        path,
        findings,
        tuple(eq.label(e) for e in sorted(eq.equations, key=Entry.key)),
        None if robot is None else robot.name,
    )


def grade(
    text: str, path: str, *, robot=None, rename: Mapping[str, str] | None = None, what: tuple[str, ...] = ("tau",)
) -> list[Finding]:
    """Every finding for the equation file ``text`` (:func:`grading`)."""
    return grading(text, path, robot=robot, rename=rename, what=what).findings


def _in_file_names(f: Finding, aliases: Mapping[str, str]) -> Finding:
    """The finding written with the file's names (theta1_dot rather than qd1)."""
    if not aliases:
        return f
    pattern = re.compile(r"\b(" + "|".join(map(re.escape, sorted(aliases, key=len, reverse=True))) + r")\b")

    def sub(text: str) -> str:
        return pattern.sub(lambda m: aliases[m.group(1)], text)

    return Finding(f.equation, sub(f.term), f.kind, sub(f.found), sub(f.expected))


def plain_equations(dyn, what: tuple[str, ...] = ("tau",)) -> str:
    """The derived equations as an equation file (the plain-text twin of ``symdyn latex``):
    the kinds ``what`` of :data:`KINDS` (M as its upper triangle)."""
    lines = [
        f"# {dyn.robot.name}: tau = M(q) qdd + V(q, qd) + G(q) + F(qd), derived by symdyn",
        f"# joints q1..q{dyn.dof} (rates qd1.., accelerations qdd1..) and parameters come from the description",
    ]
    for entry in entries_of(tuple(what), dyn.dof):
        lines.append(f"{entry.name} = {sp.sstr(entry.derived(dyn))}")
    return "\n".join(lines) + "\n"


def report(findings: list[Finding], as_json: bool) -> str:
    if as_json:
        return json.dumps([f.as_dict() for f in findings], indent=2) + "\n"
    return "".join(f.line() + "\n" for f in findings)
