"""The dynamic regressor: τ = Y(Θ, Θ̇, Θ̈) π, linear in the inertial and friction parameters.

Newton–Euler about the link-frame origins (rather than the centres of mass, 6.49–6.50) is
linear in each link's ten inertial parameters

    π_i = (m, mx, my, mz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz)_i

(the first moments m·P_C and the inertia tensor about the origin of the link frame {i},
tensor elements, in {i}):

    F_i = m v̇_i + ω̇_i × ms_i + ω_i × (ω_i × ms_i)                      (6.49 about the origin)
    N_i = J_i ω̇_i + ω_i × (J_i ω_i) + ms_i × v̇_i                      (6.50 about the origin)

so column k of Y is the torque with π = e_k (the probing of the joint-space split, now on
the parameters). The outward iteration (6.45–6.47, with gravity as ^0v̇_0 = −g) does not
depend on π and is shared by all columns; a unit parameter of link j only loads link j, so
its column is F_j, N_j passed inward unchanged except for the change of frame (6.51–6.52):
f ← R f, n ← R n + P × (R f); τ_i = n·Ẑ (revolute) or f·Ẑ (prismatic) for i ≤ j, 0 beyond.
Friction adds the columns Θ̇_i and sgn(Θ̇_i) for fv_i, fc_i (6.110–6.112).

Drive-train terms add columns after these 12n, in joint order, only for the joints that have
them (:func:`drive_columns`): Ia_i (armature, column Θ̈_i e_i) for a joint with an armature,
and fcn_i for a joint with ``coulomb_negative``, whose Coulomb friction is then
fc_i [Θ̇_i > 0] − fcn_i [Θ̇_i < 0]: its fc_i column becomes [Θ̇_i > 0] = ½(sgn + sgn²) and the
fcn_i column is −[Θ̇_i < 0] = ½(sgn − sgn²).

The recursion runs in the joint frames {i'}: with (R_p, P_p) = ^{i'}T_i (the constant
"post" offset), a parameter set given in {i} becomes m' = m, ms' = R_p ms + m P_p and
J' = R_p J R_pᵀ + m (P_pᵀP_p 1 − P_p P_pᵀ) + 2 (P_p · R_p ms) 1 − (P_p (R_p ms)ᵀ + (R_p ms) P_pᵀ)
(the parallel-axis theorem, 6.25, for a first moment that is not zero), linear in π.
"""

from __future__ import annotations

from typing import Sequence

import sympy as sp

from ..kinematics.frames import Chain
from ..kinematics.transforms import position, rotation
from .customized import link_wrench, outward
from .inertials import shifted_inertia
from .newton_euler import cross
from .temporaries import Temporaries

__all__ = ["PARAMETER_NAMES", "parameter_symbols", "regressor_columns", "link_parameters", "drive_columns"]

#: the ten inertial parameters of a link, in column order
PARAMETER_NAMES = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Ixz", "Iyy", "Iyz", "Izz")
_TENSOR = {"Ixx": (0, 0), "Ixy": (0, 1), "Ixz": (0, 2), "Iyy": (1, 1), "Iyz": (1, 2), "Izz": (2, 2)}


def drive_columns(robot) -> tuple[tuple[str, int], ...]:
    """The drive-train parameters beyond the 12n, in order: ("Ia", i) for each joint i (0-based)
    whose armature is not zero, ("fcn", i) for each joint that gives ``coulomb_negative``."""
    out = []
    for i, link in enumerate(robot.links):
        if sp.sympify(link.armature) != 0:
            out.append(("Ia", i))
        if link.friction.coulomb_negative is not None:
            out.append(("fcn", i))
    return tuple(out)


def parameter_symbols(n: int, drives: Sequence[tuple[str, int]] = ()) -> tuple[sp.Symbol, ...]:
    """π: m1, mx1, …, Izz1, m2, …, Izz_n, then fv1, fc1, …, fv_n, fc_n (12n symbols), then the
    drive-train parameters Ia_i, fcn_i of :func:`drive_columns`.

    Plain (assumption-free) symbols, so that they never coincide with a description's
    parameters of the same name."""
    inertial = [sp.Symbol(f"{name}{i + 1}") for i in range(n) for name in PARAMETER_NAMES]
    friction = [sp.Symbol(f"{kind}{i + 1}") for i in range(n) for kind in ("fv", "fc")]
    return tuple(inertial + friction + [sp.Symbol(f"{kind}{i + 1}") for kind, i in drives])


def _unit(name: str) -> tuple[sp.Expr, sp.Matrix, sp.Matrix]:
    """(m, ms, J) in {i} for π = e_name."""
    m, ms, J = sp.S.Zero, sp.zeros(3, 1), sp.zeros(3, 3)
    if name == "m":
        m = sp.S.One
    elif name in ("mx", "my", "mz"):
        ms[("mx", "my", "mz").index(name)] = 1
    else:
        r, c = _TENSOR[name]
        J[r, c] = J[c, r] = 1
    return m, ms, J


def _to_joint_frame(post: sp.MatrixBase, m, ms: sp.Matrix, J: sp.Matrix) -> tuple[sp.Expr, sp.Matrix, sp.Matrix]:
    """(m, ms, J) about the origin of {i} in {i} → about the origin of {i'} in {i'}."""
    R, P = rotation(post), position(post)
    Rms = R * ms
    return m, Rms + m * P, shifted_inertia(R * J * R.T, m, P, Rms)


def regressor_columns(
    chain: Chain,
    qd: Sequence[sp.Expr],
    qdd: Sequence[sp.Expr],
    pool: Temporaries,
    drives: Sequence[tuple[str, int]] = (),
) -> sp.Matrix:
    """Y (n × (12n + drive columns)) over the pool's temporaries, with gravity (^0v̇_0 = −g),
    friction and drive-train columns."""
    n = chain.dof
    links = outward(chain, qd, qdd, pool, gravity=True)  # ω, ω̇, v̇, U of each link (independent of π)
    steps = [f.pose() for f in chain.frames]  # each link in its parent's frame
    Y = sp.zeros(n, 12 * n + len(drives))
    for j, frame in enumerate(chain.frames):
        for k, name in enumerate(PARAMETER_NAMES):
            m, ms, J = _to_joint_frame(frame.post, *_unit(name))
            # link j's force and moment about the origin of {j'} (6.49-6.50 about the origin)
            f, nn = link_wrench(links[j], m, ms, J, pool)
            col = 10 * j + k
            Y[j, col] = nn[2] if frame.revolute else f[2]
            k = j
            for i in reversed(chain.topology.ancestors(j)):  # inward to each ancestor: change of frame only (6.51-6.52)
                R, P = steps[k]
                f = pool.vector(R * f)
                nn = pool.vector(R * nn + cross(P, f))
                Y[i, col] = nn[2] if chain.frames[i].revolute else f[2]
                k = i
    split = {i for kind, i in drives if kind == "fcn"}
    for i in range(n):  # friction (6.112): fv_i qd_i + fc_i sgn(qd_i)
        s = sp.sign(qd[i])
        Y[i, 10 * n + 2 * i] = qd[i]
        Y[i, 10 * n + 2 * i + 1] = (s + s**2) / 2 if i in split else s  # [qd > 0] with an fcn_i
    for c, (kind, i) in enumerate(drives, start=12 * n):
        s = sp.sign(qd[i])
        Y[i, c] = qdd[i] if kind == "Ia" else (s - s**2) / 2  # armature q̈_i; −[qd < 0]
    return Y


def link_parameters(robot, values) -> tuple[sp.Expr, ...]:
    """π of a description (12n values and the drive-train ones, expressions over its
    non-constant parameters): the mass, first moments m·P_C and inertia tensor about the
    link-frame origin (6.25) of each link in its own frame {i}, then the viscous and Coulomb
    friction coefficients, then the armatures and negative Coulomb levels of
    :func:`drive_columns`."""
    out: list[sp.Expr] = []
    sub = (lambda e: sp.sympify(e).xreplace(values)) if values else sp.sympify
    for link in robot.links:
        m = sub(link.mass)
        c = sp.Matrix([sub(x) for x in link.com])
        Ic = sp.Matrix(link.inertia).applyfunc(sub)
        Jo = shifted_inertia(Ic, m, c, sp.zeros(3, 1))  # about the origin of {i} (6.25)
        out += [m, m * c[0], m * c[1], m * c[2]] + [Jo[r, cc] for r, cc in (_TENSOR[nm] for nm in PARAMETER_NAMES[4:])]
    for link in robot.links:
        out += [sub(link.friction.viscous), sub(link.friction.coulomb)]
    for kind, i in drive_columns(robot):
        link = robot.links[i]
        out.append(sub(link.armature) if kind == "Ia" else sub(link.friction.coulomb_negative))
    return tuple(sp.expand(e) for e in out)
