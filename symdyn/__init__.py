"""symdyn: symbolic closed-form manipulator dynamics.

Public API:
    load_robot(path_or_text) -> Robot      read and validate a description
    derive(robot, method=..., cartesian="auto") -> Dynamics   closed-form dynamics
    latex(dynamics, what=...) -> str       equations in the textbook's notation
    generate(robot, out_dir, targets=...) -> (Generated, files)   derive, emit and write every target
    check(robot, targets=...) -> CheckResult   every emitted function against the numeric references
    simulate(robot_or_module, q0, qd0, tau, t_end, dt, method=...) -> SimulationResult
    SymdynError                            one-line error with file and field path
    Robot, Link, Tool, Task, Parameter     the frozen robot model
"""

from ._version import __version__  # noqa: E402
from .derive import derive
from .errors import SymdynError, SymdynWarning
from .latex import latex
from .model import DH, Friction, Link, Parameter, Robot, Task, Tool
from .pipeline import check, generate, load_robot
from .result import Dynamics
from .simulation import SimulationResult, Stepper, simulate

__all__ = [
    "load_robot",
    "derive",
    "latex",
    "generate",
    "check",
    "simulate",
    "SimulationResult",
    "Stepper",
    "Dynamics",
    "SymdynError",
    "SymdynWarning",
    "Robot",
    "Link",
    "Tool",
    "Task",
    "Parameter",
    "DH",
    "Friction",
    "__version__",
]
