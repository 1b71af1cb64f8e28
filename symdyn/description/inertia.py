"""Inertia tensors of rigid bodies (Craig, *Introduction to Robotics*, section 6.3).

Every tensor here is the 3x3 inertia TENSOR matrix of (6.16): the diagonal holds
the moments ``Ixx, Iyy, Izz`` of (6.17) and the off-diagonal element ``[0, 1]`` is
``-Pxy`` where ``Pxy = ∫ x y ρ dv`` is Craig's product of inertia (6.17); likewise
``[0, 2] = -Pxz`` and ``[1, 2] = -Pyz``.  The description schema stores the tensor
elements ``ixy, ixz, iyz`` (URDF/Pinocchio convention), so ``ixy = -Pxy``.

All functions are pure, accept sympy expressions or numbers and return a
``sympy.ImmutableMatrix`` (3x3) or plain scalars.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np
import sympy as sp

__all__ = [
    "tensor",
    "point",
    "box",
    "cylinder",
    "rod",
    "sphere",
    "parallel_axis",
    "to_com",
    "rotate",
    "principal_moments",
    "PhysicalCheck",
    "check_physical",
]

Scalar = Union[sp.Expr, int, float]
#: a 3-vector: sequence of three scalars or a 3x1 / 1x3 matrix
Vector = Union[Sequence[Scalar], sp.MatrixBase]
#: a 3x3 matrix: sympy matrix, nested sequence or numpy array
Matrix3 = Any

_AXES = {"x": 0, "y": 1, "z": 2}


def _m3(a: Matrix3) -> sp.ImmutableMatrix:
    m = sp.ImmutableMatrix(a)
    if m.shape != (3, 3):
        raise ValueError(f"expected a 3x3 matrix, got shape {m.shape}")
    return m


def _v3(p: Vector) -> sp.ImmutableMatrix:
    v = sp.ImmutableMatrix(p)
    if len(v) != 3:
        raise ValueError(f"expected a 3-vector, got {len(v)} elements")
    return v.reshape(3, 1)


def _axis(axis: str) -> int:
    try:
        return _AXES[axis]
    except (KeyError, TypeError):
        raise ValueError(f"axis must be 'x', 'y' or 'z', got {axis!r}") from None


def _axial(m: Scalar, axial: Scalar, transverse: Scalar, axis: str) -> sp.ImmutableMatrix:
    d = [sp.sympify(transverse)] * 3
    d[_axis(axis)] = sp.sympify(axial)
    return sp.ImmutableMatrix(sp.diag(*d))


def tensor(
    ixx: Scalar, iyy: Scalar, izz: Scalar, ixy: Scalar = 0, ixz: Scalar = 0, iyz: Scalar = 0
) -> sp.ImmutableMatrix:
    """Symmetric inertia tensor (6.16) from the schema's TENSOR elements.

    ``ixy, ixz, iyz`` are the off-diagonal tensor elements, i.e. the negated
    products of inertia of (6.17): ``ixy = -Pxy``.
    """
    ixx, iyy, izz, ixy, ixz, iyz = map(sp.sympify, (ixx, iyy, izz, ixy, ixz, iyz))
    return sp.ImmutableMatrix([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def point() -> sp.ImmutableMatrix:
    """Tensor of a point mass about itself: zero."""
    return sp.ImmutableMatrix(sp.zeros(3, 3))


def box(m: Scalar, x: Scalar, y: Scalar, z: Scalar) -> sp.ImmutableMatrix:
    """Uniform box about its centre of mass, edges ``x, y, z`` along the frame axes (6.28).

    ``diag(m(y²+z²)/12, m(x²+z²)/12, m(x²+y²)/12)``.
    """
    m, x, y, z = map(sp.sympify, (m, x, y, z))
    return tensor(m * (y**2 + z**2) / 12, m * (x**2 + z**2) / 12, m * (x**2 + y**2) / 12)


def cylinder(m: Scalar, radius: Scalar, length: Scalar, axis: str = "z") -> sp.ImmutableMatrix:
    """Solid uniform cylinder about its centre of mass (Exercise 6.1).

    Symmetry axis along ``axis`` ("x", "y" or "z"): axial moment ``m r²/2``,
    transverse moments ``m(3r² + L²)/12``, no products (symmetry, fact 1 of 6.3).
    """
    m, r, L = map(sp.sympify, (m, radius, length))
    return _axial(m, m * r**2 / 2, m * (3 * r**2 + L**2) / 12, axis)


def rod(m: Scalar, length: Scalar, axis: str = "z") -> sp.ImmutableMatrix:
    """Thin uniform rod about its centre of mass: transverse ``m L²/12``, axial 0.

    The ``radius -> 0`` limit of :func:`cylinder`.
    """
    m, L = map(sp.sympify, (m, length))
    return _axial(m, 0, m * L**2 / 12, axis)


def sphere(m: Scalar, radius: Scalar) -> sp.ImmutableMatrix:
    """Solid uniform sphere about its centre: ``(2/5) m r² I3``."""
    m, r = map(sp.sympify, (m, radius))
    return sp.ImmutableMatrix(sp.Rational(2, 5) * m * r**2 * sp.eye(3))


def _shift(m: Scalar, p: Vector) -> sp.ImmutableMatrix:
    v = _v3(p)
    return sp.ImmutableMatrix(sp.sympify(m) * ((v.T * v)[0, 0] * sp.eye(3) - v * v.T))


def parallel_axis(I_c: Matrix3, m: Scalar, p: Vector) -> sp.ImmutableMatrix:
    """Parallel-axis theorem (6.25)/(6.26): ``{A}I = {C}I + m (PcᵀPc I3 − Pc Pcᵀ)``.

    ``I_c`` is the tensor about the centre of mass in frame {C}; {A} has the same
    orientation and ``p = Pc`` locates the centre of mass relative to {A} (in {A}).
    Off-diagonal: ``{A}I[0,1] = {C}I[0,1] − m xc yc`` (the second line of (6.25)
    read for tensor elements; for the products of (6.17) ``{A}Pxy = {C}Pxy + m xc yc``).
    """
    return sp.ImmutableMatrix(_m3(I_c) + _shift(m, p))


def to_com(I_a: Matrix3, m: Scalar, p: Vector) -> sp.ImmutableMatrix:
    """Inverse of :func:`parallel_axis` (6.26): ``{C}I = {A}I − m (PcᵀPc I3 − Pc Pcᵀ)``.

    ``p`` locates the centre of mass relative to the frame {A} of ``I_a``.
    """
    return sp.ImmutableMatrix(_m3(I_a) - _shift(m, p))


def rotate(I: Matrix3, R: Matrix3) -> sp.ImmutableMatrix:
    """Re-express tensor ``I`` in a rotated frame: ``{B}I = R {A}I Rᵀ``.

    ``I`` is expressed in frame {A}; ``R = {B}_{A}R`` is the rotation matrix whose
    columns are the unit axes of {A} written in {B} (it maps {A}-coordinates of a
    vector to {B}-coordinates, ``{B}v = R {A}v``).  Both frames share the origin,
    so the trace is preserved (fact 3 of section 6.3) as are the eigenvalues.
    """
    Rm = _m3(R)
    return sp.ImmutableMatrix(Rm * _m3(I) * Rm.T)


def _numeric(I: Matrix3) -> np.ndarray:
    m = _m3(I)
    try:
        a = np.array([[float(sp.sympify(e)) for e in row] for row in m.tolist()])
    except (TypeError, ValueError):
        raise ValueError("inertia tensor is not numeric") from None
    if not np.all(np.isfinite(a)):
        raise ValueError("inertia tensor has non-finite elements")
    if not np.allclose(a, a.T, rtol=1e-9, atol=1e-12 * max(1.0, float(np.abs(a).max()))):
        raise ValueError("inertia tensor is not symmetric")
    return a


def principal_moments(I: Matrix3) -> tuple[float, float, float]:
    """Principal moments (fact 4 of section 6.3): eigenvalues of a numeric tensor, ascending.

    Raises ``ValueError`` if the tensor has symbolic elements or is not symmetric.
    """
    w = np.linalg.eigvalsh(_numeric(I))
    return (float(w[0]), float(w[1]), float(w[2]))


@dataclass(frozen=True)
class PhysicalCheck:
    """Result of :func:`check_physical`.

    Attributes:
        principal: principal moments, ascending.
        psd: all principal moments ≥ −tol·scale (positive semidefinite, fact 2 of 6.3).
        triangle: each principal moment ≤ the sum of the other two (+ tol·scale).
    """

    principal: tuple[float, float, float]
    psd: bool
    triangle: bool

    @property
    def ok(self) -> bool:
        """Both conditions hold: the tensor can belong to a real body."""
        return self.psd and self.triangle


#: principal moments below this (kg m², a 1 g body of 0.03 mm radius) are rounding noise
NEGLIGIBLE_INERTIA = 1e-18


def check_physical(I: Matrix3, tol: float = 1e-9) -> PhysicalCheck:
    """Check that a numeric tensor can belong to a physical body.

    Principal moments may fall short by ``tol`` times the largest absolute one (1 if all are
    zero), or by :data:`NEGLIGIBLE_INERTIA`.
    Raises ``ValueError`` for a non-numeric tensor (see :func:`principal_moments`).
    """
    p = principal_moments(I)
    eps = max(tol * (max(abs(x) for x in p) or 1.0), NEGLIGIBLE_INERTIA)
    psd = all(x >= -eps for x in p)
    triangle = all(p[i] <= p[(i + 1) % 3] + p[(i + 2) % 3] + eps for i in range(3))
    return PhysicalCheck(principal=p, psd=psd, triangle=triangle)
