"""Analyses on the grid engine: its workers, sweeps and maps."""
