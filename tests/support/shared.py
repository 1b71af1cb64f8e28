"""Helpers the tests share: robots, their derivations and generated code (built once per test
process), random parameter values and states, numeric twins. Imported by the tests as
``from support.shared import ...``; ``tests/conftest.py`` holds the fixtures and hooks only."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import symdyn
from symdyn.evaluate import evaluate_matrix
from symdyn.verify.model import numeric_chain

ROOT = Path(__file__).resolve().parent.parent.parent
SHIPPED = sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))
TEST_ROBOTS = sorted(p.stem for p in (ROOT / "tests" / "robots").glob("*.yaml"))
ALL_ROBOTS = SHIPPED + TEST_ROBOTS
#: robots whose per-robot tests (those parametrized by the robot's name) run in the slow profile
#: only: the default run has lighter stand-ins (puma560 for the 6R arms and the drive terms,
#: rp_arm for prismatic joints, spatial_4dof for a dense spatial chain; URDF frames in the real
#: arms of tests/integration/test_urdf_robots.py and the fuzzer's URDF robots); CI (.ci/run)
#: runs every robot
SLOW_ROBOTS = frozenset({"panda", "ur5", "ur5_dh", "puma560_drive", "spatial_3dof_std", "stanford_arm", "spatial_urdf"})


def robot_path(name: str) -> Path:
    p = ROOT / "robots" / f"{name}.yaml"
    return p if p.exists() else ROOT / "tests" / "robots" / f"{name}.yaml"


@lru_cache(maxsize=None)
def robot(name: str) -> symdyn.Robot:
    return symdyn.load_robot(robot_path(name))


@lru_cache(maxsize=None)
def dynamics(name: str, method: str = "newton_euler") -> symdyn.Dynamics:
    return symdyn.derive(robot(name), method=method)


def parameter_values(r: symdyn.Robot, seed: int = 0) -> dict[sp.Symbol, float]:
    """Defaults for constant/runtime parameters, seeded positive values for symbolic ones."""
    rng = np.random.default_rng(seed)
    values = {}
    for p in r.parameters:
        values[p.symbol] = float(p.value) if p.value is not None else float(rng.uniform(0.5, 2.0))
    return values


def random_states(n: int, count: int = 20, seed: int = 1):
    """(q, qd, qdd), each of shape (count, n)."""
    rng = np.random.default_rng(seed)
    return (rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-2, 2, (count, n)), rng.uniform(-3, 3, (count, n)))


def bind(dyn: symdyn.Dynamics, values, q=None, qd=None, qdd=None) -> dict:
    """Symbol values for evaluation: parameters plus joint states (arrays over states)."""
    out = dict(values)
    for syms, arr in ((dyn.q, q), (dyn.qd, qd), (dyn.qdd, qdd)):
        if arr is not None:
            arr = np.asarray(arr, dtype=float)
            for i, s in enumerate(syms):
                out[s] = arr[..., i]
    return out


def ev(dyn: symdyn.Dynamics, m, values, q=None, qd=None, qdd=None) -> np.ndarray:
    """A Dynamics matrix evaluated at states: shape (count, rows, cols)."""
    return evaluate_matrix(sp.Matrix(m), bind(dyn, values, q, qd, qdd))


def twin(name: str, values):
    return numeric_chain(robot(name), values)


@lru_cache(maxsize=None)
def structure_change(name: str) -> float:
    """The largest change structure recovery makes to the robot's numbers (right angles, unit
    axes, in the description's frames or in modified-DH frames)."""
    from symdyn.kinematics.frames import chain_of
    from symdyn.kinematics.reframe import modified_dh_frames

    r = robot(name)
    chain = chain_of(r)
    alt = modified_dh_frames(chain, chain.structure.tolerance) if r.convention == "urdf" else None
    return max(chain.structure.largest, alt.structure.largest if alt is not None else 0.0)


def tolerance(name: str, base: float = 1e-12) -> float:
    """``base``, or 100 times the structure-recovery change of the robot's numbers, whichever is
    larger: the references are computed from the description's own numbers (e.g. the UR5 URDF's
    1.57079632679, which the derivation takes as pi/2: a change of 4.9e-12)."""
    return max(base, 100 * structure_change(name))


def rel_err(a, b) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.max(np.abs(a - b)) / max(1.0, float(np.max(np.abs(b)))))


# -- generated code -------------------------------------------------------------------------------

import tempfile  # noqa: E402

from symdyn.codegen.emit import build  # noqa: E402
from symdyn.codegen.modules import load_module  # noqa: E402
from symdyn.verify import check as CHK  # noqa: E402

_WORK = Path(tempfile.mkdtemp(prefix="symdyn-tests-"))


@lru_cache(maxsize=None)
def generated(name: str):
    """(Generated, header path, module path) of a robot, written once per test session."""
    gen = build(dynamics(name))
    out = _WORK / name
    out.mkdir(parents=True, exist_ok=True)
    for fname, text in gen.texts.items():
        (out / fname).write_text(text)
    return gen, out / f"{name}_dynamics.h", out / f"{name}_dynamics.py"


@lru_cache(maxsize=None)
def c_library(name: str, use_float: bool = False, cxx: bool = False):
    if CHK.find_compiler(cxx) is None:
        pytest.skip("no C/C++ compiler on this machine")
    gen, header, _ = generated(name)
    return CHK.compile_library(
        header,
        gen.specs,
        robot(name),
        _WORK / name / ("float" if use_float else "cxx" if cxx else "c"),
        use_float=use_float,
        cxx=cxx,
    )


#: a one-link arm with a symbolic parameter (no default) beside a constant one: what the
#: params-default tests need, built in a second instead of a slow-profile robot
SYMBOLIC_ONE_LINK = {
    "symdyn": 1,
    "name": "sym_link",
    "gravity": [0, 0, "-g"],
    "parameters": {"g": 9.81, "m1": None},
    "links": [
        {
            "joint": "revolute",
            "alpha": "pi/2",
            "mass": "m1",
            "com": [0.1, 0, 0.02],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.02},
        }
    ],
}


@lru_cache(maxsize=None)
def symbolic_one_link(functions: tuple[str, ...] = ("mass_matrix", "gravity_terms")):
    """(Generated, header path, module path) of SYMBOLIC_ONE_LINK with only ``functions``."""
    gen = build(symdyn.derive(symdyn.load_robot(SYMBOLIC_ONE_LINK)), functions=list(functions))
    out = _WORK / "sym_link"
    out.mkdir(parents=True, exist_ok=True)
    for fname, text in gen.texts.items():
        (out / fname).write_text(text)
    return gen, out / "sym_link_dynamics.h", out / "sym_link_dynamics.py"


@lru_cache(maxsize=None)
def numpy_module(name: str):
    _, _, path = generated(name)
    return load_module(path)
