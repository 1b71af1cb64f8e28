"""report.json: robot, structure recovery and the operation counts of every function
(:func:`symdyn.codegen.emit.report`)."""

from .. import Backend


def _render(dyn, specs, contexts):
    from ...emit import report

    return report(dyn, specs)


BACKEND = Backend("report", lambda name: "report.json", _render, summary="operation counts (JSON)")
