"""Robot descriptions several test modules use (mappings, as load_robot takes them): a dense
PUMA-geometry arm and its doubles-written twin, a SCARA, a tilted SCARA, coaxial joints, a gantry,
and the robot list the recursions are compared on."""

from __future__ import annotations

import copy

import sympy as sp

import symdyn

from .chains import spatial_chain
from .shared import ROOT

ROBOTS = ROOT / "robots"


# A PUMA-geometry arm as programs write it: dense centres of mass, full inertia tensors, a tool
PUMA = {
    "symdyn": 1,
    "name": "puma_dense",
    "gravity": [0, 0, "-g"],
    "parameters": {"g": 9.81},
    "links": [
        {
            "joint": "revolute",
            "mass": 1.0,
            "com": [0.01, -0.02, 0.03],
            "inertia": {"ixx": 0.2, "iyy": 0.25, "izz": 0.35, "ixy": 0.01, "ixz": -0.02, "iyz": 0.015},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "mass": 17.4,
            "com": [0.068, 0.006, -0.016],
            "inertia": {"ixx": 0.13, "iyy": 0.524, "izz": 0.539, "ixy": 0.01, "ixz": 0.02, "iyz": -0.01},
        },
        {
            "joint": "revolute",
            "a": 0.4318,
            "d": 0.15005,
            "mass": 4.8,
            "com": [0.01, -0.07, 0.014],
            "inertia": {"ixx": 0.066, "iyy": 0.0125, "izz": 0.066, "ixy": 0.001, "ixz": -0.002, "iyz": 0.003},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "a": 0.0203,
            "d": 0.4318,
            "mass": 0.82,
            "com": [0.001, 0.019, -0.002],
            "inertia": {"ixx": 0.0018, "iyy": 0.0018, "izz": 0.0013, "ixy": 1e-5, "ixz": 2e-5, "iyz": -1e-5},
        },
        {
            "joint": "revolute",
            "alpha": "pi/2",
            "mass": 0.34,
            "com": [0.002, -0.001, 0.003],
            "inertia": {"ixx": 0.0003, "iyy": 0.0003, "izz": 0.0004, "ixy": 1e-6, "ixz": -2e-6, "iyz": 1e-6},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "mass": 0.09,
            "com": [0.001, 0.002, 0.032],
            "inertia": {"ixx": 0.00015, "iyy": 0.00015, "izz": 0.00004, "ixy": 1e-7, "ixz": 2e-7, "iyz": -1e-7},
        },
    ],
    "tool": {"d": 0.1, "a": 0.02, "theta": "pi/2"},
}


def _doubled(doc):
    """The same description with every pi/2 written as the double programs print."""
    out = copy.deepcopy(doc)
    for link in out["links"] + [out["tool"]]:
        for key in ("alpha", "theta"):
            if isinstance(link.get(key), str):
                link[key] = float(sp.sympify(link[key].replace("pi", "3.141592653589793")))
    return out


SCARA = {  # parallel vertical axes, a prismatic joint, gravity along them: the fixed-axis rules
    "symdyn": 1,
    "name": "scara",
    "gravity": [0, 0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "mass": 3,
            "com": [0.2, 0.01, 0.05],
            "inertia": {"ixx": 0.02, "iyy": 0.03, "izz": 0.04, "ixy": 0.001, "ixz": 0.002, "iyz": -0.001},
        },
        {
            "joint": "revolute",
            "a": 0.4,
            "d": 0.1,
            "mass": 2,
            "com": [0.15, -0.02, 0.03],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.025, "ixy": 0.002, "ixz": 0.001, "iyz": 0.003},
        },
        {
            "joint": "prismatic",
            "a": 0.3,
            "mass": 1,
            "com": [0.01, 0.02, -0.1],
            "inertia": {"ixx": 0.005, "iyy": 0.005, "izz": 0.001, "ixy": 0.0001},
        },
        {
            "joint": "revolute",
            "mass": 0.5,
            "com": [0.01, 0.005, 0.02],
            "inertia": {"ixx": 0.001, "iyy": 0.0012, "izz": 0.0008, "ixz": 0.0001},
        },
    ],
}
COAXIAL = {  # two revolute joints on one vertical line, then an elbow; gravity tilted
    "symdyn": 1,
    "name": "coaxial",
    "gravity": [0, 0, -9.81],
    "links": [
        {
            "joint": "revolute",
            "mass": 1,
            "com": [0.1, 0.02, 0.1],
            "inertia": {"ixx": 0.01, "iyy": 0.02, "izz": 0.03, "ixy": 0.001},
        },
        {
            "joint": "revolute",
            "d": 0.2,
            "mass": 1.5,
            "com": [0.05, -0.03, 0.02],
            "inertia": {"ixx": 0.02, "iyy": 0.02, "izz": 0.01, "iyz": 0.002},
        },
        {
            "joint": "revolute",
            "alpha": "pi/2",
            "a": 0.1,
            "mass": 2,
            "com": [0.2, 0.01, -0.02],
            "inertia": {"ixx": 0.01, "iyy": 0.03, "izz": 0.03, "ixz": 0.003},
        },
    ],
}
PRISMATIC_FIRST = {  # a gantry: two prismatic joints, then a wrist
    "symdyn": 1,
    "name": "gantry",
    "gravity": [0, 0, -9.81],
    "links": [
        {
            "joint": "prismatic",
            "mass": 5,
            "com": [0.1, 0.2, 0.3],
            "inertia": {"ixx": 0.1, "iyy": 0.2, "izz": 0.3, "ixy": 0.01},
        },
        {
            "joint": "prismatic",
            "alpha": "-pi/2",
            "mass": 3,
            "com": [0.05, 0.1, -0.2],
            "inertia": {"ixx": 0.05, "iyy": 0.06, "izz": 0.07, "iyz": 0.005},
        },
        {
            "joint": "revolute",
            "alpha": "pi/2",
            "a": 0.1,
            "mass": 1,
            "com": [0.02, 0.03, 0.1],
            "inertia": {"ixx": 0.01, "iyy": 0.012, "izz": 0.008, "ixy": 0.001, "ixz": 0.0005},
        },
        {
            "joint": "revolute",
            "alpha": "-pi/2",
            "d": 0.05,
            "mass": 0.5,
            "com": [0.01, 0.02, 0.03],
            "inertia": {"ixx": 0.002, "iyy": 0.003, "izz": 0.002, "iyz": 0.0002},
        },
    ],
}
TILTED = copy.deepcopy(SCARA) | {"name": "scara_tilted", "gravity": [0.5, 0.3, -9.8]}


def _robots():
    out = [("dense", "structure")]
    out += [
        (name, "robot") for name in ("puma560", "stanford_arm", "ur5", "panda", "rp_arm", "planar_3r", "puma560_drive")
    ]
    out += [("scara", SCARA), ("scara_tilted", TILTED), ("coaxial", COAXIAL), ("gantry", PRISMATIC_FIRST)]
    out += [
        ("spatial5_p", spatial_chain(5, seed=11, prismatic=(2,))),
        ("spatial4_std", spatial_chain(4, seed=5, convention="standard_dh")),
    ]
    return out


def _load(name, doc):
    if doc == "structure":
        return symdyn.load_robot(_doubled(PUMA))
    if doc == "robot":
        return symdyn.load_robot(ROBOTS / f"{name}.yaml")
    return symdyn.load_robot(doc)
