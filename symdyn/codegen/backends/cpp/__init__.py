"""C++17 / Eigen backend: ``NAME_dynamics.hpp`` from ``templates/cpp/dynamics.hpp.j2``.

Header-only, ``namespace NAME``: every function is a template on the scalar (double, float or
an automatic-differentiation scalar) that takes Eigen arguments and returns fixed-size Eigen
types (``Eigen::Matrix<Scalar, N, 1>``, ``Eigen::Matrix<Scalar, N, N>``, a ``std::tuple`` of
them for several outputs). The kernels under ``NAME::detail`` are the C header's functions
with the scalar a template parameter: their bodies are the same template macro
(``templates/c/function.j2``) over the same printed statements, whose ``NAME_R(0.5)`` literals
and ``NAME_sin(x)`` calls the header defines as ``Scalar(0.5)`` and ``sin(x)`` (``std::`` for
built-in scalars, argument-dependent lookup for others). So the printer is the C printer and
the context is the one the C and numpy targets share.
"""

from __future__ import annotations

from ....errors import SymdynError
from ...render import common_context, template
from .. import Backend
from ..c import c_context

#: names the header uses itself: a parameter (a field of Params<Scalar>) or robot (the namespace) may not take them
RESERVED_PARAMETERS = frozenset({"Scalar", "Params", "std", "Eigen"})
RESERVED_ROBOTS = frozenset({"std", "Eigen", "detail"})


def check_names(dyn, names=()) -> None:
    """A one-line SymdynError for a robot or parameter named like what the header uses itself."""
    from ...stdlib_names import CXX_GLOBALS

    robot = dyn.robot
    source = robot.source or "<robot>"
    if robot.name in RESERVED_ROBOTS:
        raise SymdynError(source, "name", f"{robot.name!r} cannot name the C++ namespace of the cpp target")
    if robot.name in CXX_GLOBALS:
        raise SymdynError(
            source,
            "name",
            f"{robot.name!r} is a global name of the C, C++ or POSIX standard headers (a function, "
            f"type, object or macro): the cpp target's 'namespace {robot.name}' would not compile; rename the robot "
            f"(e.g. {robot.name}_arm)",
        )
    for p in robot.parameters:
        if p.kind != "constant" and p.name in RESERVED_PARAMETERS:
            raise SymdynError(
                source,
                f"parameters.{p.name}",
                "the name is taken by the C++ header of the cpp target "
                f"(reserved there: {', '.join(sorted(RESERVED_PARAMETERS))})",
            )


def render_cpp(dyn, specs, contexts=None) -> str:
    check_names(dyn)
    ctx = common_context(dyn, specs)
    ctx["functions"] = contexts if contexts is not None else [c_context(dyn, s) for s in specs]
    ctx["uses_angles"] = any(f["angles"] for f in ctx["functions"])
    return template("cpp/dynamics.hpp.j2").render(**ctx)


BACKEND = Backend(
    "cpp",
    lambda name: f"{name}_dynamics.hpp",
    render_cpp,
    context_of="c",
    check=check_names,
    summary="C++17 header (Eigen, templated scalar)",
)
