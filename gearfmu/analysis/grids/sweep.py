"""Parameter sweeps and 2-D maps: the classify worker over a grid on the engine (:mod:`gearfmu.engine.grid`).

A sweep is the grid (starts) x (values) and a map the grid (py) x (px), run by
:func:`gearfmu.engine.grid.run_grid` with the :class:`gearfmu.analysis.grids.workers.Classify` worker on the executor
the :class:`~gearfmu.engine.execution.Execution` names, chunks streamed to ``DIR/chunks/``, so an interrupted run (even
SIGKILL) resumes with ``resume=True`` without recomputing finished chunks, and the final files are
byte-identical to those of an uninterrupted run. :class:`SweepResult` and :class:`MapResult` are views over
the engine's :class:`~gearfmu.engine.grid.GridResult` with the names of the paper's quantities. Results do not
depend on the executor: every value starts from a fresh reset (or, with ``follow=True``, from the exact final
state of the previous value).
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.execution import Execution
from ...engine.grid import Axis, Grid, GridResult, is_grid_file, run_grid
from ...engine.rundir import require_values, staged
from ...engine.trace import npz_path
from ...files import csv_number
from ...fmi.fmu import FMULike, fmu_file, load_model
from ...fmi.model import Model
from ...fmi.validation import check_result_size, grid_bytes
from ..labels.motion import label_runs, motion_label
from ..settings import Settings, split_options
from .workers import Classify, section_field

__all__ = ["SETTLED_FIELDS", "Interval", "Intervals", "MapResult", "SweepResult", "default_starts", "map2d",
           "rounded_grid", "sweep"]

#: The per-point fields of a settled label, saved with a sweep where it has them.
SETTLED_FIELDS = ("settled", "transient", "spread", "guess")


# ---------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Interval:
    """A run of equal labels along a sweep, like a row of the paper's Tables 1-3.

    Parameters
    ----------
    start, stop : float
        The first and last swept value of the run.
    motion : str
        The label.
    period : int or None
        The period.
    """

    start: float
    stop: float
    motion: str
    period: int | None

    def __str__(self) -> str:
        return f"{self.start:10.5g} .. {self.stop:<10.5g} {motion_label(self.motion, self.period)}"


class Intervals(list[Interval]):
    """The intervals of a sweep (a list of :class:`Interval`) that prints as a table.

    Parameters
    ----------
    items : iterable of Interval
        The intervals.
    param : str
        The swept parameter (the table's heading).
    """

    def __init__(self, items: Iterable[Interval] = (), param: str = "value") -> None:
        super().__init__(items)
        self.param = param

    def __str__(self) -> str:
        head = f"{self.param + ' from':>10s}    {'to':<10s} motion"
        return "\n".join([head, *(str(iv) for iv in self)])


class SweepResult:
    """Everything a sweep computed, as plain arrays: a view over its :class:`~gearfmu.engine.grid.GridResult`.

    Shapes: ``n`` values, ``S`` starts, ``record`` section points.

    Attributes
    ----------
    grid : GridResult
        The engine's result: axes (starts, values), fields ``exponents``, ``period``, ``motion`` and
        ``section_<state>`` (shape (S, n, ...)), messages, metadata.
    param : str
        The swept parameter.
    values : ndarray (n,)
    starts : ndarray (S, d)
        Initial states of the starts.
    poincare_x, poincare_v : ndarray (n, S, record)
        Section points of the first and second state variable (NaN where a run became unbounded);
        :meth:`section` gives those of any state variable.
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

    def __init__(self, grid: GridResult) -> None:
        self.grid = grid

    def _t(self, name: str) -> np.ndarray:
        return np.swapaxes(self.grid.fields[name], 0, 1)

    @property
    def state(self) -> tuple[str, ...]:
        """The state variables, in order (their section points are ``section(name)``)."""
        prefix = section_field("")
        return tuple(k[len(prefix):] for k in self.grid.fields if k.startswith(prefix))

    @property
    def param(self) -> str:
        """The swept parameter."""
        return self.grid.axes[1].names[0]

    @property
    def values(self) -> np.ndarray:
        """The swept values, shape (n,)."""
        return self.grid.axes[1].values[:, 0]

    @property
    def starts(self) -> np.ndarray:
        """The initial states of the starts, shape (S, d)."""
        return self.grid.axes[0].values

    def section(self, name: str | None = None) -> np.ndarray:
        """Return the section points of one state variable, or of all of them.

        Parameters
        ----------
        name : str, optional
            A state variable (default: all).

        Returns
        -------
        ndarray
            Shape (n, S, record) for one variable, (n, S, record, d) for all.
        """
        if name is not None:
            return self._t(section_field(name))
        return np.stack([self._t(section_field(n)) for n in self.state], axis=-1)

    @property
    def poincare_x(self) -> np.ndarray:
        """Section points of the first state variable, shape (n, S, record)."""
        return self.section(self.state[0])

    @property
    def poincare_v(self) -> np.ndarray:
        """Section points of the second state variable, shape (n, S, record)."""
        return self.section(self.state[1])

    @property
    def lambda_max(self) -> np.ndarray:
        """The largest Lyapunov exponent of each point."""
        return self._t("exponents")[..., 0]

    @property
    def lambda_2(self) -> np.ndarray:
        """The second Lyapunov exponent, shape (n, S)."""
        return self._t("exponents")[..., 1]

    @property
    def period(self) -> np.ndarray:
        """The period of each point (0 where not periodic)."""
        return self._t("period")

    @property
    def motion(self) -> np.ndarray:
        """The motion label of each point (``"invalid"`` where the FMU refused it)."""
        return self._t("motion")

    @property
    def metadata(self) -> dict[str, Any]:
        """The provenance (every parameter value, the settings, the FMU's sha256, versions)."""
        return self.grid.metadata

    @property
    def message(self) -> np.ndarray:
        """Why a point is invalid (empty where it is valid)."""
        return np.swapaxes(self.grid.message, 0, 1)

    @property
    def settled(self) -> np.ndarray | None:
        """With ``settle``: whether each point's label settled, shape (n, S); None without."""
        return self._t("settled") if "settled" in self.grid.fields else None

    def take(self, values: Sequence[int] | slice | None = None, starts: Sequence[int] | slice | None = None
             ) -> SweepResult:
        """Return a sweep of some of the values and starts (index arrays or slices, in the order given).

        Parameters
        ----------
        values : sequence of int or slice, optional
            Indices of the values (default: all).
        starts : sequence of int or slice, optional
            Indices of the starts (default: all).

        Returns
        -------
        SweepResult
            A sweep over the chosen values and starts.
        """
        iv = slice(None) if values is None else values
        js = slice(None) if starts is None else starts
        g = self.grid
        ax_s = Axis(g.axes[0].names, g.axes[0].values[js])
        ax_v = Axis(g.axes[1].names, g.axes[1].values[iv])
        fields = {k: a[js][:, iv] for k, a in g.fields.items()}
        return SweepResult(GridResult((ax_s, ax_v), fields, g.message[js][:, iv], g.metadata))

    def invalid(self, start: int = 0) -> tuple[int, str]:
        """Return how many values of ``start`` are invalid and the first one's message (``""`` if none).

        Parameters
        ----------
        start : int
            The start's index.

        Returns
        -------
        count : int
            Values the FMU refused.
        message : str
            The first one's message (``""`` if none).
        """
        return _invalid_summary(self.motion[:, start], self.message[:, start] if self.message.size else None)

    def intervals(self, start: int = 0) -> Intervals:
        """Return the runs of consecutive values with the same (motion, period), for one start.

        Parameters
        ----------
        start : int
            The start's index.

        Returns
        -------
        Intervals
            A list of :class:`Interval` (``start``/``stop`` are the first and last swept values of each run)
            that prints as a table.
        """
        keys = [(str(m), int(p) or None) for m, p in zip(self.motion[:, start], self.period[:, start], strict=True)]
        return Intervals([Interval(a, b, m, p) for (m, p), a, b in label_runs(keys, self.values)],  # type: ignore[misc]
                         param=self.param)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write its :class:`~gearfmu.engine.grid.GridResult`: every state, exponent and field.

        The bytes are deterministic (:meth:`GridResult.save`).

        Parameters
        ----------
        path : str or path-like
            A directory (``sweep.npz`` is written there) or the ``.npz`` file (replaced atomically).

        Returns
        -------
        Path
            The file.
        """
        return self.grid.save(npz_path(path, "sweep", create=True), view="SweepResult")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> SweepResult:
        """Read a file written by :meth:`save`, or by gearfmu 0.1 (its own layout, read as it was written).

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file, or the directory holding ``sweep.npz``.

        Returns
        -------
        SweepResult
            The sweep as it was saved.

        Notes
        -----
        A gearfmu 0.1 file holds the section points of the first two state variables and two exponents only,
        named ``x`` and ``v`` whatever the model (the states beyond are not in it); its state names come from
        the model record where the file has one.
        """
        f = npz_path(path, "sweep")
        with np.load(f, allow_pickle=False) as z:
            if is_grid_file(z.files):
                return cls(GridResult.load(f))
            return cls(_legacy_sweep(z))

    def write_intervals(self, path: str | os.PathLike[str], start: int = 0) -> None:
        """Write ``intervals.csv`` (start, stop, motion, period).

        Parameters
        ----------
        path : str or path-like
            The CSV file.
        start : int
            The start's index.
        """
        with open(path, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["start", "stop", "motion", "period"])
            for iv in self.intervals(start):
                w.writerow([csv_number(iv.start), csv_number(iv.stop), iv.motion, iv.period or ""])


class MapResult:
    """An LLE / motion map over a parameter grid (shapes (ny, nx)): a view over its GridResult.

    Attributes
    ----------
    grid : GridResult
        Axes (py, px); fields ``exponents``, ``period``, ``motion``.
    px, py : str
    xvalues, yvalues : ndarray
    lambda_max, period, motion, message : ndarray (ny, nx)
    metadata : dict
    """

    def __init__(self, grid: GridResult) -> None:
        self.grid = grid

    @property
    def px(self) -> str:
        """The parameter along the map's x axis."""
        return self.grid.axes[1].names[0]

    @property
    def py(self) -> str:
        """The parameter along the map's y axis."""
        return self.grid.axes[0].names[0]

    @property
    def xvalues(self) -> np.ndarray:
        """Its values along x, shape (nx,)."""
        return self.grid.axes[1].values[:, 0]

    @property
    def yvalues(self) -> np.ndarray:
        """Its values along y, shape (ny,)."""
        return self.grid.axes[0].values[:, 0]

    @property
    def lambda_max(self) -> np.ndarray:
        """The largest Lyapunov exponent of each point."""
        return self.grid.fields["exponents"][..., 0]

    @property
    def period(self) -> np.ndarray:
        """The period of each point (0 where not periodic)."""
        return self.grid.fields["period"]

    @property
    def motion(self) -> np.ndarray:
        """The motion label of each point (``"invalid"`` where the FMU refused it)."""
        return self.grid.fields["motion"]

    @property
    def flanks(self) -> np.ndarray | None:
        """The flank class of each point (None: the map was made without ``flanks``)."""
        return self.grid.fields.get("flanks")

    @property
    def message(self) -> np.ndarray:
        """Why a point is invalid (empty where it is valid)."""
        return self.grid.message

    @property
    def metadata(self) -> dict[str, Any]:
        """The provenance (every parameter value, the settings, the FMU's sha256, versions)."""
        return self.grid.metadata

    def invalid(self) -> tuple[int, str]:
        """Return how many grid points are invalid and the first one's message (``""`` if none).

        Returns
        -------
        count : int
            Grid points the FMU refused.
        message : str
            The first one's message (``""`` if none).
        """
        return _invalid_summary(self.motion.ravel(), self.message.ravel() if self.message.size else None)

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write its :class:`~gearfmu.engine.grid.GridResult`: both exponents and every field.

        The bytes are deterministic (:meth:`GridResult.save`).

        Parameters
        ----------
        path : str or path-like
            A directory (``map.npz`` is written there) or the ``.npz`` file (replaced atomically).

        Returns
        -------
        Path
            The file.
        """
        return self.grid.save(npz_path(path, "map", create=True), view="MapResult")

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MapResult:
        """Read a file written by :meth:`save`, or by gearfmu 0.1 (its own layout: ``lambda_2`` is not in it).

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file, or the directory holding ``map.npz``.

        Returns
        -------
        MapResult
            The map as it was saved.
        """
        f = npz_path(path, "map")
        with np.load(f, allow_pickle=False) as z:
            if is_grid_file(z.files):
                return cls(GridResult.load(f))
            return cls(_legacy_map(z))


def _legacy_sweep(z: Any) -> GridResult:
    """Return the :class:`GridResult` of a gearfmu 0.1 ``sweep.npz`` (poincare_x/poincare_v, lambda_max/lambda_2)."""
    metadata = json.loads(str(z["metadata"]))
    message = z["message"] if "message" in z.files else np.full(z["motion"].shape, "")
    named = tuple(k.split("_", 1)[1] for k in ("poincare_x", "poincare_v"))  # as the file names them
    state = tuple((metadata.get("model") or {}).get("state") or named)[:2]
    starts = z["starts"]
    names = tuple(f"{n}0" for n in state)[: starts.shape[1]]
    fields = {"exponents": np.stack([z["lambda_max"], z["lambda_2"]], axis=-1).swapaxes(0, 1),
              "period": z["period"].T, "motion": z["motion"].T,
              section_field(state[0]): z["poincare_x"].swapaxes(0, 1),
              section_field(state[1]): z["poincare_v"].swapaxes(0, 1)}
    fields.update({k: z[k].swapaxes(0, 1) for k in SETTLED_FIELDS if k in z.files})
    axes = (Axis(names, starts), Axis((str(z["param"]),), z["values"].reshape(-1, 1)))
    return GridResult(axes, fields, message.T, metadata)


def _legacy_map(z: Any) -> GridResult:
    """Return the :class:`GridResult` of a gearfmu 0.1 ``map.npz`` (lambda_max only: lambda_2 reads NaN)."""
    message = z["message"] if "message" in z.files else np.full(z["motion"].shape, "")
    lam = z["lambda_max"]
    fields = {"exponents": np.stack([lam, np.full_like(lam, np.nan)], axis=-1), "period": z["period"],
              "motion": z["motion"], **({"flanks": z["flanks"]} if "flanks" in z.files else {})}
    axes = (Axis.of(str(z["py"]), z["yvalues"]), Axis.of(str(z["px"]), z["xvalues"]))
    return GridResult(axes, fields, message, json.loads(str(z["metadata"])))


def _invalid_summary(motion: np.ndarray, message: np.ndarray | None) -> tuple[int, str]:
    bad = np.flatnonzero(motion == "invalid")
    first = str(message[bad[0]]) if len(bad) and message is not None else ""
    return len(bad), first


def default_starts(n: int, *state: float) -> np.ndarray:
    """Return ``n`` initial states: ``state`` (default (0, 0)) first, then a Halton set over [-1.5, 1.5]^d.

    d is the number of components of ``state`` (bases 2, 3, 5, ... per component). Deterministic, so that
    multi-start runs are reproducible.

    Parameters
    ----------
    n : int
        Number of states.
    *state : float
        The first state (default (0, 0)).

    Returns
    -------
    ndarray, shape (n, d)
        The states.
    """
    first = tuple(float(x) for x in state) or (0.0, 0.0)
    bases = (2, 3, 5, 7, 11, 13, 17, 19)[: len(first)]

    def halton(i: int, base: int) -> float:
        f, r = 1.0, 0.0
        while i > 0:
            f /= base
            r += f * (i % base)
            i //= base
        return r

    pts = [first] + [tuple(-1.5 + 3 * halton(i, b) for b in bases) for i in range(1, n)]
    return np.array(pts[:n], dtype=float)


def _setup(fmu: FMULike, fixed: Mapping[str, float] | None, swept: Sequence[str]
           ) -> tuple[Model, dict[str, float], tuple[float, ...]]:
    """Return the model, every parameter not swept (without the initial state), and the start state."""
    model = load_model(fmu_file(fmu))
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
    return model, full, state


def _start_states(starts: int | Sequence[Sequence[float]] | None, state: tuple[float, ...]) -> np.ndarray:
    if starts is None:
        return np.array([state], dtype=float)
    if isinstance(starts, int | np.integer):
        if starts < 1:
            raise ValueError("starts must be >= 1")
        return default_starts(int(starts), *state)
    return np.asarray(starts, dtype=float).reshape(-1, len(state))


def rounded_grid(start: float, stop: float, num: int, digits: int = 12) -> np.ndarray:
    """Return ``linspace(start, stop, num)`` rounded to ``digits`` significant digits.

    ``linspace(0, 1, 101)[67]`` is 0.6699999999999999; rounded it is 0.67, the value a user means. The
    rounded values are the ones that run and are written, so what a file says is exactly what ran.

    Parameters
    ----------
    start, stop : float
        The range.
    num : int
        Number of values.
    digits : int
        Significant digits kept.

    Returns
    -------
    ndarray
        The values.
    """
    return np.array([float(f"{v:.{digits}g}") for v in np.linspace(start, stop, int(num))])


def _deprecated_fixed(params: Mapping[str, float] | None, options: dict[str, Any], what: str
                      ) -> Mapping[str, float] | None:
    """Take the old keyword ``fixed=`` out of ``options`` (with a DeprecationWarning) as ``params``."""
    if "fixed" not in options:
        return params
    import warnings

    warnings.warn(f"{what}(fixed=...) is deprecated: pass params=... (the same mapping)", DeprecationWarning,
                  stacklevel=3)
    fixed = options.pop("fixed")
    if params is not None:
        raise TypeError(f"{what}: give params= or the deprecated fixed=, not both")
    return fixed


def _values(values: Iterable[float]) -> np.ndarray:
    vals = np.asarray(list(values), dtype=float)
    if vals.ndim != 1 or len(vals) == 0 or not np.all(np.isfinite(vals)):
        raise ValueError("values must be a non-empty sequence of finite numbers")
    return vals


def sweep(
    param: str,
    values: Iterable[float],
    params: Mapping[str, float] | None = None,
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
    params : mapping, optional
        Other parameter values (``fixed=`` is a deprecated alias).
    follow : bool
        Start each value from the final state of the previous one (continuation;
        up and down sweeps then show hysteresis). Otherwise every value starts
        from its start state.
    starts : int or sequence of states, optional
        Several initial states per value (coexisting attractors). An int n gives
        :func:`default_starts` (n); default: the single start state of ``params``.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh; resolved by :func:`gearfmu.fmi.fmu.fmu_file`).
    settings : Settings, optional
        Transient, record and classification settings (:class:`gearfmu.analysis.settings.Settings`).
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress (:class:`gearfmu.engine.execution.Execution`). With ``out``,
        chunks stream to ``out/chunks``; ``out/sweep.npz`` and ``out/intervals.csv`` are written at the end.
    **options
        Any field of Settings or Execution by name (``transient=600, jobs=2, out="DIR"``), overriding
        ``settings`` and ``execution``.

    Returns
    -------
    SweepResult
        Per value and start: motion, period, exponents, section points, and the FMU's message where it
        refused a value.
    """
    params = _deprecated_fixed(params, options, "sweep")
    st, ex = split_options(settings, execution, options)
    vals = _values(values)
    model, fixed, state = _setup(fmu, params, [param])
    start_states = _start_states(starts, state)
    check_result_size(grid_bytes(len(vals) * len(start_states), st.record, dim=len(state)),
                      f"a sweep of {len(vals)} values x {len(start_states)} starts", ex.allow_large)
    metadata = {"analysis": "sweep", "param": param, "parameters": fixed, "follow": bool(follow),
                "starts": start_states.tolist(), "settings": st.as_dict()}
    g = Grid((Axis(model.roles.initial_state, start_states), Axis.of(param, vals)), follow=bool(follow))
    with staged(ex, "sweep") as ex:
        res = run_grid(g, Classify(points=True), fixed, fmu=fmu_file(fmu), settings=st, execution=ex,
                       metadata=metadata, config={"values": vals.tolist()})
        result = SweepResult(res)
        if ex.out is not None:  # a run directory holds computed values only (the old run is kept otherwise)
            require_values(result.motion, result.message, "sweep")
            result.save(ex.out_path / "sweep.npz")  # type: ignore[operator]
            result.write_intervals(ex.out_path / "intervals.csv")  # type: ignore[operator]
    return result


def map2d(
    px: str,
    xvalues: Iterable[float],
    py: str,
    yvalues: Iterable[float],
    params: Mapping[str, float] | None = None,
    *,
    fmu: FMULike = None,
    settings: Settings | None = None,
    execution: Execution | None = None,
    flanks: bool = False,
    **options: Any,
) -> MapResult:
    """Return the LLE and the motion over the grid ``px`` × ``py`` (Fig. 16 of the paper).

    Every grid point starts from the start state of ``params``; with ``out`` the result is ``out/map.npz``.
    Workers return no section points.
    With ``flanks`` every point also gets the flank class of its (settled) motion, ``MapResult.flanks``
    (single flank / loss of contact / both flanks, :func:`gearfmu.analysis.runs.record.flank_class`), from one more
    record window.

    Parameters
    ----------
    px : str
        The parameter along x.
    xvalues : iterable of float
        Its values.
    py : str
        The parameter along y.
    yvalues : iterable of float
        Its values.
    params : mapping, optional
        The other parameters.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh).
    settings : Settings, optional
        Transient, record and classification settings.
    execution : Execution, optional
        Jobs, scheduler, out, resume, progress, force, allow_large.
    flanks : bool
        Also classify the flank contacts of every point's settled motion.
    **options
        Any field of Settings or Execution by name.

    Returns
    -------
    MapResult
        Arrays of shape (len(yvalues), len(xvalues)).
    """
    params = _deprecated_fixed(params, options, "map2d")
    st, ex = split_options(settings, execution, options)
    xs, ys = _values(xvalues), _values(yvalues)
    if px == py:
        raise ValueError("map2d needs two different parameters")
    check_result_size(grid_bytes(len(xs) * len(ys), st.record, keep_points=False),
                      f"a map of {len(xs)} x {len(ys)} values", ex.allow_large)
    model, fixed, state = _setup(fmu, params, [px, py])
    start = dict(zip(model.roles.initial_state, state, strict=True))
    metadata = {"analysis": "map", "px": px, "py": py, "parameters": dict(fixed, **start), "settings": st.as_dict()}
    g = Grid((Axis.of(py, ys), Axis.of(px, xs)))
    with staged(ex, "map") as ex:
        res = run_grid(g, Classify(points=False, flanks=flanks), dict(fixed, **start), fmu=fmu_file(fmu),
                       settings=st, execution=ex, metadata=metadata,
                       config={"xvalues": xs.tolist(), "yvalues": ys.tolist()})
        result = MapResult(res)
        if ex.out is not None:  # a run directory holds computed values only (the old run is kept otherwise)
            require_values(result.motion, result.message, "map")
            result.save(ex.out_path / "map.npz")  # type: ignore[operator]
    return result
