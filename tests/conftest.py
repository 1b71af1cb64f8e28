"""Fixtures and hooks of the test suite; the shared helpers are in ``tests/support/shared.py``.

Markers (pyproject.toml): ``slow`` (the slow profile: ``--slow``, SYMDYN_SLOW=1 or CI),
``compiler`` (compiles emitted C or C++), ``pinocchio`` (compares with Pinocchio), ``octave``
(runs GNU Octave) and ``casadi`` (imports casadi): ``pytest -m "not compiler"`` leaves a
toolchain's tests out.
"""

from __future__ import annotations

import pytest

from support.shared import ALL_ROBOTS, SLOW_ROBOTS


@pytest.fixture(params=ALL_ROBOTS)
def robot_name(request):
    return request.param


def pytest_addoption(parser):
    parser.addoption("--update", action="store_true", default=False, help="refresh the golden files instead of comparing")
    parser.addoption("--slow", action="store_true", default=False, help="also run the tests marked slow (large robots)")


def pytest_collection_modifyitems(config, items):
    """Tests of one shipped robot share a group, so that pytest-xdist (``--dist loadgroup``, the
    default of pyproject.toml) runs them in one worker, which derives and compiles that robot
    once. Tests marked slow run with --slow, or when SYMDYN_SLOW=1 or CI is set (.ci/run sets
    both SYMDYN_SLOW and HYPOTHESIS_PROFILE=ci); the default run skips them."""
    import os

    known = set(ALL_ROBOTS)
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {})
        # a robot's name, or a case named after it ("ur5_dh raw")
        robot_param = next((v.split()[0] for v in params.values() if isinstance(v, str) and v.split() and v.split()[0] in known), None)
        if robot_param is not None:
            item.add_marker(pytest.mark.xdist_group(robot_param))
    if config.getoption("--slow") or os.environ.get("SYMDYN_SLOW") or os.environ.get("CI"):
        return
    skip = pytest.mark.skip(reason="slow: run with --slow (or SYMDYN_SLOW=1)")
    skip_robot = pytest.mark.skip(reason="a robot of the slow profile (SLOW_ROBOTS): run with --slow (or SYMDYN_SLOW=1)")
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {})
        if "slow" in item.keywords:
            item.add_marker(skip)
        elif any(isinstance(v, str) and v.split() and v.split()[0] in SLOW_ROBOTS for v in params.values()):
            item.add_marker(skip_robot)
