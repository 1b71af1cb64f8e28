"""Identification: the regressor τ = Y π and the base parameters τ = Y_b π_b.

``Dynamics.regressor`` (computed on first access) is a :class:`Regressor`:

* ``Y`` (n × 12n, plus one column per drive-train parameter of
  :func:`~symdyn.dynamics.regressor.drive_columns`): column order π = (m, mx, my, mz, Ixx, Ixy, Ixz,
  Iyy, Iyz, Izz) of link 1, …, of link n, then fv_1, fc_1, …, fv_n, fc_n (:mod:`symdyn.dynamics.regressor`);
* base parameters (Gautier's method): Y is evaluated at random states and stacked, W;
  numeric QR with column pivoting gives its rank p; the base columns are the first p
  independent columns in the natural order (the diagonal of the QR factor of W, columns
  normalised), so that the classical groupings appear (Izz1 + Iyy2 + m2 l1² …). Each other
  column is a combination of the base columns, W_d = W_b β_d, so τ = Y_b π_b with
  π_b = π_base + β π_dep.
* β is stated exactly: the regressor is evaluated in exact arithmetic (rationals, and the
  description's symbolic parameters as symbols) at states whose sines and cosines are
  rational (sin = 2t/(1+t²), cos = (1−t²)/(1+t²)), and W_b β = W_d is solved exactly on p
  independent rows. Where the regressor holds trigonometric functions of constant angles or
  square roots (URDF rotations, oblique axes), β is the double-precision solution instead
  (``exact`` is False).
"""

from __future__ import annotations

import math
import random as _random
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from .dynamics.regressor import drive_columns, link_parameters, parameter_symbols, regressor_columns
from .dynamics.temporaries import Temporaries
from .errors import SymdynError
from .evaluate import evaluate_matrix
from .optimize import needed_temporaries
from .symbols import TIP_FORCE, TIP_MOMENT

__all__ = ["Regressor", "regressor", "pivoted_rank", "latex_name"]


def latex_name(symbol: sp.Symbol) -> str:
    """LaTeX of a π symbol: m1 → m_{1}, mx2 → m_{x,2}, Izz3 → I_{zz,3}, fv1 → f_{v,1}."""
    name = symbol.name
    head = name.rstrip("0123456789")
    index = name[len(head) :]
    if head == "m":
        return f"m_{{{index}}}"
    if head.startswith("m"):
        return f"m_{{{head[1:]},{index}}}"
    if head.startswith("I"):
        return f"I_{{{head[1:]},{index}}}"
    return f"f_{{{head[1:]},{index}}}"


RANK_TOL = 1e-8
WRENCH = TIP_FORCE + TIP_MOMENT


@dataclass(frozen=True, eq=False)
class Regressor:
    """τ = Y π = Y_b π_b for one robot (see the module docs).

    parameters: π (12n symbols, then the drive-train ones); values: π of the description (over its non-constant
    parameters); raw: Y over ``temporaries``; base: indices of the base columns;
    beta: p × len(π), π_b = beta π (identity on the base columns); base_parameters: π_b as
    expressions of the π symbols; exact: beta found in exact arithmetic.
    """

    dof: int
    parameters: tuple[sp.Symbol, ...]
    values: tuple[sp.Expr, ...]
    raw: sp.ImmutableMatrix
    temporaries: tuple[tuple[sp.Symbol, sp.Expr], ...]
    base: tuple[int, ...]
    beta: sp.ImmutableMatrix
    exact: bool
    _expand: object = None

    @property
    def p(self) -> int:
        return len(self.base)

    @cached_property
    def base_parameters(self) -> tuple[sp.Expr, ...]:
        pi = sp.Matrix(self.parameters)
        return tuple(sp.expand(e) for e in self.beta * pi)

    @cached_property
    def base_values(self) -> tuple[sp.Expr, ...]:
        """π_b of the description."""
        return tuple(sp.expand(e) for e in self.beta * sp.Matrix(self.values))

    @property
    def base_raw(self) -> sp.ImmutableMatrix:
        return sp.ImmutableMatrix(self.raw[:, list(self.base)])

    @cached_property
    def Y(self) -> sp.ImmutableMatrix:
        """Y with the temporaries substituted (n × len(π))."""
        return sp.ImmutableMatrix(self.raw.applyfunc(self._expand))

    @cached_property
    def Yb(self) -> sp.ImmutableMatrix:
        return sp.ImmutableMatrix(self.Y[:, list(self.base)])


def pivoted_rank(W: np.ndarray, tol: float = RANK_TOL) -> int:
    """Rank by Householder QR with column pivoting (largest remaining column first)."""
    A = np.array(W, dtype=float, copy=True)
    m, k = A.shape
    norms = np.sum(A * A, axis=0)
    first = None
    for j in range(min(m, k)):
        piv = j + int(np.argmax(norms[j:]))
        A[:, [j, piv]] = A[:, [piv, j]]
        norms[[j, piv]] = norms[[piv, j]]
        x = A[j:, j]
        alpha = -np.copysign(np.linalg.norm(x), x[0] if x[0] != 0 else 1.0)
        if first is None:
            first = abs(alpha)
        if abs(alpha) <= tol * max(first, 1e-300):
            return j
        v = x.copy()
        v[0] -= alpha
        v /= np.linalg.norm(v)
        A[j:, j:] -= 2.0 * np.outer(v, v @ A[j:, j:])
        norms[j + 1 :] = np.sum(A[j + 1 :, j + 1 :] ** 2, axis=0)
    return min(m, k)


def _columns(dyn):
    """(Y, its temporaries, temporaries → expressions) of a derivation: the regressor's columns
    over the Newton–Euler temporaries (the outward kinematics reused). With mimic joints, the
    links' regressor in the coordinates: Y = Gᵀ Y_links(G q + o, G q̇, G q̈) (virtual work, as for τ;
    :mod:`symdyn.coupling`)."""
    coupling = dyn.working.coupling
    if coupling is not None:
        Yb, definitions, _ = _columns(dyn.working.links)
        subs = coupling.subs
        definitions = tuple((sym, e.xreplace(subs)) for sym, e in definitions)
        Y = coupling.matrix().T * sp.Matrix(Yb).xreplace(subs)
        return Y, definitions, Temporaries.restored(definitions, prefix="_m").full
    pool = Temporaries()
    for sym, e in dyn.temporaries:  # the outward kinematics are already there
        pool.definitions.append((sym, e))
        pool._by_expr[e] = sym
    Y = regressor_columns(dyn.chain, dyn.qd, dyn.qdd, pool, drive_columns(dyn.robot))
    return Y, tuple(pool.definitions), pool.full


def regressor(dyn) -> Regressor:
    """The regressor and base parameters of a derivation (Newton–Euler temporaries reused)."""
    n = dyn.dof
    q, qd, qdd = dyn.q, dyn.qd, dyn.qdd
    drives = drive_columns(dyn.robot)
    Y, temporaries, expand = _columns(dyn)
    values = dyn.robot.constants() if dyn.working.folded else {}
    pi_values = link_parameters(dyn.robot, values)
    symbols = parameter_symbols(len(dyn.robot.links), drives)
    ncol = Y.shape[1]
    # -- structure: numeric, at random states and random values of free parameters --------------
    rng = np.random.default_rng(12345)
    state_syms = set(q) | set(qd) | set(qdd)
    defined = {sym for sym, _ in temporaries}
    seen = set().union(*(e.free_symbols for e in Y), *(e.free_symbols for _, e in temporaries))
    free = sorted(seen - state_syms - defined - set(WRENCH), key=str)
    K = max(8, (3 * ncol) // max(n, 1) + 2)
    binding = {s: rng.uniform(0.5, 2.0) for s in free}
    for syms, lo, hi in ((q, -np.pi, np.pi), (qd, -2.0, 2.0), (qdd, -3.0, 3.0)):
        for s in syms:
            binding[s] = rng.uniform(lo, hi, K)
    for s in WRENCH:
        binding[s] = np.zeros(K)
    W = evaluate_matrix(Y, binding, temporaries=temporaries).reshape(K * n, ncol) if n else np.zeros((0, ncol))
    norms = np.linalg.norm(W, axis=0)
    scale = np.where(norms > 0, norms, 1.0)
    Wn = W / scale
    nonzero = norms > RANK_TOL * max(1.0, float(norms.max(initial=0.0)))
    rank = pivoted_rank(Wn[:, nonzero]) if nonzero.any() else 0
    base: list[int] = []
    for c in range(ncol):  # first independent columns in the natural order
        if not nonzero[c]:
            continue
        trial = base + [c]
        if len(trial) > rank:
            break
        if pivoted_rank(Wn[:, trial]) == len(trial):
            base = trial
    assert len(base) == rank, (len(base), rank)
    dep = [c for c in range(ncol) if c not in base]
    # -- exact combinations ----------------------------------------------------------------------
    beta = sp.zeros(len(base), ncol)
    for k, c in enumerate(base):
        beta[k, c] = 1
    exact = True
    if dep and base:
        # the free parameters the combinations depend on (l1 in Izz1 + l1**2 m2; never g, hardly
        # ever a mass): the exact solve keeps those as symbols and fixes the others
        def stacked(b):
            return evaluate_matrix(Y, b, temporaries=temporaries).reshape(K * n, ncol) / scale

        acting = [c for c in dep if nonzero[c]]  # columns of rounding noise are 0 exactly: no say in β
        influential = _influential(stacked, binding, Wn, base, acting, free, rng) if acting else []
        fixed = {s: sp.Rational(3 + k, 2) for k, s in enumerate(free) if s not in influential}
        coeffs = _exact_beta(Y, temporaries, base, dep, n, q, qd, qdd, fixed, influential)
        if coeffs is None:
            exact = False
            coeffs = _numeric_beta(W, base, dep)
            if influential:  # numbers in β would stand for symbols: refuse rather than be wrong
                raise SymdynError(
                    dyn.robot.source,
                    "identification",
                    f"the base parameters depend on the parameters {', '.join(map(str, influential))} in a way too "
                    "large "
                    "to state exactly: give them values (constant or runtime parameters)",
                )
        for jj, c in enumerate(dep):
            for k in range(len(base)):
                beta[k, c] = coeffs[k, jj]
    return Regressor(
        dof=n,
        parameters=symbols,
        values=pi_values,
        raw=sp.ImmutableMatrix(Y),
        temporaries=temporaries,
        base=tuple(base),
        beta=sp.ImmutableMatrix(beta),
        exact=exact,
        _expand=expand,
    )


def _numeric_beta(W: np.ndarray, base: list[int], dep: list[int]) -> sp.Matrix:
    """β by least squares in double precision; entries within 1e-9 of a short decimal (or of
    0) are snapped to it when the snapped β still reproduces the dependent columns."""
    Wb, Wd = W[:, base], W[:, dep]
    num = np.linalg.lstsq(Wb, Wd, rcond=None)[0]
    big = max(1.0, float(np.abs(num).max(initial=0.0)))

    def snap(x: float) -> sp.Expr:
        if abs(x) <= 1e-10 * big:
            return sp.S.Zero
        for digits in range(1, 13):
            r = round(float(x), digits)
            if abs(r - x) <= 1e-10 * max(1.0, abs(x)):
                return sp.Rational(repr(r))
        return sp.Float(x, 17)

    snapped = np.vectorize(lambda x: float(snap(x)))(num) if num.size else num
    scale = max(1.0, float(np.abs(Wd).max(initial=0.0)))
    use = snapped if np.abs(Wb @ snapped - Wd).max(initial=0.0) <= 1e-9 * scale else num
    if use is snapped:
        return sp.Matrix(len(base), len(dep), [snap(x) for x in num.ravel()])
    return sp.Matrix(len(base), len(dep), [sp.Float(x, 17) for x in num.ravel()])


def _rational_states(n: int, count: int, seed: int):
    rnd = _random.Random(seed)
    out = []
    for _ in range(count):
        t = [sp.Rational(rnd.randint(-9, 9), rnd.randint(1, 9)) for _ in range(n)]
        out.append(
            (
                t,
                [sp.Rational(rnd.randint(-20, 20), rnd.randint(1, 7)) for _ in range(n)],
                [sp.Rational(rnd.randint(-20, 20), rnd.randint(1, 7)) for _ in range(n)],
            )
        )
    return out


#: the exact solve keeps at most this many parameters as symbols, for at most this many base columns
MAX_EXACT_SYMBOLS = 8
MAX_EXACT_BASE = 120


def _influential(stacked, binding, Wn, base, dep, free, rng) -> list:
    """The free parameters whose value changes the combinations β of the (acting) dependent
    columns ``dep`` (numerically: β again with one parameter moved at a time); the others can be
    fixed to any value for the exact solve."""
    if not free:
        return []
    b0 = np.linalg.lstsq(Wn[:, base], Wn[:, dep], rcond=None)[0]
    tol = 1e-7 * max(1.0, float(np.abs(b0).max(initial=0.0)))
    out = []
    for s in free:
        moved = dict(binding)
        moved[s] = binding[s] * rng.uniform(1.3, 1.7)
        W2 = stacked(moved)
        b2 = np.linalg.lstsq(W2[:, base], W2[:, dep], rcond=None)[0]
        if not np.all(np.isfinite(b2)) or np.abs(b2 - b0).max(initial=0.0) > tol:
            out.append(s)
    return out


def _exact_beta(Y, temporaries, base, dep, n, q, qd, qdd, fixed, influential):
    """β (p × d) in exact arithmetic, or None when the regressor is not rational in sin, cos or
    the system is too large. ``fixed``: values of the parameters β does not depend on; the
    ``influential`` ones stay symbols, and the system is solved over the field of rational
    functions in them (sympy's DomainMatrix: no expression swell, no simplification step)."""
    if len(influential) > MAX_EXACT_SYMBOLS or len(base) > MAX_EXACT_BASE:
        return None
    angle = _joint_angles(Y, temporaries, q)
    if angle is None:
        return None
    p = len(base)
    count = max(4, -(-p // max(n, 1)) + 3)
    if not influential:  # numbers only: in fractions and integers, no sympy object per entry
        rows = _fraction_stack(Y, temporaries, _state_bindings(n, (q, qd, qdd), angle, fixed, count))
        if rows is not None:
            chosen = _chosen_rows(np.array([[float(row[c]) for c in base] for row in rows]), p)
            return None if chosen is None else _solve_integer(rows, base, dep, chosen)
    Wx = _exact_stack(Y, temporaries, n, (q, qd, qdd), angle, fixed, influential, count=count)
    if any(not (e.free_symbols <= set(influential)) for e in Wx):
        return None
    Wb, Wd = Wx[:, base], Wx[:, dep]
    chosen = _independent_rows(Wb, p, influential)
    if chosen is None:
        return None
    return _solve_exact(Wb, Wd, chosen, influential)


def _joint_angles(Y, temporaries, q) -> dict[int, sp.Expr] | None:
    """Joint index -> the angle its sines and cosines take (q_i, or q_i plus one constant offset: theta_i + q_i of a
    DH table, sampled as one angle), or None when the program holds other trigonometric arguments or powers that are
    not integers."""
    angle: dict[int, sp.Expr] = {}

    def single(arg) -> bool:
        for i, qi in enumerate(q):
            offset = arg - qi
            if offset.is_number and arg.has(qi):
                return angle.setdefault(i, arg) == arg
        return False

    found: set[sp.Expr] = set()  # each distinct one looked at once
    for _, e in temporaries:
        found |= e.atoms(sp.sin, sp.cos, sp.tan, sp.Pow)
    for e in Y:
        found |= e.atoms(sp.sin, sp.cos, sp.tan)
    for f in found:  # the outcome does not depend on the order
        if isinstance(f, sp.Pow):
            if not f.exp.is_Integer:
                return None
        elif not single(f.args[0]):
            return None
    return angle


def _state_bindings(n, variables, angle, fixed, count: int):
    """For each of ``count`` states: the values of the ``fixed`` parameters, of the joints'
    sines and cosines (rational: sin = 2t/(1+t²), cos = (1−t²)/(1+t²)), of q (t), q̇ and q̈,
    and of the wrench (0)."""
    q, qd, qdd = variables
    for t, rate, acc in _rational_states(n, count, 7):
        binding = dict(fixed)
        for i in range(n):
            ti = t[i]
            a = angle.get(i, q[i])  # the joint's angle as the program writes it (q_i, or q_i + theta_i)
            binding[sp.sin(a)] = 2 * ti / (1 + ti**2)
            binding[sp.cos(a)] = (1 - ti**2) / (1 + ti**2)
            binding[q[i]] = ti  # a prismatic joint's variable (after the sines and cosines are replaced)
            binding[qd[i]] = rate[i]
            binding[qdd[i]] = acc[i]
        binding.update({s: 0 for s in WRENCH})
        yield binding


def _exact_stack(Y, temporaries, n, variables, angle, fixed, influential, count: int) -> sp.Matrix:
    """W: Y at ``count`` states whose sines and cosines are rational (:func:`_state_bindings`), stacked,
    in rational arithmetic (the ``influential`` parameters as symbols, the ``fixed`` ones at their values)."""
    rows = []
    needed = needed_temporaries(list(Y), dict(temporaries))
    for binding in _state_bindings(n, variables, angle, fixed, count):
        Ys = _substitute_trig(Y, temporaries, binding, needed)
        for r in range(n):
            rows.append(Ys.row(r))
    return sp.Matrix.vstack(*rows)


def _fraction_stack(Y, temporaries, bindings) -> list[list] | None:
    """W as :func:`_exact_stack` makes it when every value is a number: rows of Python
    fractions (sign(q̇) of the friction columns exact ±1), or None when the program holds
    something else (a float, another function)."""
    needed = needed_temporaries(list(Y), dict(temporaries))
    rows: list[list] = []
    for binding in bindings:
        Ys = _exact_rows(Y, temporaries, binding, needed)
        if Ys is None:
            return None
        rows.extend(Ys)
    return rows


def _chosen_rows(Wbn: np.ndarray, p: int) -> list[int] | None:
    """The first p rows of Wbn that are independent (numerically), or None when there are fewer."""
    chosen: list[int] = []
    for r in range(Wbn.shape[0]):
        trial = chosen + [r]
        if np.linalg.matrix_rank(Wbn[trial, :] / np.maximum(1, np.abs(Wbn).max())) == len(trial):
            chosen = trial
        if len(chosen) == p:
            break
    return chosen if len(chosen) == p else None


def _independent_rows(Wb: sp.Matrix, p: int, influential) -> list[int] | None:
    """p independent rows of the base columns, chosen numerically on the exact matrix (the
    ``influential`` parameters at probe values), or None when there are fewer."""
    probe = {s: 1.3 + 0.1 * k for k, s in enumerate(influential)}
    Wbn = np.array(Wb.xreplace(probe).evalf(30), dtype=float) if influential else np.array(Wb, dtype=float)
    return _chosen_rows(Wbn, p)


def _solve_exact(Wb: sp.Matrix, Wd: sp.Matrix, chosen: list[int], influential):
    """β with W_b β = W_d solved exactly on the ``chosen`` rows, over the field of rational functions
    in the ``influential`` parameters, or None when it does not satisfy every row."""
    gens = list(influential)
    try:
        dWb, dWd = (_domain_matrix(W, gens) for W in (Wb, Wd))
        dWb, dWd = dWb.unify(dWd)
        field = dWb.domain.get_field()
        dWb, dWd = dWb.convert_to(field), dWd.convert_to(field)
        sol = dWb.extract(chosen, list(range(Wb.shape[1]))).lu_solve(dWd.extract(chosen, list(range(Wd.shape[1]))))
        # every row (not only the chosen ones) must be satisfied exactly
        if not (dWb.matmul(sol) - dWd).is_zero_matrix:
            return None
    except (
        ValueError,
        ZeroDivisionError,
        NotImplementedError,
        sp.polys.polyerrors.PolificationFailed,
        sp.polys.polyerrors.CoercionFailed,
    ):
        return None
    return sol.to_Matrix().applyfunc(lambda e: sp.expand(sp.cancel(e)) if e.free_symbols else e)


def _solve_integer(rows: list[list], base: list[int], dep: list[int], chosen: list[int]):
    """β with W_b β = W_d for W given as rows of fractions: each row scaled to integers, the
    ``chosen`` rows of [W_b | W_d] reduced to R = [den·1 | den·β] by sympy's ``rref_den`` (its
    Gauss–Jordan method, which clears the denominators at the end), and every row checked in
    integers; None when a row is not satisfied. (The LU solve over QQ and its check in
    fractions, :func:`_solve_exact`'s way, took 0.36 s on the dense PUMA; this takes 0.08 s.)"""
    from sympy.polys.domains import ZZ
    from sympy.polys.matrices import DomainMatrix

    p, d = len(base), len(dep)
    ints = []
    for row in rows:
        row = [row[c] for c in base] + [row[c] for c in dep]
        scale = math.lcm(*(x.denominator for x in row))
        ints.append([x.numerator * (scale // x.denominator) for x in row])
    picked = DomainMatrix([ints[r] for r in chosen], (len(chosen), p + d), ZZ)
    try:
        reduced, den, pivots = picked.rref_den(method="GJ")
    except (AttributeError, TypeError):  # pragma: no cover - sympy before 1.13: over QQ
        W = sp.Matrix([[sp.Rational(x.numerator, x.denominator) for x in row] for row in rows])
        return _solve_exact(W[:, base], W[:, dep], chosen, [])
    if tuple(pivots) != tuple(range(p)):
        return None
    X = reduced.extract(list(range(p)), list(range(p, p + d)))
    A = DomainMatrix([r[:p] for r in ints], (len(ints), p), ZZ)
    B = DomainMatrix([r[p:] for r in ints], (len(ints), d), ZZ)
    if not (A.matmul(X) - B.mul(den)).is_zero_matrix:  # every row, not only the chosen ones
        return None
    den = int(den)
    return sp.Matrix(p, d, [sp.Rational(int(x), den) for row in X.to_list() for x in row])


def _domain_matrix(W: sp.Matrix, gens: list):
    """W as a DomainMatrix: over QQ, entry by entry, when every entry is a rational number
    (sympy's domain construction inspects each entry as an expression first), else over the
    domain sympy constructs (rational functions in ``gens``, or another)."""
    from sympy.polys.domains import QQ
    from sympy.polys.matrices import DomainMatrix

    rows = W.tolist()
    if gens:
        return DomainMatrix.from_list_sympy(*W.shape, rows, gens=gens)
    if all(e.is_Rational for row in rows for e in row):
        return DomainMatrix([[QQ(int(e.p), int(e.q)) for e in row] for row in rows], W.shape, QQ)
    return DomainMatrix.from_Matrix(W)


class _NotRational(Exception):
    """An expression the exact evaluator does not take (a float, a function other than sign)."""


def _exact_rows(Y, temporaries, binding, needed: set) -> list[list] | None:
    """Y at one state in rational arithmetic (Python fractions: no sympy object per operation),
    as rows of fractions, or None when something in the program is not a rational function of
    the bound values. The ``needed`` temporaries are evaluated in program order, each one's
    short tree on its own."""
    from fractions import Fraction

    env: dict = {}
    for k, v in binding.items():
        v = sp.sympify(v)
        if not v.is_Rational:
            return None
        env[k] = Fraction(int(v.p), int(v.q))

    def value(e):
        if e in env:
            return env[e]
        if e.is_Rational:
            return Fraction(int(e.p), int(e.q))
        if e.is_Add:
            total = Fraction(0)
            for a in e.args:
                total += value(a)
            return total
        if e.is_Mul:
            prod = Fraction(1)
            for a in e.args:
                prod *= value(a)
            return prod
        if e.is_Pow and e.exp.is_Integer:
            return value(e.base) ** int(e.exp)
        if isinstance(e, sp.sign):
            x = value(e.args[0])
            return Fraction((x > 0) - (x < 0))
        raise _NotRational(e)  # a float, another function, or a symbol without a value

    try:
        for sym, e in temporaries:
            if sym in needed and sym not in env:
                env[sym] = value(e)
        return [[value(e) for e in Y.row(r)] for r in range(Y.rows)]
    except (_NotRational, ZeroDivisionError):
        return None


def _substitute_trig(Y, temporaries, binding, needed: set):
    """Y at one state by substitution (the ``needed`` temporaries in program order), for
    parameters kept as symbols."""
    env = {}
    trig = {k: v for k, v in binding.items() if isinstance(k, (sp.sin, sp.cos))}
    plain = {k: v for k, v in binding.items() if not isinstance(k, (sp.sin, sp.cos))}
    env.update(plain)
    for sym, e in temporaries:
        if sym in needed:
            env[sym] = e.xreplace(trig).xreplace(env)
    return sp.Matrix(Y).applyfunc(lambda e: e.xreplace(trig).xreplace(env))
