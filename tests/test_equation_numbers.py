"""Equation numbers are cited once (issue 32): the LaTeX writer's titles cite, for each quantity,
the equations the function registry gives the function that emits it."""

from symdyn.codegen.functions import FUNCTIONS
from symdyn.latex.render import _TITLES

#: LaTeX quantity -> the emitted function of the same quantity
QUANTITY = {
    "M": "mass_matrix",
    "V": "velocity_terms",
    "G": "gravity_terms",
    "F": "friction_terms",
    "B": "coriolis_coefficients",
    "C": "centrifugal_coefficients",
    "Mx": "cartesian_mass_matrix",
    "Vx": "cartesian_velocity_terms",
    "Gx": "cartesian_gravity_terms",
    "Bx": "cartesian_coriolis_coefficients",
    "Cx": "cartesian_centrifugal_coefficients",
}


def test_latex_titles_cite_the_registry_equations():
    for quantity, name in QUANTITY.items():
        assert _TITLES[quantity][1].replace("--", "-") == FUNCTIONS[name].equation, (quantity, name)
