"""LaTeX in the textbook's notation: golden files, the terms of (6.58) and (6.103) read back, pdflatex."""

import os
import shutil
import subprocess

import pytest
import sympy as sp
from support.latex_parse import LatexParser, entries
from support.shared import ROOT, dynamics, robot

import symdyn
from symdyn.latex.notation import parameter_latex

GOLDEN = ROOT / "tests" / "golden" / "latex"
GOLDEN_ROBOTS = ["planar_2r", "rp_arm", "planar_3r"]


def terms(e: sp.Expr) -> set:
    return set(sp.Add.make_args(sp.expand(e)))


@pytest.mark.parametrize("name", GOLDEN_ROBOTS)
def test_golden_files(name, request):
    text = symdyn.latex(dynamics(name), standalone=True)
    path = GOLDEN / f"{name}.tex"
    if request.config.getoption("--update"):
        path.write_text(text)
        pytest.skip(f"updated {path}")
    assert path.exists(), f"missing {path}: run pytest tests/latex/test_latex.py --update"
    assert text == path.read_text(), (
        f"{path} differs: review, then refresh with pytest tests/latex/test_latex.py --update"
    )


def test_planar_2r_tau_terms_are_those_of_6_58():
    r = robot("planar_2r")
    text = symdyn.latex(dynamics("planar_2r"), what="tau")
    rhs = entries(text, r"\\tau_\{(\d+)\}")
    parser = LatexParser(r)
    m1, m2, l1, l2, g = (r.symbol(x) for x in ("m1", "m2", "l1", "l2", "g"))
    q1, q2 = S_q = sp.symbols("q1 q2", real=True)
    qd1, qd2, qdd1, qdd2 = sp.symbols("qd1 qd2 qdd1 qdd2", real=True)
    s2, c2, c1, c12 = sp.sin(q2), sp.cos(q2), sp.cos(q1), sp.cos(q1 + q2)
    tau1 = (
        m2 * l2**2 * (qdd1 + qdd2)
        + m2 * l1 * l2 * c2 * (2 * qdd1 + qdd2)
        + (m1 + m2) * l1**2 * qdd1
        - m2 * l1 * l2 * s2 * qd2**2
        - 2 * m2 * l1 * l2 * s2 * qd1 * qd2
        + m2 * l2 * g * c12
        + (m1 + m2) * l1 * g * c1
    )
    tau2 = m2 * l1 * l2 * c2 * qdd1 + m2 * l1 * l2 * s2 * qd1**2 + m2 * l2 * g * c12 + m2 * l2**2 * (qdd1 + qdd2)
    assert terms(parser.parse(rhs["\\tau_{1}"])) == terms(tau1)
    assert terms(parser.parse(rhs["\\tau_{2}"])) == terms(tau2)
    assert "c_{12}" in text and "\\dot{\\theta}_{1} \\dot{\\theta}_{2}" in text and "\\ddot{\\theta}_{2}" in text
    del S_q


def test_planar_2r_Gx_terms_are_those_of_6_103():
    r = robot("planar_2r")
    text = symdyn.latex(dynamics("planar_2r"), what="Gx,Mx,Bx")
    parser = LatexParser(r)
    m1, m2, l1, l2, g = (r.symbol(x) for x in ("m1", "m2", "l1", "l2", "g"))
    q1, q2 = sp.symbols("q1 q2", real=True)
    rhs = entries(text, r"G_\{x,(\d+)\}")
    assert terms(parser.parse(rhs["G_{x,1}"])) == terms(m1 * g * sp.cos(q1) / sp.sin(q2) + m2 * g * sp.sin(q1 + q2))
    assert terms(parser.parse(rhs["G_{x,2}"])) == terms(m2 * g * sp.cos(q1 + q2))
    bx = entries(text, r"B_\{x,(\d+)\}")
    assert terms(parser.parse(bx["B_{x,1}"])) == terms(
        -m1 * l1**2 * sp.cos(q2) / sp.sin(q2) - m2 * l1 * l2 * sp.sin(q2)
    )
    assert "\\frac{m_{1}}{s_{2}^{2}} + m_{2}" in text


def test_rp_arm_prismatic_notation_and_6_88():
    r = robot("rp_arm")
    text = symdyn.latex(dynamics("rp_arm"), what="tau")
    for token in ("\\ddot{d}_{2}", "\\dot{d}_{2}", "d_{2}^{2}", "I_{zz1}", "\\dot{\\theta}_{1}^{2}"):
        assert token in text
    parser = LatexParser(r)
    m1, m2, l1, g, Izz1, Izz2 = (r.symbol(x) for x in ("m1", "m2", "l1", "g", "Izz1", "Izz2"))
    t1, d2 = sp.symbols("q1 q2", real=True)
    t1d, d2d, t1dd, d2dd = sp.symbols("qd1 qd2 qdd1 qdd2", real=True)
    tau1 = (
        (m1 * l1**2 + Izz1 + Izz2 + m2 * d2**2) * t1dd + 2 * m2 * d2 * t1d * d2d + (m1 * l1 + m2 * d2) * g * sp.cos(t1)
    )
    tau2 = m2 * d2dd - m2 * d2 * t1d**2 + m2 * g * sp.sin(t1)
    rhs = entries(text, r"\\tau_\{(\d+)\}")
    assert terms(parser.parse(rhs["\\tau_{1}"])) == terms(tau1)
    assert terms(parser.parse(rhs["\\tau_{2}"])) == terms(tau2)


def test_constants_stay_symbols_with_a_table():
    text = symdyn.latex(dynamics("planar_3r"), what="tau,M")
    assert "l_{1}" in text and "m_{3}" in text and "g" in text
    assert "$m_{1}$ & 4.6 & constant" in text and "$g$ & 9.8 & constant" in text
    assert "9.8 " not in text.split("\\end{tabular}")[1]  # values only in the table


@pytest.mark.parametrize(
    "name, expected",
    [
        ("m1", "m_{1}"),
        ("Izz1", "I_{zz1}"),
        ("l2", "l_{2}"),
        ("rho", "\\rho"),
        ("g", "g"),
        ("L1", "L_{1}"),
        ("alpha2", "\\alpha_{2}"),
        ("m_a", "m_{a}"),
        ("payload", "\\mathit{payload}"),
    ],
)
def test_parameter_names(name, expected):
    assert parameter_latex(name) == expected


def test_snippet_has_no_preamble_and_errors():
    text = symdyn.latex(dynamics("one_link"))
    assert "\\documentclass" not in text and "\\begin{align*}" in text
    with pytest.raises(symdyn.SymdynError, match="Mx needs a Cartesian task"):
        symdyn.latex(dynamics("one_link"), what="Mx")
    with pytest.raises(symdyn.SymdynError, match="unknown term 'Q'"):
        symdyn.latex(dynamics("one_link"), what="tau,Q")


def _pdflatex():
    exe = shutil.which("pdflatex")
    if exe is None:
        if os.environ.get("CI"):
            pytest.fail("pdflatex is required in CI (.ci/run installs texlive-latex-base)")
        pytest.skip("pdflatex not installed (apt-get install texlive-latex-base); CI runs this test")
    return exe


@pytest.mark.parametrize(
    "name", ["planar_2r", "rp_arm", "planar_3r", "matlab_3r", "planar_2r_steel", "one_link", "spatial_3dof_std"]
)
def test_standalone_document_compiles(name, tmp_path):
    exe = _pdflatex()
    tex = tmp_path / f"{name}.tex"
    tex.write_text(symdyn.latex(dynamics(name), standalone=True))
    proc = subprocess.run(
        [exe, "-halt-on-error", "-interaction=nonstopmode", tex.name],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert (tmp_path / f"{name}.pdf").stat().st_size > 1000
