"""Kinematics: joint frames for each convention, forward kinematics, Jacobians."""

from .frames import Chain, JointFrame, chain_of

__all__ = ["Chain", "JointFrame", "chain_of"]
