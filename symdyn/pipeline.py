"""The whole pipeline in one call: description → derivation → code → files (and the check).

    generate(robot, out_dir)   derive (symdyn.derive), build every target (codegen.emit.build)
                               and write DIR/NAME/... atomically
    check(robot)               Newton–Euler = Lagrange, then every emitted function against the
                               independent numeric references (symdyn.verify.check)
"""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

from .codegen.emit import DEFAULT_TARGETS, Generated, build, prepare_output, write
from .derive import derive
from .kinematics.structure import DEFAULT_TOLERANCE
from .model import Robot

__all__ = ["generate", "check"]


def generate(robot: Robot, out_dir: Path | str, *, method: str = "newton_euler", targets: Sequence[str] = DEFAULT_TARGETS,
             jobs: int | None = 1, tolerance: float = DEFAULT_TOLERANCE, functions: Sequence[str] | None = None,
             create: bool = True) -> tuple[Generated, list[Path]]:
    """Derive ``robot`` and write its targets to ``out_dir/NAME/``; returns (what was built, the files written).

    The output directory is checked before any work (create: make it when missing; False: it
    must exist or have an existing parent, as the CLI's ``-o DIR``). Every file is staged and
    renamed into place only when all are written, so a failure leaves the previous outputs.
    """
    prepare_output(Path(out_dir), robot.name, create=create)
    gen = build(derive(robot, method=method, tolerance=tolerance), targets=targets, jobs=jobs, functions=functions)
    return gen, write(gen, Path(out_dir), create=create)


def check(robot: Robot, **kw):
    """:func:`symdyn.verify.check.check_robot`: both methods agree and every emitted function (C,
    numpy; C++, CasADi, MATLAB with ``targets``) matches the numeric references; a CheckResult."""
    from .verify.check import check_robot

    return check_robot(robot, **kw)
