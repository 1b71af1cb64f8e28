"""From a robot to files: derive, build the function specs, render every target, write atomically."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

from .._version import __version__
from ..derive import derive
from ..model import Robot
from ..result import Dynamics
from .files import ensure_directory, write_atomic
from .render import render_c, render_python
from .spec import FunctionSpec, function_specs

__all__ = ["TARGETS", "Generated", "generate", "report", "build"]

TARGETS = ("c", "python", "report", "latex")
DEFAULT_TARGETS = ("c", "python", "report")


@dataclass
class Generated:
    """What one robot's emission produced."""

    robot: Robot
    dynamics: Dynamics
    specs: list[FunctionSpec]
    texts: dict[str, str]  # file name -> content
    seconds: dict[str, float] = field(default_factory=dict)


def report(dyn: Dynamics, specs: Sequence[FunctionSpec], seconds: dict[str, float]) -> str:
    """report.json: robot, dof, version, method, stage seconds, op counts per function."""
    functions = {}
    for s in specs:
        c = s.ops().as_dict()
        c["temporaries"] = s.temporaries
        functions[s.name] = c
    data = {
        "robot": dyn.robot.name,
        "dof": dyn.dof,
        "symdyn_version": __version__,
        "method": dyn.method,
        "derivation_seconds": {k: round(v, 4) for k, v in seconds.items()},
        "functions": functions,
    }
    return json.dumps(data, indent=2, sort_keys=False) + "\n"


def build(robot: Robot, *, method: str = "newton_euler", targets: Sequence[str] = DEFAULT_TARGETS,
          progress: Callable[[str, float], None] | None = None) -> Generated:
    """Derive and render in memory (nothing is written)."""
    seconds: dict[str, float] = {}

    def stage(name: str, start: float) -> None:
        seconds[name] = time.perf_counter() - start
        if progress:
            progress(name, seconds[name])

    t = time.perf_counter()
    dyn = derive(robot, method=method)
    for k, v in dyn.stage_seconds.items():
        seconds[k] = v
        if progress:
            progress(k, v)
    t = time.perf_counter()
    specs = function_specs(dyn)
    stage("optimize", t)
    texts: dict[str, str] = {}
    name = robot.name
    if "c" in targets:
        t = time.perf_counter()
        texts[f"{name}_dynamics.h"] = render_c(dyn, specs)
        stage("emit_c", t)
    if "python" in targets:
        t = time.perf_counter()
        texts[f"{name}_dynamics.py"] = render_python(dyn, specs)
        stage("emit_python", t)
    if "latex" in targets:
        from ..latex import latex

        t = time.perf_counter()
        texts[f"{name}_dynamics.tex"] = latex(dyn, standalone=True)
        stage("emit_latex", t)
    if "report" in targets:
        texts["report.json"] = report(dyn, specs, seconds)
    return Generated(robot, dyn, specs, texts, seconds)


def generate(robot: Robot, out_dir: Path, **kw) -> tuple[Generated, list[Path]]:
    """Build and write ``out_dir/NAME/…`` atomically; returns the files written."""
    gen = build(robot, **kw)
    ensure_directory(Path(out_dir))
    target = Path(out_dir) / robot.name
    ensure_directory(target)
    written = []
    for fname, text in gen.texts.items():
        path = target / fname
        write_atomic(path, text)
        written.append(path)
    return gen, written
