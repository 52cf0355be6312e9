"""Parameter sweeps and 2-D maps on all local cores or a Dask cluster, streamed to disk in chunks.

The unit of work is a *chunk*: a few consecutive values of the swept parameter
for one initial state. Workers run chunks (one FMU instance per worker
process, reused with ``reset``); the master writes every finished chunk to
``DIR/chunks/`` atomically, so an interrupted run (even SIGKILL) resumes with
``resume=True`` without recomputing finished chunks, and the final files are
byte-identical to those of an uninterrupted run. Results do not depend on the
executor: every value starts from a fresh reset (or, with ``follow=True``, from
the exact final state of the previous value).
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import sys
import tempfile
import zipfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .analysis import DEFAULT_CHAOS_MARGIN, DEFAULT_MAX_PERIOD, DEFAULT_PTOL, classified_run
from .build import fmu_path

__all__ = ["Interval", "MapResult", "SweepResult", "default_starts", "map2d", "sweep"]

CHUNK = 8  # values per chunk
_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


# ---------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Interval:
    """A run of equal labels along a sweep, like a row of the paper's Tables 1-3."""

    start: float
    stop: float
    motion: str
    period: int | None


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
    metadata : dict
        Every parameter value, the settings, the FMU's sha256, versions.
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

    def intervals(self, start: int = 0) -> list[Interval]:
        """Merge consecutive values with the same (motion, period) for one start.

        Returns
        -------
        list of Interval
            ``start``/``stop`` are the first and last swept values of each run.
        """
        out: list[Interval] = []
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
                  "period": self.period, "motion": self.motion.astype("U16"),
                  "param": np.array(self.param), "metadata": np.array(json.dumps(self.metadata, sort_keys=True))}
        _save_npz(Path(path), arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SweepResult:
        """Read a file written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            return cls(str(z["param"]), z["values"], z["starts"], z["poincare_x"], z["poincare_v"],
                       z["lambda_max"], z["lambda_2"], z["period"], z["motion"], json.loads(str(z["metadata"])))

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

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write a deterministic ``.npz``."""
        _save_npz(Path(path), {"px": np.array(self.px), "xvalues": self.xvalues, "py": np.array(self.py),
                               "yvalues": self.yvalues, "lambda_max": self.lambda_max, "period": self.period,
                               "motion": self.motion.astype("U16"),
                               "metadata": np.array(json.dumps(self.metadata, sort_keys=True))})

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MapResult:
        """Read a file written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as z:
            return cls(str(z["px"]), z["xvalues"], str(z["py"]), z["yvalues"], z["lambda_max"], z["period"],
                       z["motion"], json.loads(str(z["metadata"])))


def _save_npz(path: Path, arrays: Mapping[str, np.ndarray]) -> None:
    """np.savez with fixed timestamps, written to a temporary name then renamed."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        for name, arr in arrays.items():
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(arr), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, buf.getvalue())
    os.replace(tmp, path)


# ---------------------------------------------------------------------------- workers

_WORKER_FMUS: dict[str, Any] = {}  # per worker process: FMU sha256 -> GearFMU


def _worker_fmu(fmu: str | bytes) -> Any:
    from .fmu import GearFMU

    if _WORKER_FMUS.get("pid") != os.getpid():  # inherited through fork: start a cache of our own
        _WORKER_FMUS.clear()
        _WORKER_FMUS["pid"] = os.getpid()

    if isinstance(fmu, bytes):
        key = hashlib.sha256(fmu).hexdigest()
        if key not in _WORKER_FMUS:
            path = Path(tempfile.gettempdir()) / f"gearfmu-worker-{key[:16]}.fmu"
            if not path.is_file():
                part = path.with_name(f".{path.name}.{os.getpid()}.part")
                part.write_bytes(fmu)
                os.replace(part, path)
            _WORKER_FMUS[key] = GearFMU(path, instance_name=f"worker-{os.getpid()}")
        return _WORKER_FMUS[key]
    if fmu not in _WORKER_FMUS:
        _WORKER_FMUS[fmu] = GearFMU(fmu, instance_name=f"worker-{os.getpid()}")
    return _WORKER_FMUS[fmu]


def run_chunk(fmu: str | bytes, spec: dict[str, Any]) -> dict[str, np.ndarray]:
    """Run one chunk (a worker task). Returns arrays for its values and the final state."""
    g = _worker_fmu(fmu)
    n, record = len(spec["values"]), spec["record"]
    px = np.full((n, record), np.nan)
    pv = np.full((n, record), np.nan)
    lam = np.full((n, 2), np.nan)
    period = np.zeros(n, dtype=np.int64)
    motion = np.empty(n, dtype="U16")
    state = list(spec["state"])
    for i, value in enumerate(spec["values"]):
        params = dict(spec["fixed"])
        params[spec["param"]] = float(value)
        params["x0"], params["v0"] = state
        run, m, p = classified_run(g, params, spec["transient"], record, spec["max_period"], spec["ptol"],
                                   spec["chaos_margin"])
        k = len(run.points)
        px[i, :k], pv[i, :k] = run.points[:, 0], run.points[:, 1]
        lam[i] = run.exponents
        period[i] = p or 0
        motion[i] = m
        if spec["follow"] and not run.unbounded:
            state = [float(run.final[0]), float(run.final[1])]
    return {"px": px, "pv": pv, "lam": lam, "period": period, "motion": motion, "final": np.array(state)}


# ---------------------------------------------------------------------------- executors


class _Serial:
    def submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        f: Future[Any] = Future()
        try:
            f.set_result(fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            f.set_exception(exc)
        return f

    def shutdown(self) -> None:
        pass


class _Dask:
    def __init__(self, address: str | Any) -> None:
        try:
            from distributed import Client
        except ImportError as exc:  # pragma: no cover - depends on the extra
            raise ImportError("scheduler= needs dask.distributed: pip install 'gearfmu[distributed]'") from exc
        self.client = address if hasattr(address, "submit") else Client(address)
        self.own = not hasattr(address, "submit")

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        return self.client.submit(fn, *args, pure=False)

    def shutdown(self) -> None:
        if self.own:
            self.client.close()


def _wait_any(pending: set[Any], dask: bool) -> Any:
    if dask:
        from distributed import wait

        done = wait(list(pending), return_when="FIRST_COMPLETED").done
    else:
        from concurrent.futures import FIRST_COMPLETED
        from concurrent.futures import wait as cf_wait

        done = cf_wait(pending, return_when=FIRST_COMPLETED).done
    return next(iter(done))


# ---------------------------------------------------------------------------- driver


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


def _fmu_sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _versions() -> dict[str, str]:
    import fmpy

    from . import __version__

    return {"gearfmu": __version__, "fmpy": getattr(fmpy, "__version__", "?")}


def _run_chunks(
    specs: list[dict[str, Any]],
    fmu_file: Path,
    out: Path | None,
    config: dict[str, Any],
    resume: bool,
    jobs: int | None,
    scheduler: str | Any | None,
    progress: bool | None,
) -> list[dict[str, np.ndarray]]:
    """Run chunk specs (respecting follow chains), storing each finished chunk under out/chunks."""
    from tqdm.auto import tqdm

    chunk_dir = None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        cfg_file = out / "run.json"
        text = json.dumps(config, sort_keys=True, indent=1)
        if cfg_file.is_file():
            if not resume:
                raise FileExistsError(f"{out} holds a run already; pass resume=True (--resume) to finish it, "
                                      "or choose another directory")
            if cfg_file.read_text() != text:
                raise ValueError(f"the run in {out} has other settings; cannot resume it with these")
        else:
            cfg_file.write_text(text)
        chunk_dir = out / "chunks"
        chunk_dir.mkdir(exist_ok=True)

    results: list[dict[str, np.ndarray] | None] = [None] * len(specs)

    def chunk_file(i: int) -> Path:
        assert chunk_dir is not None
        return chunk_dir / f"chunk_{i:06d}.npz"

    for i in range(len(specs)):
        if chunk_dir is not None and chunk_file(i).is_file():
            with np.load(chunk_file(i), allow_pickle=False) as z:
                results[i] = {k: z[k] for k in z.files}

    # follow chains: spec i may depend on the final state of spec specs[i]["after"]
    def ready(i: int) -> bool:
        a = specs[i].get("after")
        return a is None or results[a] is not None

    todo = [i for i in range(len(specs)) if results[i] is None]
    total_values = sum(len(s["values"]) for s in specs)
    done_values = total_values - sum(len(specs[i]["values"]) for i in todo)
    if jobs is None:
        jobs = os.cpu_count() or 1
    use_dask = scheduler is not None
    if use_dask:
        ex: Any = _Dask(scheduler)
        fmu_arg: Any = ex.client.scatter(fmu_file.read_bytes(), broadcast=True)
    elif jobs > 1 and len(todo) > 1:
        import multiprocessing as mp

        # Workers are single-threaded FMU loops: keep BLAS thread pools (which
        # spin and steal the cores) out of them unless the user asked for them.
        saved = {k: os.environ.get(k) for k in _THREAD_VARS}
        for k in _THREAD_VARS:
            os.environ.setdefault(k, "1")
        try:
            # fork starts workers in milliseconds; spawn elsewhere (and where fork is unavailable)
            method = "fork" if sys.platform.startswith("linux") else "spawn"
            ex = ProcessPoolExecutor(max_workers=min(jobs, len(todo)), mp_context=mp.get_context(method))
            ex.submit(int).result()  # start the workers with this environment
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
        fmu_arg = str(fmu_file)
    else:
        ex = _Serial()
        fmu_arg = str(fmu_file)
    bar = tqdm(total=total_values, initial=done_values, disable=None if progress is None else not progress,
               unit="value", desc=config.get("kind", "sweep"), dynamic_ncols=True)
    pending: dict[Any, int] = {}
    waiting = list(todo)
    # Bound the work in flight: results stream to disk as they finish and memory
    # stays flat however long the sweep (the serial executor runs one at a time).
    inflight = 1 if isinstance(ex, _Serial) else 2 * (len(ex.client.nthreads()) if use_dask else jobs)
    try:
        while waiting or pending:
            for i in [i for i in waiting if ready(i)][: max(0, inflight - len(pending))]:
                spec = dict(specs[i])
                a = spec.pop("after", None)
                if a is not None:
                    spec["state"] = [float(s) for s in results[a]["final"]]  # type: ignore[index]
                pending[ex.submit(run_chunk, fmu_arg, spec)] = i
                waiting.remove(i)
            if not pending:
                raise RuntimeError("sweep: a chunk waits on a chunk that never ran")
            f = _wait_any(set(pending), use_dask)
            i = pending.pop(f)
            res = f.result()
            results[i] = res
            if chunk_dir is not None:
                _save_npz(chunk_file(i), res)
            bar.update(len(specs[i]["values"]))
    finally:
        bar.close()
        for f in pending:
            f.cancel()
        if isinstance(ex, ProcessPoolExecutor):
            ex.shutdown(wait=True, cancel_futures=True)
        else:
            ex.shutdown()
    return [r for r in results if r is not None]


def _settings(transient: int, record: int, max_period: int, ptol: float, chaos_margin: float) -> dict[str, Any]:
    if transient < 0 or record < 2:
        raise ValueError(f"need transient >= 0 and record >= 2, got {transient}, {record}")
    return {"transient": int(transient), "record": int(record), "max_period": int(max_period),
            "ptol": float(ptol), "chaos_margin": float(chaos_margin)}


def _prepare(fmu: str | os.PathLike[str] | None, fixed: Mapping[str, float],
             swept: Sequence[str]) -> tuple[Path, dict[str, float], float, float]:
    """Resolve the FMU and the fixed parameters of a sweep or map.

    Returns the FMU file, every parameter not swept (without x0, v0), and the start state (x0, v0).
    """
    fmu_file = Path(fmu) if fmu is not None else fmu_path("SpurGearMesh")
    full = _all_params(fmu_file, fixed)
    for name in swept:
        full.pop(name, None)
    return fmu_file, full, full.pop("x0"), full.pop("v0")


def _all_params(fmu_file: Path, fixed: Mapping[str, float]) -> dict[str, float]:
    from .fmu import GearFMU

    with GearFMU(fmu_file) as g:
        full = g.start_values()
        for k, v in fixed.items():
            g.variable(k)
            full[k] = float(v)
    return full


def sweep(
    param: str,
    values: Iterable[float],
    fixed: Mapping[str, float] | None = None,
    transient: int = 1000,
    record: int = 256,
    follow: bool = False,
    starts: int | Sequence[Sequence[float]] | None = None,
    jobs: int | None = None,
    scheduler: str | Any | None = None,
    out: str | os.PathLike[str] | None = None,
    resume: bool = False,
    progress: bool | None = None,
    max_period: int = DEFAULT_MAX_PERIOD,
    ptol: float = DEFAULT_PTOL,
    chaos_margin: float = DEFAULT_CHAOS_MARGIN,
    fmu: str | os.PathLike[str] | None = None,
) -> SweepResult:
    """Sweep one parameter: Poincaré points, exponents, motion and period for every value.

    Parameters
    ----------
    param : str
        The swept parameter (or the input ``dT``).
    values : iterable of float
        Its values, in sweep order (reverse them for the downward sweep).
    fixed : mapping, optional
        Other parameter values.
    transient, record : int
        Forcing periods discarded, then recorded, per value.
    follow : bool
        Start each value from the final state of the previous one (continuation;
        up and down sweeps then show hysteresis). Otherwise every value starts
        from its start state.
    starts : int or sequence of (x0, v0), optional
        Several initial states per value (coexisting attractors). An int n gives
        :func:`default_starts` (n); default: the single start (x0, v0) of ``fixed``.
    jobs : int, optional
        Local worker processes (default: all cores). Results are identical to jobs=1.
    scheduler : str or distributed.Client, optional
        Address (``tcp://host:port``) of a Dask distributed scheduler; the FMU is
        shipped to the workers.
    out : path-like, optional
        Directory: chunks stream to ``out/chunks``; ``out/sweep.npz`` and
        ``out/intervals.csv`` are written at the end.
    resume : bool
        Finish an interrupted run in ``out`` (nothing done is recomputed).
    progress : bool, optional
        Progress bar (default: only on a terminal).
    max_period, ptol, chaos_margin
        Classification settings (:mod:`gearfmu.analysis`).
    fmu : path-like, optional
        The FMU (default :func:`gearfmu.fmu_path`).

    Returns
    -------
    SweepResult
    """
    fixed = dict(fixed or {})
    if param in ("x0", "v0"):
        raise ValueError("sweep the initial state with starts=, not as a parameter")
    vals = np.asarray(list(values), dtype=float)
    if vals.ndim != 1 or len(vals) == 0 or not np.all(np.isfinite(vals)):
        raise ValueError("values must be a non-empty sequence of finite numbers")
    st = _settings(transient, record, max_period, ptol, chaos_margin)
    fmu_file, full, x0, v0 = _prepare(fmu, fixed, [param])
    if starts is None:
        start_states = np.array([[x0, v0]])
    elif isinstance(starts, int | np.integer):
        if starts < 1:
            raise ValueError("starts must be >= 1")
        start_states = default_starts(int(starts), x0, v0)
    else:
        start_states = np.asarray(starts, dtype=float).reshape(-1, 2)
    n, s_count = len(vals), len(start_states)
    specs: list[dict[str, Any]] = []
    for j in range(s_count):
        prev = None
        for c0 in range(0, n, CHUNK):
            spec = {"param": param, "values": vals[c0:c0 + CHUNK].tolist(), "fixed": full,
                    "state": start_states[j].tolist(), "follow": bool(follow), "start": j, "first": c0, **st}
            if follow and prev is not None:
                spec["after"] = prev
            prev = len(specs)
            specs.append(spec)
    sha = _fmu_sha(fmu_file)
    metadata = {"kind": "sweep", "param": param, "parameters": full, "follow": bool(follow),
                "starts": start_states.tolist(), "settings": st, "fmu_sha256": sha, **_versions()}
    config = dict(metadata, values=vals.tolist())
    outp = Path(out) if out is not None else None
    results = _run_chunks(specs, fmu_file, outp, config, resume, jobs, scheduler, progress)

    px = np.full((n, s_count, record), np.nan)
    pv = np.full((n, s_count, record), np.nan)
    lam = np.full((n, s_count, 2), np.nan)
    period = np.zeros((n, s_count), dtype=np.int64)
    motion = np.empty((n, s_count), dtype="U16")
    for spec, res in zip(specs, results, strict=True):
        sl, j = slice(spec["first"], spec["first"] + len(spec["values"])), spec["start"]
        px[sl, j], pv[sl, j], lam[sl, j] = res["px"], res["pv"], res["lam"]
        period[sl, j], motion[sl, j] = res["period"], res["motion"]
    result = SweepResult(param, vals, start_states, px, pv, lam[..., 0], lam[..., 1], period, motion, metadata)
    if outp is not None:
        result.save(outp / "sweep.npz")
        result.write_intervals(outp / "intervals.csv")
    return result


def map2d(
    px: str,
    xvalues: Iterable[float],
    py: str,
    yvalues: Iterable[float],
    fixed: Mapping[str, float] | None = None,
    transient: int = 1000,
    record: int = 256,
    jobs: int | None = None,
    scheduler: str | Any | None = None,
    out: str | os.PathLike[str] | None = None,
    resume: bool = False,
    progress: bool | None = None,
    max_period: int = DEFAULT_MAX_PERIOD,
    ptol: float = DEFAULT_PTOL,
    chaos_margin: float = DEFAULT_CHAOS_MARGIN,
    fmu: str | os.PathLike[str] | None = None,
) -> MapResult:
    """LLE and motion over the grid ``px`` × ``py`` (Fig. 16 of the paper).

    Every grid point starts from (x0, v0) of ``fixed``. Parameters as for
    :func:`sweep`; with ``out`` the result is ``out/map.npz``.

    Returns
    -------
    MapResult
        Arrays of shape (len(yvalues), len(xvalues)).
    """
    fixed = dict(fixed or {})
    xs = np.asarray(list(xvalues), dtype=float)
    ys = np.asarray(list(yvalues), dtype=float)
    if px == py:
        raise ValueError("map2d needs two different parameters")
    st = _settings(transient, record, max_period, ptol, chaos_margin)
    fmu_file, full, x0, v0 = _prepare(fmu, fixed, [px, py])
    specs = []
    for iy, y in enumerate(ys):
        for c0 in range(0, len(xs), CHUNK):
            specs.append({"param": px, "values": xs[c0:c0 + CHUNK].tolist(), "fixed": dict(full, **{py: float(y)}),
                          "state": [x0, v0], "follow": False, "row": iy, "first": c0, **st})
    metadata = {"kind": "map", "px": px, "py": py, "parameters": dict(full, x0=x0, v0=v0), "settings": st,
                "fmu_sha256": _fmu_sha(fmu_file), **_versions()}
    config = dict(metadata, xvalues=xs.tolist(), yvalues=ys.tolist())
    outp = Path(out) if out is not None else None
    results = _run_chunks(specs, fmu_file, outp, config, resume, jobs, scheduler, progress)
    lam = np.full((len(ys), len(xs)), np.nan)
    period = np.zeros((len(ys), len(xs)), dtype=np.int64)
    motion = np.empty((len(ys), len(xs)), dtype="U16")
    for spec, res in zip(specs, results, strict=True):
        sl = slice(spec["first"], spec["first"] + len(spec["values"]))
        lam[spec["row"], sl] = res["lam"][:, 0]
        period[spec["row"], sl] = res["period"]
        motion[spec["row"], sl] = res["motion"]
    result = MapResult(px, xs, py, ys, lam, period, motion, metadata)
    if outp is not None:
        result.save(outp / "map.npz")
    return result
