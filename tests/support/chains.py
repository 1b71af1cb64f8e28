"""Generic spatial test chains (descriptions as mappings) for tests and benchmarks."""

from __future__ import annotations

import numpy as np

__all__ = ["spatial_chain"]


def _inertia(rng: np.random.Generator) -> dict[str, float]:
    """A physically valid full tensor: R diag(p) Rᵀ with p satisfying the triangle inequality."""
    a, b = rng.uniform(0.01, 0.1, 2)
    p = np.array([a, b, rng.uniform(abs(a - b) + 0.005, a + b - 0.005)])
    A = rng.normal(size=(3, 3))
    R, _ = np.linalg.qr(A)
    I = R @ np.diag(p) @ R.T
    r = lambda x: float(round(x, 6))  # noqa: E731
    return {
        "ixx": r(I[0, 0]),
        "iyy": r(I[1, 1]),
        "izz": r(I[2, 2]),
        "ixy": r(I[0, 1]),
        "ixz": r(I[0, 2]),
        "iyz": r(I[1, 2]),
    }


def spatial_chain(
    n: int,
    seed: int = 0,
    *,
    convention: str = "modified_dh",
    prismatic: tuple[int, ...] = (),
    friction: bool = True,
    name: str | None = None,
) -> dict:
    """A random spatial serial chain with numeric parameters: twists of 0 and ±90°, offsets,
    centre-of-mass offsets, full inertia tensors, friction and a tool."""
    rng = np.random.default_rng(seed)
    twists = ["0", "pi/2", "-pi/2"]
    links = []
    for i in range(n):
        r = lambda x: float(round(x, 3))  # noqa: E731
        link = {
            "name": f"link{i + 1}",
            "joint": "prismatic" if i in prismatic else "revolute",
            "alpha": twists[int(rng.integers(0, 3))] if i > 0 or convention == "standard_dh" else "0",
            "a": r(rng.uniform(0, 0.4)) if rng.random() < 0.7 else 0,
            "d": r(rng.uniform(0, 0.3)) if rng.random() < 0.6 else 0,
            "theta": 0,
            "mass": r(rng.uniform(0.5, 5.0)),
            "com": [r(x) for x in rng.uniform(-0.1, 0.1, 3)],
            "inertia": _inertia(rng),
        }
        if friction:
            link["friction"] = {"viscous": r(rng.uniform(0, 0.5)), "coulomb": r(rng.uniform(0, 0.3))}
        links.append(link)
    return {
        "symdyn": 1,
        "name": name or f"spatial_{n}",
        "convention": convention,
        "gravity": [0, 0, -9.81],
        "links": links,
        "tool": {"alpha": 0, "a": 0.05, "d": 0.1, "theta": 0},
    }
