"""Output backends: one entry per ``--targets`` name.

A backend is its config (the template under the top-level ``templates/`` that owns the file's
layout, the file name, whether it needs the printed function contexts of
:func:`symdyn.codegen.render.function_context`) and a render function. The code generator
(:func:`symdyn.codegen.emit.build`) renders the chosen targets in the registry's order; adding
a target is its module here, its templates folder and one line in :data:`BACKENDS`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from ...result import Dynamics

__all__ = ["Backend", "BACKENDS", "TARGETS", "backend"]


@dataclass(frozen=True)
class Backend:
    """One output target.

    target: the ``--targets`` name; stage: its progress stage (``emit_<target>``);
    file_name(robot name) -> the file written under ``DIR/NAME/``;
    printed: it renders the function contexts (printed code) shared by the code targets;
    render(dynamics, specs, contexts) -> the file's text (contexts is None when not printed).
    """

    target: str
    file_name: Callable[[str], str]
    render: Callable[[Dynamics, Sequence, list | None], str]
    printed: bool = True
    summary: str = ""

    @property
    def stage(self) -> str:
        return f"emit_{self.target}"


def _c():
    from . import c

    return c.BACKEND


def _python():
    from . import numpy

    return numpy.BACKEND


def _cpp():
    from . import cpp

    return cpp.BACKEND


def _latex():
    from . import latex

    return latex.BACKEND


def _report():
    from . import report

    return report.BACKEND


#: the registry, in emission order (lazy: a backend module is imported when first used)
BACKENDS: dict[str, Callable[[], Backend]] = {"c": _c, "python": _python, "cpp": _cpp, "latex": _latex, "report": _report}
TARGETS: tuple[str, ...] = tuple(BACKENDS)


def backend(target: str) -> Backend:
    """The backend of a ``--targets`` name (KeyError for an unknown one)."""
    return BACKENDS[target]()
