"""LaTeX backend: ``NAME_dynamics.tex``, a standalone document of the equations (:mod:`symdyn.latex`)."""

from .. import Backend


def _render(dyn, specs, contexts):
    from ....latex import latex

    return latex(dyn, standalone=True)


BACKEND = Backend("latex", lambda name: f"{name}_dynamics.tex", _render, summary="LaTeX document")
