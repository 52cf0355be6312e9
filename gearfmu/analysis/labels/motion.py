"""Motion classification, period detection and spectra.

Classification rules (documented in docs/guide/model.md as well):

* **unbounded** — the FMU left ``|x| <= x_max`` (doStep returned fmi2Discard).
* **periodic, period n** — n is the smallest n <= ``max_period`` for which the
  recorded Poincaré points repeat: ``|P[k+n] - P[k]| <= tol`` for every k,
  with ``tol = ptol * max(1, size)`` and ``size`` the largest extent (x or v)
  of the recorded section points. Repetition is checked before the exponent:
  a converged periodic orbit has ``-xi <= lambda_max < 0`` (since
  ``lambda_1 + lambda_2 = -2 xi``), and ``lambda_max = -xi`` exactly when its
  Floquet multipliers are complex.
* **chaotic** — no repetition and ``lambda_max > chaos_margin``.
* **quasi-periodic** — no repetition and ``|lambda_max| <= chaos_margin``.
* **periodic, period None** — no repetition within ``max_period`` but
  ``lambda_max < -chaos_margin``: a stable orbit of longer period, or one that
  has not settled within the transient.

A repeating orbit with ``lambda_max > chaos_margin`` is an *unstable* invariant
orbit (e.g. x = 0 of the undriven Mathieu equation, which the trajectory never
leaves without a perturbation); :func:`classified_run` (and so :func:`gearfmu.classify`) then restarts from a
perturbed state and classifies that trajectory instead.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ...engine.trace import Trace, npz_path
from ..runs.contact import Contact
from ..runs.record import record as record_pass
from ..settings import DEFAULT_CHAOS_MARGIN, DEFAULT_MAX_PERIOD, DEFAULT_PTOL

if TYPE_CHECKING:
    from ...fmi.fmu import GearFMU
    from ..runs.record import Trajectory
    from .settled import SettledRun

__all__ = ["MOTIONS", "Motion", "canonical_cycle", "classified_run", "detect_period", "label", "label_runs",
           "motion_label", "motion_of", "spectrum"]

#: The motion labels, in the order of their integer codes in sweep files.
MOTIONS: tuple[str, ...] = ("periodic", "quasi-periodic", "chaotic", "unbounded", "transient")


def motion_label(motion: str, period: int | None) -> str:
    """Return ``"period-n"`` for periodic motion with a detected period n, else the motion label.

    Parameters
    ----------
    motion : str
        The motion.
    period : int or None
        Its period.

    Returns
    -------
    str
        The label.
    """
    return f"period-{period}" if motion == "periodic" and period else motion


@dataclass
class Motion:
    r"""The classified motion of one run.

    Attributes
    ----------
    motion : str
        One of :data:`MOTIONS`.
    period : int or None
        The period in forcing periods (periodic motion only).
    lambda_max : float
        Largest Lyapunov exponent per unit time over the recorded window.
    lambda_2 : float
        Second exponent over the same window (``lambda_max + lambda_2 = -2 xi``).
    points : ndarray, shape (record, d)
        The recorded Poincaré section points, every state variable in the model's order (x, v for SpurGearMesh);
        fewer if unbounded.
    params : dict
        The parameters of the run.
    settled : bool or None
        With ``settle`` (:mod:`gearfmu.analysis.labels.settled`): whether two consecutive windows agreed; None without.
    transient : int or None
        With ``settle``: the forcing periods integrated before the window the label was read from.
    spread : float
        With ``settle``: \|λ_max\| change between the last two windows (NaN otherwise).
    guess : str
        With ``settle``: the last window's own label (what a ``"transient"`` run looked like).
    contact : Contact or None
        From :func:`classify`: the contact facts of the motion over ``record`` more forcing periods after the
        labelled window (:mod:`gearfmu.analysis.runs.contact`: loss of contact, time out of contact, flanks touched,
        impacts and their velocities); None for a model without a clearance or an unbounded motion.
    """

    motion: str
    period: int | None
    lambda_max: float
    lambda_2: float = float("nan")
    points: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    params: dict[str, float] = field(default_factory=dict)
    settled: bool | None = None
    transient: int | None = None
    spread: float = float("nan")
    guess: str = ""
    contact: Contact | None = None

    def as_dict(self) -> dict[str, object]:
        """Return the JSON-friendly summary (with settle also settled, transient, spread and guess).

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        out: dict[str, object] = {"motion": self.motion, "period": self.period,
                                  "lambda_max": float(self.lambda_max), "lambda_2": float(self.lambda_2)}
        if self.settled is not None:
            out.update(settled=bool(self.settled), transient=self.transient, spread=float(self.spread),
                       guess=self.guess)
        if self.contact is not None:
            out["contact_facts"] = self.contact.as_dict()
        return out

    def trace(self) -> Trace:
        """Return the classified motion as its persisted form: one row per section point, the rest in its metadata.

        Returns
        -------
        Trace
            Column ``points``; metadata every other attribute (the contact facts as a record, ``contact_facts``).
        """
        contact = None if self.contact is None else dataclasses.asdict(self.contact)
        meta = {"motion": self.motion, "period": self.period, "lambda_max": self.lambda_max, "lambda_2": self.lambda_2,
                "params": self.params, "settled": self.settled, "transient": self.transient, "spread": self.spread,
                "guess": self.guess, "contact_facts": contact}
        return Trace({"points": self.points}, meta)

    @classmethod
    def from_trace(cls, trace: Trace) -> Motion:
        """Rebuild the classified motion from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Motion
            The motion.
        """
        m = trace.metadata
        contact = None if m["contact_facts"] is None else Contact(**m["contact_facts"])
        return cls(m["motion"], m["period"], m["lambda_max"], m["lambda_2"], trace.columns["points"], dict(m["params"]),
                   m["settled"], m["transient"], m["spread"], m["guess"], contact)

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Write ``motion.npz`` (:meth:`trace`) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed), or the ``.npz`` file.

        Returns
        -------
        Path
            The file.
        """
        return self.trace().save(npz_path(out, "motion", create=True), view="Motion")

    @classmethod
    def load(cls, out: str | os.PathLike[str]) -> Motion:
        """Read a classified motion that :meth:`save` wrote.

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``motion.npz``).

        Returns
        -------
        Motion
            The motion as it was saved.
        """
        return cls.from_trace(Trace.load(npz_path(out, "motion")))

    def __str__(self) -> str:
        text = f"{motion_label(self.motion, self.period)} (lambda_max = {self.lambda_max:.6g})"
        if self.settled is False:
            text += f"; not settled by {self.transient} periods, looked {self.guess}"
        if self.contact is not None:
            text += f"; {self.contact}"
        return text


def detect_period(points: np.ndarray, max_period: int = DEFAULT_MAX_PERIOD,
                  ptol: float = DEFAULT_PTOL) -> int | None:
    """Return the smallest n for which the section points repeat, or None.

    Parameters
    ----------
    points : ndarray, shape (m, d)
        Consecutive stroboscopic samples.
    max_period : int
        Largest period tried (at most m // 2).
    ptol : float
        Relative tolerance; absolute ``ptol * max(1, extent of the points)``.

    Returns
    -------
    int or None
        The period, or None where the points do not repeat within ``max_period``.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    m = len(p)
    if m < 2 or not np.all(np.isfinite(p)):
        return None
    size = float(np.max(np.ptp(p, axis=0)))
    tol = ptol * max(1.0, size)
    for n in range(1, min(max_period, m // 2) + 1):
        if np.max(np.abs(p[n:] - p[:-n])) <= tol:
            return n
    return None


def canonical_cycle(points: np.ndarray, period: int) -> np.ndarray:
    """Return the last ``period`` section points, rolled to start at the smallest first component.

    Two windows (or two runs) on the same periodic orbit give the same canonical cycle up to rounding,
    whichever point of the cycle they happened to start at.

    Parameters
    ----------
    points : ndarray, shape (m, d)
        Section points, the last ``period`` of which are one cycle.
    period : int
        The cycle's length.

    Returns
    -------
    ndarray, shape (period, d)
        The cycle.
    """
    cyc = np.asarray(points)[-period:]
    return np.roll(cyc, -int(np.argmin(cyc[:, 0])), axis=0)


def label(points: np.ndarray, lambda_max: float, unbounded: bool = False,
          max_period: int = DEFAULT_MAX_PERIOD, ptol: float = DEFAULT_PTOL,
          chaos_margin: float = DEFAULT_CHAOS_MARGIN) -> tuple[str, int | None]:
    """Apply the classification rules of this module to section points and an exponent.

    Parameters
    ----------
    points : ndarray, shape (m, d)
        The recorded section points.
    lambda_max : float
        The largest Lyapunov exponent over the record.
    unbounded : bool
        The FMU left its bound.
    max_period : int
        Largest period tried.
    ptol : float
        Relative tolerance of the period test.
    chaos_margin : float
        Exponents within ±margin are zero.

    Returns
    -------
    motion : str
        ``"periodic"``, ``"chaotic"``, ``"quasi-periodic"`` or ``"unbounded"``.
    period : int or None
        The period where periodic and detected.
    """
    if unbounded:
        return "unbounded", None
    n = detect_period(points, max_period, ptol)
    if n is not None:
        return "periodic", n
    if lambda_max > chaos_margin:
        return "chaotic", None
    if lambda_max >= -chaos_margin:
        return "quasi-periodic", None
    return "periodic", None


def spectrum(result: object, detrend: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """FFT amplitude spectrum of x(t).

    Parameters
    ----------
    result : Result
        A time history from :func:`gearfmu.simulate` (uniform samples). The
        transform uses the longest whole number of forcing periods in it, so
        the harmonics of the forcing frequency fall on frequency bins (no leakage).
    detrend : bool
        Remove the mean before the transform.

    Returns
    -------
    frequency : ndarray
        Frequencies in units of the forcing (mesh) frequency.
    amplitude : ndarray
        Single-sided amplitude (same unit as x).
    """
    t = np.asarray(result.t, dtype=float)
    x = np.asarray(result.x, dtype=float)
    if len(t) < 4:
        raise ValueError("spectrum needs at least 4 samples")
    dt = float(np.mean(np.diff(t)))
    period = float(result.period)
    whole = int(np.floor((t[-1] - t[0] + 0.5 * dt) / period))
    if whole >= 1:
        keep = int(round(whole * period / dt))
        if 4 <= keep <= len(x):
            x = x[:keep]
    y = x - x.mean() if detrend else x
    n = len(y)
    amp = np.abs(np.fft.rfft(y)) * 2.0 / n
    amp[0] /= 2.0
    freq = np.fft.rfftfreq(n, dt) * period
    return freq, amp


def motion_of(run: Trajectory, motion: str, period: int | None, settled: SettledRun | None = None) -> Motion:
    """Return the :class:`Motion` of a labelled trajectory (with a settled label's fields where it has them).

    Parameters
    ----------
    run : Trajectory
        The recorded run (:func:`classified_run`).
    motion : str
        Its label.
    period : int or None
        Its period where periodic.
    settled : SettledRun, optional
        The settled run behind the label (:func:`gearfmu.analysis.labels.settled.labelled_run`).

    Returns
    -------
    Motion
        The label, the exponents, the section points and, with ``settled``, whether and when it settled.
    """
    m = Motion(motion, period, float(run.exponents[0]), float(run.exponents[1]), run.points, dict(run.params))
    if settled is not None and settled.settled is not None:
        m.settled, m.transient, m.spread, m.guess = settled.settled, settled.transient, settled.spread, settled.guess
    return m


def classified_run(fmu: GearFMU, params: Mapping[str, float], transient: int, record: int,
                   max_period: int = DEFAULT_MAX_PERIOD, ptol: float = DEFAULT_PTOL,
                   chaos_margin: float = DEFAULT_CHAOS_MARGIN, samples: int = 0,
                   trace_periods: int | None = None) -> tuple[Trajectory, str, int | None]:
    """Record one trajectory on ``fmu`` and label it; the worker of :func:`classify`, the panel and sweeps.

    A repeating orbit with a positive exponent is an unstable invariant orbit: the run is repeated
    from a slightly perturbed final state (the returned trajectory's ``params`` say so; ``params`` itself is
    left as it is).
    ``samples`` and ``trace_periods`` add a dense trace to the same run (:func:`gearfmu.analysis.runs.record.record`).

    Parameters
    ----------
    fmu : GearFMU
        The instance (it is reset).
    params : mapping
        Parameter and input values.
    transient, record : int
        Forcing periods before recording, and section points recorded.
    max_period : int
        Largest period tried.
    ptol : float
        Relative tolerance of the period test.
    chaos_margin : float
        Exponents within ±margin are zero (module docstring).
    samples : int
        Trace samples per forcing period (0: none).
    trace_periods : int, optional
        Forcing periods the trace covers.

    Returns
    -------
    run : Trajectory
        The recorded run.
    motion : str
        Its label.
    period : int or None
        Its period where periodic.
    """
    run = record_pass(fmu, params, transient, record, samples, trace_periods)
    motion, period = label(run.points, float(run.exponents[0]), run.unbounded, max_period, ptol, chaos_margin)
    if motion == "periodic" and period is not None and run.exponents[0] > chaos_margin:
        x, *rest = run.final
        perturbed = {**params, **fmu.model.with_state({}, [x + 1e-6 * max(1.0, abs(x)), *rest])}
        run = record_pass(fmu, perturbed, transient, record, samples, trace_periods)
        motion, period = label(run.points, float(run.exponents[0]), run.unbounded, max_period, ptol,
                               chaos_margin)
    return run, motion, period


def label_runs(labels: Iterable[Hashable], starts: Iterable[float], stops: Iterable[float] | None = None
               ) -> list[tuple[Hashable, float, float]]:
    """Return the runs of equal consecutive labels along a sequence: the one run-length encoder of labels.

    Parameters
    ----------
    labels : iterable of hashable
        One label per item (a motion and period, a regime, ...).
    starts : iterable of float
        Where each item starts (a swept value).
    stops : iterable of float, optional
        Where each item stops (default: where it starts: one value per item).

    Returns
    -------
    list of (label, float, float)
        Per run: its label, the first item's start and the last item's stop.
    """
    starts = list(starts)
    ends = starts if stops is None else list(stops)
    out: list[tuple[Hashable, float, float]] = []
    for lab, a, b in zip(labels, starts, ends, strict=True):
        if out and out[-1][0] == lab:
            out[-1] = (lab, out[-1][1], float(b))
        else:
            out.append((lab, float(a), float(b)))
    return out
