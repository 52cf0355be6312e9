"""One ``save(result, dir)`` and one ``load(dir)`` for the result of every analysis.

Every result is kept on disk in one of two forms: a grid (:class:`~gearfmu.engine.grid.GridResult`: sweeps, maps,
basins, censuses, orbit grids, probability maps) or a sequence (:class:`~gearfmu.engine.trace.Trace`: branches,
curves, time histories, attractor tables, samples). The result types are views over them: each converts to its
forms and is rebuilt from them, and each ``.npz`` names the view that wrote it (its ``view`` entry), so
:func:`load` returns what was saved without being told its type. Files written by gearfmu 0.1, before the
forms, are read by the view of their file name (each view keeps a reader for its old layout).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from .analysis.attractors import Basins, Census, attractors_of
from .analysis.grids.sweep import MapResult, SweepResult
from .analysis.labels.motion import Motion
from .analysis.orbits.boundaries import Curve, load_curves, save_curves
from .analysis.orbits.grazing import GrazingScaling
from .analysis.orbits.periodic import Branch, Orbit
from .analysis.orbits.regimes import Regimes, load_regimes
from .analysis.probability.estimate import Probability
from .analysis.probability.maps import ProbabilityMap
from .analysis.runs.simulation import Result
from .engine.grid import GridResult
from .engine.trace import TRACE_FORM, Trace, form_of, view_of

__all__ = ["VIEWS", "load", "read_form", "save"]


def _panel(path: Path) -> Result:
    return Result.from_trace(Trace.load(path))


def _attractors(path: Path) -> list[Any]:
    return [a for _, a in attractors_of(Trace.load(path))]


#: The view that wrote a file (its ``view`` entry) → how it is read back.
VIEWS: dict[str, Callable[[Path], Any]] = {
    "SweepResult": SweepResult.load, "MapResult": MapResult.load, "Basins": Basins.load, "Census": Census.load,
    "Branch": Branch.load, "Orbit": Orbit.load, "Curves": load_curves, "Regimes": load_regimes,
    "Probability": Probability.load, "ProbabilityMap": ProbabilityMap.load, "Result": Result.load, "Panel": _panel,
    "Attractors": _attractors, "Motion": Motion.load, "GrazingScaling": GrazingScaling.load,
}

#: A directory's result files, the one that names its result first (a census directory also holds its sweep, a
#: regimes directory its curves), with the view that reads a file of gearfmu 0.1 (which names none).
FILES: tuple[tuple[str, str], ...] = (
    ("census.npz", "Census"), ("basins.npz", "Basins"), ("regimes.npz", "Regimes"), ("branch.npz", "Branch"),
    ("curves.npz", "Curves"), ("probability_map.npz", "ProbabilityMap"), ("probability.npz", "Probability"),
    ("map.npz", "MapResult"), ("sweep.npz", "SweepResult"), ("time_history.npz", "Result"), ("panel.npz", "Panel"),
    ("orbit.npz", "Orbit"), ("motion.npz", "Motion"), ("grazing_scaling.npz", "GrazingScaling"),
)


def load(path: str | os.PathLike[str]) -> Any:
    """Read the result in a run directory or in one of its ``.npz`` files, as the view that saved it.

    Parameters
    ----------
    path : str or path-like
        A directory a command or a ``save`` wrote (its main result is read: a census, not the sweep under it), or
        one ``.npz`` file of it.

    Returns
    -------
    SweepResult, MapResult, Basins, Census, Branch, Orbit, list of Curve, GrazingScaling, Regimes, Probability, \
ProbabilityMap, Result or Motion
        What was saved.

    Raises
    ------
    FileNotFoundError
        No result file there.
    ValueError
        A file that no view of gearfmu wrote.
    """
    p = Path(path)
    if p.is_dir():
        found = next((p / name for name, _ in FILES if (p / name).is_file()), None)
        if found is None:
            raise FileNotFoundError(f"{p} holds no result of gearfmu (none of {', '.join(n for n, _ in FILES)})")
        p = found
    view = view_of(p) or dict(FILES).get(p.name, "")
    if view not in VIEWS:
        raise ValueError(f"{p} is no result file of gearfmu (it names no view, and its name is none of "
                         f"{', '.join(n for n, _ in FILES)})")
    return VIEWS[view](p)


def save(result: Any, out: str | os.PathLike[str]) -> Path:
    """Write a result into a directory, in its persisted forms (:func:`load` reads it back).

    Parameters
    ----------
    result : SweepResult, MapResult, Basins, Census, Branch, Orbit, Curve or list of Curve, GrazingScaling, \
Regimes, Probability, ProbabilityMap, Result or Motion
        The result.
    out : str or path-like
        The directory (created if needed).

    Returns
    -------
    Path
        The directory.

    Raises
    ------
    TypeError
        Not a result of gearfmu.
    """
    d = Path(out)
    if isinstance(result, Curve):
        result = [result]
    if isinstance(result, Sequence) and result and all(isinstance(c, Curve) for c in result):
        save_curves(result, d)
    elif isinstance(result, SweepResult | MapResult | Basins | Census | Branch | Orbit | Regimes | Probability |
                    ProbabilityMap | Result | Motion | GrazingScaling):
        result.save(d)
    else:
        raise TypeError(f"a {type(result).__name__} is not a result of gearfmu; save takes the result of an analysis")
    return d


def read_form(path: str | os.PathLike[str]) -> GridResult | Trace:
    """Read one ``.npz`` in its persisted form, whatever view wrote it (the arrays as plain data).

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    GridResult or Trace
        Its form.

    Raises
    ------
    ValueError
        A file of no form (an earlier layout: :func:`load` reads it).
    """
    form = form_of(path)
    if form == TRACE_FORM:
        return Trace.load(path)
    return GridResult.load(path)
