"""Batches: the throughput of the C header's NAME_<function>_batch against a loop of single calls (issue 31).

Run:  .venv/bin/python benchmarks/batch.py [--robots puma560 panda] [--n 1024] [--runs 21] [--lanes 8] [--json FILE]

For each robot the header is derived (``robots/NAME.yaml``, or any description path) with the
batched functions (inverse dynamics, M, forward dynamics and both derivatives), one C driver
(``benchmarks/batch_driver.c.j2``) includes them all and is compiled with ``-O3 -march=native``.
Every function runs on the same n random states: each of the runs times the loop of n single
calls, then the batch call on the same arrays, each repeated until it lasts a minimum time, so a
busy moment of the machine falls on both. The table gives the medians of the per-state times and
the median of the per-run ratios (loop time / batch time) with the smallest and largest, and the
largest relative difference between the two results (they should agree to rounding).

Target (issue 31): at least 2.5x on puma560 and panda at n = 1024.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

import jinja2  # noqa: E402

import symdyn  # noqa: E402
from symdyn.codegen.emit import build  # noqa: E402
from symdyn.codegen.functions import BATCHED  # noqa: E402

TARGET = 2.5

#: (single call, batch call, output size, second output) of each batched function; arrays of
#: the driver: q, qd, x3 (qdd or tau), outputs a, b, c, statuses st
_CALLS = {
    "inverse_dynamics": (
        "P_inverse_dynamics(q + s * NQ, qd + s * NV, x3 + s * NV, a1 + s * NV)",
        "P_inverse_dynamics_batch(N, q, qd, x3, a2)",
        "NV",
        False,
    ),
    "mass_matrix": ("P_mass_matrix(q + s * NQ, a1 + s * NV * NV)", "P_mass_matrix_batch(N, q, a2)", "NV * NV", False),
    "forward_dynamics": (
        "st[s] = P_forward_dynamics(q + s * NQ, qd + s * NV, x3 + s * NV, a1 + s * NV)",
        "P_forward_dynamics_batch(N, q, qd, x3, a2, st)",
        "NV",
        False,
    ),
    "inverse_dynamics_derivatives": (
        "P_inverse_dynamics_derivatives(q + s * NQ, qd + s * NV, x3 + s * NV, a1 + s * NV * NV, b1 + s * NV * NV)",
        "P_inverse_dynamics_derivatives_batch(N, q, qd, x3, a2, b2)",
        "NV * NV",
        True,
    ),
    "forward_dynamics_derivatives": (
        "st[s] = P_forward_dynamics_derivatives(q + s * NQ, qd + s * NV, x3 + s * NV, a1 + s * NV * NV, "
        "b1 + s * NV * NV, c1 + s * NV * NV)",
        "P_forward_dynamics_derivatives_batch(N, q, qd, x3, a2, b2, c2, st)",
        "NV * NV",
        True,
    ),
}


def _robot(name: str):
    path = Path(name)
    if not path.suffix:
        path = ROOT / "robots" / f"{name}.yaml"
    return symdyn.load_robot(path)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", nargs="+", default=["puma560", "panda"])
    ap.add_argument("--n", type=int, default=1024, help="states per call (default 1024)")
    ap.add_argument("--runs", type=int, default=21)
    ap.add_argument("--min-seconds", type=float, default=0.02, help="each timing repeats until it lasts this long")
    ap.add_argument("--lanes", type=int, default=8, choices=(4, 8), help="NAME_BATCH_LANES (default 8)")
    ap.add_argument("--keep", type=Path, default=None, metavar="DIR", help="keep the driver and headers here")
    ap.add_argument(
        "--json",
        type=Path,
        default=None,
        metavar="FILE",
        help='write {robot: {function: {"ratio": r, "spread": [lo, hi], "single_ns": t, "batch_ns": t}}}',
    )
    args = ap.parse_args()
    cc = os.environ.get("CC") or shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        raise SystemExit("batch.py needs a C compiler (gcc, or $CC)")
    work = Path(tempfile.mkdtemp(prefix="symdyn-batch-")) if args.keep is None else args.keep
    work.mkdir(parents=True, exist_ok=True)
    robots = []
    for name in args.robots:
        robot = _robot(name)
        gen = build(symdyn.derive(robot), targets=("c",), functions=BATCHED, jobs=None)
        header = work / f"{robot.name}_dynamics.h"
        header.write_text(gen.texts[f"{robot.name}_dynamics.h"])
        p = robot.name
        functions = [
            {
                "name": fn,
                "single": single.replace("P_", f"{p}_"),
                "batch": batch.replace("P_", f"{p}_"),
                "size": size,
                "more": more,
            }
            for fn, (single, batch, size, more) in _CALLS.items()
        ]
        robots.append({"name": p, "NAME": p.upper(), "header": header.name, "functions": functions})
        print(f"  derived {p}", flush=True)
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(HERE)),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
    )
    src = work / "batch_driver.c"
    src.write_text(
        env.get_template("batch_driver.c.j2").render(
            robots=robots, n=args.n, runs=args.runs, min_seconds=args.min_seconds
        )
    )
    exe = work / "batch_driver"
    defines = [f"-D{r['NAME']}_BATCH_LANES={args.lanes}" for r in robots]
    print(f"compiling {src.name} with {Path(cc).name} -O3 -march=native ...", flush=True)
    subprocess.run(
        [cc, "-std=c99", "-O3", "-march=native", *defines, f"-I{work}", str(src), "-o", str(exe), "-lm"], check=True
    )
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout
    rows: dict = {}
    print(
        f"\nn = {args.n} states per call, {args.runs} interleaved runs, {args.lanes} lanes; ratio = loop of single "
        "calls / batch\n"
    )
    print(
        f"| robot | function | single ns/state | batch ns/state | ratio [min - max] | target {TARGET}x | max rel. diff "
        "|"
    )
    print("|---|---|---:|---:|---:|---|---:|")
    for line in out.splitlines():
        robot, fn, single, batch, ratio, lo, hi, err = line.split()
        met = "met" if float(ratio) >= TARGET else "**short**"
        print(
            f"| {robot} | {fn} | {float(single):.1f} | {float(batch):.1f} | {float(ratio):.2f}x [{float(lo):.2f} - "
            f"{float(hi):.2f}] | {met} | {float(err):.1g} |"
        )
        rows.setdefault(robot, {})[fn] = {
            "ratio": float(ratio),
            "spread": [float(lo), float(hi)],
            "single_ns": float(single),
            "batch_ns": float(batch),
            "max_rel_diff": float(err),
        }
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=2, sort_keys=True) + "\n")
    if args.keep is None:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
