"""The registry of emitted functions: one entry per function, the same in every target.

Each :class:`Function` names the function, its summary and equation numbers (Craig, ch. 6), its
input and output arrays, the :class:`~symdyn.result.Dynamics` attribute whose closed form it
emits, the numeric reference it is checked against, what it needs of the robot (a task) and the
functions it calls. The specs (:mod:`symdyn.codegen.spec`), every backend's templates (through the
specs), ``symdyn check`` and the Pinocchio twin (:mod:`symdyn.verify`) and the tests read it;
adding a function is its entry here and its program in ``spec.py``.

Summaries may hold ``$fields`` the spec fills per robot (``$pairs``: the column order of B;
``$components`` and ``$frame``: the task; ``$cols``, ``$p``, ``$drives``: the regressor's sizes).
"""

from __future__ import annotations

from dataclasses import dataclass
from string import Template
from typing import Literal, Sequence

import sympy as sp

from ..kinematics.operational import frame_identifiers

__all__ = [
    "Function",
    "FUNCTIONS",
    "function",
    "names",
    "closed_form",
    "CARTESIAN",
    "IDENTIFICATION",
    "FRAME_FUNCTIONS",
    "frame_function",
    "family",
    "NOT_FLOATING",
    "emitted_names",
    "BATCHED",
    "Bundle",
    "DEFAULT_BUNDLE",
    "default_bundle",
    "default_members",
]

Kind = Literal["joint", "tool", "task", "frame", "identification", "floating"]


@dataclass(frozen=True)
class Function:
    """One emitted function.

    name: the function's name (``NAME_<name>`` in C and MATLAB, ``NAME::<name>`` in C++, ...);
    summary, equation: its documentation in every target (``$fields`` filled per robot);
    inputs, outputs: its array arguments in order (a status follows the outputs where ``status``);
    attribute: the Dynamics attribute of its closed form (:func:`closed_form`), or None;
    reference: what :func:`symdyn.verify.check.reference` computes for it, independently of the
    symbolic engine; kind: "tool" functions exist for robots with a tool frame (every chain; a
    tree that sets ``tool``), "task" ones for robots with a task, "frame" ones once per operational
    frame (``NAME_frame_placement_FRAME``: :func:`frame_function`), "identification" ones are the
    regressor family, "floating" ones exist for robots with a floating base (the centroidal
    quantities).
    """

    name: str
    summary: str
    equation: str
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    attribute: str | None
    reference: str
    kind: Kind = "joint"
    status: bool = False

    def summary_for(self, **fields: str) -> str:
        return Template(self.summary).substitute(fields)


def _f(*args, **kw) -> Function:
    return Function(*args, **kw)


_ALL = (
    _f(
        "inverse_dynamics",
        "joint torques tau = M(q) qdd + V(q, qd) + G(q) + F(qd)",
        "(6.45)-(6.53), (6.114)",
        ("q", "qd", "qdd"),
        ("tau",),
        "tau",
        "the numeric Newton-Euler recursion, friction added",
    ),
    _f(
        "forward_dynamics",
        "joint accelerations qdd = M(q)^-1 (tau - V(q, qd) - G(q) - F(qd)) by an unrolled LDL^T solve",
        "(6.115)",
        ("q", "qd", "tau"),
        ("qdd",),
        None,
        "numeric M and h, then a dense solve",
        status=True,
    ),
    _f(
        "inverse_dynamics_derivatives",
        "partial derivatives of the inverse dynamics: dtau_dq = d tau/d q and dtau_dqd = d tau/d qd (n x n, row k = "
        "tau_k, "
        "column j = q_j); friction included (viscous on the diagonal, Coulomb 0 away from qd = 0); d tau/d qdd = M(q)",
        "(6.45)-(6.53), (6.114) differentiated",
        ("q", "qd", "qdd"),
        ("dtau_dq", "dtau_dqd"),
        "dtau",
        "fourth-order central differences of the numeric Newton-Euler",
    ),
    _f(
        "forward_dynamics_derivatives",
        "partial derivatives of the forward dynamics at qdd = M^-1 (tau - h): dqdd_dq = -M^-1 d tau/d q, dqdd_dqd = "
        "-M^-1 d tau/d qd "
        "(n x n, row k = qdd_k) and Minv = M(q)^-1 = d qdd/d tau",
        "(6.115) differentiated",
        ("q", "qd", "tau"),
        ("dqdd_dq", "dqdd_dqd", "Minv"),
        None,
        "implicit differentiation of the numeric Newton-Euler at the numeric forward dynamics",
        status=True,
    ),
    _f(
        "inverse_dynamics_wrench",
        "joint torques with the end-effector applying f_tip = (force, moment) in the tool frame on the environment",
        "(6.45)-(6.53) with f_{n+1}, n_{n+1}",
        ("q", "qd", "qdd", "f_tip"),
        ("tau",),
        "tau_wrench",
        "the numeric Newton-Euler with the tip wrench",
        kind="tool",
    ),
    _f(
        "mass_matrix",
        "mass matrix M(q), n x n, symmetric positive definite",
        "(6.59)-(6.60)",
        ("q",),
        ("M",),
        "M",
        "the numeric Newton-Euler probed with unit accelerations",
    ),
    _f(
        "dynamics_terms",
        "mass matrix M(q) (n x n) and h(q, qd) = V(q, qd) + G(q) + F(qd) together, sharing every subexpression",
        "(6.59), (6.114)",
        ("q", "qd"),
        ("M", "h"),
        "M,h",
        "numeric M and the numeric Newton-Euler at qdd = 0",
    ),
    _f(
        "velocity_terms",
        "centrifugal and Coriolis terms V(q, qd)",
        "(6.59), (6.61)",
        ("q", "qd"),
        ("V",),
        "V",
        "the numeric Newton-Euler without gravity and friction at qdd = 0",
    ),
    _f(
        "gravity_terms", "gravity terms G(q)", "(6.59), (6.62)", ("q",), ("G",), "G", "the numeric Newton-Euler at rest"
    ),
    _f(
        "friction_terms",
        "friction F(qd) = v qd + c sgn(qd)",
        "(6.110)-(6.112)",
        ("qd",),
        ("F",),
        "F",
        "the friction model",
    ),
    _f(
        "coriolis_coefficients",
        "Coriolis coefficients B(q), n x n(n-1)/2, columns $pairs",
        "(6.63)-(6.64)",
        ("q",),
        ("B",),
        "B",
        "V probed with pairs of unit rates",
    ),
    _f(
        "centrifugal_coefficients",
        "centrifugal coefficients C(q), n x n",
        "(6.63), (6.65)",
        ("q",),
        ("C",),
        "C",
        "V probed with unit rates",
    ),
    _f(
        "coriolis_matrix",
        "Christoffel-form Coriolis matrix Cm(q, qd): V = Cm qd, dM/dt - 2 Cm skew",
        "Exercise 6.17",
        ("q", "qd"),
        ("Cm",),
        "coriolis_matrix",
        "the Christoffel sums of the probed B and C",
    ),
    _f(
        "forward_kinematics",
        "tool frame in {0}, 4 x 4 homogeneous transform",
        "(3.6), chapter 3",
        ("q",),
        ("T",),
        "transforms[-1]",
        "the numeric chain's transforms",
        kind="tool",
    ),
    _f(
        "kinetic_energy",
        "kinetic energy k = 1/2 qd^T M(q) qd",
        "(6.69)-(6.71)",
        ("q", "qd"),
        ("k",),
        "kinetic_energy",
        "the numeric links' velocities",
    ),
    _f(
        "potential_energy",
        "potential energy u = -sum m_i g^T P_Ci (reference 0)",
        "(6.73)-(6.74)",
        ("q",),
        ("u",),
        "potential_energy",
        "the numeric centres of mass",
    ),
    _f(
        "center_of_mass",
        "centre of mass c(q) of the whole robot in the world frame (3)",
        "c = p + R ms / m",
        ("q",),
        ("com",),
        "center_of_mass",
        "the numeric links' centres of mass in the world (Pinocchio's centerOfMass)",
        kind="floating",
    ),
    _f(
        "centroidal_momentum_matrix",
        "centroidal momentum matrix A_g(q), 6 x NV: h_g = A_g qd, linear momentum then angular momentum "
        "about the centre of mass, world axes (Pinocchio's ccrba)",
        "A_g = X M[0:6, :]",
        ("q",),
        ("Ag",),
        "centroidal_momentum_matrix",
        "the numeric links' momenta about the centre of mass",
        kind="floating",
    ),
    _f(
        "centroidal_drift",
        "centroidal drift dA_g/dt qd (6): the rate of the centroidal momentum at qdd = 0 without gravity",
        "dA_g/dt qd = X V[0:6]",
        ("q", "qd"),
        ("dhg",),
        "centroidal_drift",
        "the complex-step derivative of the numeric A_g along qd",
        kind="floating",
    ),
    _f(
        "integrate",
        "q_next = q (+) qd dt on the manifold: the base pose times the SE(3) exponential of its twist qd[0:6] dt, the "
        "quaternion renormalised, the joints q + qd dt (Pinocchio's integrate of qd dt)",
        "exp: se(3) -> SE(3)",
        ("q", "qd", "dt"),
        ("q_next",),
        "integrate",
        "the SE(3) exponential of the numeric twist",
        kind="floating",
    ),
    _f(
        "frame_placement",
        "placement of frame $frame (fixed to link $link) in the base frame {0}, 4 x 4 homogeneous transform",
        "(3.6), chapter 3",
        ("q",),
        ("T",),
        None,
        "the numeric links' transforms times the frame's placement",
        kind="frame",
    ),
    _f(
        "frame_jacobian",
        "Jacobian of frame $frame (fixed to link $link), 6 x n: rows [v; w] of its origin in the base frame's axes "
        "(Pinocchio's LOCAL_WORLD_ALIGNED)",
        "(5.64)-(5.66)",
        ("q",),
        ("J",),
        None,
        "columns from the numeric joint axes and origins in {0}",
        kind="frame",
    ),
    _f(
        "frame_drift",
        "drift Jdot qd of frame $frame (fixed to link $link): classical acceleration of its origin and angular "
        "acceleration at qdd = 0, base frame's axes (6)",
        "(6.47)-(6.48) at qdd = 0",
        ("q", "qd"),
        ("a",),
        None,
        "the complex-step derivative of the numeric frame Jacobian",
        kind="frame",
    ),
    _f(
        "jacobian",
        "task Jacobian ($components) in the $frame frame",
        "(6.95), (5.66)",
        ("q",),
        ("J",),
        "J",
        "the numeric geometric Jacobian's task rows",
        kind="task",
    ),
    _f(
        "cartesian_mass_matrix",
        "Cartesian mass matrix Mx = J^-T M J^-1",
        "(6.99)",
        ("q",),
        ("Mx",),
        "Mx",
        "J^-T M J^-1 of the numeric J and M",
        kind="task",
        status=True,
    ),
    _f(
        "cartesian_velocity_terms",
        "Cartesian velocity terms Vx = J^-T (V - M J^-1 Jdot qd)",
        "(6.99)",
        ("q", "qd"),
        ("Vx",),
        "Vx",
        "J^-T (V - M J^-1 Jdot qd), Jdot qd by the complex step",
        kind="task",
        status=True,
    ),
    _f(
        "cartesian_gravity_terms",
        "Cartesian gravity terms Gx = J^-T G",
        "(6.99)",
        ("q",),
        ("Gx",),
        "Gx",
        "J^-T G of the numeric J and G",
        kind="task",
        status=True,
    ),
    _f(
        "cartesian_coriolis_coefficients",
        "Cartesian Coriolis coefficients Bx: J^T Vx = Bx [qd qd] + Cx [qd^2]",
        "(6.105)-(6.106)",
        ("q",),
        ("Bx",),
        "Bx",
        "J^T Vx probed with pairs of unit rates",
        kind="task",
        status=True,
    ),
    _f(
        "cartesian_centrifugal_coefficients",
        "Cartesian centrifugal coefficients Cx",
        "(6.105), (6.107)",
        ("q",),
        ("Cx",),
        "Cx",
        "J^T Vx probed with unit rates",
        kind="task",
        status=True,
    ),
    _f(
        "regressor",
        "regressor Y(q, qd, qdd), n x $cols: tau = Y pi, pi = (m, mx, my, mz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz) per link "
        "about "
        "its frame origin, then (fv, fc) per joint$drives",
        "(6.45)-(6.53) linear in pi, (6.112)",
        ("q", "qd", "qdd"),
        ("Y",),
        "regressor",
        "the numeric Newton-Euler probed with unit inertial parameters",
        kind="identification",
    ),
    _f(
        "base_regressor",
        "base regressor Yb(q, qd, qdd), n x $p: tau = Yb pb (the independent columns of Y)",
        "(6.45)-(6.53) linear in the base parameters",
        ("q", "qd", "qdd"),
        ("Yb",),
        "base_regressor",
        "the numeric regressor's base columns",
        kind="identification",
    ),
    _f(
        "base_parameters",
        "base parameters pb ($p) of the description: pb = beta pi",
        "tau = Yb pb",
        (),
        ("pb",),
        None,
        "beta times the numeric chain's inertial parameters",
        kind="identification",
    ),
)

#: name -> Function, in header order
FUNCTIONS: dict[str, Function] = {f.name: f for f in _ALL}
CARTESIAN: tuple[str, ...] = tuple(f.name for f in _ALL if f.kind == "task" and f.name != "jacobian")
IDENTIFICATION: tuple[str, ...] = tuple(f.name for f in _ALL if f.kind == "identification")
#: the per-frame functions, emitted as ``<family>_<frame identifier>``
FRAME_FUNCTIONS: tuple[str, ...] = tuple(f.name for f in _ALL if f.kind == "frame")


def function(name: str) -> Function:
    """The registry entry of an emitted function (a frame function's is its family's)."""
    return FUNCTIONS[family(name)[0]]


def frame_function(family_name: str, ident: str) -> str:
    """The emitted name of a frame function: ``frame_placement`` of frame ``lhand`` is
    ``frame_placement_lhand``."""
    return f"{family_name}_{ident}"


def family(name: str) -> tuple[str, str | None]:
    """(registry name, frame identifier or None) of an emitted function's name."""
    if name in FUNCTIONS:
        return name, None
    for fam in FRAME_FUNCTIONS:
        if name.startswith(fam + "_"):
            return fam, name[len(fam) + 1 :]
    raise KeyError(name)


#: the functions the C header also emits for n states in one call (``NAME_<name>_batch``): what
#: sampling-based MPC, learning and identification evaluate at thousands of states
BATCHED = (
    "inverse_dynamics",
    "mass_matrix",
    "forward_dynamics",
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
)

#: functions a floating base does not have: B and C (NV x NV(NV-1)/2 and NV x NV, their size
#: grows as n^3) and the identification family (the base body's parameters are not in it yet)
NOT_FLOATING = ("coriolis_coefficients", "centrifugal_coefficients", *IDENTIFICATION)


def names(has_task: bool, has_tool: bool = True, frames: tuple[str, ...] = (), floating: bool = False) -> list[str]:
    """The functions emitted for a robot, in header order: the frame functions of each
    operational frame (their identifiers ``frames``) after the joint-space ones; with a floating
    base the centroidal functions, without B, C and identification (:data:`NOT_FLOATING`)."""
    out = []
    for f in _ALL:
        if f.kind == "frame":
            if f.name == FRAME_FUNCTIONS[0]:
                out += [frame_function(fam, ident) for ident in frames for fam in FRAME_FUNCTIONS]
            continue
        if (
            (f.kind == "task" and not has_task)
            or (f.kind == "tool" and not has_tool)
            or (f.kind == "floating" and not floating)
        ):
            continue
        if floating and f.name in NOT_FLOATING:
            continue
        out.append(f.name)
    return out


def emitted_names(robot) -> list[str]:
    """The functions emitted for a loaded robot (:func:`names`), known before any derivation."""
    from ..kinematics.topology import Topology

    floating = robot.is_floating
    has_tool = (robot.tool is not None or Topology(robot.parents).is_serial) and not floating
    return names(robot.task is not None, has_tool, frame_identifiers(robot.frame_names), floating)


@dataclass(frozen=True)
class Bundle:
    """A bundle's function name and its members (emitted function names, in output order)."""

    name: str
    members: tuple[str, ...]


#: the name of the bundle emitted by default
DEFAULT_BUNDLE = "all_terms"


def default_bundle(known: Sequence[str]) -> Bundle | None:
    """``all_terms`` for a robot whose functions are ``known``: M and h (``dynamics_terms``: outputs
    M, h), G (``gravity_terms``: G), then each operational frame's Jacobian and drift
    (``frame_jacobian_X``, ``frame_drift_X``: outputs J_X, a_X), in the header's order; None when
    the robot has no ``dynamics_terms``."""
    if "dynamics_terms" not in known:
        return None
    frames = [m for m in known if family(m)[0] in ("frame_jacobian", "frame_drift")]
    return Bundle(DEFAULT_BUNDLE, ("dynamics_terms", *(["gravity_terms"] if "gravity_terms" in known else []), *frames))


def default_members(robot) -> tuple[str, ...]:
    """The members of a loaded robot's ``all_terms`` (:func:`default_bundle` of its emitted
    functions), for the references that take a function by name (``check.reference``,
    ``functions.closed_form``)."""
    return default_bundle(emitted_names(robot)).members


def closed_form(dyn, name: str) -> sp.MatrixBase | None:
    """The symbolic closed form function ``name`` emits, from its Dynamics attribute (entries in
    the order of its flat outputs); None where it has none (a numeric solve, or a quantity that
    is only symbolic for small robots)."""
    if name == DEFAULT_BUNDLE:  # its members' closed forms in output order
        parts = [closed_form(dyn, m) for m in default_members(dyn.robot)]
        return None if any(p is None for p in parts) else sp.Matrix([e for p in parts for e in p])
    fam, ident = family(name)
    if ident is not None:
        frame = dict(zip(frame_identifiers(dyn.frames), dyn.frames))[ident]
        return {
            "frame_placement": dyn.frame_placement,
            "frame_jacobian": dyn.frame_jacobian,
            "frame_drift": dyn.frame_drift,
        }[fam](frame)
    attr = FUNCTIONS[name].attribute
    if attr is None:
        return None
    if attr == "tau_wrench":
        from ..symbols import TIP_FORCE, TIP_MOMENT

        return dyn.tau_wrench(TIP_FORCE, TIP_MOMENT)
    if attr == "transforms[-1]":
        return dyn.transforms[-1]
    if attr in ("kinetic_energy", "potential_energy"):
        return sp.Matrix([getattr(dyn, attr)])
    if attr == "M,h":
        return sp.Matrix([*dyn.M, *(sp.Matrix(dyn.V) + sp.Matrix(dyn.G) + sp.Matrix(dyn.F))])
    if attr == "dtau":
        return sp.Matrix([*dyn.dtau_dq, *dyn.dtau_dqd])
    return getattr(dyn, attr)
