"""puma560 and puma560_drive against the Robotics Toolbox for Python's Puma560 (optional:
skipped without roboticstoolbox-python).

The Toolbox model is standard DH in Paul's frames: q_RTB = q - (0, pi, 0, 0, 0, 0) (see the
header of robots/puma560.yaml). For puma560 the motor inertia, viscous and Coulomb friction are
zeroed and the gear ratios set to 1; puma560_drive keeps them. Link 3's moment about its z axis
is the AKB value 0.066 kg m^2 that both files use (the Toolbox's 0.086 violates the triangle
inequality)."""

import numpy as np
import pytest
from support.shared import numpy_module

OFFSET = np.array([0.0, np.pi, 0.0, 0.0, 0.0, 0.0])


def test_puma560_rne_and_gravload():
    rtb = pytest.importorskip("roboticstoolbox", reason="roboticstoolbox-python not installed (optional comparison)")
    puma = rtb.models.DH.Puma560()
    for link in puma.links:
        link.Jm, link.B, link.Tc, link.G = 0, 0, [0, 0], 1
    puma.links[2].I = np.diag([0.066, 0.066, 0.0125])
    mod = numpy_module("puma560")
    rng = np.random.default_rng(21)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 6), rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 6)
        tau = np.asarray(puma.rne(q - OFFSET, qd, qdd))
        assert np.max(np.abs(mod.inverse_dynamics(q, qd, qdd) - tau)) <= 1e-12 * max(1.0, np.max(np.abs(tau)))
        g = np.asarray(puma.gravload(q - OFFSET))
        assert np.max(np.abs(mod.gravity_terms(q) - g)) <= 1e-12 * max(1.0, np.max(np.abs(g)))


def test_puma560_drive_rne_and_inertia_with_the_motor_terms():
    """robots/puma560_drive.yaml carries the Toolbox's Jm, G, B and Tc reflected to the joints:
    rne (with G^2 Jm qdd and the asymmetric friction) and inertia (G^2 Jm on the diagonal)."""
    rtb = pytest.importorskip("roboticstoolbox", reason="roboticstoolbox-python not installed (optional comparison)")
    puma = rtb.models.DH.Puma560()
    puma.links[2].I = np.diag([0.066, 0.066, 0.0125])
    mod = numpy_module("puma560_drive")
    rng = np.random.default_rng(22)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, 6), rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 6)
        tau = np.asarray(puma.rne(q - OFFSET, qd, qdd))
        assert np.max(np.abs(mod.inverse_dynamics(q, qd, qdd) - tau)) <= 1e-12 * max(1.0, np.max(np.abs(tau)))
        M = np.asarray(puma.inertia(q - OFFSET))
        assert np.max(np.abs(mod.mass_matrix(q) - M)) <= 1e-12 * max(1.0, np.max(np.abs(M)))
        F = np.array([-link.friction(v) for link, v in zip(puma.links, qd)])  # the Toolbox's friction opposes motion
        assert np.max(np.abs(mod.friction_terms(qd) - F)) <= 1e-12 * max(1.0, np.max(np.abs(F)))
