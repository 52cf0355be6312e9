"""The analyses, by topic, over the engine and the FMU layer.

- :mod:`~gearfmu.analysis.runs`: single runs — one recording pass over an FMU (:mod:`~gearfmu.analysis.runs.record`),
  time histories and stroboscopic sections (:mod:`~gearfmu.analysis.runs.simulation`), contact facts
  (:mod:`~gearfmu.analysis.runs.contact`).
- :mod:`~gearfmu.analysis.settings`: the settings every analysis takes (transient, record, classification, settling).
- :mod:`~gearfmu.analysis.labels`: what a run is — the classification rules (:mod:`~gearfmu.analysis.labels.motion`),
  settled labels (:mod:`~gearfmu.analysis.labels.settled`), one point classified
  (:mod:`~gearfmu.analysis.labels.single`).
- :mod:`~gearfmu.analysis.grids`: over grids on the engine — its workers (:mod:`~gearfmu.analysis.grids.workers`),
  sweeps and maps (:mod:`~gearfmu.analysis.grids.sweep`).
- :mod:`~gearfmu.analysis.attractors`: basins and the census of attractors.
- :mod:`~gearfmu.analysis.continuation`: the one pseudo-arclength continuation that every branch and curve is
  followed with (:mod:`~gearfmu.analysis.continuation.core`: a problem, its corrector, steps, event location, the walk).
- :mod:`~gearfmu.analysis.orbits`: periodic orbits and their continuation (:mod:`~gearfmu.analysis.orbits.periodic`),
  the defining systems of the boundaries (:mod:`~gearfmu.analysis.orbits.augmented`), the boundaries in two
  parameters (:mod:`~gearfmu.analysis.orbits.boundaries`), grazing (:mod:`~gearfmu.analysis.orbits.grazing`) and
  regimes (:mod:`~gearfmu.analysis.orbits.regimes`).
- :mod:`~gearfmu.analysis.probability`: distributions of uncertain inputs
  (:mod:`~gearfmu.analysis.probability.uncertainty`), probabilities (:mod:`~gearfmu.analysis.probability.estimate`),
  the boundary method in two inputs (:mod:`~gearfmu.analysis.probability.plane`), maps
  (:mod:`~gearfmu.analysis.probability.maps`).

Each topic imports only those listed before it (``tests/test_architecture.py`` checks that no import closes a
circle).
"""
