"""Speed: symdyn's generated C (and numpy) against Pinocchio, side by side in one run.

Run:  .venv/bin/python benchmarks/speed.py [--robots puma560 panda] [--urdf panda_hand icub_left_arm ...] [--states 1000]

Needs the ``bench`` extra (``pip install '.[bench]'``: Pinocchio's ``pin`` wheel with its
C++ headers, and Eigen's headers from ``cmeel-eigen``; Debian's libeigen3-dev works too)
and a C++17 compiler (``g++``, or ``$CXX``).

C/C++: for every robot the generated header (``symdyn derive``, numeric parameters) and a
Pinocchio model built joint by joint from symdyn's Pinocchio twin
(:mod:`symdyn.verify.pinocchio_twin`) go into ONE C++ driver
(``benchmarks/speed_driver.cpp.j2``), compiled with ``-O3 -march=native`` (Pinocchio
header-only, so that it is inlined and tuned for this machine just as the generated code).
Both sides run on the same 1,000 random states (fixed seed). The timings are interleaved:
each of the runs (default 15) times symdyn's function, then Pinocchio's, each repeating all
states until it lasts a minimum time, so that a busy moment of the machine falls on both;
the table gives the medians over the runs and the median of the per-run ratios with its
smallest and largest value. The outputs feed a checksum that is printed, so nothing is
optimised away, and the largest difference between the two sides is printed too. For
``crba`` and ``aba`` the faster (by median) of Pinocchio's LOCAL and WORLD conventions is the
baseline. Joint friction is left out of the compared models (Pinocchio's algorithms have
none); the drives' armature is in both (``model.armature``).

``--urdf NAME`` adds whole robots of example-robot-data as ``symdyn import-urdf`` takes them
(:data:`symdyn.verify.pinocchio_twin.EXAMPLE_ROBOTS`: grippers locked and merged, structure
recovered, the joint frames chosen by the derivation).

numpy: the generated module's ``inverse_dynamics`` on 10,000 states in one batched call
against a Python loop over ``pinocchio.rnea`` on the same states, interleaved the same way.

Targets (issue 8): inverse dynamics >= 3x rnea, mass matrix >= 2x crba, forward dynamics
>= 2x aba, gravity >= 3x computeGeneralizedGravity, batched numpy >= 10x the rnea loop.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import jinja2  # noqa: E402

import symdyn  # noqa: E402
from symdyn.codegen.emit import build  # noqa: E402
from symdyn.verify import check as CHK  # noqa: E402

TARGETS = {"inverse_dynamics": 3.0, "mass_matrix": 2.0, "forward_dynamics": 2.0, "gravity_terms": 3.0, "dynamics_terms": None}
NUMPY_TARGET = 10.0
DEFINES = ("BOOST_MPL_LIMIT_LIST_SIZE=30", "BOOST_MPL_LIMIT_VECTOR_SIZE=30", "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
           "BOOST_FUSION_INVOKE_MAX_ARITY=12", "NDEBUG")


def _num(x: float) -> str:
    return repr(float(x))


def include_dirs() -> list[Path]:
    """Pinocchio's headers (the pin wheel's cmeel prefix) and Eigen's (cmeel-eigen or Debian)."""
    dirs = []
    for entry in sys.path:
        prefix = Path(entry) / "cmeel.prefix" / "include"
        if (prefix / "pinocchio").is_dir():
            dirs.append(prefix)
            if (prefix / "eigen3" / "Eigen").is_dir():
                dirs.append(prefix / "eigen3")
            break
    if not dirs:
        raise SystemExit("Pinocchio's C++ headers not found: pip install '.[bench]' (the pin wheel)")
    if len(dirs) == 1:
        if Path("/usr/include/eigen3/Eigen").is_dir():
            dirs.append(Path("/usr/include/eigen3"))
        else:
            raise SystemExit("Eigen headers not found: pip install cmeel-eigen (or apt install libeigen3-dev)")
    return dirs


def model_context(robot, prefix: str) -> dict:
    """The twin's joints as numbers for the driver template."""
    from symdyn.verify import pinocchio_twin as PT

    t = PT.twin(robot)
    m = t.model
    joints = []
    names = {"RZ": "pinocchio::JointModelRZ()", "PZ": "pinocchio::JointModelPZ()", "RX": "pinocchio::JointModelRX()",
             "RY": "pinocchio::JointModelRY()", "PX": "pinocchio::JointModelPX()", "PY": "pinocchio::JointModelPY()"}
    for j in range(1, m.njoints):
        jm = m.joints[j]
        short = jm.shortname().replace("JointModel", "")
        if short in names:
            model = names[short]
        elif short in ("RevoluteUnaligned", "PrismaticUnaligned", "RUBX"):
            axis = np.asarray(jm.extract().axis if hasattr(jm, "extract") else jm.axis, float)
            model = f"pinocchio::JointModel{short}({', '.join(_num(a) for a in axis)})"
        else:
            raise SystemExit(f"{robot.name}: joint {j} is {short}, not supported by the benchmark driver")
        if m.parents[j] != j - 1:
            raise SystemExit(f"{robot.name}: not a serial chain")
        P = m.jointPlacements[j]
        inertia = m.inertias[j]
        joints.append({
            "model": model,
            "rotation": [_num(x) for x in np.asarray(P.rotation).ravel()],
            "translation": [_num(x) for x in np.asarray(P.translation)],
            "mass": _num(inertia.mass),
            "lever": [_num(x) for x in np.asarray(inertia.lever)],
            "inertia": [_num(x) for x in np.asarray(inertia.inertia).ravel()],
        })
    return {"name": robot.name, "prefix": prefix, "dof": robot.dof, "joints": joints,
            "gravity": [_num(x) for x in np.asarray(m.gravity.linear)], "header": f"{robot.name}_dynamics.h",
            "armature": [_num(x) for x in np.asarray(m.armature)]}


def without_friction(robot):
    """The robot with its joint friction left out (Pinocchio's algorithms have none)."""
    import dataclasses

    from symdyn.model import Friction

    return dataclasses.replace(robot, links=tuple(dataclasses.replace(link, friction=Friction()) for link in robot.links))


def run_c(robots, workdir: Path, states: int, runs: int, min_seconds: float) -> list[dict]:
    contexts = []
    for robot in robots:
        gen = build(robot, targets=("c",))
        if any(p.kind != "constant" for p in robot.parameters):
            raise SystemExit(f"{robot.name}: the benchmark needs numeric parameters only")
        (workdir / f"{robot.name}_dynamics.h").write_text(gen.texts[f"{robot.name}_dynamics.h"])
        contexts.append(model_context(robot, robot.name))
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(ROOT / "benchmarks")), undefined=jinja2.StrictUndefined,
                             trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)
    text = env.get_template("speed_driver.cpp.j2").render(robots=contexts, states=states, runs=runs,
                                                          min_seconds=repr(min_seconds), seed=20261212)
    src = workdir / "speed_driver.cpp"
    src.write_text(text)
    exe = workdir / "speed_driver"
    cxx = os.environ.get("CXX") or shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        raise SystemExit("no C++ compiler (install g++ or set CXX)")
    cmd = [cxx, "-O3", "-march=native", "-std=c++17", *(f"-D{d}" for d in DEFINES),
           *(f"-I{d}" for d in include_dirs()), f"-I{workdir}", str(src), "-o", str(exe)]
    print(f"compiling {src.name} with {Path(cxx).name} -O3 -march=native (Pinocchio header-only; about a minute) ...", flush=True)
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-4000:])
        raise SystemExit("compilation failed")
    print(f"compiled in {time.perf_counter() - start:.0f} s; timing ...", flush=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    checksum = [r for r in rows if "checksum" in r]
    print(f"checksum {checksum[0]['checksum']:.17g}" if checksum else "no checksum")
    return [r for r in rows if "function" in r]


def run_numpy(robot, count: int, runs: int) -> dict:
    """Batched numpy inverse_dynamics against a Python loop over pin.rnea."""
    import pinocchio as pin

    from symdyn.verify import pinocchio_twin as PT

    gen = build(robot, targets=("python",))
    with tempfile.TemporaryDirectory(prefix="symdyn-speed-") as tmp:
        path = Path(tmp) / f"{robot.name}_dynamics.py"
        path.write_text(gen.texts[path.name])
        module = CHK.load_module(path)
    t = PT.twin(robot)
    x = CHK.random_inputs(robot.dof, count, seed=7)
    Q, QD, QDD = x["q"], x["qd"], x["qdd"]
    t_np, t_pin, ratios = [], [], []
    for _ in range(runs):  # interleaved: numpy, then the rnea loop, in every run
        start = time.perf_counter()
        tau = module.inverse_dynamics(Q, QD, QDD)
        t_np.append(time.perf_counter() - start)
        start = time.perf_counter()
        ref = np.array([pin.rnea(t.model, t.data, q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)])
        t_pin.append(time.perf_counter() - start)
        ratios.append(t_pin[-1] / t_np[-1])
    return {"robot": robot.name, "states": count, "numpy_s": float(np.median(t_np)), "pin_loop_s": float(np.median(t_pin)),
            "ratio": float(np.median(ratios)), "ratio_min": min(ratios), "ratio_max": max(ratios), "runs": runs,
            "max_error": float(np.max(np.abs(tau - ref)))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="*", default=["puma560", "panda"], help="robots/NAME.yaml (default puma560 panda)")
    parser.add_argument("--urdf", nargs="*", default=[], metavar="NAME",
                        help="whole robots from example-robot-data (EXAMPLE_ROBOTS of symdyn/verify/pinocchio_twin.py), e.g. panda_hand icub_left_arm")
    parser.add_argument("--states", type=int, default=1000, help="random states per function (default 1000)")
    parser.add_argument("--runs", type=int, default=15, help="interleaved runs per timing; the medians count (default 15)")
    parser.add_argument("--min-seconds", type=float, default=0.05, help="minimum length of one run (default 0.05 s)")
    parser.add_argument("--numpy-states", type=int, default=10000, help="states of the numpy comparison (default 10000)")
    parser.add_argument("--skip-c", action="store_true", help="only the numpy comparison")
    parser.add_argument("--keep", type=Path, default=None, help="keep the driver and headers in this directory")
    args = parser.parse_args()
    from symdyn.verify import pinocchio_twin as PT

    robots = [symdyn.load_robot(ROOT / "robots" / f"{name}.yaml") for name in args.robots]
    robots += [PT.example_robot(name)[0] for name in args.urdf]
    robots = [without_friction(r) for r in robots]
    import pinocchio

    print(f"symdyn {symdyn.__version__} against Pinocchio {pinocchio.__version__}; {os.cpu_count()} cores; {args.states} states")
    failures = []
    if not args.skip_c:
        if args.keep:
            args.keep.mkdir(parents=True, exist_ok=True)
            rows = run_c(robots, args.keep, args.states, args.runs, args.min_seconds)
        else:
            with tempfile.TemporaryDirectory(prefix="symdyn-speed-") as tmp:
                rows = run_c(robots, Path(tmp), args.states, args.runs, args.min_seconds)
        width = max(9, *(len(r.name) for r in robots))
        header = (f"{'robot':<{width}} {'function':<17} {'symdyn ns':>10} {'Pinocchio':<26} {'ns':>9} {'ratio':>7} {'[min - max]':>15} "
                  f"{'target':>7} {'max |diff|':>11}")
        print(f"\n{args.runs} interleaved runs; medians, and the per-run ratio's median [smallest - largest]")
        print(header + "\n" + "-" * len(header))
        for r in rows:
            ratio = r["ratio"]
            target = TARGETS.get(r["function"])
            mark = "" if target is None else (" ok" if ratio >= target else " SHORT")
            if target is not None and ratio < target:
                failures.append(f"{r['robot']} {r['function']}: {ratio:.2f}x < {target:g}x")
            spread = f"[{r['ratio_min']:.2f} - {r['ratio_max']:.2f}]"
            print(f"{r['robot']:<{width}} {r['function']:<17} {r['symdyn_ns']:>10.1f} {r['baseline']:<26} {r['pinocchio_ns']:>9.1f} "
                  f"{ratio:>6.2f}x {spread:>15} {('>= %gx' % target) if target else '-':>7} {r['max_error']:>11.2e}{mark}")
    print(f"\nnumpy, batched inverse_dynamics on {args.numpy_states} states vs a Python loop over pin.rnea:")
    for robot in robots:
        r = run_numpy(robot, args.numpy_states, 7)
        ratio = r["ratio"]
        ok = ratio >= NUMPY_TARGET
        if not ok:
            failures.append(f"{robot.name} numpy: {ratio:.1f}x < {NUMPY_TARGET:g}x")
        print(f"  {robot.name:<14} numpy {r['numpy_s'] * 1e3:8.2f} ms   pin.rnea loop {r['pin_loop_s'] * 1e3:8.2f} ms   "
              f"ratio {ratio:6.1f}x [{r['ratio_min']:.1f} - {r['ratio_max']:.1f}] (target >= {NUMPY_TARGET:g}x){' ok' if ok else ' SHORT'}   "
              f"max |diff| {r['max_error']:.2e}")
    print("\nall targets met" if not failures else "\nshort of target: " + "; ".join(failures))


if __name__ == "__main__":
    main()
