"""LaTeX output in the textbook's notation (s_{1}, c_{12}, dotted joint variables)."""

from .render import WHAT, latex

__all__ = ["latex", "WHAT"]
