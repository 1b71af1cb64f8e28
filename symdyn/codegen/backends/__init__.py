"""Output backends: one entry per ``--targets`` name.

A backend is its config (the template under the top-level ``templates/<target>/`` that owns the
file's layout, the file name), its printer, the context of one function (:attr:`Backend.context`:
the target-neutral body of :func:`symdyn.codegen.body.body` printed and named for the target) and
a render function. The code generator
(:func:`symdyn.codegen.emit.build`) renders the chosen targets in the registry's order; adding
a target is its module here, its templates folder and one line in :data:`_MODULES` (and, for
``symdyn check`` to compare it, its runner in :data:`symdyn.verify.runners.RUNNERS`).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable, Sequence

from ...result import Dynamics

__all__ = ["Backend", "TARGETS", "backend"]


@dataclass(frozen=True)
class Backend:
    """One output target.

    target: the ``--targets`` name; stage: its progress stage (``emit_<target>``);
    file_name(robot name) -> the file written under ``DIR/NAME/``;
    render(dynamics, specs, contexts) -> the file's text (contexts: one per spec, or None to build them).
    """

    target: str
    file_name: Callable[[str], str]
    render: Callable[[Dynamics, Sequence, list | None], str]
    summary: str = ""
    #: the function's template values: context(dynamics, spec) -> dict (plain data, built in the
    #: parallel workers); None: the backend renders from the specs alone
    context: Callable[[Dynamics, object], dict] | None = None
    #: render with the contexts of another target (cpp: those of c)
    context_of: str | None = None
    #: refuses, before any work, a robot the target cannot take (names it reserves): check(dynamics, function names)
    check: Callable[[Dynamics, Sequence[str]], None] | None = None
    #: several files (matlab: one per function): files(dynamics, specs) -> {path under DIR/NAME/: text};
    #: then ``render`` is not used
    files: Callable[[Dynamics, Sequence, list | None], dict[str, str]] | None = None

    def texts(self, dyn: Dynamics, specs: Sequence, contexts: list | None) -> dict[str, str]:
        """The files of this target: {path under ``DIR/NAME/``: text}."""
        if self.files is not None:
            return self.files(dyn, specs, contexts)
        return {self.file_name(dyn.robot.name): self.render(dyn, specs, contexts)}

    @property
    def context_key(self) -> str | None:
        """The target whose contexts this backend renders (None: it needs none)."""
        if self.context_of is not None:
            return self.context_of
        return self.target if self.context is not None else None

    @property
    def stage(self) -> str:
        return f"emit_{self.target}"


#: the registry, in emission order: ``--targets`` name -> its module under this package (imported
#: when first used, so that a target's dependencies load only when it is chosen)
_MODULES: dict[str, str] = {
    "c": "c",
    "python": "numpy",
    "cpp": "cpp",
    "casadi": "casadi",
    "matlab": "matlab",
    "report": "report",
    "latex": "latex",
}  # the document, the slowest, last
TARGETS: tuple[str, ...] = tuple(_MODULES)


def backend(target: str) -> Backend:
    """The backend of a ``--targets`` name (KeyError for an unknown one)."""
    return importlib.import_module(f"{__name__}.{_MODULES[target]}").BACKEND
