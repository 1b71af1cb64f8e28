"""Elementary homogeneous transforms (4×4 sympy matrices)."""

from __future__ import annotations

import sympy as sp

__all__ = [
    "rot_x",
    "rot_y",
    "rot_z",
    "trans",
    "dh_modified",
    "dh_standard",
    "dh_transform",
    "rotation",
    "position",
    "rpy",
    "origin",
    "align_z",
    "axis_rotation",
    "homogeneous",
]


def rot_x(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_y(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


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


def dh_transform(convention: str):
    """The link transform of a DH convention: :func:`dh_modified` for "modified_dh", :func:`dh_standard`
    for "standard_dh" (the one place the two are told apart; URDF rows are origins and axes)."""
    try:
        return {"modified_dh": dh_modified, "standard_dh": dh_standard}[convention]
    except KeyError:
        raise ValueError(f"{convention!r} has no DH transform") from None


def rotation(T: sp.MatrixBase) -> sp.Matrix:
    return sp.Matrix(T[:3, :3])


def position(T: sp.MatrixBase) -> sp.Matrix:
    return sp.Matrix(T[:3, 3])


def homogeneous(R: sp.MatrixBase, p=(0, 0, 0)) -> sp.Matrix:
    out = sp.eye(4)
    out[:3, :3] = R
    out[:3, 3] = sp.Matrix(p)
    return out


def rpy(roll, pitch, yaw) -> sp.Matrix:
    """URDF fixed-axis roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll) (4×4)."""
    return rot_z(yaw) * rot_y(pitch) * rot_x(roll)


def origin(xyz, rpy_angles) -> sp.Matrix:
    """URDF <origin xyz rpy>: translation, then the rotation (4×4)."""
    T = rpy(*rpy_angles)
    T[:3, 3] = sp.Matrix(xyz)
    return T


def _skew(v) -> sp.Matrix:
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def align_z(axis) -> sp.Matrix:
    """A rotation (4×4) taking Z onto the unit ``axis`` (Rodrigues' formula; exact for ±Z)."""
    a = sp.Matrix(axis)
    z = sp.Matrix([0, 0, 1])
    c = (z.T * a)[0]
    if a[0] == 0 and a[1] == 0 and c == 1:  # exactly Z (not merely a z component of 1)
        return sp.eye(4)
    if a[0] == 0 and a[1] == 0 and c == -1:
        return rot_x(sp.pi)
    v = z.cross(a)
    K = _skew(v)
    R = sp.eye(3) + K + K * K / (1 + c)
    return homogeneous(R.applyfunc(lambda e: sp.simplify(e) if e.is_number else e))


def axis_rotation(axis, angle) -> sp.Matrix:
    """Rotation (4×4) by ``angle`` about the unit ``axis`` (Rodrigues)."""
    K = _skew(sp.Matrix(axis))
    R = sp.eye(3) + sp.sin(angle) * K + (1 - sp.cos(angle)) * K * K
    return homogeneous(R)
