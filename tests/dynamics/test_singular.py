"""Cartesian functions at and near singular configurations: status 1 and NaN, C and numpy.

planar_2r: the arm is stretched out or folded at θ2 = 0 and θ2 = π (det J = l1 l2 s2, 6.96);
near them (θ2 = 1e-13) |det J| is below SINGULAR_TOL too. PUMA 560 with the base-frame
twist as its task: the wrist singularity θ5 = 0 (joint axes 4 and 6 aligned), exactly and
at θ5 = 1e-13; a regular configuration returns status 0 and finite values that match the
numeric reference.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
from support.shared import c_library, numpy_module, robot

import symdyn
from symdyn.codegen.emit import build
from symdyn.codegen.functions import CARTESIAN
from symdyn.codegen.modules import load_module
from symdyn.verify import check as CHK

ROOT = Path(__file__).resolve().parents[2]


def _inputs(q):
    q = np.asarray(q, float)
    k, n = q.shape
    rng = np.random.default_rng(0)
    return {
        "q": q,
        "qd": rng.uniform(-1, 1, (k, n)),
        "qdd": np.zeros((k, n)),
        "f_tip": np.zeros((k, 6)),
        "tau": np.zeros((k, n)),
    }


def _check(lib, module, r, values, inputs, singular):
    params = lib.params(r, values) if lib is not None else None
    pvals = {p.name: values[p.symbol] for p in r.parameters if p.kind != "constant"} or None
    singular = np.asarray(singular, bool)
    for fname in CARTESIAN:
        args = [inputs[a] for a in (("q", "qd") if fname == "cartesian_velocity_terms" else ("q",))]
        got_py, status_py = getattr(module, fname)(*args, params=pvals)
        outs, status_c = lib.call(fname, inputs, params)
        got_c = outs[0]
        for got, status, target in ((got_py, status_py, "numpy"), (got_c, status_c, "C")):
            assert list(np.asarray(status)) == list(singular.astype(int)), (fname, target)
            flat = np.asarray(got).reshape(len(singular), -1)
            assert np.all(np.isnan(flat[singular])), (fname, target)
            assert np.all(np.isfinite(flat[~singular])), (fname, target)
        ref = CHK.reference(r, values, fname, {k: v[~singular] for k, v in inputs.items()})
        for got in (got_py, got_c):
            regular = np.asarray(got)[~singular]
            assert CHK.relative_error(regular.reshape(ref.shape), ref) < 1e-8, fname


@pytest.mark.compiler
def test_planar_2r_stretched_and_folded():
    r = robot("planar_2r")
    values = CHK.check_values(r, seed=0)
    inputs = _inputs([[0.3, 0.0], [0.3, 1e-13], [-1.2, np.pi], [0.3, -1e-14], [0.3, 0.7], [2.0, -1.9]])
    _check(c_library("planar_2r"), numpy_module("planar_2r"), r, values, inputs, [1, 1, 1, 1, 0, 0])


@lru_cache(maxsize=None)
def _puma_with_task(tmp: str):
    text = (ROOT / "robots" / "puma560.yaml").read_text()
    text = (
        text.replace("name: puma560", "name: puma560_twist")
        + "task: {frame: base, components: [vx, vy, vz, wx, wy, wz]}\n"
    )
    r = symdyn.load_robot(text)
    gen = build(symdyn.derive(r), targets=("c", "python"))
    d = Path(tmp)
    header = d / "puma560_twist_dynamics.h"
    header.write_text(gen.texts[header.name])
    module = d / "puma560_twist_dynamics.py"
    module.write_text(gen.texts[module.name])
    specs = [s for s in gen.specs if s.name in CARTESIAN or s.name == "jacobian"]
    return r, CHK.compile_library(header, specs, r, d / "c"), load_module(module)


@pytest.mark.slow  # the default run's 8 minutes (CI runs it)
@pytest.mark.compiler
def test_puma560_wrist_singularity(tmp_path_factory):
    if CHK.find_compiler() is None:
        pytest.skip("no C compiler")
    r, lib, module = _puma_with_task(str(tmp_path_factory.mktemp("puma_task")))
    values = CHK.check_values(r, seed=0)
    regular = [0.3, -0.8, 0.4, 0.5, 0.9, -0.2]
    q = [
        [0.3, -0.8, 0.4, 0.5, 0.0, -0.2],  # wrist singularity: θ5 = 0
        [1.1, 0.2, -0.6, -1.4, 1e-13, 0.7],  # next to it
        [0.3, -0.8, 0.4, 0.5, np.pi, -0.2],  # θ5 = π: axes 4 and 6 aligned again
        regular,
        [0.3, -0.8, 0.4, 0.5, 0.05, -0.2],  # 0.05 rad away: regular, if ill-conditioned
    ]
    _check(lib, module, r, values, _inputs(q), [1, 1, 1, 0, 0])
    J = module.jacobian(np.array(q[0]))
    assert abs(np.linalg.det(J)) < 1e-12  # really singular there
    # 1e-6 rad from the singularity the Cartesian mass matrix is near 1e9: singular for the
    # scale-free test (|det J| / (|J|_F/sqrt 6)^6 about 1e-7), as it was not for |det J| < 1e-9
    near = [0.3, -0.8, 0.4, 0.5, 1e-6, -0.2]
    J = module.jacobian(np.array(near))
    assert 1e-9 < abs(np.linalg.det(J)) and CHK.singular_jacobian(J)
    _check(lib, module, r, values, _inputs([near, regular]), [1, 0])


def test_the_singularity_test_does_not_depend_on_units(tmp_path):
    """The same planar arm in metres and in millimetres: the same configurations are singular."""
    from symdyn.codegen.backends.numpy import render_python
    from symdyn.codegen.spec import function_specs

    statuses = []
    for scale in (1.0, 1000.0):
        doc = {
            "symdyn": 1,
            "name": f"arm{int(scale)}",
            "gravity": [0, -9.81, 0],
            "links": [
                {"joint": "revolute", "mass": 2, "com": [0.5 * scale, 0, 0]},
                {"joint": "revolute", "a": 0.5 * scale, "mass": 1, "com": [0.4 * scale, 0, 0]},
            ],
            "tool": {"a": 0.4 * scale},
            "task": {"frame": "base", "components": ["vx", "vy"]},
        }
        dyn = symdyn.derive(symdyn.load_robot(doc))
        path = tmp_path / f"arm{int(scale)}.py"
        path.write_text(render_python(dyn, function_specs(dyn, ["jacobian", "cartesian_mass_matrix"])))
        module = load_module(path)
        q = np.array([[0.3, 1e-8], [0.3, 1e-7], [0.3, 1e-3], [0.3, 0.7]])
        statuses.append(list(module.cartesian_mass_matrix(q)[1]))
    assert statuses[0] == statuses[1] == [1, 1, 0, 0]
