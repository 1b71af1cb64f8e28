"""Straight-line programs for emitted functions.

From the output expressions of one function: numeric subexpressions (cos of a constant
angle, square roots of constants) are folded into doubles, every sine and cosine becomes a
named local computed once (``s1 = sin(q1)``, ``c12 = cos(q1 + q2)``), common
subexpressions are eliminated across all outputs (sympy ``cse``), the non-trivial base of
every integer power gets its own local so that powers print as plain products, and locals
that nothing reads are dropped.

Below the code generator in the pipeline: the dynamics use it to price the forms they choose
between (composite-body G, the cheapest of M's forms), the code generator to emit them.
"""

from __future__ import annotations

import itertools
from collections import Counter
from dataclasses import dataclass
from functools import lru_cache
from typing import Iterator, Sequence

import sympy as sp

from . import symbols as S
from .canonical import SORT_KEY, negated, resorted
from .cost import OpCount, count_program, negative_number, power_kind

__all__ = ["Program", "build_program", "free_of", "needed_temporaries"]


@dataclass(frozen=True)
class Program:
    """assignments: (local, expression) in evaluation order; outputs: per array, its flat entries."""

    assignments: tuple[tuple[sp.Symbol, sp.Expr], ...]
    outputs: tuple[tuple[str, tuple[sp.Expr, ...]], ...]

    def ops(self) -> OpCount:
        """The operations of the program as printed (a new count each call; counted once)."""
        counted = self.__dict__.get("_ops")
        if counted is None:
            counted = count_program(
                [e for _, e in self.assignments] + [e for _, entries in self.outputs for e in entries]
            )
            object.__setattr__(self, "_ops", counted)
        return OpCount(counted.mul, counted.add, counted.div, Counter(counted.calls))

    def output(self, name: str) -> tuple[sp.Expr, ...]:
        return dict(self.outputs)[name]

    @property
    def locals(self) -> tuple[sp.Symbol, ...]:
        return tuple(s for s, _ in self.assignments)

    @property
    def free_symbols(self) -> set[sp.Symbol]:
        """Every symbol its assignments and outputs read (its own locals included)."""
        return set().union(
            *(free_of(e) for _, e in self.assignments), *(free_of(e) for _, es in self.outputs for e in es)
        )


@lru_cache(maxsize=1 << 16)
def free_of(e: sp.Expr) -> frozenset[sp.Symbol]:
    """``e.free_symbols``, remembered (sympy walks the whole tree on each call, and the programs'
    expressions are read many times: for liveness, then by every target's printer)."""
    return frozenset(e.free_symbols)


def _joint_index(sym: sp.Expr, n: int) -> int | None:
    for i in range(1, n + 1):
        if sym == S.q(i):
            return i
    return None


def _trig_name(kind: str, arg: sp.Expr, n: int, used: set[str], counter: Iterator[int]) -> str:
    """s1/c1 for q1 (+ constant), s12/c12 for q1 + q2, otherwise sa<k>/ca<k>."""
    letter = "s" if kind == "sin" else "c"
    name = None
    const, rest = arg.as_independent(*S.joint_symbols(n)[0], as_Add=True)
    terms = sp.Add.make_args(rest)
    idx = [_joint_index(t, n) for t in terms]
    if rest != 0 and all(i is not None for i in idx):
        digits = "".join(str(i) for i in sorted(idx))
        if n < 10 and const == 0:
            name = f"{letter}{digits}"
        elif len(idx) == 1:
            name = f"{letter}{idx[0]}"
    if name is None or name in used:
        name = f"{letter}a{next(counter)}"
    used.add(name)
    return name


def _hoist_powers(expr: sp.Expr, new_symbol, hoisted: list, cache: dict) -> sp.Expr:
    """Replace non-atomic bases of integer powers by locals (appended to ``hoisted``)."""
    if expr.is_Atom:
        return expr
    args = [_hoist_powers(a, new_symbol, hoisted, cache) for a in expr.args]
    if expr.is_Pow and power_kind(expr) in ("mul", "recip"):
        base = args[0]
        inner_exp = expr.exp if expr.exp > 0 else -expr.exp
        if not base.is_Atom and inner_exp.is_Integer and inner_exp >= 2:
            sym = cache.get(base)
            if sym is None:
                sym = new_symbol()
                cache[base] = sym
                hoisted.append((sym, base))
            return sp.Pow(sym, expr.exp)
        return expr.func(*args) if args != list(expr.args) else expr
    return expr.func(*args) if args != list(expr.args) else expr


def _factor_coefficients(expr: sp.Expr, new_symbol, hoisted: list) -> sp.Expr:
    """c*a + c*b − c*d → c*x with a new local x = a + b − d (one multiplication instead of
    three): terms of a sum sharing a numeric coefficient ±c (c ≠ ±1) are grouped."""
    if expr.is_Atom:
        return expr
    args = [_factor_coefficients(a, new_symbol, hoisted) for a in expr.args]
    if expr.is_Add:
        groups: dict[sp.Expr, list[tuple[sp.Expr, sp.Expr]]] = {}
        rest = []
        for a in args:
            coeff, term = a.as_coeff_Mul()
            if coeff.is_Number and abs(coeff) != 1 and term != 1:
                groups.setdefault(abs(coeff), []).append((coeff, term))
            else:
                rest.append(a)
        if any(len(g) >= 2 for g in groups.values()):
            for c in sorted(groups, key=sp.default_sort_key):
                g = [(sp.S.NegativeOne if negative_number(k) else sp.S.One, t) for k, t in groups[c]]
                if len(g) == 1:
                    rest.append(g[0][0] * c * g[0][1])
                    continue
                if all(sign < 0 for sign, _ in g):  # −c a − c b = −c (a + b)
                    c, g = -c, [(-sign, t) for sign, t in g]
                sym = new_symbol()
                hoisted.append((sym, sp.Add(*(sign * t for sign, t in g))))
                rest.append(c * sym)
            return sp.Add(*rest)
    return expr.func(*args) if args != list(expr.args) else expr


def _placed(
    trig: Sequence[tuple[sp.Symbol, sp.Expr]], assignments: list[tuple[sp.Symbol, sp.Expr]]
) -> list[tuple[sp.Symbol, sp.Expr]]:
    """The sines and cosines first (those of inputs: the joint angles), or right after the last
    assignment their argument reads (the half angle of a floating base's integrate)."""
    defined_at = {sym: k for k, (sym, _) in enumerate(assignments)}
    first, after = [], {}
    for sym, atom in trig:
        deps = [defined_at[s] for s in atom.free_symbols if s in defined_at]
        if deps:
            after.setdefault(max(deps), []).append((sym, atom))
        else:
            first.append((sym, atom))
    out = list(first)
    for k, a in enumerate(assignments):
        out.append(a)
        out.extend(after.get(k, ()))
    return out


def _fold_numbers(expr: sp.Expr, cache: dict) -> sp.Expr:
    """Every numeric subexpression that is not already a plain number (cos(0.3), sqrt(2)/2,
    products of those) folded into its double: the constants of a robot cost nothing at run time."""
    if expr.is_Atom:
        return expr
    hit = cache.get(expr)
    if hit is not None:
        return hit
    if expr.is_number:
        value = sp.Float(float(sp.N(expr, 30)), precision=53)
        cache[expr] = value
        return value
    args = [_fold_numbers(a, cache) for a in expr.args]
    out = expr.func(*args) if args != list(expr.args) else expr
    cache[expr] = out
    return out


def _live(
    assignments: Sequence[tuple[sp.Symbol, sp.Expr]], outputs: Sequence[sp.Expr]
) -> list[tuple[sp.Symbol, sp.Expr]]:
    """The assignments the outputs depend on (dead ones dropped: terms that cancelled in CSE
    can leave a local, a sine of a constant say, that nothing reads)."""
    used = set().union(*(free_of(e) for e in outputs)) if outputs else set()
    kept = []
    for sym, e in reversed(assignments):
        if sym in used:
            kept.append((sym, e))
            used |= free_of(e)
    kept.reverse()
    return kept


def needed_temporaries(exprs: Sequence[sp.Expr], definitions: dict[sp.Symbol, sp.Expr]) -> set[sp.Symbol]:
    """Temporaries the expressions depend on, directly or through other temporaries."""
    need: set[sp.Symbol] = set()
    stack = [x for e in exprs for x in free_of(e) if x in definitions]
    while stack:
        x = stack.pop()
        if x in need:
            continue
        need.add(x)
        stack.extend(y for y in free_of(definitions[x]) if y in definitions)
    return need


def _scaled_key(e: sp.Expr):
    """(c, x) when e = c·x with c a number other than ±1 and x a symbol, else None."""
    if e.is_Mul and len(e.args) == 2 and e.args[0].is_Number and e.args[1].is_Symbol and abs(e.args[0]) != 1:
        return e.args[0], e.args[1]
    return None


def _reuse_scaled(assignments: list[tuple[sp.Symbol, sp.Expr]], outputs: list[sp.Expr]):
    """A product c·x·y·… whose c·x is already a local ``k = c*x`` becomes k·y·… (one
    multiplication fewer; CSE does not match a number and a symbol inside a longer product).
    Each such local moves up to just after the definition of x, so that every use follows it."""
    scaled: dict[tuple, sp.Symbol] = {}
    for sym, e in assignments:
        key = _scaled_key(e)
        if key is not None and key not in scaled:
            scaled[key] = sym
    if not scaled:
        return assignments, outputs
    memo: dict[sp.Expr, sp.Expr] = {}

    def rewrite(e: sp.Expr, own: sp.Symbol | None = None) -> sp.Expr:
        if e.is_Atom:
            return e
        hit = memo.get(e)
        if hit is not None and own is None:
            return hit
        args = [rewrite(a) for a in e.args]
        out = e.func(*args) if args != list(e.args) else e
        if out.is_Mul and len(out.args) > 2 and out.args[0].is_Number:
            c, rest = out.args[0], list(out.args[1:])
            for k, x in enumerate(rest):
                for sign in (1, -1):
                    local = scaled.get((sign * c, x))
                    if local is not None and local != own:
                        out = sign * local * sp.Mul(*(rest[:k] + rest[k + 1 :]))
                        break
                else:
                    continue
                break
        if own is None:
            memo[e] = out
        return out

    rewritten = [(sym, rewrite(e, own=sym) if _scaled_key(e) is None else e) for sym, e in assignments]
    outputs = [rewrite(e) for e in outputs]
    # each scaled local right after the definition of its factor
    locals_of = {key[1]: [] for key in scaled}
    moved = set(scaled.values())
    for key, sym in scaled.items():
        locals_of[key[1]].append(sym)
    definition = dict(rewritten)
    ordered: list[tuple[sp.Symbol, sp.Expr]] = []

    def emit(sym: sp.Symbol) -> None:
        ordered.append((sym, definition[sym]))
        for extra in locals_of.get(sym, ()):
            emit(extra)

    for key, sym in scaled.items():  # scaled inputs first
        if key[1] not in definition:
            emit(sym)
    for sym, _ in rewritten:
        if sym not in moved:
            emit(sym)
    return ordered, outputs


class _Prepared:
    """The temporaries of one derivation made ready for its programs, each when first needed:
    numeric subexpressions folded (:func:`_fold_numbers`) and every sine and cosine replaced by
    a placeholder symbol of its own. Each program then renames its temporaries and names its
    sines and cosines in one substitution, instead of rebuilding every definition three times."""

    def __init__(self, temporaries: Sequence[tuple[sp.Symbol, sp.Expr]]) -> None:
        self.source = temporaries  # held, so that its id stays its own while cached
        self.definitions = dict(temporaries)
        self.numbers: dict = {}
        self.exprs: dict[sp.Symbol, sp.Expr] = {}
        self.trig_in: dict[sp.Symbol, frozenset[sp.Symbol]] = {}  # the placeholders each one reads

    def expr(self, sym: sp.Symbol) -> sp.Expr:
        e = self.exprs.get(sym)
        if e is None:
            e, self.trig_in[sym] = _placeholders(_fold_numbers(self.definitions[sym], self.numbers))
            self.exprs[sym] = e
        return e


#: sin/cos atom <-> its placeholder (a Dummy: never a symbol of any description)
_PLACEHOLDER: dict[sp.Expr, sp.Dummy] = {}
_ATOM: dict[sp.Dummy, sp.Expr] = {}
#: the preparations of the last few temporaries (by identity)
_PREPARED: dict[int, _Prepared] = {}


def _placeholders(e: sp.Expr) -> tuple[sp.Expr, frozenset[sp.Dummy]]:
    """``e`` with its sines and cosines replaced by their placeholders, and those placeholders."""
    atoms = e.atoms(sp.sin, sp.cos)
    if not atoms:
        return e, frozenset()
    for atom in atoms:
        if atom not in _PLACEHOLDER:
            d = sp.Dummy("trig")
            _PLACEHOLDER[atom], _ATOM[d] = d, atom
    names = {a: _PLACEHOLDER[a] for a in atoms}
    return _renamed_all([e], names)[0], frozenset(names.values())


def _prepared(temporaries: Sequence[tuple[sp.Symbol, sp.Expr]]) -> _Prepared:
    hit = _PREPARED.get(id(temporaries))
    if hit is not None and hit.source is temporaries:
        return hit
    if len(_PREPARED) >= 8:
        del _PREPARED[next(iter(_PREPARED))]
    _PREPARED[id(temporaries)] = made = _Prepared(temporaries)
    return made


def _trig_locals(placeholders: set[sp.Dummy], renamed: dict, dof: int) -> list[tuple[sp.Dummy, sp.Symbol, sp.Expr]]:
    """(placeholder, its named local, its sine or cosine in the program's names), in a
    deterministic order: by argument, then sin before cos (the order the locals are named and
    placed in)."""
    atoms = {d: _ATOM[d].xreplace(renamed) if renamed else _ATOM[d] for d in placeholders}
    used: set[str] = set()
    counter = iter(range(10**6))
    out = []
    for d in sorted(atoms, key=lambda d: (sp.default_sort_key(atoms[d].args[0]), type(atoms[d]).__name__)):
        atom = atoms[d]
        out.append((d, S.local(_trig_name(type(atom).__name__, atom.args[0], dof, used, counter)), atom))
    return out


#: sympy's cse in its parts: its search for negations and its tree elimination are rewritten
#: below (:func:`_negation`, :func:`_tree_cse`); its common-argument matching is used as it is
try:
    from sympy.core.containers import OrderedSet
    from sympy.core.sorting import ordered
    from sympy.simplify.cse_main import Unevaluated, match_common_args
except ImportError:  # pragma: no cover - another sympy layout: its cse whole, and xreplace
    match_common_args = None

#: expression -> its negation when sympy would extract a minus sign from it, else None
_NEGATION: dict[sp.Expr, sp.Expr | None] = {}
_NEGATION_LIMIT = 1 << 18


def _negation(e: sp.Expr) -> sp.Expr | None:
    """−e (for a sum, the sum of the negated terms) when ``e.could_extract_minus_sign()``, else
    None; remembered across programs (about a third of the lookups hit on a 6R arm: terms of
    parameters, sines and cosines, inputs)."""
    try:
        return _NEGATION[e]
    except KeyError:
        pass
    neg = None
    if e.is_Add:
        minus = sum(1 for a in e.args if _minus_sign(a))
        if 2 * minus > len(e.args) or (2 * minus == len(e.args) and _tie_negates(e)):
            neg = negated(e)  # sympy's −e
    elif _minus_sign(e):
        neg = -e
    if len(_NEGATION) >= _NEGATION_LIMIT:
        _NEGATION.clear()
    _NEGATION[e] = neg
    return neg


def _tie_negates(e: sp.Add) -> bool:
    """sympy's choice for a sum with as many negative as positive terms: −e when
    ``e.sort_key() < (-e).sort_key()``. Without a number among the terms, e and −e order their
    terms alike (by monomial; the coefficients only break ties, and a sum has no like terms),
    and a term's sort key ends with its coefficient: the first term's sign decides, which
    needs one ordering of the terms instead of −e and two sort keys."""
    if any(a.is_number or _numeric_factor(a) for a in e.args):  # a constant term (sympy orders one
        return bool(e.sort_key() < (-e).sort_key())  # before a negated product), or x - sqrt(2) x
    return negative_number(e.as_ordered_terms()[0].as_coeff_Mul()[0])


def _numeric_factor(term: sp.Expr) -> bool:
    """Whether a term has a numeric factor besides its coefficient (√2 x, π x, cos(1) x): the
    ordering of terms counts it with the coefficient, so x and √2 x are alike there."""
    rest = term.as_coeff_Mul()[1]
    return any(f.is_number for f in sp.Mul.make_args(rest))


def _minus_sign(e: sp.Expr) -> bool:
    """``e.could_extract_minus_sign()`` of a term: for a product with a number in front, that
    number's sign read from its value (sympy compares the product with its negation and asks
    the assumption system); anything else as sympy says."""
    if e.is_Mul:
        c = e.args[0]
        if c.is_Rational or c.is_Float:
            return negative_number(c)
        if not c.is_Number:
            return False
    elif e.is_Rational or e.is_Float:
        return negative_number(e)
    return e.could_extract_minus_sign()


def _unevaluated(e: sp.Expr) -> bool:
    """A number times a sum held as a product (``factor_terms`` writes them): sympy would
    distribute it. The shortcuts below (ties read from the first term, nodes kept when their
    arguments are unchanged, renamed sums re-sorted) equal sympy only on its canonical forms,
    which the derivations keep (:mod:`symdyn.canonical`); an expression
    holding such a product takes sympy's own way."""
    return e.is_Mul and len(e.args) == 2 and e.args[0].is_Number and e.args[1].is_Add


def _cse(exprs: list[sp.Expr], symbols, order: str):
    """``sympy.cse(exprs, symbols, order=order)``: the same substitutions (sympy's ``opt_cse``:
    a negated sum or product written as −1 times its negation, a negative power as the
    reciprocal of the positive one, then the common arguments of sums and of products), found
    by one walk over each distinct subexpression whose negations are remembered."""
    if match_common_args is None:
        return sp.cse(exprs, symbols=symbols, order=order)
    opt_subs: dict = {}
    adds, muls, seen = OrderedSet(), OrderedSet(), set()

    def visit(e) -> bool:  # children first; False: a form this walk does not take
        if e.is_Atom or e in seen:
            return True
        seen.add(e)
        if not all(visit(a) for a in e.args) or _unevaluated(e):
            return False
        neg = _negation(e)
        if neg is not None and not neg.is_Atom:
            opt_subs[e] = Unevaluated(sp.Mul, (sp.S.NegativeOne, neg))
            seen.add(neg)
            e = neg
        if e.is_Mul or e.is_Add:
            if len(e.args) < 2 or not e.is_commutative:
                return False
            (muls if e.is_Mul else adds).add(e)
        elif e.is_Pow and e.exp.could_extract_minus_sign():
            opt_subs[e] = Unevaluated(sp.Pow, (sp.Pow(e.base, -e.exp), -1))
        return True

    if not all(visit(e) for e in exprs):  # a single-argument, non-commutative or unevaluated
        return sp.cse(exprs, symbols=symbols, order=order)  # product: sympy's own
    match_common_args(sp.Add, adds, opt_subs)
    match_common_args(sp.Mul, muls, opt_subs)
    return _tree_cse(exprs, symbols, opt_subs, order)


def _tree_cse(exprs: list[sp.Expr], symbols, opt_subs: dict, order: str):
    """sympy's ``tree_cse``: every subexpression met twice (after the substitutions
    ``opt_subs``) becomes a local, named from ``symbols`` (skipping the names the expressions
    already use). Unlike sympy's, a node whose arguments come back unchanged is kept, not
    rebuilt: sympy rebuilds every node under ``order="none"``, and ``e.func(*e.args) == e``;
    a sum or product whose arguments were replaced by new locals is re-sorted, not rebuilt."""
    repeated, seen, taken = set(), set(), set()

    def find(e) -> None:
        if not isinstance(e, (sp.Basic, Unevaluated)):
            return
        if isinstance(e, sp.Basic) and e.is_Atom:
            if e.is_Symbol:
                taken.add(e.name)
            return
        if e in seen:  # an Unevaluated too: the common arguments several sums share
            repeated.add(e)
            return
        seen.add(e)
        e = opt_subs.get(e, e)
        for a in e.args:
            find(a)

    for e in exprs:
        find(e)
    names = (x for x in symbols if x.name not in taken)
    replacements: list[tuple[sp.Symbol, sp.Expr]] = []
    subs: dict = {}
    fresh: set = set()  # the locals made here

    def rebuild(e):
        if not isinstance(e, (sp.Basic, Unevaluated)) or not e.args:
            return e
        if e in subs:
            return subs[e]
        orig, e = e, opt_subs.get(e, e)
        if order == "none":
            args = tuple(e.args)
        elif isinstance(e, sp.Mul):  # (an Unevaluated product keeps its order, as in sympy)
            c, nc = e.args_cnc()
            args = nc if c == [1] else list(ordered(c)) + nc
        elif isinstance(e, sp.Add):
            args = list(ordered(e.args))
        else:
            args = e.args
        new = [rebuild(a) for a in args]
        if isinstance(e, Unevaluated):
            made = e.func(*new)
        elif (tuple(new) == args) if order == "none" else (new == args):
            made = e
        elif order == "none" and (e.is_Add or e.is_Mul) and all(n is a or n in fresh for n, a in zip(new, args)):
            made = resorted(e, new)  # arguments replaced by new locals: nothing merges (symdyn.canonical)
        else:
            made = e.func(*new)
        if orig in repeated:
            sym = next(names)
            fresh.add(sym)
            subs[orig] = sym
            replacements.append((sym, made))
            return sym
        return made

    return replacements, [rebuild(e) for e in exprs]


def _renamed_all(exprs: list[sp.Expr], names: dict) -> list[sp.Expr]:
    """``[e.xreplace(names) for e in exprs]`` for ``names`` renaming symbols or sines and cosines
    (a program's temporaries, the placeholders of its trigonometry) to new, distinct symbols. A sum or product whose
    arguments were renamed takes them sorted as sympy's constructor sorts them, instead of
    going through it again: renaming merges no terms or factors, so only the order can change."""
    if not names:
        return list(exprs)
    if SORT_KEY is None:  # pragma: no cover - another sympy layout
        return [e.xreplace(names) for e in exprs]
    targets = set(names.values())
    if len(targets) < len(names) or any(x in targets and x not in names for e in exprs for x in free_of(e)):
        return [e.xreplace(names) for e in exprs]  # a name that is already taken: sympy's own way
    memo: dict = {}
    return [_renamed(e, names, targets, memo) for e in exprs]


def _renamed(e: sp.Expr, names: dict, targets: set, memo: dict) -> sp.Expr:
    hit = memo.get(e)
    if hit is not None:
        return hit
    out = names.get(e)  # a symbol, or a sine or cosine (:func:`_placeholders`)
    if out is not None:
        pass
    elif e.is_Atom:
        out = e
    else:
        args = [_renamed(a, names, targets, memo) for a in e.args]
        if all(a is b for a, b in zip(args, e.args)):
            out = e
        elif (
            (e.is_Add or e.is_Mul)
            and e.is_commutative
            and not _unevaluated(e)
            and all(n is a or n in targets or n.func is a.func for n, a in zip(args, e.args))
        ):  # (an argument that changed its kind, an unevaluated product that became a sum: rebuilt)
            out = resorted(e, args)
        else:
            out = e.func(*args)
    memo[e] = out
    return out


def build_program(
    outputs: Sequence[tuple[str, Sequence[sp.Expr]]], dof: int, temporaries: Sequence[tuple[sp.Symbol, sp.Expr]] = ()
) -> Program:
    """A straight-line program computing the named output arrays (flat, row-major).

    With ``temporaries`` (the Newton–Euler intermediates the outputs are written in), the
    program keeps them as locals (``t0``, ``t1``, ...): dead ones are dropped and common
    subexpressions eliminated across them and the outputs. Without, the outputs are explicit
    expressions and CSE works on them alone.
    """
    names = [name for name, _ in outputs]
    flat: list[sp.Expr] = [sp.sympify(e) for _, entries in outputs for e in entries]
    prep = _prepared(temporaries)
    needed = needed_temporaries(flat, prep.definitions) if prep.definitions else set()
    order = [sym for sym, _ in temporaries if sym in needed]
    renamed = {sym: S.local(f"t{k}") for k, sym in enumerate(order)}
    numbers: dict = {}
    flat_trig = [_placeholders(_fold_numbers(e, numbers)) for e in flat]
    defs = [prep.expr(sym) for sym in order]
    placeholders = set().union(*(prep.trig_in[sym] for sym in order), *(t for _, t in flat_trig))
    trig_of = _trig_locals(placeholders, renamed, dof)
    names_of = {**renamed, **{d: sym for d, sym, _ in trig_of}}
    trig = [(sym, atom) for _, sym, atom in trig_of]
    defs = _renamed_all(defs, names_of)
    flat = _renamed_all([e for e, _ in flat_trig], names_of)
    # common subexpressions across every intermediate and output
    gen = (S.local(f"x{k}") for k in itertools.count())
    replacements, reduced = _cse(defs + flat, gen, "canonical" if not defs else "none")
    reduced_defs, final = reduced[: len(defs)], reduced[len(defs) :]
    # order: each cse local right before its first use (its own inputs come earlier)
    repl_index = {sym: k for k, (sym, _) in enumerate(replacements)}
    emitted: set[sp.Symbol] = set()
    sequence: list[tuple[sp.Symbol, sp.Expr]] = []

    def emit_replacements(expr: sp.Expr) -> None:
        for x in sorted((y for y in free_of(expr) if y in repl_index and y not in emitted), key=repl_index.get):
            if x in emitted:
                continue
            emit_replacements(replacements[repl_index[x]][1])
            emitted.add(x)
            sequence.append(replacements[repl_index[x]])

    for sym, e in zip((renamed[s] for s in order), reduced_defs):
        emit_replacements(e)
        sequence.append((sym, e))
    for e in final:
        emit_replacements(e)
    # integer powers of compound bases: the base gets a local
    assignments: list[tuple[sp.Symbol, sp.Expr]] = []
    cache: dict[sp.Expr, sp.Symbol] = {}
    new_symbol = lambda: next(gen)  # noqa: E731
    for sym, e in sequence:
        hoisted: list = []
        e = _factor_coefficients(e, new_symbol, hoisted)
        e = _hoist_powers(e, new_symbol, hoisted, cache)
        assignments.extend(hoisted)
        assignments.append((sym, e))
    out = []
    for e in final:
        hoisted = []
        e = _factor_coefficients(e, new_symbol, hoisted)
        e = _hoist_powers(e, new_symbol, hoisted, cache)
        assignments.extend(hoisted)
        out.append(e)
    assignments, out = _reuse_scaled(_placed(trig, assignments), out)
    trig = []
    # regroup the flat outputs by array
    grouped, k = [], 0
    for name, entries in outputs:
        grouped.append((name, tuple(out[k : k + len(entries)])))
        k += len(entries)
    assert [g[0] for g in grouped] == names
    live = _live(list(trig) + assignments, out)
    return Program(assignments=tuple(live), outputs=tuple(grouped))


def keep_outputs(program: Program, names: Sequence[str], read_after: Sequence[sp.Expr] = ()) -> Program:
    """``program`` with only the output arrays in ``names`` and the assignments they, or the
    expressions ``read_after`` (a second program in the same scope), depend on."""
    outputs = tuple((name, es) for name, es in program.outputs if name in names)
    return Program(
        assignments=tuple(_live(program.assignments, [e for _, es in outputs for e in es] + list(read_after))),
        outputs=outputs,
    )


def merge_programs(parts: Sequence[tuple[Program, dict[str, str]]], after: Program | None = None) -> Program:
    """One straight-line program computing the outputs of several (a bundle): each part's output
    arrays renamed by its map (a name missing from the map is kept), each assignment computed
    once.

    Hash-consing over the parts in order: an assignment whose expression, in the merged
    program's names, is one already computed becomes that local, so a rotation of the base, a
    joint's sine or a link's velocity that two functions both compute is computed once (the
    functions were optimised alone, from the same recursion, so their shared prefixes are equal
    expressions). A local whose name an earlier part gave to another value is renamed
    ``<name>_<k>`` (k: the first suffix no part uses). Dead locals are dropped.

    ``after``: a program already executed in the same scope (the first program of a function
    whose second program this is, :attr:`~symdyn.codegen.spec.FunctionSpec.solve`). Its
    assignments count as computed, so an equal expression reads its local instead, and its
    names are not reused; the result holds only the new assignments."""
    before = after.assignments if after is not None else ()
    taken = {s.name for program, _ in parts for s, _ in program.assignments} | {s.name for s, _ in before}
    used: set[str] = {s.name for s, _ in before}
    known: dict[sp.Expr, sp.Symbol] = {e: s for s, e in before}
    assignments: list[tuple[sp.Symbol, sp.Expr]] = []
    outputs: list[tuple[str, tuple[sp.Expr, ...]]] = []
    for program, rename in parts:
        sub: dict[sp.Symbol, sp.Symbol] = {}
        for sym, e in program.assignments:
            e = e.xreplace(sub) if sub else e
            hit = known.get(e)
            if hit is not None:
                if hit != sym:
                    sub[sym] = hit
                continue
            new = sym
            if sym.name in used:
                k = 1
                while f"{sym.name}_{k}" in taken or f"{sym.name}_{k}" in used:
                    k += 1
                new = S.local(f"{sym.name}_{k}")
                sub[sym] = new
            used.add(new.name)
            known[e] = new
            assignments.append((new, e))
        outputs += [
            (rename.get(name, name), tuple(e.xreplace(sub) if sub else e for e in entries))
            for name, entries in program.outputs
        ]
    return Program(assignments=tuple(_live(assignments, [e for _, es in outputs for e in es])), outputs=tuple(outputs))
