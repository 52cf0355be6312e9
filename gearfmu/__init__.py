"""gearfmu: spur-gear dynamics with thermal backlash as FMI 2.0 and 3.0 FMUs, and their analysis.

The equations of motion live once, in C (``fmu_src/``); Python builds the
FMUs, drives them through fmpy and analyses the results. The package has
layers, each importing only those below it: :mod:`gearfmu.files` (atomic
writes), :mod:`gearfmu.fmi` (build, run and read FMUs), :mod:`gearfmu.engine`
(any worker over a grid, on local cores or Dask, streamed to disk),
:mod:`gearfmu.analysis` (single runs, sweeps, maps, attractors, orbits), then
plots, co-simulation, gear design, the CLI and the benchmark. Everything a
user calls is here at the top.
"""

from .analysis.attractors import Attractor, Basins, Census, basins, census
from .analysis.grids.sweep import MapResult, SweepResult, map2d, sweep
from .analysis.labels.motion import Motion, spectrum
from .analysis.labels.single import classify
from .analysis.orbits.boundaries import Curve, SpecialPoint, boundary
from .analysis.orbits.grazing import GrazingScaling, grazing_scaling
from .analysis.orbits.periodic import (
    Bifurcation,
    Branch,
    ContinuationOptions,
    Orbit,
    OrbitError,
    continuation,
    periodic_orbit,
)
from .analysis.orbits.regimes import Regimes, regimes
from .analysis.probability.estimate import Probability, probability
from .analysis.probability.maps import ProbabilityMap, probability_map, probability_maps
from .analysis.runs.simulation import Result, poincare, simulate
from .analysis.settings import Settings
from .engine import Axis, Execution, Grid, GridResult, run_grid
from .engine.trace import Trace
from .fmi.build import build_fmu, fmu_path
from .fmi.fmu import GearFMU, load_model
from .results import load, save
from .stiffness import GearPair, GearParameters, gear_parameters
from .version import __version__

__all__ = [
    "Attractor",
    "Axis",
    "Basins",
    "Bifurcation",
    "Branch",
    "Census",
    "ContinuationOptions",
    "Curve",
    "Execution",
    "GearFMU",
    "GearPair",
    "GearParameters",
    "GrazingScaling",
    "Grid",
    "GridResult",
    "MapResult",
    "Motion",
    "Orbit",
    "OrbitError",
    "Probability",
    "ProbabilityMap",
    "Regimes",
    "Result",
    "Settings",
    "SpecialPoint",
    "SweepResult",
    "Trace",
    "__version__",
    "basins",
    "boundary",
    "build_fmu",
    "census",
    "classify",
    "continuation",
    "fmu_path",
    "gear_parameters",
    "grazing_scaling",
    "load",
    "load_model",
    "map2d",
    "periodic_orbit",
    "poincare",
    "probability",
    "probability_map",
    "probability_maps",
    "regimes",
    "run_grid",
    "save",
    "simulate",
    "spectrum",
    "sweep",
]
