"""The code a newcomer navigates (issue 32): ruff's checks pass (pyflakes, import order, lines of at
most 120 characters; the config is pyproject.toml's [tool.ruff]), and no function in symdyn/ is
longer than 80 lines, its docstring included."""

import ast
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from support.shared import ROOT

LONGEST = 80


def _ruff() -> str:
    exe = Path(sys.executable).with_name("ruff")
    if exe.exists():
        return str(exe)
    found = shutil.which("ruff")
    if found is None:
        if os.environ.get("CI"):
            pytest.fail("ruff is required in CI (the test extra installs it)")
        pytest.skip("ruff not installed (pip install '.[test]')")
    return found


def test_ruff_passes():
    proc = subprocess.run([_ruff(), "check", "--no-cache", "."], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-2000:]


def test_no_function_is_longer_than_80_lines():
    long = []
    for path in sorted((ROOT / "symdyn").rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                lines = node.end_lineno - node.lineno + 1
                if lines > LONGEST:
                    long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({lines} lines)")
    assert not long, "split these into named stages: " + "; ".join(long)
