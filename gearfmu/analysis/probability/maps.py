"""Maps of probability: :func:`gearfmu.probability` over a grid of operating points.

Sampling runs every cell with the same samples of the uncertain inputs (common random numbers, so that the map
is smooth where the probability is) in one grid-engine run: the axes are the two operating parameters and the
samples. With one uncertain input the boundary method gives each cell exactly where it applies
(``method="boundary"`` or ``"auto"``); ``"auto"`` samples the cells where it does not.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np

from ...engine import Axis, Execution, Grid, run_grid
from ...engine.grid import GridResult
from ...engine.rundir import staged
from ...engine.trace import form_of, npz_path, plain
from ...fmi.fmu import FMULike, GearFMU, fmu_file, load_model
from ..grids.tasks import run_tasks
from ..grids.workers import Classify
from ..settings import Settings, split_options
from .estimate import (
    NotApplicable,
    boundary_with_check,
    check_request,
    estimate_interval,
    labels_of,
    periods_integrated,
    sample_grid,
)
from .uncertainty import parse_uncertain

__all__ = ["ProbabilityMap", "probability_map", "probability_maps"]


@dataclass
class ProbabilityMap:
    """Probabilities over a grid of two operating parameters (:func:`probability_map`).

    Attributes
    ----------
    event : str
    px, py : str
        The parameters along x (columns) and y (rows).
    xvalues, yvalues : ndarray
    estimate, low, high : ndarray, shape (ny, nx)
        The probability and its 95 % interval per cell.
    method : ndarray of str, shape (ny, nx)
        ``"boundary"`` or ``"sample (...)"`` per cell.
    runs : int
        Settled runs in all.
    periods : float
        Forcing periods integrated in all.
    uncertain : dict
        The inputs' distributions (as text).
    note : str
    """

    event: str
    px: str
    py: str
    xvalues: np.ndarray
    yvalues: np.ndarray
    estimate: np.ndarray
    low: np.ndarray
    high: np.ndarray
    method: np.ndarray
    runs: int
    periods: float
    uncertain: dict[str, str] = field(default_factory=dict)
    note: str = ""

    def as_dict(self) -> dict[str, Any]:
        """Return the map as JSON-ready values: one key per attribute.

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        return {f.name: plain(getattr(self, f.name)) for f in fields(self)}

    def form(self) -> GridResult:
        """Return the map as its persisted form: axes (py, px), the per-cell arrays as fields.

        Returns
        -------
        GridResult
            Fields ``estimate``, ``low``, ``high``, ``methods`` (:attr:`method`); the rest in its metadata.
        """
        arrays = dict(zip(_CELLS, (self.estimate, self.low, self.high, self.method), strict=True))
        meta = {k: v for k, v in self.as_dict().items() if k in ("event", "runs", "periods", "uncertain", "note")}
        return GridResult((Axis.of(self.py, self.yvalues), Axis.of(self.px, self.xvalues)), arrays,
                          np.full(self.estimate.shape, "", dtype=str), meta)

    @classmethod
    def from_form(cls, grid: GridResult) -> ProbabilityMap:
        """Rebuild the map from its persisted form (:meth:`form`).

        Parameters
        ----------
        grid : GridResult
            The form.

        Returns
        -------
        ProbabilityMap
            The map.
        """
        ay, ax = grid.axes
        m = grid.metadata
        return cls(m["event"], ax.names[0], ay.names[0], ax.values[:, 0], ay.values[:, 0],
                   *(grid.fields[k] for k in _CELLS), m["runs"], m["periods"], dict(m["uncertain"]), m["note"])

    def save(self, out: str | Path) -> Path:
        """Write ``probability_map.npz`` (:meth:`form`) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed).

        Returns
        -------
        Path
            The directory.
        """
        d = Path(out)
        d.mkdir(parents=True, exist_ok=True)
        self.form().save(d / "probability_map.npz", view="ProbabilityMap")
        return d

    @classmethod
    def load(cls, out: str | Path) -> ProbabilityMap:
        """Read a map that :meth:`save` wrote, or a gearfmu 0.1 ``probability_map.npz`` (the same content).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``probability_map.npz``).

        Returns
        -------
        ProbabilityMap
            The map as it was saved.
        """
        f = npz_path(out, "probability_map")
        if form_of(f):
            return cls.from_form(GridResult.load(f))
        with np.load(f, allow_pickle=False) as z:  # gearfmu 0.1: one entry per array and the summary
            m = json.loads(str(z["summary"]))
            cells = [f.name for f in fields(cls)][5:9]  # estimate, low, high and method: entries by attribute name
            return cls(m["event"], m["px"], m["py"], z["xvalues"], z["yvalues"], *(z[k] for k in cells), m["runs"],
                       m["periods"], dict(m["uncertain"]), m["note"])


_CELLS = ("estimate", "low", "high", "methods")  # the fields of the grid; ``methods`` holds the attribute method


def probability_map(event: str | Callable[[Mapping[str, Any]], bool], uncertain: Mapping[str, object],
                    px: str, xvalues: Sequence[float], py: str, yvalues: Sequence[float],
                    params: Mapping[str, float] | None = None, *, method: str = "sample", n: int | None = None,
                    seed: int = 0, sampler: str = "sobol", replicates: int = 8, starts: str = "region",
                    check: int = 16, fmu: FMULike = None, settings: Settings | None = None,
                    execution: Execution | None = None, **options: Any) -> ProbabilityMap:
    """Return the probability of ``event`` at every point of the grid px × py.

    With ``out`` the map is ``out/probability_map.npz`` and the samples' runs stream to ``out/chunks`` (resume).

    Parameters
    ----------
    event : str or callable
        As for :func:`gearfmu.probability` (several events from the same runs: :func:`probability_maps`).
    uncertain : mapping
        Input name → distribution or its text.
    px : str
        The parameter along x (not uncertain).
    xvalues : sequence of float
        Its values.
    py : str
        The parameter along y (not uncertain).
    yvalues : sequence of float
        Its values.
    params : mapping, optional
        The other parameters.
    method : str
        ``"sample"`` (default), ``"boundary"`` (one uncertain input; a cell where it does not apply, or whose
        ``check`` simulated samples disagree with it, is refused) or ``"auto"`` (the boundary method per cell
        where it applies and its check agrees, samples elsewhere).
    n : int, optional
        Samples per cell (default 64).
    seed : int
        Seed of the sampler.
    sampler : str
        ``"sobol"`` or ``"random"``.
    replicates : int
        Independent Sobol' scramblings.
    starts : str
        ``"region"``, ``"rest"`` or ``"worst"``.
    check : int
        Samples the boundary method simulates per cell to check itself.
    fmu : model name, FMU path or GearFMU, optional
        Default: the built SpurGearMesh.
    settings : Settings, optional
        Transient, record and classification settings.
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress.
    **options
        Their fields as keywords.

    Returns
    -------
    ProbabilityMap
        Per cell the estimate and its interval, shape (len(yvalues), len(xvalues)).

    Raises
    ------
    TypeError
        A list of events (:func:`probability_maps` maps several from the same runs).
    """
    if isinstance(event, (list, tuple)):
        raise TypeError("probability_map maps one event; probability_maps maps several from the same runs")
    st, ex = split_options(settings, execution, options)
    dists = parse_uncertain(uncertain)
    path = fmu_file(fmu)
    model = load_model(path)
    check_request(event, dists, model, n)
    for name in (px, py):
        if name in dists:
            raise ValueError(f"{name} is both an axis of the map and uncertain: drop one of them")
    xs, ys = np.asarray(xvalues, dtype=float), np.asarray(yvalues, dtype=float)
    with staged(ex, "probability") as ex:
        shape = (len(ys), len(xs))
        est, low, high = (np.full(shape, np.nan) for _ in range(3))
        meth = np.full(shape, "", dtype="U24")
        base = dict(params or {})
        cells = list(np.ndindex(shape))
        tried = [] if method == "sample" else _boundary_cells(event, dists, base, cells, (px, xs), (py, ys), path, st,
                                                             ex, check, seed, starts)
        runs, periods, todo = _put_boundary_cells(cells, tried, method, (px, xs), (py, ys), (est, low, high, meth))
        if todo:
            r, per = _sampled_cells(event, dists, base, todo, xs, ys, px, py, est, low, high, meth, path=path, st=st,
                                    ex=ex, n=n or 64, seed=seed, sampler=sampler, replicates=replicates, starts=starts)
            runs, periods = runs + r, periods + per
        res = ProbabilityMap(event if isinstance(event, str) else "callable", px, py, xs, ys, est, low, high, meth,
                             runs, periods, {k: str(d) for k, d in dists.items()})
        if ex.out is not None:
            res.save(ex.out_path)  # type: ignore[arg-type]
    return res


@dataclass(frozen=True)
class BoundaryCellTask:
    """The boundary method with its check at one cell of a probability map (a task of the grid engine)."""

    event: str
    dists: dict[str, Any]
    params: dict[str, float]
    settings: Settings
    check: int
    seed: int
    starts: str

    def __call__(self, fmu: GearFMU) -> str:
        """Run the method on ``fmu``; return its estimate, periods and runs, or why it does not apply (JSON)."""
        try:
            r = boundary_with_check(self.event, self.dists, self.params, fmu.path, self.settings, self.check,
                                    self.seed, self.starts)
        except NotApplicable as exc:
            return json.dumps({"not_applicable": str(exc)})
        return json.dumps({"estimate": r.estimate, "periods": r.periods, "runs": r.runs})


def _boundary_cells(event: object, dists: dict, base: dict[str, float], cells: list[tuple[int, ...]],
                    x: tuple[str, np.ndarray], y: tuple[str, np.ndarray], path: Path, st: Settings, ex: Execution,
                    check: int, seed: int, starts: str) -> list[dict[str, Any]]:
    """Return the boundary method at every cell, side by side on the engine (here for a callable event)."""
    (px, xs), (py, ys) = x, y
    tasks = [BoundaryCellTask(event, dists, {**base, px: float(xs[j]), py: float(ys[i])}, st, check, seed, starts)
             for i, j in cells]  # type: ignore[arg-type]
    if not isinstance(event, str):  # a callable need not travel to another process: one cell after the other
        with GearFMU(path) as g:
            return [json.loads(t(g)) for t in tasks]
    out = []
    for r in run_tasks("boundary", tasks, fmu=path, execution=ex, metadata={"analysis": "probability map"}):
        out.append(json.loads(r.text) if r.ok else {"not_applicable": f"the FMU refused it: {r.message}"})
    return out


def _put_boundary_cells(cells: list[tuple[int, ...]], tried: list[dict[str, Any]], method: str,
                        x: tuple[str, np.ndarray], y: tuple[str, np.ndarray], arrays: tuple[np.ndarray, ...]
                        ) -> tuple[int, float, list[tuple[int, int]]]:
    """Write the boundary method's cells into the map's arrays; return its runs, periods and the cells to sample.

    With ``method="boundary"`` the first cell (in order) where it does not apply is refused.
    """
    (px, xs), (py, ys) = x, y
    est, low, high, meth = arrays
    runs, periods, todo = 0, 0.0, []
    for (i, j), r in zip(cells, tried or [None] * len(cells), strict=True):
        if r is None or "not_applicable" in r:
            if r is not None and method == "boundary":
                raise NotApplicable(f"at {px} = {xs[j]:g}, {py} = {ys[i]:g}: {r['not_applicable']}")
            todo.append((i, j))
            continue
        runs += r["runs"]
        est[i, j] = low[i, j] = high[i, j] = r["estimate"]
        meth[i, j], periods = "boundary", periods + r["periods"]
    return runs, periods, todo


def _sampled_cells(event: object, dists: dict, base: dict[str, float], cells: list[tuple[int, int]],
                   xs: np.ndarray, ys: np.ndarray, px: str, py: str, est: np.ndarray, low: np.ndarray,
                   high: np.ndarray, meth: np.ndarray, *, path: Path, st: Settings, ex: Execution, n: int, seed: int,
                   sampler: str, replicates: int, starts: str) -> tuple[int, float]:
    """Sample the given cells in one engine run (cells × samples); fill their estimates."""
    model = load_model(path)
    axes, _, groups = sample_grid(dists, model, n, sampler, seed, replicates, starts)
    cell_axis = Axis((px, py), np.array([(xs[j], ys[i]) for i, j in cells]))
    fixed = {k: v for k, v in base.items() if k not in dists and k not in (px, py)}
    for name in model.roles.initial_state:  # the start is drawn (region, worst) or the rest state
        fixed.pop(name, None)
    if starts == "rest":
        fixed.update(dict.fromkeys(model.roles.initial_state, 0.0))
    meta = {"analysis": "probability map", "event": [e if isinstance(e, str) else "callable" for e in _events(event)],
            "uncertain": {k: str(d) for k, d in dists.items()}, "sampler": sampler, "seed": seed,
            "replicates": replicates, "starts": starts, "parameters": fixed, "settings": st.as_dict()}
    res = run_grid(Grid((cell_axis, *axes)), Classify(points=False, flanks=True), fixed, fmu=path, settings=st,
                   execution=ex, metadata=meta)
    for ev, (e, lo_, hi_, m_) in zip(_events(event), _targets(est, low, high, meth), strict=True):
        labels = labels_of(ev, res, starts).reshape(len(cells), n)
        for k, (i, j) in enumerate(cells):
            p, (lo, hi) = estimate_interval(labels[k], groups, sampler)
            e[i, j], lo_[i, j], hi_[i, j], m_[i, j] = p, lo, hi, f"sample ({sampler})"
    trans = res.fields.get("transient", np.full(res.shape, st.transient))
    return int(np.prod(res.shape)), float(periods_integrated(np.asarray(trans), st).sum())


def _events(event: object) -> list[object]:
    return list(event) if isinstance(event, (list, tuple)) else [event]


def _targets(*arrays: Any) -> list[tuple[Any, ...]]:
    """Per event, its (estimate, low, high, method) arrays: the arrays themselves, or lists of them."""
    if isinstance(arrays[0], list):
        return list(zip(*arrays, strict=True))
    return [arrays]


def probability_maps(events: Sequence[str | Callable[[Mapping[str, Any]], bool]], uncertain: Mapping[str, object],
                     px: str, xvalues: Sequence[float], py: str, yvalues: Sequence[float],
                     params: Mapping[str, float] | None = None, *, n: int | None = None, seed: int = 0,
                     sampler: str = "sobol", replicates: int = 8, starts: str = "region", fmu: FMULike = None,
                     settings: Settings | None = None, execution: Execution | None = None,
                     **options: Any) -> dict[str, ProbabilityMap]:
    """Return the probability of each of ``events`` at every point of the grid px × py, all from the same runs.

    The cells are sampled (as :func:`probability_map` with ``method="sample"``) once, and every event is counted
    on the same runs.

    Parameters
    ----------
    events : sequence of str or callable
        The events (:func:`gearfmu.probability`).
    uncertain : mapping
        Input name → distribution or its text.
    px : str
        The parameter along x (not uncertain).
    xvalues : sequence of float
        Its values.
    py : str
        The parameter along y (not uncertain).
    yvalues : sequence of float
        Its values.
    params : mapping, optional
        The other parameters.
    n : int, optional
        Samples per cell (default 64).
    seed : int
        Seed of the sampler.
    sampler : str
        ``"sobol"`` or ``"random"``.
    replicates : int
        Independent Sobol' scramblings.
    starts : str
        ``"region"``, ``"rest"`` or ``"worst"``.
    fmu : model name, FMU path or GearFMU, optional
        Default: the built SpurGearMesh.
    settings : Settings, optional
        Transient, record and classification settings.
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress.
    **options
        Their fields as keywords.

    Returns
    -------
    dict
        Event (its text; ``"callable"`` for a function) → its :class:`ProbabilityMap`.
    """
    events = list(events)
    if not events:
        raise ValueError("probability_maps needs at least one event")
    st, ex = split_options(settings, execution, options)
    dists = parse_uncertain(uncertain)
    path = fmu_file(fmu)
    model = load_model(path)
    for ev in events:
        check_request(ev, dists, model, n)
    xs, ys = np.asarray(xvalues, dtype=float), np.asarray(yvalues, dtype=float)
    shape = (len(ys), len(xs))
    arrays = [[np.full(shape, np.nan) for _ in events] for _ in range(3)] + [[np.full(shape, "", dtype="U24")
                                                                               for _ in events]]
    cells = [(i, j) for i, j in np.ndindex(shape)]
    runs, periods = _sampled_cells(events, dists, dict(params or {}), cells, xs, ys, px, py, *arrays, path=path,
                                   st=st, ex=ex, n=n or 64, seed=seed, sampler=sampler, replicates=replicates,
                                   starts=starts)
    unc = {k: str(d) for k, d in dists.items()}
    return {str(ev): ProbabilityMap(str(ev), px, py, xs, ys, arrays[0][k], arrays[1][k], arrays[2][k],
                                    arrays[3][k], runs, periods, unc) for k, ev in enumerate(events)}
