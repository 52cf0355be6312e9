"""The grid engine: any worker over any product of axes, on all local cores or a Dask cluster, streamed to disk.

:mod:`~gearfmu.engine.grid` (axes, grids, chunks, :func:`~gearfmu.engine.grid.run_grid`, the one
:class:`~gearfmu.engine.grid.GridResult`), :mod:`~gearfmu.engine.execution` (where chunks run) and
:mod:`~gearfmu.engine.store` (the chunk store of a resumable run). It sits on :mod:`gearfmu.fmi` and knows no
analysis: the analyses (:mod:`gearfmu.analysis`) hand it their workers.
"""

from .execution import Execution, WorkerLost
from .grid import Axis, Field, Grid, GridResult, Worker, run_grid

__all__ = ["Axis", "Execution", "Field", "Grid", "GridResult", "Worker", "WorkerLost", "run_grid"]
