"""The Pinocchio twin of a tree written breadth first: the description's order is parents first but
not depth first (both hips, then both knees), which Pinocchio's crba and aba cannot take (they
assume each subtree's velocities contiguous). The twin adds its joints depth first and permutes
q, v, τ, M, the Jacobians and A_g back: every function then agrees with the numeric references,
floating and fixed, and the permutation is the identity on a depth-first description."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

import symdyn
from symdyn.verify import check as CHK

try:
    import pinocchio  # noqa: F401
except ImportError:  # pragma: no cover - the verify extra
    pytest.importorskip("pinocchio", reason="Pinocchio not installed (the 'verify' extra); CI runs these tests")

from symdyn.verify import pinocchio_twin as PT  # noqa: E402

pytestmark = [pytest.mark.pinocchio, pytest.mark.compiler]
BIPED = Path(__file__).resolve().parents[1] / "robots" / "floating" / "floating_biped.yaml"


def _breadth_first(floating: bool) -> symdyn.Robot:
    doc = yaml.safe_load(BIPED.read_text())
    lhip, lknee, rhip, rshin = doc["links"]
    lknee["parent"], rshin["parent"] = "lhip", "rhip"
    doc["links"] = [lhip, rhip, lknee, rshin]
    if not floating:
        base = doc.pop("base")["name"]
        for link in doc["links"]:
            if link.get("parent") == base:
                link["parent"] = "base"  # the fixed base's name
        doc["frames"] = [f for f in doc["frames"] if f["link"] != base]
    return symdyn.load_robot(doc)


def test_depth_first_order():
    assert PT.depth_first(_breadth_first(True)) == [0, 2, 1, 3]
    assert PT.depth_first(symdyn.load_robot(BIPED)) == [0, 1, 2, 3]
    assert PT.twin(symdyn.load_robot(BIPED)).order is None
    assert PT.twin(_breadth_first(True)).order == PT.twin(_breadth_first(False)).order == (0, 2, 1, 3)


@pytest.mark.parametrize("floating", [True, False])
def test_a_breadth_first_tree_agrees_with_pinocchio(floating, tmp_path):
    robot = _breadth_first(floating)
    result = CHK.check_robot(robot, states=4, seed=11, against="pinocchio", workdir=tmp_path)
    assert result.ok, {k: v for k, v in result.errors.items() if any(e is not None and e > 1e-10 for e in v.values())}
    for name in (
        "mass_matrix",
        "forward_dynamics",
        "inverse_dynamics",
        *(["centroidal_momentum_matrix"] if floating else []),
    ):
        assert result.errors[name]["c"] < 1e-10, name


def test_the_permutation_round_trips():
    """Pinocchio's crba of the permuted twin is symdyn's M permuted: at one state, the twin's M is
    the numeric recursion's (in symdyn's order), not the model's own."""
    robot = _breadth_first(False)
    values = CHK.check_values(robot)
    t = PT.twin(robot, values)
    x = CHK.random_inputs(robot.dof, 1, seed=2)
    got = PT.reference(robot, values, "mass_matrix", x, twin_=t)
    ref = CHK.reference(robot, values, "mass_matrix", x)
    assert np.abs(got - ref).max() < 1e-12
    raw = np.array(pinocchio.crba(t.model, t.data, x["q"][0][[0, 2, 1, 3]]))
    assert np.abs(np.triu(raw) + np.triu(raw, 1).T - ref[0][np.ix_([0, 2, 1, 3], [0, 2, 1, 3])]).max() < 1e-12
