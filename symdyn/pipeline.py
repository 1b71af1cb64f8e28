"""The whole pipeline in one call: description → derivation → code → files (and the check).

load_robot(source)         read the description (symdyn.description), then the checks that
                           need the robot's numbers (a singular M: symdyn.verify.model)
generate(robot, out_dir)   derive (symdyn.derive), build every target (codegen.emit.build)
                           and write DIR/NAME/... atomically
check(robot)               Newton–Euler = Lagrange, then every emitted function against the
                           independent numeric references (symdyn.verify.check)
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path
from typing import Mapping, Sequence

from .codegen.emit import DEFAULT_TARGETS, Generated, build, prepare_output
from .codegen.files import write_directory_atomic
from .derive import derive
from .description.load import read_robot
from .model import Robot

__all__ = ["load_robot", "generate", "check"]


def load_robot(source: str | os.PathLike | bytes | Mapping, *, strict: bool = False) -> Robot:
    """Load a robot description from a path, YAML text, bytes or a mapping.

    The description's own checks (:func:`symdyn.description.load.read_robot`), then those that
    need its numbers: a mass matrix that is singular at a random configuration is a warning
    (:func:`symdyn.verify.model.singular_mass_matrix`), as are the description's suspicious values.

    Raises:
        SymdynError: on any invalid input (and on the first warning when ``strict``).
    """
    from .verify.model import singular_mass_matrix

    robot = read_robot(source)
    singular = singular_mass_matrix(robot)
    if singular is not None:
        robot = dataclasses.replace(robot, warnings=robot.warnings + (singular,))
    if strict and robot.warnings:
        raise robot.warnings[0].as_error()
    return robot


def generate(
    robot: Robot,
    out_dir: Path | str,
    *,
    method: str = "newton_euler",
    targets: Sequence[str] = DEFAULT_TARGETS,
    jobs: int | None = 1,
    tolerance: float | None = None,
    functions: Sequence[str] | None = None,
    create: bool = True,
    bundles: Sequence = (),
) -> tuple[Generated, list[Path]]:
    """Derive ``robot`` and write its targets to ``out_dir/NAME/``; returns (what was built, the files written).

    The output directory is checked before any work (create: make it when missing; False: it
    must exist or have an existing parent, as the CLI's ``-o DIR``). Each target's files are
    written as soon as that target is rendered, as one set (staged, then renamed into place), so
    an interrupt or a failure keeps the targets already finished and the previous files of the
    others, never part of a target.
    """
    directory = Path(out_dir) / robot.name
    prepare_output(Path(out_dir), robot.name, create=create)
    written: list[Path] = []

    def finished(target: str, texts: dict[str, str]) -> None:
        written.extend(write_directory_atomic(directory, texts))

    gen = build(
        derive(robot, method=method, tolerance=tolerance),
        targets=targets,
        jobs=jobs,
        functions=functions,
        bundles=bundles,
        on_target=finished,
    )
    return gen, written


def check(robot: Robot, **kw):
    """:func:`symdyn.verify.check.check_robot`: both methods agree and every emitted function (C,
    numpy; C++, CasADi, MATLAB with ``targets``) matches the numeric references; a CheckResult."""
    from .verify.check import check_robot

    return check_robot(robot, **kw)
