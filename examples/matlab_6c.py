"""Craig, MATLAB Exercise 6C: forward dynamics of the planar 3R arm for 4 s.

tau = (20, 5, 1) N m constant, theta0 = (-60, 90, 30) deg, theta_dot0 = 0, no gravity
(g = 0 for this run). Writes docs/matlab6c_angles.png and docs/matlab6c_rates.png.

    .venv/bin/python examples/matlab_6c.py
"""

from pathlib import Path

import numpy as np

import symdyn
from symdyn.simulation import with_overrides
from symdyn.simulation.plots import plot_series

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def main() -> None:
    DOCS.mkdir(exist_ok=True)
    robot = with_overrides(symdyn.load_robot(ROOT / "robots" / "matlab_3r.yaml"), {"g": 0.0})
    r = symdyn.simulate(
        robot, np.radians([-60.0, 90.0, 30.0]), None, [20.0, 5.0, 1.0], t_end=4.0, dt=1e-3, method="rk4", every=0.01
    )
    labels = ["theta1", "theta2", "theta3"]
    plot_series(
        DOCS / "matlab6c_angles.png",
        r.t,
        np.degrees(r.q),
        title="6C: joint angles, tau = (20, 5, 1) N m, no gravity",
        ylabel="joint angle (deg)",
        labels=labels,
    )
    plot_series(
        DOCS / "matlab6c_rates.png",
        r.t,
        r.qd,
        title="6C: joint rates, tau = (20, 5, 1) N m, no gravity",
        ylabel="joint rate (rad/s)",
        labels=[f"{x}_dot" for x in labels],
    )
    power = np.sum(r.tau * r.qd, axis=1)
    work = float(np.sum((power[1:] + power[:-1]) * np.diff(r.t)) / 2)  # trapezoidal rule
    print(
        f"6C: final angles {np.round(np.degrees(r.q[-1]), 3).tolist()} deg, rates {np.round(r.qd[-1], 4).tolist()} "
        "rad/s; "
        f"kinetic energy {r.kinetic[-1]:.4f} J = work of the torques {work:.4f} J"
    )


if __name__ == "__main__":
    main()
