"""Numerical integration of Θ̈ = M⁻¹(τ − V − G − F) (6.115).

* ``euler`` is exactly Craig's (6.117):
  Θ̇(t+Δt) = Θ̇(t) + Θ̈(t)Δt,  Θ(t+Δt) = Θ(t) + Θ̇(t)Δt + ½Θ̈(t)Δt²;
* ``rk4`` is the classical fourth-order Runge–Kutta method on (Θ, Θ̇);
* ``rk45`` is adaptive: scipy's ``solve_ivp(method="RK45")`` when scipy is
  installed, otherwise the Dormand–Prince 5(4) pair below with error control.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["euler_step", "rk4_step", "dormand_prince", "Accel", "Manifold"]

#: qdd = accel(t, q, qd)
Accel = Callable[[float, np.ndarray, np.ndarray], np.ndarray]


def euler_step(
    accel: Accel, t: float, q: np.ndarray, qd: np.ndarray, dt: float, manifold: "Manifold | None" = None
) -> tuple[np.ndarray, np.ndarray]:
    """One step of (6.117) (on a floating base: q ⊕ (Θ̇Δt + ½Θ̈Δt²), :class:`Manifold`)."""
    qdd = accel(t, q, qd)
    if manifold is not None:
        return manifold.plus(q, qd * dt + 0.5 * qdd * dt * dt), qd + qdd * dt
    return q + qd * dt + 0.5 * qdd * dt * dt, qd + qdd * dt


class Manifold:
    """The configuration space of a floating base: q ⊕ δ is the base pose times the SE(3)
    exponential of δ's first six entries (Pinocchio's integrate), the joints q + δ; dexpinv the
    inverse of the exponential's differential to second order in δ (Munthe-Kaas), what the
    Lie-group Runge–Kutta step (RKMK) needs to stay fourth order."""

    def plus(self, q: np.ndarray, delta: np.ndarray) -> np.ndarray:
        from ..verify.numeric_ne import integrate_floating

        return integrate_floating(q, delta, 1.0)

    @staticmethod
    def dexpinv(delta: np.ndarray, v: np.ndarray) -> np.ndarray:
        """v + ½ [δ, v] + 1/12 [δ, [δ, v]] on the base's twist (the joints: v): the δ̇ with
        d/dt (q ⊕ δ) = v for the body twist (q ⊕ δ = q exp(δ): δ̇ = dexp⁻¹ of −δ)."""

        def ad(a, b):  # the Lie bracket of twists (linear first): (φ × u + ρ × w, φ × w)
            return np.concatenate([np.cross(a[3:6], b[:3]) + np.cross(a[:3], b[3:6]), np.cross(a[3:6], b[3:6])])

        out = np.array(v, dtype=float)
        d, w = delta[:6], v[:6]
        first = ad(d, w)
        out[:6] = w + first / 2 + ad(d, first) / 12
        return out


def rk4_step(
    accel: Accel, t: float, q: np.ndarray, qd: np.ndarray, dt: float, manifold: Manifold | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """One classical Runge–Kutta step of the first-order system (q, qd)' = (qd, qdd); on a floating
    base (``manifold``) the Runge–Kutta–Munthe-Kaas step: the same stages in the tangent space at
    q, each stage's rate through dexpinv, the step q ⊕ δ."""
    if manifold is None:
        k1q, k1v = qd, accel(t, q, qd)
        k2q, k2v = qd + 0.5 * dt * k1v, accel(t + 0.5 * dt, q + 0.5 * dt * k1q, qd + 0.5 * dt * k1v)
        k3q, k3v = qd + 0.5 * dt * k2v, accel(t + 0.5 * dt, q + 0.5 * dt * k2q, qd + 0.5 * dt * k2v)
        k4q, k4v = qd + dt * k3v, accel(t + dt, q + dt * k3q, qd + dt * k3v)
        return (q + dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q), qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v))
    plus, dexpinv = manifold.plus, manifold.dexpinv
    k1q, k1v = qd, accel(t, q, qd)
    d2, v2 = 0.5 * dt * k1q, qd + 0.5 * dt * k1v
    k2q, k2v = dexpinv(d2, v2), accel(t + 0.5 * dt, plus(q, d2), v2)
    d3, v3 = 0.5 * dt * k2q, qd + 0.5 * dt * k2v
    k3q, k3v = dexpinv(d3, v3), accel(t + 0.5 * dt, plus(q, d3), v3)
    d4, v4 = dt * k3q, qd + dt * k3v
    k4q, k4v = dexpinv(d4, v4), accel(t + dt, plus(q, d4), v4)
    return plus(q, dt / 6 * (k1q + 2 * k2q + 2 * k3q + k4q)), qd + dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)


# Dormand–Prince 5(4) coefficients
_C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1])
_A = [
    [],
    [1 / 5],
    [3 / 40, 9 / 40],
    [44 / 45, -56 / 15, 32 / 9],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
]
_B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
_B4 = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])


def dormand_prince(
    f: Callable[[float, np.ndarray], np.ndarray],
    t0: float,
    y0: np.ndarray,
    t_eval: np.ndarray,
    *,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    max_step: float = np.inf,
    first_step: float | None = None,
) -> np.ndarray:
    """Solve y' = f(t, y) with adaptive Dormand–Prince steps; values at the increasing times t_eval.

    Each step is accepted when the embedded error estimate, scaled by atol + rtol|y|,
    has RMS norm ≤ 1; the step size follows the usual 0.9 (1/err)^(1/5) rule, bounded.
    Output times are hit exactly (the step is shortened to land on them).
    """
    y = np.asarray(y0, dtype=float).copy()
    t = float(t0)
    out = np.empty((len(t_eval), len(y)))
    h = first_step or min(max_step, max(1e-6, (t_eval[-1] - t0) / 1000 if len(t_eval) else 1e-3))
    k = 0
    while k < len(t_eval) and t_eval[k] <= t + 1e-15:
        out[k] = y
        k += 1
    fy = f(t, y)
    while k < len(t_eval):
        target = t_eval[k]
        h = min(h, max_step, target - t)
        stages = [fy]
        for i in range(1, 7):
            yi = y + h * sum(a * s for a, s in zip(_A[i], stages))
            stages.append(f(t + _C[i] * h, yi))
        y5 = y + h * sum(b * s for b, s in zip(_B5, stages))
        y4 = y + h * sum(b * s for b, s in zip(_B4, stages))
        scale = atol + rtol * np.maximum(np.abs(y), np.abs(y5))
        err = float(np.sqrt(np.mean(((y5 - y4) / scale) ** 2)))
        if err <= 1.0:
            t += h
            y = y5
            fy = stages[6]  # first-same-as-last
            if abs(t - target) <= 1e-12 * max(1.0, abs(target)):
                t = target
                out[k] = y
                k += 1
        factor = 0.9 * (1.0 / err) ** 0.2 if err > 0 else 5.0
        h = h * min(5.0, max(0.2, factor))
        if h < 1e-14:
            raise RuntimeError(f"rk45 step size underflow at t = {t:.6g}")
    return out
