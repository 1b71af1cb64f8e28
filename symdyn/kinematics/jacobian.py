"""Geometric Jacobians of the tool frame (Craig ch. 5), computed from forward kinematics.

J maps joint rates to the tool frame's velocity (v; ω): linear rows from
differentiating the tool position, angular rows from the revolute joint
axes, expressed in {0} ("base") or in the tool frame ("tool").
"""

from __future__ import annotations

import sympy as sp

from .. import symbols as S
from .frames import Chain
from .transforms import position, rotation

__all__ = ["tool_jacobian", "task_jacobian", "COMPONENT_ROWS"]

COMPONENT_ROWS = {"vx": 0, "vy": 1, "vz": 2, "wx": 3, "wy": 4, "wz": 5}


def tool_jacobian(chain: Chain, frame: str = "tool", simplify=lambda e: e) -> sp.Matrix:
    """6×n Jacobian of the tool-frame origin, rows (vx vy vz wx wy wz), in ``frame``."""
    q = S.joint_symbols(chain.dof)[0]
    joints = chain.joint_transforms()
    T_tool = joints[-1] * sp.Matrix(chain.tool)
    p = position(T_tool).applyfunc(simplify)
    Jv = p.jacobian(q)
    Jw = sp.zeros(3, chain.dof)
    for i in chain.topology.support(chain.dof - 1):  # the joints that move the last link
        if chain.frames[i].revolute:
            Jw[:, i] = joints[i][:3, 2]
    J = Jv.col_join(Jw)
    if frame == "tool":
        Rt = rotation(T_tool).T
        J = (Rt * Jv).col_join(Rt * Jw)
    elif frame != "base":
        raise ValueError(f"frame must be 'tool' or 'base', got {frame!r}")
    return J.applyfunc(simplify)


def task_jacobian(chain: Chain, frame: str, components, simplify=lambda e: e) -> sp.Matrix:
    """Rows of the tool Jacobian selected by the task components, in the task frame."""
    J = tool_jacobian(chain, frame, simplify)
    return sp.Matrix([J.row(COMPONENT_ROWS[c]) for c in components])
