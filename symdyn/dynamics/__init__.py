"""Dynamics algorithms: symbolic Newton–Euler (6.45–6.53), Lagrange (6.69–6.77), friction (6.110–6.112)."""
