"""Parameter sweeps and 2-D maps on all local cores or a Dask cluster, streamed to disk in chunks.

Each is "build chunks, run, assemble": the chunks (:class:`gearfmu.execution.Chunk`)
go to :func:`gearfmu.execution.run_chunks`, which runs them on the executor the
:class:`~gearfmu.execution.Execution` names and streams each finished one to
``DIR/chunks/``, so an interrupted run (even SIGKILL) resumes with
``resume=True`` without recomputing finished chunks, and the final files are
byte-identical to those of an uninterrupted run. Results do not depend on the
executor: every value starts from a fresh reset (or, with ``follow=True``, from
the exact final state of the previous value).
"""

from __future__ import annotations

import csv
import hashlib
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .execution import Chunk, ChunkResult, Execution, Settings, run_chunks, split_options
from .fmu import FMULike
from .model import Model, load_model
from .store import ChunkStore, save_npz
from .validation import check_result_size, check_values, grid_bytes

__all__ = ["Interval", "Intervals", "MapResult", "SweepResult", "default_starts", "grid", "map2d", "sweep"]

CHUNK = 8  # fewest values per chunk


def chunk_size(n: int) -> int:
    """Values per chunk for a run over n values: n/32, within [8, 64].

    A chunk must be long enough that a worker's per-task cost (pickling, scheduling) stays small beside
    its integration (~1.3 ms per value at the benchmark's settings), and short enough to balance the
    workers and to keep a resumed run's lost work small. It depends on n only (never on jobs), so a
    resumed run finds the same chunks.
    """
    return int(min(64, max(CHUNK, n // 32)))


# ---------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Interval:
    """A run of equal labels along a sweep, like a row of the paper's Tables 1-3."""

    start: float
    stop: float
    motion: str
    period: int | None

    def __str__(self) -> str:
        from .analysis import motion_label

        return f"{self.start:10.5g} .. {self.stop:<10.5g} {motion_label(self.motion, self.period)}"


class Intervals(list[Interval]):
    """The intervals of a sweep (a list of :class:`Interval`) that prints as a table."""

    def __init__(self, items: Iterable[Interval] = (), param: str = "value") -> None:
        super().__init__(items)
        self.param = param

    def __str__(self) -> str:
        head = f"{self.param + ' from':>10s}    {'to':<10s} motion"
        return "\n".join([head, *(str(iv) for iv in self)])


@dataclass
class SweepResult:
    """Everything a sweep computed, as plain arrays.

    Shapes: ``n`` values, ``S`` starts, ``record`` section points.

    Attributes
    ----------
    param : str
        The swept parameter.
    values : ndarray (n,)
    starts : ndarray (S, 2)
        Initial states (x0, v0) of the starts.
    poincare_x, poincare_v : ndarray (n, S, record)
        Section points (NaN where a run became unbounded).
    lambda_max, lambda_2 : ndarray (n, S)
    period : ndarray (n, S) of int
        Period for periodic motion, 0 otherwise.
    motion : ndarray (n, S) of str
        ``"invalid"`` where the FMU refused the parameter set (see ``message``).
    metadata : dict
        Every parameter value, the settings, the FMU's sha256, versions.
    message : ndarray (n, S) of str
        Why a value is invalid (the FMU's message, e.g. thermal interference and the largest admissible
        dT); empty elsewhere.
    """

    param: str
    values: np.ndarray
    starts: np.ndarray
    poincare_x: np.ndarray
    poincare_v: np.ndarray
    lambda_max: np.ndarray
    lambda_2: np.ndarray
    period: np.ndarray
    motion: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)
    message: np.ndarray = field(default_factory=lambda: np.empty((0, 0), dtype="U1"))

    def invalid(self, start: int = 0) -> tuple[int, str]:
        """Return how many values of ``start`` are invalid and the first one's message (``""`` if none)."""
        return _invalid_summary(self.motion[:, start], self.message[:, start] if self.message.size else None)

    def intervals(self, start: int = 0) -> Intervals:
        """Merge consecutive values with the same (motion, period) for one start.

        Returns
        -------
        Intervals
            A list of :class:`Interval` (``start``/``stop`` are the first and last swept values of each run)
            that prints as a table.
        """
        out = Intervals(param=self.param)
        for i, v in enumerate(self.values):
            m = str(self.motion[i, start])
            p = int(self.period[i, start]) or None
            if out and out[-1].motion == m and out[-1].period == p:
                out[-1] = Interval(out[-1].start, float(v), m, p)
            else:
                out.append(Interval(float(v), float(v), m, p))
        return out

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write a deterministic ``.npz`` (same content, same bytes)."""
        arrays = {"values": self.values, "starts": self.starts, "poincare_x": self.poincare_x,
                  "poincare_v": self.poincare_v, "lambda_max": self.lambda_max, "lambda_2": self.lambda_2,
                  "period": self.period, "motion": self.motion.astype("U16"), "message": self.message,
                  "param": np.array(self.param), "metadata": np.array(json.dumps(self.metadata, sort_keys=True))}
        save_npz(path, arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SweepResult:
        """Read a file written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            message = z["message"] if "message" in z.files else np.full(z["motion"].shape, "")
            return cls(str(z["param"]), z["values"], z["starts"], z["poincare_x"], z["poincare_v"],
                       z["lambda_max"], z["lambda_2"], z["period"], z["motion"], json.loads(str(z["metadata"])),
                       message)

    def write_intervals(self, path: str | os.PathLike[str], start: int = 0) -> None:
        """Write ``intervals.csv`` (start, stop, motion, period)."""
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["start", "stop", "motion", "period"])
            for iv in self.intervals(start):
                w.writerow([repr(iv.start), repr(iv.stop), iv.motion, iv.period or ""])


@dataclass
class MapResult:
    """An LLE / motion map over a parameter grid (shapes (ny, nx))."""

    px: str
    xvalues: np.ndarray
    py: str
    yvalues: np.ndarray
    lambda_max: np.ndarray
    period: np.ndarray
    motion: np.ndarray
    metadata: dict[str, Any] = field(default_factory=dict)
    message: np.ndarray = field(default_factory=lambda: np.empty((0, 0), dtype="U1"))

    def invalid(self) -> tuple[int, str]:
        """Return how many grid points are invalid and the first one's message (``""`` if none)."""
        return _invalid_summary(self.motion.ravel(), self.message.ravel() if self.message.size else None)

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write a deterministic ``.npz``."""
        save_npz(path, {"px": np.array(self.px), "xvalues": self.xvalues, "py": np.array(self.py),
                               "yvalues": self.yvalues, "lambda_max": self.lambda_max, "period": self.period,
                               "motion": self.motion.astype("U16"), "message": self.message,
                               "metadata": np.array(json.dumps(self.metadata, sort_keys=True))})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MapResult:
        """Read a file written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            message = z["message"] if "message" in z.files else np.full(z["motion"].shape, "")
            return cls(str(z["px"]), z["xvalues"], str(z["py"]), z["yvalues"], z["lambda_max"], z["period"],
                       z["motion"], json.loads(str(z["metadata"])), message)


def _invalid_summary(motion: np.ndarray, message: np.ndarray | None) -> tuple[int, str]:
    bad = np.flatnonzero(motion == "invalid")
    first = str(message[bad[0]]) if len(bad) and message is not None else ""
    return len(bad), first


def default_starts(n: int, x0: float = 0.0, v0: float = 0.0) -> np.ndarray:
    """Return ``n`` initial states: (x0, v0) first, then a Halton set over [-1.5, 1.5]^2.

    Deterministic, so that multi-start runs are reproducible.
    """

    def halton(i: int, base: int) -> float:
        f, r = 1.0, 0.0
        while i > 0:
            f /= base
            r += f * (i % base)
            i //= base
        return r

    pts = [(x0, v0)] + [(-1.5 + 3 * halton(i, 2), -1.5 + 3 * halton(i, 3)) for i in range(1, n)]
    return np.array(pts[:n], dtype=float)


def _versions() -> dict[str, str]:
    import fmpy

    from . import __version__

    return {"gearfmu": __version__, "fmpy": getattr(fmpy, "__version__", "?")}


@dataclass(frozen=True)
class _Setup:
    """What every sweep-like run resolves first: the FMU, its model, the fixed parameters, the start state."""

    fmu_file: Path
    model: Model
    fixed: dict[str, float]
    state: tuple[float, ...]

    @classmethod
    def of(cls, fmu: FMULike, fixed: Mapping[str, float] | None,
           swept: Sequence[str]) -> _Setup:
        """Every parameter not swept (without the initial state), and the start state."""
        from .fmu import fmu_file

        path = fmu_file(fmu)
        model = load_model(path)
        model.require("state", "frequency", "initial_state")
        if any(name in model.roles.initial_state for name in swept):
            raise ValueError("sweep the initial state with starts=, not as a parameter")
        model.resolve({name: 0.0 for name in swept})  # a swept name must be a parameter or input (KeyError)
        for name in swept:
            if name in (fixed or {}):
                raise ValueError(f"{name} is swept and also fixed ({name} = {fixed[name]:g}, e.g. by --set): "  # type: ignore[index]
                                 "drop one of them")
        full = model.resolve(fixed)
        state = model.initial_state(full)
        for name in (*swept, *model.roles.initial_state):
            full.pop(name, None)
        return cls(path, model, full, state)

    @property
    def sha(self) -> str:
        """sha256 of the FMU archive (the metadata records it)."""
        return hashlib.sha256(self.fmu_file.read_bytes()).hexdigest()


def preflight(fmu_file: Path, chunks: Sequence[Chunk]) -> None:
    """Check every value of a run (fixed or swept) before anything is written (:func:`gearfmu.validation.check_values`).

    Combinations (thermal interference) are not checked here: such a point is recorded as ``"invalid"``
    and the run goes on.

    Raises
    ------
    ValueError
        A value outside its variable's range, or a fractional value of an Integer variable.
    KeyError
        An unknown name.
    """
    span: dict[str, tuple[float, float]] = {}  # each name's smallest and largest value, kept as the chunks pass
    for chunk in chunks:
        for name, value in (*chunk.fixed.items(), *((chunk.param, v) for v in chunk.values)):
            v = float(value)
            lo, hi = span.get(name, (v, v))
            span[name] = (v, v) if v != v else (min(lo, v), max(hi, v))  # a NaN, once seen, stays (min(nan, v))
    check_values(span, fmu_file)


def _run(chunks: list[Chunk], setup: _Setup, execution: Execution, config: dict[str, Any]) -> list[ChunkResult]:
    preflight(setup.fmu_file, chunks)
    store = (ChunkStore(execution.out_path, config, execution.resume, execution.force)
             if execution.out is not None else None)
    return run_chunks(chunks, setup.fmu_file, execution, store, str(config.get("kind", "sweep")))


def _start_states(starts: int | Sequence[Sequence[float]] | None, state: tuple[float, ...]) -> np.ndarray:
    if starts is None:
        return np.array([state], dtype=float)
    if isinstance(starts, int | np.integer):
        if starts < 1:
            raise ValueError("starts must be >= 1")
        return default_starts(int(starts), *state)
    return np.asarray(starts, dtype=float).reshape(-1, len(state))


def grid(start: float, stop: float, num: int, digits: int = 12) -> np.ndarray:
    """Return ``linspace(start, stop, num)`` rounded to ``digits`` significant digits.

    ``linspace(0, 1, 101)[67]`` is 0.6699999999999999; rounded it is 0.67, the value a user means. The
    rounded values are the ones that run and are written, so what a file says is exactly what ran.
    """
    return np.array([float(f"{v:.{digits}g}") for v in np.linspace(start, stop, int(num))])


def _values(values: Iterable[float]) -> np.ndarray:
    vals = np.asarray(list(values), dtype=float)
    if vals.ndim != 1 or len(vals) == 0 or not np.all(np.isfinite(vals)):
        raise ValueError("values must be a non-empty sequence of finite numbers")
    return vals


def sweep(
    param: str,
    values: Iterable[float],
    fixed: Mapping[str, float] | None = None,
    *,
    follow: bool = False,
    starts: int | Sequence[Sequence[float]] | None = None,
    fmu: FMULike = None,
    settings: Settings | None = None,
    execution: Execution | None = None,
    **options: Any,
) -> SweepResult:
    """Sweep one parameter: Poincaré points, exponents, motion and period for every value.

    Parameters
    ----------
    param : str
        The swept parameter (or an input such as the temperature rise).
    values : iterable of float
        Its values, in sweep order (reverse them for the downward sweep).
    fixed : mapping, optional
        Other parameter values.
    follow : bool
        Start each value from the final state of the previous one (continuation;
        up and down sweeps then show hysteresis). Otherwise every value starts
        from its start state.
    starts : int or sequence of states, optional
        Several initial states per value (coexisting attractors). An int n gives
        :func:`default_starts` (n); default: the single start state of ``fixed``.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh; resolved by :func:`gearfmu.fmu.fmu_file`).
    settings : Settings, optional
        Transient, record and classification settings (:class:`gearfmu.execution.Settings`).
    execution : Execution, optional
        jobs, scheduler, out, resume, progress (:class:`gearfmu.execution.Execution`). With ``out``,
        chunks stream to ``out/chunks``; ``out/sweep.npz`` and ``out/intervals.csv`` are written at the end.
    **options
        Any field of Settings or Execution by name (``transient=600, jobs=2, out="DIR"``), overriding
        ``settings`` and ``execution``.

    Returns
    -------
    SweepResult
    """
    st, ex = split_options(settings, execution, options)
    vals = _values(values)
    setup = _Setup.of(fmu, fixed, [param])
    start_states = _start_states(starts, setup.state)
    check_result_size(grid_bytes(len(vals) * len(start_states), st.record), f"a sweep of {len(vals)} values x "
                      f"{len(start_states)} starts", ex.allow_large)
    chunks: list[Chunk] = []
    size = chunk_size(len(vals))
    for j, start in enumerate(start_states):
        prev = None
        for c0 in range(0, len(vals), size):
            chunks.append(Chunk(len(chunks), param, tuple(vals[c0:c0 + size].tolist()), setup.fixed,
                                tuple(start.tolist()), st, bool(follow), prev if follow else None, True, (j, c0)))
            prev = len(chunks) - 1
    metadata = {"kind": "sweep", "param": param, "parameters": setup.fixed, "follow": bool(follow),
                "starts": start_states.tolist(), "settings": st.as_dict(), "fmu_sha256": setup.sha, **_versions()}
    results = _run(chunks, setup, ex, dict(metadata, values=vals.tolist()))
    result = _assemble_sweep(param, vals, start_states, chunks, results, st, metadata)
    if ex.out is not None:
        out = Path(ex.out)
        result.save(out / "sweep.npz")
        result.write_intervals(out / "intervals.csv")
    return result


def _assemble_sweep(param: str, vals: np.ndarray, start_states: np.ndarray, chunks: list[Chunk],
                    results: list[ChunkResult], st: Settings, metadata: dict[str, Any]) -> SweepResult:
    n, s_count = len(vals), len(start_states)
    pts = np.full((n, s_count, st.record, start_states.shape[1]), np.nan)
    lam = np.full((n, s_count, 2), np.nan)
    period = np.zeros((n, s_count), dtype=np.int64)
    motion = np.empty((n, s_count), dtype="U16")
    message: list[list[str]] = [[""] * s_count for _ in range(n)]
    for chunk, res in zip(chunks, results, strict=True):
        j, c0 = chunk.slot
        sl = slice(c0, c0 + len(chunk.values))
        pts[sl, j], lam[sl, j], period[sl, j], motion[sl, j] = res.points, res.exponents, res.period, res.motion
        for k, text in enumerate(res.message):
            message[c0 + k][j] = str(text)
    return SweepResult(param, vals, start_states, pts[..., 0], pts[..., 1], lam[..., 0], lam[..., 1], period, motion,
                       metadata, np.array(message, dtype=str).reshape(n, s_count))


def map2d(
    px: str,
    xvalues: Iterable[float],
    py: str,
    yvalues: Iterable[float],
    fixed: Mapping[str, float] | None = None,
    *,
    fmu: FMULike = None,
    settings: Settings | None = None,
    execution: Execution | None = None,
    **options: Any,
) -> MapResult:
    """LLE and motion over the grid ``px`` × ``py`` (Fig. 16 of the paper).

    Every grid point starts from the start state of ``fixed``. Parameters as for
    :func:`sweep`; with ``out`` the result is ``out/map.npz``. Workers return no section points.

    Returns
    -------
    MapResult
        Arrays of shape (len(yvalues), len(xvalues)).
    """
    st, ex = split_options(settings, execution, options)
    xs, ys = np.asarray(list(xvalues), dtype=float), np.asarray(list(yvalues), dtype=float)
    if px == py:
        raise ValueError("map2d needs two different parameters")
    check_result_size(grid_bytes(len(xs) * len(ys), st.record, keep_points=False),
                      f"a map of {len(xs)} x {len(ys)} values", ex.allow_large)
    setup = _Setup.of(fmu, fixed, [px, py])
    size = min(len(xs), chunk_size(len(xs) * len(ys)))  # within one row of the map
    cells = [(iy, float(y), c0) for iy, y in enumerate(ys) for c0 in range(0, len(xs), size)]
    chunks = [Chunk(i, px, tuple(xs[c0:c0 + size].tolist()), dict(setup.fixed, **{py: y}), setup.state, st,
                    keep_points=False, slot=(iy, c0)) for i, (iy, y, c0) in enumerate(cells)]
    start = dict(zip(setup.model.roles.initial_state, setup.state, strict=True))
    metadata = {"kind": "map", "px": px, "py": py, "parameters": dict(setup.fixed, **start), "settings": st.as_dict(),
                "fmu_sha256": setup.sha, **_versions()}
    results = _run(chunks, setup, ex, dict(metadata, xvalues=xs.tolist(), yvalues=ys.tolist()))
    lam = np.full((len(ys), len(xs)), np.nan)
    period = np.zeros((len(ys), len(xs)), dtype=np.int64)
    motion = np.empty((len(ys), len(xs)), dtype="U16")
    message: list[list[str]] = [[""] * len(xs) for _ in ys]
    for chunk, res in zip(chunks, results, strict=True):
        iy, c0 = chunk.slot
        sl = slice(c0, c0 + len(chunk.values))
        lam[iy, sl], period[iy, sl], motion[iy, sl] = res.exponents[:, 0], res.period, res.motion
        message[iy][c0:c0 + len(chunk.values)] = [str(t) for t in res.message]
    result = MapResult(px, xs, py, ys, lam, period, motion, metadata,
                       np.array(message, dtype=str).reshape(len(ys), len(xs)))
    if ex.out is not None:
        result.save(Path(ex.out) / "map.npz")
    return result
