"""Periodic orbits: shooting, continuation, the boundaries in two parameters, grazing, regimes."""
