"""Robot descriptions: YAML schema, safe expression parser, inertia helpers, loader."""

from .load import read_robot

__all__ = ["read_robot"]
