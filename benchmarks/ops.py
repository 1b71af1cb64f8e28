"""Operation counts of the generated functions, per robot, against the figures of issue 8.

Run:  .venv/bin/python benchmarks/ops.py [--robots puma560 panda ...] [--all-functions]

Counts are those of report.json (and of the generated files' header comments): the
straight-line programs after common-subexpression elimination, counted on the expression
trees as the printers emit them (a subtraction is an addition, x**2 one multiplication).
Issue 18's arm ``puma_dense`` (benchmarks/robots/puma_dense.yaml: PUMA geometry with the twists
written as doubles, dense centres of mass, full inertia tensors, a tool) has the targets inverse
dynamics <= 220 mul (stretch 200), mass matrix <= 125 (stretch 110), gravity <= 30, Coriolis
matrix <= 700. For the PUMA 560 the targets are: inverse dynamics <= 200 mul and <= 180 add (must: <= 250 /
<= 220), mass matrix <= 250 mul, gravity <= 60 mul. References for inverse dynamics at
n = 6: SymPyBotics 402 mul / 303 add for the PUMA, the general recursive Newton-Euler
93n - 108 = 450 mul, Craig's count (6.13) 126n - 99 = 657 mul / 106n - 92 = 544 add.

URDF robots (``--urdf NAME ...``, default ``panda_arm``): whole robots of example-robot-data as
``symdyn import-urdf`` takes them (tests/support/urdf_models.py, EXAMPLE_ROBOTS), with the
structure recovered and the joint frames chosen by the derivation. ``panda_arm`` is issue 15's
figure: ``panda.urdf --tip panda_link8 --drop panda_hand`` must cost at most 1.05x the
operations of robots/panda.yaml (the same link frames and inertias, Franka's modified-DH table)
for inverse dynamics, mass matrix and gravity. Needs example-robot-data (the verify extra).

Trees (``--trees NAME ...``, default ``allegro baxter``; issue 29): whole kinematic trees of
example-robot-data as ``symdyn import-urdf --tree`` takes them (EXAMPLE_TREES), with every
function's count, the frame functions of the benchmark's frame included, and how many entries of
M are exact zeros (joints on different branches: never computed).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))  # the tests' support helpers (example-robot-data models)

import symdyn  # noqa: E402
from symdyn.codegen.spec import function_specs  # noqa: E402
from symdyn.cost import craig_counts  # noqa: E402

MAIN = (
    "inverse_dynamics",
    "mass_matrix",
    "gravity_terms",
    "velocity_terms",
    "dynamics_terms",
    "forward_dynamics",
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
)
#: robot -> function -> (target mul, target add or None, must mul, must add)
TARGETS = {
    "puma560": {
        "inverse_dynamics": (200, 180, 250, 220),
        "mass_matrix": (250, None, None, None),
        "gravity_terms": (60, None, None, None),
    },
    # issue 18: the dense 6R arm (benchmarks/robots/puma_dense.yaml); "must" is the target, the
    # first figure the stretch
    "puma_dense": {
        "inverse_dynamics": (200, None, 220, None),
        "mass_matrix": (110, None, 125, None),
        "gravity_terms": (30, None, None, None),
        "coriolis_matrix": (700, None, None, None),
    },
}
#: robots measured beside the shipped ones (benchmarks/robots/)
EXTRA = {"puma_dense": ROOT / "benchmarks" / "robots" / "puma_dense.yaml"}
MAIN_EXTRA = ("coriolis_matrix",)


#: URDF robot -> (shipped robot it must match, factor) for inverse dynamics, mass matrix, gravity
URDF_TARGETS = {"panda_arm": ("panda", 1.05)}
CORE = ("inverse_dynamics", "mass_matrix", "gravity_terms")


def _urdf_robot(name: str):
    from support import urdf_models as UM

    return UM.example_robot(name)[0]  # panda_arm: the arm without its hand, as robots/panda.yaml models it


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robots", nargs="*", default=None, help="robots/NAME.yaml (default: every shipped robot)")
    parser.add_argument(
        "--urdf",
        nargs="*",
        default=["panda_arm"],
        metavar="NAME",
        help="URDF robots of example-robot-data (default: panda_arm; 'none' for none)",
    )
    parser.add_argument(
        "--trees",
        nargs="*",
        default=["allegro", "baxter"],
        metavar="NAME",
        help="kinematic trees of example-robot-data (EXAMPLE_TREES; default: allegro baxter; 'none' for none)",
    )
    parser.add_argument("--all-functions", action="store_true", help="every emitted function, not only the main ones")
    args = parser.parse_args()
    names = (
        args.robots
        if args.robots is not None
        else sorted(p.stem for p in (ROOT / "robots").glob("*.yaml")) + list(EXTRA)
    )
    urdf = [] if args.urdf in (["none"], []) else args.urdf
    counts: dict[str, dict] = {}
    header = f"{'robot':<16} {'dof':>3} {'function':<26} {'mul':>6} {'add':>6} {'div':>4} {'calls':>6}   target"
    print(header + "\n" + "-" * (len(header) + 30))
    short = []
    robots = [(name, lambda n=name: symdyn.load_robot(EXTRA.get(n, ROOT / "robots" / f"{n}.yaml"))) for name in names]
    robots += [(f"{name} (URDF)", lambda n=name: _urdf_robot(n)) for name in urdf]
    trees = [] if args.trees in (["none"], []) else args.trees
    frames = {}
    for name in trees:

        def load(n=name):
            from support import urdf_models as UM

            robot, _, frame = UM.example_tree(n)
            frames[f"{n} (tree)"] = frame
            return robot

        robots.append((f"{name} (tree)", load))
    for name, load in robots:
        robot = load()
        start = time.perf_counter()
        dyn = symdyn.derive(robot)
        specs = function_specs(dyn)
        seconds = time.perf_counter() - start
        counts[name] = {s.name: s.ops() for s in specs}
        bench_frame = None
        if name in frames:
            from symdyn.kinematics.operational import frame_identifiers

            bench_frame = (
                "frame_jacobian_" + dict(zip(robot.frame_names, frame_identifiers(robot.frame_names)))[frames[name]]
            )
            zeros = sum(1 for e in dyn.working.raw.M if e == 0)
            print(
                f"{name:<16} {robot.dof:>3} {'M: exact zeros':<26} {zeros:>6} of {robot.dof**2} entries (joints on "
                "different branches)"
            )
        for spec in specs:
            if (
                not args.all_functions
                and spec.name not in MAIN
                and not (spec.name in MAIN_EXTRA and name in EXTRA)
                and spec.name != bench_frame
            ):
                continue
            c = spec.ops()
            note = ""
            target = TARGETS.get(name, {}).get(spec.name)
            if target:
                tm, ta, mm, ma = target
                ok = c.mul <= tm and (ta is None or c.add <= ta)
                must = mm is None or (c.mul <= mm and (ma is None or c.add <= ma))
                goal = f"<= {tm} mul" + (f", <= {ta} add" if ta else "")
                mustgoal = f" (must <= {mm}/{ma})" if mm else ""
                note = f"{goal}{mustgoal}: " + (
                    "met" if ok else ("must met, stretch SHORT" if must and mm else "SHORT")
                )
                if not ok:
                    short.append(f"{name} {spec.name} {c.mul}/{c.add}")
            print(
                f"{name:<16} {robot.dof:>3} {spec.name:<26} {c.mul:>6} {c.add:>6} {c.div:>4} "
                f"{sum(c.calls.values()):>6}   {note}"
            )
        if robot.dof:
            mul, add = craig_counts(robot.dof)
            joint_frames = f"; {dyn.joint_frames} frames" + (
                f", {len(dyn.structure.snaps)} numbers made exact" if dyn.structure.snaps else ""
            )
            print(
                f"{'':<16} {'':>3} {'(Craig 6.13 for n = %d)' % robot.dof:<26} {mul:>6} {add:>6}   "
                f"93n-108 = {93 * robot.dof - 108} mul; derived and optimised in {seconds:.1f} s{joint_frames}"
            )
    for name in urdf:
        if name not in URDF_TARGETS:
            continue
        ref, factor = URDF_TARGETS[name]
        if ref not in counts:
            counts[ref] = {
                s.name: s.ops()
                for s in function_specs(
                    symdyn.derive(symdyn.load_robot(ROOT / "robots" / f"{ref}.yaml")), names=list(CORE)
                )
            }
        print(f"\n{name} (URDF) against robots/{ref}.yaml (target <= {factor:g}x):")
        for fn in CORE:
            a, b = counts[f"{name} (URDF)"][fn], counts[ref][fn]
            ratio = max(a.mul / max(b.mul, 1), a.add / max(b.add, 1))
            ok = ratio <= factor
            if not ok:
                short.append(f"{name} {fn} {ratio:.2f}x of {ref}")
            print(
                f"  {fn:<18} {a.mul:>5} mul {a.add:>5} add   vs {b.mul:>5} / {b.add:>5}   {ratio:.3f}x "
                f"{'met' if ok else 'SHORT'}"
            )
    print(
        "\nreferences (PUMA 560, inverse dynamics): SymPyBotics 402 mul / 303 add; recursive NE 93n - 108 = 450 mul; "
        "Craig 126n - 99 = 657 mul"
    )
    print("all targets met" if not short else "short of target: " + "; ".join(short))


if __name__ == "__main__":
    main()
