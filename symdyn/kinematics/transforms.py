"""Elementary homogeneous transforms (4×4 sympy matrices)."""

from __future__ import annotations

import sympy as sp

__all__ = ["rot_x", "rot_z", "trans", "dh_modified", "dh_standard", "rotation", "position", "inverse"]


def rot_x(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_z(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def trans(x: sp.Expr = 0, y: sp.Expr = 0, z: sp.Expr = 0) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def dh_modified(alpha, a, d, theta) -> sp.Matrix:
    """Craig (3.6): T = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)."""
    return rot_x(alpha) * trans(a, 0, 0) * rot_z(theta) * trans(0, 0, d)


def dh_standard(alpha, a, d, theta) -> sp.Matrix:
    """Standard DH: T = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)."""
    return rot_z(theta) * trans(0, 0, d) * trans(a, 0, 0) * rot_x(alpha)


def rotation(T: sp.MatrixBase) -> sp.Matrix:
    return sp.Matrix(T[:3, :3])


def position(T: sp.MatrixBase) -> sp.Matrix:
    return sp.Matrix(T[:3, 3])


def inverse(T: sp.MatrixBase) -> sp.Matrix:
    """Inverse of a rigid transform: [R^T, -R^T p]."""
    R, p = rotation(T), position(T)
    out = sp.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T * p
    return out
