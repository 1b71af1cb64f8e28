"""LaTeX equations in the textbook's form, rendered through ``templates/latex/document.tex.j2``.

Each τ_i is grouped as (6.58): joint accelerations, then velocity products,
then squared velocities, then gravity, then friction. Matrices and vectors
are given as ``bmatrix`` when small and element by element otherwise; long
lines are broken inside ``align``. Constant parameters stay symbols, with a
table of their values.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import sympy as sp

from .. import progress
from .. import symbols as S
from .._version import __version__
from ..errors import SymdynError
from ..result import Dynamics
from ..symbols import velocity_pairs
from .notation import TextbookPrinter, displayed_length, symbol_names
from .recursive import CLOSED_TERMS, RECURSIVE, recursive_sections

__all__ = ["WHAT", "FORMS", "latex", "Piece"]

#: what can be asked for, in document order
WHAT = ("tau", "M", "V", "G", "F", "B", "C", "Cm", "Mx", "Vx", "Gx", "Bx", "Cx")
CARTESIAN = ("Mx", "Vx", "Gx", "Bx", "Cx")
FORMS = ("auto", "closed", "recursive")
METHOD_NAMES = {"newton_euler": "Newton--Euler", "lagrange": "Lagrangian"}
LINE_CHARS = 110  # LaTeX source characters per displayed line
PIECE_CHARS = 95  # typeset characters of a parenthesised coefficient beyond which it is broken across lines
DISPLAY_CHARS = 50  # typeset characters per line in the recursive form (its names are longer to write than to read)
BMATRIX_CHARS = 40  # largest entry shown inside a bmatrix

#: (title, equations): the equation numbers are the function registry's (symdyn/codegen/functions.py),
#: ranges with an en dash (a test holds the two together)
_TITLES = {
    "tau": ("Joint torques", "(6.58), (6.114)"),
    "M": ("Mass matrix $M(\\Theta)$", "(6.59)--(6.60)"),
    "V": ("Centrifugal and Coriolis terms $V(\\Theta, \\dot\\Theta)$", "(6.59), (6.61)"),
    "G": ("Gravity terms $G(\\Theta)$", "(6.59), (6.62)"),
    "F": ("Friction $F(\\dot\\Theta) = v\\dot\\Theta + c\\,\\operatorname{sgn}(\\dot\\Theta)$", "(6.110)--(6.112)"),
    "B": (
        "Coriolis coefficients $B(\\Theta)$, $V = B[\\dot\\Theta\\dot\\Theta] + C[\\dot\\Theta^2]$",
        "(6.63)--(6.64)",
    ),
    "C": ("Centrifugal coefficients $C(\\Theta)$", "(6.63), (6.65)"),
    "Cm": (
        "Christoffel form $C_m(\\Theta,\\dot\\Theta)$: $V = C_m\\dot\\Theta$, $\\dot M - 2C_m$ skew",
        "Exercise 6.17",
    ),
    "Mx": ("Cartesian mass matrix $M_x = J^{-T} M J^{-1}$", "(6.99)"),
    "Vx": ("Cartesian velocity terms $V_x$", "(6.99)"),
    "Gx": ("Cartesian gravity terms $G_x = J^{-T} G$", "(6.99)"),
    "Bx": ("Cartesian Coriolis coefficients $B_x$", "(6.105)--(6.106)"),
    "Cx": ("Cartesian centrifugal coefficients $C_x$", "(6.105), (6.107)"),
}
_LETTER = {
    "tau": "\\tau",
    "M": "M",
    "V": "V",
    "G": "G",
    "F": "F",
    "B": "B",
    "C": "C",
    "Cm": "C_{m}",
    "Mx": "M_{x}",
    "Vx": "V_{x}",
    "Gx": "G_{x}",
    "Bx": "B_{x}",
    "Cx": "C_{x}",
}


@dataclass(frozen=True)
class Piece:
    """One signed term of a displayed sum."""

    negative: bool
    text: str
    #: a parenthesised sum times a factor: () -> (its terms, the factor), to break it when it is too long
    parts: Callable[[], tuple[list["Piece"], str]] | None = None


def _signed(printer: TextbookPrinter, expr: sp.Expr) -> list[Piece]:
    """The terms of a sum, each with its sign pulled out."""
    pieces = []
    for term in sp.Add.make_args(sp.expand(expr)) if expr.is_Add else [expr]:
        if term == 0:
            continue
        negative = term.could_extract_minus_sign()
        pieces.append(Piece(negative, printer.doprint(-term if negative else term)))
    return pieces


def _coefficient_piece(printer: TextbookPrinter, coef: sp.Expr, factor: str) -> list[Piece]:
    """coef · factor: one piece, the coefficient parenthesised when it is a sum."""
    if coef == 0:
        return []
    if coef.is_Add:
        return [
            Piece(False, f"\\left({printer.doprint(coef)}\\right) {factor}", lambda: (_signed(printer, coef), factor))
        ]
    negative = coef.could_extract_minus_sign()
    c = -coef if negative else coef
    text = factor if c == 1 else f"{printer.doprint(c)} {factor}"
    return [Piece(negative, text)]


def _lines(pieces: list[Piece], width: int = LINE_CHARS, length=len, piece_chars: int = PIECE_CHARS) -> list[str]:
    """Join pieces with signs into displayed lines of at most ``width`` characters, as
    ``length`` counts them (the LaTeX source's by default); a parenthesised coefficient of more
    than ``piece_chars`` typeset characters is broken across lines."""
    if not pieces:
        return ["0"]
    lines, current = [], ""
    for k, p in enumerate(pieces):
        sign = ("- " if p.negative else "") if k == 0 else (" - " if p.negative else " + ")
        too_long = p.parts is not None and displayed_length(sign + p.text) > piece_chars
        inner, factor = _broken(p, width, length) if too_long else (None, "")
        if inner is not None:  # (a + b + ...) f over lines: \left( ... \right. \left. ... \right) f
            if current:
                lines.append(current)
            for m, line in enumerate(inner):
                opening = "\\left(" if m == 0 else "\\left. "
                closing = f"\\right) {factor}" if m == len(inner) - 1 else "\\right."
                lines.append((sign.strip() + " " if m == 0 and sign.strip() else "") + opening + line + closing)
            current = ""
            continue
        chunk = sign + p.text
        if current and length(current) + length(chunk) > width:
            lines.append(current)
            current = chunk.lstrip()
        else:
            current = current + chunk if current else chunk.lstrip()
    if current or not lines:
        lines.append(current)
    return lines


def _broken(p: Piece, width: int, length) -> tuple[list[str] | None, str]:
    """(the lines of a too long parenthesised coefficient's sum, or None when it fits one line; its factor)."""
    terms, factor = p.parts()
    inner = _lines(terms, width - 8, length)
    return (inner if len(inner) > 1 else None), factor


def _entry(printer, value: sp.Expr, motion=()) -> list[str]:
    """An entry's display lines; with ``motion`` (joint rates), terms are grouped by their products."""
    if not motion or value == 0:
        return _lines(_signed(printer, value))
    return _lines(_grouped(printer, value, motion))


def _grouped(printer, value: sp.Expr, rates) -> list[Piece]:
    """Terms collected by velocity monomials (θ̇1θ̇2 before θ̇1², as 6.63), the rest last."""
    n = len(rates)
    monomials = [rates[i] * rates[j] for i, j in velocity_pairs(n)] + [r**2 for r in rates] + list(rates)
    expanded = sp.expand(value)
    collected = sp.collect(expanded, monomials, evaluate=False)
    pieces: list[Piece] = []
    for mono in monomials:
        if mono in collected:
            pieces += _coefficient_piece(printer, collected.pop(mono), printer.doprint(mono))
    rest = sp.Add(*(k * v for k, v in collected.items()))
    return pieces + _signed(printer, rest)


def _tau_lines(dyn: Dynamics, printer: TextbookPrinter, names) -> list[dict]:
    n = dyn.dof
    pairs = velocity_pairs(n)
    out = []
    for i in range(n):
        pieces: list[Piece] = []
        for j in range(n):  # joint accelerations
            pieces += _coefficient_piece(printer, dyn.M[i, j], names[dyn.qdd[j]])
        for c, (j, k) in enumerate(pairs):  # velocity products
            pieces += _coefficient_piece(printer, dyn.B[i, c], f"{names[dyn.qd[j]]} {names[dyn.qd[k]]}")
        for j in range(n):  # squared velocities
            pieces += _coefficient_piece(printer, dyn.C[i, j], f"{names[dyn.qd[j]]}^{{2}}")
        pieces += _signed(printer, dyn.G[i])  # gravity
        pieces += _signed(printer, dyn.F[i])  # friction
        out.append({"lhs": f"\\tau_{{{i + 1}}}", "lines": _lines(pieces)})
    return out


def _matrix_block(printer, letter: str, m: sp.MatrixBase, symmetric: bool = False, motion=()) -> dict:
    rows, cols = m.shape
    texts = [[printer.doprint(m[i, j]) for j in range(cols)] for i in range(rows)]
    if not motion and cols and rows <= 3 and cols <= 4 and all(len(t) <= BMATRIX_CHARS for row in texts for t in row):
        return {"kind": "bmatrix", "lhs": letter, "rows": texts}
    entries = []
    vector = cols == 1
    for i in range(rows):
        for j in range(cols):
            if symmetric and j < i:
                continue
            if m[i, j] == 0:
                continue
            index = f"{i + 1}" if vector else (f"{i + 1}{j + 1}" if max(rows, cols) < 10 else f"{i + 1},{j + 1}")
            lhs = f"{letter}_{{{index}}}" if "_" not in letter else f"{letter[:-1]},{index}}}"
            entries.append({"lhs": lhs, "lines": _entry(printer, m[i, j], motion)})
    note = []
    if symmetric:
        note.append("symmetric: the lower triangle mirrors the upper one")
    if len(entries) < (rows * (rows + 1) // 2 if symmetric else rows * cols):
        note.append("all other elements are zero")
    return {"kind": "entries", "entries": entries, "note": "; ".join(note)}


def _display_rows(entries: list[dict]) -> list[dict]:
    """align rows: the first line of an entry carries its left-hand side; every row but the last ends with \\."""
    rows = [
        {"lhs": e["lhs"] if k == 0 else None, "text": line, "last": False}
        for e in entries
        for k, line in enumerate(e["lines"])
    ]
    if rows:
        rows[-1]["last"] = True
    return rows


def latex(dynamics: Dynamics, what=None, *, standalone: bool = False, form: str = "auto") -> str:
    """LaTeX of the requested terms ("tau", "M", ..., "Cx") in the textbook's notation.

    A snippet (no preamble) by default; ``standalone=True`` gives a complete article
    that needs only amsmath. Constant parameters are shown as symbols: when ``dynamics``
    has them folded in, the robot is derived again with them kept.

    form: ``closed`` writes every entry expanded (grouped as 6.58); ``recursive`` writes τ, M, G
    and F as the recursions that compute them, numbered equations with named intermediates
    (:mod:`symdyn.latex.recursive`); ``auto`` (the default) takes the recursive form above 3 dof
    or when an expanded entry has more than ``CLOSED_TERMS`` terms, else the closed one.
    """
    from ..codegen.render import template  # templates own the layout
    from ..derive import derive

    if dynamics.floating:
        raise SymdynError(
            dynamics.robot.source,
            "base",
            "LaTeX of a floating base is not written yet (the C, C++, numpy, CasADi and MATLAB targets are)",
        )

    robot = dynamics.robot
    form = _form(dynamics, form, what)
    items = _what(dynamics, what, form)
    if dynamics.working.folded and any(p.kind == "constant" for p in robot.parameters):
        with progress.stage("latex: derivation with the parameters as symbols"):
            dynamics = derive(
                robot,
                method=dynamics.method,
                cartesian="auto" if any(w in CARTESIAN for w in items) else "composed",
                fold_constants=False,
                tolerance=dynamics.structure.tolerance,
            )
    names = symbol_names(robot)
    printer = TextbookPrinter(names, robot.dof, {link.index: link.revolute for link in robot.links})
    with progress.stage(f"latex: {form} form", total=len(items)):
        if form == "recursive":
            sections = recursive_sections(
                dynamics,
                printer,
                items,
                _matrix_block,
                lambda pr, value: _lines(_signed(pr, value), DISPLAY_CHARS, displayed_length, DISPLAY_CHARS),
                _TITLES,
                DISPLAY_CHARS,
            )
        else:
            sections = [_closed_section(dynamics, printer, names, item) for item in items]
    for s in sections:
        if s["block"]["kind"] == "entries":
            s["block"]["rows"] = _display_rows(s["block"]["entries"])
    constants = [
        {"name": names[p.symbol], "value": f"{float(p.value):.10g}", "kind": p.kind}
        for p in robot.parameters
        if p.kind in ("constant", "runtime")
    ]
    joints = [
        {
            "index": link.index,
            "name": link.name.replace("_", "\\_"),
            "variable": names[S.q(link.index)],
            "kind": link.joint,
        }
        for link in robot.links
    ]
    return template("latex/document.tex.j2").render(
        standalone=standalone,
        name=robot.name.replace("_", "\\_"),
        dof=robot.dof,
        method="Newton--Euler" if form == "recursive" else METHOD_NAMES[dynamics.method],  # the recursions written
        version=__version__,
        sections=sections,
        constants=constants,
        joints=joints,
        task=None
        if robot.task is None
        else {"frame": robot.task.frame, "components": ", ".join(robot.task.components)},
    )


def _closed_section(dynamics: Dynamics, printer: TextbookPrinter, names, item: str) -> dict:
    """One term written out, each entry expanded (τ grouped as 6.58)."""
    title, eq = _TITLES[item]
    if item == "tau":
        block = {"kind": "entries", "entries": _tau_lines(dynamics, printer, names), "note": ""}
    else:
        m = {"Cm": dynamics.coriolis_matrix}.get(item)
        if m is None:
            m = getattr(dynamics, item)
        motion = dynamics.qd if item in ("V", "Vx", "Cm") else ()
        block = _matrix_block(printer, _LETTER[item], m, symmetric=item in ("M", "Mx"), motion=motion)
    progress.step(item)
    return {"title": title, "equation": eq, "block": block}


def _form(dyn: Dynamics, form: str, what) -> str:
    """The form to write: ``closed`` or ``recursive`` as asked, or what ``auto`` picks."""
    if form not in FORMS:
        raise SymdynError(dyn.robot.source, "--form", f"unknown form {form!r} (choose from {', '.join(FORMS)})")
    if form == "recursive" and dyn.working.coupling is not None:
        raise SymdynError(
            dyn.robot.source, "--form", "the recursive form of mimic joints is not written (--form closed is)"
        )
    if form != "auto":
        return form
    if dyn.working.coupling is not None or dyn.robot.dof <= 3 and not _too_large(dyn):
        return "closed"
    return "recursive"


def _too_large(dyn: Dynamics) -> bool:
    """Whether an entry of M, V or G has more than CLOSED_TERMS terms expanded."""
    return any(len(sp.Add.make_args(sp.expand(e))) > CLOSED_TERMS for m in (dyn.M, dyn.V, dyn.G) for e in m)


def _what(dyn: Dynamics, what, form: str = "closed") -> list[str]:
    if what is None:  # the Cartesian terms have closed forms up to 3 dof
        items = [w for w in WHAT if w not in CARTESIAN or dyn.robot.task is not None and dyn.robot.dof <= 3]
        if form == "recursive":  # friction only when the description has some
            items = [w for w in items if w in RECURSIVE and (w != "F" or any(f != 0 for f in dyn.F))]
    else:
        items = [w.strip() for w in (what.split(",") if isinstance(what, str) else what) if w.strip()]
    for w in items:
        if w not in WHAT:
            raise SymdynError(dyn.robot.source, "--what", f"unknown term {w!r} (choose from {', '.join(WHAT)})")
        if form == "recursive" and w not in RECURSIVE:
            raise SymdynError(
                dyn.robot.source,
                "--what",
                f"{w} has no recursive form (it writes {', '.join(RECURSIVE)}); --form closed writes {w} expanded",
            )
        if w in CARTESIAN and dyn.robot.task is None:
            raise SymdynError(dyn.robot.source, "--what", f"{w} needs a Cartesian task in the description")
        if w in CARTESIAN and dyn.robot.dof > 3:
            raise SymdynError(
                dyn.robot.source,
                "--what",
                f"{w} has no closed form above 3 dof (the generated code solves it numerically)",
            )
    return [w for w in WHAT if w in items]
