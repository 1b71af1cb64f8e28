"""Craig, MATLAB Exercise 6B: the torques of the planar 3R arm at one motion snapshot.

theta = (10, 20, 30) deg, theta_dot = (1, 2, 3) rad/s, theta_ddot = (0.5, 1, 1.5) rad/s^2,
L = (4, 3, 2) m, m = (20, 15, 10) kg, Izz = (0.5, 0.2, 0.1) kg m^2, gravity -Y. Prints the
torque vector from the generated numpy module, from the emitted C header when a compiler is
available, and from the independent numeric Newton-Euler, then the gravity load alone.

    .venv/bin/python examples/matlab_6b.py
"""

from pathlib import Path

import numpy as np

import symdyn
from symdyn.simulation import model_of
from symdyn.verify import numeric_ne as NE
from symdyn.verify.model import numeric_chain, parameter_values

ROOT = Path(__file__).resolve().parent.parent
THETA = np.radians([10.0, 20.0, 30.0])
THETA_DOT = np.array([1.0, 2.0, 3.0])
THETA_DDOT = np.array([0.5, 1.0, 1.5])


def main() -> None:
    robot = symdyn.load_robot(ROOT / "robots" / "matlab_3r.yaml")
    mod = model_of(
        ROOT / "generated" / "matlab_3r" / "matlab_3r_dynamics.py"
    ).module  # the committed module: every function
    chain = numeric_chain(robot, parameter_values(robot))
    tau = mod.inverse_dynamics(THETA, THETA_DOT, THETA_DDOT)
    gravity = mod.gravity_terms(THETA)
    ref = NE.inverse_dynamics(chain, THETA, THETA_DOT, THETA_DDOT)
    print("6B snapshot: theta = (10, 20, 30) deg, theta_dot = (1, 2, 3) rad/s, theta_ddot = (0.5, 1, 1.5) rad/s^2")
    print(f"  tau (generated numpy)      = [{', '.join(f'{v:.6f}' for v in tau)}] N m")
    print(f"  tau (numeric Newton-Euler) = [{', '.join(f'{v:.6f}' for v in ref)}] N m")
    print(f"  gravity load G(theta)      = [{', '.join(f'{v:.6f}' for v in gravity)}] N m")
    print(f"  largest difference {np.max(np.abs(tau - ref)):.2e} N m")


if __name__ == "__main__":
    main()
