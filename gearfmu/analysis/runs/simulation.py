"""Time histories and stroboscopic Poincaré samples of a forced model.

System definition (the FMU and a parameter mapping) is kept apart from the
analysis: these functions return plain numpy arrays. They work for any model
that declares a state and a forcing frequency (:mod:`gearfmu.fmi.model`).
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...engine.trace import Trace, npz_path
from ...fmi.fmu import FMULike, GearFMU, instance, load_model
from ...fmi.model import Model, Roles
from ...fmi.validation import check_result_size
from .contact import Contact, contact_facts
from .record import Readers, Trajectory
from .record import record as record_pass

__all__ = ["Result", "forcing_period", "poincare", "result_of", "simulate"]


@dataclass
class Result:
    """A sampled time history of one run.

    Attributes
    ----------
    t, x, v, mesh_force, contact : ndarray
        Samples at the communication points: the first two state components, the force and the contact
        (as float: +1, 0, -1; NaN for a model without a force or contact output).
    params : dict
        Every parameter and input value of the run.
    b_eff : float
        The effective half backlash b' of the run (the model's clearance output).
    period : float
        The forcing period of the run.
    roles : Roles
        The roles of the model that ran (names of the state and the key parameters, for labels).
    states : dict of ndarray
        Every state variable's samples by name (a model may have more than two).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    mesh_force: np.ndarray
    contact: np.ndarray
    params: dict[str, float] = field(default_factory=dict)
    b_eff: float = float("nan")
    period: float = 2.0 * np.pi
    roles: Roles = field(default_factory=Roles)
    states: dict[str, np.ndarray] = field(default_factory=dict)

    def contact_facts(self) -> Contact | None:
        """Return the contact facts of the time history (:func:`gearfmu.analysis.runs.contact.contact_facts`).

        Read from the samples themselves (crossings located on their cubic Hermite interpolant), so as fine as
        the sampling: ``dt`` of :func:`simulate`.

        Returns
        -------
        Contact or None
            Loss of contact, time out of contact, flanks touched, impacts and their velocities; None for a model
            without a clearance, or fewer than two finite samples.
        """
        ok = np.isfinite(self.x) & np.isfinite(self.v)
        if not math.isfinite(self.b_eff) or int(ok.sum()) < 2:
            return None
        return contact_facts(self.t[ok], self.x[ok], self.v[ok], self.b_eff, self.period)

    @property
    def omega_h(self) -> float:
        """Forcing (mesh) frequency of the run, 2π/period."""
        return 2.0 * np.pi / self.period

    def state(self, name: str) -> np.ndarray:
        """Return the samples of one state variable by its name (``"x"``, ``"q2"``, ...).

        Parameters
        ----------
        name : str
            A state variable of the model that ran (:attr:`roles` ``.state``).

        Returns
        -------
        ndarray
            Its samples at :attr:`t`.

        Raises
        ------
        KeyError
            Not a state variable of the model (the message lists them).
        """
        if name not in self.states:
            raise KeyError(f"{name!r} is not a state variable of this run; its states are "
                           f"{', '.join(self.states) or 'not recorded'}")
        return self.states[name]

    def trace(self) -> Trace:
        """Return the time history as its persisted form: one row per sample.

        Returns
        -------
        Trace
            Columns ``t``, ``state_<name>`` for every state variable, ``force`` (:attr:`mesh_force`) and
            ``region`` (:attr:`contact`); metadata ``params``, ``clearance`` (:attr:`b_eff`), ``period`` and
            ``roles``.
        """
        columns = {"t": self.t, **{f"state_{k}": v for k, v in self.states.items()}, "force": self.mesh_force,
                   "region": self.contact}
        meta = {"params": self.params, "clearance": self.b_eff, "period": self.period,
                "roles": dataclasses.asdict(self.roles)}
        return Trace(columns, meta)

    @classmethod
    def from_trace(cls, trace: Trace) -> Result:
        """Rebuild the time history from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Result
            The time history.
        """
        c, m = trace.columns, trace.metadata
        roles = Roles(**{k: tuple(v) if isinstance(v, list) else v for k, v in m["roles"].items()})
        states = {k[len("state_"):]: v for k, v in c.items() if k.startswith("state_")}
        x, v = (states[roles.state[0]], states[roles.state[1]]) if len(roles.state) >= 2 else (c["t"] * np.nan,) * 2
        return cls(c["t"], x, v, c["force"], c["region"], dict(m["params"]), m["clearance"], m["period"], roles,
                   states)

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Write ``time_history.npz`` (:meth:`trace`) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed), or the ``.npz`` file.

        Returns
        -------
        Path
            The file.
        """
        return self.trace().save(npz_path(out, "time_history", create=True), view="Result")

    @classmethod
    def load(cls, out: str | os.PathLike[str]) -> Result:
        """Read a time history that :meth:`save` wrote.

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``time_history.npz``).

        Returns
        -------
        Result
            The time history as it was saved.
        """
        return cls.from_trace(Trace.load(npz_path(out, "time_history")))


def forcing_period(params: Mapping[str, float] | None = None, model: Model | None = None) -> float:
    """Return the forcing period 2π/w of ``params`` (default model: SpurGearMesh).

    Parameters
    ----------
    params : mapping, optional
        Parameter values.
    model : Model, optional
        The model (default SpurGearMesh).

    Returns
    -------
    float
        The period.
    """
    return (model or load_model()).forcing_period(params)


def _clearance(fmu: GearFMU) -> float:
    name = fmu.model.roles.clearance
    return float(fmu.get([name])[0]) if name else float("nan")


def result_of(fmu: GearFMU, run: Trajectory) -> Result:
    """Return the :class:`Result` view of a trajectory's dense trace (recorded on ``fmu``).

    Parameters
    ----------
    fmu : GearFMU
        The instance the trajectory ran on.
    run : Trajectory
        A trajectory with a trace.

    Returns
    -------
    Result
        The time history.
    """
    roles = fmu.model.roles
    tr = run.trace
    nan = np.full(len(run.t) if run.t is not None else 0, np.nan)
    return Result(run.t if run.t is not None else nan, tr[roles.state[0]], tr[roles.state[1]],
                  tr.get(roles.force or "", nan), tr.get(roles.contact or "", nan).astype(float), run.params,
                  _clearance(fmu), run.period, roles, {n: tr[n] for n in roles.state})


def simulate(
    params: Mapping[str, float] | None = None,
    t_end: float | None = None,
    dt: float | None = None,
    t_start: float = 0.0,
    fmu: FMULike = None,
) -> Result:
    """Simulate one run and return its time history.

    Parameters
    ----------
    params : mapping, optional
        Parameter values by name (the others keep the FMU's start values).
    t_end : float, optional
        End of the run (dimensionless time); default 200 forcing periods.
    dt : float, optional
        Communication (sampling) interval; default 1/64 of a forcing period.
    t_start : float
        Samples before ``t_start`` are integrated (in one doStep) but not returned (transient).
    fmu : GearFMU, model name or FMU path, optional
        An instance to reuse (it is reset), or the FMU of a new one (default SpurGearMesh;
        :func:`gearfmu.fmi.fmu.fmu_file`).

    Returns
    -------
    Result
        Samples from ``t_start`` to ``t_end``.

    Raises
    ------
    TypeError
        The model declares no state or no forcing frequency.
    """
    with instance(fmu) as g:
        model = g.model
        model.require("state", "frequency")
        full = model.resolve(params)
        period = model.forcing_period(full)
        t_end = 200 * period if t_end is None else float(t_end)
        dt = period / 64 if dt is None else float(dt)
        if not dt > 0:
            raise ValueError(f"dt = {dt} must be > 0")
        if not t_end > t_start >= 0:
            raise ValueError(f"need 0 <= t_start < t_end, got t_start = {t_start}, t_end = {t_end}")
        n = int(np.floor((t_end - t_start) / dt * (1 + 1e-12))) + 1
        check_result_size(n * 5 * 8, f"a time history of {n} samples")  # before any work
        g.setup(params)
        if t_start > 0:
            g.advance_to(t_start)
        return _sampled(g, t_start + dt * np.arange(n), full, period)


def _sampled(g: GearFMU, times: np.ndarray, full: dict[str, float], period: float) -> Result:
    """Sample the state, force and contact at ``times`` (the FMU stands at times[0])."""
    rd = Readers(g)
    roles = g.model.roles
    out = np.full((len(times), len(rd.trace_names)), np.nan)  # the state, then the force (if any)
    contact = np.full(len(times), np.nan)
    for i, t in enumerate(times):
        if i:
            g.advance_to(t)
        out[i] = rd.trace()
        if rd.contact is not None:
            contact[i] = rd.contact_value()
    d = len(roles.state)
    force = out[:, d] if roles.force else np.full(len(times), np.nan)
    return Result(times, out[:, 0], out[:, 1], force, contact, full, _clearance(g), period, roles,
                  {n: out[:, j] for j, n in enumerate(roles.state)})


def poincare(
    params: Mapping[str, float] | None = None,
    transient: int = 1000,
    record: int = 256,
    x0: Sequence[float] | None = None,
    fmu: FMULike = None,
) -> np.ndarray:
    """Return stroboscopic samples of the state at t = k·T after a transient (T = 2π/w).

    The transient is integrated in one doStep; then one doStep per forcing
    period records ``record`` points.

    Parameters
    ----------
    params : mapping, optional
        Parameter values by name.
    transient : int
        Forcing periods integrated before recording.
    record : int
        Number of recorded section points.
    x0 : sequence of float, optional
        Initial state, one value per state variable of the model (its initial-state parameters, in order);
        overrides them in ``params``. A state of another size is refused.
    fmu : GearFMU, model name or FMU path, optional
        An instance to reuse, or the FMU of a new one (default SpurGearMesh).

    Returns
    -------
    ndarray, shape (record, d)
        The section points (d state components); fewer rows if the motion became unbounded.
    """
    with instance(fmu) as g:
        return record_pass(g, g.model.with_state(params, x0), transient, record).points

