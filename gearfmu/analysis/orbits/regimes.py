"""Regime maps from boundaries: every codimension-one curve of a periodic orbit in a box, and its regions.

:func:`regimes` seeds one-parameter continuations of the period-n orbit along the four edges of the box
and along interior lines, continues every period doubling, fold and grazing found there into a curve with
:func:`gearfmu.analysis.orbits.boundaries.boundary` (a seed that lies on a curve already followed is skipped),
and labels the regions between the curves by the state of the orbit there (:func:`orbit_regions`: the orbit
continued cell by cell over a grid):

- ``"single flank"``: stable, permanent drive-flank contact;
- ``"loss of contact"``: stable, the teeth separate and meet the drive flank again (rattle);
- ``"both flanks"``: stable, drive- and back-flank contacts (double-flank impacts);
- ``"unstable: period doubling"`` / ``"unstable: fold"`` / ``"unstable: Neimark-Sacker"``: a multiplier beyond −1 /
  +1, a complex pair outside the unit circle;
- ``"no orbit"``: Newton found none by continuation from the neighbouring cells.

Besides the seed lines, every change of the orbit's state between neighbouring grid cells that no curve
passes within one cell of is crossed by a short continuation, whose bifurcations seed more curves; and the
growth curves (the boundaries of unbounded motion, the linear both-flank system's tongues) that cross the
box's edges are followed too.

Where other attractors coexist with the orbit is not visible to the orbit: an optional brute-force overlay
(a :class:`gearfmu.MapResult` over the same two parameters, best with ``flanks=True``, or a
:class:`gearfmu.Census` along one of them) marks the cells whose settled attractor from the map's start is not
the orbit, or the census values with more than one settled attractor (:attr:`Regimes.coexist`).

:func:`compare_map` is the check of a brute-force map against the curves: every pair of neighbouring map
cells with different labels (settled period, flank class) whose change the continued orbit explains (it
changes stability or contact class between the two cells, continued from one to the other) should lie
within one cell of a curve.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.execution import Execution, kept
from ...engine.grid import Axis, GridResult
from ...engine.rundir import staged
from ...engine.store import ChunkStore
from ...engine.trace import form_of, npz_path
from ...fmi.fmu import FMULike, GearFMU, fmu_file, instance
from ..attractors import Census
from ..grids.sweep import MapResult
from ..grids.tasks import Task, TaskResult, run_tasks
from ..labels.settled import TRANSIENT
from ..runs.record import flank_class
from .augmented import LinearLimit, growth_seeds
from .boundaries import Curve, boundary, load_curves, save_curves
from .periodic import (
    Bifurcation,
    ContinuationOptions,
    Orbit,
    OrbitError,
    Shooter,
    bifurcation_of,
    bifurcation_record,
    continuation,
    periodic_orbit,
)

__all__ = ["OrbitRegions", "PairCheck", "Regimes", "compare_map", "load_orbit_regions", "load_regimes", "map_labels",
           "orbit_regions", "orbit_state", "regimes", "save_regimes", "state_is_event"]

UNSTABLE_PD, UNSTABLE_FOLD, NO_ORBIT = "unstable: period doubling", "unstable: fold", "no orbit"
UNSTABLE_NS = "unstable: Neimark-Sacker"


def orbit_state(o: Orbit | None) -> str:
    """Return the region label of an orbit: its flank class if stable, else how it is unstable.

    Parameters
    ----------
    o : Orbit or None
        The orbit (None: none found).

    Returns
    -------
    str
        The label.
    """
    if o is None:
        return NO_ORBIT
    mu = o.multipliers[int(np.argmax(np.abs(o.multipliers)))]
    if abs(mu) >= 1.0:
        if abs(mu.imag) > 1e-12:  # a complex pair outside the circle
            return UNSTABLE_NS
        return UNSTABLE_PD if mu.real < 0 else UNSTABLE_FOLD
    lo, hi = o.extremes
    return flank_class(lo, hi, o.clearance)


@dataclass
class OrbitRegions:
    r"""The period-n orbit continued over a grid of two parameters (:func:`orbit_regions`).

    Attributes
    ----------
    names : tuple of str
        (p1, p2).
    xvalues, yvalues : ndarray
        p1 along x (columns), p2 along y (rows).
    labels : ndarray of str, shape (ny, nx)
        The region label of each cell (:func:`orbit_state`).
    points : ndarray, shape (ny, nx, d)
        The orbit's section point (NaN where there is none).
    mu_max : ndarray, shape (ny, nx)
        Largest \|μ\|.
    extremes : ndarray, shape (ny, nx, 2)
        Min and max of x over the orbit.
    clearance : ndarray, shape (ny, nx)
        b'.
    """

    names: tuple[str, str]
    xvalues: np.ndarray
    yvalues: np.ndarray
    labels: np.ndarray
    points: np.ndarray
    mu_max: np.ndarray
    extremes: np.ndarray
    clearance: np.ndarray

    def form(self, metadata: Mapping[str, Any] | None = None) -> GridResult:
        """Return the grid as its persisted form: axes (p2, p1), one field per array.

        Parameters
        ----------
        metadata : mapping, optional
            Recorded with it.

        Returns
        -------
        GridResult
            Fields ``labels``, ``points``, ``mu_max``, ``extremes``, ``clearance``; every cell valid.
        """
        fields = {"labels": self.labels, "points": self.points, "mu_max": self.mu_max, "extremes": self.extremes,
                  "clearance": self.clearance}
        return GridResult((Axis.of(self.names[1], self.yvalues), Axis.of(self.names[0], self.xvalues)), fields,
                          np.full(self.labels.shape, "", dtype=str), dict(metadata or {}))

    @classmethod
    def from_form(cls, grid: GridResult) -> OrbitRegions:
        """Rebuild the orbit grid from its persisted form (:meth:`form`).

        Parameters
        ----------
        grid : GridResult
            The form.

        Returns
        -------
        OrbitRegions
            The grid.
        """
        ay, ax = grid.axes
        f = grid.fields
        return cls((ax.names[0], ay.names[0]), ax.values[:, 0], ay.values[:, 0], f["labels"], f["points"],
                   f["mu_max"], f["extremes"], f["clearance"])


def state_is_event(event: str, state: str) -> bool:
    """Return whether a period-1 orbit in ``state`` (:func:`orbit_state`) is the event.

    Parameters
    ----------
    event : str
        ``"rattle"`` (any loss of single-flank contact), ``"double-flank"`` (the back flank touched); any other
        event is the orbit's loss of stability.
    state : str
        The orbit's state (:func:`orbit_state`).

    Returns
    -------
    bool
        True where the orbit in that state is the event.
    """
    if event == "rattle":
        return state != "single flank"
    if event == "double-flank":
        return state in ("both flanks", "back flank")
    return state.startswith("unstable")


def _orbit_at(g: GearFMU, params: dict[str, float], period: int, guesses: Sequence[np.ndarray | None],
              tol: float) -> Orbit | None:
    for z in guesses:
        try:
            return periodic_orbit(params, period, z, tol, fmu=g, max_iter=25)
        except (OrbitError, ValueError):
            continue
    return None


@dataclass(frozen=True)
class CellsTask:
    """A run of grid cells, each continued from the orbit of the cell before it (a task of the grid engine).

    The first cell starts from ``start`` (else from a transient); a cell whose guess fails gets a transient of
    its own; a cell after one without an orbit starts from a transient.
    """

    names: tuple[str, str]
    cells: tuple[tuple[float, float], ...]
    params: dict[str, float]
    period: int
    tol: float
    start: np.ndarray | None = None

    def __call__(self, fmu: GearFMU) -> str:
        """Continue the orbit along the cells on ``fmu``; return one record per cell (JSON)."""
        guess, rows = self.start, []
        for x, y in self.cells:
            tries = [guess, None] if guess is not None else [None]
            o = _orbit_at(fmu, {**self.params, self.names[0]: x, self.names[1]: y}, self.period, tries, self.tol)
            guess = None if o is None else o.state
            rows.append(None if o is None else [o.state.tolist(), orbit_state(o),
                                                float(np.max(np.abs(o.multipliers))), [*map(float, o.extremes)],
                                                float(o.clearance)])
        return json.dumps(rows)


@dataclass(frozen=True)
class EdgesTask:
    """The first column of an orbit grid (up from its first cell), then its first row (on from that cell)."""

    column: CellsTask
    row: CellsTask

    def __call__(self, fmu: GearFMU) -> str:
        """Continue both on ``fmu``; return their records (JSON: the column's, then the row's)."""
        col = json.loads(self.column(fmu))
        start = None if not col or col[0] is None else np.array(col[0][0], dtype=float)
        return json.dumps([col, json.loads(dataclasses.replace(self.row, start=start)(fmu))])


def _put(grid: dict[str, np.ndarray], cells: Sequence[tuple[int, int]], records: Sequence[Any] | None) -> None:
    """Write a :class:`CellsTask`'s records into the grid's arrays at ``cells`` (None: the FMU refused them)."""
    for (i, j), r in zip(cells, records if records is not None else [None] * len(cells), strict=True):
        if r is not None:
            grid["points"][i, j], grid["labels"][i, j], grid["mu_max"][i, j], grid["ext"][i, j], grid["clr"][i, j] = r


def orbit_regions(p1: str, xvalues: Sequence[float], p2: str, yvalues: Sequence[float],
                  params: Mapping[str, float] | None = None, *, period: int = 1, fmu: FMULike = None,
                  tol: float = 1e-10, execution: Execution | None = None) -> OrbitRegions:
    """Continue the period-n orbit over the grid p1 × p2: up the first column and along the first row, then every row.

    The first column is one continuation from a transient at its first cell, each cell from the one below, and
    so is the first row from that cell on; every other row then continues from its first cell to the right,
    each cell from its left neighbour (so that one orbit is followed where several coexist); a cell its
    neighbour does not lead to gets a transient of its own. The rows run side by side on the grid engine.

    Parameters
    ----------
    p1 : str
        The parameter along x.
    xvalues : sequence of float
        Its grid values.
    p2 : str
        The parameter along y.
    yvalues : sequence of float
        Its grid values.
    params : mapping, optional
        The other parameters.
    period : int
        The orbit's period n.
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.
    tol : float
        Newton tolerance.
    execution : Execution, optional
        Jobs, scheduler, out (where a calling analysis has set it up) for the rows; default: every local core.
        The grid is the same for any.

    Returns
    -------
    OrbitRegions
        The orbit's state and region label per cell.
    """
    with instance(fmu) as g:
        return _orbit_grid(g, (p1, p2), np.asarray(xvalues, dtype=float), np.asarray(yvalues, dtype=float),
                           dict(params or {}), period, tol, execution or Execution(progress=False))[0]


def _orbit_grid(g: GearFMU, names: tuple[str, str], xs: np.ndarray, ys: np.ndarray, base: dict[str, float],
                period: int, tol: float, ex: Execution,
                more: Callable[[np.ndarray], Sequence[Task]] | None = None) -> tuple[OrbitRegions, list[TaskResult]]:
    """Return the orbit grid, and the results of the tasks ``more(points of the first column and row)`` gives.

    Those tasks (the regimes' seed lines) run beside the grid's rows.
    """
    d = len(g.model.roles.state)
    shape = (len(ys), len(xs))
    grid = {"points": np.full((*shape, d), np.nan), "labels": np.full(shape, NO_ORBIT, dtype="U32"),
            "mu_max": np.full(shape, np.nan), "ext": np.full((*shape, 2), np.nan), "clr": np.full(shape, np.nan)}
    made = dict(names=names, params=base, period=period, tol=tol)
    meta = {"analysis": "regimes"}
    with kept(ex) as ex:
        edge = EdgesTask(CellsTask(cells=tuple((float(xs[0]), float(y)) for y in ys), **made),
                         CellsTask(cells=tuple((float(x), float(ys[0])) for x in xs[1:]), **made))
        r = run_tasks("edges", [edge], fmu=g.path, execution=ex, metadata=meta)[0]
        col, row = json.loads(r.text) if r.ok else (None, None)
        _put(grid, [(i, 0) for i in range(len(ys))], col)
        _put(grid, [(0, j) for j in range(1, len(xs))], row)
        extra = list(more(grid["points"])) if more is not None else []
        rows = [[(i, j) for j in range(1, len(xs))] for i in range(1, len(ys))] if len(xs) > 1 else []
        tasks = [CellsTask(cells=tuple((float(xs[j]), float(ys[i])) for i, j in cells), **made,
                           start=_finite_or_none(grid["points"][cells[0][0], 0])) for cells in rows]
        res = run_tasks("rows", [*extra, *tasks], fmu=g.path, execution=ex, metadata=meta)
    for cells, r in zip(rows, res[len(extra):], strict=True):
        _put(grid, cells, json.loads(r.text) if r.ok else None)
    return OrbitRegions(names, xs, ys, grid["labels"], grid["points"], grid["mu_max"], grid["ext"], grid["clr"]), \
        res[:len(extra)]


# ---------------------------------------------------------------------------------------------------- regimes


@dataclass
class Regimes:
    """Curves in a box and the regions between them (:func:`regimes`).

    Attributes
    ----------
    names : tuple of str
        (p1, p2).
    bounds : tuple of (lo, hi)
    curves : list of Curve
    seeds : list of Bifurcation
        Every codimension-one point the seed lines met.
    skipped : list of str
        Seeds not continued, and why (on a curve already followed, or the start failed).
    regions : OrbitRegions
        The orbit's region labels on a grid.
    crossings : list of tuple
        (curve i, curve j, p1, p2): where two curves cross in the plane (polyline intersections).
    overlay : MapResult, Census or None
        The brute-force overlay.
    coexist : ndarray of bool or None
        On a map overlay's grid: its settled attractor from the map's start is not the orbit's state (another
        attractor there); for a census overlay, per value: more than one settled attractor.
    coexist_points : ndarray, shape (m, 2)
        (p1, p2) of every overlay point where other attractors coexist with or replace the orbit.
    params : dict
    """

    names: tuple[str, str]
    bounds: tuple[tuple[float, float], tuple[float, float]]
    curves: list[Curve]
    seeds: list[Bifurcation]
    skipped: list[str]
    regions: OrbitRegions
    crossings: list[tuple[int, int, float, float]] = field(default_factory=list)
    overlay: MapResult | Census | None = None
    coexist: np.ndarray | None = None
    coexist_points: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    params: dict[str, float] = field(default_factory=dict)

    def save(self, out: str | Path) -> Path:
        """Write the result into ``out`` (:func:`save_regimes`).

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed).

        Returns
        -------
        Path
            The directory.
        """
        return save_regimes(self, out)

    @classmethod
    def load(cls, out: str | Path) -> Regimes:
        """Read a result that :meth:`save` wrote (:func:`load_regimes`).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``regimes.npz``).

        Returns
        -------
        Regimes
            The result as it was saved.
        """
        return load_regimes(out)

    def as_dict(self) -> dict[str, object]:
        """Return the curves (points and special points) and the region shares as JSON-ready values.

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        labels, counts = np.unique(self.regions.labels, return_counts=True)
        return {"names": list(self.names), "bounds": [list(b) for b in self.bounds],
                "curves": [{"kind": c.kind, "test": c.test, "period": c.period, "flank": c.flank, "label": c.label,
                            "p1": c.p1.tolist(), "p2": c.p2.tolist(), "stopped": list(c.stopped),
                            "special": [{"kind": s.kind, "test": s.test, "p1": s.p1, "p2": s.p2, "detail": s.detail}
                                        for s in c.special]} for c in self.curves],
                "crossings": [list(x) for x in self.crossings], "skipped": self.skipped,
                "regions": {str(k): int(v) for k, v in zip(labels, counts, strict=True)}}


def _lines(lo: float, hi: float, values: np.ndarray, interior: int) -> list[float]:
    """Return the edges and ``interior`` lines at equal fractions, each moved onto the nearest grid value."""
    fr = [k / (interior + 1) for k in range(1, interior + 1)]
    out = [lo, hi] + [float(values[int(np.argmin(np.abs(values - (lo + f * (hi - lo)))))]) for f in fr]
    return sorted(set(out))


#: The kinds a seed line hands on to the curves.
_SEEDED = ("period-doubling", "fold", "grazing")


@dataclass(frozen=True)
class LineTask:
    """A seed line: the period-n orbit continued along one parameter, its bifurcations (a task of the grid engine)."""

    along: str
    lo: float
    hi: float
    fixed: dict[str, float]
    guess: np.ndarray | None
    period: int
    cascade: bool
    options: ContinuationOptions

    def __call__(self, fmu: GearFMU) -> str:
        """Continue along the line on ``fmu``; return its period doublings, folds and grazings (JSON records)."""
        try:
            br = continuation(self.along, self.lo, self.hi, self.fixed, period=self.period, guess=self.guess,
                              switch=self.cascade, fmu=fmu, options=self.options)
        except (OrbitError, ValueError):
            return "[]"
        return json.dumps([bifurcation_record(f) for _, f in br.all_bifurcations() if f.kind in _SEEDED])


def _bifurcations_of(r: TaskResult) -> list[Bifurcation]:
    """Return the bifurcations a :class:`LineTask` found (none where the FMU refused it)."""
    return [bifurcation_of(b) for b in json.loads(r.text)] if r.ok else []


def _run_lines(tasks: Sequence[LineTask], name: str, path: Path, ex: Execution) -> list[Bifurcation]:
    """Run seed lines on the engine; return their bifurcations in the lines' order."""
    return [f for r in run_tasks(name, tasks, fmu=path, execution=ex, metadata={"analysis": "regimes"})
            for f in _bifurcations_of(r)]


@dataclass
class _Work:
    """What the phases of one regimes run share: the FMU, the engine, the box, the curves so far."""

    fmu: GearFMU
    ex: Execution
    names: tuple[str, str]
    box: np.ndarray
    base: dict[str, float]
    options: ContinuationOptions | None
    curves: list[Curve] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)

    def follow(self, kind: str, start: object, where: str, **how: Any) -> None:
        """Continue one start into a curve (its two directions side by side); a failure is recorded as skipped."""
        try:
            self.curves.append(boundary(kind, self.names[0], self.names[1], start, self.base,
                                        bounds=tuple(map(tuple, self.box)), fmu=self.fmu, options=self.options,
                                        execution=self.ex, **how))
        except (OrbitError, ValueError, np.linalg.LinAlgError) as exc:
            self.skipped.append(f"{where}: {exc}")


def _follow_seeds(w: _Work, seeds: list[Bifurcation]) -> None:
    """Continue every seed not on a curve already followed into a curve (appended to ``w.curves``)."""
    for f in seeds:
        where = f"{f.kind} ({f.test}, P{f.period}) at {f.param} = {f.value:.6g}"
        if _near_curve(w.curves, f, w.names, w.box, 2e-3):
            w.skipped.append(f"{where}: on a curve already followed")
            continue
        w.follow(f.kind, f, where, period=f.period, grazing=f.test if f.kind == "grazing" else None)


@dataclass(frozen=True)
class GrowthSeedsTask:
    """Where a growth curve (a tongue of the linear both-flank system) crosses the box's edges (an engine task)."""

    params: dict[str, float]
    names: tuple[str, str]
    box: tuple[tuple[float, float], ...]
    test: str

    def __call__(self, fmu: GearFMU) -> str:
        """Return the seeds as JSON (``{"seeds": [[p1, p2], ...]}``, or ``{"error": ...}`` where none can be had)."""
        try:
            seeds = growth_seeds(LinearLimit(Shooter(fmu, self.params, 1), self.names, list(self.box), self.test))
        except (OrbitError, TypeError, ValueError) as exc:
            return json.dumps({"error": str(exc)})
        return json.dumps({"seeds": [[float(v) for v in pt] for pt in seeds]})


_TONGUES = (("growth", "harmonic"), ("growth subharmonic", "subharmonic"))


def _growth_tasks(w: _Work) -> list[GrowthSeedsTask]:
    """Return the tasks that find where each growth tongue crosses the box's edges."""
    return [GrowthSeedsTask(w.base, w.names, tuple(map(tuple, w.box.tolist())), test) for test, _ in _TONGUES]


def _growth_curves(w: _Work, seeds: Sequence[TaskResult]) -> None:
    """Follow every growth curve (the linear both-flank system's tongues) that crosses the box's edges."""
    box = w.box
    for (test, tongue), r in zip(_TONGUES, seeds, strict=True):
        rec = json.loads(r.text) if r.ok else {"error": r.message}
        if "error" in rec:
            w.skipped.append(f"{test}: {rec['error']}")
            continue
        for pt in rec["seeds"]:
            u = (np.array(pt) - box[:, 0]) / (box[:, 1] - box[:, 0])
            if any(c.test == test and _distance(u, _scaled(c, box)) < 2e-3 for c in w.curves):
                continue
            w.follow("growth", pt, f"{test} at {pt}", tongue=tongue)


def _grid_seeds(w: _Work, grid: OrbitRegions, period: int, opts: ContinuationOptions, limit: int = 60
                ) -> list[Bifurcation]:
    """Bifurcations between neighbouring grid cells whose orbit states differ with no curve within one cell."""
    xs, ys = grid.xvalues, grid.yvalues
    hx, hy = (xs[-1] - xs[0]) / max(1, len(xs) - 1), (ys[-1] - ys[0]) / max(1, len(ys) - 1)
    polys = [np.column_stack([(c.p1 - xs[0]) / hx, (c.p2 - ys[0]) / hy]) for c in w.curves]
    lines: list[LineTask] = []
    for (i, j), (k, m) in _neighbours(grid.labels.shape):
        if grid.labels[i, j] == grid.labels[k, m] or len(lines) >= limit:
            continue
        if min((_cheb(np.array([(j + m) / 2, (i + k) / 2]), p) for p in polys), default=np.inf) <= 1.0:
            continue
        pair = [(a, b) for a, b in (((i, j), (k, m)), ((k, m), (i, j))) if np.all(np.isfinite(grid.points[a]))]
        if not pair:
            continue
        a, b = pair[0]
        along, fixed_name = (grid.names[0], grid.names[1]) if a[0] == b[0] else (grid.names[1], grid.names[0])
        va, vb = (xs[a[1]], xs[b[1]]) if a[0] == b[0] else (ys[a[0]], ys[b[0]])
        other = ys[a[0]] if a[0] == b[0] else xs[a[1]]
        lines.append(LineTask(along, float(va), float(vb), {**w.base, fixed_name: float(other)}, grid.points[a],
                              period, False, ContinuationOptions(max_points=200, tol=opts.tol)))
    return _run_lines(lines, "cells", w.fmu.path, w.ex)


def _near_curve(curves: list[Curve], f: Bifurcation, names: tuple[str, str], box: np.ndarray, tol: float) -> bool:
    p = f.parameters()
    u = (np.array([p[names[0]], p[names[1]]]) - box[:, 0]) / (box[:, 1] - box[:, 0])
    for c in curves:
        if c.kind != f.kind or c.period != f.period or (f.kind == "grazing" and c.test != f.test):
            continue
        if _distance(u, _scaled(c, box)) < tol:
            return True
    return False


def _distance(u: np.ndarray, poly: np.ndarray) -> float:
    """Return the distance of point u to a polyline (scaled coordinates)."""
    if len(poly) == 1:
        return float(np.linalg.norm(poly[0] - u))
    a, b = poly[:-1], poly[1:]
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", u - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - u, axis=1)))


def _same(a: Curve, b: Curve) -> bool:
    return (a.kind, a.test, a.period) == (b.kind, b.test, b.period)


def _scaled(c: Curve, box: np.ndarray) -> np.ndarray:
    return np.column_stack([(c.p1 - box[0, 0]) / (box[0, 1] - box[0, 0]), (c.p2 - box[1, 0]) / (box[1, 1] - box[1, 0])])


def _drop_subsumed(curves: list[Curve], box: np.ndarray, tol: float = 2e-3) -> list[Curve]:
    """Drop a curve whose points all lie on a longer curve of the same condition (the same curve, reached twice)."""
    keep = []
    for i, c in enumerate(curves):
        ci = _scaled(c, box)
        on = [j for j, o in enumerate(curves) if j != i and _same(c, o) and (len(o), j) > (len(c), i)
              and all(_distance(u, _scaled(o, box)) < tol for u in ci)]
        if not on:
            keep.append(c)
    return keep


def _crossings(curves: list[Curve], box: np.ndarray) -> list[tuple[int, int, float, float]]:
    """Where two curves of different conditions cross (curves of one condition overlap, they do not cross)."""
    out: list[tuple[int, int, float, float]] = []
    for i in range(len(curves)):
        for j in range(i + 1, len(curves)):
            if _same(curves[i], curves[j]):
                continue
            for x, y in _intersections(_scaled(curves[i], box), _scaled(curves[j], box)):
                p = (box[0, 0] + x * (box[0, 1] - box[0, 0]), box[1, 0] + y * (box[1, 1] - box[1, 0]))
                if not any(o[:2] == (i, j) and abs(o[2] - p[0]) + abs(o[3] - p[1]) < 1e-9 for o in out):
                    out.append((i, j, float(p[0]), float(p[1])))
    return out


def _intersections(a: np.ndarray, b: np.ndarray) -> list[tuple[float, float]]:
    """Return the points where polylines a and b cross."""
    pts = []
    for k in range(len(a) - 1):
        p, r = a[k], a[k + 1] - a[k]
        q, s = b[:-1], b[1:] - b[:-1]
        den = r[0] * s[:, 1] - r[1] * s[:, 0]
        ok = np.abs(den) > 1e-300
        qp = q - p
        t = np.where(ok, (qp[:, 0] * s[:, 1] - qp[:, 1] * s[:, 0]) / np.where(ok, den, 1), -1)
        w = np.where(ok, (qp[:, 0] * r[1] - qp[:, 1] * r[0]) / np.where(ok, den, 1), -1)
        for m in np.flatnonzero(ok & (t >= 0) & (t < 1) & (w >= 0) & (w < 1)):
            pts.append(tuple(p + t[m] * r))
    return pts


def _coexist(grid: OrbitRegions, overlay: MapResult | Census, base: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Return the coexistence mask of an overlay (a map or a census) and the (p1, p2) points where it holds."""
    if isinstance(overlay, Census):  # a census along p1 or p2
        return _census_coexist(grid, overlay, base)
    mask = _map_coexist(grid, overlay)
    yy, xx = np.nonzero(mask)
    return mask, np.column_stack([overlay.xvalues[xx], overlay.yvalues[yy]])


def _census_coexist(grid: OrbitRegions, census: Census, base: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    param = census.param
    if param not in grid.names:
        raise ValueError(f"the census overlay runs along {param}, not along {grid.names[0]} or {grid.names[1]}")
    other = grid.names[1] if param == grid.names[0] else grid.names[0]
    fixed = {**base, **census.sweep.metadata.get("parameters", {})}
    if other not in fixed:
        raise ValueError(f"the census overlay does not say its {other}: pass it in params")
    mask = np.array([sum(a.motion != TRANSIENT for a in row) > 1 for row in census.attractors])
    vals = np.asarray(census.values, dtype=float)[mask]
    col = np.full(len(vals), float(fixed[other]))
    pts = np.column_stack([vals, col]) if param == grid.names[0] else np.column_stack([col, vals])
    return mask, pts


def _map_coexist(grid: OrbitRegions, overlay: MapResult) -> np.ndarray:
    """Cells of the overlay whose settled attractor is not the orbit's stable state there."""
    period, flanks = overlay.period, getattr(overlay, "flanks", None)
    ox, oy = overlay.xvalues, overlay.yvalues
    ix = np.abs(grid.xvalues[None, :] - ox[:, None]).argmin(axis=1)
    iy = np.abs(grid.yvalues[None, :] - oy[:, None]).argmin(axis=1)
    lab = grid.labels[np.ix_(iy, ix)]
    stable = ~np.isin(lab, (UNSTABLE_PD, UNSTABLE_FOLD, UNSTABLE_NS, NO_ORBIT))
    other = period != 1
    if flanks is not None:
        other |= (flanks != lab) & (period == 1)
    return stable & other


def regimes(p1: str, range1: tuple[float, float], p2: str, range2: tuple[float, float],
            params: Mapping[str, float] | None = None, *, period: int = 1, seeds: int = 3, resolution: int = 41,
            cascade: bool = False, overlay: MapResult | Census | str | Path | None = None, fmu: FMULike = None,
            options: ContinuationOptions | None = None, out: str | Path | None = None,
            execution: Execution | None = None) -> Regimes:
    """Return every period-doubling, fold and grazing curve of the period-n orbit in a box, and its regions.

    Parameters
    ----------
    p1 : str
        The parameter along x.
    range1 : (float, float)
        Its range.
    p2 : str
        The parameter along y.
    range2 : (float, float)
        Its range.
    params : mapping, optional
        The other parameters.
    period : int
        The orbit's period n in forcing periods.
    seeds : int
        Interior seed lines per parameter (besides the four edges).
    resolution : int
        Cells per side of the grid the regions are labelled on.
    cascade : bool
        Also continue the period-2n orbits born at the period doublings met on the seed lines, and their
        period-doubling curves (the cascade as a family of curves).
    overlay : MapResult, Census or path, optional
        A brute-force map over (p1, p2) (or its ``map.npz``), or a census along p1 or p2, for
        :attr:`Regimes.coexist` and :attr:`Regimes.coexist_points`.
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.
    options : ContinuationOptions, optional
        For the seed lines and the curves.
    out : path, optional
        Write ``curves.npz``, ``curves.csv`` and ``regimes.npz`` there (no run-directory contract: a folder
        that holds other files, e.g. the overlay's map, is fine).
    execution : Execution, optional
        Where the phases run (default: every local core) — the orbit grid's rows, the seed lines, the cells'
        lines and the two directions of every curve, each phase side by side on the grid engine — and, with
        ``execution.out``, the run directory: every finished piece in ``out/chunks/<phase>-<k>/``,
        ``resume=True`` finishes an interrupted run (byte-identical to an uninterrupted one), the result files
        written there at the end. The result is the same for any execution.

    Returns
    -------
    Regimes
        The curves with their special points, the region labels on the grid and, with ``overlay``, where
        other attractors coexist.
    """
    box = np.array([sorted(map(float, range1)), sorted(map(float, range2))])
    names = (p1, p2)
    base = dict(params or {})
    xs, ys = np.linspace(*box[0], resolution), np.linspace(*box[1], resolution)
    line_opts = options or ContinuationOptions(tol=1e-11)
    path = fmu_file(fmu)
    ex = execution or Execution(progress=False)
    config = {"analysis": "regimes", "names": list(names), "bounds": box.tolist(), "params": base, "period": period,
              "seeds": seeds, "resolution": resolution, "cascade": cascade,
              "options": None if options is None else dataclasses.asdict(options),
              "fmu_sha256": hashlib.sha256(path.read_bytes()).hexdigest()}
    with staged(ex, "regimes") as ex, kept(ex) as ex, instance(fmu if fmu is not None else path) as g:
        if ex.out is not None:
            ChunkStore(ex.out, config, ex.resume).begin()
        w = _Work(g, ex, names, box, base, options)

        def seed_tasks(points: np.ndarray) -> list[Task]:
            along1 = [LineTask(p1, *map(float, box[0]), {**base, p2: y}, _finite_or_none(points[i, 0]), period,
                               cascade, line_opts) for i, y in ((int(np.argmin(np.abs(ys - y))), y)
                                                                for y in _lines(*box[1], ys, seeds))]
            along2 = [LineTask(p2, *map(float, box[1]), {**base, p1: x}, _finite_or_none(points[0, j]), period,
                               cascade, line_opts) for j, x in ((int(np.argmin(np.abs(xs - x))), x)
                                                                for x in _lines(*box[0], xs, seeds))]
            return [*along1, *along2, *(_growth_tasks(w) if period == 1 else [])]

        grid, early = _orbit_grid(g, names, xs, ys, base, period, 1e-10, ex, seed_tasks)
        n_lines = len(early) - (2 if period == 1 else 0)
        found = [f for r in early[:n_lines] for f in _bifurcations_of(r)]
        _follow_seeds(w, found)
        # the regions' own boundaries: every change of the orbit's state between neighbouring grid cells that
        # no curve explains yet is crossed by a short continuation, whose bifurcations seed more curves
        more = _grid_seeds(w, grid, period, line_opts)
        found += more
        _follow_seeds(w, more)
        if period == 1:
            _growth_curves(w, early[n_lines:])
        curves = _drop_subsumed(w.curves, box)
        ov = MapResult.load(overlay) if isinstance(overlay, (str, Path)) else overlay
        mask, points = _coexist(grid, ov, base) if ov is not None else (None, np.zeros((0, 2)))
        reg = Regimes(names, (tuple(box[0]), tuple(box[1])), curves, found, w.skipped, grid,
                      _crossings(curves, box), ov, mask, points, base)
        if ex.out is not None:
            save_regimes(reg, ex.out)
    if out is not None:
        save_regimes(reg, out)
    return reg


def _finite_or_none(z: np.ndarray) -> np.ndarray | None:
    return z if np.all(np.isfinite(z)) else None


def save_regimes(reg: Regimes, out: str | Path) -> Path:
    """Write ``curves.npz``/``curves.csv`` (:func:`save_curves`), ``regimes.npz`` and the overlay into ``out``.

    ``regimes.npz`` is the orbit grid's :class:`~gearfmu.engine.grid.GridResult` with the rest of the result in
    its metadata; the overlay (a map or a census) is saved in ``out/overlay`` by its own ``save``.

    Parameters
    ----------
    reg : Regimes
        The result.
    out : str or path-like
        The directory (created if needed).

    Returns
    -------
    Path
        The directory.
    """
    d = Path(out)
    save_curves(reg.curves, d)
    meta = {"names": list(reg.names), "bounds": [list(b) for b in reg.bounds],
            "seeds": [bifurcation_record(f) for f in reg.seeds], "skipped": list(reg.skipped),
            "crossings": [list(x) for x in reg.crossings], "params": reg.params,
            "coexist": None if reg.coexist is None else reg.coexist.tolist(),
            "coexist_points": reg.coexist_points.tolist(), "summary": reg.as_dict()}
    reg.regions.form(meta).save(d / "regimes.npz", view="Regimes")
    if reg.overlay is not None:
        reg.overlay.save(d / "overlay")
    return d


def load_regimes(path: str | Path) -> Regimes:
    """Read the regimes that :func:`save_regimes` wrote, or a gearfmu 0.1 regimes directory (its own layout).

    Parameters
    ----------
    path : str or path-like
        The directory (or its ``regimes.npz``).

    Returns
    -------
    Regimes
        The result as it was saved, its overlay included.

    Notes
    -----
    A gearfmu 0.1 ``regimes.npz`` holds the orbit grid and a summary: the seeds, the parameters and the coexistence
    come back empty (they were not written), the curves from ``curves.npz`` in full.
    """
    f = npz_path(path, "regimes")
    curves = load_curves(f.parent)
    if not form_of(f):
        grid = load_orbit_regions(f)
        with np.load(f, allow_pickle=False) as z:
            summary = json.loads(str(z["summary"]))
        bounds = tuple((float(lo), float(hi)) for lo, hi in summary["bounds"])
        return Regimes(grid.names, bounds, curves, [], list(summary["skipped"]), grid,  # type: ignore[arg-type]
                       [tuple(x) for x in summary["crossings"]])  # type: ignore[misc]
    g = GridResult.load(f)
    m = g.metadata
    coexist = None if m["coexist"] is None else np.array(m["coexist"], dtype=bool)
    over = f.parent / "overlay"
    overlay = (Census.load(over) if (over / "census.npz").exists() else MapResult.load(over)) if over.is_dir() else None
    return Regimes((m["names"][0], m["names"][1]), ((m["bounds"][0][0], m["bounds"][0][1]),
                                                     (m["bounds"][1][0], m["bounds"][1][1])),
                   curves, [bifurcation_of(r) for r in m["seeds"]], list(m["skipped"]), OrbitRegions.from_form(g),
                   [(int(i), int(j), float(a), float(b)) for i, j, a, b in m["crossings"]], overlay, coexist,
                   np.array(m["coexist_points"], dtype=float).reshape(-1, 2), dict(m["params"]))


def load_orbit_regions(path: str | Path) -> OrbitRegions:
    """Read the orbit grid of a ``regimes.npz`` written by :func:`save_regimes` (or the folder holding it).

    Parameters
    ----------
    path : str or path-like
        ``regimes.npz`` or its folder.

    Returns
    -------
    OrbitRegions
        The grid.
    """
    f = npz_path(path, "regimes")
    if form_of(f):
        return OrbitRegions.from_form(GridResult.load(f))
    with np.load(f, allow_pickle=False) as z:  # gearfmu 0.1: one entry per array
        return OrbitRegions((str(z["names"][0]), str(z["names"][1])), z["xvalues"], z["yvalues"], z["labels"],
                         z["points"], z["mu_max"], z["extremes"], z["clearance"])


# ------------------------------------------------------------------------------------------ map comparison


@dataclass
class PairCheck:
    """One pair of neighbouring map cells with different labels, checked against the curves.

    Attributes
    ----------
    a, b : tuple of int
        (row, column) of the two cells.
    labels : tuple of str
        Their map labels (``"P1 single flank"``, ...).
    caused : bool
        The continued orbit changes stability or contact class between them (or ends: a fold).
    orbit : tuple of str
        The orbit's state at a and, continued from a, at b.
    distance : float
        Distance of the nearest curve from the pair's midpoint, in cells (Chebyshev).
    near : bool
        distance <= 1.
    """

    a: tuple[int, int]
    b: tuple[int, int]
    labels: tuple[str, str]
    caused: bool
    orbit: tuple[str, str]
    distance: float
    near: bool


def map_labels(res: object) -> np.ndarray:
    """Return the label of each cell of a MapResult: settled period (or motion) and flank class.

    Parameters
    ----------
    res : MapResult
        A map (``flanks=True`` for the flank classes).

    Returns
    -------
    ndarray of str
        One label per cell.
    """
    period, motion = res.period, res.motion  # type: ignore[attr-defined]
    flanks = res.flanks if getattr(res, "flanks", None) is not None else np.full(period.shape, "")  # type: ignore[attr-defined]
    out = np.empty(period.shape, dtype="U48")
    for idx in np.ndindex(period.shape):
        what = f"P{int(period[idx])}" if motion[idx] == "periodic" else str(motion[idx])
        out[idx] = f"{what} {flanks[idx]}".strip()
    return out


def compare_map(res: object, curves: Sequence[Curve], params: Mapping[str, float] | None = None, *,
                period: int = 1, fmu: FMULike = None) -> list[PairCheck]:
    """Check a brute-force map against curves: which label changes the orbit explains, and how near a curve.

    Parameters
    ----------
    res : MapResult
        The map (``flanks=True`` for the flank classes), over the curves' two parameters.
    curves : sequence of Curve
        The curves over the same two parameters (others are ignored).
    params : mapping, optional
        The map's other parameters.
    period : int
        The orbit's period n.
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.

    Returns
    -------
    list of PairCheck
        One per pair of horizontally or vertically neighbouring cells with different labels.
    """
    px, py = res.px, res.py  # type: ignore[attr-defined]
    xs, ys = res.xvalues, res.yvalues  # type: ignore[attr-defined]
    labels = map_labels(res)
    base = dict(params or {})
    hx, hy = (xs[-1] - xs[0]) / max(1, len(xs) - 1), (ys[-1] - ys[0]) / max(1, len(ys) - 1)
    polys = [np.column_stack([(c.p1 - xs[0]) / hx, (c.p2 - ys[0]) / hy]) for c in curves
             if tuple(c.names) == (px, py)]
    with instance(fmu) as g:
        grid = orbit_regions(px, xs, py, ys, base, period=period, fmu=g)
        out = []
        for (i, j), (k, m) in _neighbours(labels.shape):
            if labels[i, j] == labels[k, m]:
                continue
            caused, states = _explained(g, grid, base, period, (i, j), (k, m))
            mid = np.array([(j + m) / 2, (i + k) / 2])
            dist = min((_cheb(mid, p) for p in polys), default=np.inf)
            out.append(PairCheck((i, j), (k, m), (labels[i, j], labels[k, m]), caused, states, dist, dist <= 1.0))
    return out


def _neighbours(shape: tuple[int, ...]) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    ny, nx = shape
    return [((i, j), (i + di, j + dj)) for i in range(ny) for j in range(nx) for di, dj in ((0, 1), (1, 0))
            if i + di < ny and j + dj < nx]


def _explained(g: GearFMU, grid: OrbitRegions, base: dict[str, float], period: int, a: tuple[int, int],
               b: tuple[int, int]) -> tuple[bool, tuple[str, str]]:
    """Return whether the orbit, continued from cell a to b (or b to a), changes state, and the two states."""
    px, py = grid.names
    for src, dst in ((a, b), (b, a)):
        z = grid.points[src]
        if not np.all(np.isfinite(z)):
            continue
        o = _orbit_at(g, {**base, px: float(grid.xvalues[dst[1]]), py: float(grid.yvalues[dst[0]])}, period, [z],
                      1e-10)
        before, after = grid.labels[src], orbit_state(o)
        if before != after:
            return True, (before, after)
    return False, (str(grid.labels[a]), str(grid.labels[b]))


def _cheb(u: np.ndarray, poly: np.ndarray) -> float:
    """Return the Chebyshev distance (in cells) of u to a polyline, sampled at 20 points per segment."""
    if len(poly) == 1:
        return float(np.max(np.abs(poly[0] - u)))
    t = np.linspace(0, 1, 21)[:, None, None]
    seg = poly[:-1][None] + t * (poly[1:] - poly[:-1])[None]
    return float(np.min(np.max(np.abs(seg - u), axis=-1)))
