"""The derivation pipeline: robot → chain → dynamics → decomposition → Cartesian."""

from __future__ import annotations

import dataclasses

import sympy as sp

from . import progress
from . import symbols as S
from .decompose.cartesian import cartesian_closed
from .decompose.joint_space import christoffel_matrix, friction_terms
from .dynamics.lagrange import lagrange
from .dynamics.probe import JointSpace, probe
from .dynamics.temporaries import Temporaries
from .errors import SymdynError
from .kinematics.frames import chain_of
from .kinematics.jacobian import task_jacobian, tool_jacobian
from .kinematics.structure import resolve_tolerance
from .kinematics.transforms import position, rotation
from .model import Robot
from .result import METHODS, CartesianForm, Dynamics, RawTerms, WorkingTerms
from .simplify import rational_canonical, size, textbook_rational, tidy
from .symbols import TIP_FORCE, TIP_MOMENT

__all__ = ["derive", "METHODS", "FRAMES", "CLOSED_FORM_MAX_DOF", "CLOSED_FORM_MAX_OPS"]

FRAMES = ("auto", "description", "modified_dh")
#: derive(cartesian=...): the forms of Dynamics.cartesian, or "auto"
CARTESIAN_CHOICES = ("auto", "closed", "composed")
#: Cartesian closed forms are derived up to this dof ...
CLOSED_FORM_MAX_DOF = 3
#: ... and while M, V, G and J together stay below this many operations
CLOSED_FORM_MAX_OPS = 1500
#: joint-space outputs are put in canonical form up to this dof
TIDY_MAX_DOF = 3
#: up to this dof Craig's recursion about the centres of mass is derived too when the links'
#: inertial parameters are symbols, and the code generators keep the cheaper program per function
VARIANT_MAX_DOF = 3


class _TooLarge(Exception):
    """A closed-form intermediate outgrew its bound: the Cartesian terms stay composed."""


def _guarded(fn, ops: int = 800, terms: int = 5000):
    from .simplify import expansion_terms

    def run(e):
        e = sp.sympify(e)
        if not e.is_Atom and (size(e) > ops or expansion_terms(e) > terms):
            raise _TooLarge
        return fn(e)

    return run


def _check_task(robot: Robot, J: sp.Matrix) -> None:
    """Refuse a task whose Jacobian is singular at every configuration (NaN everywhere otherwise)."""
    import numpy as np

    from .evaluate import evaluate_matrix

    rng = np.random.default_rng(0)
    values = {
        p.symbol: (float(p.value) if p.value is not None else float(rng.uniform(0.5, 2.0))) for p in robot.parameters
    }
    qs = rng.uniform(-np.pi, np.pi, (5, robot.dof))
    for i, s in enumerate(S.joint_symbols(robot.dof)[0]):
        values[s] = qs[:, i]
    Js = evaluate_matrix(J, values)
    sv = np.linalg.svd(Js, compute_uv=False)
    if np.all(sv[:, -1] <= 1e-10 * np.maximum(1.0, sv[:, 0])):
        raise SymdynError(
            robot.source,
            "task.components",
            f"the task Jacobian ({', '.join(robot.task.components)} in the {robot.task.frame} frame) is singular at "
            "every "
            "configuration: these components are not independent for this arm",
        )


def _stage(times: dict, name: str, part: str | None = None):
    """A stage of the derivation: timed into ``times[name]`` and reported to the current progress
    as ``name: part`` (a stage that runs more than once says which part it is)."""
    return progress.stage(f"{name}: {part}" if part else name, times=times, key=name)


def _cost(chain, js: JointSpace, pool: Temporaries) -> int:
    """Operations of the inverse dynamics, mass matrix and gravity programs of a probed chain."""
    from .optimize import build_program

    total = 0
    for name, m in (("tau", js.rigid_tau), ("M", js.M), ("G", js.G)):
        c = build_program([(name, list(m))], chain.dof, tuple(pool.definitions)).ops()
        total += c.mul + c.add + c.div
    return total


def _frames(robot: Robot, chain, frames: str, tolerance: float, times: dict):
    """(chain, probed joint space, pool) in the joint frames asked for; ``auto`` measures the
    description's frames against modified-DH frames (URDF chains) and keeps the cheaper."""
    from .kinematics.reframe import modified_dh_frames

    candidates = [chain]
    if frames == "modified_dh" or (frames == "auto" and robot.convention == "urdf" and robot.dof > 1):
        with _stage(times, "frames", "modified-DH frames of the URDF chain"):
            alt = modified_dh_frames(chain, tolerance)
        if alt is not None:
            candidates = [alt] if frames == "modified_dh" else [chain, alt]
    best = None
    for c in candidates:
        pool = Temporaries()
        which = "in the description's frames" if c is chain else "in modified-DH frames"
        with _stage(times, "newton_euler", which if len(candidates) > 1 else None):
            js = probe(c, pool)
        if len(candidates) > 1:
            with _stage(times, "frames", f"operations {which}"):
                cost = _cost(c, js, pool)
            if best is not None and cost >= best[0]:
                continue
            best = (cost, c, js, pool)
        else:
            best = (0, c, js, pool)
    return best[1], best[2], best[3]


def derive(
    robot: Robot,
    *,
    method: str = "newton_euler",
    cartesian: "CartesianForm | str | bool" = "auto",
    fold_constants: bool = True,
    tolerance: float | None = None,
    frames: str = "auto",
) -> Dynamics:
    """Derive the closed-form dynamics of ``robot``.

    Args:
        robot: a loaded description (:func:`symdyn.load_robot`).
        method: "newton_euler" (iterative, 6.45–6.53) or "lagrange" (6.69–6.77).
        cartesian: how the Cartesian terms (6.94–6.107) of a robot with a task are given, the
            values of ``Dynamics.cartesian`` (:data:`~symdyn.result.CartesianForm`): "closed"
            (closed forms; an error where the robot is too large for them), "composed" (J, M, V,
            G kept, the solve left to the generated code) or "auto" (the default: closed forms
            where they are small enough, else composed). True and False, the former flag, mean
            "auto" and "composed".
        fold_constants: substitute the constant parameters' values (as generated code does);
            False keeps them as symbols (the general form, for LaTeX).
        tolerance: numeric angles within this many radians of a multiple of π/2, axis
            components within it of 0 or ±1 and rotations within it of a signed permutation
            are taken as exact (structure recovery, :mod:`symdyn.kinematics.structure`;
            ``dyn.structure`` records each change); 0 takes every number as given; None (the
            default): the description's ``tolerance``, else 1e-10.
        frames: the joint frames the recursion runs in: "description" (the description's own
            frames, Z on each joint axis), "modified_dh" (Khalil–Kleinfinger frames on the
            common normals, :mod:`symdyn.kinematics.reframe`) or "auto" (for URDF chains both
            are measured and the one whose inverse dynamics, mass matrix and gravity cost fewer
            operations is kept; ``dyn.joint_frames`` says which). The outputs are the same.

    Returns:
        A frozen :class:`~symdyn.result.Dynamics`.
    """
    cartesian = _checked_options(robot, method, cartesian, frames)
    tolerance = resolve_tolerance(tolerance, robot.tolerance)
    if robot.is_floating:  # a free-flyer root (symdyn.dynamics.floating)
        if method != "newton_euler":
            raise SymdynError(
                robot.source, "method", "a floating base is derived by newton_euler (the floating-base recursion)"
            )
        return _derive_floating(robot, fold_constants, float(tolerance))
    if robot.is_coupled:  # mimic joints: the links' dynamics, then the coupling (symdyn.coupling)
        return _derive_coupled(robot, method, fold_constants, tolerance, frames)
    return _derive_chain(robot, method, cartesian, fold_constants, tolerance, frames)


def _checked_options(robot: Robot, method: str, cartesian: "CartesianForm | str | bool", frames: str) -> str:
    """``method``, ``cartesian`` and ``frames`` checked against their choices; the Cartesian form,
    with the former flag (True, False) as "auto" or "composed"."""
    if method not in METHODS:
        raise SymdynError(robot.source, "method", f"unknown method {method!r} (allowed: {', '.join(METHODS)})")
    if isinstance(cartesian, bool):  # the former flag
        cartesian = "auto" if cartesian else "composed"
    if cartesian not in CARTESIAN_CHOICES:
        raise SymdynError(
            robot.source, "cartesian", f"unknown Cartesian form {cartesian!r} (allowed: {', '.join(CARTESIAN_CHOICES)})"
        )
    if frames not in FRAMES:
        raise SymdynError(robot.source, "frames", f"unknown frames {frames!r} (allowed: {', '.join(FRAMES)})")
    return cartesian


def _derive_coupled(robot: Robot, method: str, fold_constants: bool, tolerance, frames: str) -> Dynamics:
    """A robot with mimic joints (:mod:`symdyn.coupling`): the dynamics of its links, each joint a
    coordinate (Cartesian terms composed), then the coupling of the followers to their leaders."""
    from .coupling import coupled

    return coupled(
        derive(
            robot.body_robot(),
            method=method,
            cartesian="composed",
            fold_constants=fold_constants,
            tolerance=tolerance,
            frames=frames,
        ),
        robot,
    )


def _derive_chain(robot: Robot, method: str, cartesian: str, fold_constants: bool, tolerance, frames: str) -> Dynamics:
    """A fixed-base chain (serial or a tree), the stages in the pipeline's order: the joint frames,
    the recursion (6.45-6.53) or the Lagrangian (6.69-6.77), the link transforms and the energies
    (6.71, 6.73), then the Cartesian terms (6.94-6.107); small arms with symbolic links also get
    Craig's recursion as a variant."""
    times: dict[str, float] = {}
    n = robot.dof
    q, qd, qdd = S.joint_symbols(n)
    tidy_fn = tidy if n <= TIDY_MAX_DOF else (lambda e: e)
    values = robot.constants() if fold_constants else {}
    chain = _joint_frames(robot, values, tolerance, times)
    pool = Temporaries()
    js = None
    if method == "newton_euler":
        chain, js, pool = _frames(robot, chain, frames, float(tolerance), times)
    transforms, u = _link_transforms(chain, times)
    if method == "newton_euler":
        k = (sp.Matrix(qd).T * js.M * sp.Matrix(qd))[0] / 2
        expand = pool.full
    else:
        js, k, u, pool, expand = _lagrange_terms(robot, chain, values, tidy_fn, float(tolerance), qd, times)
    raw = _raw_terms(js, chain)
    jac, jdot, mode, cart_terms = _cartesian_terms(robot, chain, raw, expand, tidy_fn, cartesian, q, qd, times)
    internal = WorkingTerms(
        raw=RawTerms.of(**raw),
        energies=(k, u),
        jacobian=jac,
        jdot_qd=jdot,
        transforms=transforms,
        cartesian_terms=cart_terms,
        folded=fold_constants,
        expand=expand,
        tidy=tidy_fn,
    )
    dyn = Dynamics(
        robot=robot,
        method=method,
        chain=chain,
        q=q,
        qd=qd,
        qdd=qdd,
        temporaries=tuple(pool.definitions),
        cartesian=mode,
        working=internal,
        stage_seconds=times,
    )
    return _with_craig_variant(dyn, raw, u, times) if method == "newton_euler" else dyn


def _raw_terms(js: JointSpace, chain) -> dict:
    """The joint-space terms by name, as :class:`~symdyn.result.RawTerms` takes them: τ, M, V and G
    (6.59-6.62), the friction F (6.110-6.112), B and C (6.63-6.65), the tip wrench's torque Jᵀ F
    (6.92) and the Christoffel matrix."""
    return {
        "rigid_tau": js.rigid_tau,
        "vg": js.vg,
        "M": js.M,
        "V": js.V,
        "G": js.G,
        "F": friction_terms(chain),
        "B": js.B,
        "C": js.C,
        "wrench": js.wrench,
        "Cm": js.Cm,
    }


def _joint_frames(robot: Robot, values, tolerance, times: dict):
    """The chain in the description's joint frames, its numbers folded (``values``) and its
    structure recovered within ``tolerance`` (:func:`symdyn.kinematics.frames.chain_of`)."""
    with _stage(times, "kinematics", "joint frames"):
        if not (isinstance(tolerance, (int, float)) and 0 <= tolerance < 0.1):
            raise SymdynError(robot.source, "tolerance", f"must be a number in [0, 0.1) rad, got {tolerance!r}")
        return chain_of(robot, values, tolerance=float(tolerance))


def _link_transforms(chain, times: dict):
    """(^0T of each link frame and of the tool, the potential energy u (6.73) in the joint frames)."""
    with _stage(times, "kinematics", "link transforms and potential energy"):
        joints = chain.joint_transforms()
        link_T = [T * sp.Matrix(f.post) for T, f in zip(joints, chain.frames)]
        tool_T = joints[-1] * sp.Matrix(chain.tool)
        gravity = sp.Matrix(chain.gravity)
        u = sp.S.Zero
        for T, f in zip(joints, chain.frames):  # (6.73)
            pc = rotation(T) * sp.Matrix(f.com) + position(T)
            u += -f.mass * (gravity.T * pc)[0]
        return tuple(sp.ImmutableMatrix(T) for T in (*link_T, tool_T)), u


def _lagrange_terms(robot: Robot, chain, values, tidy_fn, tolerance: float, qd, times: dict):
    """The joint-space terms by the Lagrangian (6.69-6.77): (terms, k, u, pool, expand)."""
    with _stage(times, "lagrange"):
        pool = Temporaries(prefix="_l")
        terms = lagrange(robot, values, tidy_fn, tolerance, pool=pool)
    with _stage(times, "decomposition"):
        B, C = terms.B, terms.C  # from the Christoffel symbols of M (6.63-6.65)
        J6 = tool_jacobian(chain, "tool", tidy_fn)
        wrench = J6.T * sp.Matrix([*TIP_FORCE, *TIP_MOMENT])  # τ = Jᵀ F (6.92 / 5.105)
    js = JointSpace(
        rigid_tau=terms.tau,
        vg=terms.V + terms.G,
        M=terms.M,
        V=terms.V,
        G=terms.G,
        B=B,
        C=C,
        wrench=wrench,
        Cm=christoffel_matrix(B, C, qd),
    )
    if terms.temporaries:  # over the pool's temporaries, like Newton-Euler's
        return js, terms.kinetic_energy, terms.potential_energy, pool, pool.full
    return (
        js,
        terms.kinetic_energy,
        terms.potential_energy,
        Temporaries(),
        lambda e: e,
    )  # small arms' terms are explicit


def _cartesian_terms(robot: Robot, chain, raw, expand, tidy_fn, cartesian: str, q, qd, times: dict):
    """(J, J̇q̇, the form, the closed Cartesian terms or None) of a robot with a task (6.94-6.107):
    closed forms (6.99, 6.105) where ``cartesian`` allows them and they are small enough, else
    composed; four Nones without a task."""
    if robot.task is None:
        return None, None, None, None
    n = robot.dof
    with _stage(times, "cartesian"):
        J = task_jacobian(chain, robot.task.frame, robot.task.components, tidy_fn)
        Jdot = sp.zeros(*J.shape)
        for i in range(n):
            Jdot += J.diff(q[i]) * qd[i]
        jdot_qd = (Jdot * sp.Matrix(qd)).applyfunc(tidy_fn)
        _check_task(robot, J)
        mode, cart_terms = "composed", None
        if cartesian != "composed" and n <= CLOSED_FORM_MAX_DOF:
            full = [sp.Matrix(raw[k]).applyfunc(lambda e: tidy_fn(expand(e))) for k in ("M", "V", "G")]
            if sum(size(e) for m in (*full, J) for e in m) <= CLOSED_FORM_MAX_OPS:
                try:
                    cart_terms = cartesian_closed(
                        *full, J, jdot_qd, qd, _guarded(rational_canonical), textbook_rational
                    )
                    mode = "closed"
                except _TooLarge:
                    cart_terms = None
        if cartesian == "closed" and mode != "closed":
            raise SymdynError(
                robot.source,
                "task",
                f"no closed Cartesian forms for this robot ({n} dof; they are made up to "
                f"{CLOSED_FORM_MAX_DOF} dof and {CLOSED_FORM_MAX_OPS} operations of M, V, G and J): use "
                "cartesian='auto' or 'composed'",
            )
        return sp.ImmutableMatrix(J), sp.ImmutableMatrix(jdot_qd), mode, cart_terms


def _with_craig_variant(dyn: Dynamics, raw: dict, u, times: dict) -> Dynamics:
    """``dyn`` with Craig's recursion about the centres of mass as a variant (``working.variants``)
    on small arms with symbolic links: with symbolic masses and lengths (m l, m l^2) it can be the
    cheaper program (with numbers the base parameters never lose)."""
    chain, qd = dyn.chain, dyn.qd
    symbolic_links = any(
        (sp.sympify(f.mass).free_symbols or sp.Matrix(f.com).free_symbols or sp.Matrix(f.inertia).free_symbols)
        for f in chain.frames
    )
    if dyn.dof > VARIANT_MAX_DOF or not symbolic_links:
        return dyn
    with _stage(times, "newton_euler", "Craig's recursion about the centres of mass"):
        alt_pool = Temporaries(prefix="_c")  # its own names: the two pools never mix
        alt = probe(chain, alt_pool, recursion="craig")
    alt_raw = dict(
        raw,
        rigid_tau=alt.rigid_tau,
        vg=alt.vg,
        M=alt.M,
        V=alt.V,
        G=alt.G,
        B=alt.B,
        C=alt.C,
        wrench=alt.wrench,
        Cm=alt.Cm,
    )
    alt_k = (sp.Matrix(qd).T * alt.M * sp.Matrix(qd))[0] / 2
    variant = dataclasses.replace(
        dyn,
        temporaries=tuple(alt_pool.definitions),
        working=dataclasses.replace(dyn.working, raw=RawTerms.of(**alt_raw), expand=alt_pool.full, energies=(alt_k, u)),
    )
    return dataclasses.replace(dyn, working=dataclasses.replace(dyn.working, variants=(variant,)))


def _derive_floating(robot: Robot, fold_constants: bool, tolerance: float) -> Dynamics:
    """A floating-base robot (:mod:`symdyn.dynamics.floating`): q has NQ = 7 + n entries, the rates
    and accelerations NV = 6 + n; the recursion runs in the description's joint frames."""
    from .dynamics.floating import FloatingTerms, floating_probe, quaternion_rotation
    from .kinematics.transforms import homogeneous

    times: dict[str, float] = {}
    q = S.q_symbols(robot.nq)
    _, qd, qdd = S.joint_symbols(robot.nv)
    with _stage(times, "kinematics", "joint frames"):
        values = robot.constants() if fold_constants else {}
        chain = chain_of(robot, values, tolerance=tolerance)
    pool = Temporaries()
    with _stage(times, "newton_euler", "the floating-base recursion"):
        js, ft = floating_probe(chain, pool, q, qd, qdd)
    with _stage(times, "kinematics", "link transforms and energies"):
        T_base = homogeneous(quaternion_rotation(*q[3:7]), sp.Matrix(q[0:3]))
        joints = chain.joint_transforms()
        link_T = [T_base * T * sp.Matrix(f.post) for T, f in zip(joints, chain.frames)]
        tool_T = T_base * joints[-1] * sp.Matrix(chain.tool)
        transforms = tuple(sp.ImmutableMatrix(T) for T in (*link_T, tool_T))
        v = sp.Matrix(qd)
        k = (v.T * js.M * v)[0] / 2
        from .symbols import BASE_GRAVITY

        gw = sp.Matrix(chain.gravity)  # (6.73): u = −μ gᵀ p − (Rᵀ g) · ms, the whole robot's first moment in {0}
        u = -ft.mass * (gw.T * sp.Matrix(q[0:3]))[0] - (sp.Matrix(BASE_GRAVITY).T * ft.first_moment)[0]
    F = friction_terms(chain)
    raw = {
        "rigid_tau": js.rigid_tau,
        "vg": js.vg,
        "M": js.M,
        "V": js.V,
        "G": js.G,
        "F": F,
        "B": js.B,
        "C": js.C,
        "wrench": js.wrench,
        "Cm": js.Cm,
    }
    internal = WorkingTerms(
        raw=RawTerms.of(**raw),
        energies=(k, u),
        jacobian=None,
        jdot_qd=None,
        transforms=transforms,
        cartesian_terms=None,
        folded=fold_constants,
        expand=pool.full,
        tidy=lambda e: e,
        floating=FloatingTerms(ft.mass, sp.ImmutableMatrix(ft.first_moment)),
    )
    return Dynamics(
        robot=robot,
        method="newton_euler",
        chain=chain,
        q=q,
        qd=qd,
        qdd=qdd,
        temporaries=tuple(pool.definitions),
        cartesian=None,
        working=internal,
        stage_seconds=times,
    )
