"""The C and C++ toolchain of the checks: the system compilers, Eigen's headers, and a ctypes
driver compiled for a generated header (:func:`compile_library`, the flags of the contract)."""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess
import sys
import uuid
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
import sympy as sp

from ..model import Robot

__all__ = ["C_FLAGS", "CXX_FLAGS", "FLOAT_FLAGS", "find_compiler", "find_eigen", "CLibrary", "compile_library"]

C_FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2"]
CXX_FLAGS = ["-std=c++17", "-Wall", "-Wextra", "-Werror"]
#: a float build must compute in float: no double literal or promotion anywhere
FLOAT_FLAGS = ["-Wdouble-promotion", "-Wfloat-conversion"]


def find_compiler(cxx: bool = False) -> str | None:
    """The system C (or C++) compiler: $CC/$CXX, else cc/gcc/clang (c++/g++/clang++)."""
    env = os.environ.get("CXX" if cxx else "CC")
    names = [env] if env else []
    names += ["c++", "g++", "clang++"] if cxx else ["cc", "gcc", "clang"]
    for name in names:
        path = shutil.which(name) if name else None
        if path:
            return path
    return None


@dataclass
class CLibrary:
    """A compiled driver: call(function name, inputs) -> (outputs, status)."""

    lib: ctypes.CDLL
    specs: dict
    real: type
    params_type: type | None
    path: Path

    def params(self, robot: Robot, values: Mapping[sp.Symbol, float]):
        if self.params_type is None:
            return None
        p = self.params_type()
        for prm in robot.parameters:
            if prm.kind != "constant":
                setattr(p, prm.name, values[prm.symbol])
        return p

    def call(self, name: str, inputs: Mapping[str, np.ndarray], params=None) -> tuple[list[np.ndarray], np.ndarray]:
        """Run function ``name`` at every state: inputs[name] has shape (N, size)."""
        spec = self.specs[name]
        fn = getattr(self.lib, f"symdyn_{name}")
        dtype = np.float32 if self.real is ctypes.c_float else np.float64
        count = len(next(iter(inputs.values())))
        outs = [np.zeros((count, a.size), dtype=dtype) for a in spec.outputs]
        status = np.zeros(count, dtype=int)
        ptr = ctypes.POINTER(self.real)
        for k in range(count):
            args = []
            keep = []
            for a in spec.inputs:
                arr = np.ascontiguousarray(inputs[a.name][k], dtype=dtype)
                keep.append(arr)
                args.append(arr.ctypes.data_as(ptr))
            if self.params_type is not None:
                args.append(ctypes.byref(params))
            row = [np.zeros(max(a.size, 1), dtype=dtype) for a in spec.outputs]
            args += [r.ctypes.data_as(ptr) for r in row]
            status[k] = fn(*args)
            for o, r, a in zip(outs, row, spec.outputs):
                o[k] = r[: a.size]
        shaped = [o.reshape(count, *a.shape) for o, a in zip(outs, spec.outputs)]
        return [s.astype(np.float64) for s in shaped], status


def find_eigen() -> Path | None:
    """Eigen's include directory (the one holding ``Eigen/Core``): $EIGEN3_INCLUDE_DIR, the
    system's (``apt-get install libeigen3-dev``), or a copy shipped in an installed wheel."""
    candidates = [os.environ.get("EIGEN3_INCLUDE_DIR", ""), "/usr/include/eigen3", "/usr/local/include/eigen3"]
    for site in map(Path, sys.path):
        candidates += [site / "cmeel.prefix" / "include" / "eigen3", site / "casadi" / "include" / "eigen3"]
    for c in candidates:
        if c and (Path(c) / "Eigen" / "Core").is_file():
            return Path(c)
    return None


def compile_library(
    header: Path,
    gen_specs,
    robot: Robot,
    workdir: Path,
    *,
    use_float: bool = False,
    cxx: bool = False,
    target: str = "c",
) -> CLibrary:
    """Compile a ctypes driver for ``header`` (the flags of the contract, plus -shared -fPIC).

    target "c": the C header (compiled as C, or as C++ with ``cxx``); "cpp": the C++ header,
    whose Eigen functions the driver calls (C++17, needs Eigen: :func:`find_eigen`)."""
    from ..codegen.render import template  # templates own the driver layout

    cxx = cxx or target == "cpp"
    compiler = find_compiler(cxx)
    if compiler is None:
        raise FileNotFoundError(
            f"no {'C++' if cxx else 'C'} compiler found (install {'g++' if cxx else 'gcc'} or set "
            f"{'CXX' if cxx else 'CC'})"
        )
    extra = []
    if target == "cpp":
        eigen = find_eigen()
        if eigen is None:
            raise FileNotFoundError("Eigen not found (apt-get install libeigen3-dev, or set EIGEN3_INCLUDE_DIR)")
        extra = ["-isystem", str(eigen)]
    workdir.mkdir(parents=True, exist_ok=True)
    tag = uuid.uuid4().hex[:8]
    src = workdir / f"driver_{robot.name}_{tag}.{'cpp' if cxx else 'c'}"
    has_params = any(p.kind != "constant" for p in robot.parameters)
    text = template("cpp/driver.cpp.j2" if target == "cpp" else "c/driver.c.j2").render(
        name=robot.name,
        NAME=robot.name.upper(),
        header=str(Path(header).resolve()),
        functions=gen_specs,
        with_params=has_params,
        use_float=use_float,
        cxx=cxx,
    )
    src.write_text(text)
    lib_path = workdir / f"lib_{robot.name}_{tag}.so"
    flags = (CXX_FLAGS if cxx else C_FLAGS) + (FLOAT_FLAGS if use_float else []) + extra
    cmd = [compiler, *flags, "-shared", "-fPIC", str(src), "-o", str(lib_path), "-lm"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"compilation failed: {' '.join(cmd)}\n{proc.stderr}")
    lib = ctypes.CDLL(str(lib_path))
    real = ctypes.c_float if use_float else ctypes.c_double
    params_type = None
    if has_params:
        fields = [(p.name, real) for p in robot.parameters if p.kind != "constant"]
        params_type = type(f"{robot.name}_params", (ctypes.Structure,), {"_fields_": fields})
        lib.symdyn_params_default.restype = params_type
    for s in gen_specs:
        getattr(lib, f"symdyn_{s.name}").restype = ctypes.c_int
    return CLibrary(lib=lib, specs={s.name: s for s in gen_specs}, real=real, params_type=params_type, path=lib_path)
