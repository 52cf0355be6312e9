"""Probabilities under uncertain inputs: distributions, sampling, the boundary method, maps."""
