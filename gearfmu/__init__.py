"""gearfmu: spur-gear dynamics with thermal backlash as FMI 2.0 and 3.0 FMUs, and their analysis.

The equations of motion live once, in C (``fmu_src/``); Python builds the
FMUs, drives them through fmpy and analyses the results.
"""

from importlib.metadata import PackageNotFoundError, version

from .analysis import Motion, classify, spectrum
from .attractors import Attractor, Basins, Census, basins, census
from .build import build_fmu, fmu_path
from .orbits import Bifurcation, Branch, Orbit, OrbitError, continuation, periodic_orbit
from .simulation import Result, poincare, simulate
from .stiffness import GearPair, GearParameters, gear_parameters
from .sweep import MapResult, SweepResult, map2d, sweep

try:
    __version__ = version("gearfmu")
except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
    __version__ = "0.0.0"

__all__ = [
    "Attractor",
    "Basins",
    "Bifurcation",
    "Branch",
    "Census",
    "GearPair",
    "GearParameters",
    "MapResult",
    "Motion",
    "Orbit",
    "OrbitError",
    "Result",
    "SweepResult",
    "__version__",
    "basins",
    "build_fmu",
    "census",
    "classify",
    "continuation",
    "fmu_path",
    "gear_parameters",
    "map2d",
    "periodic_orbit",
    "poincare",
    "simulate",
    "spectrum",
    "sweep",
]
