"""Solvers: the short reference march and the compiled marches checked against it."""
