"""NaN propagates in every target: a joint rate that is not a number gives friction (sgn, 6.111)
and torques that are not numbers, in C, C++, numpy, CasADi and Octave alike (the C and C++
``sign`` used to give 0 for NaN, a finite Coulomb term at q̇ = NaN)."""

from __future__ import annotations

import os
from functools import lru_cache

import numpy as np
import pytest
from support.shared import _WORK

import symdyn
from symdyn.codegen.emit import build
from symdyn.codegen.files import write_texts
from symdyn.verify.runners import RUNNERS, Setup

IN_CI = bool(os.environ.get("CI") or os.environ.get("SYMDYN_SLOW"))

#: a two-link arm with Coulomb friction alone on joint 1 (a viscous term would be NaN anyway) and
#: viscous and asymmetric Coulomb friction on joint 2
ARM = {
    "symdyn": 1,
    "name": "nan_arm",
    "gravity": [0, 0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "mass": 1.0,
            "com": [0.2, 0, 0],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.03},
            "friction": {"coulomb": 0.2},
        },
        {
            "joint": "revolute",
            "alpha": "pi/2",
            "a": 0.3,
            "mass": 0.5,
            "com": [0.1, 0, 0.02],
            "friction": {"viscous": 0.1, "coulomb": 0.3, "coulomb_negative": 0.25},
        },
    ],
}
TARGETS = [
    pytest.param("c", marks=pytest.mark.compiler),
    "python",
    pytest.param("cpp", marks=pytest.mark.compiler),
    pytest.param("casadi", marks=pytest.mark.casadi),
    pytest.param("matlab", marks=pytest.mark.octave),
]


@lru_cache(maxsize=None)
def _generated():
    robot = symdyn.load_robot(ARM)
    return robot, build(
        symdyn.derive(robot),
        targets=("c", "python", "cpp", "casadi", "matlab"),
        functions=("inverse_dynamics", "friction_terms", "velocity_terms"),
    )


@pytest.mark.parametrize("target", TARGETS)
def test_a_nan_rate_gives_nan_friction_and_torque_in_every_target(target, tmp_path):
    runner = RUNNERS[target]
    why = runner.missing()
    if why is not None:
        if IN_CI:  # CI installs every toolchain (.ci/run)
            pytest.fail(why)
        pytest.skip(why)
    robot, gen = _generated()
    folder = _WORK / "nan_arm" / target / tmp_path.name
    nan = float("nan")
    qd = np.array([[nan, 0.5], [0.5, nan], [nan, nan], [0.0, -0.5], [-0.5, 0.7]])
    inputs = {
        "q": np.full((5, 2), 0.3),
        "qd": qd,
        "qdd": np.full((5, 2), 0.1),
        "tau": np.zeros((5, 2)),
        "f_tip": np.zeros((5, 6)),
    }
    setup = Setup(robot, gen.specs, write_texts(folder, gen.texts), folder, {}, inputs)
    evaluate = runner.start(setup)
    specs = {s.name: s for s in gen.specs}
    F = np.asarray(evaluate(specs["friction_terms"])[0][0]).reshape(5, 2)
    tau = np.asarray(evaluate(specs["inverse_dynamics"])[0][0]).reshape(5, 2)
    # a NaN rate: its joint's friction is NaN; the other joint's friction is its number
    assert np.isnan(F[0, 0]) and np.isnan(F[1, 1]) and np.isnan(F[2]).all(), F
    assert F[0, 1] == pytest.approx(0.1 * 0.5 + 0.3) and F[1, 0] == pytest.approx(0.2)
    # sgn(0) = 0, the asymmetric level below 0
    assert F[3, 0] == 0.0 and F[3, 1] == pytest.approx(0.1 * -0.5 - 0.25) and F[4, 0] == pytest.approx(-0.2)
    assert np.isnan(tau[:3]).any(axis=1).all() and np.isfinite(tau[3:]).all(), tau
