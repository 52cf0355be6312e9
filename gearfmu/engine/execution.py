"""Where the work of a grid runs: the Execution object, the executors (serial, local processes, Dask) and their workers.

:func:`make_executor` returns the executor an :class:`Execution` names: serial, a local process pool (fork on
Linux, workers without BLAS threads, which exit when their master dies) or an existing Dask cluster. Each
worker process keeps one FMU instance per FMU (:func:`worker_fmu`), reused with ``reset`` from task to task.
:func:`task_result` turns a dead worker into :class:`WorkerLost`. The engine (:mod:`gearfmu.engine.grid`) schedules
the chunks of a grid on them; nothing here knows an analysis.
"""

from __future__ import annotations

import hashlib
import os
import re
import sys
import tempfile
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor
from concurrent.futures import wait as cf_wait
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..files import atomic_write
from ..fmi.fmu import GearFMU
from .store import ChunkStore

__all__ = ["Execution", "WorkerLost", "kept", "make_executor", "on_instance", "task_result", "worker_fmu"]

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


class WorkerLost(RuntimeError):
    """A worker process died under a run (killed, out of memory); the finished chunks are kept."""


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
        chunk is written (:class:`~gearfmu.engine.store.ChunkStore`). Excludes ``resume``.
    allow_large : bool
        Run a grid whose result arrays exceed :data:`gearfmu.fmi.validation.MEMORY_BUDGET` (refused otherwise).
    executor : object, optional
        An executor kept open across the grids of one analysis (:func:`kept`); not set by hand.
    """

    jobs: int | None = None
    scheduler: Any = None
    out: str | os.PathLike[str] | None = None
    resume: bool = False
    progress: bool | None = None
    force: bool = False
    allow_large: bool = False
    executor: Any = field(default=None, compare=False, repr=False)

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


# ---------------------------------------------------------------------------- workers

_WORKER_FMUS: dict[str, Any] = {}  # per worker process: FMU path or sha256 -> GearFMU


def worker_fmu(fmu: str | bytes | GearFMU) -> Any:
    """Return this process's instance of ``fmu`` (a path, or the archive's bytes shipped by Dask).

    Parameters
    ----------
    fmu : str, bytes or GearFMU
        The FMU's path, or its bytes; or an instance, returned as it is (:func:`on_instance`).

    Returns
    -------
    GearFMU
        The process's instance (made once, then reused).
    """
    if isinstance(fmu, GearFMU):  # an analysis that runs on its own instance (on_instance)
        return fmu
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

    def lost(self, f: Any) -> bool:
        """Return whether a finished task was lost with its worker and may be submitted again (never here)."""
        return False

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


class _OnInstance(_Serial):
    """Runs each task at once on one given instance (whose ``integrated`` time then counts every task)."""

    def __init__(self, fmu: GearFMU) -> None:
        self.fmu = fmu

    def fmu_arg(self, fmu_file: Path) -> Any:
        return self.fmu


def on_instance(fmu: GearFMU) -> Execution:
    """Return an execution that runs every grid of an analysis in this process on ``fmu`` itself.

    For a caller that accounts for the work an analysis does through the instance's ``integrated`` time (the
    boundary method of probabilities).

    Parameters
    ----------
    fmu : GearFMU
        The instance.

    Returns
    -------
    Execution
        One job, no progress bar, its executor the instance.
    """
    return Execution(jobs=1, progress=False, executor=_OnInstance(fmu))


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
        from concurrent.futures import CancelledError

        from distributed import wait

        try:
            return next(iter(wait(list(pending), return_when="FIRST_COMPLETED").done))
        except CancelledError:  # a task cancelled by the scheduler (its worker or its data gone): hand it back
            return next(f for f in pending if f.status == "cancelled")

    def lost(self, f: Any) -> bool:
        """Return whether a task was lost with a worker (cancelled, or killed its workers) and can run again."""
        if f.status == "cancelled":
            return True
        return f.status == "error" and type(f.exception()).__name__ == "KilledWorker"

    def fmu_arg(self, fmu_file: Path) -> Any:
        return self.client.scatter(fmu_file.read_bytes(), broadcast=True)

    def shutdown(self, wait: bool = True) -> None:
        if self.own:
            self.client.close()


def make_executor(jobs: int | None, scheduler: Any, tasks: int) -> _Serial:
    """Return the executor for ``tasks`` chunks: Dask with a scheduler, a process pool for jobs > 1, else serial.

    Every executor has ``submit``, ``wait_any``, ``capacity`` (the chunks kept in flight, so that memory
    stays flat however long the run), ``fmu_arg`` and ``shutdown``.

    Parameters
    ----------
    jobs : int, optional
        Local processes (None: all cores).
    scheduler : str or Client, optional
        A Dask scheduler address or client.
    tasks : int
        Chunks to run.

    Returns
    -------
    executor
        A serial, process-pool or Dask executor.
    """
    if scheduler is not None:
        return _Dask(scheduler)
    jobs = (os.cpu_count() or 1) if jobs is None else jobs
    if jobs > 1 and tasks > 1:
        return _Pool(min(jobs, tasks))
    return _Serial()


@contextmanager
def kept(execution: Execution) -> Iterator[Execution]:
    """Yield ``execution`` with one executor that every grid run under it uses (an analysis of many phases).

    The local workers (and their FMU instances) then start once for the whole analysis, not once per phase; there
    are ``jobs`` of them, at most one per core.

    Parameters
    ----------
    execution : Execution
        Jobs, scheduler, ...

    Yields
    ------
    Execution
        The same, with its ``executor`` set (shut down when the block ends).
    """
    if execution.executor is not None:
        yield execution
        return
    # one worker per core at most: the executor serves every phase, and a phase's tasks are CPU-bound (a pool of
    # `jobs` workers would start that many processes, however large jobs is)
    cores = os.cpu_count() or 1
    ex = make_executor(None if execution.jobs is None else min(int(execution.jobs), cores), execution.scheduler, cores)
    ex.phases = {}  # phase name -> how many of that name have run (gearfmu.analysis.grids.tasks.phase_name)
    finished = False
    try:
        yield replace(execution, executor=ex)
        finished = True
    finally:
        ex.shutdown(wait=finished)


def task_result(f: Future[Any], store: ChunkStore | None) -> Any:
    """Return the result of a finished task; a dead worker (broken pool, Dask KilledWorker) is :class:`WorkerLost`.

    Parameters
    ----------
    f : Future
        The finished task.
    store : ChunkStore, optional
        The run's chunk store (for the message).

    Returns
    -------
    object
        The task's result.

    Raises
    ------
    WorkerLost
        The worker process died.
    """
    from concurrent.futures.process import BrokenProcessPool

    try:
        return f.result()
    except BaseException as exc:
        if not (isinstance(exc, BrokenProcessPool) or type(exc).__name__ == "KilledWorker"):
            raise
        kept = (f"the finished chunks are kept in {store.chunk_dir} — rerun with --resume (resume=True) to finish"
                if store is not None else "nothing was stored (no out directory)")
        raise WorkerLost(f"a worker process died during the run (killed, or out of memory?); {kept}") from None
