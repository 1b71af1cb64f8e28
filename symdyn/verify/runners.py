"""Run every target's generated code at many states, for ``symdyn check`` and the tests.

Each runner gives what :meth:`symdyn.verify.check.CLibrary.call` gives: for a function and
inputs of shape (N, size), its outputs (each of shape (N, *array shape)) and statuses (N,).

:data:`RUNNERS` is the registry ``symdyn check`` reads, one :class:`Runner` per target it can
compare (``c``, ``python``, ``cpp``, ``casadi``, ``matlab``): the column title, what the target
needs on the machine, and how to start it on the generated files. A new target that
``symdyn check`` should compare is its runner here and one line in :data:`RUNNERS`.
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np
import sympy as sp

from ..model import Robot

__all__ = ["CasadiRunner", "OctaveRunner", "find_octave", "Runner", "Setup", "RUNNERS", "EXTRA_TARGETS"]


def find_octave() -> str | None:
    """``octave-cli`` (GNU Octave without its GUI), or ``octave``; None when neither is installed."""
    return shutil.which("octave-cli") or shutil.which("octave")


@dataclass
class CasadiRunner:
    """The builders of a generated ``NAME_casadi.py`` (imported), evaluated numerically."""

    module: object
    specs: Mapping
    kind: str = "SX"

    def call(self, name: str, inputs: Mapping[str, np.ndarray], values: Sequence[float] | None = None):
        spec = self.specs[name]
        f = getattr(self.module, name)(self.kind)
        count = len(next(iter(inputs.values())))
        outs = [np.zeros((count, *a.shape)) for a in spec.outputs]
        status = np.zeros(count, dtype=int)
        for k in range(count):
            args = [inputs[a.name][k] for a in spec.inputs] + ([list(values)] if values is not None else [])
            got = f.call(args)
            for o, g, a in zip(outs, got, spec.outputs):
                o[k] = np.array(g, dtype=float).reshape(a.shape) if a.size else 0.0
            if spec.status:
                status[k] = int(got[-1])
        return outs, status


@dataclass
class OctaveRunner:
    """The functions of a generated ``matlab/`` folder, run by one Octave process per call of
    :meth:`run` (every function at every state)."""

    folder: Path
    robot: Robot
    specs: Sequence
    octave: str

    def run(
        self, inputs: Mapping[str, np.ndarray], values: Mapping[sp.Symbol, float], workdir: Path, timeout: float = 600.0
    ) -> dict[str, tuple[list[np.ndarray], np.ndarray]]:
        """{function: (outputs, statuses)} for every spec at every state of ``inputs``."""
        from ..codegen.render import template

        workdir.mkdir(parents=True, exist_ok=True)
        keys = [k for k in ("q", "qd", "qdd", "tau", "f_tip", "dt") if k in inputs]  # dt: a floating base's integrate
        data = np.concatenate([np.asarray(inputs[k], float) for k in keys], axis=1)
        data_path = workdir / "inputs.txt"
        np.savetxt(data_path, data, fmt="%.17g")
        columns, at = {}, 1
        for k in keys:
            width = np.asarray(inputs[k]).shape[1]
            columns[k] = (at, at + width - 1)
            at += width
        params = [(p.name, repr(float(values[p.symbol]))) for p in self.robot.parameters if p.kind != "constant"]
        out_path = workdir / "outputs.txt"
        script = template("matlab/driver.m.j2").render(
            folder=str(Path(self.folder).resolve()),
            name=self.robot.name,
            functions=self.specs,
            params=params,
            data=str(data_path.resolve()),
            out=str(out_path.resolve()),
            columns=columns,
            count=len(data),
        )
        driver = workdir / "symdyn_check_driver.m"
        driver.write_text(script)
        proc = subprocess.run(
            [self.octave, "--no-gui", "--no-window-system", "--norc", "--quiet", str(driver)],
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=workdir,
        )
        if proc.returncode != 0 or not out_path.is_file():
            raise RuntimeError(f"octave failed ({proc.returncode}): {proc.stderr.strip()[-2000:]}")
        results: dict[str, tuple[list[np.ndarray], np.ndarray]] = {}
        by_name = {s.name: s for s in self.specs}
        for s in self.specs:
            results[s.name] = ([np.zeros((len(data), *a.shape)) for a in s.outputs], np.zeros(len(data), dtype=int))
        for line in out_path.read_text().splitlines():
            fields = line.split()
            name, k, st = fields[0], int(fields[1]) - 1, int(fields[2])
            numbers = np.array([float(x) for x in fields[3:]])
            outs, status = results[name]
            status[k] = st
            at = 0
            for o, a in zip(outs, by_name[name].outputs):
                o[k] = numbers[at : at + a.size].reshape(a.shape) if a.size else 0.0
                at += a.size
        return results


# -- the registry of symdyn check ------------------------------------------------------------------

#: evaluate(spec) -> (outputs, statuses) of one function at every state
Evaluate = Callable[[object], tuple[Sequence[np.ndarray], np.ndarray]]


@dataclass(frozen=True)
class Setup:
    """What a runner starts from: the generated files written in ``workdir`` (``paths``: file
    name -> path), the parameter values and the states (``inputs``: array name -> (N, size))."""

    robot: Robot
    specs: Sequence
    paths: Mapping[str, Path]
    workdir: Path
    values: Mapping[sp.Symbol, float]
    inputs: Mapping[str, np.ndarray]

    def file(self, suffix: str) -> Path:
        return self.paths[f"{self.robot.name}{suffix}"]

    @property
    def param_dict(self) -> dict[str, float]:
        return {p.name: self.values[p.symbol] for p in self.robot.parameters if p.kind != "constant"}


@dataclass(frozen=True)
class Runner:
    """How ``symdyn check`` runs one target.

    title: its column in the table; missing() -> why it cannot run on this machine (the
    install hint), or None; start(setup) -> evaluate (compiles, imports or runs the generated
    code once); stage: its progress stage while starting, if any.
    """

    target: str
    title: str
    missing: Callable[[], str | None]
    start: Callable[[Setup], Evaluate]
    stage: str | None = None


def _c_missing(cxx: bool = False) -> str | None:
    from .toolchain import find_compiler, find_eigen

    if not cxx:
        return None if find_compiler() else "no C compiler found (install gcc or set CC)"
    if find_compiler(cxx=True) is None or find_eigen() is None:
        return "no C++ compiler or no Eigen (apt-get install g++ libeigen3-dev)"
    return None


def _c_start(setup: Setup, target: str = "c") -> Evaluate:
    from .toolchain import compile_library

    header = setup.file("_dynamics.hpp" if target == "cpp" else "_dynamics.h")
    lib = compile_library(header, setup.specs, setup.robot, setup.workdir / target, target=target)
    params = lib.params(setup.robot, setup.values)
    return lambda spec: lib.call(spec.name, setup.inputs, params)


def _numpy_start(setup: Setup) -> Evaluate:
    from ..codegen.modules import load_module

    module = load_module(setup.file("_dynamics.py"))
    params = setup.param_dict or None

    def evaluate(spec):
        got = getattr(module, spec.name)(*(setup.inputs[a.name] for a in spec.inputs), params=params)
        got = list(got) if isinstance(got, tuple) else [got]
        status = np.asarray(got.pop()) if spec.status else np.zeros(len(next(iter(setup.inputs.values()))), dtype=int)
        return got, status

    return evaluate


def _casadi_missing() -> str | None:
    try:
        import casadi  # noqa: F401
    except ImportError:
        return "casadi is not installed (pip install 'symdyn[casadi]')"
    return None


def _casadi_start(setup: Setup) -> Evaluate:
    from ..codegen.modules import load_module

    runner = CasadiRunner(load_module(setup.file("_casadi.py")), {s.name: s for s in setup.specs})
    pvector = list(setup.param_dict.values()) or None
    return lambda spec: runner.call(spec.name, setup.inputs, pvector)


def _octave_start(setup: Setup) -> Evaluate:
    runner = OctaveRunner(setup.workdir / "matlab", setup.robot, setup.specs, find_octave())
    results = runner.run(setup.inputs, setup.values, setup.workdir / "octave")
    return lambda spec: results[spec.name]


#: ``symdyn check``'s targets, in the order of its columns; c and python always run
RUNNERS: dict[str, Runner] = {
    "c": Runner("c", "C", _c_missing, _c_start, stage="compile"),
    "python": Runner("python", "numpy", lambda: None, _numpy_start),
    "cpp": Runner("cpp", "C++", lambda: _c_missing(cxx=True), lambda s: _c_start(s, "cpp"), stage="compile C++"),
    "casadi": Runner("casadi", "CasADi", _casadi_missing, _casadi_start),
    "matlab": Runner(
        "matlab",
        "Octave",
        lambda: None if find_octave() else "GNU Octave not found (apt-get install octave)",
        _octave_start,
        stage="run Octave",
    ),
}
#: the targets ``symdyn check --targets`` adds to c and python
EXTRA_TARGETS: tuple[str, ...] = tuple(t for t in RUNNERS if t not in ("c", "python"))
