"""C99 backend: ``NAME_dynamics.h`` from ``templates/c/dynamics.h.j2``.

Printer: :class:`symdyn.codegen.printers.CPrinter` (math calls and literals through the
header's ``NAME_sin`` / ``NAME_R`` macros, so the scalar type is the header's choice);
arrays are flat and row-major (``q[0]``, ``M[i*n + j]``).
"""

from ...render import render_c
from .. import Backend

BACKEND = Backend("c", lambda name: f"{name}_dynamics.h", render_c, summary="C99 header")
