"""Derivation speed: seconds per stage for each shipped robot and for generic spatial chains.

Run:  .venv/bin/python benchmarks/derive.py [--max-n 7] [--method newton_euler]

For every robot it prints the stage times of `symdyn.derive` (kinematics,
newton_euler or lagrange, cartesian), the time to build the full sympy
expressions of tau, M, V, G, F, B, C and Cm from the Newton–Euler
temporaries ("expressions"), the number of temporaries, and for the generic
chains the fitted growth exponent of the derivation time in n.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import symdyn  # noqa: E402
from symdyn.verify.chains import spatial_chain  # noqa: E402

ATTRS = ("tau", "M", "V", "G", "F", "B", "C", "coriolis_matrix")


def measure(robot: symdyn.Robot, method: str) -> dict:
    start = time.perf_counter()
    dyn = symdyn.derive(robot, method=method)
    derive_s = time.perf_counter() - start
    start = time.perf_counter()
    for attr in ATTRS:
        getattr(dyn, attr)
    expr_s = time.perf_counter() - start
    return {"derive": derive_s, "expressions": expr_s, "stages": dict(dyn.stage_seconds), "temporaries": len(dyn.temporaries), "cartesian": dyn.cartesian}


def row(name: str, dof: int, m: dict) -> str:
    stages = ", ".join(f"{k} {v:.3f}" for k, v in m["stages"].items())
    return f"{name:<18} {dof:>3} {m['derive']:>8.3f} {m['expressions']:>11.3f} {m['temporaries']:>6}   {stages}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-n", type=int, default=7, help="largest generic chain (default 7)")
    parser.add_argument("--method", default="newton_euler", choices=symdyn.derive.__globals__["METHODS"])
    args = parser.parse_args()
    header = f"{'robot':<18} {'dof':>3} {'derive s':>8} {'expressions':>11} {'temps':>6}   stages (s)"
    print(header)
    print("-" * len(header))
    for path in sorted((ROOT / "robots").glob("*.yaml")):
        robot = symdyn.load_robot(path)
        print(row(robot.name, robot.dof, measure(robot, args.method)), flush=True)
    ns, times = [], []
    for n in range(2, args.max_n + 1):
        robot = symdyn.load_robot(spatial_chain(n, seed=n, prismatic=(n - 2,) if n > 3 else ()))
        m = measure(robot, args.method)
        ns.append(n)
        times.append(m["derive"])
        print(row(f"spatial_{n}", n, m), flush=True)
    if len(ns) >= 3:
        slope = np.polyfit(np.log(ns), np.log(times), 1)[0]
        print(f"\nderivation time grows as n^{slope:.2f} over n = {ns[0]}..{ns[-1]} (generic spatial chains)")


if __name__ == "__main__":
    main()
