"""Fuzzing with hypothesis (derandomized, so every run tries the same examples).

1. Random YAML documents, mutated robot files and random expression strings:
   ``load_robot`` returns a Robot or raises SymdynError whose message is one line naming the
   source; never another exception.
3. Random kinematic trees (2-8 links hanging from random earlier links or the base, URDF
   origins or modified DH with Khalil-Kleinfinger's gamma and b, prismatic joints, dense
   inertias, operational frames): generated numpy = numeric Newton-Euler = numeric Lagrange =
   Pinocchio (when installed) for tau, M, G and every frame's placement, Jacobian and drift;
   M_ij exactly 0 for joints on different branches; sometimes a mimic joint (q = k q_leader + o).
2. Random valid serial robots (1-6 joints, modified DH, standard DH or URDF-style origins,
   revolute and prismatic joints, random physically valid inertias, random gravity):
   Newton-Euler (generated numpy and C) = the numeric Newton-Euler = the numeric Lagrange
   twin; M symmetric positive definite; Mdot - 2 Cm skew-symmetric; forward dynamics inverts
   inverse dynamics; dynamics_terms gives M and V + G + F.

The example counts come from the profile: "default" for the normal suite, "ci" (at least
200 robots) when HYPOTHESIS_PROFILE=ci or CI is set (.ci/run sets it). The robots of the CI
profile are four tests of 50 (each with its own fixed seed), so that pytest-xdist runs them on
every worker instead of one.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import seed as fixed_seed
from hypothesis import strategies as st

import symdyn
from symdyn.codegen.backends.c import render_c
from symdyn.codegen.backends.numpy import render_python
from symdyn.codegen.functions import frame_function
from symdyn.codegen.modules import load_module
from symdyn.codegen.spec import function_specs
from symdyn.errors import SymdynError
from symdyn.kinematics.operational import frame_identifiers
from symdyn.verify import check as CHK
from symdyn.verify import numeric_lagrange as NL
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain

ROOT = Path(__file__).resolve().parents[2]
PROFILE = os.environ.get("HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "default")
EXAMPLES = {
    "default": {"documents": 150, "mutations": 150, "expressions": 300, "robots": 2, "trees": 1},
    "ci": {"documents": 1500, "mutations": 1500, "expressions": 3000, "robots": 200, "trees": 40},
}[PROFILE if PROFILE in ("default", "ci") else "default"]
#: the random robots in this many tests, each a share of EXAMPLES["robots"]
ROBOT_SHARDS = 4 if EXAMPLES["robots"] >= 40 else 1
COMMON = dict(
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)


def _loads_or_refuses(source) -> None:
    try:
        symdyn.load_robot(source)
    except SymdynError as exc:
        text = str(exc)
        assert "\n" not in text.strip() and text.startswith(exc.file + ":"), text
    except RecursionError as exc:  # pragma: no cover - a failure, reported clearly
        raise AssertionError("RecursionError instead of a SymdynError") from exc


# -- 1. documents and expressions ------------------------------------------------------------------

KEYS = [
    "symdyn",
    "name",
    "links",
    "joint",
    "mass",
    "com",
    "inertia",
    "a",
    "d",
    "alpha",
    "theta",
    "parameters",
    "gravity",
    "tool",
    "task",
    "convention",
    "origin",
    "axis",
    "xyz",
    "rpy",
    "friction",
    "units",
    "ixx",
    "value",
    "kind",
]
scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**6), 10**6),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["revolute", "prismatic", "pi/2", "l1", "1e309", "-", "!!", "&a", "*a"]),
)
documents = st.recursive(
    scalars,
    lambda children: st.one_of(
        st.lists(children, max_size=5),
        st.dictionaries(st.one_of(st.sampled_from(KEYS), st.text(max_size=6)), children, max_size=6),
    ),
    max_leaves=40,
)


@settings(max_examples=EXAMPLES["documents"], **COMMON)
@given(documents)
def test_random_documents_load_or_raise_symdyn_error(doc):
    _loads_or_refuses(yaml.safe_dump({"symdyn": 1, "name": "fuzz", **doc} if isinstance(doc, dict) else doc).encode())
    if isinstance(doc, dict):
        _loads_or_refuses({"symdyn": 1, "name": "fuzz", **doc})


SEED_FILES = [p.read_bytes() for p in sorted((ROOT / "robots").glob("*.yaml"))[:6]]


@settings(max_examples=EXAMPLES["mutations"], **COMMON)
@given(
    st.sampled_from(range(len(SEED_FILES))),
    st.lists(st.tuples(st.integers(0, 10**6), st.integers(0, 8), st.binary(max_size=6)), min_size=1, max_size=4),
)
def test_mutated_robot_files_load_or_raise_symdyn_error(which, edits):
    data = bytearray(SEED_FILES[which])
    for pos, delete, insert in edits:
        pos %= len(data) + 1
        data[pos : pos + delete] = insert
    _loads_or_refuses(bytes(data))


EXPR_ALPHABET = "0123456789.eE+-*/^()[]{},:;!~`'\"_ lmgpisnoctaqrx=<>@#$%&|\\\n\t"
expression_text = st.one_of(
    st.text(alphabet=EXPR_ALPHABET, max_size=60),
    st.lists(
        st.sampled_from(
            [
                "l1",
                "m1",
                "pi",
                "sin(",
                "cos(",
                "tan(",
                "sqrt(",
                "(",
                ")",
                "+",
                "-",
                "*",
                "/",
                "**",
                "2",
                "0.5",
                "1e3",
                "__import__",
                ".",
                "lambda",
                "[",
                "]",
                ",",
                "x",
                "=",
                "if",
                "for",
                "9" * 30,
                "1e-400",
                "0",
            ]
        ),
        max_size=25,
    ).map("".join),
)


@settings(max_examples=EXAMPLES["expressions"], **COMMON)
@given(expression_text)
def test_random_expressions_load_or_raise_symdyn_error(text):
    doc = {
        "symdyn": 1,
        "name": "fuzz",
        "parameters": {"l1": 0.7, "m1": 2.0},
        "links": [{"joint": "revolute", "a": text, "mass": "m1"}, {"joint": "revolute", "a": "l1", "mass": 1.0}],
    }
    _loads_or_refuses(doc)


# -- 2. random valid robots ------------------------------------------------------------------------

# (subnormal numbers are refused by the loader: literals stay within 1e-300..1e300)
finite = lambda lo, hi: st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)  # noqa: E731


@st.composite
def inertias(draw):
    """A random physical inertia tensor about the centre of mass: principal moments that
    satisfy the triangle inequality (with a margin), turned by a random rotation."""
    a, b = draw(finite(0.01, 1.0)), draw(finite(0.01, 1.0))
    lo, hi = abs(a - b), a + b
    c = lo + (hi - lo) * draw(finite(0.1, 0.9))
    quat = np.array([draw(finite(-1, 1)) for _ in range(4)]) + np.array([1e-3, 0, 0, 0])
    w, x, y, z = quat / np.linalg.norm(quat)
    R = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    Ic = R @ np.diag([a, b, c]) @ R.T
    names = {"ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1), "ixz": (0, 2), "iyz": (1, 2)}
    # tensor elements: the off-diagonal entries of the tensor are -ixy... (the schema's sign convention)
    return {k: float(Ic[r, c_] if r == c_ else -Ic[r, c_]) for k, (r, c_) in names.items()}


@st.composite
def robots(draw):
    n = draw(st.integers(1, 6))
    convention = draw(st.sampled_from(["modified_dh", "standard_dh", "urdf"]))
    angle = st.one_of(st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi]), finite(-math.pi, math.pi))
    length = st.one_of(st.just(0.0), finite(-0.5, 0.5))
    links = []
    for i in range(n):
        link = {
            "name": f"link{i + 1}",
            "joint": draw(st.sampled_from(["revolute", "revolute", "prismatic"])),
            "mass": draw(finite(0.1, 5.0)),
            "com": [draw(finite(-0.2, 0.2)) for _ in range(3)],
            "inertia": draw(inertias()),
        }
        if convention == "urdf":
            link["origin"] = {"xyz": [draw(length) for _ in range(3)], "rpy": [draw(angle) for _ in range(3)]}
            axis = draw(
                st.one_of(
                    st.sampled_from([[0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 0, -1]]),
                    st.lists(finite(-1, 1), min_size=3, max_size=3).filter(lambda v: sum(x * x for x in v) > 0.1),
                )
            )
            link["axis"] = [float(x) for x in axis]
        else:
            link.update({"alpha": draw(angle), "a": draw(length), "d": draw(length), "theta": draw(angle)})
        if draw(st.booleans()):
            link["friction"] = {"viscous": draw(finite(0, 1)), "coulomb": draw(finite(0, 0.5))}
        links.append(link)
    g = [draw(finite(-1, 1)) for _ in range(3)]
    gravity = [0.0, 0.0, -9.81] if draw(st.booleans()) else [9.81 * x for x in g]
    return {"symdyn": 1, "name": "fuzz", "convention": convention, "gravity": gravity, "links": links}


FUNCTIONS = [
    "inverse_dynamics",
    "forward_dynamics",
    "mass_matrix",
    "dynamics_terms",
    "gravity_terms",
    "coriolis_matrix",
]


def _shard(k: int):
    """The k-th test of random robots: EXAMPLES["robots"] / ROBOT_SHARDS examples from seed k (one
    shard: derandomized, as the other fuzz tests)."""

    def test(description, seed):
        _all_paths_agree(description, seed)

    test.__name__ = test.__qualname__ = "test_random_robots_all_paths_agree" + (f"_{k + 1}" if ROBOT_SHARDS > 1 else "")
    test = given(robots(), st.integers(0, 2**16))(test)
    if ROBOT_SHARDS > 1:
        test = settings(max_examples=EXAMPLES["robots"] // ROBOT_SHARDS, **{**COMMON, "derandomize": False})(test)
        test = fixed_seed(20261219 + k)(test)
    else:
        test = settings(max_examples=EXAMPLES["robots"], **COMMON)(test)
    return pytest.mark.compiler(test)


for _k in range(ROBOT_SHARDS):
    _test = _shard(_k)
    globals()[_test.__name__] = _test
del _k, _test


def _all_paths_agree(description, seed):
    r = symdyn.load_robot(description)
    n = r.dof
    dyn = symdyn.derive(r, cartesian=False)
    specs = function_specs(dyn, FUNCTIONS)
    values = CHK.check_values(r)
    chain = numeric_chain(r, values)
    x = CHK.random_inputs(n, 4, seed)
    Q, QD, QDD = x["q"], x["qd"], x["qdd"]
    with tempfile.TemporaryDirectory(prefix="symdyn-fuzz-") as tmp:
        tmp = Path(tmp)
        (tmp / "fuzz_dynamics.py").write_text(render_python(dyn, specs))
        module = load_module(tmp / "fuzz_dynamics.py")
        lib = None
        if CHK.find_compiler() is not None:
            (tmp / "fuzz_dynamics.h").write_text(render_c(dyn, specs))
            lib = CHK.compile_library(tmp / "fuzz_dynamics.h", specs, r, tmp)
        # inverse dynamics: generated numpy = C = numeric Newton-Euler = numeric Lagrange
        tau_np = module.inverse_dynamics(Q, QD, QDD)
        tau_ne = np.array([NE.inverse_dynamics(chain, *s) for s in zip(Q, QD, QDD)])
        tau_la = np.array([NL.inverse_dynamics(chain, *s) for s in zip(Q, QD, QDD)])
        # the references take the description's numbers as given; the derivation takes angles
        # within the tolerance of right angles as exact (a theta of 1e-11 becomes 0): the change counts
        tol = max(1e-10, 100 * dyn.structure.largest)
        assert CHK.relative_error(tau_np, tau_ne) < tol
        assert CHK.relative_error(tau_la, tau_ne) < 1e-9
        M = module.mass_matrix(Q)
        assert CHK.relative_error(M, np.array([NE.mass_matrix(chain, q) for q in Q])) < tol
        assert CHK.relative_error(module.gravity_terms(Q), np.array([NE.gravity_terms(chain, q) for q in Q])) < tol
        if lib is not None:
            for name, want in (("inverse_dynamics", tau_np), ("mass_matrix", M)):
                (got,), _ = lib.call(name, x)
                assert CHK.relative_error(got.reshape(want.shape), want) < 1e-12, name
            Ms, hs = (o.reshape(s) for o, s in zip(lib.call("dynamics_terms", x)[0], ((4, n, n), (4, n))))
            assert (
                CHK.relative_error(Ms, M) < 1e-12
                and CHK.relative_error(hs, module.inverse_dynamics(Q, QD, 0 * QDD)) < 1e-12
            )
    # identities
    assert np.allclose(M, np.swapaxes(M, 1, 2), rtol=0, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    M2, h2 = module.dynamics_terms(Q, QD)
    assert CHK.relative_error(M2, M) < 1e-12
    qdd, status = module.forward_dynamics(Q, QD, tau_np)
    assert np.all(status == 0)
    cond = np.linalg.cond(M)
    assert np.all(np.abs(qdd - QDD).max(axis=1) <= 1e-9 * np.maximum(1.0, cond))
    Cm = module.coriolis_matrix(Q, QD)
    h = 1e-6
    Mdot = (module.mass_matrix(Q + h * QD) - module.mass_matrix(Q - h * QD)) / (2 * h)
    S = Mdot - 2 * Cm
    scale = max(1.0, float(np.abs(Mdot).max()))
    assert np.abs(S + np.swapaxes(S, 1, 2)).max() <= 1e-6 * scale
    assert (
        CHK.relative_error(
            np.einsum("kij,kj->ki", Cm, QD),
            module.inverse_dynamics(Q, QD, 0 * QDD)
            - module.gravity_terms(Q)
            - np.array([NE.friction_terms(chain, qd) for qd in QD]),
        )
        < 1e-10
    )


# -- 3. kinematic trees --------------------------------------------------------------------------------


@st.composite
def trees(draw):
    """A random fixed-base tree: each link hangs from a random earlier link or the base."""
    n = draw(st.integers(2, 8))
    convention = draw(st.sampled_from(["urdf", "urdf", "modified_dh"]))
    angle = st.one_of(st.sampled_from([0.0, math.pi / 2, -math.pi / 2, math.pi]), finite(-math.pi, math.pi))
    length = st.one_of(st.just(0.0), finite(-0.5, 0.5))
    links = []
    for i in range(n):
        parent = draw(st.integers(-1, i - 1))
        link = {
            "name": f"b{i + 1}",
            "joint": draw(st.sampled_from(["revolute", "revolute", "prismatic"])),
            "mass": draw(finite(0.1, 5.0)),
            "com": [draw(finite(-0.2, 0.2)) for _ in range(3)],
            "inertia": draw(inertias()),
        }
        if parent != i - 1:
            link["parent"] = "base" if parent < 0 else f"b{parent + 1}"
        if convention == "urdf":
            link["origin"] = {"xyz": [draw(length) for _ in range(3)], "rpy": [draw(angle) for _ in range(3)]}
            axis = draw(
                st.one_of(
                    st.sampled_from([[0, 0, 1], [0, 1, 0], [1, 0, 0], [0, 0, -1]]),
                    st.lists(finite(-1, 1), min_size=3, max_size=3).filter(lambda v: sum(x * x for x in v) > 0.1),
                )
            )
            link["axis"] = [float(x) for x in axis]
        else:
            link.update(
                {
                    "alpha": draw(angle),
                    "a": draw(length),
                    "d": draw(length),
                    "theta": draw(angle),
                    "gamma": draw(angle),
                    "b": draw(length),
                }
            )
        if draw(st.booleans()):
            link["friction"] = {"viscous": draw(finite(0, 1)), "coulomb": draw(finite(0, 0.5))}
        links.append(link)
    if n >= 3 and draw(st.booleans()):  # a mimic joint: q = k q_leader + o (not a coordinate)
        follower = draw(st.integers(1, n - 1))
        leaders = [k for k in range(n) if k != follower and "mimic" not in links[k]]
        leader = draw(st.sampled_from(leaders))
        links[follower]["mimic"] = {
            "link": f"b{leader + 1}",
            "multiplier": draw(st.sampled_from([1.0, -1.0, 0.5, 2.0])),
            "offset": draw(st.one_of(st.just(0.0), finite(-0.5, 0.5))),
        }
    frames = [
        {
            "name": f"f{k + 1}",
            "link": f"b{draw(st.integers(1, n))}",
            "origin": {"xyz": [draw(length) for _ in range(3)], "rpy": [draw(angle) for _ in range(3)]},
        }
        for k in range(draw(st.integers(1, 3)))
    ]
    g = [draw(finite(-1, 1)) for _ in range(3)]
    gravity = [0.0, 0.0, -9.81] if draw(st.booleans()) else [9.81 * x for x in g]
    return {
        "symdyn": 1,
        "name": "fuzz_tree",
        "convention": convention,
        "gravity": gravity,
        "links": links,
        "frames": frames,
    }


TREE_SHARDS = 2 if EXAMPLES["trees"] >= 20 else 1


def _tree_shard(k: int):
    def test(description, seed):
        _tree_paths_agree(description, seed)

    test.__name__ = test.__qualname__ = "test_random_trees_all_paths_agree" + (f"_{k + 1}" if TREE_SHARDS > 1 else "")
    test = given(trees(), st.integers(0, 2**16))(test)
    if TREE_SHARDS > 1:
        test = settings(max_examples=EXAMPLES["trees"] // TREE_SHARDS, **{**COMMON, "derandomize": False})(test)
        return fixed_seed(20261220 + k)(test)
    return settings(max_examples=EXAMPLES["trees"], **COMMON)(test)


for _k in range(TREE_SHARDS):
    _test = _tree_shard(_k)
    globals()[_test.__name__] = _test
del _k, _test


def _tree_paths_agree(description, seed):
    from symdyn.kinematics.operational import frame_identifiers

    r = symdyn.load_robot(description)
    n = r.dof
    dyn = symdyn.derive(r, cartesian=False)
    idents = frame_identifiers(r.frame_names)
    names = FUNCTIONS + [f"{fam}_{i}" for i in idents for fam in ("frame_placement", "frame_jacobian", "frame_drift")]
    specs = function_specs(dyn, names)
    values = CHK.check_values(r)
    chain = numeric_chain(r, values)
    x = CHK.random_inputs(n, 4, seed)
    Q, QD, QDD = x["q"], x["qd"], x["qdd"]
    tol = max(1e-10, 100 * dyn.structure.largest)
    with tempfile.TemporaryDirectory(prefix="symdyn-fuzz-") as tmp:
        path = Path(tmp) / "fuzz_tree_dynamics.py"
        path.write_text(render_python(dyn, specs))
        module = load_module(path)
    tau = module.inverse_dynamics(Q, QD, QDD)
    assert CHK.relative_error(tau, np.array([NE.inverse_dynamics(chain, *s) for s in zip(Q, QD, QDD)])) < tol
    assert CHK.relative_error(tau, np.array([NL.inverse_dynamics(chain, *s) for s in zip(Q, QD, QDD)])) < tol
    M = module.mass_matrix(Q)
    assert CHK.relative_error(M, np.array([NE.mass_matrix(chain, q) for q in Q])) < tol
    for i in range(n):  # joints on different branches: an exact zero
        for j in range(n):
            if not dyn.related(i, j):
                assert sp_zero(dyn.M[i, j]) and np.all(M[:, i, j] == 0.0), (i, j)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    qdd, status = module.forward_dynamics(Q, QD, tau)
    assert np.all(status == 0)
    assert np.all(np.abs(qdd - QDD).max(axis=1) <= 1e-9 * np.maximum(1.0, np.linalg.cond(M)))
    placements = CHK.frame_placements(r, values)
    for ident, name in zip(idents, r.frame_names):
        link, T = placements[ident]
        for k, (q, qd) in enumerate(zip(Q, QD)):
            assert CHK.relative_error(module.frame_placement(q, name), NL.frame_placement(chain, q, link, T).real) < tol
            assert CHK.relative_error(module.frame_jacobian(q, name), NL.frame_jacobian(chain, q, link, T).real) < tol
            assert CHK.relative_error(module.frame_drift(q, qd, name), NL.frame_drift(chain, q, qd, link, T)) < tol
    try:
        from symdyn.verify import pinocchio_twin as PT

        twin = PT.twin(r, values)
    except ImportError:
        return
    A = PT._Algorithms(twin)
    for k, (q, qd, qdd_) in enumerate(zip(Q, QD, QDD)):
        assert CHK.relative_error(tau[k], A.tau(q, qd, qdd_)) < tol
        for ident, name in zip(idents, r.frame_names):
            fid = twin.frames[ident]
            assert CHK.relative_error(module.frame_jacobian(q, name), A.frame_jacobian(fid, q)) < tol
            assert CHK.relative_error(module.frame_drift(q, qd, name), A.frame_drift(fid, q, qd)) < tol


def sp_zero(e) -> bool:
    import sympy as sp

    return sp.sympify(e) == 0


@st.composite
def floating_trees(draw):
    """A random floating-base tree: a random tree (no mimic joint) hung from a base body with a dense
    centre of mass and inertia, frames on the links and sometimes on the base."""
    d = draw(trees())
    for link in d["links"]:
        link.pop("mimic", None)
    d["name"] = "fuzz_floating"
    d["base"] = {
        "joint": "floating",
        "name": "body",
        "mass": draw(finite(0.5, 10.0)),
        "com": [draw(finite(-0.2, 0.2)) for _ in range(3)],
        "inertia": draw(inertias()),
    }
    if draw(st.booleans()):
        d["frames"].append(
            {"name": "on_body", "link": "body", "origin": {"xyz": [draw(finite(-0.3, 0.3)) for _ in range(3)]}}
        )
    return d


EXAMPLES_FLOATING = {"default": 1, "ci": 20}[PROFILE if PROFILE in ("default", "ci") else "default"]


@settings(max_examples=EXAMPLES_FLOATING, **COMMON)
@given(floating_trees(), st.integers(0, 2**16))
def test_random_floating_trees_all_paths_agree(description, seed):
    """The generated numpy module of a random floating-base tree against the numeric free-flyer
    references (symdyn.verify.floating) and the Pinocchio twin (a JointModelFreeFlyer root):
    τ, M (its cross-branch zeros exact), forward dynamics, Pinocchio's C, A_g, the frames."""
    from symdyn.verify import floating as FL

    r = symdyn.load_robot(description)
    dyn = symdyn.derive(r)
    names = [
        "inverse_dynamics",
        "mass_matrix",
        "forward_dynamics",
        "coriolis_matrix",
        "centroidal_momentum_matrix",
        "center_of_mass",
        *(
            f"{fam}_{i}"
            for i in frame_identifiers(r.frame_names)
            for fam in ("frame_placement", "frame_jacobian", "frame_drift")
        ),
    ]
    specs = function_specs(dyn, names)
    values = CHK.check_values(r)
    x = FL.floating_inputs(r, 3, seed)
    tol = max(1e-10, 100 * dyn.structure.largest)
    with tempfile.TemporaryDirectory(prefix="symdyn-fuzz-") as tmp:
        path = Path(tmp) / "fuzz_floating_dynamics.py"
        path.write_text(render_python(dyn, specs))
        module = load_module(path)
    Q, QD, QDD = x["q"], x["qd"], x["qdd"]
    tau = module.inverse_dynamics(Q, QD, QDD)
    assert CHK.relative_error(tau, FL.floating_reference(r, values, "inverse_dynamics", x)) < tol
    M = module.mass_matrix(Q)
    assert CHK.relative_error(M, FL.floating_reference(r, values, "mass_matrix", x)) < tol
    for i in range(r.nv):
        for j in range(r.nv):
            if not dyn.related(i, j):
                assert np.all(M[:, i, j] == 0.0), (i, j)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    qdd, status = module.forward_dynamics(Q, QD, tau)
    assert np.all(status == 0) and np.all(np.abs(qdd - QDD).max(axis=1) <= 1e-9 * np.maximum(1.0, np.linalg.cond(M)))
    for name in ("coriolis_matrix", "centroidal_momentum_matrix", "center_of_mass"):
        got = getattr(module, name)(Q, QD) if name == "coriolis_matrix" else getattr(module, name)(Q)
        assert CHK.relative_error(got, FL.floating_reference(r, values, name, x)) < max(tol, 1e-9), name
    for name in r.frame_names:
        for k, (q, qd) in enumerate(zip(Q, QD)):
            ident = dict(zip(r.frame_names, frame_identifiers(r.frame_names)))[name]
            for fam, got in (
                ("frame_placement", module.frame_placement(q, name)),
                ("frame_jacobian", module.frame_jacobian(q, name)),
                ("frame_drift", module.frame_drift(q, qd, name)),
            ):
                ref = FL.floating_reference(
                    r, values, frame_function(fam, ident), {key: v[k : k + 1] for key, v in x.items()}
                )[0]
                assert CHK.relative_error(got, ref) < max(tol, 1e-9), (fam, name)
    try:
        from symdyn.verify import pinocchio_twin as PT

        twin = PT.twin(r, values)
    except ImportError:
        return
    table = PT.functions(twin)
    # Pinocchio's crba (and so C and A_g) needs every subtree's joints numbered contiguously (depth first);
    # a description may list a tree in another parents-first order, which rnea and the frames take as it is
    topology = dyn.chain.topology
    depth_first = all(
        sorted(k for k in range(r.dof) if topology.is_ancestor(i, k))
        == list(range(i, i + sum(topology.is_ancestor(i, k) for k in range(r.dof))))
        for i in range(r.dof)
    )
    for k in range(len(Q)):
        state = {key: np.asarray(v[k], float) for key, v in x.items()}
        assert CHK.relative_error(tau[k], table["inverse_dynamics"](state)) < tol
        if depth_first:
            assert CHK.relative_error(M[k], table["mass_matrix"](state)) < tol
            assert CHK.relative_error(module.coriolis_matrix(Q[k], QD[k]), table["coriolis_matrix"](state)) < tol
            assert (
                CHK.relative_error(module.centroidal_momentum_matrix(Q[k]), table["centroidal_momentum_matrix"](state))
                < tol
            )
        for ident, name in zip(frame_identifiers(r.frame_names), r.frame_names):
            assert CHK.relative_error(module.frame_jacobian(Q[k], name), table[f"frame_jacobian_{ident}"](state)) < tol
            assert CHK.relative_error(module.frame_drift(Q[k], QD[k], name), table[f"frame_drift_{ident}"](state)) < tol
