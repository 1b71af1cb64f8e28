"""One spec per emitted function; every target (C, numpy, report) renders the same specs.

A :class:`FunctionSpec` names the function, its inputs and outputs (flat,
row-major), the equation it implements, and the straight-line
:class:`~symdyn.optimize.Program` computing it. Cartesian functions
of robots whose closed forms are not derived ("composed") compute J, M, ...
into local arrays and finish with a second straight-line program (``solve``),
as forward dynamics does: every target prints the same two programs.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from functools import cached_property
from typing import Callable, Sequence

import sympy as sp

from .. import symbols as S
from ..cost import OpCount
from ..optimize import Program, build_program, keep_outputs, merge_programs
from ..result import Dynamics
from ..symbols import TIP_FORCE, TIP_MOMENT, velocity_pairs
from .functions import CARTESIAN, FRAME_FUNCTIONS, FUNCTIONS, NOT_FLOATING, family, frame_function, names

__all__ = ["Array", "FunctionSpec", "function_specs", "function_names", "wrench_names"]


@dataclass(frozen=True)
class Array:
    """A flat array argument or local: name, rows × cols (row-major)."""

    name: str
    rows: int
    cols: int = 1
    matrix: bool = False  # a matrix even when it has one column (1-dof robots)

    @property
    def size(self) -> int:
        return self.rows * self.cols

    @property
    def is_matrix(self) -> bool:
        return self.matrix or self.cols != 1

    @property
    def shape(self) -> tuple[int, ...]:
        return (self.rows, self.cols) if self.is_matrix else (self.rows,)


@dataclass(frozen=True)
class FunctionSpec:
    """An emitted function.

    inputs / outputs: argument arrays in order; locals: arrays the program fills
    for ``solve``; program: the straight-line computation whose outputs are named
    like the output (or local) arrays; symmetric: names of square outputs whose
    lower triangle mirrors the upper one; status: returns 0, or 1 at a singular
    configuration; check: local holding det J for the singularity test (closed
    Cartesian forms); solve: a second straight-line program over the locals (the unrolled
    LDLᵀ solve of forward dynamics, the Householder QR of J of composed Cartesian forms), whose
    locals named in ``positive`` must be > 0 (else status 1) and whose output ``solve_check``
    is the scale-free |det J| of a composed Cartesian form (below SINGULAR_TOL: status 1);
    scalar: the single output is a number (numpy returns it without the last axis).
    """

    name: str
    summary: str
    equation: str
    inputs: tuple[Array, ...]
    outputs: tuple[Array, ...]
    program: Program
    locals: tuple[Array, ...] = ()
    symmetric: tuple[str, ...] = ()
    status: bool = False
    check: str | None = None
    solve: Program | None = None
    solve_check: str | None = None
    positive: tuple[str, ...] = ()
    scalar: bool = False
    #: the template forms dqdd_dq = −Minv dtau_dq and dqdd_dqd = −Minv dtau_dqd from the solve's
    #: locals (forward-dynamics derivatives; their arithmetic is ``extra``)
    products: bool = False
    #: arithmetic of the template's own loops (forward-dynamics derivatives: the −M⁻¹ products)
    extra: OpCount | None = None
    status_doc: str = (
        "at a singular configuration (|det J| < SINGULAR_TOL (|J|_F / sqrt(n))^n, a test free of the "
        "scale of J; outputs NaN)"
    )
    #: a bundle's members and the names its outputs have in it (:mod:`symdyn.codegen.bundle`)
    bundle: tuple[tuple[str, tuple[str, ...]], ...] = ()

    def ops(self) -> OpCount:
        """The arithmetic that executes: the programs and the ``fabs`` of the singularity test."""
        total = self.program.ops()
        if self.solve is not None:
            total += self.solve.ops()
        if self.check is not None or self.solve_check is not None:
            total += OpCount(calls=Counter({"fabs": 1}))
        if self.extra is not None:
            total += self.extra
        return total

    @property
    def temporaries(self) -> int:
        return len(self.program.assignments) + (len(self.solve.assignments) if self.solve is not None else 0)


def _total(c: OpCount) -> int:
    return c.mul + c.add + c.div + sum(c.calls.values())


def _pair_names(n: int) -> str:
    """Column order of [qd qd] (6.64), 1-based."""
    pairs = [f"({i + 1},{j + 1})" for i, j in velocity_pairs(n)]
    if not pairs:
        return "none (one joint)"
    return ", ".join(pairs) if len(pairs) <= 4 else f"{pairs[0]}, {pairs[1]}, ..., {pairs[-1]}"


def _upper(m: sp.MatrixBase) -> list[sp.Expr]:
    """Row-major entries with the strict lower triangle set to 0 (mirrored when emitted)."""
    n = m.shape[0]
    m = sp.Matrix(m)
    return [m[i, j] if j >= i else sp.S.Zero for i in range(n) for j in range(n)]


#: functions whose programs come from the recursion's raw terms (the ones a variant can make cheaper)
RECURSION_FUNCTIONS = (
    "inverse_dynamics",
    "forward_dynamics",
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
    "inverse_dynamics_wrench",
    "mass_matrix",
    "dynamics_terms",
    "velocity_terms",
    "gravity_terms",
    "coriolis_coefficients",
    "centrifugal_coefficients",
    "coriolis_matrix",
    "kinetic_energy",
)


def function_specs(dyn: Dynamics, names: Sequence[str] | None = None) -> list[FunctionSpec]:
    """The specs of every function emitted for ``dyn`` (or of those in ``names``), in header order.

    When the derivation carries variants (the same terms by another recursion,
    :attr:`WorkingTerms.variants`), each function's program is the cheapest of them."""
    specs = _function_specs(dyn, names)
    for variant in dyn.working.variants:
        wanted = [s.name for s in specs if s.name in RECURSION_FUNCTIONS]
        if not wanted:
            break
        other = {s.name: s for s in _function_specs(variant, wanted)}
        specs = [
            other[s.name] if s.name in other and _total(other[s.name].ops()) < _total(s.ops()) else s for s in specs
        ]
    for s in specs:
        _registered(s)
    return specs


def _registered(s: FunctionSpec) -> None:
    """A spec is what the registry says of its function: inputs, outputs and status."""
    f = FUNCTIONS[family(s.name)[0]]
    got = (tuple(a.name for a in s.inputs), tuple(a.name for a in s.outputs), s.status)
    if got != (f.inputs, f.outputs, f.status):
        raise AssertionError(
            f"the spec of {s.name} ({got}) differs from its registry entry ({f.inputs}, {f.outputs}, {f.status})"
        )


class _Builders:
    """The spec builders of one derivation, one per function family (:func:`_function_specs`):
    the arrays and raw terms they read, the cheapest-program choice they share (:meth:`spec`),
    and the programs several functions share, each built once, when first needed."""

    def __init__(self, dyn: Dynamics) -> None:
        n = dyn.dof
        self.dyn, self.n = dyn, n
        self.npairs = n * (n - 1) // 2
        self.expand = dyn.working.expand  # temporaries → expressions (identity for Lagrange)
        self.temporaries = dyn.temporaries
        self.small = n <= 3  # small enough to also try fully expanded and canonical forms
        self.q, self.qd, self.qdd = Array("q", dyn.nq), Array("qd", n), Array("qdd", n)
        self.raw = dyn.working.raw
        self.rigid = sp.Matrix(self.raw.rigid_tau)
        self.F = sp.Matrix(self.raw.F)
        self.Cm = sp.Matrix(self.raw.Cm)
        self.T_tool = dyn.working.transforms[-1]
        # robots small enough for canonical forms also offer those (collected trigonometric sums)
        self.tidy = dyn.dof <= 3

    @staticmethod
    def entries(m) -> list[sp.Expr]:
        """Raw entries: expressions over the Newton–Euler temporaries."""
        return list(sp.Matrix(m))

    def spec(
        self, name, inputs, outs, arrays, local_names=(), alternatives=(), fields=None, suffix="", **kw
    ) -> FunctionSpec:
        """A spec whose program is the cheapest of the given output forms; its summary and
        equation are the registry's (:mod:`symdyn.codegen.functions`)."""
        dyn, X, temporaries = self.dyn, self.expand, self.temporaries
        f = FUNCTIONS[name]
        summary, equation = f.summary_for(**(fields or {})) + suffix, f.equation
        best = None
        programs = [lambda: build_program([(a.name, e) for a, e in zip(arrays, outs)], dyn.nq, temporaries)]
        if self.small and temporaries:
            programs.append(lambda: build_program([(a.name, [X(x) for x in e]) for a, e in zip(arrays, outs)], dyn.nq))
        for candidate in alternatives:
            programs.append(lambda c=candidate: build_program([(a.name, e) for a, e in zip(arrays, c)], dyn.nq))
        for make in programs:
            program = make()
            cost = _total(program.ops())
            if best is None or cost < best[0]:
                best = (cost, program)
        outputs = tuple(a for a in arrays if a.name not in local_names)
        locals_ = tuple(a for a in arrays if a.name in local_names)
        return FunctionSpec(name, summary, equation, tuple(inputs), outputs, best[1], locals=locals_, **kw)

    def alt(self, attr_or_matrix, transform=list):
        """The canonical form (a Dynamics attribute, or a matrix) as an alternative output, on small robots only."""
        if not self.tidy:
            return ()
        m = getattr(self.dyn, attr_or_matrix) if isinstance(attr_or_matrix, str) else attr_or_matrix
        return ([transform(sp.Matrix(m))],)

    # -- the programs several functions share ------------------------------------------------------
    @cached_property
    def mass_and_h(self) -> Program:
        """M and h = V + G + F in one program, which forward_dynamics, dynamics_terms and
        forward_dynamics_derivatives share."""
        return _mass_and_h_program(self.dyn, self.entries)

    @cached_property
    def _forward_pair(self) -> tuple[FunctionSpec, FunctionSpec]:
        """forward_dynamics and dynamics_terms, which share one program."""
        return _forward_dynamics_spec(self.dyn, self.entries, self.q, self.qd, program=self.mass_and_h)

    @cached_property
    def _tau_derivatives(self) -> FunctionSpec:
        """inverse_dynamics_derivatives, built once: forward_dynamics_derivatives computes it too."""
        return _inverse_dynamics_derivatives_spec(self.dyn, self.q, self.qd, self.qdd)

    # -- one builder per function family -----------------------------------------------------------
    def inverse_dynamics(self) -> FunctionSpec:
        """tau = M qdd + V + G + F (6.45)-(6.53), (6.114)."""
        return self.spec(
            "inverse_dynamics",
            [self.q, self.qd, self.qdd],
            [self.entries(self.rigid + self.F)],
            [Array("tau", self.n)],
            alternatives=self.alt("tau"),
        )

    def forward_dynamics(self) -> FunctionSpec:
        """qdd = M^-1 (tau - h) (6.115): the shared M and h, then an unrolled LDLᵀ solve."""
        return self._forward_pair[0]

    def inverse_dynamics_derivatives(self) -> FunctionSpec:
        """∂τ/∂q and ∂τ/∂qd: (6.45)-(6.53), (6.114) differentiated."""
        return self._tau_derivatives

    def forward_dynamics_derivatives(self) -> FunctionSpec:
        """∂qdd/∂q, ∂qdd/∂qd and M⁻¹: (6.115) differentiated, from the shared M, h and ∂τ/∂x."""
        return _forward_dynamics_derivatives_spec(
            self.dyn, self.entries, self.q, self.qd, self._tau_derivatives, self.mass_and_h
        )

    def inverse_dynamics_wrench(self) -> FunctionSpec:
        """tau with a wrench f_tip on the tool: (6.45)-(6.53) with f_{n+1}, n_{n+1}."""
        dyn = self.dyn
        return self.spec(
            "inverse_dynamics_wrench",
            [self.q, self.qd, self.qdd, Array("f_tip", 6)],
            [self.entries(self.rigid + self.F + sp.Matrix(self.raw.wrench))],
            [Array("tau", self.n)],
            alternatives=self.alt(dyn.tau_wrench(TIP_FORCE, TIP_MOMENT) if self.tidy else None),
        )

    def mass_matrix(self) -> FunctionSpec:
        """M (6.59)-(6.60), its upper triangle computed (mirrored when emitted)."""
        n = self.n
        return self.spec(
            "mass_matrix",
            [self.q],
            [_upper(sp.Matrix(n, n, self.entries(self.raw.M)))],
            [Array("M", n, n, True)],
            symmetric=("M",),
            alternatives=self.alt("M", _upper),
        )

    def dynamics_terms(self) -> FunctionSpec:
        """M and h together (6.59), (6.114): forward dynamics' first program on its own."""
        return self._forward_pair[1]

    def velocity_terms(self) -> FunctionSpec:
        """V (6.59), (6.61)."""
        return self.spec(
            "velocity_terms",
            [self.q, self.qd],
            [self.entries(self.raw.V)],
            [Array("V", self.n)],
            alternatives=self.alt("V"),
        )

    def gravity_terms(self) -> FunctionSpec:
        """G (6.59), (6.62)."""
        return self.spec(
            "gravity_terms", [self.q], [self.entries(self.raw.G)], [Array("G", self.n)], alternatives=self.alt("G")
        )

    def friction_terms(self) -> FunctionSpec:
        """F (6.110)-(6.112)."""
        return self.spec("friction_terms", [self.qd], [self.entries(self.F)], [Array("F", self.n)])

    def coriolis_coefficients(self) -> FunctionSpec:
        """B (6.63)-(6.64), its columns the velocity pairs."""
        return self.spec(
            "coriolis_coefficients",
            [self.q],
            [self.entries(self.raw.B)],
            [Array("B", self.n, self.npairs, True)],
            alternatives=self.alt("B"),
            fields={"pairs": _pair_names(self.n)},
        )

    def centrifugal_coefficients(self) -> FunctionSpec:
        """C (6.63), (6.65)."""
        return self.spec(
            "centrifugal_coefficients",
            [self.q],
            [self.entries(self.raw.C)],
            [Array("C", self.n, self.n, True)],
            alternatives=self.alt("C"),
        )

    def coriolis_matrix(self) -> FunctionSpec:
        """The Christoffel-form Coriolis matrix Cm (Exercise 6.17)."""
        return self.spec(
            "coriolis_matrix",
            [self.q, self.qd],
            [self.entries(self.Cm)],
            [Array("Cm", self.n, self.n, True)],
            alternatives=self.alt("coriolis_matrix"),
        )

    def forward_kinematics(self) -> FunctionSpec:
        """The tool frame in {0} (3.6)."""
        dyn = self.dyn
        return self.spec(
            "forward_kinematics",
            [self.q],
            [list(self.T_tool)],
            [Array("T", 4, 4, True)],
            alternatives=self.alt(dyn.transforms[-1] if self.tidy else None),
        )

    def kinetic_energy(self) -> FunctionSpec:
        """k = 1/2 qdᵀ M qd (6.69)-(6.71)."""
        dyn = self.dyn
        qdv = sp.Matrix(dyn.qd)
        k_raw = (qdv.T * sp.Matrix(self.raw.M) * qdv)[0] / 2
        return self.spec(
            "kinetic_energy",
            [self.q, self.qd],
            [[k_raw]],
            [Array("k", 1)],
            scalar=True,
            alternatives=self.alt(sp.Matrix([dyn.kinetic_energy]) if self.tidy else None),
        )

    def potential_energy(self) -> FunctionSpec:
        """u (6.73)-(6.74)."""
        dyn = self.dyn
        return self.spec(
            "potential_energy",
            [self.q],
            [[dyn.working.energies[1]]],
            [Array("u", 1)],
            scalar=True,
            alternatives=self.alt(sp.Matrix([dyn.potential_energy]) if self.tidy else None),
        )

    # -- a floating base's centroidal functions ---------------------------------------------------
    def _centroidal(self, key: str) -> list[sp.Expr]:
        """The raw entries of a centroidal term."""
        return self.entries(self.dyn.centroidal_raw[key])

    def center_of_mass(self) -> FunctionSpec:
        """The whole robot's centre of mass in the world."""
        return self.spec("center_of_mass", [self.q], [self._centroidal("center_of_mass")], [Array("com", 3)])

    def centroidal_momentum_matrix(self) -> FunctionSpec:
        """A_g (6 x NV): h_g = A_g qd."""
        return self.spec(
            "centroidal_momentum_matrix",
            [self.q],
            [self._centroidal("centroidal_momentum_matrix")],
            [Array("Ag", 6, self.n, True)],
        )

    def centroidal_drift(self) -> FunctionSpec:
        """dA_g/dt qd (6)."""
        return self.spec(
            "centroidal_drift", [self.q, self.qd], [self._centroidal("centroidal_drift")], [Array("dhg", 6)]
        )

    def integrate(self) -> FunctionSpec:
        """q ⊕ qd dt on the manifold."""
        return _integrate_spec(self.dyn, self.q, self.qd)


def _function_specs(dyn: Dynamics, names: Sequence[str] | None = None) -> list[FunctionSpec]:
    """The specs of ``dyn``'s functions (or of those in ``names``), in the registry's order: the
    joint-space builders (:class:`_Builders`), the Cartesian ones with a task, the centroidal
    ones of a floating base (else identification), the operational frames'."""
    b = _Builders(dyn)
    makers: dict[str, Callable[[], FunctionSpec]] = {
        "inverse_dynamics": b.inverse_dynamics,
        "forward_dynamics": b.forward_dynamics,
        "inverse_dynamics_derivatives": b.inverse_dynamics_derivatives,
        "forward_dynamics_derivatives": b.forward_dynamics_derivatives,
        "inverse_dynamics_wrench": b.inverse_dynamics_wrench,
        "mass_matrix": b.mass_matrix,
        "dynamics_terms": b.dynamics_terms,
        "velocity_terms": b.velocity_terms,
        "gravity_terms": b.gravity_terms,
        "friction_terms": b.friction_terms,
        "coriolis_coefficients": b.coriolis_coefficients,
        "centrifugal_coefficients": b.centrifugal_coefficients,
        "coriolis_matrix": b.coriolis_matrix,
        "forward_kinematics": b.forward_kinematics,
        "kinetic_energy": b.kinetic_energy,
        "potential_energy": b.potential_energy,
    }
    if dyn.robot.task is not None:
        makers.update(_cartesian_specs(dyn, b.spec, b.entries, b.q, b.qd))
    if dyn.floating:  # the centroidal functions; no B, C, identification (functions.NOT_FLOATING)
        makers.update(
            {
                "center_of_mass": b.center_of_mass,
                "centroidal_momentum_matrix": b.centroidal_momentum_matrix,
                "centroidal_drift": b.centroidal_drift,
                "integrate": b.integrate,
            }
        )
        for name in NOT_FLOATING:
            makers.pop(name, None)
    else:
        makers.update(_identification_specs(dyn, b.q, b.qd, b.qdd))
    makers.update(_frame_specs(dyn, b.q, b.qd))
    if not dyn.chain.has_tool:  # a tree without a tool frame: no wrench, no forward kinematics of the tool
        for name in ("inverse_dynamics_wrench", "forward_kinematics"):
            del makers[name]
    known = function_names(dyn)  # the registry's order
    assert set(makers) == set(known), set(makers) ^ set(known)
    if names is None:
        return [makers[name]() for name in known]
    unknown = sorted(set(names) - set(known))
    if unknown:
        raise KeyError(f"no emitted function {unknown[0]!r} for {dyn.robot.name} (known: {', '.join(known)})")
    return [makers[name]() for name in known if name in set(names)]


def _integrate_spec(dyn: Dynamics, q: Array, qd: Array) -> FunctionSpec:
    """q ⊕ qd dt of a floating base, one program over its own temporaries
    (:func:`symdyn.dynamics.floating.integrate`)."""
    outputs, pool = dyn.integrate_program
    f = FUNCTIONS["integrate"]
    program = build_program([("q_next", outputs)], dyn.nq, tuple(pool.definitions))
    return FunctionSpec(
        "integrate", f.summary, f.equation, (q, qd, Array("dt", 1)), (Array("q_next", dyn.nq),), program
    )


def function_names(dyn: Dynamics) -> list[str]:
    """Names of the functions emitted for ``dyn``, in header order (nothing is built)."""
    from ..kinematics.operational import frame_identifiers

    return names(dyn.robot.task is not None, dyn.chain.has_tool, frame_identifiers(dyn.frames), dyn.floating)


def _frame_specs(dyn: Dynamics, q: Array, qd: Array) -> list[tuple[str, Callable[[], FunctionSpec]]]:
    """Per operational frame: its placement (4 x 4), Jacobian (6 x n, LOCAL_WORLD_ALIGNED) and
    drift (6), each one straight-line program over the frame kinematics' temporaries
    (:mod:`symdyn.kinematics.operational`), printed by every target."""
    n = dyn.dof
    out: list[tuple[str, Callable[[], FunctionSpec]]] = []

    def make(fam: str, t) -> FunctionSpec:
        terms, definitions, _ = dyn.operational
        f = FUNCTIONS[fam]
        fields = {"frame": t.name, "link": dyn.robot.link_name(t.link)}
        if fam == "frame_placement":
            arrays, entries, inputs = [Array("T", 4, 4, True)], list(t.placement), (q,)
        elif fam == "frame_jacobian":
            arrays, entries, inputs = [Array("J", 6, n, True)], list(t.jacobian), (q,)
        else:
            arrays, entries, inputs = [Array("a", 6)], list(t.drift), (q, qd)
        programs = [build_program([(arrays[0].name, entries)], dyn.nq, definitions)]
        if n <= 3:  # small robots: the explicit entries in canonical form too (c12, s12), when cheaper
            full = dyn.operational[2].full
            programs.append(build_program([(arrays[0].name, [dyn.working.tidy(full(e)) for e in entries])], dyn.nq))
        program = min(programs, key=lambda p: _total(p.ops()))
        return FunctionSpec(
            frame_function(fam, t.ident), f.summary_for(**fields), f.equation, inputs, tuple(arrays), program
        )

    if not dyn.frames:
        return out
    for t in dyn.operational[0]:
        for fam in FRAME_FUNCTIONS:
            out.append((frame_function(fam, t.ident), lambda fam=fam, t=t: make(fam, t)))
    return out


def _identification_specs(
    dyn: Dynamics, q: Array, qd: Array, qdd: Array
) -> list[tuple[str, Callable[[], FunctionSpec]]]:
    """The regressor Y (n x 12n, plus the drive-train columns), the base regressor Y_b (n x p) and the base
    parameters π_b."""
    n = dyn.dof

    def regressor() -> FunctionSpec:
        R = dyn.identification
        cols = R.raw.shape[1]
        links = len(dyn.robot.links)  # mimic joints: every link's parameters (12 per link), fewer coordinates
        extra = cols - 12 * links
        drives = f", then {', '.join(str(s) for s in R.parameters[12 * links :])} (drive train)" if extra else ""
        twelve = "12n" if links == n else f"12 x {links} links"
        f = FUNCTIONS["regressor"]
        return FunctionSpec(
            "regressor",
            f.summary_for(cols=twelve if not extra else f"({twelve} + {extra})", drives=drives),
            f.equation,
            (q, qd, qdd),
            (Array("Y", n, cols, True),),
            build_program([("Y", list(R.raw))], dyn.nq, R.temporaries),
        )

    def base_regressor() -> FunctionSpec:
        R = dyn.identification
        f = FUNCTIONS["base_regressor"]
        return FunctionSpec(
            "base_regressor",
            f.summary_for(p=str(R.p)),
            f.equation,
            (q, qd, qdd),
            (Array("Yb", n, R.p, True),),
            build_program([("Yb", list(R.base_raw))], dyn.nq, R.temporaries),
        )

    def base_parameters() -> FunctionSpec:
        R = dyn.identification
        f = FUNCTIONS["base_parameters"]
        return FunctionSpec(
            "base_parameters",
            f.summary_for(p=str(R.p)),
            f.equation,
            (),
            (Array("pb", R.p),),
            build_program([("pb", list(R.base_values))], dyn.nq),
        )

    return [("regressor", regressor), ("base_regressor", base_regressor), ("base_parameters", base_parameters)]


def _mass_and_h_program(dyn: Dynamics, entries) -> Program:
    """M (upper triangle) and h = V + G + F in one program, the cheapest of its forms."""
    n = dyn.dof
    raw = dyn.working.raw
    M_upper = _upper(sp.Matrix(n, n, entries(raw.M)))
    # h = V + G + F: one recursion with rates and gravity, or V and G apart (whichever is cheaper)
    programs = [
        build_program([("M", M_upper), ("h", entries(sp.Matrix(h) + sp.Matrix(raw.F)))], dyn.nq, dyn.temporaries)
        for h in (raw.vg, sp.Matrix(raw.V) + sp.Matrix(raw.G))
    ]
    if n <= 3:  # canonical forms, when cheaper
        canonical = list((sp.Matrix(dyn.V) + sp.Matrix(dyn.G) + sp.Matrix(dyn.F)).applyfunc(dyn.working.tidy))
        programs.append(build_program([("M", _upper(dyn.M)), ("h", canonical)], dyn.nq))
    return min(programs, key=lambda p: _total(p.ops()))


def _entry(array: str, i: int, j: int | None = None) -> sp.Symbol:
    """The symbol a second program (``FunctionSpec.solve``) reads for entry (i, j) of a local or
    input array (entry i of a vector); :func:`solve_entries` names them for the printers."""
    return sp.Symbol(f"_{array}{i}" if j is None else f"_{array}{i}_{j}", real=True)


def _indices(m: sp.MatrixBase) -> list[tuple[int, ...]]:
    """The (i, j) of a matrix's entries, (i,) of a column vector's (as :func:`_entry` names them)."""
    return [(i,) for i in range(m.rows)] if m.cols == 1 else [(i, j) for i in range(m.rows) for j in range(m.cols)]


def solve_entries(spec: "FunctionSpec") -> dict[sp.Symbol, tuple[str, int, int, bool]]:
    """What each array-entry symbol of ``spec.solve`` stands for: (array, row, col, is_matrix)."""
    out = {}
    for a in (*spec.inputs, *spec.locals, *spec.outputs):
        for i in range(a.rows):
            if a.is_matrix:
                for j in range(a.cols):
                    out[_entry(a.name, i, j)] = (a.name, i, j, True)
            else:
                out[_entry(a.name, i)] = (a.name, i, 0, False)
    return out


class _Unrolled:
    """Straight-line assignments of an unrolled factorisation and its solves (local names
    prefixed by ``tag``); an exact zero (a structural zero of a tree's M, a zero entry of J) is
    never computed and costs nothing."""

    def __init__(self, tag: str = "", alias: bool = False) -> None:
        self.tag = tag
        self.alias = alias  # a value that is one symbol is used as it is (no copy)
        self.assign: list[tuple[sp.Symbol, sp.Expr]] = []

    def local(self, name: str, value: sp.Expr) -> sp.Expr:
        if value == 0:
            return sp.S.Zero
        if self.alias and value.is_Symbol:
            return value
        sym = S.local(self.tag + name)
        self.assign.append((sym, value))
        return sym

    def chain(self, name: str, first: sp.Expr, terms: list) -> sp.Expr:
        """first − t_0 − t_1 − …, the terms subtracted in the order given (the order their operands
        become available), each partial a named local: C may not reassociate a sum, so one
        expression, printed in SymPy's term order, would put the latest pivot's product first and
        make every pivot wait for the whole sum. Same operations; the last partial is returned
        unnamed (the caller names it)."""
        terms = [t for t in terms if t != 0]
        value = first
        for k, t in enumerate(terms):
            if k:
                value = self.local(f"{name}s{k}", value)
            value = value - t
        return value

    def program(self, outputs: tuple) -> Program:
        """The assignments the outputs need (a temporary no output reads, such as a row of R that
        multiplies a structural zero, is dropped), in order, and the outputs."""
        needed = set().union(*(e.free_symbols for _, es in outputs for e in es))
        kept = []
        for sym, value in reversed(self.assign):
            if sym in needed:
                kept.append((sym, value))
                needed |= value.free_symbols
        return Program(assignments=tuple(reversed(kept)), outputs=outputs)

    def ldlt(self, m) -> tuple[list, list, list]:
        """m = L D Lᵀ (L unit lower triangular), pivots in the order of m's rows, no square roots:
        one division per pivot (its reciprocal r_j); E_ij = L_ij D_j, the entry before its scaling
        by r_j, is shared by the updates (one multiplication per entry, not two)."""
        n = len(m)
        L = [[None] * n for _ in range(n)]
        E = [[None] * n for _ in range(n)]
        D, invD = [None] * n, [None] * n
        for j in range(n):
            D[j] = self.local(f"d{j}", self.chain(f"d{j}_", m[j][j], [L[j][k] * E[j][k] for k in range(j)]))
            invD[j] = self.local(f"r{j}", 1 / D[j])
            for i in range(j + 1, n):
                # E_ij = L_ij D_j is the entry before its scaling: kept, not multiplied back
                E[i][j] = self.local(
                    f"e{i}_{j}", self.chain(f"e{i}_{j}_", m[i][j], [L[i][k] * E[j][k] for k in range(j)])
                )
                L[i][j] = self.local(f"l{i}_{j}", E[i][j] * invD[j])
        return L, D, invD

    def solve(self, L, invD, b, forward: str, backward: str, last: bool = True) -> list:
        """x with L D Lᵀ x = b: L z = b, then D Lᵀ x = z; temporaries ``forward{i}``, ``backward{i}``
        (the first entry of x stays an expression unless ``last``)."""
        n = len(b)
        z = [None] * n
        for i in range(n):
            z[i] = self.local(f"{forward}{i}", self.chain(f"{forward}{i}_", b[i], [L[i][k] * z[k] for k in range(i)]))
        x = [None] * n
        for i in reversed(range(n)):  # x_k of the latest pivots (k = i + 1 last) are ready last
            value = self.chain(f"{backward}{i}_", z[i] * invD[i], [L[k][i] * x[k] for k in reversed(range(i + 1, n))])
            x[i] = self.local(f"{backward}{i}", value) if (i > 0 or last) else value
        return x

    def inverse(self, L, invD) -> list[list]:
        """(L D Lᵀ)^-1 = Wᵀ D^-1 W with W = L^-1 (unit lower triangular), symmetric."""
        n = len(invD)
        W = [[sp.S.One if i == j else sp.S.Zero for j in range(n)] for i in range(n)]
        for i in range(n):
            for j in range(i):
                W[i][j] = self.local(f"w{i}_{j}", -sp.Add(*(L[i][k] * W[k][j] for k in range(j, i))))
        R = [[None] * n for _ in range(n)]
        for i in range(n):
            for j in range(i, n):
                R[i][j] = R[j][i] = self.local(f"v{i}_{j}", sp.Add(*(W[k][i] * invD[k] * W[k][j] for k in range(j, n))))
        return R


def _forward_dynamics_spec(
    dyn: Dynamics, entries, q: Array, qd: Array, inverse: bool = False, program: Program | None = None
) -> tuple[FunctionSpec, FunctionSpec]:
    """qdd = M^-1 (tau - V - G - F) (6.115): M and h = V + G + F by one program, then an
    unrolled LDLᵀ solve (no square roots, one division per pivot).

    The pivots are taken from the last joint inward (M = Lᵀ D L in the joint order, Featherstone's
    LTDL): the composite-body recursion and the inward Newton–Euler pass produce the distal
    entries of M and h first, so the divisions of the factorisation overlap with the rest of M
    instead of all waiting for M_11, the last entry computed. Same operations as joint order.

    Also returns ``dynamics_terms``: the same program on its own, M and h together (what a
    model-based controller needs every cycle), sharing the kinematics and temporaries."""
    n = dyn.dof
    if program is None:
        program = _mass_and_h_program(dyn, entries)
    order = list(reversed(range(n)))  # pivot k is joint order[k]: from the tip inward
    related = dyn.related
    # M_ij of joints on different branches is an exact 0; eliminating from the tips inward (the
    # reverse of parents-first order) makes no fill-in, so the factor keeps the tree's sparsity
    # (Featherstone's LTDL): a hand pays a small factorisation per finger, not one dense one
    m = [[_entry("M", min(i, j), max(i, j)) if related(i, j) else sp.S.Zero for j in order] for i in order]
    hs = [_entry("h", i) for i in order]
    tau = [_entry("tau", i) for i in order]
    u = _Unrolled()
    L, D, invD = u.ldlt(m)
    x = u.solve(L, invD, [tau[i] - hs[i] for i in range(n)], "z", "x_", last=False)
    outputs = tuple(x[order.index(j)] for j in range(n))  # back to joint order
    solved: tuple = (("qdd", outputs),)
    if inverse:  # M^-1 = L^-T D^-1 L^-1 in pivot order
        R = u.inverse(L, invD)
        solved += (("Minv", tuple(R[order.index(i)][order.index(j)] for i in range(n) for j in range(n))),)
    solve = Program(assignments=tuple(u.assign), outputs=solved)
    terms = FunctionSpec(
        "dynamics_terms",
        FUNCTIONS["dynamics_terms"].summary,
        FUNCTIONS["dynamics_terms"].equation,
        (q, qd),
        (Array("M", n, n, True), Array("h", n)),
        program,
        symmetric=("M",),
    )
    return FunctionSpec(
        "forward_dynamics",
        FUNCTIONS["forward_dynamics"].summary,
        FUNCTIONS["forward_dynamics"].equation,
        (q, qd, Array("tau", n)),
        (Array("qdd", n),),
        program,
        locals=(Array("M", n, n, True), Array("h", n)),
        symmetric=("M",),
        status=True,
        solve=solve,
        positive=tuple(f"d{j}" for j in range(n)),
        status_doc="when M is not positive definite numerically (a pivot of its LDL^T factorisation <= 0), or 2 when "
        "an input "
        "or the result is not finite (NaN or infinite: a diverged state); the outputs are then NaN",
    ), terms


def _textbook(dyn: Dynamics) -> bool:
    """Small enough for the canonical (collected trigonometric) forms to be worth trying: every
    expanded τ entry within the canonicaliser's bounds (:func:`symdyn.simplify.tidy`)."""
    from ..simplify import TIDY_LIMIT, TIDY_TERMS, size

    for e in sp.Matrix(dyn.working.raw.rigid_tau):
        x = dyn.working.expand(e)
        if size(x) > 2 * TIDY_LIMIT or len(sp.Add.make_args(sp.expand(x))) > TIDY_TERMS:
            return False
    return True


def _inverse_dynamics_derivatives_spec(dyn: Dynamics, q: Array, qd: Array, qdd: Array) -> FunctionSpec:
    """∂τ/∂q and ∂τ/∂qd (n x n each, row-major) by the recursion differentiated in forward mode
    (:mod:`symdyn.dynamics.derivatives`), in one program with the recursion they differentiate.
    Small robots also try the expanded and canonical forms; the cheapest program is kept."""
    n = dyn.dof
    D = dyn.derivatives
    arrays = [Array("dtau_dq", n, n, True), Array("dtau_dqd", n, n, True)]
    forms = [
        lambda: build_program([("dtau_dq", list(D.dtau_dq)), ("dtau_dqd", list(D.dtau_dqd))], dyn.nq, D.temporaries)
    ]
    if n <= 3:
        X = lambda m: [dyn.working.expand(D.pool.full(e)) for e in m]  # noqa: E731
        forms.append(lambda: build_program([("dtau_dq", X(D.dtau_dq)), ("dtau_dqd", X(D.dtau_dqd))], dyn.nq))
        if _textbook(dyn):
            forms.append(
                lambda: build_program([("dtau_dq", list(dyn.dtau_dq)), ("dtau_dqd", list(dyn.dtau_dqd))], dyn.nq)
            )
    program = min((make() for make in forms), key=lambda p: _total(p.ops()))
    f = FUNCTIONS["inverse_dynamics_derivatives"]
    return FunctionSpec(f.name, f.summary, f.equation, (q, qd, qdd), tuple(arrays), program)


def _forward_dynamics_derivatives_spec(
    dyn: Dynamics, entries, q: Array, qd: Array, id_spec: FunctionSpec, program: Program
) -> FunctionSpec:
    """∂qdd/∂q, ∂qdd/∂qd and M⁻¹ = ∂qdd/∂tau at qdd = FD(q, qd, tau): the forward-dynamics program
    (M and h), then one second program: the LDLᵀ factor giving qdd (locals) and M⁻¹, and the program of
    ``inverse_dynamics_derivatives`` at that qdd, merged into what the first program computed
    (:func:`~symdyn.optimize.merge_programs` with ``after``), so the joint sines and the
    recursion's velocities are computed once; then ∂qdd/∂x = −M⁻¹ ∂tau/∂x (the template's loops,
    ``products``)."""
    n = dyn.dof
    fd, _ = _forward_dynamics_spec(dyn, entries, q, qd, inverse=True, program=program)
    solved = dict(fd.solve.outputs)
    named, given = [], {}
    for j, e in enumerate(solved["qdd"]):  # qdd as locals of the solve: the derivatives read them
        if not isinstance(e, sp.Symbol):
            e_sym = S.local(f"qdd_{j}")
            named.append((e_sym, e))
            e = e_sym
        given[S.qdd(j + 1)] = e
    first = Program(assignments=fd.solve.assignments + tuple(named), outputs=(("Minv", solved["Minv"]),))
    derivatives = Program(
        assignments=tuple((s_, e.xreplace(given)) for s_, e in id_spec.program.assignments),
        outputs=tuple((name, tuple(e.xreplace(given) for e in es)) for name, es in id_spec.program.outputs),
    )
    solve = merge_programs([(first, {}), (derivatives, {})], after=program)
    # h is not read when the derivatives do not depend on qdd (a one-link arm): not computed then
    read = [e for _, e in solve.assignments] + [e for _, es in solve.outputs for e in es]
    entries = solve_entries(fd)
    arrays_read = {entries[x][0] for x in set().union(*(e.free_symbols for e in read)) if x in entries}
    kept = [a for a in fd.locals if a.name in arrays_read]
    program = keep_outputs(program, [a.name for a in kept], read)
    f = FUNCTIONS["forward_dynamics_derivatives"]
    return FunctionSpec(
        f.name,
        f.summary,
        f.equation,
        fd.inputs,
        (Array("dqdd_dq", n, n, True), Array("dqdd_dqd", n, n, True), Array("Minv", n, n, True)),
        program,
        locals=(*kept, *id_spec.outputs),
        symmetric=fd.symmetric,
        status=True,
        solve=solve,
        positive=fd.positive,
        products=True,
        extra=OpCount(mul=2 * n**3, add=2 * n**3),
        status_doc=fd.status_doc,
    )


def _cartesian_specs(dyn: Dynamics, spec, entries, q: Array, qd: Array) -> list[tuple[str, Callable[[], FunctionSpec]]]:
    """(name, builder) of the task Jacobian and the five Cartesian functions."""
    J = sp.Matrix(dyn.working.jacobian)
    out = [("jacobian", lambda: _jacobian_spec(dyn, spec, J, q))]
    rows = _cartesian_rows(dyn.dof, q, qd)
    if dyn.cartesian == "closed":
        return out + _closed_cartesian_specs(dyn, spec, J, rows)
    # composed: straight-line J, M, ... into locals, then a second straight-line program (solve)
    return out + [(row[0], lambda row=row: _composed_cartesian_spec(dyn, entries, J, *row)) for row in rows]


def _jacobian_spec(dyn: Dynamics, spec, J: sp.Matrix, q: Array) -> FunctionSpec:
    """The task Jacobian (6.95, 5.66): the task's components in the task's frame."""
    n = dyn.dof
    task = dyn.robot.task
    return spec(
        "jacobian",
        [q],
        [list(J)],
        [Array("J", n, n, True)],
        fields={"components": ", ".join(task.components), "frame": task.frame},
    )


def _cartesian_rows(n: int, q: Array, qd: Array) -> list[tuple[str, list[Array], str, tuple[int, int]]]:
    """(name, inputs, the Dynamics attribute of the closed form, the output's shape) of the five
    Cartesian functions: Mx, Vx and Gx (6.99), Bx and Cx (6.105-6.107)."""
    npairs = n * (n - 1) // 2
    return [
        (
            name,
            [q, qd] if "qd" in FUNCTIONS[name].inputs else [q],
            FUNCTIONS[name].attribute,
            (n, n)
            if name in ("cartesian_mass_matrix", "cartesian_centrifugal_coefficients")
            else (n, npairs)
            if name == "cartesian_coriolis_coefficients"
            else (n, 1),
        )
        for name in CARTESIAN
    ]


def _closed_cartesian_specs(dyn: Dynamics, spec, J: sp.Matrix, rows) -> list[tuple[str, Callable[[], FunctionSpec]]]:
    """(name, builder) of the five closed Cartesian forms (6.99, 6.105), each with det J relative
    to J's size (the singularity test, computed once for the five) as its status check."""
    n = dyn.dof
    det_cache: list[sp.Expr] = []

    def closed(fname, inputs, attr, shape) -> FunctionSpec:
        if not det_cache:  # det J once for the five functions, relative to J's size: det / (|J|_F / sqrt n)^n
            size2 = sum(e**2 for e in sp.Matrix(J)) / n
            det_cache.append(sp.Matrix(J).det() / (size2 ** (n // 2) * (sp.sqrt(size2) if n % 2 else 1)))
        detJ = det_cache[0]
        m = sp.Matrix(getattr(dyn.working.cartesian_terms, attr))
        arrays = [Array(attr, *shape, shape[1] != 1 or attr in ("Mx", "Cx", "Bx")), Array("detJ", 1)]
        combined = [list(m.applyfunc(lambda e: sp.cancel(sp.together(e)))), [detJ]]
        return spec(
            fname,
            inputs,
            [list(m), [detJ]],
            arrays,
            status=True,
            check="detJ",
            local_names=("detJ",),
            alternatives=(combined,),
        )

    return [(row[0], lambda row=row: closed(*row)) for row in rows]


def _composed_needs(dyn: Dynamics, J: sp.Matrix, attr: str) -> list[tuple[str, sp.MatrixBase]]:
    """The matrices the composed form ``attr`` reads (6.99, 6.105): J; M (but for Gx); then V and
    J̇q̇ (Vx), B and H (Bx), C and H (Cx) or G (Gx), where J̇q̇ = H_B [q̇q̇] + H_C [q̇²] from the
    derivatives ∂J/∂q_k."""
    n = dyn.dof
    raw = dyn.working.raw
    need: list[tuple[str, sp.MatrixBase]] = [("J", J)]
    if attr != "Gx":
        need.append(("M", raw.M))
    if attr in ("Vx", "Bx", "Cx"):
        dJ = [J.diff(qk) for qk in dyn.q]
        if attr == "Vx":
            need += [("V", raw.V), ("Jdqd", dyn.working.jdot_qd)]
        elif attr == "Bx":
            HB = sp.zeros(n, n * (n - 1) // 2)
            for c, (i, j) in enumerate(velocity_pairs(n)):
                HB[:, c] = dJ[i][:, j] + dJ[j][:, i]
            need += [("B", raw.B), ("H", HB)]
        else:
            HC = sp.zeros(n, n)
            for j in range(n):
                HC[:, j] = dJ[j][:, j]
            need += [("C", raw.C), ("H", HC)]
    elif attr == "Gx":
        need.append(("G", raw.G))
    return need


def _composed_cartesian_spec(dyn: Dynamics, entries, J: sp.Matrix, fname, inputs, attr, shape) -> FunctionSpec:
    """A composed Cartesian form (6.99, 6.105): a straight-line program of J, M, ... into locals
    (only those the solve reads), then a second straight-line program, the solve by Householder QR
    of J (:func:`_cartesian_solve`)."""
    need = _composed_needs(dyn, J, attr)
    out = Array(attr, *shape, shape[1] != 1 or attr in ("Mx", "Cx", "Bx"))
    solve = _cartesian_solve(dyn, attr, {lname: sp.Matrix(m) for lname, m in need}, out)
    free = solve.free_symbols
    read = {lname for lname, m in need if any(_entry(lname, *ij) in free for ij in _indices(sp.Matrix(m)))}
    need = [(lname, m) for lname, m in need if lname in read]  # an H of exact zeros is never filled
    locs = [Array(lname, *sp.Matrix(m).shape, lname in ("J", "M", "B", "C", "H")) for lname, m in need]
    given = [(lname, _upper(sp.Matrix(m)) if lname == "M" else entries(m)) for lname, m in need]
    program = build_program(given, dyn.nq, dyn.temporaries)
    f = FUNCTIONS[fname]
    return FunctionSpec(
        fname,
        f.summary + " (Householder QR of J)",
        f.equation,
        tuple(inputs),
        (out,),
        program,
        locals=tuple(locs),
        symmetric=("M",) if attr != "Gx" else (),
        status=True,
        solve=solve,
        solve_check="detJ",
    )


class _Householder:
    """J = Q R by Householder reflections, unrolled (``_Unrolled`` temporaries): backward stable
    without pivoting, so a straight-line program solves with J as accurately as a pivoted
    elimination (errors of order cond(J) ε; the normal equations would square cond(J)).

    Reflection k maps column k's entries x = (x_k .. x_n) onto −s‖x‖ e_k with v = x + s‖x‖ e_k,
    s = sign(x_k) (1 at 0: ``sign(sign(x_k) + 1/2)``, no branch), so v_k does not cancel, and
    β = 2 / vᵀv = 1 / (‖x‖ (‖x‖ + |x_k|)). A column already zero below the diagonal needs none."""

    def __init__(self, u: _Unrolled, J: list[list]) -> None:
        n = len(J)
        self.u, self.n = u, n
        A = [row[:] for row in J]
        self.reflections: list[tuple[int, list, sp.Expr]] = []  # (k, v over rows k.., β)
        self.diagonal: list[sp.Expr] = []  # R_kk
        self.magnitude: list[sp.Expr] = []  # |R_kk|
        for k in range(n):
            x = [A[i][k] for i in range(k, n)]
            below = sp.Add(*(e * e for e in x[1:]))
            if below == 0:  # nothing to annihilate (the last column, or a structural zero)
                self.diagonal.append(x[0])
                self.magnitude.append(sp.Abs(x[0]))
                continue
            norm = u.local(f"a{k}", sp.sqrt(u.local(f"a{k}_2", x[0] * x[0] + below)))
            sgn = u.local(f"g{k}", sp.sign(sp.sign(x[0]) + sp.S.Half))
            v = [u.local(f"v{k}", x[0] + sgn * norm), *x[1:]]
            beta = u.local(f"b{k}", 1 / (norm * (norm + sp.Abs(x[0]))))
            self.reflections.append((k, v, beta))
            self.diagonal.append(u.local(f"p{k}", -sgn * norm))
            self.magnitude.append(norm)
            for j in range(k + 1, n):
                col = self._reflect(k, v, beta, [A[i][j] for i in range(k, n)], f"{k}_{j}")
                for i in range(k, n):
                    A[i][j] = col[i - k]
        self.R = [
            [A[i][j] if j > i else (self.diagonal[i] if i == j else sp.S.Zero) for j in range(n)] for i in range(n)
        ]
        self.inverse_diagonal = [u.local(f"o{k}", 1 / self.diagonal[k]) for k in range(n)]

    def _reflect(self, k: int, v: list, beta: sp.Expr, x: list, tag: str) -> list:
        """(I − β v vᵀ) x over rows k.."""
        u = self.u
        w = u.local(f"c{tag}", beta * sp.Add(*(vi * xi for vi, xi in zip(v, x))))
        return [u.local(f"f{tag}_{i + k}", xi - w * vi) for i, (vi, xi) in enumerate(zip(v, x))]

    def qt(self, b: list, tag: str) -> list:
        """Qᵀ b (the reflections in order)."""
        b = list(b)
        for k, v, beta in self.reflections:
            b[k:] = self._reflect(k, v, beta, b[k:], f"{tag}q{k}")
        return b

    def q(self, b: list, tag: str) -> list:
        """Q b (the reflections in reverse order)."""
        b = list(b)
        for k, v, beta in reversed(self.reflections):
            b[k:] = self._reflect(k, v, beta, b[k:], f"{tag}Q{k}")
        return b

    def inverse(self, b: list, tag: str) -> list:
        """J⁻¹ b = R⁻¹ Qᵀ b."""
        c = self.qt(b, tag)
        n, R, o = self.n, self.R, self.inverse_diagonal
        x = [None] * n
        for i in reversed(range(n)):
            x[i] = self.u.local(f"{tag}x{i}", (c[i] - sp.Add(*(R[i][j] * x[j] for j in range(i + 1, n)))) * o[i])
        return x

    def inverse_transpose(self, b: list, tag: str) -> list:
        """J⁻ᵀ b = Q R⁻ᵀ b."""
        n, R, o = self.n, self.R, self.inverse_diagonal
        y = [None] * n
        for i in range(n):
            y[i] = self.u.local(f"{tag}y{i}", (b[i] - sp.Add(*(R[j][i] * y[j] for j in range(i)))) * o[i])
        return self.q(y, tag)


def _cartesian_solve(dyn: Dynamics, attr: str, given: dict[str, sp.MatrixBase], out: Array) -> Program:
    """The composed Cartesian forms (6.99, 6.105) from J, M, ... in local arrays, by Householder
    reflections of J (:class:`_Householder`, J = Q R; no pivoting, no explicit inverse):

        Gx = J⁻ᵀ G                 Vx = J⁻ᵀ (V − M J⁻¹ J̇q̇)
        Mx = Kᵀ M K, K = J⁻¹       Bx, Cx = B, C − M (J⁻¹ H)

    The singularity test is the closed forms' one, |det J| / (|J|_F / √n)^n, with
    |det J| = Π |R_kk|: ``detJ`` = Π (|R_kk| / rms J), a product of numbers near 1 that cannot
    overflow. Entries that are exact zeros in the first program (a zero of J, M across a tree's
    branches) cost nothing."""
    n = dyn.dof
    u = _Unrolled("k", alias=True)

    def matrix(name: str) -> list[list]:
        m = given[name]
        if name == "M":
            return [
                [_entry("M", min(i, j), max(i, j)) if m[i, j] != 0 else sp.S.Zero for j in range(n)] for i in range(n)
            ]
        return [
            [_entry(name, i, j) if m[i, j] != 0 else sp.S.Zero for j in range(m.shape[1])] for i in range(m.shape[0])
        ]

    def vector(name: str) -> list:
        return [_entry(name, i) if given[name][i] != 0 else sp.S.Zero for i in range(n)]

    Jm = matrix("J")
    qr = _Householder(u, Jm)
    scale = u.local("s", 1 / sp.sqrt(u.local("s2", sp.Add(*(e * e for row in Jm for e in row)) / n)))  # 1 / rms J
    detJ = sp.Mul(*(u.local(f"t{k}", mag * scale) for k, mag in enumerate(qr.magnitude)))

    def times(A: list[list], x: list, tag: str) -> list:
        return [u.local(f"{tag}{i}", sp.Add(*(A[i][k] * x[k] for k in range(len(x))))) for i in range(len(A))]

    if attr == "Gx":
        result = qr.inverse_transpose(vector("G"), "g")
    elif attr == "Vx":
        a = qr.inverse(vector("Jdqd"), "a")  # J⁻¹ J̇q̇
        Mm = matrix("M")
        w = [u.local(f"w{i}", _entry("V", i) - sp.Add(*(Mm[i][k] * a[k] for k in range(n)))) for i in range(n)]
        result = qr.inverse_transpose(w, "b")
    elif attr == "Mx":
        K = [
            qr.inverse([sp.S.One if i == j else sp.S.Zero for i in range(n)], f"e{j}_") for j in range(n)
        ]  # K[j]: column j of J⁻¹
        Mm = matrix("M")
        MK = [
            [u.local(f"m{i}_{j}", sp.Add(*(Mm[i][k] * K[j][k] for k in range(n)))) for j in range(n)] for i in range(n)
        ]
        Mx = [[None] * n for _ in range(n)]
        for i in range(n):  # symmetric: the lower entries store the upper ones' temporaries
            for j in range(i, n):
                Mx[i][j] = Mx[j][i] = u.local(f"x{i}_{j}", sp.Add(*(K[i][k] * MK[k][j] for k in range(n))))
        result = [Mx[i][j] for i in range(n) for j in range(n)]
    else:  # Bx, Cx (6.105): B − M J⁻¹ H
        H = matrix("H")
        base = matrix("B" if attr == "Bx" else "C")
        cols = out.cols
        Z = [qr.inverse([H[i][c] for i in range(n)], f"h{c}_") for c in range(cols)]
        Mm = matrix("M")
        result = [base[i][c] - sp.Add(*(Mm[i][k] * Z[c][k] for k in range(n))) for i in range(n) for c in range(cols)]
    return u.program(((out.name, tuple(result)), ("detJ", (detJ,))))


def wrench_names() -> dict[sp.Symbol, tuple[str, int]]:
    """Tip-wrench placeholder symbols → (array, index)."""
    return {s: ("f_tip", k) for k, s in enumerate(TIP_FORCE + TIP_MOMENT)}
