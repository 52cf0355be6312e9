"""Coexisting attractors: basins of attraction over a grid of initial states, and a census over a parameter.

:func:`basins` runs every initial state of an (x0, v0) grid to its attractor (the classify worker on the
grid engine, :func:`gearfmu.engine.grid.run_grid`: process pool, Dask, streamed chunks and resume as for a
sweep), then identifies the attractors across the grid:
periodic orbits are the same when their cycles of section points agree up to a cyclic shift; chaotic (and
other aperiodic) sets are the same when most section points of one lie close to the other's. Each attractor
gets its flank contacts (from the FMU's x_lo/x_hi over its orbit) and its basin fraction.

:func:`census` does the same for the starts of a multi-start sweep at every value of a parameter: the
distinct attractors at each value with their basin fractions — the honest replacement of a single-start
bifurcation diagram (the approach of DynamicalSystems.jl's ``basins_fractions`` / ``continuation`` of
attractors, here on the FMU).
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..engine.execution import Execution, kept
from ..engine.grid import Axis, Grid, GridResult, run_grid
from ..engine.rundir import require_values, staged
from ..engine.trace import Trace, form_of, npz_path
from ..files import csv_number
from ..fmi.fmu import FMUError, FMULike, GearFMU, fmu_file, load_model
from ..fmi.model import MESH
from ..fmi.validation import check_result_size, grid_bytes
from .grids.sweep import SweepResult, rounded_grid, sweep
from .grids.tasks import run_tasks
from .grids.workers import TANGENTS_ALL, Classify, section_field
from .labels.motion import canonical_cycle
from .labels.settled import TRANSIENT
from .runs.record import flank_name
from .settings import Settings, split_options

__all__ = ["BASINS_RECORD", "BASINS_TRANSIENT", "Attractor", "Basins", "Census", "basins", "census", "identify"]

CYCLE_TOL = 1e-5   # relative: two periodic cycles are one attractor when their points agree to this
CLOUD_EPS = 0.03   # relative to the cloud's extent: a section point "lies on" another cloud within this
CLOUD_SHARE = 0.5  # share of points that must lie on a cloud for two aperiodic sets to be one attractor


@dataclass
class Attractor:
    """One attractor found from several initial states.

    Attributes
    ----------
    id : int
        Its label in :attr:`Basins.labels` (or within one census value).
    motion : str
        ``"periodic"``, ``"chaotic"``, ``"quasi-periodic"`` or ``"unbounded"``.
    period : int
        Period of a periodic attractor (0 otherwise).
    points : ndarray, shape (k, d)
        Its section points: the cycle (periodic) or the cloud of one run (aperiodic).
    lambda_max : float
        Mean largest Lyapunov exponent of its runs.
    impacts : str
        Flanks touched: ``"none"``, ``"drive"``, ``"back"``, ``"both"`` (``""`` for unbounded).
    fraction : float
        Share of the initial states that reach it, of all starts: the lower bound of its basin share where some
        runs had not settled (they counted as not reaching it); ``fraction`` plus the unsettled share
        (:attr:`Census.unsettled`, :attr:`Basins.unsettled`) is the upper bound (they all would).
    settled_fraction : float
        Share of the starts whose runs settled (the share with unsettled runs left out); NaN for the pseudo-attractor
        ``motion == "transient"`` that collects the runs not settled by the cap
        (:mod:`gearfmu.analysis.labels.settled`).
    state : str
        The name of the first state variable (the one :attr:`label` locates a periodic attractor by: ``x`` for
        SpurGearMesh, ``q1`` for a chain of oscillators; ``""``: the label gives the values only).
    """

    id: int
    motion: str
    period: int
    points: np.ndarray
    lambda_max: float
    impacts: str
    fraction: float
    settled_fraction: float = float("nan")
    state: str = ""

    @property
    def label(self) -> str:
        """A short text that tells attractors apart: e.g. ``"P2 (x 0.31..0.62), both flanks, 37 %"``.

        Periodic attractors name where their section points lie (two P1 orbits on the same flank differ there).
        """
        kind = f"P{self.period}" if self.motion == "periodic" and self.period else self.motion
        pts = np.asarray(self.points, dtype=float)
        if self.motion == "periodic" and pts.size and np.isfinite(pts[:, 0]).all():
            lo, hi = float(pts[:, 0].min()), float(pts[:, 0].max())
            at = f"{self.state} " if self.state else ""
            kind += f" ({at}= {lo:.3g})" if f"{lo:.3g}" == f"{hi:.3g}" else f" ({at}{lo:.3g}..{hi:.3g})"
        noun = "flanks" if self.impacts == "both" else "flank"
        flanks = f", {self.impacts} {noun}" if self.impacts else ""
        return f"{kind}{flanks}, {100 * self.fraction:.0f} %"


def identify(points: np.ndarray, motion: np.ndarray, period: np.ndarray, lambda_max: np.ndarray
             ) -> tuple[np.ndarray, list[dict[str, Any]]]:
    """Group runs into attractors.

    Parameters
    ----------
    points : ndarray, shape (N, record, d)
        Section points of each run (NaN where it became unbounded).
    motion, period, lambda_max : ndarray, shape (N,)
        Labels and exponents of each run (:mod:`gearfmu.analysis.labels.motion`).

    Returns
    -------
    labels : ndarray of int, shape (N,)
        The attractor of each run, an index into ``groups``.
    groups : list of dict
        Per attractor: ``motion``, ``period``, ``points``, ``lambda_max`` (mean), ``count``.
    """
    finite = points[np.all(np.isfinite(points), axis=(1, 2))]
    scale = max(1.0, float(np.max(np.ptp(finite.reshape(-1, finite.shape[-1]), axis=0)))) if len(finite) else 1.0
    labels = np.full(len(points), -1, dtype=np.int64)
    groups: list[dict[str, Any]] = []
    for i in range(len(points)):
        labels[i] = _assign(groups, points[i], str(motion[i]), int(period[i]), float(lambda_max[i]), scale)
    for g in groups:
        g["lambda_max"] = float(np.mean(g.pop("lams"))) if g["lams"] else float("nan")
    return labels, groups


def _assign(groups: list[dict[str, Any]], pts: np.ndarray, motion: str, p: int, lam: float, scale: float) -> int:
    from scipy.spatial import cKDTree

    if motion == "unbounded" or not np.all(np.isfinite(pts)):
        key: Any = ("unbounded",)
        for k, g in enumerate(groups):
            if g["key"] == key:
                g["count"] += 1
                return k
        groups.append({"key": key, "motion": "unbounded", "period": 0, "points": np.empty((0, pts.shape[-1])),
                       "lams": [], "count": 1})
        return len(groups) - 1
    if motion == "periodic" and p > 0:
        cyc = canonical_cycle(pts, p)
        for k, g in enumerate(groups):
            same = g["motion"] == "periodic" and g["period"] == p
            if same and np.max(np.abs(g["points"] - cyc)) <= CYCLE_TOL * scale:
                g["count"] += 1
                g["lams"].append(lam)
                return k
        groups.append({"key": ("periodic", p), "motion": "periodic", "period": p, "points": cyc, "lams": [lam],
                       "count": 1})
        return len(groups) - 1
    for k, g in enumerate(groups):
        if g["motion"] != motion or g["period"] > 0:  # aperiodic sets of the same kind only
            continue
        ref = g["points"]
        eps = CLOUD_EPS * max(float(np.max(np.ptp(ref, axis=0))), 1e-3 * scale)
        share = float(np.mean(cKDTree(ref).query(pts, k=1)[0] <= eps))
        if share >= CLOUD_SHARE:
            g["count"] += 1
            g["lams"].append(lam)
            return k
    groups.append({"key": (motion, len(groups)), "motion": motion, "period": 0, "points": pts.copy(),
                   "lams": [lam], "count": 1})
    return len(groups) - 1


def _flanks(fmu: GearFMU, params: Mapping[str, float], state: np.ndarray, periods: int) -> str:
    """Flanks an attractor touches: x_lo/x_hi of each forcing period from one of its states."""
    model = fmu.model
    roles = model.roles
    if not roles.extremes or not roles.clearance:
        return ""
    p = model.with_state(dict(params), [float(x) for x in state])
    if roles.tangents:  # the extremes are computed with every tangent
        p[roles.tangents] = TANGENTS_ALL
    T = model.forcing_period(p)
    try:
        fmu.setup(p)
        real, _, _ = fmu.sampler([*roles.extremes, roles.clearance])(T, max(1, periods))
    except FMUError:
        return ""
    lo, hi, b = float(np.min(real[:, 0])), float(np.max(real[:, 1])), float(real[-1, 2])
    return flank_name(hi > b, lo < -b)


@dataclass(frozen=True)
class FlanksTask:
    """The flanks one attractor touches, from one of its states (a task of the grid engine)."""

    params: dict[str, float]
    state: np.ndarray
    periods: int

    def __call__(self, fmu: GearFMU) -> str:
        """Re-simulate the attractor on ``fmu``; return the flanks (``""``: none, or not computable)."""
        return _flanks(fmu, self.params, self.state, self.periods)


def _flank_tasks(groups: list[dict[str, Any]], params: Mapping[str, float], record: int) -> list[FlanksTask | None]:
    """One re-simulation per attractor that is not unbounded (None for those)."""
    return [None if g["motion"] == "unbounded" else FlanksTask(dict(params), np.asarray(g["points"][0], dtype=float),
                                                                 max(g["period"], record)) for g in groups]


@dataclass(frozen=True)
class RowAttractorsTask:
    """The attractors at one value of a census: its runs grouped (:func:`identify`), each re-simulated for its flanks.

    A task of the grid engine: the rows of a census are grouped side by side.
    """

    points: np.ndarray
    motion: np.ndarray
    period: np.ndarray
    lambda_max: np.ndarray
    params: dict[str, float]
    record: int

    def __call__(self, fmu: GearFMU) -> str:
        """Group the runs and re-simulate each attractor on ``fmu``; return the labels, groups and flanks (JSON)."""
        labels, groups = identify(self.points, self.motion, self.period, self.lambda_max)
        flanks = [t(fmu) if t is not None else "" for t in _flank_tasks(groups, self.params, self.record)]
        return json.dumps({"labels": labels.tolist(), "flanks": flanks,
                           "groups": [{"motion": g["motion"], "period": g["period"], "lambda_max": g["lambda_max"],
                                       "count": g["count"], "points": Trace({"points": g["points"]}).to_text()}
                                      for g in groups]})


def _row_attractors(text: str) -> tuple[np.ndarray, list[dict[str, Any]], list[str]]:
    """Return what a :class:`RowAttractorsTask` found: labels, groups, flanks."""
    r = json.loads(text)
    groups = [{**{k: v for k, v in g.items() if k != "points"},
               "points": Trace.from_text(g["points"]).columns["points"]} for g in r["groups"]]
    return np.array(r["labels"], dtype=np.int64), groups, list(r["flanks"])


def _resimulate(rows: Sequence[list[FlanksTask | None]], path: Path, ex: Execution) -> list[list[str]]:
    """Run every attractor's re-simulation on the engine; return each row's flanks in order."""
    flat = [t for row in rows for t in row if t is not None]
    res = iter(run_tasks("attractors", flat, fmu=path, execution=ex, metadata={"analysis": "attractors"}))
    return [["" if t is None else next(res).text for t in row] for row in rows]


def _attractors(groups: list[dict[str, Any]], total: int, first: str, impacts: Sequence[str]) -> list[Attractor]:
    out = []
    settled = total - sum(g["count"] for g in groups if g["motion"] == TRANSIENT)
    for k, (g, flanks) in enumerate(zip(groups, impacts, strict=True)):
        share = g["count"] / settled if g["motion"] != TRANSIENT and settled else float("nan")
        out.append(Attractor(k, g["motion"], g["period"], g["points"], g["lambda_max"], flanks, g["count"] / total,
                             share, first))
    return out


# ------------------------------------------------------------------------------------------------- basins


@dataclass
class Basins:
    """Basins of attraction over a grid of initial states.

    Attributes
    ----------
    labels : ndarray of int, shape (nv, nx)
        Attractor id of each initial state (rows: the plane's second initial-state parameter, columns: its
        first).
    attractors : list of Attractor
    grid : GridResult
        The engine's result underneath: axes (v0, x0), the classify worker's fields per initial state.
    params : dict
        The other parameters.
    x, v : ndarray
        The grid axes (values of the initial-state parameters).
    metadata : dict
    """

    labels: np.ndarray
    attractors: list[Attractor]
    grid: GridResult
    params: dict[str, float]

    @property
    def x(self) -> np.ndarray:
        """The x0 axis (values of the first initial-state parameter)."""
        return self.grid.axes[1].values[:, 0]

    @property
    def v(self) -> np.ndarray:
        """The v0 axis (values of the second initial-state parameter)."""
        return self.grid.axes[0].values[:, 0]

    @property
    def unsettled(self) -> float:
        """Share of the initial states whose runs had not settled by the cap (in no attractor's share)."""
        return float(sum(a.fraction for a in self.attractors if a.motion == TRANSIENT))

    @property
    def metadata(self) -> dict[str, Any]:
        """The provenance (every parameter value, the settings, the FMU's sha256, versions)."""
        return self.grid.metadata

    def forms(self) -> tuple[GridResult, Trace]:
        """Return the persisted forms: the grid (with each start's attractor id as the field ``attractor``).

        Returns
        -------
        grid : GridResult
            :attr:`grid` with the field ``attractor`` (:attr:`labels`).
        attractors : Trace
            The attractors (:func:`attractor_trace`), with :attr:`params` in its metadata.
        """
        g = self.grid
        grid = GridResult(g.axes, {**g.fields, "attractor": self.labels}, g.message, g.metadata)
        return grid, attractor_trace([(None, a) for a in self.attractors], {"params": self.params})

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Write ``basins.npz`` (the grid), ``attractors.npz`` (the attractors) and ``attractors.csv`` into ``out``.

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
        grid, trace = self.forms()
        grid.save(d / "basins.npz", view="Basins")
        trace.save(d / "attractors.npz", view="Attractors")
        _write_attractors(d / "attractors.csv", [(None, a) for a in self.attractors])
        return d

    @classmethod
    def from_forms(cls, grid: GridResult, attractors: Trace) -> Basins:
        """Rebuild the basins from their forms (:meth:`forms`).

        Parameters
        ----------
        grid : GridResult
            The grid with the field ``attractor``.
        attractors : Trace
            The attractors.

        Returns
        -------
        Basins
            The basins.
        """
        fields = dict(grid.fields)
        labels = fields.pop("attractor")
        base = GridResult(grid.axes, fields, grid.message, grid.metadata)
        return cls(labels, [a for _, a in attractors_of(attractors)], base, dict(attractors.metadata["params"]))

    @classmethod
    def load(cls, out: str | os.PathLike[str]) -> Basins:
        """Read the basins that :meth:`save` wrote, or a gearfmu 0.1 ``basins.npz`` (its own layout).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``basins.npz``).

        Returns
        -------
        Basins
            The basins as they were saved.

        Notes
        -----
        A gearfmu 0.1 directory holds the labels, the axes and the metadata in ``basins.npz`` and the attractors
        in ``attractors.csv`` (with their first section point only): the grid comes back with the field
        ``attractor`` alone, and each attractor with that one point.
        """
        f = npz_path(out, "basins")
        if not form_of(f):
            return _legacy_basins(f)
        return cls.from_forms(GridResult.load(f), Trace.load(f.parent / "attractors.npz"))


#: The attributes of an Attractor that are one column each of its table, with their dtypes.
_COLUMNS = (("id", np.int64), ("motion", str), ("period", np.int64), ("lambda_max", float), ("impacts", str),
            ("fraction", float), ("settled_fraction", float), ("state", str))


def attractor_trace(rows: Sequence[tuple[float | None, Attractor]], metadata: Mapping[str, Any]) -> Trace:
    """Return a table of attractors as a :class:`~gearfmu.engine.trace.Trace` (one row per attractor).

    Parameters
    ----------
    rows : sequence of (float or None, Attractor)
        The parameter value each belongs to (None in a basin grid) and the attractor.
    metadata : mapping
        Recorded with the table.

    Returns
    -------
    Trace
        Columns ``value``, ``id``, ``motion``, ``period``, ``lambda_max``, ``impacts``, ``fraction``,
        ``settled_fraction``, ``state``, ``count`` and ``points`` (each attractor's section points, padded with NaN
        to the longest; ``count`` of them are its own).
    """
    attrs = [a for _, a in rows]
    d = max((a.points.shape[1] for a in attrs if np.ndim(a.points) == 2), default=0)
    points = np.full((len(attrs), max((len(a.points) for a in attrs), default=0), d), np.nan)
    for i, a in enumerate(attrs):
        points[i, :len(a.points)] = a.points
    columns = {"value": np.array([np.nan if v is None else v for v, _ in rows], dtype=float)}
    columns.update({name: np.array([getattr(a, name) for a in attrs], dtype=dtype) for name, dtype in _COLUMNS})
    columns.update(count=np.array([len(a.points) for a in attrs], dtype=np.int64), points=points)
    return Trace(columns, dict(metadata))


def attractors_of(trace: Trace) -> list[tuple[float | None, Attractor]]:
    """Return the attractors of a table written by :func:`attractor_trace`.

    Parameters
    ----------
    trace : Trace
        The table.

    Returns
    -------
    list of (float or None, Attractor)
        The parameter value of each (None where the table has none) and the attractor.
    """
    c = trace.columns
    out = []
    for i in range(len(trace)):
        value = float(c["value"][i])
        a = Attractor(int(c["id"][i]), str(c["motion"][i]), int(c["period"][i]), c["points"][i, :int(c["count"][i])],
                      float(c["lambda_max"][i]), str(c["impacts"][i]), float(c["fraction"][i]),
                      float(c["settled_fraction"][i]), str(c["state"][i]))
        out.append((None if np.isnan(value) else value, a))
    return out


def _csv_attractors(path: Path, meta: Mapping[str, Any]) -> list[tuple[float | None, Attractor]]:
    """Return the attractors of a gearfmu 0.1 ``attractors.csv`` (their first section point only).

    The state's name comes from the result's model record (none where it has none).
    """
    import csv

    def num(text: str) -> float:
        return float(text) if text else float("nan")

    first = (meta.get("model", {}).get("state") or [""])[0]
    out = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            pts = (np.array([[num(r["section_x"]), num(r["section_v"])]]) if r["section_x"] else np.zeros((0, 2)))
            a = Attractor(int(r["id"]), r["motion"], int(r["period"]), pts, num(r["lambda_max"]), r["impacts"],
                          num(r["fraction"]), num(r["settled_fraction"]), first)
            out.append((num(r["value"]) if r["value"] else None, a))
    return out


def _legacy_basins(f: Path) -> Basins:
    """Return the basins of a gearfmu 0.1 directory (``basins.npz`` and ``attractors.csv``)."""
    with np.load(f, allow_pickle=False) as z:
        labels, xs, vs = z["labels"], z["x_axis"], z["v_axis"]
        meta = json.loads(str(z["metadata"]))
    fixed = dict(meta.get("parameters") or {})
    initial = load_model(meta["model"]["name"]).roles.initial_state if "model" in meta else (MESH.x0, MESH.v0)
    px, pv = [n for n in initial if n not in fixed][:2]
    grid = GridResult((Axis.of(pv, vs), Axis.of(px, xs)), {}, np.full(labels.shape, "", dtype=str), meta)
    return Basins(labels, [a for _, a in _csv_attractors(f.parent / "attractors.csv", meta)], grid, fixed)


def _write_attractors(path: Path, rows: Sequence[tuple[float | None, Attractor]]) -> None:
    import csv

    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["value", "id", "motion", "period", "fraction", "impacts", "lambda_max", "section_x", "section_v",
                    "settled_fraction"])
        for value, a in rows:
            x, v = (csv_number(a.points[0, 0]), csv_number(a.points[0, 1])) if len(a.points) else ("", "")
            w.writerow([csv_number(value), a.id, a.motion, a.period, csv_number(a.fraction), a.impacts,
                        csv_number(a.lambda_max), x, v, csv_number(a.settled_fraction)])


def _initial_states(x: tuple[float, float], v: tuple[float, float], num: int | tuple[int, int], record: int,
                    allow_large: bool) -> tuple[np.ndarray, np.ndarray]:
    """Return the grid of initial x0 and v0 values, refusing an empty range or a grid over the memory budget."""
    nx, nv = (num, num) if isinstance(num, int | np.integer) else num
    if int(nx) < 1 or int(nv) < 1:
        raise ValueError(f"num = {num} is invalid: a basin grid needs at least 1 x 1 points")
    for option, (lo, hi) in (("--x", x), ("--v", v)):
        if not lo < hi:
            raise ValueError(f"{option} {lo:g} {hi:g} is an empty range: give LO < HI")
    check_result_size(grid_bytes(int(nx) * int(nv), record), f"a basin grid of {nx} x {nv} initial states",
                      allow_large)
    return rounded_grid(x[0], x[1], int(nx)), rounded_grid(v[0], v[1], int(nv))


#: Transient and record of a basin grid unless ``settings`` or options say otherwise (shorter than a sweep's:
#: a basin grid has many more points).
BASINS_TRANSIENT, BASINS_RECORD = 500, 64


def basins(params: Mapping[str, float] | None = None, *, x: tuple[float, float] = (-1.5, 1.5),
           v: tuple[float, float] = (-1.5, 1.5), num: int | tuple[int, int] = (100, 100),
           plane: tuple[str, str] | None = None, fmu: FMULike = None, settings: Settings | None = None,
           execution: Execution | None = None, **options: Any) -> Basins:
    """Run a grid of initial states to their attractors and identify the attractors across the grid.

    The grid is a plane through the initial state: two of the model's initial-state parameters vary, the others
    keep their values from ``params`` (or their start values).

    Parameters
    ----------
    params : mapping, optional
        The model's parameters (the others keep their start values).
    x, v : (float, float)
        Ranges of the plane's first (columns) and second (rows) initial-state parameter; for SpurGearMesh x0 and
        v0.
    num : int or (int, int)
        Grid points (nx, nv).
    plane : (str, str), optional
        The two initial-state parameters the grid spans (default: the model's first two, e.g. ``("q1_0",
        "p1_0")``; ``("q1_0", "q2_0")`` for a slice through two displacements).
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh; resolved by :func:`gearfmu.fmi.fmu.fmu_file`).
    settings : Settings, optional
        Transient, record and classification settings (default: transient 500, record 64).
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress, force, allow_large (as for :func:`gearfmu.sweep`).
    **options
        Any field of Settings or Execution by name (``transient=``, ``jobs=``, ``out=`` ...).

    Returns
    -------
    Basins
        With ``out``: also ``out/basins.npz`` and ``out/attractors.csv``.
    """
    if settings is None:
        settings = Settings(transient=BASINS_TRANSIENT, record=BASINS_RECORD)
    st, ex = split_options(settings, execution, options)
    xs, vs = _initial_states(x, v, num, st.record, ex.allow_large)
    path = fmu_file(fmu)
    model = load_model(path)
    model.require("state", "frequency", "initial_state")
    full = model.resolve(params)
    px, pv = _plane(model.roles.initial_state, plane)
    for name in (px, pv):
        if name in (params or {}):
            raise ValueError(f"{name} is swept and also fixed ({name} = {full[name]:g}, e.g. by --set): the basin "
                             "grid sets the initial state; drop it")
    fixed = {k: val for k, val in full.items() if k not in (px, pv)}
    metadata = {"analysis": "basins", "parameters": fixed, "x_range": [float(x[0]), float(x[1]), len(xs)],
                "v_range": [float(v[0]), float(v[1]), len(vs)], "settings": st.as_dict()}
    with staged(ex, "basins") as ex, kept(ex) as ex:
        res = run_grid(Grid((Axis.of(pv, vs), Axis.of(px, xs))), Classify(points=True), fixed, fmu=path,
                       settings=st, execution=ex, metadata=metadata, config={})
        if ex.out is not None:  # a run directory holds computed values only (the old run is kept otherwise)
            require_values(res.fields["motion"], res.message, "basin grid")
        pts = _section_points(res, model.roles.state)
        labels, groups = identify(pts.reshape(-1, *pts.shape[2:]), res.fields["motion"].ravel(),
                                  res.fields["period"].ravel(), res.fields["exponents"][..., 0].ravel())
        flanks = _resimulate([_flank_tasks(groups, fixed, st.record)], path, ex)[0]
        attractors = _attractors(groups, labels.size, model.roles.state[0], flanks)
        result = Basins(labels.reshape(len(vs), len(xs)), attractors, res, fixed)
        if ex.out is not None:
            result.save(ex.out)
    return result


def _plane(initial: tuple[str, ...], plane: tuple[str, str] | None) -> tuple[str, str]:
    """Return the two initial-state parameters a basin grid spans (refusing anything else)."""
    if plane is None:
        if len(initial) < 2:
            raise ValueError(f"a basin grid spans two initial-state parameters; the model has {len(initial)}")
        return initial[0], initial[1]
    names = tuple(plane)
    if len(names) != 2 or names[0] == names[1] or not set(names) <= set(initial):
        raise ValueError(f"plane = {names!r}: name two different initial-state parameters of the model "
                         f"({', '.join(initial)})")
    return names[0], names[1]


def _section_points(res: GridResult, state: tuple[str, ...]) -> np.ndarray:
    """Return the section points of every grid point, shape (grid shape, record, d)."""
    return np.stack([res.fields[section_field(n)] for n in state], axis=-1)


# ------------------------------------------------------------------------------------------------- census


@dataclass
class Census:
    """The attractors found at every value of a parameter.

    Attributes
    ----------
    param : str
    values : ndarray, shape (n,)
    attractors : list of list of Attractor
        Per value, its distinct attractors (ids are global: the same id at neighbouring values is the same
        attractor continued, matched by type and nearest section points).
    labels : ndarray of int, shape (n, S)
        The (global) attractor id reached from each start.
    sweep : SweepResult
        The multi-start sweep underneath (section points of every start).
    """

    param: str
    values: np.ndarray
    attractors: list[list[Attractor]]
    labels: np.ndarray
    sweep: SweepResult

    @property
    def unsettled(self) -> np.ndarray:
        """Per value, the share of starts whose runs had not settled by the cap (in no attractor's share)."""
        return np.array([sum(a.fraction for a in row if a.motion == TRANSIENT) for row in self.attractors])

    def forms(self) -> tuple[GridResult, Trace]:
        """Return the persisted forms: the sweep's grid with each start's attractor id, and the attractors.

        Returns
        -------
        grid : GridResult
            The sweep's grid with the field ``attractor`` (:attr:`labels`, in the grid's (starts, values) order).
        attractors : Trace
            The attractors of every value (:func:`attractor_trace`; the column ``row`` is the value's index).
        """
        g = self.sweep.grid
        grid = GridResult(g.axes, {**g.fields, "attractor": np.swapaxes(self.labels, 0, 1)}, g.message, g.metadata)
        rows = [(float(val), a) for val, row in zip(self.values, self.attractors, strict=True) for a in row]
        trace = attractor_trace(rows, {"param": self.param})
        trace.columns["row"] = np.array([i for i, row in enumerate(self.attractors) for _ in row], dtype=np.int64)
        return grid, trace

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Write ``census.npz`` (the grid), ``attractors.npz`` (the attractors) and ``attractors.csv``.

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
        grid, trace = self.forms()
        grid.save(d / "census.npz", view="Census")
        trace.save(d / "attractors.npz", view="Attractors")
        _write_attractors(d / "attractors.csv",
                          [(float(val), a) for val, row in zip(self.values, self.attractors, strict=True) for a in row])
        return d

    @classmethod
    def from_forms(cls, grid: GridResult, attractors: Trace) -> Census:
        """Rebuild the census from its forms (:meth:`forms`).

        Parameters
        ----------
        grid : GridResult
            The sweep's grid with the field ``attractor``.
        attractors : Trace
            The attractors, with the column ``row``.

        Returns
        -------
        Census
            The census.
        """
        fields = dict(grid.fields)
        labels = np.swapaxes(fields.pop("attractor"), 0, 1)
        sw = SweepResult(GridResult(grid.axes, fields, grid.message, grid.metadata))
        rows: list[list[Attractor]] = [[] for _ in sw.values]
        for i, (_, a) in zip(attractors.columns["row"], attractors_of(attractors), strict=True):
            rows[int(i)].append(a)
        return cls(sw.param, sw.values, rows, labels, sw)

    @classmethod
    def load(cls, out: str | os.PathLike[str]) -> Census:
        """Read the census that :meth:`save` wrote, or a gearfmu 0.1 census directory (its own layout).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``census.npz``).

        Returns
        -------
        Census
            The census as it was saved.

        Notes
        -----
        A gearfmu 0.1 directory holds the labels in ``census.npz``, the sweep in ``sweep.npz`` and the attractors
        in ``attractors.csv`` (with their first section point only): each attractor comes back with that one point.
        """
        f = npz_path(out, "census")
        if not form_of(f):
            return _legacy_census(f)
        return cls.from_forms(GridResult.load(f), Trace.load(f.parent / "attractors.npz"))


def _legacy_census(f: Path) -> Census:
    """Return the census of a gearfmu 0.1 directory (``census.npz``, ``sweep.npz`` and ``attractors.csv``)."""
    with np.load(f, allow_pickle=False) as z:
        labels, values = z["labels"], z["values"]
    sw = SweepResult.load(f.parent / "sweep.npz")
    rows: list[list[Attractor]] = [[] for _ in values]
    for value, a in _csv_attractors(f.parent / "attractors.csv", sw.metadata):
        rows[int(np.argmin(np.abs(values - float(value or 0.0))))].append(a)
    return Census(sw.param, values, rows, labels, sw)


def _match(prev: list[Attractor], cur: list[dict[str, Any]], next_id: int) -> tuple[list[int], int]:
    """Global ids for the groups at this value: the previous value's attractor of the same kind nearest to it.

    Near is the least Euclidean distance between their section points over every state variable.
    """
    ids = []
    used: set[int] = set()
    for g in cur:
        best, dist = None, np.inf
        for a in prev:
            if a.id in used or a.motion != g["motion"] or a.period != g["period"] or not len(a.points):
                continue
            pts = np.asarray(g["points"])
            dd = float(np.min(np.linalg.norm(a.points[:, None, :] - pts[None, :, :], axis=-1))) if len(pts) else 0.0
            if dd < dist:
                best, dist = a.id, dd
        if best is None:
            best, next_id = next_id, next_id + 1
        used.add(best)
        ids.append(best)
    return ids, next_id


def census(param: str, values: Sequence[float], params: Mapping[str, float] | None = None,
           starts: int | Sequence[Sequence[float]] = 16, *, fmu: FMULike = None,
           settings: Settings | None = None, execution: Execution | None = None, **options: Any) -> Census:
    """Find the distinct attractors at every value of ``param`` reached from ``starts``, with basin fractions.

    Parameters
    ----------
    param : str
        The parameter.
    values : sequence of float
        Its values.
    params : mapping, optional
        The other parameters.
    starts : int or sequence of (x0, v0)
        Initial states: a number (:func:`gearfmu.analysis.grids.sweep.default_starts`) or a list.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh), as for :func:`gearfmu.sweep`.
    settings : Settings, optional
        Transient, record and classification settings.
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress, force, allow_large.
    **options
        Any field of Settings or Execution by name (``transient=``, ``jobs=``, ``out=`` ...).

    Returns
    -------
    Census
        With ``out``: also ``out/census.npz`` and ``out/attractors.csv`` (and the sweep's files).
    """
    st, ex = split_options(settings, execution, dict(options))
    with staged(ex, "census") as ex, kept(ex) as ex:
        return _census(param, values, params, starts, fmu, st, ex)


def _census(param: str, values: Sequence[float], params: Mapping[str, float] | None, starts: int | Sequence[Any],
            fmu: FMULike, st: Settings, ex: Execution) -> Census:
    res = sweep(param, values, params, starts=starts, fmu=fmu, settings=st, execution=ex)
    n, S = res.motion.shape
    path = fmu_file(fmu)
    section = res.section()
    rows: list[list[Attractor]] = []
    labels = np.zeros((n, S), dtype=np.int64)
    next_id = 0
    prev: list[Attractor] = []
    base = res.metadata.get("parameters") or {}
    tasks = [RowAttractorsTask(section[i], res.motion[i], res.period[i], res.lambda_max[i],
                               {**base, param: float(res.values[i])}, st.record) for i in range(n)]
    done = run_tasks("attractors", tasks, fmu=path, execution=ex, metadata={"analysis": "attractors"})
    first = load_model(path).roles.state[0]
    for i, r in enumerate(done):
        if not r.ok:
            raise FMUError(f"the attractors at {param} = {res.values[i]:g} could not be re-simulated: {r.message}")
        lab, groups, flanks = _row_attractors(r.text)
        attrs = _attractors(groups, S, first, flanks)
        ids, next_id = _match(prev, groups, next_id)
        for a, gid in zip(attrs, ids, strict=True):
            a.id = gid
        labels[i] = [ids[k] for k in lab]
        rows.append(attrs)
        prev = attrs
    result = Census(param, res.values, rows, labels, res)
    if ex.out is not None:
        result.save(ex.out)
    return result
