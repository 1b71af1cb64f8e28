"""Tests of the independent numeric Newton-Euler reference (Craig, Introduction to Robotics, ch. 6)."""

from __future__ import annotations

import numpy as np
import pytest

from symdyn.verify.numeric_ne import (
    NumericChain,
    NumericLink,
    forward_dynamics,
    friction_terms,
    gravity_terms,
    inverse_dynamics,
    jacobian,
    kinetic_energy,
    link_accelerations,
    link_transforms,
    mass_matrix,
    potential_energy,
    tool_transform,
    velocity_terms,
)

PI2 = np.pi / 2


def assert_close(actual, expected, rel=1e-12):
    """max |actual - expected| <= rel * max(1, max |expected|)."""
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape
    err = np.max(np.abs(actual - expected)) if actual.size else 0.0
    scale = max(1.0, float(np.max(np.abs(expected))) if expected.size else 1.0)
    assert err <= rel * scale, f"error {err:.3e} > {rel:.1e} * {scale:.3e}\n{actual}\n{expected}"


def lk(joint, alpha, a, d, theta, mass=0.0, com=(0, 0, 0), inertia=None, **kw):
    return NumericLink(
        joint,
        alpha,
        a,
        d,
        theta,
        mass,
        np.asarray(com, float),
        np.zeros((3, 3)) if inertia is None else np.asarray(inertia, float),
        **kw,
    )


def rot_x(al):
    c, s = np.cos(al), np.sin(al)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


# ----------------------------------------------------------------------- 1. planar 2R, section 6.7
def planar_2r(m1, m2, l1, l2, g, convention="modified_dh"):
    if convention == "modified_dh":  # point masses at the distal ends, com = l_i X_i
        links = (lk("revolute", 0, 0, 0, 0, m1, (l1, 0, 0)), lk("revolute", 0, l1, 0, 0, m2, (l2, 0, 0)))
    else:  # standard DH: frame {i} sits at the distal end of link i
        links = (lk("revolute", 0, l1, 0, 0, m1), lk("revolute", 0, l2, 0, 0, m2))
    return NumericChain(convention, links, np.array([0.0, -g, 0.0]))  # 0v0dot = g Y0


def craig_658(m1, m2, l1, l2, g, q, qd, qdd):
    (t1, t2), (d1, d2), (a1, a2) = q, qd, qdd
    c1, c2, s2, c12 = np.cos(t1), np.cos(t2), np.sin(t2), np.cos(t1 + t2)
    tau1 = (
        m2 * l2**2 * (a1 + a2)
        + m2 * l1 * l2 * c2 * (2 * a1 + a2)
        + (m1 + m2) * l1**2 * a1
        - m2 * l1 * l2 * s2 * d2**2
        - 2 * m2 * l1 * l2 * s2 * d1 * d2
        + m2 * l2 * g * c12
        + (m1 + m2) * l1 * g * c1
    )
    tau2 = m2 * l1 * l2 * c2 * a1 + m2 * l1 * l2 * s2 * d1**2 + m2 * l2 * g * c12 + m2 * l2**2 * (a1 + a2)
    mm = np.array(
        [
            [l2**2 * m2 + 2 * l1 * l2 * m2 * c2 + l1**2 * (m1 + m2), l2**2 * m2 + l1 * l2 * m2 * c2],
            [l2**2 * m2 + l1 * l2 * m2 * c2, l2**2 * m2],
        ]
    )  # (6.60)
    vv = np.array([-m2 * l1 * l2 * s2 * d2**2 - 2 * m2 * l1 * l2 * s2 * d1 * d2, m2 * l1 * l2 * s2 * d1**2])  # (6.61)
    gg = np.array([m2 * l2 * g * c12 + (m1 + m2) * l1 * g * c1, m2 * l2 * g * c12])  # (6.62)
    return np.array([tau1, tau2]), mm, vv, gg


@pytest.mark.parametrize("convention", ["modified_dh", "standard_dh"])
def test_planar_2r_matches_658_to_662(convention):
    rng = np.random.default_rng(658)
    for _ in range(20):
        m1, m2, l1, l2 = rng.uniform(0.5, 3.0, 4)
        g = 9.81
        chain = planar_2r(m1, m2, l1, l2, g, convention)
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-3, 3, 2), rng.uniform(-5, 5, 2)
        tau, mm, vv, gg = craig_658(m1, m2, l1, l2, g, q, qd, qdd)
        assert_close(inverse_dynamics(chain, q, qd, qdd), tau)
        assert_close(mass_matrix(chain, q), mm)
        assert_close(velocity_terms(chain, q, qd), vv)
        assert_close(gravity_terms(chain, q), gg)
        assert_close(friction_terms(chain, qd), np.zeros(2), rel=0)


# ----------------------------------------------------------------------- 2. RP arm, example 6.5
def rp_arm(m1, m2, l1, izz1, izz2, g):
    # Frames (modified DH).  Joint 1 rotates about Z0 = Z1 (normal to the plane of motion);
    # the arm direction is u = (cos q1, sin q1, 0), along X0 at q1 = 0; gravity is -g Y0.
    # Joint 2 slides along the arm, so Z2 must be along u.  In modified DH Z2 = Rx(alpha_1) Z1
    # is always perpendicular to X1, hence X1 cannot lie along the arm: we take
    #   link 1: alpha_0 = a_0 = d_1 = 0, theta_1 offset = +pi/2  ->  X1 = Z1 x u (in plane,
    #           perpendicular to the arm), Y1 = -u, so com1 = l1 u = (0, -l1, 0) in {1};
    #   link 2: alpha_1 = +pi/2, a_1 = 0, theta_2 = 0, d_2 = q2  ->  X2 = X1, Y2 = Z1 (parallel
    #           to the joint-1 axis), Z2 = -Y1 = u; the origin of {2} is at distance d2 from
    #           the joint-1 axis along the arm and com2 = (0, 0, 0) there.
    # The diagonal tensors of (6.78) are re-expressed in these frames: Izz1 sits on Z1 (third
    # slot) and Izz2 on Y2 (second slot).  The other moments are distinct arbitrary values;
    # they do not enter (6.88) because both links rotate about the Z1 axis only.
    inertia1 = np.diag([0.31, 0.17, izz1])
    inertia2 = np.diag([0.23, izz2, 0.05])
    links = (
        lk("revolute", 0.0, 0.0, 0.0, PI2, m1, (0, -l1, 0), inertia1),
        lk("prismatic", PI2, 0.0, 0.0, 0.0, m2, (0, 0, 0), inertia2),
    )
    return NumericChain("modified_dh", links, np.array([0.0, -g, 0.0]))


def test_rp_arm_matches_688_689():
    rng = np.random.default_rng(65)
    for _ in range(20):
        m1, m2, l1, izz1, izz2 = rng.uniform(0.3, 2.5, 5)
        g = 9.81
        chain = rp_arm(m1, m2, l1, izz1, izz2, g)
        q = np.array([rng.uniform(-np.pi, np.pi), rng.uniform(0.2, 2.0)])
        qd, qdd = rng.uniform(-3, 3, 2), rng.uniform(-5, 5, 2)
        (t1, d2), (t1d, d2d), (t1dd, d2dd) = q, qd, qdd
        # the frames reproduce the figure: com1 = l1 u, com2 = d2 u
        u = np.array([np.cos(t1), np.sin(t1), 0.0])
        t01, t02 = link_transforms(chain, q)
        assert_close(t01[:3, :3] @ chain.links[0].com + t01[:3, 3], l1 * u)
        assert_close(t02[:3, 3], d2 * u)
        assert_close(t02[:3, 2], u)
        # (6.88) / (6.89)
        m11 = m1 * l1**2 + izz1 + izz2 + m2 * d2**2
        tau = [
            m11 * t1dd + 2 * m2 * d2 * t1d * d2d + (m1 * l1 + m2 * d2) * g * np.cos(t1),
            m2 * d2dd - m2 * d2 * t1d**2 + m2 * g * np.sin(t1),
        ]
        assert_close(inverse_dynamics(chain, q, qd, qdd), tau)
        assert_close(mass_matrix(chain, q), np.diag([m11, m2]))
        assert_close(velocity_terms(chain, q, qd), [2 * m2 * d2 * t1d * d2d, -m2 * d2 * t1d**2])
        assert_close(gravity_terms(chain, q), [(m1 * l1 + m2 * d2) * g * np.cos(t1), m2 * g * np.sin(t1)])
        # (6.81) and (6.84) up to the reference constant
        assert_close(kinetic_energy(chain, q, qd), 0.5 * m11 * t1d**2 + 0.5 * m2 * d2d**2)
        assert_close(potential_energy(chain, q), g * (m1 * l1 + m2 * d2) * np.sin(t1))


# ----------------------------------------------------------------------- 3. exercise 6.12
def test_exercise_612_one_link_accelerations():
    chain = NumericChain(
        "modified_dh", (lk("revolute", 0, 0, 0, 0, 1.0, (2, 0, 0), np.diag([1.0, 2, 2])),), np.array([0.0, 0.0, -9.81])
    )
    rng = np.random.default_rng(612)
    for _ in range(10):
        b, c, t = rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(0, 3)
        q, qd, qdd = [b * t + c * t**2], [b + 2 * c * t], [2 * c]
        ((w, wd, vd, vcd),) = link_accelerations(chain, q, qd, qdd)
        assert_close(w, [0, 0, b + 2 * c * t])
        assert_close(wd, [0, 0, 2 * c])
        assert_close(vd, [0, 0, 0])
        assert_close(vcd, [-2 * (b + 2 * c * t) ** 2, 4 * c, 0])
        # with gravity the fictitious base acceleration +g Z0 (= Z1) is added
        ((_, _, vd_g, vcd_g),) = link_accelerations(chain, q, qd, qdd, gravity=True)
        assert_close(vd_g, [0, 0, 9.81])
        assert_close(vcd_g, [-2 * (b + 2 * c * t) ** 2, 4 * c, 9.81])
        # torque about Z1: (Izz + m r^2) thetadd = (2 + 4) 2c; gravity along Z1 gives no torque
        assert_close(inverse_dynamics(chain, q, qd, qdd), [12 * c])


# ----------------------------------------------------------------------- transforms, both conventions
def craig_36(alpha, a, d, theta):
    """Craig (3.6), written out."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])


def standard_a(alpha, a, d, theta):
    """Standard DH A matrix Rz(theta) Tz(d) Tx(a) Rx(alpha), written out."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


@pytest.mark.parametrize("convention,dh", [("modified_dh", craig_36), ("standard_dh", standard_a)])
def test_transforms_match_written_out_dh_matrices(convention, dh):
    rng = np.random.default_rng(36)
    chain = random_chain(rng, 5, convention)
    q = rng.uniform(-2, 2, 5)
    t = np.eye(4)
    for i, (link, t_i) in enumerate(zip(chain.links, link_transforms(chain, q))):
        rev = link.joint == "revolute"
        t = t @ dh(link.alpha, link.a, link.d + (0 if rev else q[i]), link.theta + (q[i] if rev else 0))
        assert_close(t_i, t)
    assert_close(tool_transform(chain, q), t @ dh(*chain.tool))


# ----------------------------------------------------------------------- random robots
def random_inertia(rng):
    """R diag(p) R^T with p from positive second moments, so p obeys the triangle inequality."""
    x, y, z = rng.uniform(0.01, 0.5, 3)
    p = np.array([y + z, x + z, x + y])
    r, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    return r @ np.diag(p) @ r.T


def random_chain(rng, n, convention, full_tool=True):
    links = []
    for i in range(n):
        joint = ("revolute", "prismatic")[i % 2] if i < 2 else rng.choice(["revolute", "prismatic"])
        alpha = rng.choice([PI2, -PI2, 0.0, rng.uniform(-np.pi, np.pi)])
        links.append(
            lk(
                str(joint),
                alpha,
                rng.uniform(-0.5, 0.5),
                rng.uniform(-0.5, 0.5),
                rng.uniform(-np.pi, np.pi),
                rng.uniform(0.5, 3.0),
                rng.uniform(-0.3, 0.3, 3),
                random_inertia(rng),
                viscous=rng.uniform(0, 1),
                coulomb=rng.uniform(0, 1),
            )
        )
    tool = (rng.uniform(-np.pi, np.pi), rng.uniform(-0.3, 0.3)) if full_tool else (0.0, 0.0)
    tool = tool + (rng.uniform(-0.3, 0.3), rng.uniform(-np.pi, np.pi))
    gravity = rng.normal(size=3)
    return NumericChain(convention, tuple(links), 9.81 * gravity / np.linalg.norm(gravity), tool)


def random_state(rng, n):
    return rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)


CASES = [(seed, n, conv) for seed, n in [(1, 4), (2, 5), (3, 6), (4, 6)] for conv in ("modified_dh", "standard_dh")]


@pytest.mark.parametrize("seed,n,convention", CASES)
def test_identities_on_random_robots(seed, n, convention):
    rng = np.random.default_rng(seed)
    chain = random_chain(rng, n, convention)
    q, qd, qdd = random_state(rng, n)
    mm, vv, gg, ff = (
        mass_matrix(chain, q),
        velocity_terms(chain, q, qd),
        gravity_terms(chain, q),
        friction_terms(chain, qd),
    )
    # M symmetric positive definite, 0.5 qd' M qd = kinetic energy
    assert_close(mm, mm.T)
    assert np.linalg.eigvalsh(mm).min() > 0
    assert_close(kinetic_energy(chain, q, qd), 0.5 * qd @ mm @ qd)
    # (6.114) decomposition and forward dynamics
    tau = inverse_dynamics(chain, q, qd, qdd)
    assert_close(tau, mm @ qdd + vv + gg + ff)
    assert_close(forward_dynamics(chain, q, qd, tau), qdd, rel=1e-10)
    assert_close(inverse_dynamics(chain, q, qd, qdd, friction=False), tau - ff)
    assert_close(inverse_dynamics(chain, q, qd, qdd, gravity=False), tau - gg)
    # V is quadratic in qd
    assert_close(velocity_terms(chain, q, 2.5 * qd), 6.25 * vv)
    # G = dU/dq by central differences
    h = 1e-6
    grad = np.array(
        [(potential_energy(chain, q + h * e) - potential_energy(chain, q - h * e)) / (2 * h) for e in np.eye(n)]
    )
    assert_close(gg, grad, rel=1e-6)
    # power balance along q(t) = q + qd t + qdd t^2 / 2:  dK/dt = qd.(M qdd + V), d(K+U)/dt adds qd.G
    h = 1e-5

    def energy(t, with_u):
        qt, qdt = q + qd * t + 0.5 * qdd * t**2, qd + qdd * t
        return kinetic_energy(chain, qt, qdt) + (potential_energy(chain, qt) if with_u else 0.0)

    dk = (energy(h, False) - energy(-h, False)) / (2 * h)
    assert_close(dk, qd @ (mm @ qdd + vv), rel=1e-6)
    de = (energy(h, True) - energy(-h, True)) / (2 * h)
    assert_close(de, qd @ (mm @ qdd + vv + gg), rel=1e-6)


@pytest.mark.parametrize("seed,n,convention", CASES)
def test_tip_wrench_and_jacobian(seed, n, convention):
    rng = np.random.default_rng(100 + seed)
    chain = random_chain(rng, n, convention)
    q, qd, qdd = random_state(rng, n)
    wrench = rng.normal(size=6) * 5
    jt = jacobian(chain, q, frame="tool")
    # tau(f_tip) - tau(0) = J_tool^T f_tip (f_tip exerted by the end effector on the environment)
    delta = inverse_dynamics(chain, q, qd, qdd, wrench) - inverse_dynamics(chain, q, qd, qdd)
    assert_close(delta, jt.T @ wrench, rel=1e-11)
    # base-frame Jacobian is the tool-frame one rotated into {0}
    r = tool_transform(chain, q)[:3, :3]
    assert_close(jacobian(chain, q, frame="base"), np.vstack([r @ jt[:3], r @ jt[3:]]))
    # Jacobian against finite differences of the tool pose: v = dp/dt, [w]x = dR/dt R^T (in {0})
    h = 1e-6
    tp, tm = tool_transform(chain, q + h * qd), tool_transform(chain, q - h * qd)
    v = (tp[:3, 3] - tm[:3, 3]) / (2 * h)
    wx = (tp[:3, :3] - tm[:3, :3]) / (2 * h) @ r.T
    w = np.array([wx[2, 1], wx[0, 2], wx[1, 0]])
    assert_close(jacobian(chain, q, frame="base") @ qd, np.concatenate([v, w]), rel=1e-7)


@pytest.mark.parametrize("seed,n,convention", CASES)
def test_velocity_terms_from_lagrange(seed, n, convention):
    """V = Mdot qd - 1/2 d(qd' M qd)/dq (from (6.77)) with M differentiated numerically.

    Unlike the power balance, this sees the gyroscopic term w x I w of (6.50), which does no work."""
    rng = np.random.default_rng(300 + seed)
    chain = random_chain(rng, n, convention)
    q, qd, _ = random_state(rng, n)
    h = 1e-6
    mdot_qd = (mass_matrix(chain, q + h * qd) - mass_matrix(chain, q - h * qd)) / (2 * h) @ qd
    dk_dq = np.array(
        [qd @ (mass_matrix(chain, q + h * e) - mass_matrix(chain, q - h * e)) @ qd / (4 * h) for e in np.eye(n)]
    )
    assert_close(velocity_terms(chain, q, qd), mdot_qd - dk_dq, rel=1e-6)


def finite_difference_kinetic_energy(chain, q, qd, h=1e-6):
    """Kinetic energy from numerically differentiated link poses (independent of the recursions)."""
    k = 0.0
    for link, tp, tm, t0 in zip(
        chain.links, link_transforms(chain, q + h * qd), link_transforms(chain, q - h * qd), link_transforms(chain, q)
    ):
        vc = ((tp[:3, :3] - tm[:3, :3]) @ link.com + tp[:3, 3] - tm[:3, 3]) / (2 * h)
        wx = (tp[:3, :3] - tm[:3, :3]) / (2 * h) @ t0[:3, :3].T
        w = np.array([wx[2, 1], wx[0, 2], wx[1, 0]])
        inertia0 = t0[:3, :3] @ link.inertia @ t0[:3, :3].T
        k += 0.5 * link.mass * vc @ vc + 0.5 * w @ inertia0 @ w
    return k


@pytest.mark.parametrize("seed,n,convention", CASES)
def test_kinetic_energy_against_finite_differenced_poses(seed, n, convention):
    rng = np.random.default_rng(200 + seed)
    chain = random_chain(rng, n, convention)
    q, qd, _ = random_state(rng, n)
    assert_close(kinetic_energy(chain, q, qd), finite_difference_kinetic_energy(chain, q, qd), rel=1e-7)


# ----------------------------------------------------------------------- 4. standard vs modified DH
def standard_to_modified(chain):
    """Re-describe a standard-DH chain (tool with alpha = a = 0) in Craig's modified DH.

    Modified frame {i}' = standard {i-1} Rz(theta_i + q) Tz(d_i) (Z along joint i's axis, moving
    with link i); standard {i} = {i}' Tx(a_i) Rx(alpha_i).  Modified row i is therefore
    (alpha_{i-1}, a_{i-1}, d_i, theta_i) with alpha_0 = a_0 = 0, and com / inertia map as
    p' = Rx(alpha_i) p + a_i X, I' = Rx(alpha_i) I Rx(alpha_i)^T."""
    links, prev = [], (0.0, 0.0)
    for link in chain.links:
        r = rot_x(link.alpha)
        links.append(
            NumericLink(
                link.joint,
                prev[0],
                prev[1],
                link.d,
                link.theta,
                link.mass,
                r @ link.com + [link.a, 0, 0],
                r @ link.inertia @ r.T,
                link.viscous,
                link.coulomb,
            )
        )
        prev = (link.alpha, link.a)
    t_alpha, t_a, t_d, t_theta = chain.tool
    assert t_alpha == 0 and t_a == 0
    return NumericChain("modified_dh", tuple(links), chain.gravity, (prev[0], prev[1], t_d, t_theta))


def spatial_rrpr_standard():
    """3-dof spatial arm with +-pi/2 twists and offsets, plus a prismatic joint (standard DH)."""
    rng = np.random.default_rng(7)
    rows = [
        ("revolute", PI2, 0.10, 0.40, 0.0),
        ("revolute", 0.0, 0.45, 0.12, -0.3),
        ("prismatic", -PI2, 0.05, 0.20, PI2),
        ("revolute", PI2, 0.0, 0.15, 0.2),
    ]
    links = tuple(
        lk(
            j,
            al,
            a,
            d,
            th,
            rng.uniform(0.5, 3),
            rng.uniform(-0.2, 0.2, 3),
            random_inertia(rng),
            viscous=0.3,
            coulomb=0.2,
        )
        for j, al, a, d, th in rows
    )
    return NumericChain("standard_dh", links, np.array([0, 0, -9.81]), (0.0, 0.0, 0.1, 0.4))


def _standard_cases():
    yield spatial_rrpr_standard()
    for seed in (11, 12, 13):
        yield random_chain(np.random.default_rng(seed), 5, "standard_dh", full_tool=False)


@pytest.mark.parametrize("std", list(_standard_cases()))
def test_standard_and_modified_dh_agree(std):
    mod = standard_to_modified(std)
    n = len(std.links)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = random_state(rng, n)
        ts, tm = link_transforms(std, q), link_transforms(mod, q)
        # the two descriptions are the same physical robot: joint axes (standard z_{i-1},
        # modified Z_i) coincide, and so do the centres of mass in {0}
        for i in range(n):
            z_std = np.eye(4)[:3, 2] if i == 0 else ts[i - 1][:3, 2]
            assert_close(tm[i][:3, 2], z_std)
            assert_close(
                tm[i][:3, :3] @ mod.links[i].com + tm[i][:3, 3], ts[i][:3, :3] @ std.links[i].com + ts[i][:3, 3]
            )
        assert_close(tool_transform(mod, q), tool_transform(std, q))
        assert_close(inverse_dynamics(mod, q, qd, qdd), inverse_dynamics(std, q, qd, qdd))
        assert_close(mass_matrix(mod, q), mass_matrix(std, q))
        assert_close(gravity_terms(mod, q), gravity_terms(std, q))
        assert_close(velocity_terms(mod, q, qd), velocity_terms(std, q, qd))
        assert_close(jacobian(mod, q), jacobian(std, q))
        assert_close(kinetic_energy(mod, q, qd), kinetic_energy(std, q, qd))
        assert_close(potential_energy(mod, q), potential_energy(std, q))
        wrench = rng.normal(size=6)
        assert_close(inverse_dynamics(mod, q, qd, qdd, wrench), inverse_dynamics(std, q, qd, qdd, wrench))
        # per-link accelerations are frame quantities: compare them rotated into {0}
        for (w1, wd1, vd1, vc1), (w2, wd2, vd2, vc2), t1, t2 in zip(
            link_accelerations(mod, q, qd, qdd), link_accelerations(std, q, qd, qdd), tm, ts
        ):
            r1, r2 = t1[:3, :3], t2[:3, :3]
            assert_close(r1 @ w1, r2 @ w2)
            assert_close(r1 @ wd1, r2 @ wd2)
            assert_close(r1 @ vc1, r2 @ vc2)


@pytest.mark.parametrize("convention", ["modified_dh", "standard_dh"])
def test_link_accelerations_by_finite_differences(convention):
    """omega, omegadot, vdot (link-frame origin) and vcdot against differentiated link poses
    (for standard DH the link frame {i} is offset from the joint frame used by the recursion)."""
    rng = np.random.default_rng(9)
    chain = random_chain(rng, 5, convention)
    q, qd, qdd = random_state(rng, 5)
    h = 1e-4
    poses = [link_transforms(chain, q + qd * t + 0.5 * qdd * t**2) for t in (-2 * h, -h, 0.0, h, 2 * h)]

    def omega0(i, k):  # angular velocity in {0} at sample k, from [w]x = dR/dt R^T
        wx = (poses[k + 1][i][:3, :3] - poses[k - 1][i][:3, :3]) / (2 * h) @ poses[k][i][:3, :3].T
        return np.array([wx[2, 1], wx[0, 2], wx[1, 0]])

    for i, (w, wd, vd, vcd) in enumerate(link_accelerations(chain, q, qd, qdd)):
        r, com = poses[2][i][:3, :3], chain.links[i].com
        origin = [t[i][:3, 3] for t in poses]
        pc = [t[i][:3, :3] @ com + t[i][:3, 3] for t in poses]
        assert_close(r @ w, omega0(i, 2), rel=1e-6)
        assert_close(r @ wd, (omega0(i, 3) - omega0(i, 1)) / (2 * h), rel=1e-5)
        assert_close(r @ vd, (origin[3] - 2 * origin[2] + origin[1]) / h**2, rel=1e-5)
        assert_close(r @ vcd, (pc[3] - 2 * pc[2] + pc[1]) / h**2, rel=1e-5)


# ----------------------------------------------------------------------- friction
def test_friction_viscous_and_coulomb():
    chain = random_chain(np.random.default_rng(3), 4, "modified_dh")
    qd = np.array([1.5, -0.5, 0.0, 2.0])
    v = np.array([link.viscous for link in chain.links])
    c = np.array([link.coulomb for link in chain.links])
    assert_close(friction_terms(chain, qd), v * qd + c * np.array([1, -1, 0, 1]))


# ----------------------------------------------------------------------- 6. validation
def test_shape_validation():
    chain = random_chain(np.random.default_rng(0), 3, "modified_dh")
    z3 = np.zeros(3)
    with pytest.raises(ValueError, match="q must have shape"):
        inverse_dynamics(chain, np.zeros(4), z3, z3)
    with pytest.raises(ValueError, match="qd must have shape"):
        inverse_dynamics(chain, z3, np.zeros((3, 1)), z3)
    with pytest.raises(ValueError, match="qdd must have shape"):
        inverse_dynamics(chain, z3, z3, [0.0, 0.0])
    with pytest.raises(ValueError, match="f_tip must have shape"):
        inverse_dynamics(chain, z3, z3, z3, np.zeros(3))
    with pytest.raises(ValueError, match="tau must have shape"):
        forward_dynamics(chain, z3, z3, np.zeros(2))
    with pytest.raises(ValueError, match="q must have shape"):
        mass_matrix(chain, np.zeros(2))
    with pytest.raises(ValueError, match="frame"):
        jacobian(chain, z3, frame="world")
    with pytest.raises(ValueError, match="finite"):
        inverse_dynamics(chain, [0.0, np.nan, 0.0], z3, z3)
    with pytest.raises(ValueError, match="com must have shape"):
        NumericLink("revolute", 0, 0, 0, 0, 1.0, np.zeros(2), np.eye(3))
    with pytest.raises(ValueError, match="inertia must have shape"):
        NumericLink("revolute", 0, 0, 0, 0, 1.0, z3, np.eye(2))
    with pytest.raises(ValueError, match="symmetric"):
        NumericLink("revolute", 0, 0, 0, 0, 1.0, z3, [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]])
    with pytest.raises(ValueError, match="joint"):
        NumericLink("spherical", 0, 0, 0, 0, 1.0, z3, np.eye(3))
    with pytest.raises(ValueError, match="mass"):
        NumericLink("revolute", 0, 0, 0, 0, -1.0, z3, np.eye(3))
    with pytest.raises(ValueError, match="convention"):
        NumericChain("dh", chain.links, chain.gravity)
    with pytest.raises(ValueError, match="gravity must have shape"):
        NumericChain("modified_dh", chain.links, np.zeros(2))
    with pytest.raises(ValueError, match="tool must have shape"):
        NumericChain("modified_dh", chain.links, chain.gravity, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="links"):
        NumericChain("modified_dh", (), chain.gravity)
    # array-likes are accepted and converted to float64
    link = NumericLink("prismatic", 0, 0, 0, 0, 1, [0, 0, 1], [[1, 0, 0], [0, 1, 0], [0, 0, 1]])
    assert link.com.dtype == np.float64 and link.inertia.shape == (3, 3)
    assert inverse_dynamics(chain, [0, 0, 0], (0, 0, 0), [1, 2, 3]).dtype == np.float64


# -- the regressor, one unit parameter at a time ----------------------------------------------------


def _urdf_chain(rng, n, drives=()):
    """A random URDF chain; the drives' joints get armature ("Ia") and asymmetric Coulomb friction ("fcn")."""
    links = []
    for i in range(n):
        axis = rng.normal(size=3)
        links.append(
            NumericLink(
                str(rng.choice(["revolute", "prismatic"])),
                0,
                0,
                0,
                0,
                rng.uniform(0.5, 3),
                rng.uniform(-0.3, 0.3, 3),
                random_inertia(rng),
                viscous=rng.uniform(0, 1),
                coulomb=rng.uniform(0, 1),
                coulomb_negative=rng.uniform(0, 1) if ("fcn", i) in drives else None,
                armature=rng.uniform(0, 0.1) if ("Ia", i) in drives else 0.0,
                xyz=tuple(rng.uniform(-0.4, 0.4, 3)),
                rpy=tuple(rng.uniform(-np.pi, np.pi, 3)),
                axis=tuple(axis),
            )
        )
    return NumericChain("urdf", tuple(links), np.array([0.3, -0.2, -9.8]), tuple(rng.uniform(-0.5, 0.5, 6)))


@pytest.mark.parametrize("seed, convention", [(1, "modified_dh"), (2, "standard_dh"), (3, "urdf"), (4, "urdf")])
def test_the_exact_regressor_gives_the_newton_euler_torques(seed, convention):
    """Y(q, qd, qdd) pi = tau for random chains of every convention, asymmetric Coulomb friction and
    armature included (check's reference regressor: no difference of two torques, so nothing is
    lost to the size of the parameters)."""
    from symdyn.verify.check import chain_parameters
    from symdyn.verify.numeric_ne import regressor

    rng = np.random.default_rng(seed)
    n = 5
    drives = (("Ia", 0), ("fcn", 0), ("fcn", 2), ("Ia", 3)) if convention == "urdf" else ()
    chain = _urdf_chain(rng, n, drives) if convention == "urdf" else random_chain(rng, n, convention)
    pi = chain_parameters(chain, drives)
    for _ in range(4):
        q, qd, qdd = random_state(rng, n)
        Y = regressor(chain, q, qd, qdd, drives)
        assert Y.shape == (n, 12 * n + len(drives))
        assert_close(Y @ pi, inverse_dynamics(chain, q, qd, qdd))
        assert_close(
            regressor(chain, q, qd, qdd, drives, gravity=False, friction=False) @ pi,
            inverse_dynamics(chain, q, qd, qdd, gravity=False, friction=False),
        )
        # magnitudes: the length of each moment (force) bounds its projection on the axis
        big = regressor(chain, q, qd, qdd, drives, magnitudes=True)
        assert np.all(big >= np.abs(Y) - 1e-12)


def test_the_regressor_of_a_ton_and_a_gram_is_exact_to_the_last_digits():
    """Parameters of 1e9 kg and 1e-3 kg in one chain: Y does not depend on them, and Y pi matches the
    torque to rounding (the old reference perturbed pi by 1 around such values and lost 7 digits)."""
    from symdyn.verify.check import chain_parameters
    from symdyn.verify.numeric_ne import regressor

    rng = np.random.default_rng(7)
    light = random_chain(rng, 3, "modified_dh")
    heavy = NumericChain(
        "modified_dh",
        tuple(
            NumericLink(lk_.joint, lk_.alpha, lk_.a, lk_.d, lk_.theta, lk_.mass * f, lk_.com, lk_.inertia * f)
            for lk_, f in zip(light.links, (1e9, 1e-3, 1e9))
        ),
        light.gravity,
        light.tool,
    )
    q, qd, qdd = random_state(rng, 3)
    np.testing.assert_array_equal(regressor(heavy, q, qd, qdd), regressor(light, q, qd, qdd))
    assert_close(regressor(heavy, q, qd, qdd) @ chain_parameters(heavy), inverse_dynamics(heavy, q, qd, qdd), rel=1e-14)
