"""Craig, MATLAB Exercise 6A: inverse dynamics in a resolved-rate scheme for the steel 2R arm.

theta0 = (10, 90) deg, commanded Cartesian velocity xdot = (0, 0.5) m/s in {0}, 1 s with a
control step of 0.01 s: theta_dot = J^-1 xdot, theta_ddot = -J^-1 Jdot theta_dot, and
tau = M theta_ddot + V + G from the generated model, without gravity (g = 0) and with
gravity along -Y. Writes docs/matlab6a_<case>_<k>.png, k = 1..5, and prints a summary.

    .venv/bin/python examples/matlab_6a.py
"""

from pathlib import Path

import numpy as np

from symdyn.simulation import model_of
from symdyn.simulation.plots import plot_series

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def run(model, g: float):
    params = {"g": g}
    mod = model.module
    dt, steps = 0.01, 100
    xdot = np.array([0.0, 0.5])
    theta = np.radians([10.0, 90.0])
    rows = []
    for k in range(steps + 1):
        J = mod.jacobian(theta, params=params)
        theta_dot = np.linalg.solve(J, xdot)
        h = 1e-6  # Jdot = dJ/dt along theta_dot
        Jdot = (
            mod.jacobian(theta + h * theta_dot, params=params) - mod.jacobian(theta - h * theta_dot, params=params)
        ) / (2 * h)
        theta_ddot = -np.linalg.solve(J, Jdot @ theta_dot)
        tau = mod.inverse_dynamics(theta, theta_dot, theta_ddot, params=params)
        T = mod.forward_kinematics(theta, params=params)
        pose = [T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])]
        rows.append((k * dt, *theta, *theta_dot, *theta_ddot, *pose, *tau))
        theta = theta + theta_dot * dt  # resolved-rate update
    return np.array(rows)


def main() -> None:
    DOCS.mkdir(exist_ok=True)
    model = model_of(
        ROOT / "generated" / "planar_2r_steel" / "planar_2r_steel_dynamics.py"
    )  # the committed module: every function
    for case, g in (("nogravity", 0.0), ("gravity", 9.81)):
        data = run(model, g)
        t = data[:, 0]
        label = "without gravity" if g == 0 else "with gravity -Y"
        plot_series(
            DOCS / f"matlab6a_{case}_1.png",
            t,
            np.degrees(data[:, 1:3]),
            title=f"6A {label}: joint angles",
            ylabel="joint angle (deg)",
            labels=["theta1", "theta2"],
        )
        plot_series(
            DOCS / f"matlab6a_{case}_2.png",
            t,
            data[:, 3:5],
            title=f"6A {label}: joint rates",
            ylabel="joint rate (rad/s)",
            labels=["theta1_dot", "theta2_dot"],
        )
        plot_series(
            DOCS / f"matlab6a_{case}_3.png",
            t,
            data[:, 5:7],
            title=f"6A {label}: joint accelerations",
            ylabel="joint acceleration (rad/s^2)",
            labels=["theta1_ddot", "theta2_ddot"],
        )
        plot_series(
            DOCS / f"matlab6a_{case}_4.png",
            t,
            data[:, 7:10],
            title=f"6A {label}: Cartesian pose of the tool",
            ylabel="x, y (m); phi (rad)",
            labels=["x (m)", "y (m)", "phi (rad)"],
        )
        plot_series(
            DOCS / f"matlab6a_{case}_5.png",
            t,
            data[:, 10:12],
            title=f"6A {label}: joint torques",
            ylabel="torque (N m)",
            labels=["tau1", "tau2"],
        )
        print(
            f"6A {label}: tau(0) = {np.round(data[0, 10:12], 4).tolist()} N m, tau(1 s) = "
            f"{np.round(data[-1, 10:12], 4).tolist()} N m; "
            f"tip moves from ({data[0, 7]:.4f}, {data[0, 8]:.4f}) to ({data[-1, 7]:.4f}, {data[-1, 8]:.4f}) m"
        )


if __name__ == "__main__":
    main()
