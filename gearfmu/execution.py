"""Typed sweep plumbing: settings, chunks, executors and the scheduling loop.

The unit of work is a :class:`Chunk`: a few consecutive values of one swept
parameter for one initial state. A worker runs it on its own FMU instance
(one per worker process, reused with ``reset``) and returns a
:class:`ChunkResult`. :func:`run_chunks` keeps a bounded number of chunks in
flight on the executor from :func:`make_executor` (serial, a local process pool
or a Dask cluster), honours follow chains (a chunk that starts from the final
state of another), streams every finished chunk to a
:class:`~gearfmu.store.ChunkStore` and shows progress. Results do not depend on
the executor: every value starts from a fresh reset or from an exact final
state.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import re
import sys
import tempfile
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as cf_wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .analysis import DEFAULT_CHAOS_MARGIN, DEFAULT_MAX_PERIOD, DEFAULT_PTOL, classified_run
from .fmu import FMUError
from .store import ChunkStore, atomic_write
from .validation import check_result_size, grid_bytes

__all__ = ["Chunk", "ChunkResult", "Execution", "Settings", "WorkerLost", "make_executor", "run_chunk", "run_chunks",
           "split_options"]

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


class WorkerLost(RuntimeError):
    """A worker process died under a run (killed, out of memory); the finished chunks are kept."""


@dataclass(frozen=True)
class Settings:
    """How each value is run and classified (the same for every value of a sweep, map, basin grid ...).

    Attributes
    ----------
    transient : int
        Forcing periods discarded per run (integrated in one doStep).
    record : int
        Forcing periods recorded on the Poincaré section.
    max_period, ptol, chaos_margin
        Classification settings (:mod:`gearfmu.analysis`).
    """

    transient: int = 1000
    record: int = 256
    max_period: int = DEFAULT_MAX_PERIOD
    ptol: float = DEFAULT_PTOL
    chaos_margin: float = DEFAULT_CHAOS_MARGIN

    def __post_init__(self) -> None:
        if self.transient < 0 or self.record < 2:
            raise ValueError(f"need transient >= 0 and record >= 2, got {self.transient}, {self.record}")
        check_result_size(grid_bytes(1, self.record), f"one run of {self.record} section points")

    def as_dict(self) -> dict[str, Any]:
        """Return the settings as written into run.json and result metadata."""
        return {"transient": int(self.transient), "record": int(self.record), "max_period": int(self.max_period),
                "ptol": float(self.ptol), "chaos_margin": float(self.chaos_margin)}


@dataclass(frozen=True)
class Execution:
    """Where and how chunks run, and where they are stored.

    Attributes
    ----------
    jobs : int, optional
        Local worker processes (default: all cores). Results are identical to jobs=1.
    scheduler : str or distributed.Client, optional
        Address (``tcp://host:port``) of a Dask distributed scheduler, or a Client; the FMU is shipped
        to the workers.
    out : path-like, optional
        Directory: chunks stream to ``out/chunks``, the final files land in ``out``.
    resume : bool
        Finish an interrupted run in ``out`` (nothing finished is recomputed).
    progress : bool, optional
        Progress bar (default: only on a terminal).
    force : bool
        Replace a run already in ``out``. Nothing of the old run is deleted before the new run's first
        chunk is written (:class:`~gearfmu.store.ChunkStore`). Excludes ``resume``.
    allow_large : bool
        Run a grid whose result arrays exceed :data:`gearfmu.validation.MEMORY_BUDGET` (refused otherwise).
    """

    jobs: int | None = None
    scheduler: Any = None
    out: str | os.PathLike[str] | None = None
    resume: bool = False
    progress: bool | None = None
    force: bool = False
    allow_large: bool = False

    def __post_init__(self) -> None:
        if self.resume and self.force:
            raise ValueError("--resume and --force exclude each other: --resume finishes the run in the "
                             "directory, --force replaces it")
        if self.jobs is not None and int(self.jobs) < 1:
            raise ValueError(f"jobs = {self.jobs} is invalid: it must be >= 1")
        if isinstance(self.scheduler, str):
            _check_address(self.scheduler)

    @property
    def out_path(self) -> Path | None:
        """``out`` as a Path (None without one)."""
        return Path(self.out) if self.out is not None else None


def split_options(settings: Settings | None, execution: Execution | None,
                  options: Mapping[str, Any]) -> tuple[Settings, Execution]:
    """Build the Settings and Execution of a call from objects and/or keyword options.

    ``options`` may name any field of either (``transient=``, ``jobs=``, ``out=`` ...); they override
    the given objects. An unknown option is a TypeError that lists the valid ones.
    """
    s_fields = {f.name for f in dataclasses.fields(Settings)}
    e_fields = {f.name for f in dataclasses.fields(Execution)}
    unknown = set(options) - s_fields - e_fields
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(sorted(unknown))}; valid: "
                        f"{', '.join(sorted(s_fields | e_fields))}")
    s = dataclasses.replace(settings or Settings(), **{k: v for k, v in options.items() if k in s_fields})
    e = dataclasses.replace(execution or Execution(), **{k: v for k, v in options.items() if k in e_fields})
    return s, e


@dataclass(frozen=True)
class Chunk:
    """One unit of work: ``values`` of ``param`` in order, all other parameters ``fixed``.

    Attributes
    ----------
    index : int
        Position in the run (the chunk file's number).
    param : str
        The swept parameter.
    values : tuple of float
    fixed : dict
        Every other parameter (without the initial state).
    state : tuple of float
        Initial state of the first value.
    settings : Settings
    follow : bool
        Start each value from the final state of the previous one.
    after : int, optional
        Index of the chunk whose final state this one starts from (a follow chain).
    keep_points : bool
        Return the section points (maps only need exponents and labels).
    slot : tuple of int
        Where the results go in the assembled arrays (e.g. (start, first value) or (row, first value)).
    """

    index: int
    param: str
    values: tuple[float, ...]
    fixed: Mapping[str, float]
    state: tuple[float, ...]
    settings: Settings
    follow: bool = False
    after: int | None = None
    keep_points: bool = True
    slot: tuple[int, ...] = ()


@dataclass(frozen=True)
class ChunkResult:
    """The outcome of a chunk of n values.

    Attributes
    ----------
    points : ndarray (n, record, d)
        Section points (NaN where a run became unbounded; record = 0 without ``keep_points``).
    exponents : ndarray (n, 2)
    period : ndarray (n,) of int
        Period for periodic motion, 0 otherwise.
    motion : ndarray (n,) of str
        ``"invalid"`` where the FMU refused the parameter set (e.g. thermal interference).
    final : ndarray (d,)
        The state the chunk ended in (the start of a following chunk).
    message : ndarray (n,) of str
        Why a value is invalid (the FMU's message); empty for the others.
    """

    points: np.ndarray
    exponents: np.ndarray
    period: np.ndarray
    motion: np.ndarray
    final: np.ndarray
    message: np.ndarray

    def arrays(self) -> dict[str, np.ndarray]:
        """Return the arrays as stored in a chunk file."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray]) -> ChunkResult:
        """Read back what :meth:`arrays` wrote."""
        return cls(**{f.name: arrays[f.name] for f in dataclasses.fields(cls)})


# ---------------------------------------------------------------------------- workers

_WORKER_FMUS: dict[str, Any] = {}  # per worker process: FMU path or sha256 -> GearFMU


def _worker_fmu(fmu: str | bytes) -> Any:
    """Return this process's instance of ``fmu`` (a path, or the archive's bytes shipped by Dask)."""
    from .fmu import GearFMU

    if _WORKER_FMUS.get("pid") != os.getpid():  # inherited through fork: start a cache of our own
        _WORKER_FMUS.clear()
        _WORKER_FMUS["pid"] = os.getpid()
    key = hashlib.sha256(fmu).hexdigest() if isinstance(fmu, bytes) else fmu
    if key not in _WORKER_FMUS:
        path = fmu
        if isinstance(fmu, bytes):
            path = Path(tempfile.gettempdir()) / f"gearfmu-worker-{key[:16]}.fmu"
            if not path.is_file():
                atomic_write(path, lambda tmp: tmp.write_bytes(fmu))
        _WORKER_FMUS[key] = GearFMU(path, instance_name=f"worker-{os.getpid()}")
    return _WORKER_FMUS[key]


def run_chunk(fmu: str | bytes, chunk: Chunk) -> ChunkResult:
    """Run one chunk (a worker task)."""
    g = _worker_fmu(fmu)
    st = chunk.settings
    n, d = len(chunk.values), len(chunk.state)
    rec = st.record if chunk.keep_points else 0
    points = np.full((n, rec, d), np.nan)
    lam = np.full((n, 2), np.nan)
    period = np.zeros(n, dtype=np.int64)
    motion = np.empty(n, dtype="U16")
    messages = [""] * n
    state = list(chunk.state)
    for i, value in enumerate(chunk.values):
        params = g.model.with_state(dict(chunk.fixed), state)
        params[chunk.param] = float(value)  # the swept value wins (basins sweep a component of the initial state)
        try:
            run, m, p = classified_run(g, params, st.transient, st.record, st.max_period, st.ptol, st.chaos_margin)
        except FMUError as exc:  # this value only (e.g. thermal interference): recorded, the rest runs
            motion[i] = "invalid"
            messages[i] = exc.messages[-1] if exc.messages else str(exc)
            continue
        if rec:
            points[i, : len(run.points)] = run.points
        lam[i] = run.exponents
        period[i] = p or 0
        motion[i] = m
        if chunk.follow and not run.unbounded:
            state = [float(x) for x in run.final]
    return ChunkResult(points, lam, period, motion, np.array(state), np.array(messages, dtype=str))


# ---------------------------------------------------------------------------- executors


class _Serial:
    """Runs each task at once in this process."""

    capacity = 1

    def submit(self, fn: Callable[..., Any], *args: Any) -> Future[Any]:
        f: Future[Any] = Future()
        try:
            f.set_result(fn(*args))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            f.set_exception(exc)
        return f

    def wait_any(self, pending: Sequence[Any]) -> Any:
        return next(iter(pending))

    def fmu_arg(self, fmu_file: Path) -> Any:
        return str(fmu_file)

    def shutdown(self, wait: bool = True) -> None:
        pass


def _orphan_watch(parent: int) -> None:
    """Pool worker initializer: exit as soon as the process that started the pool is gone.

    A SIGKILLed master cannot tell its workers to stop, and they would run on (re-parented) forever. A
    daemon thread checks the parent every 0.5 s; FMU calls release the GIL, so it fires mid-doStep too.
    """
    import signal
    import threading
    import time

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the master's to handle (it reports once)

    def watch() -> None:
        while True:
            time.sleep(0.5)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=watch, name="gearfmu-orphan-watch", daemon=True).start()


class _Pool(_Serial):
    """A local process pool (fork on Linux), workers without BLAS threads."""

    def __init__(self, jobs: int) -> None:
        import multiprocessing as mp

        # Workers are single-threaded FMU loops: keep BLAS thread pools (which
        # spin and steal the cores) out of them unless the user asked for them.
        saved = {k: os.environ.get(k) for k in _THREAD_VARS}
        for k in _THREAD_VARS:
            os.environ.setdefault(k, "1")
        try:
            # fork starts workers in milliseconds; spawn elsewhere (and where fork is unavailable)
            method = "fork" if sys.platform.startswith("linux") else "spawn"
            self.pool = ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context(method),
                                            initializer=_orphan_watch, initargs=(os.getpid(),))
            self.pool.submit(int).result()  # start the workers with this environment
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
        self.capacity = 2 * jobs

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        return self.pool.submit(fn, *args)

    def wait_any(self, pending: Sequence[Any]) -> Any:
        return next(iter(cf_wait(set(pending), return_when=FIRST_COMPLETED).done))

    def shutdown(self, wait: bool = True) -> None:
        # wait=False after a failure or Ctrl-C: running chunks are abandoned, and the workers exit by
        # themselves once this process is gone (_orphan_watch)
        if not wait:  # abandon the running chunks now (a stored run resumes from the finished ones)
            for proc in list((getattr(self.pool, "_processes", None) or {}).values()):
                proc.terminate()
        self.pool.shutdown(wait=wait, cancel_futures=True)


DASK_CONNECT_TIMEOUT = 5.0  # seconds: an unreachable scheduler fails fast, naming its address


_HOST = r"(?:\[[0-9a-fA-F:.]+\]|[A-Za-z0-9_.-]+)"
#: What a Dask scheduler address looks like: ``tcp://HOST[:PORT]`` (any scheme) or ``HOST:PORT``.
_ADDRESS = re.compile(rf"^(?:[a-z][a-z0-9+]*://{_HOST}(?::\d{{1,5}})?|{_HOST}:\d{{1,5}})$")


def _check_address(address: Any) -> None:
    """Refuse what cannot be a scheduler address before dask sees it (dask's own failures on such text vary)."""
    if not _ADDRESS.match(str(address)):
        raise ValueError(f"invalid Dask scheduler address {str(address)!r}: give tcp://HOST:PORT "
                         "(e.g. tcp://127.0.0.1:8786)")


class _Dask(_Serial):
    """An existing Dask distributed cluster (by address or Client)."""

    def __init__(self, address: Any) -> None:
        try:
            from distributed import Client
        except ImportError as exc:  # pragma: no cover - depends on the extra
            raise ImportError("scheduler= needs dask.distributed: pip install 'gearfmu[distributed]'") from exc
        self.own = not hasattr(address, "submit")
        if self.own:
            _check_address(address)
            try:
                self.client = Client(address, timeout=DASK_CONNECT_TIMEOUT)
            except ValueError as exc:
                raise ValueError(f"invalid Dask scheduler address {address!r}: {exc}") from None
            except (OSError, TimeoutError) as exc:
                raise ConnectionError(f"cannot reach the Dask scheduler at {address} within "
                                      f"{DASK_CONNECT_TIMEOUT:g} s ({exc})") from None
            except Exception as exc:  # noqa: BLE001 - dask's own failures (e.g. its IO loop not starting)
                raise ConnectionError(f"cannot start a Dask client for {address}: "
                                      f"{type(exc).__name__} {exc}".rstrip()) from None
        else:
            self.client = address
        self.capacity = 2 * len(self.client.nthreads())

    def submit(self, fn: Callable[..., Any], *args: Any) -> Any:
        return self.client.submit(fn, *args, pure=False)

    def wait_any(self, pending: Sequence[Any]) -> Any:
        from distributed import wait

        return next(iter(wait(list(pending), return_when="FIRST_COMPLETED").done))

    def fmu_arg(self, fmu_file: Path) -> Any:
        return self.client.scatter(fmu_file.read_bytes(), broadcast=True)

    def shutdown(self, wait: bool = True) -> None:
        if self.own:
            self.client.close()


def make_executor(jobs: int | None, scheduler: Any, tasks: int) -> _Serial:
    """Return the executor for ``tasks`` chunks: Dask with a scheduler, a process pool for jobs > 1, else serial.

    Every executor has ``submit``, ``wait_any``, ``capacity`` (the chunks kept in flight, so that memory
    stays flat however long the run), ``fmu_arg`` and ``shutdown``.
    """
    if scheduler is not None:
        return _Dask(scheduler)
    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    if jobs > 1 and tasks > 1:
        return _Pool(min(jobs, tasks))
    return _Serial()


# ---------------------------------------------------------------------------- scheduling


@dataclass
class _Schedule:
    """Which chunks are done, waiting or in flight."""

    chunks: Sequence[Chunk]
    results: list[ChunkResult | None]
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
        return dataclasses.replace(chunk, state=tuple(float(s) for s in prev.final), after=None)


def run_chunks(chunks: Sequence[Chunk], fmu_file: Path, execution: Execution, store: ChunkStore | None,
               desc: str) -> list[ChunkResult]:
    """Run ``chunks`` (``chunks[i].index == i``) and return their results in order.

    Finished chunks found in ``store`` are not recomputed; every chunk that finishes is saved there
    at once.
    """
    from tqdm.auto import tqdm

    results = [None if store is None else _stored(store, c) for c in chunks]
    sched = _Schedule(chunks, results)
    total = sum(len(c.values) for c in chunks)
    done = total - sum(len(chunks[i].values) for i in sched.waiting)
    ex = make_executor(execution.jobs, execution.scheduler, len(sched.waiting))
    bar = tqdm(total=total, initial=done, disable=None if execution.progress is None else not execution.progress,
               unit="value", desc=desc, dynamic_ncols=True)
    finished = False
    try:
        fmu_arg = ex.fmu_arg(fmu_file)
        while sched.waiting or sched.pending:
            for chunk in sched.ready(ex.capacity - len(sched.pending)):
                sched.pending[ex.submit(run_chunk, fmu_arg, sched.start_of(chunk))] = chunk.index
                sched.waiting.remove(chunk.index)
            if not sched.pending:
                raise RuntimeError("sweep: a chunk waits on a chunk that never ran")
            f = ex.wait_any(list(sched.pending))
            i = sched.pending.pop(f)
            results[i] = _result(f, store)
            if store is not None:
                store.save(i, results[i].arrays(), chunks[i].values)  # type: ignore[union-attr]
            bar.update(len(chunks[i].values))
        finished = True
    finally:
        bar.close()
        for f in sched.pending:
            f.cancel()
        ex.shutdown(wait=finished)
    return [r for r in results if r is not None]


def _result(f: Future[Any], store: ChunkStore | None) -> ChunkResult:
    """Return the result of a finished task; a dead worker (broken pool, Dask KilledWorker) is :class:`WorkerLost`."""
    from concurrent.futures.process import BrokenProcessPool

    try:
        return f.result()
    except BaseException as exc:
        if not (isinstance(exc, BrokenProcessPool) or type(exc).__name__ == "KilledWorker"):
            raise
        kept = (f"the finished chunks are kept in {store.chunk_dir} — rerun with --resume (resume=True) to finish"
                if store is not None else "nothing was stored (no out directory)")
        raise WorkerLost(f"a worker process died during the run (killed, or out of memory?); {kept}") from None


def _stored(store: ChunkStore, chunk: Chunk) -> ChunkResult | None:
    """Return the stored result of ``chunk`` if a usable one exists (else None: it is recomputed)."""
    arrays = store.load(chunk.index, chunk.values)
    if arrays is None:
        return None
    n = len(chunk.values)
    try:
        res = ChunkResult.from_arrays(arrays)
    except (KeyError, TypeError):
        return store.reject(chunk.index, "incomplete (arrays missing)")
    if any(len(a) != n for a in (res.points, res.exponents, res.period, res.motion, res.message)):
        return store.reject(chunk.index, f"inconsistent (arrays not of its {n} values)")
    return res
