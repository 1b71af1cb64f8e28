"""Derivation speed: seconds per stage and peak memory, shipped robots and generic chains.

Run:  .venv/bin/python benchmarks/derive.py [--max-n 10] [--robots puma560 panda] [--no-chains]

Every measurement runs in a fresh Python process (so that the peak RSS belongs to that
robot alone and no cache is shared). It times the full job of ``symdyn derive``: the
derivation stages (kinematics, newton_euler, cartesian), ``optimize`` (the straight-line
programs of every function) and the emission of C and numpy (``emit_c``, ``emit_python``),
and prints the total, the number of Newton-Euler temporaries and the peak resident memory.
For generic spatial chains of n = 2 ... max-n links (numeric parameters, random twists of
0 and +-90 degrees, one prismatic joint from n = 4) it fits the growth exponent of the
total time in n. Targets (issue 8): puma560 <= 10 s (stretch 4 s), panda <= 60 s, growth
no faster than n^3. Issue 31 (issue 18 asked 5 s and 12 s): the full build (every function,
C + numpy + report, ``--jobs 1``) of a 6R arm (puma560, and the dense
benchmarks/robots/puma_dense.yaml) <= 4 s, panda <= 10 s.

``--trees NAME ...`` (default none; e.g. ``allegro baxter``) times whole kinematic trees of
example-robot-data as ``symdyn import-urdf --tree`` takes them (EXAMPLE_TREES of
tests/support/urdf_models.py), the same full build with ``--jobs 1``. Target (issue 29): the
allegro hand (16 joints, four fingers) <= 30 s.

``--lagrange`` times ``symdyn.derive(robot, method="lagrange")`` instead (the symbolic Lagrangian
of 6.69-6.77 through named temporaries) on the 4-dof spatial test arm and 6R arms, and checks
its torque against Newton-Euler's at random states. Targets: 4 dof <= 20 s, 6R <= 120 s.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))  # the tests' support helpers (random chains)

STAGES = ("kinematics", "newton_euler", "cartesian", "optimize", "emit_c", "emit_python")
#: robot -> seconds (issue 31: full build, --jobs 1)
TARGETS = {"puma560": 4.0, "puma_dense": 4.0, "panda": 10.0, "allegro": 30.0}
LAGRANGE_TARGETS = {"spatial_4dof": 20.0, "puma560": 120.0, "puma_dense": 120.0, "stanford_arm": 120.0}
EXTRA = {
    "puma_dense": ROOT / "benchmarks" / "robots" / "puma_dense.yaml",
    "spatial_4dof": ROOT / "tests" / "robots" / "spatial_4dof.yaml",
}


def _robot(spec: str):
    import symdyn

    return symdyn.load_robot(EXTRA.get(spec, ROOT / "robots" / f"{spec}.yaml"))


def measure_lagrange(spec: str) -> dict:
    """symdyn.derive(method="lagrange") of one robot, and its τ against Newton-Euler's."""
    import symdyn
    from symdyn.evaluate import evaluate_matrix
    from symdyn.symbols import TIP_FORCE, TIP_MOMENT
    from symdyn.verify import check as CHK

    robot = _robot(spec)
    start = time.perf_counter()
    la = symdyn.derive(robot, method="lagrange", cartesian=False)
    total = time.perf_counter() - start
    ne = symdyn.derive(robot, cartesian=False)
    values, x = CHK.check_values(robot), CHK.random_inputs(robot.dof, 20, seed=5)
    taus = []
    for d in (la, ne):
        bind = dict(values) | {s: 0.0 for s in (*TIP_FORCE, *TIP_MOMENT)}
        for syms, key in ((d.q, "q"), (d.qd, "qd"), (d.qdd, "qdd")):
            for i, sym in enumerate(syms):
                bind[sym] = x[key][:, i]
        taus.append(evaluate_matrix(d.working.raw.rigid_tau, bind, temporaries=d.temporaries))
    err = float(np.max(np.abs(taus[0] - taus[1])) / np.max(np.abs(taus[1])))
    rss_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "name": robot.name,
        "dof": robot.dof,
        "total": total,
        "error": err,
        "temporaries": len(la.temporaries),
        "rss_mb": rss_kb / 1024.0,
    }


def measure_one(spec: str) -> dict:
    """Build (derive + optimise + emit C and numpy) one robot in this process."""
    from support.chains import spatial_chain

    import symdyn
    from symdyn.codegen.emit import build

    if spec.startswith("chain:"):
        n = int(spec.split(":")[1])
        robot = symdyn.load_robot(spatial_chain(n, seed=n, prismatic=(n - 2,) if n > 3 else ()))
    elif spec.startswith("tree:"):
        from support import urdf_models as UM

        robot = UM.example_tree(spec.split(":", 1)[1])[0]
    else:
        robot = _robot(spec)
    start = time.perf_counter()
    gen = build(symdyn.derive(robot), targets=("c", "python", "report"), jobs=1)
    total = time.perf_counter() - start
    rss_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {
        "name": robot.name,
        "dof": robot.dof,
        "total": total,
        "stages": gen.seconds,
        "temporaries": len(gen.dynamics.temporaries),
        "rss_mb": rss_kb / 1024.0,
    }


def run(spec: str, lagrange: bool = False) -> dict:
    done = subprocess.run(
        [sys.executable, __file__, "--one-lagrange" if lagrange else "--one", spec], capture_output=True, text=True
    )
    if done.returncode != 0:
        raise SystemExit(f"{spec}: {done.stderr.strip().splitlines()[-1] if done.stderr.strip() else 'failed'}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def _target(m: dict, targets: dict) -> str:
    limit = targets.get(m["name"])
    return "" if limit is None else f"   target <= {limit:g} s: {'met' if m['total'] <= limit else 'SHORT'}"


def row(m: dict) -> str:
    stages = " ".join(f"{m['stages'].get(s, 0.0):>8.2f}" for s in STAGES)
    return (
        f"{m['name']:<16} {m['dof']:>3} {m['total']:>8.2f} {stages} {m['temporaries']:>6} {m['rss_mb']:>8.0f}"
        + _target(m, TARGETS)
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=10, help="largest generic chain (default 10)")
    parser.add_argument(
        "--robots", nargs="*", default=None, help="shipped robots, NAME or robots/NAME.yaml (default: every one)"
    )
    parser.add_argument("--no-chains", action="store_true", help="skip the generic chains")
    parser.add_argument(
        "--trees",
        nargs="*",
        default=[],
        metavar="NAME",
        help="kinematic trees of example-robot-data (EXAMPLE_TREES: allegro, baxter, ...)",
    )
    parser.add_argument("--lagrange", action="store_true", help="time the symbolic Lagrange derivation instead")
    parser.add_argument("--one", help=argparse.SUPPRESS)
    parser.add_argument("--one-lagrange", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure_one(args.one)))
        return
    if args.one_lagrange:
        print(json.dumps(measure_lagrange(args.one_lagrange)))
        return
    if args.lagrange:
        names = [Path(r).stem for r in args.robots] if args.robots is not None else list(LAGRANGE_TARGETS)
        print(f"{'robot':<16} {'dof':>3} {'lagrange s':>10} {'temps':>6} {'RSS MB':>8}   tau vs Newton-Euler")
        for name in names:
            m = run(name, lagrange=True)
            limit = LAGRANGE_TARGETS.get(name)
            goal = "" if limit is None else f"   target <= {limit:g} s: {'met' if m['total'] <= limit else 'SHORT'}"
            print(
                f"{m['name']:<16} {m['dof']:>3} {m['total']:>10.2f} {m['temporaries']:>6} {m['rss_mb']:>8.0f}   "
                f"{m['error']:.1e}{goal}",
                flush=True,
            )
        return
    names = (
        [Path(r).stem for r in args.robots]
        if args.robots is not None
        else sorted(p.stem for p in (ROOT / "robots").glob("*.yaml")) + ["puma_dense"]
    )
    header = (
        f"{'robot':<16} {'dof':>3} {'total s':>8} "
        + " ".join(f"{s[:8]:>8}" for s in STAGES)
        + f" {'temps':>6} {'RSS MB':>8}"
    )
    print(header + "\n" + "-" * len(header))
    for name in names:
        print(row(run(name)), flush=True)
    for name in args.trees:
        print(row(run(f"tree:{name}")), flush=True)
    if args.no_chains:
        return
    ns, times = [], []
    for n in range(2, args.max_n + 1):
        m = run(f"chain:{n}")
        ns.append(n)
        times.append(m["total"])
        print(row(m), flush=True)
    if len(ns) >= 3:
        slope = np.polyfit(np.log(ns), np.log(times), 1)[0]
        tail = np.polyfit(np.log(ns[-4:]), np.log(times[-4:]), 1)[0] if len(ns) >= 4 else slope
        print(
            f"\ntotal time grows as n^{slope:.2f} over n = {ns[0]}..{ns[-1]} (n^{tail:.2f} over the last four; target: "
            "at most n^3)"
        )


if __name__ == "__main__":
    main()
