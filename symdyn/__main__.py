"""``python -m symdyn`` runs the command line."""

from .cli import main

main()
