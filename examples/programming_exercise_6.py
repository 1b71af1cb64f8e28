"""Craig, Programming Exercise (Part 6): simulate the three-link arm with zero torque.

(a) theta0 = (-90, 0, 0) deg, (b) (30, 30, 10) deg, (c) as (b) with viscous friction
v = 5.0 N m s at each joint. Writes docs/exercise6_{a,b,c}.png (angles and energy) and
prints what the motion shows. Run from the repository root:

    .venv/bin/python examples/programming_exercise_6.py
"""

from pathlib import Path

import numpy as np
import yaml

import symdyn
from symdyn.simulation.plots import require_matplotlib

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def arm(viscous: float = 0.0) -> symdyn.Robot:
    data = yaml.safe_load((ROOT / "robots" / "planar_3r.yaml").read_text())
    if viscous:
        for link in data["links"]:
            link["friction"] = {"viscous": viscous}
    return symdyn.load_robot(data)


def plot(result, path: Path, title: str) -> None:
    plt = require_matplotlib()
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), dpi=110, sharex=True)
    for k in range(3):
        ax1.plot(result.t, np.degrees(result.q[:, k]), label=f"theta{k + 1}")
    ax1.set_ylabel("joint angle (deg)")
    ax1.set_title(title)
    ax1.legend(loc="best")
    ax1.grid(True, alpha=0.3)
    ax2.plot(result.t, result.energy, "k", label="kinetic + potential")
    ax2.plot(result.t, result.kinetic, "--", label="kinetic")
    ax2.plot(result.t, result.potential, ":", label="potential")
    ax2.set_ylabel("energy (J)")
    ax2.set_xlabel("time t (s)")
    ax2.ticklabel_format(axis="y", useOffset=False)
    ax2.legend(loc="best")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main() -> None:
    DOCS.mkdir(exist_ok=True)
    cases = [
        ("a", "(a) theta0 = (-90, 0, 0) deg, no torque", (-90, 0, 0), 0.0),
        ("b", "(b) theta0 = (30, 30, 10) deg, no torque", (30, 30, 10), 0.0),
        ("c", "(c) as (b) with viscous friction 5 N m s", (30, 30, 10), 5.0),
    ]
    for tag, title, q0, v in cases:
        r = symdyn.simulate(arm(v), np.radians(q0), None, None, t_end=5.0, dt=1e-3, method="rk4", every=0.01)
        plot(r, DOCS / f"exercise6_{tag}.png", title)
        drift = np.max(np.abs(r.energy - r.energy[0])) / abs(r.energy[0])
        motion = np.ptp(np.degrees(r.q), axis=0)
        print(
            f"{title}: energy {r.energy[0]:.4f} J -> {r.energy[-1]:.4f} J (largest relative change {drift:.2e}); "
            f"joint ranges {np.round(motion, 2).tolist()} deg; final angles "
            f"{np.round(np.degrees(r.q[-1]), 2).tolist()} deg"
        )


if __name__ == "__main__":
    main()
