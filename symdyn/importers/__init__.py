"""Importers of other robot formats into symdyn descriptions."""
