"""Speed: symdyn's generated C (and numpy) against Pinocchio and against CasADi's C of Pinocchio, side by side in
one run.

Run:  .venv/bin/python benchmarks/speed.py [--robots puma560 panda] [--urdf panda_hand icub_left_arm ...]
          [--states 1000]
      .venv/bin/python benchmarks/speed.py --robots --trees allegro baxter
          (kinematic trees: ID, M, FD, one frame Jacobian)
      .venv/bin/python benchmarks/speed.py --robots puma560 panda ur5 --urdf panda_hand --json out.json

Needs the ``bench`` extra (``pip install '.[bench]'``: Pinocchio's ``pin`` wheel with its
C++ headers, Eigen's headers from ``cmeel-eigen`` (Debian's libeigen3-dev works too), and the
``casadi`` wheel with its C++ headers and libcasadi.so) and a C++17 compiler (``g++``, or
``$CXX``) and a C compiler (``gcc``, or ``$CC``). Without casadi the CasADi column is left out.

C/C++: for every robot the generated header (``symdyn derive``, numeric parameters) and a
Pinocchio model built joint by joint from symdyn's Pinocchio twin
(:mod:`symdyn.verify.pinocchio_twin`, ``benchmarks/speed_model.j2``) go into ONE C++ driver
(``benchmarks/speed_driver.cpp.j2``), compiled with ``-O3 -march=native`` (Pinocchio
header-only, so that it is inlined and tuned for this machine just as the generated code).

CasADi (``benchmarks/casadi_baseline.py``): the same model, built by the same macro, is cast to
``casadi::SX``; Pinocchio's own ``rnea``, ``crba``, ``aba``, ``computeGeneralizedGravity`` and
``nonLinearEffects`` run on it symbolically, become ``casadi::Function`` s (option ``"cse":
true``; ``crba``'s upper triangle mirrored so that M is full) and CasADi's ``CodeGenerator``
writes them as C, compiled with ``-O3 -march=native`` and linked into the same driver. The
generated C and its objects are cached (``--cache``), keyed by the model numbers; so is the
driver's object, keyed by its source and the generated headers.

All sides run on the same 1,000 random states (fixed seed). The timings are interleaved:
each of the runs (default 15) times symdyn's function, then Pinocchio's, then CasADi's
(each convention), each repeating all states until it lasts a minimum time, so that a busy
moment of the machine falls on all; the table gives the medians over the runs and the median
of the per-run ratios with its smallest and largest value. The outputs feed a checksum that
is printed, so nothing is optimised away, and the largest differences symdyn - Pinocchio and
CasADi - Pinocchio are printed too. For ``crba`` and ``aba`` the faster (by median) of the
LOCAL and WORLD conventions is the baseline, separately for Pinocchio and for CasADi. Joint
friction is left out of the compared models (Pinocchio's algorithms have none); the drives'
armature is in all (``model.armature``).

``--urdf NAME`` adds whole robots of example-robot-data as ``symdyn import-urdf`` takes them
(`EXAMPLE_ROBOTS` of `tests/support/urdf_models.py`: grippers locked and merged, structure
recovered, the joint frames chosen by the derivation).

``--json FILE`` writes ``{robot: {function: {"vs_pinocchio": r, "vs_casadi": r, "spread": [lo,
hi], "ns": t, "trig_share": f}}}`` for inverse_dynamics, mass_matrix, gravity_terms and
forward_dynamics: r the median per-run ratio (baseline time / symdyn time), spread the smallest
and largest per-run ratio against CasADi, t symdyn's median nanoseconds per call and f the
fraction of it the joint trigonometry takes (``NAME_sincos_`` of the function's angles timed
alone at the same states, interleaved with the rest; null for functions without it);
``panda_hand`` (the whole panda.urdf) is named ``panda_urdf``.

numpy: the generated module's ``inverse_dynamics`` on 10,000 states in one batched call
against a Python loop over ``pinocchio.rnea`` on the same states, interleaved the same way.

``--trees NAME`` adds whole kinematic trees (EXAMPLE_TREES: allegro, baxter) as ``symdyn
import-urdf --tree`` takes them, and times one operational frame's Jacobian too
(``NAME_frame_jacobian_FRAME`` against ``computeFrameJacobian`` in LOCAL_WORLD_ALIGNED and its
CasADi C); issue 29's targets for them: ID, M, FD and the frame Jacobian >= 3x Pinocchio and
>= 1.5x CasADi.

Targets: against Pinocchio, inverse dynamics >= 5x rnea, mass matrix >= 3x crba, forward
dynamics >= 3x aba (issue 8 asked 3x / 2x / 2x), gravity >= 3x computeGeneralizedGravity;
against CasADi >= 1.5x (stretch 2x) on every robot and function; batched numpy >= 10x the
rnea loop.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))  # the tests' support helpers (example-robot-data models)
sys.path.insert(0, str(ROOT / "benchmarks"))

import jinja2  # noqa: E402

import symdyn  # noqa: E402
from symdyn.codegen.backends.c import printed_angles  # noqa: E402
from symdyn.codegen.bundle import Bundle  # noqa: E402
from symdyn.codegen.emit import build  # noqa: E402
from symdyn.codegen.modules import load_module  # noqa: E402
from symdyn.verify import check as CHK  # noqa: E402

#: symdyn's speed-up over Pinocchio (issue 8; inverse dynamics, M and forward dynamics raised by the CasADi issue)
TARGETS = {
    "inverse_dynamics": 5.0,
    "mass_matrix": 3.0,
    "forward_dynamics": 3.0,
    "gravity_terms": 3.0,
    "dynamics_terms": None,
    "frame_jacobian": 3.0,  # issue 29: one frame Jacobian >= 3x getFrameJacobian (computeFrameJacobian)
    "centroidal_momentum_matrix": 3.0,
    "feet_jacobians": 3.0,  # issue 30: A_g, the four feet's Jacobians
    "coriolis_matrix": 3.0,  # issue 18: Cm >= 3x pinocchio::computeCoriolisMatrix
    "inverse_dynamics_derivatives": 3.0,
    "forward_dynamics_derivatives": 3.0,  # issue 19: >= 3x computeRNEA/ABADerivatives
    "all_terms": 3.0,
}  # issue 31: the default bundle >= 3x computeAllTerms + getFrameJacobian
#: symdyn's speed-up over CasADi's C of Pinocchio's algorithms: must, stretch (every cell of the JSON)
CASADI_TARGET, CASADI_STRETCH = 1.5, 2.0
NUMPY_TARGET = 10.0
#: the functions the driver times; --json reports the first four
BENCH_FUNCTIONS = (
    "inverse_dynamics",
    "mass_matrix",
    "gravity_terms",
    "forward_dynamics",
    "dynamics_terms",
    "coriolis_matrix",
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
)
#: Cm and the derivatives against Pinocchio only ("vs_casadi": null); frame_jacobian: trees (--trees)
JSON_FUNCTIONS = BENCH_FUNCTIONS[:4] + (
    "coriolis_matrix",
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
    "frame_jacobian",
    "centroidal_momentum_matrix",
    "feet_jacobians",
    "all_terms",
)
#: issue 29's targets for trees: ID, M, FD and the frame Jacobian >= 3x Pinocchio (and >= 1.5x CasADi, as every robot)
TREE_TARGET = 3.0
#: --trees NAME: whole trees of example-robot-data (tests/support/urdf_models.py EXAMPLE_TREES), one frame's
#: Jacobian timed
#: names in the --json output (the whole example-robot-data panda.urdf, hand locked and merged)
JSON_NAMES = {"panda_hand": "panda_urdf"}
DEFINES = (
    "BOOST_MPL_LIMIT_LIST_SIZE=30",
    "BOOST_MPL_LIMIT_VECTOR_SIZE=30",
    "BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
    "BOOST_FUSION_INVOKE_MAX_ARITY=12",
    "NDEBUG",
)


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


def model_context(robot, prefix: str, frame: str | None = None, feet: tuple[str, ...] = ()) -> dict:
    """The twin's joints as numbers for the driver template (and the operational frame ``frame``
    whose Jacobian is timed; a floating base's ``feet``, whose Jacobians are timed together)."""
    from symdyn.kinematics.operational import frame_identifiers
    from symdyn.verify import pinocchio_twin as PT

    t = PT.twin(robot)
    if t.order is not None:  # the driver hands both sides the same q: the model's order must be the description's
        raise SystemExit(
            f"{robot.name}: its links are not in depth-first order (Pinocchio's); write them so to benchmark it"
        )
    m = t.model
    joints = []
    names = {
        "RZ": "pinocchio::JointModelRZ()",
        "PZ": "pinocchio::JointModelPZ()",
        "RX": "pinocchio::JointModelRX()",
        "RY": "pinocchio::JointModelRY()",
        "PX": "pinocchio::JointModelPX()",
        "PY": "pinocchio::JointModelPY()",
        "FreeFlyer": "pinocchio::JointModelFreeFlyer()",
    }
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
        P = m.jointPlacements[j]
        inertia = m.inertias[j]
        joints.append(
            {
                "parent": int(m.parents[j]),  # the twin numbers joints as the description: parents first
                "model": model,
                "rotation": [_num(x) for x in np.asarray(P.rotation).ravel()],
                "translation": [_num(x) for x in np.asarray(P.translation)],
                "mass": _num(inertia.mass),
                "lever": [_num(x) for x in np.asarray(inertia.lever)],
                "inertia": [_num(x) for x in np.asarray(inertia.inertia).ravel()],
            }
        )
    bench_frame = None
    if frame is not None:
        ident = dict(zip(robot.frame_names, frame_identifiers(robot.frame_names)))[frame]
        f = m.frames[t.frames[ident]]
        bench_frame = {
            "name": frame,
            "ident": ident,
            "joint": int(f.parentJoint),
            "rotation": [_num(x) for x in np.asarray(f.placement.rotation).ravel()],
            "translation": [_num(x) for x in np.asarray(f.placement.translation)],
        }
    idents = dict(zip(robot.frame_names, frame_identifiers(robot.frame_names)))
    bench_feet = []
    for name in feet:
        f = m.frames[t.frames[idents[name]]]
        bench_feet.append(
            {
                "name": name,
                "ident": idents[name],
                "joint": int(f.parentJoint),
                "rotation": [_num(x) for x in np.asarray(f.placement.rotation).ravel()],
                "translation": [_num(x) for x in np.asarray(f.placement.translation)],
            }
        )
    return {
        "name": robot.name,
        "prefix": prefix,
        "dof": m.nv,
        "nq": m.nq,
        "floating": robot.is_floating,
        "joints": joints,
        "gravity": [_num(x) for x in np.asarray(m.gravity.linear)],
        "header": f"{robot.name}_dynamics.h",
        "armature": [_num(x) for x in np.asarray(m.armature)],
        "frame": bench_frame,
        "feet": bench_feet,
        "all_terms": None,
        "angles": {},
    }


def without_friction(robot):
    """The robot with its joint friction left out (Pinocchio's algorithms have none)."""
    import dataclasses

    from symdyn.model import Friction

    return dataclasses.replace(
        robot, links=tuple(dataclasses.replace(link, friction=Friction()) for link in robot.links)
    )


def _compiler() -> str:
    cxx = os.environ.get("CXX") or shutil.which("g++") or shutil.which("c++")
    if cxx is None:
        raise SystemExit("no C++ compiler (install g++ or set CXX)")
    return cxx


def template_env() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(ROOT / "benchmarks")),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )


def casadi_baseline(env, cache: Path | None):
    """The CasADi baseline (benchmarks/casadi_baseline.py), or None with a one-line note."""
    import casadi_baseline as CB
    import pinocchio

    if CB.casadi_dirs() is None:
        print("CasADi not installed (pip install casadi, part of the bench extra): no CasADi column")
        return None
    return CB.CasadiBaseline(env, cache / "casadi", _compiler(), include_dirs(), DEFINES, pinocchio.__version__)


def run_c(
    robots,
    workdir: Path,
    states: int,
    runs: int,
    min_seconds: float,
    casadi=None,
    python: bool = False,
    casadi_snap: float | None = None,
    cache: Path | None = None,
    frames: dict | None = None,
    feet: dict | None = None,
):
    """Derive, compile and run the timing driver. Returns (timing rows, CasADi contexts by
    prefix or None, the numpy modules' texts by robot name when ``python``). ``cache``: where
    the driver's object is kept, keyed by its source, the generated headers and the compiler."""
    import casadi_baseline as CB

    env = template_env()
    frames = frames or {}
    feet = feet or {}
    contexts = [model_context(robot, robot.name, frames.get(robot.name), feet.get(robot.name, ())) for robot in robots]
    if any(any(p.kind != "constant" for p in robot.parameters) for robot in robots):
        raise SystemExit("the benchmark needs numeric parameters only")
    if casadi is not None:
        # the generator compiles in the background while symdyn derives
        casadi.start([CB.snapped(c, casadi_snap) if casadi_snap else c for c in contexts])
    modules = {}
    for robot in robots:
        start = time.perf_counter()
        extra = tuple(
            f"frame_jacobian_{c['frame']['ident']}" for c in contexts if c["name"] == robot.name and c["frame"]
        )
        extra += tuple(f"frame_jacobian_{f['ident']}" for c in contexts if c["name"] == robot.name for f in c["feet"])
        if robot.is_floating:
            extra += ("centroidal_momentum_matrix",)
        feet_of = [f"frame_jacobian_{f['ident']}" for c in contexts if c["name"] == robot.name for f in c["feet"]]
        bundles = (Bundle("feet", tuple(feet_of)),) if feet_of else ()  # the feet's Jacobians as one program (sd_all)
        gen = build(
            symdyn.derive(robot),
            targets=("c", "python") if python else ("c",),
            functions=BENCH_FUNCTIONS + extra + ("all_terms",),
            bundles=bundles,
        )
        angles = {}  # the q entries whose sine and cosine each function computes (trig_share)
        for spec in gen.specs:
            if spec.name in JSON_FUNCTIONS[:4]:
                angles[spec.name] = [
                    int(re.fullmatch(r"q\[(\d+)\]", a).group(1)) for a in printed_angles(gen.dynamics, spec)
                ]
        at = next(
            s for s in gen.specs if s.name == "all_terms"
        )  # the default bundle: M, h, G, then each frame's J and drift
        sizes = [a.size for a in at.outputs[3:]]
        for c in contexts:
            if c["name"] == robot.name:
                c["all_terms"] = {"size": max(1, sum(sizes)), "offsets": [sum(sizes[:k]) for k in range(len(sizes))]}
                c["angles"] = angles
        (workdir / f"{robot.name}_dynamics.h").write_text(gen.texts[f"{robot.name}_dynamics.h"])
        if python:
            modules[robot.name] = gen.texts[f"{robot.name}_dynamics.py"]
        print(f"  symdyn derived {robot.name} in {time.perf_counter() - start:.1f} s", flush=True)
    for c in contexts:  # what the driver declares; the code itself comes from casadi.finish()
        c["casadi"] = casadi.declared(c) if casadi is not None else None
    import pinocchio

    cxx = _compiler()
    flags = ["-O3", "-march=native", "-std=c++17"]
    exe, obj = workdir / "speed_driver", workdir / "speed_driver.o"

    class Cached:  # a finished compilation
        returncode = 0

        def communicate(self):
            return "", ""

    def compile_driver():
        text = env.get_template("speed_driver.cpp.j2").render(
            robots=contexts, states=states, runs=runs, min_seconds=repr(min_seconds), seed=20261212
        )
        src = workdir / "speed_driver.cpp"
        src.write_text(text)
        cmd = [
            cxx,
            *flags,
            *(f"-D{d}" for d in DEFINES),
            *(f"-I{d}" for d in include_dirs()),
            f"-I{workdir}",
            "-c",
            str(src),
            "-o",
            str(obj),
        ]
        key = CB.digest(
            text,
            *((workdir / f"{r.name}_dynamics.h").read_text() for r in robots),
            " ".join(cmd[1:-5]),
            CB.compiler_id(cxx),
            pinocchio.__version__,
        )
        cached = cache / "driver" / f"speed_driver-{key}.o" if cache else None
        if cached is not None and cached.is_file():
            shutil.copyfile(cached, obj)
            print(f"{src.name}: compiled object found in {cached.parent}", flush=True)
            return Cached()
        print(
            f"compiling {src.name} with {Path(cxx).name} -O3 -march=native (Pinocchio header-only; about two minutes) "
            "...",
            flush=True,
        )
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        proc.cached = cached
        return proc

    start = time.perf_counter()
    proc = compile_driver()  # while the CasADi generator (if any) still compiles on the other core
    ca, objects = None, []
    if casadi is not None:
        try:
            ca = casadi.finish()
            objects = casadi.objects(ca)
        except RuntimeError as exc:
            print(f"CasADi baseline skipped: {exc}")
            ca, objects = None, []
            proc.communicate()
            for c in contexts:
                c["casadi"] = None
            proc = compile_driver()
    _, stderr = proc.communicate()
    if proc.returncode != 0:
        sys.stderr.write(stderr[-4000:])
        raise SystemExit("compilation failed")
    if getattr(proc, "cached", None) is not None:
        proc.cached.parent.mkdir(parents=True, exist_ok=True)
        tmp = proc.cached.with_suffix(f".{os.getpid()}.tmp")
        shutil.copyfile(obj, tmp)
        os.replace(tmp, proc.cached)
    done = subprocess.run(
        [cxx, *flags, str(obj), *map(str, objects), "-o", str(exe), "-lm"], capture_output=True, text=True
    )
    if done.returncode != 0:
        sys.stderr.write(done.stderr[-4000:])
        raise SystemExit("linking failed")
    print(f"compiled in {time.perf_counter() - start:.0f} s; timing ...", flush=True)
    out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    checksum = [r for r in rows if "checksum" in r]
    print(f"checksum {checksum[0]['checksum']:.17g}" if checksum else "no checksum")
    return [summarise(r) for r in rows if "function" in r], ca, modules


def _ratios(base: list[float], ours: list[float]) -> dict:
    r = [b / a for a, b in zip(ours, base)]
    return {"ns": float(np.median(base)), "ratio": float(np.median(r)), "ratio_min": min(r), "ratio_max": max(r)}


def summarise(row: dict) -> dict:
    """One driver line -> medians and per-run ratios; for each of Pinocchio and CasADi the
    fastest (by median) of the variants timed is the baseline (LOCAL or WORLD convention)."""
    times = row["times"]
    ours = times["symdyn"]
    out = {
        "robot": row["robot"],
        "function": row["function"],
        "symdyn_ns": float(np.median(ours)),
        "runs": len(ours),
        "max_error": row["max_error"],
        "casadi_error": row["casadi_error"] if row["casadi_error"] >= 0 else None,
        # the joint trigonometry's share of the time: NAME_sincos_ of the function's angles alone, same states
        "trig_share": float(np.median(times["trig"]) / np.median(ours)) if "trig" in times else None,
    }
    for side in ("pinocchio", "casadi"):
        variants = {k.split(":", 1)[1]: v for k, v in times.items() if k.startswith(side + ":")}
        if not variants:
            out[side] = None
            continue
        name = min(variants, key=lambda k: float(np.median(variants[k])))
        out[side] = {"baseline": name, **_ratios(variants[name], ours)}
    return out


def run_numpy(robot, count: int, runs: int, text: str | None = None) -> dict:
    """Batched numpy inverse_dynamics against a Python loop over pin.rnea (``text``: the
    generated module, when the C run derived it already)."""
    import pinocchio as pin

    from symdyn.verify import pinocchio_twin as PT

    if text is None:
        text = build(symdyn.derive(robot), targets=("python",), functions=BENCH_FUNCTIONS).texts[
            f"{robot.name}_dynamics.py"
        ]
    with tempfile.TemporaryDirectory(prefix="symdyn-speed-") as tmp:
        path = Path(tmp) / f"{robot.name}_dynamics.py"
        path.write_text(text)
        module = load_module(path)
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
    return {
        "robot": robot.name,
        "states": count,
        "numpy_s": float(np.median(t_np)),
        "pin_loop_s": float(np.median(t_pin)),
        "ratio": float(np.median(ratios)),
        "ratio_min": min(ratios),
        "ratio_max": max(ratios),
        "runs": runs,
        "max_error": float(np.max(np.abs(tau - ref))),
    }


def _mark(ratio: float, target: float | None, stretch: float | None = None) -> str:
    if target is None:
        return "-"
    if ratio < target:
        return f">= {target:g}x SHORT"
    return f">= {target:g}x ok" + (f" (>= {stretch:g}x ok)" if stretch and ratio >= stretch else "")


def print_table(rows, runs: int, robots, failures: list[str], trees=()) -> None:
    width = max(9, *(len(r.name) for r in robots))
    fwidth = max(17, *(len(r["function"]) for r in rows))
    has_casadi = any(r["casadi"] for r in rows)
    print(
        f"\n{runs} interleaved runs; ns per call (medians), and the per-run ratio baseline/symdyn: median [smallest - "
        "largest]"
    )
    header = (
        f"{'robot':<{width}} {'function':<{fwidth}} {'symdyn ns':>9} | {'Pinocchio':<25} {'ns':>8} {'ratio':>7} "
        f"{'[min - max]':>13} "
        f"{'target':<12} {'max |diff|':>10}"
    )
    if has_casadi:
        header += (
            f" | {'CasADi (Pinocchio on SX)':<25} {'ns':>8} {'ratio':>7} {'[min - max]':>13} "
            f"{'target (stretch)':<22} {'vs Pinocchio':>12}"
        )
    print(header + "\n" + "-" * len(header))
    for r in rows:
        pin, ca, f = r["pinocchio"], r["casadi"], r["function"]
        target = TARGETS.get(f)
        if r["robot"] in trees and f in ("inverse_dynamics", "mass_matrix", "forward_dynamics", "frame_jacobian"):
            target = TREE_TARGET
        if target is not None and pin["ratio"] < target:
            failures.append(f"{r['robot']} {f}: {pin['ratio']:.2f}x Pinocchio < {target:g}x")
        line = (
            f"{r['robot']:<{width}} {f:<{fwidth}} {r['symdyn_ns']:>9.1f} | {pin['baseline']:<25} {pin['ns']:>8.1f} "
            f"{pin['ratio']:>6.2f}x "
            f"{'[%.2f - %.2f]' % (pin['ratio_min'], pin['ratio_max']):>13} {_mark(pin['ratio'], target):<12} "
            f"{r['max_error']:>10.2e}"
        )
        if ca:
            ctarget = CASADI_TARGET if f in JSON_FUNCTIONS else None
            if ctarget is not None and ca["ratio"] < ctarget:
                failures.append(f"{r['robot']} {f}: {ca['ratio']:.2f}x CasADi < {ctarget:g}x")
            line += (
                f" | {ca['baseline']:<25} {ca['ns']:>8.1f} {ca['ratio']:>6.2f}x "
                f"{'[%.2f - %.2f]' % (ca['ratio_min'], ca['ratio_max']):>13} "
                f"{_mark(ca['ratio'], ctarget, CASADI_STRETCH):<22} {r['casadi_error']:>12.2e}"
            )
        elif has_casadi:
            line += " | (no CasADi)"
        print(line)
    print(
        "max |diff|: symdyn against Pinocchio"
        + ("; vs Pinocchio: CasADi's output against Pinocchio's (both conventions)" if has_casadi else "")
    )


def print_casadi_ops(ca: dict) -> None:
    print("\nCasADi operation counts (SX instructions after cse; mul includes sq, add includes sub; trig = sin + cos):")
    for prefix, c in ca.items():
        cells = []
        for f in ("rnea", "crba_local", "crba_world", "aba_local", "aba_world", "gravity", "terms"):
            o = c["ops"][f]
            cells.append(f"{f} {o['mul']}/{o['add']}" + (f"/{o['div']}div" if o["div"] else ""))
        print(f"  {prefix:<14} mul/add: " + ", ".join(cells) + f"  ({c['lines']} lines of C)")


def write_json(path: Path, rows) -> None:
    """{robot: {function: {"vs_pinocchio": r, "vs_casadi": r, "spread": [lo, hi]}}}: the median
    per-run ratios, and the smallest and largest per-run ratio against CasADi."""
    data: dict = {}
    names: dict[str, str] = {}
    for r in rows:
        if r["function"] not in JSON_FUNCTIONS:
            continue
        if r["robot"] not in names:
            alias = JSON_NAMES.get(r["robot"], r["robot"])
            names[r["robot"]] = alias if alias not in names.values() and alias not in names else r["robot"]
        name = names[r["robot"]]
        ca = r["casadi"]
        data.setdefault(name, {})[r["function"]] = {
            "vs_pinocchio": round(r["pinocchio"]["ratio"], 4),
            "vs_casadi": round(ca["ratio"], 4) if ca else None,
            "spread": [round(ca["ratio_min"], 4), round(ca["ratio_max"], 4)] if ca else None,
            "ns": round(r["symdyn_ns"], 2),
            "trig_share": round(r["trig_share"], 4) if r.get("trig_share") is not None else None,
        }
    data = {k: {f: v[f] for f in JSON_FUNCTIONS if f in v} for k, v in data.items()}
    path.write_text(json.dumps(data, indent=2) + "\n")
    print(f"\nwrote {path}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--robots", nargs="*", default=["puma560", "panda"], help="robots/NAME.yaml (default puma560 panda)"
    )
    parser.add_argument(
        "--urdf",
        nargs="*",
        default=[],
        metavar="NAME",
        help="whole robots from example-robot-data (EXAMPLE_ROBOTS of tests/support/urdf_models.py), e.g. panda_hand "
        "icub_left_arm",
    )
    parser.add_argument(
        "--trees",
        nargs="*",
        default=[],
        metavar="NAME",
        help="whole trees from example-robot-data (EXAMPLE_TREES of tests/support/urdf_models.py: allegro, baxter, "
        "...), imported with import-urdf --tree; one frame's Jacobian is timed too",
    )
    parser.add_argument(
        "--floating",
        nargs="*",
        default=[],
        metavar="NAME",
        help="floating-base robots from example-robot-data (FLOATING_ROBOTS of tests/support/urdf_models.py: solo12, "
        "anymal, talos), imported with import-urdf --tree --floating; A_g and the feet's Jacobians are timed too",
    )
    parser.add_argument("--states", type=int, default=1000, help="random states per function (default 1000)")
    parser.add_argument(
        "--runs", type=int, default=15, help="interleaved runs per timing; the medians count (default 15)"
    )
    parser.add_argument("--min-seconds", type=float, default=0.05, help="minimum length of one run (default 0.05 s)")
    parser.add_argument(
        "--numpy-states", type=int, default=10000, help="states of the numpy comparison (default 10000)"
    )
    parser.add_argument("--skip-c", action="store_true", help="only the numpy comparison")
    parser.add_argument("--skip-numpy", action="store_true", help="only the C/C++ comparison")
    parser.add_argument("--no-casadi", action="store_true", help="leave out the CasADi baseline")
    parser.add_argument(
        "--cache",
        type=Path,
        default=None,
        metavar="DIR",
        help="where the CasADi C, its objects and the driver's object are kept (default ~/.cache/symdyn/speed)",
    )
    parser.add_argument(
        "--casadi-snap",
        type=float,
        default=None,
        metavar="TOL",
        help="build the CasADi model with the placement and inertia numbers within TOL of 0 or +-1 taken as exact "
        "(default: the very numbers Pinocchio is timed on)",
    )
    parser.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="FILE",
        help='write {robot: {function: {"vs_pinocchio": r, "vs_casadi": r, "spread": [lo, hi]}}} '
        "(median per-run ratios; spread: smallest and largest per-run ratio against CasADi; panda_hand is named "
        "panda_urdf)",
    )
    parser.add_argument("--keep", type=Path, default=None, help="keep the driver and headers in this directory")
    args = parser.parse_args()
    from support import urdf_models as UM

    wall = time.perf_counter()
    robots = [symdyn.load_robot(ROOT / "robots" / f"{name}.yaml") for name in args.robots]
    robots += [UM.example_robot(name)[0] for name in args.urdf]
    bench_frames = {}
    for name in args.trees:
        tree, res, frame = UM.example_tree(name)
        robots.append(tree)
        bench_frames[tree.name] = frame
    bench_feet = {}
    for name in args.floating:
        robot, feet = UM.floating_robot(name)
        robots.append(robot)
        bench_feet[robot.name] = feet
    robots = [without_friction(r) for r in robots]
    import pinocchio

    print(
        f"symdyn {symdyn.__version__} against Pinocchio {pinocchio.__version__}; {os.cpu_count()} cores; {args.states} "
        "states"
    )
    failures = []
    modules: dict[str, str] = {}
    if not args.skip_c:
        import casadi_baseline as CB

        cache = args.cache or CB.default_cache()
        casadi = None if args.no_casadi else casadi_baseline(template_env(), cache)
        if args.keep:
            args.keep.mkdir(parents=True, exist_ok=True)
            rows, ca, modules = run_c(
                robots,
                args.keep,
                args.states,
                args.runs,
                args.min_seconds,
                casadi,
                not args.skip_numpy,
                args.casadi_snap,
                cache,
                bench_frames,
                bench_feet,
            )
        else:
            with tempfile.TemporaryDirectory(prefix="symdyn-speed-") as tmp:
                rows, ca, modules = run_c(
                    robots,
                    Path(tmp),
                    args.states,
                    args.runs,
                    args.min_seconds,
                    casadi,
                    not args.skip_numpy,
                    args.casadi_snap,
                    cache,
                    bench_frames,
                    bench_feet,
                )
        print_table(rows, args.runs, robots, failures, tuple(bench_frames))
        if ca:
            print_casadi_ops(ca)
        if args.json:
            write_json(args.json, rows)
    if not args.skip_numpy:
        print(f"\nnumpy, batched inverse_dynamics on {args.numpy_states} states vs a Python loop over pin.rnea:")
        for robot in robots:
            r = run_numpy(robot, args.numpy_states, 7, modules.get(robot.name))
            ratio = r["ratio"]
            ok = ratio >= NUMPY_TARGET
            if not ok:
                failures.append(f"{robot.name} numpy: {ratio:.1f}x < {NUMPY_TARGET:g}x")
            print(
                f"  {robot.name:<14} numpy {r['numpy_s'] * 1e3:8.2f} ms   pin.rnea loop {r['pin_loop_s'] * 1e3:8.2f} "
                "ms   "
                f"ratio {ratio:6.1f}x [{r['ratio_min']:.1f} - {r['ratio_max']:.1f}] (target >= "
                f"{NUMPY_TARGET:g}x){' ok' if ok else ' SHORT'}   "
                f"max |diff| {r['max_error']:.2e}"
            )
    print("\nall targets met" if not failures else "\nshort of target: " + "; ".join(failures))
    print(f"({time.perf_counter() - wall:.0f} s in all)")


if __name__ == "__main__":
    main()
