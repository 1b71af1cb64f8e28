"""The result of a derivation: :class:`Dynamics`, separate from the robot model."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Callable, Literal, Mapping, Sequence

import sympy as sp

from .decompose.cartesian import CartesianTerms
from .kinematics.frames import Chain
from .model import Robot
from .symbols import DT, TIP_FORCE, TIP_MOMENT

__all__ = ["Dynamics", "Method", "CartesianForm", "WorkingTerms", "RawTerms"]

#: the derivation methods of :func:`symdyn.derive`
#: the formulations of :func:`symdyn.derive` (iterative Newton–Euler 6.45–6.53, Lagrange 6.69–6.77)
METHODS = ("newton_euler", "lagrange")
Method = Literal[METHODS]
#: how the Cartesian terms are given: closed forms, or left to a numeric solve in the generated code
CartesianForm = Literal["closed", "composed"]


def _matrix(m) -> sp.ImmutableMatrix:
    return sp.ImmutableMatrix(m)


@dataclass(frozen=True)
class RawTerms:
    """The joint-space terms over the derivation's temporaries, not expanded (what the code
    generators print): τ without friction (rigid_tau), vg = V + G (one recursion with rates and
    gravity; h = V + G + F is the name of the emitted functions' sum), M, V, G, F, B, C, the tip
    wrench's τ (wrench, over the TIP_FORCE/TIP_MOMENT placeholders) and the Christoffel Cm."""

    rigid_tau: sp.ImmutableMatrix
    vg: sp.ImmutableMatrix
    M: sp.ImmutableMatrix
    V: sp.ImmutableMatrix
    G: sp.ImmutableMatrix
    F: sp.ImmutableMatrix
    B: sp.ImmutableMatrix
    C: sp.ImmutableMatrix
    wrench: sp.ImmutableMatrix
    Cm: sp.ImmutableMatrix

    @classmethod
    def of(cls, **terms) -> "RawTerms":
        return cls(**{k: sp.ImmutableMatrix(v) for k, v in terms.items()})


@dataclass(frozen=True, eq=False)
class WorkingTerms:
    """The derivation's working form, :attr:`Dynamics.working`: what the code generators, the
    identification and the LaTeX writer read beyond the expanded terms. The terms stay over the
    named temporaries (:attr:`Dynamics.temporaries`) instead of being expanded, which is what
    keeps the generated programs small.

    raw: the terms over the temporaries; energies: (k, u) over them; jacobian, jdot_qd: the task
    Jacobian and J̇q̇ (None without a task); transforms: ^0T of the link frames and the tool;
    cartesian_terms: the closed Cartesian forms (None when composed); folded: constant parameters
    substituted; expand: temporaries → expressions; tidy: the canonicaliser of small robots;
    variants: the same terms by other recursions (the code generators keep, per function, the
    cheapest program).
    """

    raw: RawTerms
    energies: tuple[sp.Expr, sp.Expr]
    jacobian: sp.ImmutableMatrix | None
    jdot_qd: sp.ImmutableMatrix | None
    transforms: tuple[sp.ImmutableMatrix, ...]
    cartesian_terms: CartesianTerms | None
    folded: bool = True
    expand: Callable[[sp.Expr], sp.Expr] = field(default=lambda e: e, repr=False)
    tidy: Callable[[sp.Expr], sp.Expr] = field(default=lambda e: e, repr=False)
    variants: tuple["Dynamics", ...] = field(default=(), repr=False)
    #: mimic joints: the links' joint values in the coordinates (:class:`symdyn.coupling.Coupling`), or None
    coupling: object = None
    #: mimic joints: the dynamics of the links (every joint a coordinate) the coupling was applied to
    links: "Dynamics | None" = field(default=None, repr=False)
    #: a floating base: the whole robot's mass and first moment about the base origin
    #: (:class:`symdyn.dynamics.floating.FloatingTerms`), or None
    floating: object = None


@dataclass(frozen=True, eq=False)
class Dynamics:
    """Closed-form dynamics of a robot (sympy, over q, qd, qdd and the non-constant parameters).

    Joint space (6.59, 6.63, 6.114), n joints:
        tau (n×1) = M qdd + V + G + F;  M (n×n);  V, G, F (n×1);
        B (n × n(n−1)/2, columns (1,2), (1,3), …, (1,n), (2,3), …) and C (n×n) with V = B[qd qd] + C[qd²];
        coriolis_matrix (n×n, Christoffel form) with V = Cm qd and Ṁ − 2 Cm skew;
        dtau_dq, dtau_dqd (n×n each, row k = τ_k, column j = q_j or qd_j): ∂τ/∂q and ∂τ/∂qd,
        friction included (∂τ/∂qdd = M);
        tau_wrench(f, n): tau with a tip force f and moment n (tool frame) applied by the end-effector.
    Energy (6.69–6.74): kinetic_energy, potential_energy; transforms: ^0T of each link frame and the tool.
    Cartesian (6.94–6.107), with a task: J (rows = task components, task frame), Jdot_qd,
        Mx, Vx, Gx, Bx, Cx. ``cartesian`` says how: "closed" (closed forms, dof ≤ 3 and small),
        "composed" (kept as J, M, V, G; the closed-form attributes are None) or None (no task).

    Expressions of robots up to 3 dof are in canonical collected form (s12, c12, …); larger ones
    are nested expressions over the Newton–Euler intermediates, whose straight-line program is
    ``temporaries`` (the code generators use it directly). ``working`` (:class:`WorkingTerms`) holds
    the terms over those temporaries, unexpanded, and what the code generators need besides.
    """

    robot: Robot
    method: Method
    chain: Chain
    q: tuple[sp.Symbol, ...]
    qd: tuple[sp.Symbol, ...]
    qdd: tuple[sp.Symbol, ...]
    temporaries: tuple[tuple[sp.Symbol, sp.Expr], ...]
    cartesian: CartesianForm | None
    working: WorkingTerms = field(repr=False)
    stage_seconds: Mapping[str, float] = field(default_factory=dict)

    @property
    def dof(self) -> int:
        """The velocity entries NV (the joints on a fixed base; 6 + joints on a floating base):
        the size of τ, M, h and every joint-space output."""
        return len(self.qd)

    @property
    def nq(self) -> int:
        """The configuration entries NQ (7 + joints on a floating base: position and quaternion first)."""
        return len(self.q)

    @property
    def nv(self) -> int:
        """The velocity entries NV (= :attr:`dof`)."""
        return len(self.qd)

    @property
    def floating(self) -> bool:
        """The robot has a floating base (:class:`symdyn.model.FloatingBase`)."""
        return self.chain.floating is not None

    @property
    def structure(self):
        """The numbers taken as exact right angles, unit axes and axis-aligned rotations
        (:class:`symdyn.kinematics.structure.Structure`: tolerance, each change, the largest)."""
        return self.chain.structure

    @property
    def joint_frames(self) -> str:
        """Where the recursion's joint frames sit: "description" or "modified_dh"
        (:func:`symdyn.derive`'s ``frames``)."""
        return self.chain.placement

    # -- operational frames (placements, Jacobians, drifts; LOCAL_WORLD_ALIGNED) ----------------
    @cached_property
    def operational(self):
        """(frame terms, temporaries) of the operational frames (:mod:`symdyn.kinematics.operational`),
        computed on first access: each frame's placement, Jacobian and drift over the temporaries."""
        from .dynamics.temporaries import Temporaries
        from .kinematics.operational import frame_terms

        pool = Temporaries(prefix="_o")  # not _f, _n: the tip wrench placeholders
        terms = frame_terms(self.chain, pool)
        if self.working.coupling is not None:  # the links' frames, in the coordinates
            return self.working.coupling.frames(terms, pool)
        return terms, tuple(pool.definitions), pool

    def related(self, i: int, j: int) -> bool:
        """Coordinates i and j can couple in M (M_ij may differ from 0): a joint of one supports a
        joint of the other (their links, with mimic joints)."""
        topology = self.chain.topology
        c = self.working.coupling
        if self.floating:  # the base's six velocities move every link
            return i < 6 or j < 6 or topology.related(i - 6, j - 6)
        if c is None:
            return topology.related(i, j)
        return any(topology.related(a, b) for a in c.links_of(i) for b in c.links_of(j))

    @property
    def frames(self) -> tuple[str, ...]:
        """The operational frames' names (``FRAMES`` of generated code): the description's
        ``frames``, else the tool of a chain."""
        return tuple(o.name for o in self.chain.operational)

    def _frame(self, name: str):
        for t in self.operational[0]:
            if t.name == name:
                return t
        raise KeyError(f"no frame {name!r} (frames: {', '.join(self.frames) or 'none'})")

    def frame_placement(self, name: str) -> sp.ImmutableMatrix:
        """^0T_f (4×4) of frame ``name`` in the base frame."""
        return _matrix(sp.Matrix(self._frame(name).placement).applyfunc(self.operational[2].full))

    def frame_jacobian(self, name: str) -> sp.ImmutableMatrix:
        """J_f (6×n), rows [v; ω] of frame ``name``'s origin in the base's axes (LOCAL_WORLD_ALIGNED)."""
        return _matrix(sp.Matrix(self._frame(name).jacobian).applyfunc(self.operational[2].full))

    def frame_drift(self, name: str) -> sp.ImmutableMatrix:
        """J̇_f q̇ (6×1): frame ``name``'s classical acceleration and angular acceleration at q̈ = 0, base axes."""
        return _matrix(sp.Matrix(self._frame(name).drift).applyfunc(self.operational[2].full))

    @cached_property
    def identification(self):
        """τ = Y π = Y_b π_b (:class:`symdyn.identification.Regressor`), computed on first access:
        π symbols (``parameters``), base columns, β, the description's values, raw forms. With
        mimic joints, π is every link's (12 per link) and Y = Gᵀ Y_links(G q + o, G q̇, G q̈)."""
        from .identification import regressor

        return regressor(self)

    @property
    def regressor(self) -> sp.ImmutableMatrix:
        """Y (n × 12n) with τ = Y π; π = (m, mx, my, mz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz) per link
        (first moments and inertia about the link-frame origin, in {i}), then fv_i, fc_i; robots
        with drive-train terms have one more column per armature (Ia_i) and per negative Coulomb
        level (fcn_i), after those."""
        return self.identification.Y

    @property
    def base_regressor(self) -> sp.ImmutableMatrix:
        """Y_b (n × p), the independent columns of Y: τ = Y_b π_b."""
        return self.identification.Yb

    @property
    def base_parameters(self) -> sp.ImmutableMatrix:
        """π_b (p × 1): linear combinations of the π symbols (e.g. Izz1 + l1**2*m2)."""
        return sp.ImmutableMatrix(self.identification.base_parameters)

    def full(self, m) -> sp.ImmutableMatrix:
        """A raw matrix with the temporaries substituted and tidied."""
        return _matrix(sp.Matrix(m).applyfunc(lambda e: self.working.tidy(self.working.expand(e))))

    # -- joint space ----------------------------------------------------------------
    @cached_property
    def M(self) -> sp.ImmutableMatrix:
        """Mass matrix M(Θ), n×n, symmetric positive definite (6.59–6.60)."""
        return self.full(self.working.raw.M)

    @cached_property
    def V(self) -> sp.ImmutableMatrix:
        """Centrifugal and Coriolis terms V(Θ,Θ̇), n×1 (6.61)."""
        return self.full(self.working.raw.V)

    @cached_property
    def G(self) -> sp.ImmutableMatrix:
        """Gravity terms G(Θ), n×1 (6.62)."""
        return self.full(self.working.raw.G)

    @cached_property
    def F(self) -> sp.ImmutableMatrix:
        """Friction F(Θ̇) = v Θ̇ + c sgn(Θ̇), n×1 (6.110–6.114)."""
        return _matrix(self.working.raw.F)

    @cached_property
    def B(self) -> sp.ImmutableMatrix:
        """Coriolis coefficients B(Θ), n × n(n−1)/2 (6.63–6.64)."""
        return self.full(self.working.raw.B)

    @cached_property
    def C(self) -> sp.ImmutableMatrix:
        """Centrifugal coefficients C(Θ), n×n (6.63, 6.65)."""
        return self.full(self.working.raw.C)

    @cached_property
    def tau(self) -> sp.ImmutableMatrix:
        """Joint torques (forces for prismatic joints) τ = M Θ̈ + V + G + F, n×1 (6.58, 6.114)."""
        return self.full(sp.Matrix(self.working.raw.rigid_tau) + sp.Matrix(self.working.raw.F))

    @cached_property
    def coriolis_matrix(self) -> sp.ImmutableMatrix:
        """Christoffel-form Coriolis matrix C_m(Θ,Θ̇), n×n: V = C_m Θ̇, Ṁ − 2 C_m skew (Exercise 6.17)."""
        return self.full(
            self.working.raw.Cm
        )  # Newton-Euler: ½ ∂V/∂Θ̇ (symdyn.dynamics.coriolis); Lagrange: from B and C

    def tau_wrench(self, f: Sequence[sp.Expr], n: Sequence[sp.Expr]) -> sp.ImmutableMatrix:
        """τ with the end-effector applying force f and moment n (3 each, tool frame) on the environment."""
        if len(f) != 3 or len(n) != 3:
            raise ValueError("tau_wrench needs a 3-vector force and a 3-vector moment")
        subs = dict(zip(TIP_FORCE + TIP_MOMENT, [sp.sympify(x) for x in (*f, *n)]))
        extra = self.full(self.working.raw.wrench).xreplace(subs)
        return _matrix((sp.Matrix(self.tau) + sp.Matrix(extra)).applyfunc(self.working.tidy))

    # -- derivatives --------------------------------------------------------------------------
    @cached_property
    def derivatives(self):
        """∂τ/∂Θ and ∂τ/∂Θ̇ over the temporaries (:class:`symdyn.dynamics.derivatives.TorqueDerivatives`):
        the recursion differentiated in forward mode, one tangent pass per joint variable and rate,
        computed on first access; its ``temporaries`` extend :attr:`temporaries` with the tangents."""
        from .dynamics.derivatives import torque_derivatives
        from .dynamics.temporaries import Temporaries

        pool = Temporaries.restored(self.temporaries, prefix="_d")
        return torque_derivatives(self.working.raw.rigid_tau, self.working.raw.F, self.q, self.qd, pool)

    def _full_derivative(self, m) -> sp.ImmutableMatrix:
        pool = self.derivatives.pool
        # the tangents over the recursion's temporaries, then those through expand (identity or the pool's own)
        return _matrix(sp.Matrix(m).applyfunc(lambda e: self.working.tidy(self.working.expand(pool.full(e)))))

    @cached_property
    def dtau_dq(self) -> sp.ImmutableMatrix:
        """∂τ/∂Θ, n×n: (∂τ/∂Θ)_kj = ∂τ_k/∂Θ_j at (Θ, Θ̇, Θ̈) (a function of all three, 6.59)."""
        return self._full_derivative(self.derivatives.dtau_dq)

    @cached_property
    def dtau_dqd(self) -> sp.ImmutableMatrix:
        """∂τ/∂Θ̇, n×n: (∂τ/∂Θ̇)_kj = ∂τ_k/∂Θ̇_j = 2 (C_m)_kj + v_k δ_kj (viscous friction; the
        Coulomb term's derivative is 0 away from Θ̇ = 0)."""
        return self._full_derivative(self.derivatives.dtau_dqd)

    # -- floating base: centroidal quantities (symdyn.dynamics.floating) --------------------------
    @cached_property
    def centroidal_raw(self) -> dict[str, sp.ImmutableMatrix]:
        """A floating base's centre of mass (3), A_g (6 × NV) and Ȧ_g v (6) over the temporaries:
        c = p + R ms/μ, A_g = X M[0:6, :], Ȧ_g v = X V[0:6], X = [[R, 0], [−R [ms/μ]×, R]]
        (:mod:`symdyn.dynamics.floating`)."""
        from .dynamics.floating import quaternion_rotation

        ft = self.working.floating
        if ft is None:
            raise AttributeError("centroidal quantities need a floating base")
        R = quaternion_rotation(*self.q[3:7])
        cb = sp.Matrix(ft.first_moment) / ft.mass

        def X(m: sp.Matrix) -> sp.Matrix:  # a wrench (force, moment about the base origin, {0}) about c in world axes
            f, n = m[0:3, :], m[3:6, :]
            shifted = sp.Matrix(
                3,
                m.cols,
                lambda r, k: n[r, k] - (cb[(r + 1) % 3] * f[(r + 2) % 3, k] - cb[(r + 2) % 3] * f[(r + 1) % 3, k]),
            )
            return (R * f).col_join(R * shifted)

        raw = self.working.raw
        return {
            "center_of_mass": sp.ImmutableMatrix(sp.Matrix(self.q[0:3]) + R * cb),
            "centroidal_momentum_matrix": sp.ImmutableMatrix(X(sp.Matrix(raw.M)[0:6, :])),
            "centroidal_drift": sp.ImmutableMatrix(X(sp.Matrix(raw.V)[0:6, :])),
        }

    @cached_property
    def integrate(self) -> sp.ImmutableMatrix:
        """q ⊕ v dt (NQ×1) of a floating base over q, qd and the symbol ``dt``
        (:func:`symdyn.dynamics.floating.integrate`)."""
        return sp.ImmutableMatrix(self.integrate_program[0]).applyfunc(self.integrate_program[1].full)

    @cached_property
    def integrate_program(self):
        """(outputs over the temporaries, the Temporaries pool) of :attr:`integrate`."""
        from .dynamics.floating import integrate
        from .dynamics.temporaries import Temporaries

        pool = Temporaries(prefix="_i")
        return integrate(self.q, self.qd, DT, pool), pool

    @cached_property
    def center_of_mass(self) -> sp.ImmutableMatrix:
        """c(q) (3×1): the whole robot's centre of mass in the world frame (floating base)."""
        return self.full(self.centroidal_raw["center_of_mass"])

    @cached_property
    def centroidal_momentum_matrix(self) -> sp.ImmutableMatrix:
        """A_g(q) (6 × NV): h_g = A_g v, the linear momentum and the angular momentum about the
        centre of mass, world axes (Pinocchio's ccrba; floating base)."""
        return self.full(self.centroidal_raw["centroidal_momentum_matrix"])

    @cached_property
    def centroidal_drift(self) -> sp.ImmutableMatrix:
        """Ȧ_g v (6×1): ḣ_g at v̇ = 0 without gravity (floating base)."""
        return self.full(self.centroidal_raw["centroidal_drift"])

    # -- energy and kinematics ------------------------------------------------------------
    @cached_property
    def kinetic_energy(self) -> sp.Expr:
        """k(Θ,Θ̇) = ½ Θ̇ᵀ M Θ̇ (6.69–6.71)."""
        return self.working.tidy(self.working.expand(self.working.energies[0]))

    @cached_property
    def potential_energy(self) -> sp.Expr:
        """u(Θ) = −Σ m_i ⁰gᵀ ⁰P_Ci (6.73–6.74, reference 0)."""
        return self.working.tidy(self.working.expand(self.working.energies[1]))

    @cached_property
    def transforms(self) -> tuple[sp.ImmutableMatrix, ...]:
        """^0T_i of each link frame {1}..{n}, then the tool frame (4×4 each)."""
        return tuple(self.full(T) for T in self.working.transforms)

    # -- Cartesian ---------------------------------------------------------------------------
    @cached_property
    def J(self) -> sp.ImmutableMatrix | None:
        """Task Jacobian in the task frame, rows in the order of task.components (6.95)."""
        return None if self.working.jacobian is None else self.full(self.working.jacobian)

    @cached_property
    def Jdot_qd(self) -> sp.ImmutableMatrix | None:
        """J̇ Θ̇ (6.96), n×1."""
        return None if self.working.jdot_qd is None else self.full(self.working.jdot_qd)

    def _cart(self, name: str) -> sp.ImmutableMatrix | None:
        if self.working.cartesian_terms is None:
            return None
        return _matrix(getattr(self.working.cartesian_terms, name))

    @property
    def Mx(self) -> sp.ImmutableMatrix | None:
        """Cartesian mass matrix J⁻ᵀ M J⁻¹ (6.99)."""
        return self._cart("Mx")

    @property
    def Vx(self) -> sp.ImmutableMatrix | None:
        """Cartesian velocity terms J⁻ᵀ (V − M J⁻¹ J̇ Θ̇) (6.99)."""
        return self._cart("Vx")

    @property
    def Gx(self) -> sp.ImmutableMatrix | None:
        """Cartesian gravity terms J⁻ᵀ G (6.99)."""
        return self._cart("Gx")

    @property
    def Bx(self) -> sp.ImmutableMatrix | None:
        """Cartesian Coriolis coefficients, n × n(n−1)/2 (6.105)."""
        return self._cart("Bx")

    @property
    def Cx(self) -> sp.ImmutableMatrix | None:
        """Cartesian centrifugal coefficients, n×n (6.105)."""
        return self._cart("Cx")
