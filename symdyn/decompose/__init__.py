"""Decomposition of the dynamics: joint space (M V G F B C, Christoffel) and Cartesian (Mx Vx Gx Bx Cx)."""
