"""Run the CasADi and MATLAB/Octave targets at many states, for ``symdyn check`` and the tests.

Both give what :meth:`symdyn.verify.check.CLibrary.call` gives: for a function and inputs of
shape (N, size), its outputs (each of shape (N, *array shape)) and statuses (N,).
"""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import sympy as sp

from ..model import Robot

__all__ = ["CasadiRunner", "OctaveRunner", "find_octave"]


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

    def run(self, inputs: Mapping[str, np.ndarray], values: Mapping[sp.Symbol, float], workdir: Path,
            timeout: float = 600.0) -> dict[str, tuple[list[np.ndarray], np.ndarray]]:
        """{function: (outputs, statuses)} for every spec at every state of ``inputs``."""
        from ..codegen.render import _template

        workdir.mkdir(parents=True, exist_ok=True)
        keys = [k for k in ("q", "qd", "qdd", "tau", "f_tip")]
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
        script = _template("matlab/driver.m.j2").render(
            folder=str(Path(self.folder).resolve()), name=self.robot.name, functions=self.specs, params=params,
            data=str(data_path.resolve()), out=str(out_path.resolve()), columns=columns, count=len(data))
        driver = workdir / "symdyn_check_driver.m"
        driver.write_text(script)
        proc = subprocess.run([self.octave, "--no-gui", "--no-window-system", "--norc", "--quiet", str(driver)],
                              capture_output=True, text=True, timeout=timeout, cwd=workdir)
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
                o[k] = numbers[at:at + a.size].reshape(a.shape) if a.size else 0.0
                at += a.size
        return results
