"""numpy backend: ``NAME_dynamics.py`` from ``templates/python/dynamics.py.j2``.

Printer: :class:`symdyn.codegen.printers.NumpyPrinter`; inputs are unpacked into named columns
(``q1 = q[..., 0]``), so every function is vectorised over leading batch axes.
"""

from ...render import render_python
from .. import Backend

BACKEND = Backend("python", lambda name: f"{name}_dynamics.py", render_python, summary="numpy module")
