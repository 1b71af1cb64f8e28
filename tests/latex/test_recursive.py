"""The recursive form (symdyn.latex.recursive): the equations read back and evaluated in order
give the derivation's τ, M and G; auto picks it above 3 dof; every shipped robot's document
compiles, PUMA's within 20 pages."""

import os
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from support.chains import spatial_chain
from support.latex_parse import INTERMEDIATE, LatexParser
from support.shared import ROOT, bind, dynamics, parameter_values, random_states, robot

import symdyn
from symdyn.errors import SymdynError

_ROW = re.compile(r"^(?:(?P<lhs>.+?) &= |&\\quad )(?P<rhs>.*?)(?: \\notag)?(?: \\\\)?$")
_INERTIA = ("xx", "xy", "xz", "yy", "yz", "zz")


def _definitions(text: str) -> list[tuple[str, str]]:
    """(left side, right side) of every align row of the document, continuation lines joined."""
    out: list[list[str]] = []
    for line in text.splitlines():
        m = _ROW.match(line)
        if not m:
            continue
        if m.group("lhs") is not None:
            out.append([m.group("lhs"), m.group("rhs")])
        elif out:
            out[-1][1] += " " + m.group("rhs")
    return [(a, b) for a, b in out]


def _component(name: str, c: str) -> str:
    return name[:-1] + "," + c + "}" if name.endswith("}") else f"{name}_{{{c}}}"


def _components(lhs: str, rhs: str) -> list[tuple[str, str]]:
    """A column written as a (transposed) bmatrix, or J's 3 × 3, as one definition a component."""
    if not rhs.startswith("\\begin{bmatrix}"):
        return [(lhs, rhs)]
    body = re.sub(r"\\end\{bmatrix\}(\^\{T\})?$", "", rhs[len("\\begin{bmatrix}") :]).strip()
    rows = [[e.strip() for e in r.split("&")] for r in body.split("\\\\")]
    if len(rows) == 3:  # J
        cells = [rows[0][0], rows[0][1], rows[0][2], rows[1][1], rows[1][2], rows[2][2]]
        return [(_component(lhs, c), e) for c, e in zip(_INERTIA, cells)]
    return [(_component(lhs, c), e) for c, e in zip("xyz", rows[0])]


def _evaluate(text: str, r: symdyn.Robot, point: dict) -> dict[str, float]:
    """Every name the document defines, evaluated in its order at ``point`` (symbols → numbers)."""
    parser = LatexParser(r)
    values: dict[str, float] = {}
    for lhs, rhs in _definitions(text):
        for name, entry in _components(lhs, rhs):
            expr = parser.parse(entry)
            known = {s: values[s.name] if s.name in values else point[s] for s in expr.free_symbols}
            values[name] = float(expr.xreplace(known))
    return values


def _check(r: symdyn.Robot, dyn: symdyn.Dynamics, text: str, states: int = 3):
    values = parameter_values(r)
    n = r.dof
    q, qd, qdd = random_states(n, states, seed=7)
    for k in range(states):
        point = {s: float(v) for s, v in bind(dyn, values, q[k], qd[k], qdd[k]).items() if isinstance(s, sp.Symbol)}
        got = _evaluate(text, r, point)
        num = lambda e: float(sp.sympify(e).xreplace(point))  # noqa: E731
        M = np.array([[num(dyn.M[i, j]) for j in range(n)] for i in range(n)])
        G = np.array([num(e) for e in dyn.G])
        tau = M @ qdd[k] + np.array([num(e) for e in dyn.V]) + G + np.array([num(e) for e in dyn.F])
        scale = max(1.0, np.abs(tau).max())
        for i in range(n):
            assert got[f"\\tau_{{{i + 1}}}"] == pytest.approx(tau[i], rel=1e-8, abs=1e-8 * scale), (i, k)
            assert got[f"G_{{{i + 1}}}"] == pytest.approx(G[i], rel=1e-8, abs=1e-9 * scale), (i, k)
            for j in range(i, n):
                key = f"M_{{{i + 1}{j + 1}}}" if n < 10 else f"M_{{{i + 1},{j + 1}}}"
                assert got.get(key, 0.0) == pytest.approx(M[i, j], rel=1e-8, abs=1e-9 * np.abs(M).max()), (i, j, k)


@pytest.mark.parametrize("name", ["puma560", "stanford_arm"])
def test_recursive_form_evaluates_to_the_dynamics(name):
    """PUMA (revolute, Craig's frames) and the Stanford arm (a prismatic joint, 6.33-6.35)."""
    r = robot(name)
    text = symdyn.latex(dynamics(name), standalone=True)
    assert "Outward iterations" in text and "Composite bodies" in text
    _check(r, dynamics(name), text)


def test_recursive_form_of_a_dense_chain_with_friction():
    """Full inertia tensors, centres of mass off every axis, a prismatic joint and friction."""
    r = symdyn.load_robot(spatial_chain(4, seed=3, prismatic=(2,)))
    dyn = symdyn.derive(r)
    text = symdyn.latex(dyn, form="recursive")
    assert "Friction" in text
    _check(r, dyn, text, states=2)


@pytest.mark.slow
def test_recursive_form_of_a_tree():
    """A branching robot: the inward iterations sum over the children (6.51-6.52)."""
    from support.urdf_models import example_robot_data_dir

    try:
        example_robot_data_dir()
    except Exception as exc:  # noqa: BLE001 - the verify extra brings the URDFs
        pytest.skip(f"example-robot-data not installed: {exc}")
    from support.urdf_models import example_tree

    r, _, _ = example_tree("allegro")
    dyn = symdyn.derive(r)
    text = symdyn.latex(dyn, form="recursive", what="tau,G")
    _check_tau_g(r, dyn, text)


def _check_tau_g(r, dyn, text):
    values = parameter_values(r)
    q, qd, qdd = random_states(r.dof, 1, seed=5)
    point = {s: float(v) for s, v in bind(dyn, values, q[0], qd[0], qdd[0]).items() if isinstance(s, sp.Symbol)}
    got = _evaluate(text, r, point)
    num = lambda e: float(sp.sympify(e).xreplace(point))  # noqa: E731
    M = np.array([[num(dyn.M[i, j]) for j in range(r.dof)] for i in range(r.dof)])
    expected = (
        M @ qdd[0]
        + np.array([num(e) for e in dyn.V])
        + np.array([num(e) for e in dyn.G])
        + np.array([num(e) for e in dyn.F])
    )
    for i in range(r.dof):
        assert got[f"\\tau_{{{i + 1}}}"] == pytest.approx(expected[i], rel=1e-8, abs=1e-9), i
        assert got[f"G_{{{i + 1}}}"] == pytest.approx(num(dyn.G[i]), rel=1e-8, abs=1e-9), i


def test_auto_form_and_its_choices():
    puma = dynamics("puma560")
    assert symdyn.latex(puma) == symdyn.latex(puma, form="recursive")
    assert "Outward iterations" not in symdyn.latex(dynamics("planar_3r"))  # the textbook robots stay closed
    closed = symdyn.latex(dynamics("planar_2r"), form="recursive", what="tau")
    assert "{}^{2}\\omega_{2}" in closed and "\\tau_{2}" in closed
    with pytest.raises(SymdynError, match="B has no recursive form"):
        symdyn.latex(puma, form="recursive", what="tau,B")
    with pytest.raises(SymdynError, match="unknown form 'short'"):
        symdyn.latex(puma, form="short")


def test_names_are_defined_once_and_before_use():
    text = symdyn.latex(dynamics("puma560"))
    lhs = [name for a, b in _definitions(text) for name, _ in _components(a, b)]
    assert len(lhs) == len(set(lhs))
    defined: set[str] = set()
    for a, b in _definitions(text):
        for name, entry in _components(a, b):
            for used in INTERMEDIATE.findall(entry):
                assert used in defined, f"{used} used by {name} before it is defined"
            defined.add(name)


def _pdflatex():
    exe = shutil.which("pdflatex")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("pdflatex is required in CI (.ci/run installs texlive-latex-base)")
        pytest.skip("pdflatex not installed (apt-get install texlive-latex-base); CI runs this test")
    return exe


SHIPPED = sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_robot_compiles(name, tmp_path):
    """``symdyn latex ROBOT --standalone`` through pdflatex, with no line wider than the page
    in the equations; PUMA's τ, M and G within 20 pages."""
    exe = _pdflatex()
    tex = tmp_path / f"{name}.tex"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "symdyn",
            "latex",
            str(ROOT / "robots" / f"{name}.yaml"),
            "--standalone",
            "-o",
            str(tex),
            "--quiet",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    run = subprocess.run(
        [exe, "-halt-on-error", "-interaction=nonstopmode", tex.name],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stdout[-3000:]
    pages = int(re.search(r"Output written on .*?\((\d+) pages?", run.stdout).group(1))
    if name == "puma560":
        assert pages <= 20
    log = (tmp_path / f"{name}.log").read_text(errors="replace")
    wide = [float(w) for w in re.findall(r"Overfull \\hbox \((\d+(?:\.\d+)?)pt too wide\) detected", log)]
    assert not wide, f"equations wider than the page by {max(wide)} pt"
