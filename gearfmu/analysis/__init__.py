"""The analyses, side by side over the engine and the FMU layer.

Single runs: :mod:`~gearfmu.analysis.run` (one recording pass), :mod:`~gearfmu.analysis.simulation` (time
histories, sections), :mod:`~gearfmu.analysis.motion` (classification, periods, spectra). Over grids, through
the engine's workers (:mod:`~gearfmu.analysis.workers`, :mod:`~gearfmu.analysis.settings`):
:mod:`~gearfmu.analysis.sweep` (sweeps, maps) and :mod:`~gearfmu.analysis.attractors` (basins, census).
Orbits and continuation: :mod:`~gearfmu.analysis.orbits`.
"""
