"""Import a generated Python module (numpy or CasADi) from its file, as a fresh module object."""

from __future__ import annotations

import importlib.util
import sys
import uuid
from pathlib import Path

__all__ = ["load_module"]


def load_module(path: Path):
    """Import a generated numpy module from its file (a fresh module object each call)."""
    name = f"symdyn_generated_{Path(path).stem}_{uuid.uuid4().hex[:8]}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    finally:
        sys.modules.pop(name, None)
    return module
