"""The numeric references of a floating-base robot's emitted functions, for ``symdyn check``.

Every reference comes from the numeric free-flyer recursion of :mod:`.numeric_ne` (one
Newton–Euler pass rooted at the base's motion), the links' velocities and energies, or
differences of those along the manifold (q ⊕ v t, Pinocchio's integrate): none from the
symbolic engine. States: the base anywhere in a 2 m cube with a random unit quaternion, the
joints in [−π, π], rates in [−2, 2], accelerations in [−3, 3].
"""

from __future__ import annotations

from typing import Mapping

import numpy as np
import sympy as sp

from ..model import Robot
from . import numeric_ne as NE
from .model import numeric_chain

__all__ = ["base_body", "floating_inputs", "floating_reference", "floating_proof", "coriolis_matrix", "singular_states"]


def base_body(robot: Robot, values: Mapping[sp.Symbol, float]) -> tuple[float, np.ndarray, np.ndarray]:
    """(mass, com (3,), inertia about the com (3, 3)) of the floating base body, in its frame."""
    b = robot.base

    def f(e) -> float:
        return float(sp.sympify(e).xreplace(dict(values)))

    return (
        f(b.mass),
        np.array([f(c) for c in b.com]),
        np.array([[f(b.inertia[i, j]) for j in range(3)] for i in range(3)]),
    )


def floating_inputs(robot: Robot, count: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Random states: q (NQ: position, unit quaternion (x, y, z, w), joints), qd, qdd, tau (NV), the
    first with the base not turning, and time steps dt (1) of integrate."""
    rng = np.random.default_rng(seed)
    n, nv = robot.dof, robot.nv
    quat = rng.normal(size=(count, 4))
    quat /= np.linalg.norm(quat, axis=1, keepdims=True)
    q = np.concatenate([rng.uniform(-1.0, 1.0, (count, 3)), quat, rng.uniform(-np.pi, np.pi, (count, n))], axis=1)
    qd = rng.uniform(-2.0, 2.0, (count, nv))
    qd[0, 3:6] = 0.0  # one state with the base not turning: integrate's exponential at rest
    return {
        "q": q,
        "qd": qd,
        "qdd": rng.uniform(-3.0, 3.0, (count, nv)),
        "f_tip": rng.normal(size=(count, 6)),
        "tau": rng.uniform(-5.0, 5.0, (count, nv)),
        "dt": np.concatenate([[0.01], rng.uniform(1e-4, 0.5, count - 1)])[:count, None],
    }


def _along(f, q, v, h: float = 1e-3):
    """d/dt f(q ⊕ v t) at t = 0 by fourth-order central differences on the manifold."""
    at = lambda t: f(NE.integrate_floating(q, v, t))  # noqa: E731
    return (at(-2 * h) - 8 * at(-h) + 8 * at(h) - at(2 * h)) / (12 * h)


def singular_states(chain, base, Q) -> np.ndarray:
    """(N,) bool: M(q) singular at state k."""
    from .numerics import singular_matrix

    with np.errstate(all="ignore"):
        return np.array([singular_matrix(NE.floating_mass_matrix(chain, base, q)) for q in Q], dtype=bool)


def coriolis_matrix(chain, base, q, v) -> np.ndarray:
    """Pinocchio's C(q, v) (computeCoriolisMatrix: C v = V, Ṁ − 2C skew), numerically: Cm = ½ ∂V/∂v
    exactly (V is quadratic in v: central differences of unit size), Ṁ by differences along the
    rates, and the base columns of :func:`symdyn.dynamics.floating.floating_coriolis`."""
    nv = len(v)
    V = lambda x: NE.floating_inverse_dynamics(chain, base, q, x, np.zeros(nv), gravity=False, friction=False)  # noqa: E731
    eye = np.eye(nv)
    Cm = np.column_stack([(V(v + eye[j]) - V(v - eye[j])) / 4 for j in range(nv)])
    M = NE.floating_mass_matrix(chain, base, q)
    Md = _along(lambda x: NE.floating_mass_matrix(chain, base, x), q, np.concatenate([np.zeros(6), v[6:]]))

    def sk(x):
        return np.array([[0, -x[2], x[1]], [x[2], 0, -x[0]], [-x[1], x[0], 0]])

    crm = np.block([[sk(v[3:6]), sk(v[:3])], [np.zeros((3, 3)), sk(v[3:6])]])
    h = M[:6] @ v
    bar = np.block([[np.zeros((3, 3)), -sk(h[:3])], [-sk(h[:3]), -sk(h[3:])]])
    C = Cm.copy()
    C[:6, :6] = (Md[:6, :6] - crm.T @ M[:6, :6] + M[:6, :6] @ crm + bar) / 2
    C[6:, :6] = Md[6:, :6] - Cm[:6, 6:].T
    return C


def floating_proof(robot: Robot, dyn, values, inputs) -> str:
    """The second derivation of a floating base: the symbolic M against the Hessian of the numeric
    links' kinetic energy (Lagrange's M, Σ ½ (m |v_C|² + ωᵀ I ω) from the bodies' velocities) and
    the symbolic τ against the numeric free-flyer recursion, at the check's states."""
    from ..evaluate import evaluate_matrix
    from .numerics import MethodsDiffer, relative_error

    chain, base = numeric_chain(robot, values), base_body(robot, values)
    bind = dict(values)
    for syms, key in ((dyn.q, "q"), (dyn.qd, "qd"), (dyn.qdd, "qdd")):
        for i, s in enumerate(syms):
            bind[s] = inputs[key][:, i]
    M_sym = evaluate_matrix(dyn.M, bind)
    eye = np.eye(robot.nv)
    worst = 0.0
    for k, q in enumerate(inputs["q"]):
        T = lambda x: NE.floating_kinetic_energy(chain, base, q, x)  # noqa: E731
        M = np.array(
            [
                [T(eye[i] + eye[j]) - T(eye[i]) - T(eye[j]) if i != j else 2 * T(eye[i]) for j in range(robot.nv)]
                for i in range(robot.nv)
            ]
        )
        worst = max(worst, relative_error(M_sym[k], M))
    tau = evaluate_matrix(dyn.tau, bind)[..., 0]
    ref = np.array(
        [
            NE.floating_inverse_dynamics(chain, base, q, v, a)
            for q, v, a in zip(inputs["q"], inputs["qd"], inputs["qdd"])
        ]
    )
    worst_tau = relative_error(tau, ref)
    if worst > 1e-10 or worst_tau > 1e-10:
        raise MethodsDiffer(
            robot.source,
            "",
            f"the floating-base recursion and the kinetic energy differ (M {worst:.3g}, tau {worst_tau:.3g}): "
            "a defect of symdyn, please report it",
        )
    return (
        f"numerically at {len(inputs['q'])} states (a floating base: M = the Hessian of the links' kinetic energy, "
        "largest "
        f"relative difference {worst:.2g}; tau = the numeric free-flyer recursion, {worst_tau:.2g})"
    )


def floating_reference(
    robot: Robot, values: Mapping[sp.Symbol, float], name: str, inputs: Mapping[str, np.ndarray]
) -> np.ndarray:
    """The numeric value of emitted function ``name`` of a floating-base robot at every state."""
    from ..codegen.functions import family
    from .numeric_ne import frame_placements
    from .numerics import central_jacobian

    chain, base = numeric_chain(robot, values), base_body(robot, values)
    nv = robot.nv
    Q, QD, QDD, TAU = inputs["q"], inputs["qd"], inputs["qdd"], inputs["tau"]
    zero = np.zeros(nv)
    ID = lambda q, v, a, **kw: NE.floating_inverse_dynamics(chain, base, q, v, a, **kw)  # noqa: E731
    fam, ident = family(name)
    if ident is not None:
        link, T = frame_placements(robot, values)[ident]
        motion = lambda q, v: NE.floating_frame_motion(chain, base, q, v, link, T)  # noqa: E731
        if fam == "frame_placement":
            return np.array([motion(q, zero)[0] for q in Q])
        if fam == "frame_jacobian":
            return np.array([np.column_stack([motion(q, e)[1] for e in np.eye(nv)]) for q in Q])
        return np.array([_along(lambda x: motion(x, v)[1], q, v) for q, v in zip(Q, QD)])
    singular = (
        singular_states(chain, base, Q)
        if name in ("forward_dynamics", "forward_dynamics_derivatives")
        else np.zeros(len(Q), bool)
    )

    def tau_derivatives(q, v, a):
        kinks = np.concatenate([np.full(6, np.inf), v[6:]])
        dq = central_jacobian(lambda x: ID(NE.integrate_floating(q, x, 1.0), v, a), np.zeros(nv))
        dv = central_jacobian(lambda x: ID(q, x, a), v, kinks=kinks)
        return dq, dv

    def fd(k):
        return np.full(nv, np.nan) if singular[k] else NE.floating_forward_dynamics(chain, base, Q[k], QD[k], TAU[k])

    def fd_derivatives(k):
        if singular[k]:
            return np.full(3 * nv * nv, np.nan)
        a = fd(k)
        Minv = np.linalg.inv(NE.floating_mass_matrix(chain, base, Q[k]))
        return np.concatenate([(-(Minv @ d)).ravel() for d in tau_derivatives(Q[k], QD[k], a)] + [Minv.ravel()])

    table = {
        "inverse_dynamics": lambda k: ID(Q[k], QD[k], QDD[k]),
        "forward_dynamics": fd,
        "inverse_dynamics_derivatives": lambda k: np.concatenate(
            [d.ravel() for d in tau_derivatives(Q[k], QD[k], QDD[k])]
        ),
        "forward_dynamics_derivatives": fd_derivatives,
        "mass_matrix": lambda k: NE.floating_mass_matrix(chain, base, Q[k]),
        "dynamics_terms": lambda k: np.concatenate(
            [NE.floating_mass_matrix(chain, base, Q[k]).ravel(), ID(Q[k], QD[k], zero)]
        ),
        "velocity_terms": lambda k: ID(Q[k], QD[k], zero, gravity=False, friction=False),
        "gravity_terms": lambda k: ID(Q[k], zero, zero, friction=False),
        "friction_terms": lambda k: np.concatenate([np.zeros(6), NE.friction_terms(chain, QD[k][6:])]),
        "coriolis_matrix": lambda k: coriolis_matrix(chain, base, Q[k], QD[k]),
        "kinetic_energy": lambda k: NE.floating_kinetic_energy(chain, base, Q[k], QD[k]),
        "potential_energy": lambda k: NE.floating_potential_energy(chain, base, Q[k]),
        "center_of_mass": lambda k: NE.floating_center_of_mass(chain, base, Q[k]),
        "centroidal_momentum_matrix": lambda k: NE.centroidal_momentum_matrix(chain, base, Q[k]),
        "centroidal_drift": lambda k: (
            _along(lambda x: NE.centroidal_momentum_matrix(chain, base, x), Q[k], QD[k]) @ QD[k]
        ),
        "integrate": lambda k: NE.integrate_floating(Q[k], QD[k], float(inputs["dt"][k][0])),
    }
    return np.array([table[name](k) for k in range(len(Q))])
