"""Code generation: function specs, optimisation (CSE), printers, Jinja2 rendering."""
