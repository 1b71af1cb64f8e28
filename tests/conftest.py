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


#: single tests (and parameter cases) of the slow profile, beside those marked slow: the default
#: run's 8 minutes (README command 2, install included, on a 2-core machine); each is one of
#: several covering its feature, and CI runs them all (measured with --durations on 2026-12-21)
SLOW_IDS = frozenset(
    {
        "tests/codegen/test_codegen_c.py::test_c_functions_match_sympy_and_numeric_newton_euler[puma560]",
        "tests/codegen/test_codegen_c.py::test_c_functions_match_sympy_and_numeric_newton_euler[matlab_3r]",
        "tests/codegen/test_codegen_c.py::test_c_functions_match_sympy_and_numeric_newton_euler[planar_2r_steel]",
        "tests/kinematics/test_structure.py::test_modified_dh_frames_give_the_same_dynamics",
        "tests/dynamics/test_drive.py::test_generated_code_with_drive_terms_matches_pinocchio",
        "tests/integration/test_urdf_robots.py::test_derivation_matches_pinocchio[icub_left_arm_bent]",
        "tests/dynamics/test_derivatives.py::test_linearize_matches_finite_differences_of_a_simulation_step",
        "tests/cli/test_derive.py::test_check_compares_the_chosen_targets_in_columns_of_their_own",
        "tests/codegen/test_robot_names.py::test_every_robot_name_symdyn_accepts_opens_a_namespace_that_compiles",
        "tests/codegen/test_codegen_matlab.py::test_matlab_exercise_6c_forward_dynamics_without_gravity",
        "tests/cli/test_simulate.py::test_every_textbook_robot_simulates_with_no_flags[planar_2r_steel]",
        "tests/dynamics/test_lagrange.py::test_lagrange_on_real_arms_equals_newton_euler_exactly[puma560]",
        "tests/test_grade.py::test_renaming_carries_the_rates_and_findings_use_the_files_names",
        "tests/dynamics/test_lagrange.py::test_lagrange_kinetic_energy_is_quadratic_form_of_M",
        "tests/latex/test_latex.py::test_standalone_document_compiles[planar_2r_steel]",
        "tests/description/test_urdf_import.py::test_cli_import_validate_derive",
        "tests/cli/test_derive.py::test_every_command_creates_one_missing_folder_and_refuses_a_missing_tree",
        "tests/test_progress.py::test_quiet_derive_and_check_print_no_progress",
        # the default bundle and the batch kernels made the headers and checks larger (2026-12-21, issue 31)
        "tests/codegen/test_bundle.py::test_bundles_in_every_target_match_the_references",
        "tests/verify/test_pinocchio_twin.py::test_a_breadth_first_tree_agrees_with_pinocchio[True]",
        "tests/codegen/test_codegen_c.py::test_cxx_and_float_modes_compile_and_run[puma560]",
    }
)


def pytest_addoption(parser):
    parser.addoption(
        "--update", action="store_true", default=False, help="refresh the golden files instead of comparing"
    )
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
        robot_param = next(
            (v.split()[0] for v in params.values() if isinstance(v, str) and v.split() and v.split()[0] in known), None
        )
        if robot_param is not None:
            item.add_marker(pytest.mark.xdist_group(robot_param))
    if config.getoption("--slow") or os.environ.get("SYMDYN_SLOW") or os.environ.get("CI"):
        return
    skip = pytest.mark.skip(reason="slow: run with --slow (or SYMDYN_SLOW=1)")
    skip_robot = pytest.mark.skip(
        reason="a robot of the slow profile (SLOW_ROBOTS): run with --slow (or SYMDYN_SLOW=1)"
    )
    for item in items:
        params = getattr(getattr(item, "callspec", None), "params", {})
        if "slow" in item.keywords or item.nodeid in SLOW_IDS:
            item.add_marker(skip)
        elif any(isinstance(v, str) and v.split() and v.split()[0] in SLOW_ROBOTS for v in params.values()):
            item.add_marker(skip_robot)
