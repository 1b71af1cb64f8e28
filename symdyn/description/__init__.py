"""Robot descriptions: YAML schema, safe expression parser, inertia helpers, loader."""

from .load import load_robot

__all__ = ["load_robot"]
