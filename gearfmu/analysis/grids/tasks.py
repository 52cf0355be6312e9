"""Work that is no grid point — a continuation, a curve, an attractor's re-simulation — on the grid engine.

An analysis made of pieces that are not points of a parameter grid (the regimes' orbit-grid rows, seed lines and
curves; a census's attractor re-simulations) hands them to :func:`run_tasks` as a list of :class:`Task` objects:
small picklable objects whose call runs the piece on a worker's FMU instance and returns its result as text
(JSON, or :meth:`gearfmu.engine.trace.Trace.to_text` for arrays, bit for bit). The engine runs them like the
points of a grid, along an axis of task indices that the worker reads itself: on every local core or a Dask
cluster, each finished piece on disk at once (``out/chunks/<phase>-<k>/``), an interrupted run resumed without
recomputing a finished piece, a piece the FMU refuses recorded with its message. The result does not depend on
the executor: a task computes the same text wherever it runs.
"""

from __future__ import annotations

import hashlib
import pickle
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from ...engine.execution import Execution
from ...engine.grid import Axis, Field, Grid, run_grid
from ...fmi.fmu import FMULike, GearFMU
from ...fmi.model import Model

__all__ = ["TASK", "Task", "TaskResult", "Tasks", "digest", "phase_name", "run_tasks"]

#: The axis of task indices (read by the worker itself, not a model variable).
TASK = "task"


class Task(Protocol):
    """One piece of work (picklable: it travels to the worker processes).

    Parameters
    ----------
    *args, **kwargs
        A protocol: not instantiated itself.
    """

    def __call__(self, fmu: GearFMU) -> str:
        """Run the piece on ``fmu`` (the worker's instance) and return its result as text."""


@dataclass(frozen=True)
class Tasks:
    """The engine's worker for tasks: the grid point ``task = k`` runs ``settings[k]``.

    Every task is one chunk (a task is long beside the engine's per-chunk cost, and the pieces balance).

    Parameters
    ----------
    own : tuple of str
        The axis the worker reads itself (:data:`TASK`).
    points_per_chunk : int
        One task per chunk.
    """

    own: tuple[str, ...] = (TASK,)
    points_per_chunk: int = 1

    def fields(self, model: Model, settings: Any) -> dict[str, Field]:
        """Return the one field: the task's text.

        Parameters
        ----------
        model : Model
            The model (unused: a task returns text).
        settings : sequence of Task
            The tasks.

        Returns
        -------
        dict
            ``{"result": text}``.
        """
        return {"result": Field((), "U", "")}

    def options(self, model: Model) -> dict[str, float]:
        """Return no parameter values (a task sets its own).

        Parameters
        ----------
        model : Model
            The model.

        Returns
        -------
        dict
            Empty.
        """
        return {}

    def chunk_settings(self, settings: Sequence[Task], values: Sequence[Sequence[float]]) -> dict[int, Task]:
        """Return the tasks of one chunk (by index), so that a chunk carries only its own to the worker.

        Parameters
        ----------
        settings : sequence of Task
            Every task.
        values : sequence of (float,)
            The chunk's task indices.

        Returns
        -------
        dict
            Index → task.
        """
        return {int(v[0]): settings[int(v[0])] for v in values}

    def __call__(self, fmu: GearFMU, params: dict[str, float], settings: Mapping[int, Task]
                 ) -> tuple[Mapping[str, Any], None]:
        """Run task ``params["task"]`` of ``settings``.

        Parameters
        ----------
        fmu : GearFMU
            The worker's instance.
        params : dict
            The point: its ``task`` index (the model's values are the task's own business).
        settings : mapping
            The chunk's tasks by index (:meth:`chunk_settings`).

        Returns
        -------
        fields : dict
            ``{"result": text}``.
        final : None
            No state to follow.
        """
        return {"result": settings[int(params[TASK])](fmu)}, None


@dataclass(frozen=True)
class TaskResult:
    """What one task gave: its text, or the FMU's message where the FMU refused it.

    Attributes
    ----------
    text : str
        The task's result ("" where it was refused).
    message : str
        The FMU's message ("" where the task ran).
    """

    text: str
    message: str

    @property
    def ok(self) -> bool:
        """Whether the task ran."""
        return not self.message


def digest(tasks: Sequence[Task]) -> str:
    """Return a digest of a phase's tasks (recorded in its ``run.json``: a resume never reads another phase's chunks).

    Parameters
    ----------
    tasks : sequence of Task
        The tasks.

    Returns
    -------
    str
        32 hex digits.
    """
    return hashlib.sha256(pickle.dumps(list(tasks), protocol=4)).hexdigest()[:32]


def phase_name(name: str, execution: Execution | None) -> str:
    """Return the folder of the next phase called ``name`` of an analysis: ``name-k``, its k-th such phase.

    The count is kept on the executor the analysis keeps open (:func:`gearfmu.engine.execution.kept`), so that the
    phases of a run are numbered in the order they run, the same order in a resumed run.

    Parameters
    ----------
    name : str
        The phase (``"rows"``, ``"walks"``, ...).
    execution : Execution, optional
        The analysis's execution.

    Returns
    -------
    str
        E.g. ``"walks-3"``.
    """
    held = execution.executor if execution is not None else None
    phases = getattr(held, "phases", None)
    if phases is None:
        return f"{name}-0"
    k = phases.get(name, 0)
    phases[name] = k + 1
    return f"{name}-{k}"


def run_tasks(name: str, tasks: Sequence[Task], *, fmu: FMULike = None, execution: Execution | None = None,
              metadata: Mapping[str, Any] | None = None, config: Mapping[str, Any] | None = None
              ) -> list[TaskResult]:
    """Run ``tasks`` as one phase of an analysis on the grid engine and return their results in order.

    Parameters
    ----------
    name : str
        The phase; with ``execution.out`` its chunks go to ``out/chunks/<name>-<k>/`` (the analysis's k-th phase
        of that name, :func:`phase_name`; the analysis has set ``out`` up: :func:`gearfmu.engine.rundir.staged`).
    tasks : sequence of Task
        The pieces.
    fmu : model name, FMU path or GearFMU, optional
        The FMU the workers run them on.
    execution : Execution, optional
        Jobs, scheduler, out (resume is per phase: a phase begun in ``out`` is continued).
    metadata : mapping, optional
        The analysis's provenance (recorded in the phase's ``run.json``).
    config : mapping, optional
        What else the phase's ``run.json`` records.

    Returns
    -------
    list of TaskResult
        One per task, in order.
    """
    if not tasks:
        return []
    grid = Grid((Axis.of(TASK, range(len(tasks))),))
    res = run_grid(grid, Tasks(), {}, fmu=fmu, settings=tuple(tasks), execution=execution, metadata=metadata,
                   config={**(config or {}), "tasks": digest(tasks)}, part=phase_name(name, execution))
    return [TaskResult(str(t), str(m)) for t, m in zip(res.fields["result"], res.message, strict=True)]
