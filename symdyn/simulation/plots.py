"""Plots of simulations (matplotlib is an optional extra: pip install 'symdyn[plot]')."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from ..errors import SymdynError

__all__ = ["require_matplotlib", "plot_simulation", "simulation_png", "simulation_figure", "plot_series"]

PLOT_HINT = "plotting needs matplotlib: pip install 'symdyn[plot]' (or pip install matplotlib)"


def require_matplotlib():
    """matplotlib.pyplot with a file-only backend, or a one-line SymdynError."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SymdynError(None, "--plot", PLOT_HINT) from None
    return plt


def plot_series(
    path: Path,
    t: np.ndarray,
    series: np.ndarray,
    *,
    title: str,
    ylabel: str,
    labels: Sequence[str],
    xlabel: str = "time t (s)",
) -> None:
    """One labelled figure: a line and a legend entry per component."""
    plt = require_matplotlib()
    fig, ax = plt.subplots(figsize=(7, 4), dpi=110)
    for k, label in enumerate(labels):
        ax.plot(t, series[:, k], label=label)
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)  # beside the axes, not over the lines
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_simulation(
    path: Path, result, *, deg: bool = False, revolute: Sequence[bool] | None = None, title: str = ""
) -> None:
    """Joint positions, rates and total energy of a simulation, one panel each, written to ``path``
    (PNG, atomically: :func:`symdyn.codegen.files.write_atomic`)."""
    from ..codegen.files import write_atomic

    write_atomic(Path(path), simulation_png(result, deg=deg, revolute=revolute, title=title))


def simulation_png(result, *, deg: bool = False, revolute: Sequence[bool] | None = None, title: str = "") -> bytes:
    """The PNG bytes of :func:`plot_simulation`."""
    import io

    plt = require_matplotlib()
    fig = simulation_figure(result, deg=deg, revolute=revolute, title=title)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


def simulation_figure(result, *, deg: bool = False, revolute: Sequence[bool] | None = None, title: str = ""):
    """The figure of :func:`plot_simulation` (matplotlib Figure), legends beside the panels."""
    plt = require_matplotlib()
    if result.q.shape[1] == result.qd.shape[1] + 1:
        return _floating_figure(plt, result, deg=deg, revolute=revolute, title=title)
    n = result.q.shape[1]
    revolute = list(revolute) if revolute is not None else [True] * n
    scale = np.array([180 / np.pi if (deg and r) else 1.0 for r in revolute])
    unit = "deg" if deg else "rad"
    fig, axes = plt.subplots(3, 1, figsize=(8.5, 8), dpi=110, sharex=True)
    for k in range(n):
        u = unit if revolute[k] else "m"
        axes[0].plot(result.t, result.q[:, k] * scale[k], label=f"q{k + 1} ({u})")
        axes[1].plot(result.t, result.qd[:, k] * scale[k], label=f"qd{k + 1} ({u}/s)")
    axes[2].plot(result.t, result.energy, label="kinetic + potential", color="k")
    axes[2].ticklabel_format(axis="y", useOffset=False)
    axes[0].set_ylabel(f"joint position ({unit} / m)")
    axes[1].set_ylabel(f"joint rate ({unit}/s / m/s)")
    axes[2].set_ylabel("energy (J)")
    axes[2].set_xlabel("time t (s)")
    return _finished(fig, axes, title)


def roll_pitch_yaw(quat: np.ndarray) -> np.ndarray:
    """(N, 3) roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll), URDF's) of unit quaternions (N, 4) (x, y, z, w)."""
    x, y, z, w = (quat[:, k] for k in range(4))
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.column_stack([roll, pitch, yaw])


def _floating_figure(plt, result, *, deg: bool, revolute, title: str):
    """A floating base's run: the base position and orientation (roll, pitch, yaw), the joints'
    positions and rates, the total energy."""
    n = result.qd.shape[1] - 6
    revolute = list(revolute) if revolute is not None else [True] * n
    scale = np.array([180 / np.pi if (deg and r) else 1.0 for r in revolute])
    unit = "deg" if deg else "rad"
    a = 180 / np.pi if deg else 1.0
    fig, axes = plt.subplots(5, 1, figsize=(8.5, 12), dpi=110, sharex=True)
    for k, label in enumerate(("x", "y", "z (height)")):
        axes[0].plot(result.t, result.q[:, k], label=f"base {label} (m)")
    rpy = roll_pitch_yaw(result.q[:, 3:7])
    for k, label in enumerate(("roll", "pitch", "yaw")):
        axes[1].plot(result.t, rpy[:, k] * a, label=f"base {label} ({unit})")
    for k in range(n):
        u = unit if revolute[k] else "m"
        axes[2].plot(result.t, result.q[:, 7 + k] * scale[k], label=f"q{8 + k} ({u})")
        axes[3].plot(result.t, result.qd[:, 6 + k] * scale[k], label=f"qd{7 + k} ({u}/s)")
    axes[4].plot(result.t, result.energy, label="kinetic + potential", color="k")
    axes[4].ticklabel_format(axis="y", useOffset=False)
    axes[0].set_ylabel("base position (m)")
    axes[1].set_ylabel(f"base orientation ({unit})")
    axes[2].set_ylabel(f"joint position ({unit} / m)")
    axes[3].set_ylabel(f"joint rate ({unit}/s / m/s)")
    axes[4].set_ylabel("energy (J)")
    axes[4].set_xlabel("time t (s)")
    return _finished(fig, axes, title)


def _finished(fig, axes, title: str):
    """Grids, legends beside the panels (never over the curves: six joints of an arm start bunched),
    the title on the first panel, a tight layout."""
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8)
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    return fig
