"""Independent numeric references used to check symbolic derivations and generated code.

``symdyn.verify.numeric_ne`` is a plain numpy (no sympy) recursive Newton-Euler
inverse dynamics after Craig, *Introduction to Robotics*, chapter 6.
"""
