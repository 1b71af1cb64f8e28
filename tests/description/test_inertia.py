"""Tests of symdyn.description.inertia against Craig, section 6.3.

The independent path is direct integration of (6.17) with sympy, assembled into
the tensor (6.16) (off-diagonal = minus the product of inertia).
"""

import numpy as np
import pytest
import sympy as sp

from symdyn.description import inertia as inr

m, w, l, h, r, L = sp.symbols("m w l h r L", positive=True)
x, y, z = sp.symbols("x y z", real=True)
s, th, ph, a = sp.symbols("s theta phi a", real=True)
Z3 = sp.zeros(3, 3)


def same(A, B):
    return (sp.Matrix(A) - sp.Matrix(B)).applyfunc(sp.simplify) == Z3


def integrated_tensor(pos, density, limits):
    """(6.17) integrated over ``limits`` (innermost first), assembled as (6.16).

    ``pos`` is the position [x, y, z] of the element, ``density`` is ρ times the
    Jacobian of the coordinates.
    """
    px, py, pz = pos

    def integral(f):
        f = sp.expand(f * density)
        return sp.simplify(sp.integrate(f, *limits) if limits else f)

    Ixx, Iyy, Izz = (integral(py**2 + pz**2), integral(px**2 + pz**2), integral(px**2 + py**2))
    Pxy, Pxz, Pyz = integral(px * py), integral(px * pz), integral(py * pz)
    return sp.Matrix([[Ixx, -Pxy, -Pxz], [-Pxy, Iyy, -Pyz], [-Pxz, -Pyz, Izz]])


# (6.24) and (6.28) as printed (omega written w)
EQ_6_24 = sp.Matrix(
    [
        [m / 3 * (l**2 + h**2), -m / 4 * w * l, -m / 4 * h * w],
        [-m / 4 * w * l, m / 3 * (w**2 + h**2), -m / 4 * h * l],
        [-m / 4 * h * w, -m / 4 * h * l, m / 3 * (l**2 + w**2)],
    ]
)
EQ_6_28 = sp.diag(m / 12 * (h**2 + l**2), m / 12 * (w**2 + h**2), m / 12 * (l**2 + w**2))
PC = [w / 2, l / 2, h / 2]


# ---------------------------------------------------------------- Example 6.1 / 6.2


def test_example_6_1_by_integration():
    I_int = integrated_tensor([x, y, z], m / (w * l * h), [(x, 0, w), (y, 0, l), (z, 0, h)])
    assert same(I_int, EQ_6_24)
    assert same(I_int, inr.parallel_axis(inr.box(m, w, l, h), m, PC))


def test_example_6_2():
    assert same(inr.box(m, w, l, h), EQ_6_28)
    assert same(inr.to_com(EQ_6_24, m, PC), EQ_6_28)
    # (6.27) elementwise
    C = inr.to_com(EQ_6_24, m, PC)
    assert sp.simplify(C[2, 2] - m / 12 * (w**2 + l**2)) == 0
    assert sp.simplify(C[0, 1]) == 0


def test_parallel_axis_6_25_elements():
    Ic = inr.tensor(*sp.symbols("ixx iyy izz ixy ixz iyz", real=True))
    xc, yc, zc = sp.symbols("x_c y_c z_c", real=True)
    A = inr.parallel_axis(Ic, m, sp.Matrix([xc, yc, zc]))
    assert sp.simplify(A[2, 2] - (Ic[2, 2] + m * (xc**2 + yc**2))) == 0
    # (6.25) second line holds for the TENSOR elements (as (6.26) does); for Craig's
    # products (6.17) it reads ^A P_xy = ^C P_xy + m xc yc, as Examples 6.1/6.2 confirm.
    assert sp.simplify(A[0, 1] - (Ic[0, 1] - m * xc * yc)) == 0
    assert sp.simplify(-EQ_6_24[0, 1] - (0 + m * PC[0] * PC[1])) == 0
    assert A == A.T


# ---------------------------------------------------------------- Exercise 6.1 and other shapes

# element position in cylindrical coordinates (s, theta, a), a along the symmetry axis
CYL_POS = {
    "x": [a, s * sp.cos(th), s * sp.sin(th)],
    "y": [s * sp.sin(th), a, s * sp.cos(th)],
    "z": [s * sp.cos(th), s * sp.sin(th), a],
}
CYL_LIMITS = [(a, -L / 2, L / 2), (s, 0, r), (th, 0, 2 * sp.pi)]


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_exercise_6_1_cylinder_by_integration(axis):
    I_int = integrated_tensor(CYL_POS[axis], m / (sp.pi * r**2 * L) * s, CYL_LIMITS)
    assert same(I_int, inr.cylinder(m, r, L, axis))


@pytest.mark.parametrize(
    "axis, R",
    [
        ("x", sp.Matrix([[0, 0, 1], [0, 1, 0], [-1, 0, 0]])),  # Ry(90°): z axis -> x axis
        ("y", sp.Matrix([[1, 0, 0], [0, 0, -1], [0, 1, 0]])),  # Rx(90°): z axis -> -y axis
    ],
)
def test_cylinder_axes_by_rotation(axis, R):
    assert same(inr.rotate(inr.cylinder(m, r, L, "z"), R), inr.cylinder(m, r, L, axis))
    assert same(inr.rotate(inr.rod(m, L, "z"), R), inr.rod(m, L, axis))


def test_sphere_by_integration():
    pos = [s * sp.sin(ph) * sp.cos(th), s * sp.sin(ph) * sp.sin(th), s * sp.cos(ph)]
    density = m / (sp.Rational(4, 3) * sp.pi * r**3) * s**2 * sp.sin(ph)
    I_int = integrated_tensor(pos, density, [(s, 0, r), (th, 0, 2 * sp.pi), (ph, 0, sp.pi)])
    assert same(I_int, inr.sphere(m, r))


@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_rod_by_integration_and_as_thin_cylinder(axis):
    pos = [0, 0, 0]
    pos["xyz".index(axis)] = a
    I_int = integrated_tensor(pos, m / L, [(a, -L / 2, L / 2)])
    assert same(I_int, inr.rod(m, L, axis))
    assert same(sp.Matrix(inr.cylinder(m, r, L, axis)).limit(r, 0), inr.rod(m, L, axis))


def test_point_tensor_and_point_mass_parallel_axis():
    assert inr.point() == Z3
    xc, yc, zc = sp.symbols("x_c y_c z_c", real=True)
    A = inr.parallel_axis(inr.point(), m, [xc, yc, zc])
    direct = integrated_tensor([xc, yc, zc], m, [])  # point mass: "integral" is the value
    assert same(A, direct)


def test_tensor_schema_convention():
    T = inr.tensor(1, 2, 3, ixy=4, ixz=5, iyz=6)
    assert isinstance(T, sp.ImmutableMatrix)
    assert T == sp.Matrix([[1, 4, 5], [4, 2, 6], [5, 6, 3]])
    # Example 6.1: Pxy = m w l / 4 so the schema stores ixy = -m w l / 4
    assert sp.simplify(EQ_6_24[0, 1] - (-m * w * l / 4)) == 0


def test_returns_immutable_matrices():
    for M in (
        inr.point(),
        inr.box(1, 2, 3, 4),
        inr.cylinder(1, 2, 3),
        inr.rod(1, 2),
        inr.sphere(1, 2),
        inr.parallel_axis(inr.point(), 1, [1, 2, 3]),
        inr.to_com(inr.point(), 1, [1, 2, 3]),
        inr.rotate(inr.point(), sp.eye(3)),
    ):
        assert isinstance(M, sp.ImmutableMatrix) and M.shape == (3, 3)


def test_bad_arguments():
    with pytest.raises(ValueError):
        inr.cylinder(m, r, L, axis="w")
    with pytest.raises(ValueError):
        inr.rod(m, L, axis="")
    with pytest.raises(ValueError):
        inr.parallel_axis(inr.point(), m, [1, 2])
    with pytest.raises(ValueError):
        inr.rotate(inr.point(), sp.eye(2))


# ---------------------------------------------------------------- invariants


def test_parallel_axis_to_com_roundtrip():
    Ic = inr.tensor(*sp.symbols("ixx iyy izz ixy ixz iyz", real=True))
    p = sp.symbols("p1:4", real=True)
    assert same(inr.to_com(inr.parallel_axis(Ic, m, p), m, p), Ic)
    assert same(inr.parallel_axis(inr.to_com(Ic, m, p), m, p), Ic)


def test_rotate_preserves_trace_symbolic():
    q = sp.Symbol("q", real=True)
    c, sn = sp.cos(q), sp.sin(q)
    Rz = sp.Matrix([[c, -sn, 0], [sn, c, 0], [0, 0, 1]])
    Rx = sp.Matrix([[1, 0, 0], [0, c, -sn], [0, sn, c]])
    I = EQ_6_24
    for R in (Rz, Rx, Rz * Rx):
        assert sp.simplify(inr.rotate(I, R).trace() - I.trace()) == 0


def _random_rotation(seed):
    Q, R = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    if np.linalg.det(Q) < 0:
        Q[:, 0] = -Q[:, 0]
    return Q


def _numeric_box_with_products():
    return inr.parallel_axis(inr.box(2.0, 0.3, 0.5, 0.7), 2.0, [0.1, -0.2, 0.4])


def test_rotate_preserves_trace_and_eigenvalues_numeric():
    I = _numeric_box_with_products()
    R = _random_rotation(1)
    J = inr.rotate(I, sp.Matrix(R))
    assert float(J.trace()) == pytest.approx(float(I.trace()), rel=1e-12)
    assert np.allclose(inr.principal_moments(J), inr.principal_moments(I), rtol=1e-10)
    assert np.allclose(np.array(J, dtype=float), R @ np.array(I, dtype=float) @ R.T)


def test_rotate_direction_convention():
    # body with mass only along {A} x axis, {B} = {A} rotated +90° about z: the rod
    # lies along B's y axis, so R = B_A R = Rz(90°) must give the y-axis rod.
    Rz90 = sp.Matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    assert inr.rotate(inr.rod(m, L, "x"), Rz90) == inr.rod(m, L, "y")


def test_principal_moments():
    assert inr.principal_moments(inr.box(12, 1, 2, 3)) == pytest.approx((5.0, 10.0, 13.0))
    # Example 6.2: {C} is principal, so the principal moments are (6.28)'s diagonal
    vals = {m: 3.0, w: 0.2, l: 0.5, h: 0.9}
    p = inr.principal_moments(EQ_6_28.subs(vals))
    assert p == pytest.approx(sorted(float(e) for e in EQ_6_28.subs(vals).diagonal()))
    assert all(isinstance(v, float) for v in p)
    with pytest.raises(ValueError):
        inr.principal_moments(inr.box(m, w, l, h))
    with pytest.raises(ValueError):
        inr.principal_moments(sp.Matrix([[1, 2, 0], [0, 1, 0], [0, 0, 1]]))


# ---------------------------------------------------------------- check_physical


def test_check_physical_valid_box():
    c = inr.check_physical(inr.box(2, 0.3, 0.5, 0.7))
    assert c.psd and c.triangle and c.ok


def test_check_physical_negative_moment():
    c = inr.check_physical(inr.tensor(1, 1, 1, ixy=2))  # eigenvalues -1, 1, 3
    assert c.principal == pytest.approx((-1.0, 1.0, 3.0))
    assert not c.psd and not c.ok


def test_check_physical_triangle_violation():
    c = inr.check_physical(sp.diag(1, 1, 3))
    assert c.psd and not c.triangle and not c.ok


def test_check_physical_limits():
    # rod and point are degenerate but physical (triangle holds with equality)
    assert inr.check_physical(inr.rod(1, 2)).ok
    assert inr.check_physical(inr.point()).ok
    assert inr.check_physical(sp.diag(1, 1, 2)).triangle


def test_check_physical_rotated_box():
    B = inr.box(2.0, 0.3, 0.5, 0.7)
    J = inr.rotate(B, sp.Matrix(_random_rotation(7)))
    assert any(abs(float(J[i, j])) > 1e-3 for i, j in ((0, 1), (0, 2), (1, 2)))
    c = inr.check_physical(J)
    assert c.psd and c.triangle
    assert c.principal == pytest.approx(sorted(float(e) for e in B.diagonal()), rel=1e-10)
    with pytest.raises(ValueError):
        inr.check_physical(inr.box(m, w, l, h))
