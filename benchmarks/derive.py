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
no faster than n^3.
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

STAGES = ("kinematics", "newton_euler", "cartesian", "optimize", "emit_c", "emit_python")


def measure_one(spec: str) -> dict:
    """Build (derive + optimise + emit C and numpy) one robot in this process."""
    import symdyn
    from symdyn.codegen.emit import build
    from symdyn.verify.chains import spatial_chain

    if spec.startswith("chain:"):
        n = int(spec.split(":")[1])
        robot = symdyn.load_robot(spatial_chain(n, seed=n, prismatic=(n - 2,) if n > 3 else ()))
    else:
        robot = symdyn.load_robot(ROOT / "robots" / f"{spec}.yaml")
    start = time.perf_counter()
    gen = build(robot, targets=("c", "python"))
    total = time.perf_counter() - start
    rss_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return {"name": robot.name, "dof": robot.dof, "total": total, "stages": gen.seconds,
            "temporaries": len(gen.dynamics.temporaries), "rss_mb": rss_kb / 1024.0}


def run(spec: str) -> dict:
    done = subprocess.run([sys.executable, __file__, "--one", spec], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"{spec}: {done.stderr.strip().splitlines()[-1] if done.stderr.strip() else 'failed'}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def row(m: dict) -> str:
    stages = " ".join(f"{m['stages'].get(s, 0.0):>8.2f}" for s in STAGES)
    return f"{m['name']:<16} {m['dof']:>3} {m['total']:>8.2f} {stages} {m['temporaries']:>6} {m['rss_mb']:>8.0f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=10, help="largest generic chain (default 10)")
    parser.add_argument("--robots", nargs="*", default=None, help="shipped robots, NAME or robots/NAME.yaml (default: every one)")
    parser.add_argument("--no-chains", action="store_true", help="skip the generic chains")
    parser.add_argument("--one", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.one:
        print(json.dumps(measure_one(args.one)))
        return
    names = [Path(r).stem for r in args.robots] if args.robots is not None else sorted(p.stem for p in (ROOT / "robots").glob("*.yaml"))
    header = f"{'robot':<16} {'dof':>3} {'total s':>8} " + " ".join(f"{s[:8]:>8}" for s in STAGES) + f" {'temps':>6} {'RSS MB':>8}"
    print(header + "\n" + "-" * len(header))
    for name in names:
        print(row(run(name)), flush=True)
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
        print(f"\ntotal time grows as n^{slope:.2f} over n = {ns[0]}..{ns[-1]} (n^{tail:.2f} over the last four; target: at most n^3)")


if __name__ == "__main__":
    main()
