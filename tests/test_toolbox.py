"""puma560 against the Robotics Toolbox for Python's Puma560 (optional: skipped without roboticstoolbox-python).

The Toolbox model is standard DH in Paul's frames: q_RTB = q - (0, pi, 0, 0, 0, 0) (see the
header of robots/puma560.yaml). Motor inertia, viscous and Coulomb friction are zeroed and the
gear ratios set to 1; link 3's moment about its z axis is the AKB value 0.066 kg m^2 that
robots/puma560.yaml uses (the Toolbox's 0.086 violates the triangle inequality)."""

import numpy as np
import pytest

from conftest import numpy_module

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
