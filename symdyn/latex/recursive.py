"""The recursive form: the dynamics as numbered equations with named intermediates.

What Craig writes when he works Example 6.7 by hand, for robots whose closed forms are too
large to read (above 3 dof, or an expanded entry over :data:`CLOSED_TERMS` terms):

* τ by the iterative Newton–Euler recursion: outward (6.45)–(6.50), ⁱωᵢ, ⁱω̇ᵢ, ⁱv̇ᵢ, ⁱv̇_Cᵢ,
  ⁱFᵢ and ⁱNᵢ over the parents, prismatic joints by (6.33)–(6.35); inward (6.51)–(6.53), ⁱfᵢ
  and ⁱnᵢ over the children; τᵢ = ⁱnᵢ · Ẑ (or ⁱfᵢ · Ẑ), plus the drive's armature and friction;
* M by the composite bodies (:mod:`symdyn.dynamics.composite`): m̄ᵢ (mass), ⁱhᵢ (first moment) and
  ⁱJᵢ (inertia about the origin of {i}) of links i … n, and the force and moment ⁱf̂ⱼ, ⁱn̂ⱼ that
  give composite body j a unit acceleration of joint j, carried inward to each ancestor i:
  M_ij = ⁱn̂ⱼ · Ẑ (or ⁱf̂ⱼ · Ẑ);
* G (6.62) from the composite first moments and ⁱg = Rᵀ ᵖg, the gravity vector in {i}:
  G_i = −(ⁱhᵢ × ⁱg) · Ẑ (revolute) or −m̄ᵢ ⁱg · Ẑ (prismatic).

The recursions are the code generator's own (:func:`symdyn.dynamics.newton_euler.outward`,
:func:`~symdyn.dynamics.newton_euler.inward`, :func:`~symdyn.dynamics.composite.mass_matrix`),
run on :class:`Equations`, a pool that names each labelled quantity's components instead of
keeping the code's temporaries. Every component is expanded over the previous names, so it is
a short sum; zero components vanish and numbers fold; a component that is a joint variable or a
name already defined is used as it is. Only the intermediates the requested terms need are
written, each once, in the order the recursion computes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from .. import progress
from ..dynamics.composite import composite_bodies, mass_matrix
from ..dynamics.newton_euler import cross, newton_euler
from .notation import DecimalPrinter, displayed_length

__all__ = ["Equations", "Equation", "recursive_sections", "RECURSIVE", "CLOSED_TERMS"]

#: the terms the recursive form writes
RECURSIVE = ("tau", "M", "G", "F")
#: an expanded entry of more terms than this reads better as the recursion (the auto form)
CLOSED_TERMS = 60

_PREFIX = "~"  # of the names' sympy symbols (printed through Equations.latex)
_AXES = "xyz"
_INERTIA = ("xx", "xy", "xz", "yy", "yz", "zz")
#: label → (LaTeX of the quantity of link i, 1-based; components as a subscript after a comma)
_QUANTITY = {
    "w": ("{{}}^{{{i}}}\\omega_{{{i}{c}}}", _AXES),
    "wd": ("{{}}^{{{i}}}\\dot{{\\omega}}_{{{i}{c}}}", _AXES),
    "vd": ("{{}}^{{{i}}}\\dot{{v}}_{{{i}{c}}}", _AXES),
    "vcd": ("{{}}^{{{i}}}\\dot{{v}}_{{C_{{{i}}}{c}}}", _AXES),
    "F": ("{{}}^{{{i}}}F_{{{i}{c}}}", _AXES),
    "N": ("{{}}^{{{i}}}N_{{{i}{c}}}", _AXES),
    "f": ("{{}}^{{{i}}}f_{{{i}{c}}}", _AXES),
    "n": ("{{}}^{{{i}}}n_{{{i}{c}}}", _AXES),
    "mu": ("\\bar{{m}}_{{{i}{c}}}", ("",)),
    "ms": ("{{}}^{{{i}}}h_{{{i}{c}}}", _AXES),
    "J": ("{{}}^{{{i}}}J_{{{i}{c}}}", _INERTIA),
    "f_unit": ("{{}}^{{{i}}}\\hat{{f}}_{{{j}{c}}}", _AXES),
    "n_unit": ("{{}}^{{{i}}}\\hat{{n}}_{{{j}{c}}}", _AXES),
    "g": ("{{}}^{{{i}}}g_{{{c}}}", _AXES),
}


def quantity_latex(label: tuple, component: str | None) -> str:
    """The LaTeX name of a labelled quantity (component None: the whole vector), e.g.
    ("w", 1) (link 2, 0-based) → {}^{2}\\omega_{2}, and with component "x" → {}^{2}\\omega_{2,x}."""
    pattern, _ = _QUANTITY[label[0]]
    i = label[1] + 1
    j = label[2] + 1 if len(label) > 2 else ""
    c = "" if not component else ("," + component if label[0] not in ("g",) else component)
    text = pattern.format(i=i, j=j, c=c)
    return text.replace("_{}", "")


@dataclass
class Equation:
    """One labelled quantity: per component, what later equations use (a name, or the value
    itself when it is 0, a joint variable, a number or a name already defined) and its value."""

    label: tuple
    section: str
    used: list[sp.Expr]
    values: list[sp.Expr]


class Equations:
    """A pool with the interface of :class:`~symdyn.dynamics.temporaries.Temporaries` that keeps
    the recursion's labelled quantities as equations: ``vector(v, label)`` names the components,
    anything unlabelled stays inline."""

    plain = True  # rotations as R J Rᵀ (:func:`symdyn.dynamics.composite._rotated`)

    def __init__(self):
        self.equations: list[Equation] = []
        self.definitions: dict[sp.Symbol, sp.Expr] = {}
        self.latex: dict[sp.Symbol, str] = {}
        self._by_value: dict[tuple[str, sp.Expr], sp.Symbol] = {}
        self._defined_by: dict[sp.Symbol, Equation] = {}
        self.section = ""

    def __call__(self, expr):
        return sp.sympify(expr)

    def vector(self, v, label: tuple | None = None) -> sp.Matrix:
        if label is None:
            return sp.Matrix([sp.sympify(e) for e in v])
        return sp.Matrix(self._named(list(v), label))

    def quantity(self, expr, label: tuple):
        return self._named([expr], label)[0]

    def _named(self, values: list, label: tuple) -> list[sp.Expr]:
        _, components = _QUANTITY[label[0]]
        eq = Equation(label, self.section, [], [])
        for value, component in zip(values, components):
            value = _pythagoras(sp.expand(_folded(sp.sympify(value))))
            eq.values.append(value)
            eq.used.append(self._use(value, label, component, eq))
        self.equations.append(eq)
        return eq.used

    def _use(self, value: sp.Expr, label: tuple, component: str, eq: Equation) -> sp.Expr:
        """What later equations read for ``value``: itself when trivial, an earlier name, or a new one."""
        if value.is_Atom or (-value).is_Atom:
            return value
        kind = label[0]  # one name for equal values of one kind (two links' ω, M's and G's first moments)
        if (kind, value) in self._by_value:
            return self._by_value[(kind, value)]
        if (kind, -value) in self._by_value:
            return -self._by_value[(kind, -value)]
        sym = sp.Symbol(f"{_PREFIX}{len(self.definitions)}", real=True)
        self.definitions[sym] = value
        self.latex[sym] = quantity_latex(label, component)
        self._by_value[(kind, value)] = sym
        self._defined_by[sym] = eq
        return sym

    def defines(self, eq: Equation) -> list[tuple[int, sp.Symbol]]:
        """(component, name) of the names ``eq`` defines."""
        return [(k, u) for k, u in enumerate(eq.used) if isinstance(u, sp.Symbol) and self._defined_by.get(u) is eq]

    def needed(self, roots) -> set[sp.Symbol]:
        """The names the expressions ``roots`` read, through the definitions."""
        seen: set[sp.Symbol] = set()
        stack = [s for r in roots for s in sp.sympify(r).free_symbols if s in self.definitions]
        while stack:
            s = stack.pop()
            if s in seen:
                continue
            seen.add(s)
            stack.extend(t for t in self.definitions[s].free_symbols if t in self.definitions and t not in seen)
        return seen


def _folded(value: sp.Expr) -> sp.Expr:
    """The functions of numbers (cos of a URDF's fixed angle, √2) as decimals."""
    numbers = {
        f: sp.Float(f.evalf(17), 17) for f in value.atoms(sp.Function, sp.Pow) if f.is_number and not f.is_Rational
    }
    return value.xreplace(numbers) if numbers else value


def _pythagoras(value: sp.Expr) -> sp.Expr:
    """a s² + a c² → a for the terms a that multiply both the squared sine and cosine of an angle
    (a rotation of equal moments of inertia)."""
    for arg in sorted({f.args[0] for f in value.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key):
        s2, c2 = sp.sin(arg) ** 2, sp.cos(arg) ** 2
        common = set(sp.Add.make_args(value.coeff(s2))) & set(sp.Add.make_args(value.coeff(c2))) - {sp.S.Zero}
        if common:
            a = sp.Add(*common)
            value = sp.expand(value - a * (s2 + c2) + a)
    return value


@dataclass
class Recursion:
    """The equations of the requested terms and, per term, its entries over their names."""

    pool: Equations
    outputs: dict[str, object] = field(default_factory=dict)


def build(dyn, items) -> Recursion:
    """Run the recursions of ``items`` (of :data:`RECURSIVE`) on one :class:`Equations`, in
    document order, so that an intermediate two terms share is defined by the first."""
    chain = dyn.chain
    pool = Equations()
    rec = Recursion(pool)
    n = chain.dof
    for item in items:
        pool.section = item
        if item == "tau":  # (6.45)-(6.53), prismatic (6.33)-(6.35)
            tau = newton_euler(chain, dyn.qd, dyn.qdd, pool)
            rec.outputs["tau"] = [tau[i] + chain.frames[i].armature * dyn.qdd[i] + dyn.F[i] for i in range(n)]
        elif item == "M":  # the composite-rigid-body recursion
            rec.outputs["M"] = mass_matrix(chain, pool)
        elif item == "G":  # (6.62) from the composite first moments
            rec.outputs["G"] = gravity(chain, pool)
        elif item == "F":
            rec.outputs["F"] = list(dyn.F)
    return rec


def gravity(chain, pool: Equations) -> list[sp.Expr]:
    """G_i = −(ⁱhᵢ × ⁱg) · Ẑ (revolute), −m̄ᵢ ⁱg · Ẑ (prismatic), with ⁱg = Rᵀ ᵖg outward from
    the gravity vector in {0} (the composite form of (6.62), :mod:`symdyn.dynamics.composite`)."""
    mu, ms, _ = composite_bodies(chain, pool, inertia=False)
    g0 = sp.Matrix(chain.gravity)
    gs: list[sp.Matrix] = []
    G = []
    for i, frame in enumerate(chain.frames):
        p_i = chain.parent(i)
        R, _ = frame.pose()
        g = pool.vector(R.T * (g0 if p_i < 0 else gs[p_i]), label=("g", i))
        gs.append(g)
        G.append(-cross(ms[i], g)[2] if frame.revolute else -mu[i] * g[2])
    return G


def recursive_sections(dyn, printer, items, closed_block, lines, titles, width: int) -> list[dict]:
    """The sections of the recursive form: per term, its equations grouped as the recursion
    runs (the ``groups`` of the template's ``recursive`` block), then its entries.

    closed_block: writes F as the closed form does; lines(printer, value): an entry's display
    lines; titles: each term's (title, equation numbers); width: typeset characters a line."""
    rec = build(dyn, items)
    pool = rec.pool
    printer = DecimalPrinter({**printer.names, **pool.latex}, printer.dof, printer.revolute)
    roots = [e for out in rec.outputs.values() for e in (out if isinstance(out, list) else list(out))]
    live = pool.needed(roots)
    sections = []
    shown: set[tuple] = set()  # labels written (a quantity two terms share, by the first)
    for item in items:
        title, eq = titles[item]
        if item == "F":
            block = closed_block(printer, "F", sp.Matrix(rec.outputs["F"]))
            sections.append({"title": title, "equation": eq, "block": block})
            progress.step(item)
            continue
        groups = []
        for heading, labels in _GROUPS[item]:
            rows = []
            for e in pool.equations:
                if e.section == item and e.label[0] in labels and e.label not in shown:
                    rows += _equation_rows(pool, e, live, printer, lines, width)
                    shown.add(e.label)
            if rows:
                groups.append({"heading": heading, "rows": _finished(rows)})
        groups.append(
            {"heading": _ENTRIES[item], "rows": _finished(_entry_rows(dyn, item, rec.outputs[item], printer, lines))}
        )
        sections.append(
            {"title": title, "equation": _EQUATIONS.get(item, eq), "block": {"kind": "recursive", "groups": groups}}
        )
        progress.step(item)
    return sections


_GROUPS = {
    "tau": (
        (
            "Outward iterations, over the parents, (6.45)--(6.50); for prismatic joints, (6.33)--(6.35):",
            ("w", "wd", "vd", "vcd", "F", "N"),
        ),
        ("Inward iterations, over the children (6.51)--(6.52):", ("f", "n")),
    ),
    "M": (
        (
            "Composite bodies (links $i$ and all outboard of them): mass $\\bar m_i$, first moment "
            "${}^{i}h_i$ and inertia ${}^{i}J_i$ about the origin of $\\{i\\}$:",
            ("mu", "ms", "J"),
        ),
        (
            "A unit acceleration of joint $j$ moves composite body $j$ rigidly; the force "
            "${}^{j}\\hat f_j$ and moment ${}^{j}\\hat n_j$ it needs, carried inward to each "
            "ancestor $i$ (6.51)--(6.52):",
            ("f_unit", "n_unit"),
        ),
    ),
    "G": (
        (
            "Composite bodies: mass $\\bar m_i$ and first moment ${}^{i}h_i$ about the origin of $\\{i\\}$:",
            ("mu", "ms"),
        ),
        ("The gravity vector in each frame, ${}^{i}g = {}^{i-1}_{\\;i}R^T\\,{}^{i-1}g$:", ("g",)),
    ),
}
_ENTRIES = {
    "tau": "Joint torques (6.53), with the drives' armature and friction where the description has them:",
    "M": "Entries, $M_{ij} = {}^{i}\\hat n_j \\cdot \\hat Z$ for revolute joint $i$ (${}^{i}\\hat f_j \\cdot \\hat Z$ "
    "for prismatic), $j \\ge i$; $M$ is symmetric:",
    "G": "Entries, $G_i = -({}^{i}h_i \\times {}^{i}g) \\cdot \\hat Z$ (revolute), $-\\bar m_i\\,{}^{i}g \\cdot \\hat "
    "Z$ (prismatic):",
}
_EQUATIONS = {"tau": "(6.45)--(6.53)", "M": "(6.59)--(6.60), composite bodies", "G": "(6.62), composite bodies"}


def _equation_rows(pool: Equations, e: Equation, live: set, printer, lines, width: int) -> list[dict]:
    """align rows of one equation: a column (bmatrix) when every component is shown and short,
    else one component a row (those the terms need)."""
    defined = pool.defines(e)
    shown = [(k, s) for k, s in defined if s in live]
    if defined and not shown:
        return []  # nothing of it is needed
    if not defined and all(v == 0 for v in e.values):
        return []
    if len(shown) == len(defined):
        texts = [printer.doprint(v) for v in e.values]
        m = (
            [[texts[0], texts[1], texts[2]], [texts[1], texts[3], texts[4]], [texts[2], texts[4], texts[5]]]
            if e.label[0] == "J"
            else [texts]
        )
        if e.label[0] != "mu" and all(sum(displayed_length(t) + 4 for t in row) <= width - 12 for row in m):
            if e.label[0] == "J":
                body = " \\\\ ".join(" & ".join(r) for r in m)
                text = f"\\begin{{bmatrix}} {body} \\end{{bmatrix}}"
            else:  # a column, written as a transposed row
                text = f"\\begin{{bmatrix}} {' & '.join(texts)} \\end{{bmatrix}}^{{T}}"
            return [{"lhs": quantity_latex(e.label, None), "text": text, "first": True}]
    rows = []
    for k, s in shown:
        for m, line in enumerate(lines(printer, e.values[k])):
            rows.append({"lhs": pool.latex[s] if m == 0 else None, "text": line, "first": m == 0})
    return rows


def _entry_rows(dyn, item: str, out, printer, lines) -> list[dict]:
    rows = []
    n = dyn.chain.dof
    if item == "M":
        cells = [((i, j), out[i, j]) for i in range(n) for j in range(i, n) if out[i, j] != 0]
        lhs = {(i, j): f"M_{{{i + 1}{j + 1}}}" if n < 10 else f"M_{{{i + 1},{j + 1}}}" for (i, j), _ in cells}
    else:
        letter = "\\tau" if item == "tau" else "G"
        cells = [(i, v) for i, v in enumerate(out)]
        lhs = {i: f"{letter}_{{{i + 1}}}" for i, _ in cells}
    for key, value in cells:
        for m, line in enumerate(lines(printer, value)):
            rows.append({"lhs": lhs[key] if m == 0 else None, "text": line, "first": m == 0})
    return rows


def _finished(rows: list[dict]) -> list[dict]:
    """Rows with their line ends: every row but the last ends with \\\\; a number on the
    first row of each equation."""
    for k, r in enumerate(rows):
        r["last"] = k == len(rows) - 1
    return rows
