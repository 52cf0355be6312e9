"""Contact facts of a motion: does it rattle here? Time out of contact, flanks touched, impacts and their speeds.

The mesh of eq. (27) is in drive-flank contact where x > b', out of contact (free flight, the teeth separated)
where −b' ≤ x ≤ b', and in back-flank contact where x < −b'. An *impact* is the start of a contact: x crossing +b'
upwards (the drive flank) or −b' downwards (the back flank); its velocity is the relative velocity v = x' at that
instant. :func:`contact_facts` reads these from a dense trace of (t, x, v): each crossing is located on the cubic
Hermite interpolant of the samples (x and its derivative v at both ends), so its time is accurate to O(h⁴) and its
velocity to O(h³) in the sample spacing h. :func:`trace_contact` takes the trace from a running FMU (continuing
its trajectory, e.g. on the settled attractor).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...fmi.fmu import UnboundedMotion

__all__ = ["Contact", "contact_facts", "trace_contact", "DEFAULT_SAMPLES"]

#: Trace samples per forcing period of :func:`trace_contact`.
DEFAULT_SAMPLES = 256

_FLANKS = ("drive", "back")


@dataclass
class Contact:
    r"""The contact facts of a motion over a span of time.

    Attributes
    ----------
    flanks : str
        Flanks touched: ``"none"``, ``"drive"``, ``"back"`` or ``"both"``.
    loses_contact : bool
        Whether the teeth separate at some time (x within ±b'): the gear rattles.
    out_of_contact : float
        Share of the time with no flank in contact.
    drive_time, back_time : float
        Shares of the time in drive- and in back-flank contact.
    impacts : dict
        Impacts (starts of a contact) per forcing period, by flank (``"drive"``, ``"back"``).
    impact_velocity : dict
        The largest \|v\| at an impact, by flank (NaN where that flank has none).
    periods : float
        The forcing periods analysed.
    samples : int
        Trace samples per forcing period.
    """

    flanks: str
    loses_contact: bool
    out_of_contact: float
    drive_time: float
    back_time: float
    impacts: dict[str, float] = field(default_factory=dict)
    impact_velocity: dict[str, float] = field(default_factory=dict)
    periods: float = 0.0
    samples: int = 0

    @property
    def rattles(self) -> bool:
        """Whether the teeth separate and hit a flank again (contact lost and at least one impact)."""
        return bool(self.loses_contact and sum(self.impacts.values()) > 0)

    def as_dict(self) -> dict[str, Any]:
        """Return the facts as JSON-ready values (NaN velocities as None).

        Returns
        -------
        dict
            One key per attribute, and ``rattles``.
        """
        def num(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None

        return {"flanks": self.flanks, "loses_contact": bool(self.loses_contact), "rattles": self.rattles,
                "out_of_contact": float(self.out_of_contact), "drive_time": float(self.drive_time),
                "back_time": float(self.back_time), "impacts": {k: float(v) for k, v in self.impacts.items()},
                "impact_velocity": {k: num(v) for k, v in self.impact_velocity.items()},
                "periods": float(self.periods), "samples": int(self.samples)}

    def __str__(self) -> str:
        if not self.loses_contact:
            where = {"drive": "permanent drive-flank contact", "back": "permanent back-flank contact",
                     "none": "no contact"}.get(self.flanks, f"flanks touched: {self.flanks}")
            return f"{where}, no loss of contact, no impacts"
        hits = [f"{f} {self.impacts[f]:.3g}/period (|v| up to {self.impact_velocity[f]:.4g})" for f in _FLANKS
                if self.impacts.get(f)]
        return (f"loses contact {100 * self.out_of_contact:.3g} % of the time; flanks touched: {self.flanks}; "
                f"impacts: {', '.join(hits) if hits else 'none'}")


def _hermite(t0: float, t1: float, x0: float, x1: float, v0: float, v1: float, level: float
             ) -> tuple[float, float]:
    """Locate where the cubic Hermite interpolant on [t0, t1] crosses ``level``; return (time, velocity there)."""
    h = t1 - t0

    def xs(s: float) -> float:
        h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, -2 * s**3 + 3 * s**2, s**3 - s**2
        return h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1 - level

    def vs(s: float) -> float:
        return ((6 * s**2 - 6 * s) * x0 + (3 * s**2 - 4 * s + 1) * h * v0 + (-6 * s**2 + 6 * s) * x1
                + (3 * s**2 - 2 * s) * h * v1) / h

    lo, hi = 0.0, 1.0
    f_lo = xs(lo)
    for _ in range(60):  # bisection: the bracket holds a sign change of the interpolant
        mid = 0.5 * (lo + hi)
        f_mid = xs(mid)
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    s = 0.5 * (lo + hi)
    return t0 + s * h, vs(s)


def contact_facts(t: np.ndarray, x: np.ndarray, v: np.ndarray, b: float, period: float) -> Contact:
    """Return the contact facts of a dense trace (t, x, v) at clearance b'.

    Parameters
    ----------
    t, x, v : ndarray, shape (m,)
        Times (increasing), displacement and relative velocity (v = dx/dt) of the trace, m >= 2.
    b : float
        The clearance b' (>= 0).
    period : float
        The forcing period (impacts are counted per period).

    Returns
    -------
    Contact
        The facts over [t[0], t[-1]].

    Raises
    ------
    ValueError
        Fewer than two samples, times not increasing, or b' < 0.
    """
    t, x, v = (np.asarray(a, dtype=float) for a in (t, x, v))
    if len(t) < 2 or not np.all(np.diff(t) > 0):
        raise ValueError("contact_facts: need at least two samples at increasing times")
    if not b >= 0:
        raise ValueError(f"contact_facts: the clearance b' = {b} must be >= 0")
    state = np.where(x > b, 1, np.where(x < -b, -1, 0))
    span = t[-1] - t[0]
    same = state[:-1] == state[1:]
    dt = np.diff(t)
    tally = _Tally({s: float(dt[same & (state[:-1] == s)].sum()) for s in (1, 0, -1)})
    for i in np.flatnonzero(~same):
        tally.interval(t, x, v, b, int(i), int(state[i]), int(state[i + 1]))
    touched = (bool(np.any(state == 1)), bool(np.any(state == -1)))
    flanks = "both" if all(touched) else "drive" if touched[0] else "back" if touched[1] else "none"
    periods = span / period
    return Contact(flanks, bool(np.any(state == 0)), tally.time[0] / span, tally.time[1] / span,
                   tally.time[-1] / span, {f: tally.impacts[f] / periods for f in _FLANKS}, tally.speed, periods,
                   int(round((len(t) - 1) / periods)))


class _Tally:
    """Time per contact state (+1 drive, 0 free, −1 back), impacts and their largest speeds, by flank."""

    def __init__(self, time: dict[int, float]) -> None:
        self.time = time
        self.impacts = {f: 0 for f in _FLANKS}
        self.speed = {f: math.nan for f in _FLANKS}

    def interval(self, t: np.ndarray, x: np.ndarray, v: np.ndarray, b: float, i: int, first: int, last: int
                 ) -> None:
        """Split the sample interval [t_i, t_i+1], where the contact state changes, at its located crossings."""
        cuts = sorted(_hermite(t[i], t[i + 1], x[i], x[i + 1], v[i], v[i + 1], level) + (level,)
                      for level in (b, -b) if (x[i] > level) != (x[i + 1] > level))
        now, s = t[i], first
        for tc, vc, level in cuts:
            self.time[s] += tc - now
            now = tc
            after = (1 if vc > 0 else 0) if level == b else (0 if vc > 0 else -1)
            if after != 0 and s == 0:  # free flight ends on a flank: an impact
                self.hit("drive" if after == 1 else "back", abs(vc))
            s = after
        self.time[last] += t[i + 1] - now

    def hit(self, flank: str, speed: float) -> None:
        """Count one impact on ``flank`` at ``speed``."""
        self.impacts[flank] += 1
        self.speed[flank] = speed if math.isnan(self.speed[flank]) else max(self.speed[flank], speed)


def trace_contact(fmu: Any, period: float, periods: float, samples: int = DEFAULT_SAMPLES) -> Contact | None:
    """Continue the run on ``fmu`` for ``periods`` forcing periods with a dense trace; return its contact facts.

    Parameters
    ----------
    fmu : GearFMU
        A running instance (initialized; its trajectory is continued from where it is).
    period : float
        The run's forcing period.
    periods : float
        Forcing periods traced (> 0).
    samples : int
        Trace samples per forcing period.

    Returns
    -------
    Contact or None
        The facts; None for a model without a clearance role, or where the motion leaves the FMU's bound.
    """
    roles = fmu.model.roles
    if roles.clearance is None or len(roles.state) < 2:
        return None
    count = max(2, int(round(periods * samples)))
    step = periods * period / count
    start = fmu.get(roles.state[:2])
    t0 = fmu.time
    try:
        real, _, _ = fmu.sampler(roles.state[:2])(step, count)
    except UnboundedMotion:
        return None
    b = float(fmu.get([roles.clearance])[0])
    t = t0 + step * np.arange(count + 1)
    xv = np.vstack([start, real])
    return contact_facts(t, xv[:, 0], xv[:, 1], b, period)

