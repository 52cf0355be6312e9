"""One recording pass over a forced model: section points, exponents, contacts, and an optional dense trace.

:func:`record` integrates the transient in one doStep, then one forcing period
after another, reading the state and the Lyapunov sums at every stroboscopic
section point through pre-bound readers (one C call each, no allocation). With
``samples`` it also records a dense trace over the first ``trace_periods``
periods *of the same run*, so a time history and its section points never come
from two integrations. :func:`gearfmu.classify`, the panel figure, sweeps and
maps all build on it; nothing integrates twice.

Works for any model that declares a state and a forcing frequency in its model
description (:class:`gearfmu.fmi.model.Roles`); SpurGearMesh today.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ...fmi.fmu import GearFMU, UnboundedMotion
from ...fmi.validation import check_result_size, grid_bytes

__all__ = ["FLANK_CLASSES", "Trajectory", "flank_class", "record", "window"]


@dataclass
class Trajectory:
    """What one recording pass saw.

    Attributes
    ----------
    points : ndarray, shape (m, d)
        Section points (the d state components at t = (transient + k + 1)·T); m < record if unbounded.
    exponents : ndarray
        Lyapunov exponents per unit time over the recorded window (NaN if unbounded).
    contacts : ndarray of int, shape (m,)
        The contact output at each section point (+1 drive flank, 0 free, -1 back flank).
    final : ndarray, shape (d,)
        The state at the end of the run.
    unbounded : bool
        The FMU left its bound (doStep returned fmi2Discard).
    params : dict
        Every parameter and input value of the run.
    period : float
        The forcing period T.
    t : ndarray or None
        Times of the dense trace (from the end of the transient), if one was recorded.
    trace : dict of ndarray
        Trace samples by variable name: the state, the force and the contact (empty without a trace).
    """

    points: np.ndarray
    exponents: np.ndarray
    contacts: np.ndarray
    final: np.ndarray
    unbounded: bool
    params: dict[str, float]
    period: float
    t: np.ndarray | None = None
    trace: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def flanks(self) -> str:
        """Flanks in contact at the recorded samples: ``"none"``, ``"drive"``, ``"back"`` or ``"both"``."""
        seen = set(np.unique(self.contacts).tolist())
        for name in self.trace:
            if self.trace[name].dtype.kind == "i":
                seen |= set(np.unique(self.trace[name]).tolist())
        return flank_name(1 in seen, -1 in seen)


#: The flank classes of a motion (:func:`flank_class`), in the order of increasing contact.
FLANK_CLASSES = ("single flank", "loss of contact", "both flanks", "back flank", "no contact")


def flank_class(lo: float, hi: float, b: float) -> str:
    """Return the flank class of a motion whose x stays within [lo, hi] at clearance b'.

    ``"single flank"``: permanent drive-flank contact (lo > b'); ``"loss of contact"``: the teeth separate
    and hit the drive flank again (rattle), never the back flank; ``"both flanks"``: drive- and back-flank
    contacts (double-flank impacts); ``"back flank"``: back-flank contact without drive-flank contact;
    ``"no contact"``: neither flank.

    Parameters
    ----------
    lo, hi : float
        The smallest and largest x of the motion.
    b : float
        The clearance b'.

    Returns
    -------
    str
        One of :data:`FLANK_CLASSES`.
    """
    if lo > b:
        return "single flank"
    drive, back = hi > b, lo < -b
    if drive and back:
        return "both flanks"
    return "loss of contact" if drive else "back flank" if back else "no contact"


def flank_name(drive: bool, back: bool) -> str:
    """Name the flanks touched: ``"both"``, ``"drive"``, ``"back"`` or ``"none"``."""
    return "both" if drive and back else "drive" if drive else "back" if back else "none"


class Readers:
    """Pre-bound readers of one FMU: state + exponents (``main``), contact, state + force (``trace``)."""

    def __init__(self, fmu: GearFMU) -> None:
        roles = fmu.model.roles
        self.d = len(roles.state)
        self.n_exp = len(roles.exponents)
        self.main, _ = fmu.reader((*roles.state, *roles.exponents))
        self.contact = fmu.reader((roles.contact,))[0] if roles.contact else None
        self.trace_names = (*roles.state, *((roles.force,) if roles.force else ()))
        self.trace, _ = fmu.reader(self.trace_names)

    def contact_value(self) -> int:
        """Return the contact output now (0 for a model without one)."""
        return int(self.contact()[0]) if self.contact is not None else 0


def record(fmu: GearFMU, params: Mapping[str, float] | None, transient: int, record: int,
           samples: int = 0, trace_periods: int | None = None) -> Trajectory:
    """Run one recording pass on ``fmu`` (which is reset) and return its :class:`Trajectory`.

    Parameters
    ----------
    fmu : GearFMU
        An instance of a model with state and frequency roles.
    params : mapping, optional
        Parameter and input values by name (the others keep their start values).
    transient : int
        Forcing periods integrated in one doStep before recording.
    record : int
        Section points recorded, one per forcing period.
    samples : int
        Trace samples per forcing period (0: no trace).
    trace_periods : int, optional
        Forcing periods covered by the trace, from the end of the transient (default ``record``); the run
        lasts ``max(record, trace_periods)`` periods.

    Returns
    -------
    Trajectory
        Section points, exponents, contacts at the section points, the final state, whether the motion
        left its bound, and the trace where asked.

    Raises
    ------
    ValueError
        ``transient < 0``, ``record < 1``, ``samples < 0``, or arrays over the memory budget
        (:func:`gearfmu.fmi.validation.check_result_size`).
    TypeError
        The model declares no state or no forcing frequency.
    """
    model = fmu.model
    model.require("state", "frequency")
    if transient < 0 or record < 1 or samples < 0:
        raise ValueError(f"need transient >= 0, record >= 1 and samples >= 0, got {transient}, {record}, {samples}")
    full = model.resolve(params)
    period = model.forcing_period(full)
    traced = (record if trace_periods is None else int(trace_periods)) if samples else 0
    check_result_size(grid_bytes(1, record, dim=len(model.roles.state)) + samples * traced * 8 * 4,
                      f"a run of {record} section points and {samples * traced} trace samples")
    fmu.setup(params)
    return _Pass(fmu, Readers(fmu), full, period, transient, record, samples, traced).run()


def window(fmu: GearFMU, params: Mapping[str, float] | None, transient: int, record: int) -> Trajectory:
    """Continue the run on ``fmu`` (started by :func:`record`) to ``transient`` forcing periods, then record a window.

    The trajectory is not restarted: the window's section points lie at t = (transient + k + 1)·T of the same
    run, and its exponents are taken over the window alone.

    Parameters
    ----------
    fmu : GearFMU
        The instance :func:`record` ran on.
    params : mapping, optional
        The run's parameter values.
    transient : int
        Forcing periods from the run's start at which the window starts.
    record : int
        Section points in the window.

    Returns
    -------
    Trajectory
        The window's section points and exponents, as :func:`record` gives them.

    Raises
    ------
    ValueError
        The run is already past ``transient`` periods, or ``record < 1``.
    """
    model = fmu.model
    full = model.resolve(params)
    period = model.forcing_period(full)
    if record < 1 or not transient * period > fmu.time:
        raise ValueError(f"window: need record >= 1 and a run before {transient} periods, got record = {record} at "
                         f"t = {fmu.time:g}")
    return _Pass(fmu, Readers(fmu), full, period, transient, record, 0, 0).run()


class _Pass:
    """The loop of :func:`record` (state kept here so that each piece stays small)."""

    def __init__(self, fmu: GearFMU, rd: Readers, params: dict[str, float], period: float, transient: int,
                 record: int, samples: int, trace_periods: int) -> None:
        self.fmu, self.rd, self.params, self.period = fmu, rd, params, period
        self.transient, self.record, self.samples, self.trace_periods = transient, record, samples, trace_periods
        d = rd.d
        self.points = np.empty((record, d))
        self.contacts = np.zeros(record, dtype=np.int8)
        n = trace_periods * samples + 1 if samples else 0
        self.t = period * transient + (period / samples) * np.arange(n) if samples else np.empty(0)
        self.trace_real = np.empty((n, len(rd.trace_names)))
        self.trace_contact = np.zeros(n, dtype=np.int8)
        self.end = np.full(d + rd.n_exp, np.nan)

    def _sample(self, i: int) -> None:
        self.trace_real[i] = self.rd.trace()
        self.trace_contact[i] = self.rd.contact_value()

    def _period(self, k: int) -> None:
        """Advance through forcing period k of the recording (trace samples where they are due)."""
        fmu, T = self.fmu, self.period
        if k < self.trace_periods:
            dt, t0 = T / self.samples, T * self.transient
            for j in range(1, self.samples + 1):
                i = k * self.samples + j
                fmu.advance_to(t0 + dt * i)
                self._sample(i)
        else:
            fmu.advance_to((self.transient + k + 1) * T)
        if k < self.record:
            v = self.rd.main()
            self.points[k] = v[: self.rd.d]
            self.contacts[k] = self.rd.contact_value()
            if k == self.record - 1:
                self.end = v.copy()

    def _strobe(self, start: np.ndarray) -> Trajectory:
        """Without a trace: the section points through the fmu's :class:`~gearfmu.fmi.fmu.Sampler` (the hot loop)."""
        roles, d, T = self.fmu.model.roles, self.rd.d, self.period
        sampler = self.fmu.sampler((*roles.state, *roles.exponents), (roles.contact,) if roles.contact else ())
        try:
            real, ints, _ = sampler(T, self.record)
        except UnboundedMotion as exc:
            m = exc.done  # type: ignore[attr-defined]
            contacts = exc.integer[:m, 0] if roles.contact else np.zeros(m)  # type: ignore[attr-defined]
            return self._result(exc.real[:m, :d], np.full(self.rd.n_exp, np.nan),  # type: ignore[attr-defined]
                                contacts.astype(np.int8), self.rd.main()[:d].copy(), True, 0)
        contacts = ints[:, 0].astype(np.int8) if roles.contact else np.zeros(self.record, dtype=np.int8)
        exps = (real[-1, d:] - start[d:]) / (self.record * T)
        return self._result(real[:, :d], exps, contacts, real[-1, :d].copy(), False, 0)

    def run(self) -> Trajectory:
        fmu, T, d = self.fmu, self.period, self.rd.d
        done = 0
        try:
            if self.transient:
                fmu.advance_to(self.transient * T)
            start = self.rd.main().copy()
            if not self.samples:
                return self._strobe(start)
            if self.samples:
                self._sample(0)
            for k in range(max(self.record, self.trace_periods)):
                self._period(k)
                done = k + 1
        except UnboundedMotion:
            m = min(done, self.record)
            final = self.rd.main()[:d].copy()
            return self._result(self.points[:m], np.full(self.rd.n_exp, np.nan), self.contacts[:m], final, True,
                                done * self.samples + 1 if self.samples else 0)
        exps = (self.end[d:] - start[d:]) / (self.record * T)
        return self._result(self.points, exps, self.contacts, self.rd.main()[:d].copy(), False,
                            len(self.trace_contact))

    def _result(self, points: np.ndarray, exps: np.ndarray, contacts: np.ndarray, final: np.ndarray,
                unbounded: bool, n_trace: int) -> Trajectory:
        trace: dict[str, np.ndarray] = {}
        t = None
        if self.samples:
            t = self.t[:n_trace]
            for j, name in enumerate(self.rd.trace_names):
                trace[name] = self.trace_real[:n_trace, j].copy()
            contact = self.fmu.model.roles.contact
            if contact:
                trace[contact] = self.trace_contact[:n_trace].copy()
        return Trajectory(points.copy(), exps, contacts.copy(), final, unbounded, self.params, self.period, t, trace)
