"""The grid engine: one worker run at every point of a product of axes, on all local cores or a Dask cluster.

A :class:`Grid` is a product of :class:`Axis` objects, each setting one model parameter (``s``), or several
at once (the components of an initial state, ``(x0, v0)``): (s), (dT, s), (x0) x (v0) at a fixed s, the
starts x (s) of a census. :func:`run_grid` cuts the grid into :class:`Chunk` objects (consecutive points
along the last axis), runs them on the executor that the :class:`~gearfmu.engine.execution.Execution` names
(serial, a process pool, Dask), streams every finished chunk to ``out/chunks`` (so an interrupted run
resumes with ``resume=True`` without recomputing finished chunks), shows progress, records the points the
FMU refuses as invalid with its message, and assembles one :class:`GridResult`: named axes, per-point
fields, messages, metadata.

The engine knows no analysis. A worker (:class:`Worker`) is a small object: the fields it returns per point
(:class:`Field`), the parameter values it needs (``options``: e.g. only the tangent vectors it reads), and
the call that runs one point on an FMU instance. Results do not depend on the executor: every point starts
from a fresh reset, or, along a ``follow`` grid, from the exact final state of the point before it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..files import save_npz
from ..fmi.fmu import FMUError, FMULike, GearFMU, fmu_file, load_model
from ..fmi.model import Model
from ..fmi.validation import check_values
from ..version import __version__
from .execution import Execution, make_executor, task_result, worker_fmu
from .rundir import command_of, staged
from .store import ChunkStore
from .trace import FORM_KEY, VIEW_KEY

__all__ = ["GRID_FORM", "Axis", "Chunk", "Field", "Grid", "GridResult", "Worker", "chunk_size", "is_grid_file",
           "model_record", "run_chunk", "run_grid", "versions"]

CHUNK = 8  # fewest points per chunk
#: The persisted form of a :class:`GridResult` (the ``form`` entry of its ``.npz``).
GRID_FORM = "gearfmu.GridResult/1"


def is_grid_file(names: Sequence[str]) -> bool:
    """Return whether the entries of an ``.npz`` are a :class:`GridResult`'s (any version of the form).

    Parameters
    ----------
    names : sequence of str
        The file's entries (``np.load(...).files``).

    Returns
    -------
    bool
        True where it has axes, fields and messages as :meth:`GridResult.save` writes them.
    """
    return "axis0_names" in names and "message" in names


def chunk_size(n: int) -> int:
    """Return the points per chunk for a grid of n points: n/32, within [8, 64].

    A chunk must be long enough that a worker's per-task cost (pickling, scheduling) stays small beside
    its integration (~1.3 ms per point at the benchmark's settings), and short enough to balance the
    workers and to keep a resumed run's lost work small. It depends on n only (never on jobs), so a
    resumed run finds the same chunks.

    Parameters
    ----------
    n : int
        Points of the grid.

    Returns
    -------
    int
        Points per chunk.
    """
    return int(min(64, max(CHUNK, n // 32)))


def versions() -> dict[str, str]:
    """Return the versions a result records (gearfmu, fmpy).

    Returns
    -------
    dict
        Package → version.
    """
    import fmpy


    return {"gearfmu": __version__, "fmpy": getattr(fmpy, "__version__", "?")}


# ------------------------------------------------------------------------------------------------ grids


@dataclass(frozen=True)
class Axis:
    """One axis of a grid: ``n`` points, each setting the variables ``names``.

    Attributes
    ----------
    names : tuple of str
        Parameters (or inputs, or initial-state parameters) the axis sets.
    values : ndarray, shape (n, len(names))
        Their values at each point.
    """

    names: tuple[str, ...]
    values: np.ndarray

    def __post_init__(self) -> None:
        vals = np.asarray(self.values, dtype=float).reshape(-1, len(self.names))
        if len(vals) == 0 or not np.all(np.isfinite(vals)):
            raise ValueError(f"axis {', '.join(self.names)}: its values must be a non-empty set of finite numbers")
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "values", vals)

    @classmethod
    def of(cls, name: str, values: Iterable[float]) -> Axis:
        """Return an axis over one variable.

        Parameters
        ----------
        name : str
            The variable the axis sets.
        values : iterable of float
            Its values, in run order.

        Returns
        -------
        Axis
            An axis of one column.
        """
        return cls((name,), np.asarray(list(values), dtype=float).reshape(-1, 1))

    def __len__(self) -> int:
        return len(self.values)



@dataclass(frozen=True)
class Grid:
    """A product of axes; the last one varies fastest (and is the one a ``follow`` grid follows along).

    Attributes
    ----------
    axes : tuple of Axis
    follow : bool
        Along the last axis, start each point from the final state of the point before it (continuation);
        otherwise every point starts from the initial state its parameters set.
    """

    axes: tuple[Axis, ...]
    follow: bool = False

    def __post_init__(self) -> None:
        names = [n for a in self.axes for n in a.names]
        if not self.axes:
            raise ValueError("a grid needs at least one axis")
        if len(set(names)) != len(names):
            raise ValueError(f"a grid sets each variable once; got {', '.join(names)}")
        object.__setattr__(self, "axes", tuple(self.axes))

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape (one length per axis)."""
        return tuple(len(a) for a in self.axes)

    @property
    def names(self) -> tuple[str, ...]:
        """Every variable the grid sets."""
        return tuple(n for a in self.axes for n in a.names)

    @property
    def size(self) -> int:
        """The number of grid points."""
        return int(np.prod(self.shape))


@dataclass(frozen=True)
class Field:
    """A per-point result of a worker: its shape at one point, its dtype, and its value where none was computed.

    Parameters
    ----------
    shape : tuple of int
        The shape at one point.
    dtype : str
        NumPy dtype.
    fill : object
        The value where none was computed.
    """

    shape: tuple[int, ...] = ()
    dtype: str = "f8"
    fill: Any = float("nan")

    def empty(self, lead: tuple[int, ...]) -> np.ndarray:
        """Return the field's array over points of shape ``lead``, filled with ``fill``.

        A text field of dtype ``"U"`` (no width: a record a worker hands back, e.g. :meth:`Trace.to_text`)
        is held as objects until :meth:`final` sizes it to its longest value.

        Parameters
        ----------
        lead : tuple of int
            The shape of the points (a chunk's length, or the grid's shape).

        Returns
        -------
        ndarray
            Shape ``(*lead, *shape)``.
        """
        if self.dtype == "U":
            out = np.empty((*lead, *self.shape), dtype=object)
            out.fill(str(self.fill))
            return out
        return np.full((*lead, *self.shape), self.fill, dtype=self.dtype)

    def final(self, array: np.ndarray) -> np.ndarray:
        """Return the array as stored: a text field as unicode as wide as its longest value.

        Parameters
        ----------
        array : ndarray
            The array :meth:`empty` gave, filled.

        Returns
        -------
        ndarray
            The same values (a text field's as ``<U<width>``).
        """
        return np.array(array.tolist(), dtype=str).reshape(array.shape) if self.dtype == "U" else array


class Worker(Protocol):
    """What the engine runs at each grid point (a picklable object: it travels to the worker processes).

    Optional: ``own`` (names of axes the worker reads itself, not model variables: an index into its tasks,
    :mod:`gearfmu.analysis.grids.tasks`), ``points_per_chunk`` (instead of :func:`chunk_size`, for points that are
    long pieces of work) and ``chunk_settings(settings, values)`` (the part of the settings one chunk's points
    need: a chunk then carries only its own tasks to its worker).

    Parameters
    ----------
    *args, **kwargs
        A protocol: not instantiated itself.
    """

    def fields(self, model: Model, settings: Any) -> dict[str, Field]:
        """Return the fields it returns per point.

        Parameters
        ----------
        model : Model
            The model the grid runs.
        settings : object
            The analysis's settings.

        Returns
        -------
        dict
            Field name → :class:`Field`.
        """

    def options(self, model: Model) -> dict[str, float]:
        """Return the parameter values it needs (e.g. only the tangent vectors it reads); recorded in the metadata.

        Parameters
        ----------
        model : Model
            The model the grid runs.

        Returns
        -------
        dict
            Parameter name → value.
        """

    def __call__(self, fmu: GearFMU, params: dict[str, float], settings: Any
                 ) -> tuple[Mapping[str, Any], Sequence[float] | None]:
        """Run one point: return its fields and its final state.

        The final state is what a ``follow`` grid starts the next point from (None where there is none, e.g.
        unbounded motion). An :class:`~gearfmu.fmi.fmu.FMUError` makes the point invalid (its message is kept)
        and the grid goes on.
        """


@dataclass
class GridResult:
    """What a worker computed over a grid, as plain arrays.

    Attributes
    ----------
    axes : tuple of Axis
    fields : dict of ndarray
        Each field of the worker, shape ``grid shape + field shape``.
    message : ndarray of str, grid shape
        Why a point is invalid (the FMU's message); empty for the valid points.
    metadata : dict
        The provenance (also in ``run.json``): every parameter value, the settings, the FMU's sha256, versions.
    """

    axes: tuple[Axis, ...]
    fields: dict[str, np.ndarray]
    message: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)

    @property
    def shape(self) -> tuple[int, ...]:
        """The grid's shape (one length per axis)."""
        return tuple(len(a) for a in self.axes)

    @property
    def valid(self) -> np.ndarray:
        """True where the point ran (grid shape)."""
        return self.message == ""

    def invalid(self) -> tuple[int, str]:
        """Return how many points are invalid, and the first one's message.

        Returns
        -------
        count : int
            Points the FMU refused.
        message : str
            The first refused point's message (``""`` if none).
        """
        bad = np.flatnonzero(~self.valid.ravel())
        return len(bad), (str(self.message.ravel()[bad[0]]) if len(bad) else "")

    def save(self, path: str | os.PathLike[str], view: str = "") -> Path:
        """Write a deterministic ``.npz`` (same content, same bytes).

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file to write (replaced atomically).
        view : str
            The name of the view the grid holds (read back by :func:`gearfmu.engine.trace.view_of`).

        Returns
        -------
        Path
            The file.
        """
        arrays: dict[str, np.ndarray] = {}
        for i, a in enumerate(self.axes):
            arrays[f"axis{i}_names"] = np.array(a.names)
            arrays[f"axis{i}_values"] = a.values
        arrays.update({f"field_{k}": v for k, v in self.fields.items()})
        arrays["message"] = self.message
        arrays["metadata"] = np.array(json.dumps(self.metadata, sort_keys=True))
        arrays[FORM_KEY] = np.array(GRID_FORM)
        if view:
            arrays[VIEW_KEY] = np.array(view)
        return save_npz(path, arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> GridResult:
        """Read a file written by :meth:`save`.

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file.

        Returns
        -------
        GridResult
            The result as it was saved.
        """
        with np.load(path, allow_pickle=False) as z:
            if not is_grid_file(z.files):
                raise ValueError(f"{path} is not a GridResult file (no axis0_names): an earlier layout, read by "
                                 "the view that wrote it (SweepResult.load, MapResult.load)")
            n = sum(1 for k in z.files if k.endswith("_names"))
            axes = tuple(Axis(tuple(str(s) for s in z[f"axis{i}_names"]), z[f"axis{i}_values"]) for i in range(n))
            fields = {k[len("field_"):]: z[k] for k in z.files if k.startswith("field_")}
            return cls(axes, fields, z["message"], json.loads(str(z["metadata"])))


# ------------------------------------------------------------------------------------------------ chunks


@dataclass(frozen=True)
class Chunk:
    """One unit of work: consecutive points along the last axis, everything else fixed.

    Attributes
    ----------
    index : int
        Position in the run (the chunk file's number).
    names : tuple of str
        The variables the last axis sets.
    values : tuple of tuple of float
        Their values, point by point, in order.
    params : dict
        Every other parameter and input (the leading axes' values and the initial state included).
    worker : Worker
    settings : object
        Handed to the worker.
    fields : dict of Field
        What the worker returns (for the arrays of invalid points).
    follow : bool
        Start each point from the final state of the previous one.
    after : int, optional
        Index of the chunk whose final state this one starts from (a follow chain).
    state : tuple of float, optional
        The state the first point starts from (a follow chain; None: the initial state of ``params``).
    slot : tuple of int
        The indices of the leading axes, then the position of the first point along the last axis.
    """

    index: int
    names: tuple[str, ...]
    values: tuple[tuple[float, ...], ...]
    params: Mapping[str, float]
    worker: Any
    settings: Any
    fields: Mapping[str, Field]
    follow: bool = False
    after: int | None = None
    state: tuple[float, ...] | None = None
    slot: tuple[int, ...] = ()


def run_chunk(fmu: str | bytes, chunk: Chunk) -> dict[str, np.ndarray]:
    """Run one chunk (a worker task): its fields point by point, ``message`` and the ``final`` state.

    Parameters
    ----------
    fmu : str or bytes
        The FMU's path, or its bytes.
    chunk : Chunk
        The points, the worker and the settings.

    Returns
    -------
    dict
        Field name → array over the chunk's points, with ``message`` and ``final``.
    """
    g = worker_fmu(fmu)
    n = len(chunk.values)
    out = {k: f.empty((n,)) for k, f in chunk.fields.items()}
    messages = [""] * n
    state = chunk.state
    for i, vals in enumerate(chunk.values):
        params = g.model.with_state(dict(chunk.params), state)
        params.update(zip(chunk.names, vals, strict=True))  # the axis value wins (an axis may set the state)
        try:
            values, final = chunk.worker(g, params, chunk.settings)
        except FMUError as exc:  # this point only (e.g. thermal interference): recorded, the rest runs
            messages[i] = (exc.messages[-1] if exc.messages else str(exc)) or "refused by the FMU"
            continue
        for k, v in values.items():
            out[k][i] = v
        if chunk.follow and final is not None:
            state = tuple(float(x) for x in final)
    out = {k: chunk.fields[k].final(v) for k, v in out.items()}
    out["message"] = np.array(messages, dtype=str)
    out["final"] = np.array(state if state is not None else (), dtype=float)
    return out


def _chunks(grid: Grid, worker: Any, params: dict[str, float], initial: tuple[str, ...], settings: Any,
            fields: Mapping[str, Field]) -> list[Chunk]:
    *lead, last = grid.axes
    size = min(len(last), int(getattr(worker, "points_per_chunk", 0) or chunk_size(grid.size)))
    chunks: list[Chunk] = []
    for slot in np.ndindex(*(len(a) for a in lead)):
        fixed = dict(params)
        for a, i in zip(lead, slot, strict=True):
            fixed.update(zip(a.names, a.values[i].tolist(), strict=True))
        first = None
        if grid.follow:  # the chain starts from the initial state of this row's parameters
            first = tuple(float(fixed[n]) for n in initial)
        prev = None
        for c0 in range(0, len(last), size):
            vals = tuple(tuple(v) for v in last.values[c0:c0 + size].tolist())
            own = worker.chunk_settings(settings, vals) if hasattr(worker, "chunk_settings") else settings
            chunks.append(Chunk(len(chunks), last.names, vals, fixed, worker, own, fields, grid.follow,
                                prev if grid.follow else None, first if prev is None else None,
                                (*slot, c0)))
            prev = len(chunks) - 1
    return chunks


@dataclass
class _Schedule:
    """Which chunks are done, waiting or in flight."""

    chunks: Sequence[Chunk]
    results: list[dict[str, np.ndarray] | None]
    pending: dict[Any, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.waiting = [c.index for c in self.chunks if self.results[c.index] is None]

    def ready(self, limit: int) -> list[Chunk]:
        """Return up to ``limit`` waiting chunks whose follow predecessor has finished."""
        out = [self.chunks[i] for i in self.waiting
               if self.chunks[i].after is None or self.results[self.chunks[i].after] is not None]
        return out[: max(0, limit)]

    def start_of(self, chunk: Chunk) -> Chunk:
        """Return the chunk with its start state taken from its predecessor's final state."""
        if chunk.after is None:
            return chunk
        prev = self.results[chunk.after]
        assert prev is not None
        return dataclasses.replace(chunk, state=tuple(float(s) for s in prev["final"]), after=None)


#: How often a chunk lost with a Dask worker is submitted again before the run fails (WorkerLost).
MAX_RETRIES = 3


def run_chunks(chunks: Sequence[Chunk], fmu: Path, execution: Execution, store: ChunkStore | None,
               desc: str) -> list[dict[str, np.ndarray]]:
    """Run ``chunks`` (``chunks[i].index == i``) and return their results in order.

    Finished chunks found in ``store`` are not recomputed; every chunk that finishes is saved there at once. On a
    Dask cluster a chunk cancelled with a worker that died is submitted again (at most ``MAX_RETRIES`` times).
    """
    from tqdm.auto import tqdm

    results = [None if store is None else _stored(store, c) for c in chunks]
    sched = _Schedule(chunks, results)
    total = sum(len(c.values) for c in chunks)
    done = total - sum(len(chunks[i].values) for i in sched.waiting)
    held = execution.executor  # kept open by the analysis for all its grids (execution.kept)
    ex = held if held is not None else make_executor(execution.jobs, execution.scheduler, len(sched.waiting))
    bar = tqdm(total=total, initial=done, disable=None if execution.progress is None else not execution.progress,
               unit="value", desc=desc, dynamic_ncols=True)
    finished = False
    retries: dict[int, int] = {}
    try:
        fmu_arg = ex.fmu_arg(fmu)
        while sched.waiting or sched.pending:
            _submit_ready(ex, sched, fmu_arg)
            if not sched.pending:
                raise RuntimeError("grid: a chunk waits on a chunk that never ran")
            f = ex.wait_any(list(sched.pending))
            i = sched.pending.pop(f)
            again = _resubmitted(ex, f, i, retries, sched, chunks, fmu)
            if again is not None:
                fmu_arg = again  # the FMU scattered afresh: the old copy may have gone with the worker
                continue
            results[i] = task_result(f, store)
            if store is not None:
                store.save(i, results[i], chunks[i].values)  # type: ignore[arg-type]
            bar.update(len(chunks[i].values))
        finished = True
    finally:
        bar.close()
        _close(ex, sched, own=held is None, finished=finished)
    return [r for r in results if r is not None]


def _close(ex: Any, sched: _Schedule, own: bool, finished: bool) -> None:
    """Cancel what is still in flight; shut the executor down unless an analysis keeps it (``own`` False)."""
    for f in sched.pending:
        f.cancel()
    if own:
        ex.shutdown(wait=finished)


def _submit_ready(ex: Any, sched: _Schedule, fmu_arg: Any) -> None:
    """Submit the chunks that can start, as many as the executor keeps in flight."""
    for chunk in sched.ready(ex.capacity - len(sched.pending)):
        sched.pending[ex.submit(run_chunk, fmu_arg, sched.start_of(chunk))] = chunk.index
        sched.waiting.remove(chunk.index)


def _resubmitted(ex: Any, f: Any, i: int, retries: dict[int, int], sched: _Schedule, chunks: Sequence[Chunk],
                 fmu: Path) -> Any:
    """Submit chunk i again if its task was lost with a Dask worker and has retries left.

    Returns the FMU argument it used (scattered afresh), or None where the task was not lost.
    """
    if not ex.lost(f) or retries.get(i, 0) >= MAX_RETRIES:
        return None
    retries[i] = retries.get(i, 0) + 1
    fmu_arg = ex.fmu_arg(fmu)
    sched.pending[ex.submit(run_chunk, fmu_arg, sched.start_of(chunks[i]))] = i
    return fmu_arg


def _stored(store: ChunkStore, chunk: Chunk) -> dict[str, np.ndarray] | None:
    """Return the stored result of ``chunk`` if a usable one exists (else None: it is recomputed)."""
    arrays = store.load(chunk.index, chunk.values)
    if arrays is None:
        return None
    n = len(chunk.values)
    names = (*chunk.fields, "message")
    if any(k not in arrays for k in (*names, "final")):
        return store.reject(chunk.index, "incomplete (arrays missing)")
    if any(len(arrays[k]) != n or arrays[k].shape[1:] != tuple(chunk.fields[k].shape)
           for k in chunk.fields) or len(arrays["message"]) != n:
        return store.reject(chunk.index, f"inconsistent (arrays not of its {n} values)")
    return {k: arrays[k] for k in (*names, "final")}


# ------------------------------------------------------------------------------------------------ the run


def preflight(fmu: Path, params: Mapping[str, float], grid: Grid, skip: Iterable[str] = ()) -> None:
    """Check every value of a run (fixed or on an axis) before anything is written.

    The checks are :func:`gearfmu.fmi.validation.check_values`.

    Combinations (thermal interference) are not checked here: such a point is recorded as invalid and the
    run goes on.
    """
    span = {name: (float(v), float(v)) for name, v in params.items()}
    skip = set(skip)  # the axes a worker reads itself (not the model's variables)
    for a in grid.axes:
        for j, name in enumerate(a.names):
            if name in skip:
                continue
            col = a.values[:, j]
            span[name] = (float(np.min(col)), float(np.max(col)))
    check_values(span, fmu)


def run_grid(grid: Grid, worker: Any, params: Mapping[str, float] | None = None, *, fmu: FMULike = None,
             settings: Any = None, execution: Execution | None = None, metadata: Mapping[str, Any] | None = None,
             config: Mapping[str, Any] | None = None, part: str = "") -> GridResult:
    """Run ``worker`` at every point of ``grid``.

    Parameters
    ----------
    grid : Grid
        The axes (a product; the last one varies fastest).
    worker : Worker
        What runs at each point.
    params : mapping, optional
        The other parameters (start values for the rest); an axis variable may not be one of them.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh; :func:`gearfmu.fmi.fmu.fmu_file`).
    settings : object
        Handed to the worker (the analyses' :class:`gearfmu.analysis.settings.Settings`).
    execution : Execution, optional
        Jobs, scheduler, out, resume, force, progress.
    metadata : mapping, optional
        The analysis's provenance; the engine adds the FMU's sha256, the versions and the worker's options.
    config : mapping, optional
        What ``run.json`` records beside the metadata, so that a resumed run is recognised and a changed one
        named (default: every axis's names and values).
    part : str
        Run as one phase of an analysis that has set up ``execution.out`` itself (a run of several grids, e.g.
        the regimes' orbit grid, seed lines and curves): the chunks go to ``out/chunks/<part>/`` with a
        ``run.json`` of their own, continued wherever that phase has begun (a resumed analysis meets the
        same phases again), and ``out`` is not staged again.

    Returns
    -------
    GridResult
        The named axes, every field the worker returns per point, the FMU's message at refused points and
        the metadata (also in ``run.json`` with ``out``).
    """
    ex = execution or Execution()
    path = fmu_file(fmu)
    model = load_model(path)
    own = set(getattr(worker, "own", ()))  # axes the worker reads itself (an index into its tasks)
    for name in grid.names:
        if name in (params or {}):
            raise ValueError(f"{name} is on an axis of the grid and also fixed ({name} = {params[name]:g}, "  # type: ignore[index]
                             "e.g. by --set): drop one of them")
    # an axis variable must be a parameter or input (KeyError), unless the worker reads it itself
    model.resolve({name: 0.0 for name in grid.names if name not in own})
    full = model.resolve(params)
    options = {k: float(v) for k, v in worker.options(model).items()}
    full.update(options)
    fields = worker.fields(model, settings)
    if grid.follow:
        model.require("initial_state")
    chunks = _chunks(grid, worker, full, model.roles.initial_state, settings, fields)
    preflight(path, full, grid, skip=own)
    meta = _provenance(metadata, options, path, model)
    extra = config if config is not None else {"axes": [[list(a.names), a.values.tolist()] for a in grid.axes]}
    config = dict(meta, **extra)
    analysis = str(meta.get("analysis", "grid"))
    if part:
        store = None
        if ex.out is not None:
            where = Path(ex.out) / "chunks" / part
            store = ChunkStore(where, config, (where / "run.json").is_file())
        results = run_chunks(chunks, path, ex, store, f"{analysis}: {part.split('-')[0]}")
    else:
        with staged(ex, command_of(analysis)) as ex:
            store = ChunkStore(ex.out_path, config, ex.resume) if ex.out is not None else None
            results = run_chunks(chunks, path, ex, store, analysis)
    return _assemble(grid, chunks, results, fields, meta)


def _provenance(metadata: Mapping[str, Any] | None, options: Mapping[str, float], path: Path, model: Model
                ) -> dict[str, Any]:
    """Return the analysis's metadata with the worker's options in its parameters, the model, sha256, versions."""
    meta = dict(metadata or {})
    if options and isinstance(meta.get("parameters"), dict):
        meta["parameters"] = {**meta["parameters"], **{k: v for k, v in options.items() if k in meta["parameters"]}}
    meta.update({"model": model_record(model), "fmu_sha256": hashlib.sha256(path.read_bytes()).hexdigest(),
                 **versions()})
    return meta


def model_record(model: Model) -> dict[str, Any]:
    """Return what a result records of the model that computed it: name, version, GUID, FMI version, states.

    Parameters
    ----------
    model : Model
        The model.

    Returns
    -------
    dict
        ``name``, ``version``, ``guid``, ``fmi_version`` and ``state`` (the state variables by role, in order).
    """
    return {"name": model.name, "version": model.version, "guid": model.guid, "fmi_version": model.fmi_version,
            "state": list(model.roles.state or ())}


def _assemble(grid: Grid, chunks: Sequence[Chunk], results: Sequence[Mapping[str, np.ndarray]],
              fields: Mapping[str, Field], metadata: dict[str, Any]) -> GridResult:
    shape = grid.shape
    arrays = {k: f.empty(shape) for k, f in fields.items()}
    message = np.full(shape, "", dtype=object)
    for chunk, res in zip(chunks, results, strict=True):
        *lead, c0 = chunk.slot
        sl = (*lead, slice(c0, c0 + len(chunk.values)))
        for k in fields:
            arrays[k][sl] = res[k]
        message[sl] = [str(t) for t in res["message"]]
    arrays = {k: fields[k].final(v) for k, v in arrays.items()}
    return GridResult(grid.axes, arrays, np.array(message.tolist(), dtype=str).reshape(shape), metadata)
