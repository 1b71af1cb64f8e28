"""The Lagrangian formulation (6.69–6.77) evaluated numerically, as a second independent path.

M(Θ) = Σ m_i J_viᵀ J_vi + J_ωiᵀ (⁰R_i I_i ⁰R_iᵀ) J_ωi from the geometric Jacobians of the
centres of mass (link frames straight from the DH rows or URDF origins), so that
k = ½ Θ̇ᵀ M Θ̇ (6.71); u = −Σ m_i gᵀ ⁰P_Ci (6.73). The derivatives the Euler–Lagrange
equations need, ∂M/∂Θ and ∂u/∂Θ, are taken by the complex step (exact to rounding):
f'(x) = Im f(x + ih)/h. Then, with the Christoffel symbols Γ_ijk,

    τ_k = Σ_j M_kj Θ̈_j + Σ_ij Γ_ijk Θ̇_i Θ̇_j + ∂u/∂Θ_k + F_k            (6.76–6.77, 6.114)

Used where the symbolic Lagrange derivation is too slow (above 3 dof).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .numeric_ne import NumericChain

__all__ = ["mass_matrix", "potential_energy", "christoffel", "inverse_dynamics", "gravity_terms", "velocity_terms"]

_H = 1e-30


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]], dtype=complex)


def _rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], dtype=complex)


def _tr(x, y, z):
    t = np.eye(4, dtype=complex)
    t[:3, 3] = (x, y, z)
    return t


def _rot(axis, angle):
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]], dtype=complex)
    t = np.eye(4, dtype=complex)
    t[:3, :3] = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    return t


def _origin(xyz, rpy):
    r, p, y = rpy
    t = _rot((0, 0, 1), y) @ _rot((0, 1, 0), p) @ _rot((1, 0, 0), r)
    t[:3, 3] = xyz
    return t


def _frames(chain: NumericChain, q):
    """(link frames ⁰T_i, joint axes in {0}, a point on each axis) for complex q, each link
    placed from its parent's link frame."""
    frames, axes, points = [], [], []
    for i, lk in enumerate(chain.links):
        par = chain.parent(i)
        T = np.eye(4, dtype=complex) if par < 0 else frames[par]
        rev = lk.joint == "revolute"
        if chain.convention == "urdf":
            T = T @ _origin(lk.xyz, lk.rpy)
            a = np.array(lk.axis)
            axes.append(T[:3, :3] @ a)
            points.append(T[:3, 3].copy())
            T = T @ (_rot(a, q[i]) if rev else _tr(*(a * q[i])))
        elif chain.convention == "modified_dh":
            T = (
                T
                @ _rz(lk.gamma)
                @ _tr(0, 0, lk.b)
                @ _rx(lk.alpha)
                @ _tr(lk.a, 0, 0)
                @ _rz(lk.theta + (q[i] if rev else 0))
                @ _tr(0, 0, lk.d + (0 if rev else q[i]))
            )
            axes.append(T[:3, 2].copy())
            points.append(T[:3, 3].copy())
        else:  # standard DH: joint i moves about z_{i-1}
            axes.append(T[:3, 2].copy())
            points.append(T[:3, 3].copy())
            T = (
                T
                @ _rz(lk.theta + (q[i] if rev else 0))
                @ _tr(0, 0, lk.d + (0 if rev else q[i]))
                @ _tr(lk.a, 0, 0)
                @ _rx(lk.alpha)
            )
        frames.append(T)
    return frames, axes, points


def mass_matrix(chain: NumericChain, q) -> np.ndarray:
    """M(Θ) (n×n) as the quadratic form of the kinetic energy (6.69–6.71); complex q allowed.
    Mimic joints: the links' M_b at q_b = G q + o, then Gᵀ M_b G."""
    q = chain.expand(np.asarray(q, dtype=complex))
    n = len(chain.links)
    frames, axes, points = _frames(chain, q)
    M = np.zeros((n, n), dtype=complex)
    for i, (lk, T) in enumerate(zip(chain.links, frames)):
        R = T[:3, :3]
        pc = R @ lk.com + T[:3, 3]
        Jv = np.zeros((3, n), dtype=complex)
        Jw = np.zeros((3, n), dtype=complex)
        for j in chain.topology.support(i):
            if chain.links[j].joint == "revolute":
                Jv[:, j] = np.cross(axes[j], pc - points[j])
                Jw[:, j] = axes[j]
            else:
                Jv[:, j] = axes[j]
        M += lk.mass * Jv.T @ Jv + Jw.T @ (R @ lk.inertia @ R.T) @ Jw
    M = M + np.diag([lk.armature for lk in chain.links])  # k += ½ armature q̇² per drive
    return M if chain.coupling is None else chain.G.T @ M @ chain.G


def potential_energy(chain: NumericChain, q) -> complex:
    """u(Θ) = −Σ m_i ⁰gᵀ ⁰P_Ci (6.73); complex q allowed."""
    q = chain.expand(np.asarray(q, dtype=complex))
    frames, _, _ = _frames(chain, q)
    return -sum(lk.mass * chain.gravity @ (T[:3, :3] @ lk.com + T[:3, 3]) for lk, T in zip(chain.links, frames))


def _dM(chain, q):
    n = len(q)
    out = []
    for k in range(n):
        dq = np.array(q, dtype=complex)
        dq[k] += 1j * _H
        out.append(mass_matrix(chain, dq).imag / _H)
    return out  # out[k] = ∂M/∂q_k


def christoffel(chain: NumericChain, q) -> np.ndarray:
    """Γ[i, j, k] = ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k)."""
    dM = _dM(chain, q)
    n = len(q)
    G = np.zeros((n, n, n))
    for i in range(n):
        for j in range(n):
            for k in range(n):
                G[i, j, k] = 0.5 * (dM[i][k, j] + dM[j][k, i] - dM[k][i, j])
    return G


def gravity_terms(chain: NumericChain, q) -> np.ndarray:
    """G = ∂u/∂Θ (complex step)."""
    n = len(q)
    out = np.zeros(n)
    for k in range(n):
        dq = np.array(q, dtype=complex)
        dq[k] += 1j * _H
        out[k] = potential_energy(chain, dq).imag / _H
    return out


def velocity_terms(chain: NumericChain, q, qd) -> np.ndarray:
    """V_k = Σ_ij Γ_ijk q̇_i q̇_j."""
    qd = np.asarray(qd, dtype=float)
    return np.einsum("ijk,i,j->k", christoffel(chain, q), qd, qd)


def inverse_dynamics(chain: NumericChain, q, qd, qdd, *, friction: bool = True) -> np.ndarray:
    """τ by the Euler–Lagrange equations (6.77), plus friction (6.114)."""
    q, qd, qdd = (np.asarray(x, dtype=float) for x in (q, qd, qdd))
    tau = mass_matrix(chain, q).real @ qdd + velocity_terms(chain, q, qd) + gravity_terms(chain, q)
    if friction:
        from .numeric_ne import friction_terms

        tau = tau + friction_terms(chain, qd)  # (6.110)-(6.112); a mimic joint's through Gᵀ
    return tau


def _tool(chain: NumericChain):
    if chain.tool is None:
        return np.eye(4, dtype=complex)
    if chain.convention == "urdf":
        return _origin(chain.tool[:3], chain.tool[3:])
    alpha, a, d, theta = chain.tool
    if chain.convention == "modified_dh":
        return _rx(alpha) @ _tr(a, 0, 0) @ _rz(theta) @ _tr(0, 0, d)
    return _rz(theta) @ _tr(0, 0, d) @ _tr(a, 0, 0) @ _rx(alpha)


def jacobian(chain: NumericChain, q, frame: str = "tool") -> np.ndarray:
    """6×n geometric Jacobian of the tool origin (rows v then ω) in {0} or the tool frame; complex q allowed."""
    q = np.asarray(q, dtype=complex)
    if chain.coupling is not None:  # mimic joints: J_links G
        return jacobian(dataclasses.replace(chain, coupling=None), chain.expand(q), frame) @ chain.G
    frames, axes, points = _frames(chain, q)
    T = frames[-1] @ _tool(chain)
    p = T[:3, 3]
    n = len(chain.links)
    J = np.zeros((6, n), dtype=complex)
    for j in chain.topology.support(n - 1):
        lk = chain.links[j]
        if lk.joint == "revolute":
            J[:3, j] = np.cross(axes[j], p - points[j])
            J[3:, j] = axes[j]
        else:
            J[:3, j] = axes[j]
    if frame == "tool":
        R = T[:3, :3]
        J = np.vstack([R.T @ J[:3], R.T @ J[3:]])
    return J


def jacobian_dot_qd(chain: NumericChain, q, qd, frame: str = "tool") -> np.ndarray:
    """J̇ q̇ = (d/dt J(q + t q̇)) q̇ by the complex step (exact to rounding), 6-vector."""
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    dJ = jacobian(chain, q + 1j * _H * qd, frame).imag / _H
    return dJ @ qd


def frame_placement(chain: NumericChain, q, link: int, placement) -> np.ndarray:
    """⁰T of a frame fixed to ``link`` (0-based) at ``placement`` (4×4) in its link frame {link}."""
    frames, _, _ = _frames(chain, chain.expand(np.asarray(q, dtype=complex)))
    return frames[link] @ np.asarray(placement, dtype=complex)


def frame_jacobian(chain: NumericChain, q, link: int, placement) -> np.ndarray:
    """6×n Jacobian of a frame's origin, rows [v; ω] in the base's axes (Pinocchio's
    LOCAL_WORLD_ALIGNED): the joints that support ``link``, each from its axis in {0};
    complex q allowed."""
    q = np.asarray(q, dtype=complex)
    if chain.coupling is not None:  # mimic joints: J_links G
        return frame_jacobian(dataclasses.replace(chain, coupling=None), chain.expand(q), link, placement) @ chain.G
    frames, axes, points = _frames(chain, q)
    p = (frames[link] @ np.asarray(placement, dtype=complex))[:3, 3]
    J = np.zeros((6, len(chain.links)), dtype=complex)
    for j in chain.topology.support(link):
        if chain.links[j].joint == "revolute":
            J[:3, j] = np.cross(axes[j], p - points[j])
            J[3:, j] = axes[j]
        else:
            J[:3, j] = axes[j]
    return J


def frame_drift(chain: NumericChain, q, qd, link: int, placement) -> np.ndarray:
    """J̇ q̇ of :func:`frame_jacobian` by the complex step: the classical acceleration of the
    frame's origin and its angular acceleration at q̈ = 0, in the base's axes (6,)."""
    q = np.asarray(q, dtype=float)
    qd = np.asarray(qd, dtype=float)
    dJ = frame_jacobian(chain, q + 1j * _H * qd, link, placement).imag / _H
    return dJ @ qd
