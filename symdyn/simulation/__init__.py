"""Dynamic simulation (Craig 6.12): integrate the generated forward dynamics.

``simulate(robot_or_module, q0, qd0, tau, t_end, dt, method="rk4" | "euler" | "rk45", every=None)``
integrates Θ̈ = M⁻¹(τ − V − G − F) (6.115) and samples time, joint positions,
rates, accelerations, torques and energy. ``Stepper`` mirrors the UPDATE
procedure of the Programming Exercise (Part 6).
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType
from typing import Callable, Mapping, Sequence

import numpy as np
import sympy as sp

from ..errors import SymdynError
from ..model import Parameter, Robot
from .integrators import dormand_prince, euler_step, rk4_step

__all__ = ["simulate", "SimulationResult", "Stepper", "Model", "model_of", "with_overrides", "METHODS"]

METHODS = ("euler", "rk4", "rk45")

_MODULE_CACHE: dict = {}
#: what a simulation calls of a generated module (built alone when simulating a Robot)
SIMULATION_FUNCTIONS = ("forward_dynamics", "inverse_dynamics", "kinetic_energy", "potential_energy")


class Model:
    """A generated numpy dynamics module with its parameter values."""

    def __init__(self, module: ModuleType, params: Mapping[str, float] | None = None):
        self.module = module
        self.dof = int(module.DOF)  # NV: the rates and accelerations
        self.nq = int(getattr(module, "NQ", self.dof))
        #: a floating base (NQ = NV + 1: position and quaternion first): integrated on the manifold
        self.floating = self.nq == self.dof + 1
        self.params = dict(params) if params else None
        missing = [k for k, v in module.PARAMS.items() if v is None and not (self.params and k in self.params)]
        if missing:
            raise SymdynError(
                None, "params", f"parameters {', '.join(missing)} have no value: give them (CLI: --set NAME=VALUE)"
            )

    def accel(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray, t: float = 0.0) -> np.ndarray:
        qdd, status = self.module.forward_dynamics(q, qd, tau, params=self.params)
        if np.any(status == 2):
            raise SymdynError(
                None,
                "",
                f"the state diverged at t = {t:.6g} s (not finite: q = {np.round(q, 6).tolist()}, "
                f"qd = {np.round(qd, 6).tolist()}): a smaller --dt, or torques that do not run away?",
            )
        if np.any(status):
            raise SymdynError(
                None, "", f"mass matrix not positive definite at t = {t:.6g} s (q = {np.round(q, 6).tolist()})"
            )
        return qdd

    def energy(self, q: np.ndarray, qd: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (
            self.module.kinetic_energy(q, qd, params=self.params),
            self.module.potential_energy(q, params=self.params),
        )

    def inverse_dynamics(self, q, qd, qdd):
        return self.module.inverse_dynamics(q, qd, qdd, params=self.params)


def with_overrides(
    robot: Robot, values: Mapping[str, float] | None = None, gravity: Sequence[float] | None = None
) -> Robot:
    """A new robot with parameter values replaced (made constants) and/or another gravity vector."""
    params = list(robot.parameters)
    for name, value in (values or {}).items():
        try:
            idx = next(i for i, p in enumerate(params) if p.name == name)
        except StopIteration:
            known = ", ".join(p.name for p in params) or "none"
            raise SymdynError(
                robot.source, f"--set {name}", f"unknown parameter {name!r} (declared: {known})"
            ) from None
        params[idx] = Parameter(name, "constant", sp.Rational(repr(float(value))))
    changes: dict = {"parameters": tuple(params)}
    if gravity is not None:
        if len(gravity) != 3:
            raise SymdynError(robot.source, "--gravity", f"needs 3 components, got {len(gravity)}")
        changes["gravity"] = sp.ImmutableMatrix([sp.Rational(repr(float(g))) for g in gravity])
    return dataclasses.replace(robot, **changes)


def model_of(source, params: Mapping[str, float] | None = None) -> Model:
    """A Model from a Robot, a generated numpy module, or a path to a module or description."""
    if isinstance(source, Model):
        return source
    if isinstance(source, ModuleType):
        return Model(source, params)
    if isinstance(source, (str, os.PathLike)) and str(source).endswith(".py"):
        from ..codegen.modules import load_module

        return Model(load_module(Path(source)), params)
    if isinstance(source, (str, os.PathLike)):
        from ..pipeline import load_robot

        source = load_robot(source)
    if not isinstance(source, Robot):
        raise TypeError(f"simulate needs a Robot, a generated numpy module or a path, got {type(source).__name__}")
    missing = [p.name for p in source.parameters if p.value is None and not (params and p.name in params)]
    if missing:  # before any derivation
        raise SymdynError(
            source.source,
            "parameters",
            f"parameters {', '.join(missing)} have no value: give them (CLI: --set NAME=VALUE)",
        )
    key = (source.name, source.sha256, source.gravity, source.parameters)
    module = _MODULE_CACHE.get(key)
    if module is None:
        from ..codegen.emit import build
        from ..codegen.modules import load_module
        from ..derive import derive

        gen = build(derive(source), targets=("python",), functions=SIMULATION_FUNCTIONS)
        with tempfile.TemporaryDirectory(prefix="symdyn-sim-") as folder:  # the module is loaded, then the file goes
            path = Path(folder) / f"{source.name}_dynamics.py"
            path.write_text(gen.texts[path.name])
            module = load_module(path)
        _MODULE_CACHE[key] = module
    return Model(module, params)


@dataclass(frozen=True)
class SimulationResult:
    """Samples of a simulation: t (N,), q (N, NQ), qd, qdd, tau (N, NV), energies (N,) (NQ = NV = n
    on a fixed base; 7 + n and 6 + n on a floating base)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    method: str
    dt: float

    @property
    def energy(self) -> np.ndarray:
        """Total energy k + u per sample (6.69–6.74)."""
        return self.kinetic + self.potential

    @property
    def floating(self) -> bool:
        """A floating base's run: q has one entry more than qd (position and quaternion first)."""
        return self.q.shape[1] == self.qd.shape[1] + 1

    def columns(self) -> list[str]:
        nq, nv = self.q.shape[1], self.qd.shape[1]
        return [
            "t",
            *(f"q{i}" for i in range(1, nq + 1)),
            *(f"{p}{i}" for p in ("qd", "qdd", "tau") for i in range(1, nv + 1)),
        ]

    def table(self) -> np.ndarray:
        return np.column_stack([self.t, self.q, self.qd, self.qdd, self.tau])


def _torque_function(tau, n: int) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray]:
    if callable(tau):

        def f(t, q, qd):
            value = np.asarray(tau(t, q, qd), dtype=float)
            if value.shape != (n,):
                raise SymdynError(None, "tau", f"tau(t, q, qd) must return {n} values, got shape {value.shape}")
            return value

        return f
    value = np.asarray(tau if tau is not None else np.zeros(n), dtype=float)
    if value.shape != (n,):
        raise SymdynError(None, "tau", f"needs {n} values, got {value.size}")
    return lambda t, q, qd: value


def _vector(x, n: int, name: str) -> np.ndarray:
    v = np.asarray(x if x is not None else np.zeros(n), dtype=float)
    if v.shape != (n,):
        raise SymdynError(None, name, f"needs {n} values, got {v.size}")
    if not np.all(np.isfinite(v)):
        raise SymdynError(None, name, "must be finite")
    return v


def _unit_quaternion(q: np.ndarray, name: str) -> np.ndarray:
    """A floating base's q with its quaternion (entries 3-6) unit: refused when it is far from unit."""
    norm = float(np.linalg.norm(q[3:7]))
    if not abs(norm - 1.0) <= 1e-6:
        raise SymdynError(
            None,
            name,
            f"the base quaternion q[3:7] = {np.round(q[3:7], 6).tolist()} has norm {norm:.6g}: it must be unit",
        )
    out = q.copy()
    out[3:7] /= norm
    return out


#: a run takes at most this many steps and keeps at most this many samples (memory: n doubles each)
MAX_STEPS = 10**7
MAX_SAMPLES = 10**6
#: rk45 takes at most max(RK45_MIN_STEPS, RK45_STEPS_PER_SECOND T, RK45_STEPS_PER_DT T/dt) steps,
#: accepted and rejected (about 0.6 ms of work each): free motion needs about 1,200 a simulated
#: second at dt = 1 ms, an arm spun to 1,000 rad/s 13,000; past the bound the motion is too fast
#: or stiff for rk45's tolerances and the run stops with an error
RK45_MIN_STEPS = 20000
RK45_STEPS_PER_SECOND = 20000
RK45_STEPS_PER_DT = 5


def check_times(t_end: float, dt: float, every: float | None = None) -> None:
    """The duration, step and sample period of a run: positive, finite and consistent
    (SymdynError naming ``duration``, ``dt`` or ``every``, which the CLI reports as its options)."""
    if not (isinstance(t_end, (int, float)) and np.isfinite(t_end) and t_end > 0):
        raise SymdynError(None, "duration", f"must be a positive number of seconds, got {t_end!r}")
    if not (isinstance(dt, (int, float)) and np.isfinite(dt) and dt > 0):
        raise SymdynError(None, "dt", f"must be a positive number of seconds, got {dt!r}")
    if dt > t_end:
        raise SymdynError(None, "dt", f"the step {dt:g} s is longer than the duration {t_end:g} s")
    if t_end / dt > MAX_STEPS:
        raise SymdynError(
            None,
            "dt",
            f"{t_end:g} s in steps of {dt:g} s would take {t_end / dt:.3g} steps (at most {MAX_STEPS:.0e}): "
            "a larger step or a shorter duration",
        )
    if every is not None:
        if not (isinstance(every, (int, float)) and np.isfinite(every) and every > 0):
            raise SymdynError(None, "every", f"must be a positive number of seconds, got {every!r}")
        if every > t_end:
            raise SymdynError(None, "every", f"the sample period {every:g} s is longer than the duration {t_end:g} s")
    samples = t_end / max(dt, every or dt)
    if samples > MAX_SAMPLES:
        raise SymdynError(
            None, "every", f"{samples:.3g} samples (at most {MAX_SAMPLES:.0e}): sample less often (every)"
        )


def simulate(
    robot_or_module,
    q0,
    qd0=None,
    tau=None,
    t_end: float = 1.0,
    dt: float = 1e-3,
    method: str = "rk4",
    every: float | None = None,
    *,
    params: Mapping[str, float] | None = None,
    progress: Callable[[float], None] | None = None,
) -> SimulationResult:
    """Integrate the forward dynamics (6.115) from (q0, qd0) for t_end seconds.

    Args:
        robot_or_module: a Robot, a generated numpy module, or a path to either.
        q0, qd0: initial joint positions and rates (radians, metres); qd0 defaults to 0 (6.116).
            On a floating base q0 has NQ entries (base position, unit quaternion (x, y, z, w),
            joints) and qd0 NV (the base's twist in its frame, joint rates): the motion is
            integrated on the manifold (q ⊕ v dt, Pinocchio's integrate) and the quaternion stays
            unit; rk45 is refused.
        tau: constant joint torques, or a callable tau(t, q, qd); None means zero.
        t_end, dt: duration and integration step (seconds); for rk45, dt is the largest step.
        method: "euler" (exactly 6.117), "rk4" or "rk45" (adaptive).
        every: sample period in seconds (default: every step).
        params: values of runtime/symbolic parameters of the generated module.
    """
    if method not in METHODS:
        raise SymdynError(None, "method", f"unknown method {method!r} (allowed: {', '.join(METHODS)})")
    check_times(t_end, dt, every)
    model = model_of(robot_or_module, params)
    q, qd, manifold = _initial_state(model, q0, qd0, method)
    torque = _torque_function(tau, model.dof)
    schedule = _schedule(t_end, dt, every)

    def accel(t, qq, vv):
        return model.accel(qq, vv, torque(t, qq, vv), t)

    if method == "rk45":
        Q, QD = _adaptive(accel, q, qd, schedule.times, dt, progress)
    else:
        step = euler_step if method == "euler" else rk4_step
        Q, QD = _fixed_steps(step, accel, q, qd, schedule, manifold, progress)
    if progress:
        progress(1.0)
    return _sampled(model, torque, schedule, Q, QD, method)


def _initial_state(model: Model, q0, qd0, method: str):
    """(q, qd, manifold) at t = 0: q0 and qd0 checked (qd0 = 0 when not given, 6.116); a floating
    base's quaternion made unit and its manifold (q ⊕ v dt), on which rk45 is refused."""
    q, qd = _vector(q0, model.nq, "q0"), _vector(qd0, model.dof, "qd0")
    manifold = None
    if model.floating:
        from .integrators import Manifold

        q = _unit_quaternion(q, "q0")
        manifold = Manifold()
        if method == "rk45":
            raise SymdynError(
                None, "method", "a floating base is integrated on its manifold by euler or rk4 (rk45 works on vectors)"
            )
    return q, qd, manifold


@dataclass(frozen=True)
class _Schedule:
    """The steps of a run: ``steps`` steps of ``dt`` (the last one shortened to end at ``t_end``),
    sampled after the steps ``samples`` (0 and the last included), at ``times``."""

    t_end: float
    dt: float
    steps: int
    samples: list[int]
    times: np.ndarray


def _schedule(t_end: float, dt: float, every: float | None) -> _Schedule:
    """The run's steps and samples: every step, or the step nearest each ``every`` seconds."""
    steps = int(round(t_end / dt))
    if abs(steps * dt - t_end) > 1e-9 * max(1.0, t_end):
        steps = int(np.ceil(t_end / dt))
    stride = 1 if every is None else max(1, int(round(every / dt)))
    sample_steps = list(range(0, steps + 1, stride))
    if sample_steps[-1] != steps:
        sample_steps.append(steps)
    times = np.array([min(k * dt, t_end) for k in sample_steps])
    return _Schedule(t_end=t_end, dt=dt, steps=steps, samples=sample_steps, times=times)


def _fixed_steps(step, accel, q, qd, schedule: _Schedule, manifold, progress):
    """(Q, QD) at the schedule's samples by fixed steps of ``step`` (euler: exactly 6.117, or rk4),
    on a floating base's manifold when there is one; ``progress`` told every tenth of the run."""
    steps, sample_steps, dt, t_end = schedule.steps, schedule.samples, schedule.dt, schedule.t_end
    Q = np.empty((len(schedule.times), len(q)))
    QD = np.empty((len(schedule.times), len(qd)))
    k = 0
    t = 0.0
    for s in range(steps + 1):
        if k < len(sample_steps) and sample_steps[k] == s:
            Q[k], QD[k] = q, qd
            k += 1
        if s == steps:
            break
        h = min(dt, t_end - s * dt) if s == steps - 1 else dt
        q, qd = step(accel, t, q, qd, h, manifold) if manifold is not None else step(accel, t, q, qd, h)
        t = (s + 1) * dt
        if progress and (s + 1) % max(1, steps // 10) == 0 and s + 1 < steps:
            progress(t / t_end)
    return Q, QD


def _sampled(model: Model, torque, schedule: _Schedule, Q, QD, method: str) -> SimulationResult:
    """The run's samples: time, the states, the torques and accelerations (6.115) at them and the
    energies (6.69-6.74)."""
    times = schedule.times
    taus = np.array([torque(t, a, b) for t, a, b in zip(times, Q, QD)])
    qdd = np.array([model.accel(a, b, c, t) for t, a, b, c in zip(times, Q, QD, taus)])
    kin, pot = model.energy(Q, QD)
    return SimulationResult(
        t=times,
        q=Q,
        qd=QD,
        qdd=qdd,
        tau=taus,
        kinetic=np.asarray(kin),
        potential=np.asarray(pot),
        method=method,
        dt=schedule.dt,
    )


class _TooManySteps(Exception):
    """rk45 ran past its bound of steps."""


def _adaptive(accel, q, qd, times, max_step, progress=None):
    """(Q, QD) at ``times`` by adaptive Dormand–Prince steps no longer than ``max_step``, at most
    max(RK45_MIN_STEPS, RK45_STEPS_PER_SECOND T, RK45_STEPS_PER_DT T/max_step) steps accepted and
    rejected (each costs 6 evaluations of the dynamics: the bound counts those)."""
    n = len(q)
    t_end = float(times[-1])
    bound = max(RK45_MIN_STEPS, int(RK45_STEPS_PER_SECOND * t_end), int(RK45_STEPS_PER_DT * t_end / max_step))
    state = {"evals": 0, "t": 0.0, "reported": 0.0, "qdd": 0.0, "joint": 0, "qd": 0.0}

    def f(t, y):
        state["evals"] += 1
        if state["evals"] > 6 * bound:
            raise _TooManySteps
        qdd = accel(t, y[:n], y[n:])
        k = int(np.argmax(np.abs(qdd))) if n else 0
        if n and abs(qdd[k]) > state["qdd"]:
            state["qdd"], state["joint"] = float(abs(qdd[k])), k
        state["t"] = max(state["t"], float(t))
        state["qd"] = max(state["qd"], float(np.max(np.abs(y[n:]), initial=0.0)))
        if progress and state["t"] - state["reported"] >= 0.1 * t_end:
            state["reported"] = state["t"]
            progress(state["t"] / t_end)
        return np.concatenate([y[n:], qdd])

    y0 = np.concatenate([q, qd])
    try:
        try:
            from scipy.integrate import solve_ivp
        except ImportError:  # own Dormand–Prince
            ys = dormand_prince(f, 0.0, y0, times, max_step=max_step)
        else:
            sol = solve_ivp(f, (0.0, t_end), y0, method="RK45", t_eval=times, rtol=1e-9, atol=1e-12, max_step=max_step)
            if not sol.success:
                raise SymdynError(None, "", f"rk45 failed: {sol.message}")
            ys = sol.y.T
    except _TooManySteps:
        raise SymdynError(
            None,
            "",
            f"rk45 took more than {bound} steps (accepted and rejected) and reached only about "
            f"t = {state['t']:.3g} s of {t_end:g} s: the motion is too fast or stiff for its tolerances (joint "
            f"{state['joint'] + 1} accelerates at up to {state['qdd']:.3g}, rates reach {state['qd']:.3g}); use a "
            "fixed-step integrator (--integrator rk4 with a small --dt), smaller torques or a shorter --duration",
        ) from None
    return ys[:, :n], ys[:, n:]


class Stepper:
    """UPDATE(tau, period) of the Programming Exercise (Part 6): advance the state by
    ``period`` seconds with integration steps of ``dt`` under constant torques ``tau``."""

    def __init__(self, robot_or_module, q, qd=None, *, dt: float = 1e-3, method: str = "euler", params=None):
        if method not in ("euler", "rk4"):
            raise SymdynError(None, "method", f"the stepper integrates with 'euler' or 'rk4', got {method!r}")
        self.model = model_of(robot_or_module, params)
        n = self.model.dof
        self.q = _vector(q, self.model.nq, "q")
        self.manifold = None
        if self.model.floating:
            from .integrators import Manifold

            self.q, self.manifold = _unit_quaternion(self.q, "q"), Manifold()
        self.qd = _vector(qd, n, "qd")
        self.t = 0.0
        self.dt = dt
        self._step = euler_step if method == "euler" else rk4_step

    def update(self, tau, period: float) -> tuple[np.ndarray, np.ndarray]:
        """Advance by ``period`` seconds; returns (theta, thetadot)."""
        torque = np.asarray(tau, dtype=float)
        steps = max(1, int(round(period / self.dt)))
        h = period / steps

        def accel(t, q, qd):
            return self.model.accel(q, qd, torque, t)

        for _ in range(steps):
            self.q, self.qd = self._step(accel, self.t, self.q, self.qd, h, self.manifold)
            self.t += h
        return self.q.copy(), self.qd.copy()
