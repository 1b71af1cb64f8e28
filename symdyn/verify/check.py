"""Compile and run emitted code against the independent numeric Newton–Euler.

Used by ``symdyn check`` and by the tests: the C header is compiled into a
shared library through a small driver (``templates/c/driver.c.j2``) and
called with ctypes; the numpy module is imported from its file. References
come from :mod:`symdyn.verify.numeric_ne` (M, G, V, F, B, C by numeric
probing, J̇q̇ exactly by the complex step on the geometric Jacobian).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
import sympy as sp

from .. import progress
from ..codegen.files import write_texts
from ..dynamics.regressor import drive_columns
from ..kinematics.jacobian import COMPONENT_ROWS
from ..model import Robot
from ..symbols import velocity_pairs
from . import numeric_ne as NE
from .model import numeric_chain
from .numeric_ne import frame_placements
from .numerics import MethodsDiffer, central_jacobian, relative_error, singular_jacobian, singular_matrix
from .runners import EXTRA_TARGETS, RUNNERS, Setup
from .toolchain import C_FLAGS, CXX_FLAGS, FLOAT_FLAGS, CLibrary, compile_library, find_compiler, find_eigen

#: the toolchain (:mod:`.toolchain`) and the numeric helpers (:mod:`.numerics`) are re-exported:
#: the tests and benchmarks reach them here
__all__ = [
    "find_compiler",
    "compile_library",
    "CLibrary",
    "reference",
    "check_values",
    "C_FLAGS",
    "CXX_FLAGS",
    "FLOAT_FLAGS",
    "find_eigen",
    "relative_error",
    "random_inputs",
    "central_jacobian",
    "singular_jacobian",
    "singular_matrix",
    "MethodsDiffer",
    "frame_placements",
]


def check_values(robot: Robot, seed: int = 0) -> dict[sp.Symbol, float]:
    """Every parameter's value for a check: defaults, seeded values in [0.5, 2] for symbolic ones."""
    rng = np.random.default_rng(seed)
    return {
        p.symbol: (float(p.value) if p.value is not None else float(rng.uniform(0.5, 2.0))) for p in robot.parameters
    }


def random_inputs(n: int, count: int, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {
        "q": rng.uniform(-np.pi, np.pi, (count, n)),
        "qd": rng.uniform(-2.0, 2.0, (count, n)),
        "qdd": rng.uniform(-3.0, 3.0, (count, n)),
        "f_tip": rng.normal(size=(count, 6)),
        "tau": rng.uniform(-5.0, 5.0, (count, n)),
    }


def base_values(robot: Robot, values: Mapping[sp.Symbol, float]) -> np.ndarray:
    """π_b = β π of the description, numerically: β from symdyn's base-parameter analysis,
    π from the numeric chain (:func:`chain_parameters`)."""
    R = _identification(robot)
    beta = np.array(sp.Matrix(R.beta).xreplace(dict(values)).evalf(), dtype=float)
    return beta @ chain_parameters(numeric_chain(robot, values), drive_columns(robot))


def joined(parts, batch: bool = True) -> np.ndarray:
    """The outputs of a function with several (``dynamics_terms``: M, h) as one array, each
    flattened per state and concatenated in order: shape (N, total), or (total,) for one
    state (``batch=False``); a single output array is returned as it is."""
    if not isinstance(parts, (tuple, list)):
        return np.asarray(parts)
    if len(parts) == 1:
        return np.asarray(parts[0])
    if batch:
        return np.concatenate([np.asarray(p).reshape(len(p), -1) for p in parts], axis=1)
    return np.concatenate([np.ravel(p) for p in parts])


# -- C ---------------------------------------------------------------------------------------------


# -- references ------------------------------------------------------------------------------------


def chain_parameters(chain, drives=()) -> np.ndarray:
    """π (12n, then the drive-train ones) of a numeric chain: per link m, m·P_C, the tensor
    about the link-frame origin (Ixx, Ixy, Ixz, Iyy, Iyz, Izz, tensor elements, 6.25); then
    fv, fc per joint; then armature (``("Ia", i)``) and negative Coulomb level (``("fcn", i)``)
    for each entry of ``drives`` (:func:`symdyn.dynamics.regressor.drive_columns`)."""
    out = []
    for lk in chain.links:
        c = np.asarray(lk.com, float)
        J = np.asarray(lk.inertia, float) + lk.mass * (c @ c * np.eye(3) - np.outer(c, c))
        out += [lk.mass, *(lk.mass * c), J[0, 0], J[0, 1], J[0, 2], J[1, 1], J[1, 2], J[2, 2]]
    for lk in chain.links:
        out += [lk.viscous, lk.coulomb]
    for kind, i in drives:
        out.append(chain.links[i].armature if kind == "Ia" else chain.links[i].coulomb_negative)
    return np.array(out, float)


def chain_with_parameters(chain, pi: np.ndarray, drives=()):
    """The chain with link parameters π (each mass must be nonzero: com = ms/m); joints without
    an fcn entry in ``drives`` get a symmetric Coulomb friction, without an Ia entry no armature."""
    import dataclasses

    n = len(chain.links)
    extra = {(kind, i): pi[12 * n + k] for k, (kind, i) in enumerate(drives)}
    links = []
    for i, lk in enumerate(chain.links):
        m, ms = pi[10 * i], np.asarray(pi[10 * i + 1 : 10 * i + 4])
        Ixx, Ixy, Ixz, Iyy, Iyz, Izz = pi[10 * i + 4 : 10 * i + 10]
        J = np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])
        c = ms / m
        Ic = J - m * (c @ c * np.eye(3) - np.outer(c, c))
        coulomb = pi[10 * n + 2 * i + 1]
        links.append(
            dataclasses.replace(
                lk,
                mass=m,
                com=c,
                inertia=Ic,
                viscous=pi[10 * n + 2 * i],
                coulomb=coulomb,
                coulomb_negative=extra.get(("fcn", i), coulomb),
                armature=extra.get(("Ia", i), 0.0),
            )
        )
    return dataclasses.replace(chain, links=tuple(links))


def numeric_regressor(chain, q, qd, qdd, drives=()) -> np.ndarray:
    """Y (n × len(π)) from the numeric Newton–Euler alone, exactly: one unit parameter at a time
    with the others zero (:func:`symdyn.verify.numeric_ne.regressor`), so that no difference of
    two torques loses digits, whatever the size of the robot's own parameters."""
    return NE.regressor(chain, q, qd, qdd, drives)


@lru_cache(maxsize=16)
def _identification(robot: Robot):
    """The regressor of ``robot`` (its base columns and β), derived once per robot (Robot is frozen)."""
    from ..derive import derive

    return derive(robot, cartesian="composed").identification


def _frame_reference(robot: Robot, values, name: str, inputs) -> np.ndarray | None:
    """The reference of a frame function (numeric link transforms, the geometric Jacobian built
    from the joint axes in {0}, its complex-step derivative), or None for another function."""
    from ..codegen.functions import family
    from . import numeric_lagrange as NL

    try:
        fam, ident = family(name)
    except KeyError:
        return None
    if ident is None:
        return None
    chain = numeric_chain(robot, values)
    link, T = frame_placements(robot, values)[ident]
    Q, QD = inputs["q"], inputs["qd"]
    if fam == "frame_placement":
        return np.array([NL.frame_placement(chain, q, link, T).real for q in Q])
    if fam == "frame_jacobian":
        return np.array([NL.frame_jacobian(chain, q, link, T).real for q in Q])
    return np.array([NL.frame_drift(chain, q, qd, link, T) for q, qd in zip(Q, QD)])


def reference(
    robot: Robot, values: Mapping[sp.Symbol, float], name: str, inputs: Mapping[str, np.ndarray]
) -> np.ndarray:
    """The numeric-Newton–Euler value of emitted function ``name`` at every state (the default
    bundle ``all_terms``: its members' values, state by state, in its output order)."""
    from ..codegen.bundle import DEFAULT_BUNDLE, default_members

    if name == DEFAULT_BUNDLE:
        parts = [
            np.asarray(reference(robot, values, m, inputs)).reshape(len(inputs["q"]), -1)
            for m in default_members(robot)
        ]
        return np.concatenate(parts, axis=1)
    if robot.is_floating:  # the numeric free-flyer recursion (symdyn.verify.floating)
        from .floating import floating_reference

        return floating_reference(robot, values, name, inputs)
    framed = _frame_reference(robot, values, name, inputs)
    if framed is not None:
        return framed
    ref = _ChainReference(robot, values, inputs, singular=name in SOLVES_WITH_M)
    table = ref.table()
    return np.array([table[name](k) for k in range(len(ref.Q))])


class _ChainReference:
    """The numeric Newton–Euler references of a fixed-base robot at the states ``inputs``: V, C
    and B probed with unit rates and pairs of them (6.63)-(6.65), Cm from them, the task
    Jacobian and J̇q̇ (exact, complex step), the Cartesian terms (6.99), (6.105)-(6.107) from
    those, ∂τ/∂x by central differences; forward dynamics NaN where M is singular (``singular``:
    those states are found, for the functions that solve with M)."""

    def __init__(
        self, robot: Robot, values: Mapping[sp.Symbol, float], inputs: Mapping[str, np.ndarray], singular: bool
    ):
        self.robot, self.values, self.inputs = robot, values, inputs
        self.chain = numeric_chain(robot, values)
        self.drives = drive_columns(robot)
        self.n = n = robot.dof
        self.Q, self.QD, self.QDD, self.W = inputs["q"], inputs["qd"], inputs["qdd"], inputs["f_tip"]
        self.eye = np.eye(n)
        self.task = robot.task
        self.rows = [COMPONENT_ROWS[c] for c in self.task.components] if self.task else []
        self.singular = singular_states(self.chain, self.Q) if singular else None

    def V(self, q, qd):
        """V(q, qd) (6.61): the numeric Newton–Euler at qdd = 0 without gravity and friction."""
        return NE.velocity_terms(self.chain, q, qd)

    def C(self, q):
        """C(q) (6.65): V at each unit rate."""
        n, eye = self.n, self.eye
        return np.column_stack([self.V(q, eye[j]) for j in range(n)]) if n else np.zeros((n, n))

    def B(self, q):
        """B(q) (6.64): V at each pair of unit rates, less V at each of the two."""
        n, eye = self.n, self.eye
        cols = [self.V(q, eye[i] + eye[j]) - self.V(q, eye[i]) - self.V(q, eye[j]) for i, j in velocity_pairs(n)]
        return np.column_stack(cols) if cols else np.zeros((n, 0))

    def Cm(self, q, qd):
        """The Christoffel-form Coriolis matrix from B and C: V = Cm qd."""
        n = self.n
        Bq, Cq = self.B(q), self.C(q)
        pairs = {p: c for c, p in enumerate(velocity_pairs(n))}
        out = np.zeros((n, n))
        for k in range(n):
            for j in range(n):
                out[k, j] = Cq[k, j] * qd[j] + sum(
                    Bq[k, pairs[(min(i, j), max(i, j))]] * qd[i] / 2 for i in range(n) if i != j
                )
        return out

    def J(self, q):
        """The task Jacobian: the task's rows of the geometric Jacobian in the task's frame."""
        return NE.jacobian(self.chain, q, frame=self.task.frame)[self.rows]

    def jdot_qd(self, q, qd):
        """J̇q̇ of the task, exactly: the complex step on the geometric Jacobian."""
        from .numeric_lagrange import jacobian_dot_qd

        return jacobian_dot_qd(self.chain, q, qd, self.task.frame)[self.rows]

    def cartesian(self, q, qd, what):
        """Mx, Vx, Gx, Bx or Cx at one state, from J⁻¹ (NaN at a singular J)."""
        n, eye, V, chain = self.n, self.eye, self.V, self.chain
        Jq = self.J(q)
        if singular_jacobian(Jq):
            size = {"Mx": (n, n), "Vx": (n,), "Gx": (n,), "Bx": (n, len(velocity_pairs(n))), "Cx": (n, n)}[what]
            return np.full(size, np.nan)
        Ji = np.linalg.inv(Jq)
        M = NE.mass_matrix(chain, q)
        if what == "Mx":
            return Ji.T @ M @ Ji
        if what == "Gx":
            return Ji.T @ NE.gravity_terms(chain, q)
        if what == "Vx":
            return Ji.T @ (V(q, qd) - M @ Ji @ self.jdot_qd(q, qd))
        W_ = lambda v: V(q, v) - M @ Ji @ self.jdot_qd(q, v)  # noqa: E731 - Jᵀ Vx, quadratic in qd
        if what == "Cx":
            return np.column_stack([W_(eye[j]) for j in range(n)])
        return np.column_stack([W_(eye[i] + eye[j]) - W_(eye[i]) - W_(eye[j]) for i, j in velocity_pairs(n)])

    def tau_derivatives(self, q, qd, qdd):
        """∂τ/∂q and ∂τ/∂qd by central differences (in qd kept off Coulomb friction's kink at 0)."""
        f = lambda a, b: NE.inverse_dynamics(self.chain, a, b, qdd)  # noqa: E731
        return central_jacobian(lambda x: f(x, qd), q), central_jacobian(lambda x: f(q, x), qd, kinks=qd)

    def id_derivatives(self, k):
        """∂τ/∂q and ∂τ/∂qd at state k, flattened one after the other."""
        return np.concatenate([d.ravel() for d in self.tau_derivatives(self.Q[k], self.QD[k], self.QDD[k])])

    def fd(self, k):
        """qdd at state k; NaN where M is singular (the generated code's status 1): no solve with it."""
        if self.singular[k]:
            return np.full(self.n, np.nan)
        return NE.forward_dynamics(self.chain, self.Q[k], self.QD[k], self.inputs["tau"][k])

    def fd_derivatives(self, k):
        """∂qdd/∂q, ∂qdd/∂qd and M⁻¹ at state k (NaN where M is singular), by implicit
        differentiation of tau(q, qd, FD(q, qd, tau)) = tau: d qdd = -M^-1 d tau."""
        chain, Q, QD = self.chain, self.Q, self.QD
        if self.singular[k]:
            return np.full(3 * self.n * self.n, np.nan)
        qdd = NE.forward_dynamics(chain, Q[k], QD[k], self.inputs["tau"][k])
        Minv = np.linalg.inv(NE.mass_matrix(chain, Q[k]))
        return np.concatenate([(-(Minv @ d)).ravel() for d in self.tau_derivatives(Q[k], QD[k], qdd)] + [Minv.ravel()])

    def base_columns(self) -> list[int]:
        """The columns of Y that make Y_b (symdyn's base-parameter analysis)."""
        return list(_identification(self.robot).base)

    def table(self) -> dict[str, Callable[[int], np.ndarray]]:
        """Emitted function name -> its reference at state k."""
        chain, Q, QD, QDD, W, n = self.chain, self.Q, self.QD, self.QDD, self.W, self.n
        robot, values, drives, cart = self.robot, self.values, self.drives, self.cartesian
        return {
            "inverse_dynamics": lambda k: NE.inverse_dynamics(chain, Q[k], QD[k], QDD[k]),
            "inverse_dynamics_derivatives": self.id_derivatives,
            "forward_dynamics_derivatives": self.fd_derivatives,
            "inverse_dynamics_wrench": lambda k: NE.inverse_dynamics(chain, Q[k], QD[k], QDD[k], f_tip=W[k]),
            "forward_dynamics": self.fd,
            "kinetic_energy": lambda k: NE.kinetic_energy(chain, Q[k], QD[k]),
            "potential_energy": lambda k: NE.potential_energy(chain, Q[k]),
            "regressor": lambda k: numeric_regressor(chain, Q[k], QD[k], QDD[k], drives),
            "base_regressor": lambda k: numeric_regressor(chain, Q[k], QD[k], QDD[k], drives)[:, self.base_columns()],
            "base_parameters": lambda k: base_values(robot, values),
            "mass_matrix": lambda k: NE.mass_matrix(chain, Q[k]),
            "dynamics_terms": lambda k: np.concatenate(
                [NE.mass_matrix(chain, Q[k]).ravel(), NE.inverse_dynamics(chain, Q[k], QD[k], np.zeros(n))]
            ),
            "velocity_terms": lambda k: self.V(Q[k], QD[k]),
            "gravity_terms": lambda k: NE.gravity_terms(chain, Q[k]),
            "friction_terms": lambda k: NE.friction_terms(chain, QD[k]),
            "coriolis_coefficients": lambda k: self.B(Q[k]),
            "centrifugal_coefficients": lambda k: self.C(Q[k]),
            "coriolis_matrix": lambda k: self.Cm(Q[k], QD[k]),
            "forward_kinematics": lambda k: NE.tool_transform(chain, Q[k]),
            "jacobian": lambda k: self.J(Q[k]),
            "cartesian_mass_matrix": lambda k: cart(Q[k], QD[k], "Mx"),
            "cartesian_velocity_terms": lambda k: cart(Q[k], QD[k], "Vx"),
            "cartesian_gravity_terms": lambda k: cart(Q[k], QD[k], "Gx"),
            "cartesian_coriolis_coefficients": lambda k: cart(Q[k], QD[k], "Bx"),
            "cartesian_centrifugal_coefficients": lambda k: cart(Q[k], QD[k], "Cx"),
        }


#: the functions whose reference solves with M (NaN where M is singular: :func:`singular_states`)
SOLVES_WITH_M = ("forward_dynamics", "forward_dynamics_derivatives")


def singular_states(chain, Q: np.ndarray) -> np.ndarray:
    """(N,) bool: M(q) singular at state k (:func:`singular_matrix`)."""
    with np.errstate(all="ignore"):
        return np.array([singular_matrix(NE.mass_matrix(chain, q)) for q in Q], dtype=bool)


class TermScales:
    """The size of the terms that make up each entry of a function's outputs, the largest over
    the check's states (:meth:`of`: an array of one state's output shape, or 0 where it is not
    estimated). An output that cancels to about 0 (G of a vertical joint, cos(pi/2) times 1e9
    kg), or one computed by differences of large torques (the finite-difference derivatives
    of a 1e9 kg link), keeps the rounding of its terms: its agreement is judged against them.

    The terms of τ_i are Σ_l |π_l| times the length of the moment (force) that τ_i projects on
    its axis for a unit π_l (:func:`~symdyn.verify.numeric_ne.regressor` with ``magnitudes``);
    M, V, G, h, B, C, Cm and the energies follow from them; ∂τ/∂x row i has τ_i's; forward
    dynamics |M⁻¹| (|τ| + terms of h + terms of M |q̈|); the Cartesian terms the same products
    with |J⁻¹| (Mx = J⁻ᵀ M J⁻¹ and the rest, 6.99–6.107). Each entry's error is
    |got − ref| / max(1, max |ref|, its terms) (:func:`relative_error`)."""

    def __init__(self, robot: Robot, values: Mapping[sp.Symbol, float], inputs: Mapping[str, np.ndarray]):
        self.robot = robot
        self.chain = numeric_chain(robot, values)
        self.drives = drive_columns(robot)
        self.pi = np.abs(chain_parameters(self.chain, self.drives))
        self.n = robot.dof
        self.inputs = inputs
        self._cache: dict = {}

    # -- per state -------------------------------------------------------------------------------
    def _memo(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    def _terms(self, q, qd, qdd, gravity=True, friction=True) -> np.ndarray:
        """(n,) the terms of τ at one state."""
        return (
            NE.regressor(self.chain, q, qd, qdd, self.drives, gravity=gravity, friction=friction, magnitudes=True)
            @ self.pi
        )

    def _tau(self, k):
        return self._memo(
            ("tau", k), lambda: self._terms(self.inputs["q"][k], self.inputs["qd"][k], self.inputs["qdd"][k])
        )

    def _h(self, k):
        return self._memo(("h", k), lambda: self._terms(self.inputs["q"][k], self.inputs["qd"][k], np.zeros(self.n)))

    def _V(self, k, qd):
        return self._terms(self.inputs["q"][k], qd, np.zeros(self.n), False, False)

    def _G(self, k):
        zero = np.zeros(self.n)
        return self._memo(("G", k), lambda: self._terms(self.inputs["q"][k], zero, zero, True, False))

    def _M(self, k) -> np.ndarray:
        eye, zero, q = np.eye(self.n), np.zeros(self.n), self.inputs["q"][k]
        return self._memo(
            ("M", k), lambda: np.column_stack([self._terms(q, zero, eye[j], False, False) for j in range(self.n)])
        )

    def _rates(self):
        """Unit rates and pairs of them: the probes of B, C and Cm (and Bx, Cx)."""
        eye = np.eye(self.n)
        return [eye[i] + eye[j] if i != j else eye[i] for i in range(self.n) for j in range(i, self.n)]

    def _V_rows(self, k) -> np.ndarray:
        """(n,) the largest terms of V_i at unit rates and pairs of them."""
        return self._memo(("Vrows", k), lambda: np.max([self._V(k, v) for v in self._rates()], axis=0))

    def _Minv(self, k):
        def make():
            M = NE.mass_matrix(self.chain, self.inputs["q"][k])
            return None if singular_matrix(M) else np.abs(np.linalg.inv(M))

        return self._memo(("Minv", k), make)

    def _Jinv(self, k):
        """|J⁻¹| of the task Jacobian at state k (None without a task or at a singular J)."""

        def make():
            task = self.robot.task
            if task is None:
                return None
            rows = [COMPONENT_ROWS[c] for c in task.components]
            J = NE.jacobian(self.chain, self.inputs["q"][k], frame=task.frame)[rows]
            if singular_jacobian(J):
                return None
            return np.abs(np.linalg.inv(J))

        return self._memo(("Jinv", k), make)

    def _jdot(self, k, qd):
        from .numeric_lagrange import jacobian_dot_qd

        rows = [COMPONENT_ROWS[c] for c in self.robot.task.components]
        return np.abs(jacobian_dot_qd(self.chain, self.inputs["q"][k], qd, self.robot.task.frame)[rows])

    # -- per function ----------------------------------------------------------------------------
    def _state(self, name: str, k: int):
        """The term sizes of one state's outputs of ``name`` (flattened as the reference is), or None."""
        n = self.n
        qd = np.abs(self.inputs["qd"][k])
        if name in ("inverse_dynamics", "inverse_dynamics_wrench"):
            return self._tau(k)
        if name == "mass_matrix":
            return self._M(k)
        if name == "dynamics_terms":
            return np.concatenate([self._M(k).ravel(), self._h(k)])
        if name == "velocity_terms":
            return self._V(k, self.inputs["qd"][k])
        if name == "gravity_terms":
            return self._G(k)
        if name in ("coriolis_coefficients", "centrifugal_coefficients", "coriolis_matrix"):
            cols = len(velocity_pairs(n)) if name == "coriolis_coefficients" else n
            factor = max(1.0, float(qd.max(initial=0.0))) if name == "coriolis_matrix" else 1.0
            return np.repeat(self._V_rows(k)[:, None] * factor, cols, axis=1)
        if name == "kinetic_energy":
            return np.array(0.5 * qd @ self._M(k) @ qd)
        if name == "potential_energy":
            g = float(np.linalg.norm(self.chain.gravity))
            frames = zip(
                NE._joint_frames0(self.chain, self.chain.expand(self.inputs["q"][k])), NE._mass_props(self.chain)
            )
            return np.array(
                sum(g * (np.linalg.norm(m * T[:3, 3]) + np.linalg.norm(m * pc)) for T, (m, pc, _) in frames)
            )
        if name == "inverse_dynamics_derivatives":  # row i of d tau / dq and d tau / dqd: the terms of tau_i
            rows = np.repeat(self._tau(k), n)
            return np.concatenate([rows, rows])
        Minv = self._Minv(k)
        if name == "forward_dynamics":
            if Minv is None:
                return None
            tau = np.abs(self.inputs["tau"][k])
            return Minv @ (tau + self._h(k) + self._M(k) @ (Minv @ tau))
        if name == "forward_dynamics_derivatives":  # -M^-1 d tau/dx at qdd = FD: |M^-1| times the terms of tau
            if Minv is None:
                return None
            rows = np.repeat(Minv @ self._tau(k), n)
            return np.concatenate([rows, rows, np.zeros(n * n)])
        Jinv = self._Jinv(k) if name.startswith("cartesian_") else None
        if Jinv is None:
            return None
        M = self._M(k)
        if name == "cartesian_mass_matrix":
            return Jinv.T @ M @ Jinv
        if name == "cartesian_gravity_terms":
            return Jinv.T @ self._G(k)
        if name == "cartesian_velocity_terms":
            return Jinv.T @ (self._V(k, self.inputs["qd"][k]) + M @ Jinv @ self._jdot(k, self.inputs["qd"][k]))
        if name in (
            "cartesian_coriolis_coefficients",
            "cartesian_centrifugal_coefficients",
        ):  # J^T Vx probed with unit rates
            rows = np.max([self._V(k, v) + M @ Jinv @ self._jdot(k, v) for v in self._rates()], axis=0)
            cols = len(velocity_pairs(n)) if name == "cartesian_coriolis_coefficients" else n
            return np.repeat(rows[:, None], cols, axis=1)
        return None

    def of(self, name: str):
        """The largest term sizes of ``name``'s outputs over the states (an array of one state's
        output shape, flattened as the reference), or 0.0 where they are not estimated."""
        best = None
        with np.errstate(all="ignore"):
            for k in range(len(self.inputs["q"])):
                got = self._state(name, k)
                if got is None:
                    continue
                got = np.nan_to_num(np.asarray(got, float), nan=0.0, posinf=0.0)
                best = got if best is None else np.maximum(best, got)
        return 0.0 if best is None else best


# -- the whole check -------------------------------------------------------------------------------


@dataclass
class CheckResult:
    equal_methods: str  # how NE ≡ Lagrange was shown
    errors: dict  # function -> {"c": err or None, "python": err}
    compiler: str | None
    ok: bool
    skipped: dict = field(default_factory=dict)  # function -> why it was not compared ("singular M")


TOLERANCE = 1e-9
#: the symbolic proof of Newton–Euler = Lagrange is tried up to this dof (numeric above)
SYMBOLIC_PROOF_MAX_DOF = 3
#: seconds the symbolic proof may take (the Lagrange derivation and the five comparisons)
#: before check compares the two numerically instead
SYMBOLIC_BUDGET = 30.0
#: a Lagrange output larger than this many operations is not compared symbolically
SYMBOLIC_MAX_OPS = 20000


def _symbolic_proof(robot: Robot, ne, tolerance: float, budget: float | None, echo) -> str | None:
    """NE ≡ Lagrange shown symbolically for τ, M, V, G and F, exactly or at rounding level
    (:func:`symdyn.simplify.equal`): how, or None when it ran past ``budget`` seconds or an
    output is too large to compare (the caller compares numerically instead)."""
    from ..derive import derive
    from ..simplify import equal, size
    from .budget import OverBudget, time_limit

    kinds = {"exact": 0, "rounding": 0}
    worst = 0.0
    try:
        with time_limit(budget):
            with progress.stage("Lagrange"):
                la = derive(robot, method="lagrange", cartesian="composed", tolerance=tolerance)
            large = max((size(e) for attr in ("tau", "M", "V", "G", "F") for e in getattr(la, attr)), default=0)
            if large > SYMBOLIC_MAX_OPS:
                echo(
                    f"{robot.name}: the Lagrange terms have up to {large} operations (more than {SYMBOLIC_MAX_OPS}): "
                    "Newton-Euler = Lagrange is shown numerically instead"
                )
                return None
            with progress.stage("Newton-Euler = Lagrange", total=5):
                for attr in ("tau", "M", "V", "G", "F"):
                    for k, (a, b) in enumerate(zip(getattr(ne, attr), getattr(la, attr))):
                        same = equal(a, b)
                        if not same:
                            raise MethodsDiffer(
                                robot.source,
                                "",
                                f"Newton-Euler and Lagrange differ in {attr}[{k}] "
                                f"(relative {same.residual:.3g}): a defect of symdyn, please report it",
                            )
                        kinds["exact" if same.exact else "rounding"] += 1
                        worst = max(worst, same.residual)
                    progress.step(attr)
    except OverBudget:
        echo(
            f"{robot.name}: the symbolic proof ran past its budget of {budget:g} s (--budget): "
            "Newton-Euler = Lagrange is shown numerically instead"
        )
        return None
    if not kinds["rounding"]:
        return "symbolically (tau, M, V, G, F)"
    return (
        f"symbolically (tau, M, V, G, F; {kinds['rounding']} of {sum(kinds.values())} entries equal to rounding level "
        f"of their numbers, largest relative difference {worst:.2g})"
    )


def _numeric_proof(robot: Robot, ne, values, inputs) -> str:
    """NE ≡ Lagrange at the check's states: the symbolic τ evaluated against the numeric
    Lagrange twin (complex-step derivatives of the energies, :mod:`.numeric_lagrange`)."""
    from ..evaluate import evaluate_matrix
    from . import numeric_lagrange as NL

    bind = dict(values)
    for syms, key in ((ne.q, "q"), (ne.qd, "qd"), (ne.qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = inputs[key][:, i]
    with progress.stage("Newton-Euler = Lagrange (numeric)"):
        tau_ne = evaluate_matrix(ne.tau, bind)[..., 0]
        chain = numeric_chain(robot, values)
        tau_la = np.array(
            [NL.inverse_dynamics(chain, a, b, c) for a, b, c in zip(inputs["q"], inputs["qd"], inputs["qdd"])]
        )
    worst = relative_error(tau_ne, tau_la)
    if worst > 1e-10:
        raise MethodsDiffer(
            robot.source,
            "",
            f"Newton-Euler and Lagrange differ numerically (relative {worst:.3g}): "
            "a defect of symdyn, please report it",
        )
    return (
        f"numerically at {len(inputs['q'])} states (Lagrange twin, complex-step derivatives; largest relative "
        f"difference {worst:.2g})"
    )


def check_robot(
    robot: Robot,
    *,
    states: int = 20,
    seed: int = 0,
    echo=lambda s: None,
    workdir: Path | None = None,
    against: str = "numeric",
    tolerance: float | None = None,
    jobs: int | None = 1,
    targets: Sequence[str] = ("c", "python"),
    budget: float | None = SYMBOLIC_BUDGET,
    bundles: Sequence = (),
) -> CheckResult:
    """Both methods agree; every emitted C and numpy function (and C++, CasADi and MATLAB/Octave
    with "cpp", "casadi", "matlab" in ``targets``) matches the numeric Newton–Euler
    (``against="numeric"``) or Pinocchio where it has the quantity (``against="pinocchio"``).
    Stages and comparisons are reported to the current progress (:mod:`symdyn.progress`);
    ``jobs`` builds the functions in parallel (None: the default of ``symdyn derive``).
    ``budget``: seconds for the symbolic proof of NE ≡ Lagrange (up to 3 dof) before it gives way
    to the numeric one (None: no limit; 0: numeric only). ``bundles`` (:mod:`symdyn.codegen.bundle`)
    are emitted too, each member's outputs compared with the member's reference."""
    import tempfile

    from ..codegen.emit import build
    from ..derive import derive

    values = check_values(robot, seed)
    n = robot.dof
    if robot.is_floating:
        from .floating import floating_inputs

        inputs = floating_inputs(robot, states, seed)
    else:
        inputs = random_inputs(n, states, seed)
    from ..kinematics.structure import resolve_tolerance

    tolerance = resolve_tolerance(tolerance, robot.tolerance)
    with progress.stage("derive"):
        ne = derive(robot, tolerance=tolerance)
    if ne.structure.summary():
        echo(f"{robot.name}: {ne.structure.summary()}")
    how = None
    if robot.is_floating:  # no Lagrange derivation of a free-flyer: M from the links' kinetic energy, tau numerically
        from .floating import floating_proof

        how = floating_proof(robot, ne, values, inputs)
    elif robot.is_coupled:  # sin(q/2 + 1/5) & co. of mimic joints: the numeric comparison (exact for the links' own)
        echo(f"{robot.name}: mimic joints: Newton-Euler = Lagrange is shown numerically")
    elif n <= SYMBOLIC_PROOF_MAX_DOF and budget != 0:
        how = _symbolic_proof(robot, ne, tolerance, budget, echo)
    if how is None:  # above 3 dof, or over its budget: the Lagrange twin, evaluated numerically
        how = _numeric_proof(robot, ne, values, inputs)
    echo(
        f"{robot.name}: " + (f"a floating base, shown {how}" if robot.is_floating else f"Newton-Euler = Lagrange {how}")
    )
    with progress.stage("build"):
        gen = build(
            ne,
            jobs=jobs,
            bundles=bundles,  # the derivation above, not a second one
            targets=("c", "python", *(t for t in EXTRA_TARGETS if t in targets)),
        )
    if workdir is None:  # a folder of our own, removed at the end whatever happens
        import shutil

        tmp = Path(tempfile.mkdtemp(prefix="symdyn-check-"))
        try:
            return _check_outputs(robot, gen, tmp, values, inputs, how, against, echo, targets)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    return _check_outputs(robot, gen, Path(workdir), values, inputs, how, against, echo, targets)


def _check_outputs(
    robot, gen, tmp: Path, values, inputs, how: str, against: str, echo, targets=("c", "python")
) -> CheckResult:
    """Start every chosen target's runner (:data:`~symdyn.verify.runners.RUNNERS`: compile, import
    or run the generated files written in ``tmp``) and compare every function with its reference.
    A target whose tools are missing is reported and left out (its column: None)."""
    setup = Setup(robot, gen.specs, write_texts(tmp, gen.texts), tmp, values, inputs)
    evaluators = _start_runners(robot, setup, targets, echo)
    references = _references(robot, values, inputs, against, echo)
    singular, scales = _singular_and_scales(robot, values, inputs)
    errors = {}
    skipped: dict[str, str] = {}
    with progress.stage("compare", total=len(gen.specs)):
        for spec in gen.specs:
            keep = np.ones(len(inputs["q"]), dtype=bool)
            if spec.name in SOLVES_WITH_M and singular.any():
                keep = ~singular
                if not keep.any():  # no state to compare at: M is singular everywhere
                    skipped[spec.name] = "singular M"
                    errors[spec.name] = {target: None for target in evaluators}
                    progress.step(spec.name)
                    continue
            errors[spec.name] = _compared(spec, evaluators, references, scales, keep)
            progress.step(spec.name)
    ok = all((v is None or v <= TOLERANCE) for row in errors.values() for v in row.values())
    if skipped:
        echo(
            f"{robot.name}: {', '.join(skipped)} skipped: singular M at every state "
            "(massless links at the end of the chain?)"
        )
    elif singular.any():
        echo(
            f"{robot.name}: M is singular at {int(singular.sum())} of {len(singular)} states: "
            "forward dynamics compared at the others"
        )
    return CheckResult(
        equal_methods=how, errors=errors, compiler=find_compiler() if evaluators["c"] else None, ok=ok, skipped=skipped
    )


def _start_runners(robot: Robot, setup: Setup, targets, echo) -> dict[str, object]:
    """Each chosen target's evaluator, started (compiled, imported, run), or None for a target
    whose tools are missing (reported)."""
    evaluators: dict[str, object] = {}
    for target in ("c", "python", *(t for t in EXTRA_TARGETS if t in targets)):
        runner = RUNNERS[target]
        why = runner.missing()
        if why is not None:
            echo(f"{robot.name}: {why}: skipping the {runner.title} functions")
            evaluators[target] = None
            continue
        if runner.stage is None:
            evaluators[target] = runner.start(setup)
        else:
            with progress.stage(runner.stage):
                evaluators[target] = runner.start(setup)
    return evaluators


def _references(robot: Robot, values, inputs, against: str, echo) -> Callable[[str], np.ndarray]:
    """A function's reference at the check's states, by name: Pinocchio's where it has the
    quantity (``against="pinocchio"``), else the numeric Newton-Euler's (:func:`reference`)."""
    pin_twin = pin_names = None
    if against == "pinocchio":
        from . import pinocchio_twin as PT

        pin_twin = PT.twin(robot, values)
        pin_names = set(PT.functions(pin_twin))
        import pinocchio

        echo(
            f"{robot.name}: references from Pinocchio {pinocchio.__version__} where it has the quantity, else the "
            "numeric Newton-Euler"
        )

    def of(name: str) -> np.ndarray:
        if pin_twin is not None and name in pin_names:
            return PT.reference(robot, values, name, inputs, twin_=pin_twin)
        return reference(robot, values, name, inputs)

    return of


def _singular_and_scales(robot: Robot, values, inputs) -> tuple[np.ndarray, TermScales | None]:
    """The states at which M is singular, and the term sizes each entry's error is judged against
    (None on a floating base: each entry judged against max(1, the largest |reference|))."""
    if robot.is_floating:
        from . import floating as FL

        return FL.singular_states(numeric_chain(robot, values), FL.base_body(robot, values), inputs["q"]), None
    return singular_states(numeric_chain(robot, values), inputs["q"]), TermScales(robot, values, inputs)


def _compared(spec, evaluators: dict[str, object], references, scales: TermScales | None, keep: np.ndarray) -> dict:
    """Target -> the largest relative error of its outputs of ``spec`` at the states ``keep`` (None:
    the target is left out); a bundle: each member's outputs against the member's reference."""
    members = spec.bundle or ((spec.name, tuple(a.name for a in spec.outputs)),)
    refs = [references(name) for name, _ in members]
    row = {}
    for target, evaluate in evaluators.items():
        row[target] = None
        if evaluate is None:
            continue
        parts = list(evaluate(spec)[0])
        worst = 0.0
        for (name, outs), ref in zip(members, refs):
            got = joined(parts[: len(outs)])
            del parts[: len(outs)]
            if not spec.inputs and got.size != ref.size:  # base_parameters(params): one value for every state
                got = np.broadcast_to(got, ref.shape)
            got = np.asarray(got).reshape(ref.shape)
            terms = scales.of(name) if scales is not None else 0.0
            worst = max(
                worst,
                relative_error(got[keep], ref[keep], terms)
                if ref.ndim and len(ref) == len(keep)
                else relative_error(got, ref, terms),
            )
        row[target] = worst
    return row
