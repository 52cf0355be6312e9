"""Settled labels: a run is labelled only once it has settled, never from a transient.

A long chaotic transient looks chaotic in any one record window (Fig. 18's ξ = 0.01 is chaotic after the usual
1000 periods and settles on period 1 by 2000). :func:`settled_run` therefore records a first window after the
requested transient and then keeps integrating the *same* trajectory, doubling the transient (T, 2T, 4T, ...,
and the cap itself as the last) and recording a window at each, until two consecutive windows agree:

* both **periodic** with the same period and the same cycle of section points (up to a cyclic shift, within
  ``ptol`` relative to the points' extent);
* both **chaotic** (largest exponent above the chaos margin in each window), or both **quasi-periodic**, and
  the later window comes after at least ``settle_aperiodic`` periods (default 10 000): a long chaotic transient
  agrees with itself window after window, so an aperiodic label needs a long run as well;
* **unbounded** settles at once (the motion has left the FMU's bound).

A run that has not settled in the window after ``settle_cap`` periods is labelled ``"transient"``, with
its last label kept as the guess; it is never called chaotic. The cost per point is bounded by
``settle_cap + record`` periods (the worst case), and a point that settles at once costs one more window than an
unsettled label (``2 transient + record`` periods in all); a chaotic point costs at least ``settle_aperiodic +
record``. Not used: searching the chaotic windows' points for a stable periodic orbit with
:func:`gearfmu.periodic_orbit` as the sign of a transient. At s = 0.6, ΔT = 50 K, ξ = 0.01 (a chaotic
transient) Newton from its points finds the stable period-1 orbit it later settles on, but at s = 0.6,
ΔT = 20 K (a chaotic attractor that persists) it finds a coexisting stable period-1 orbit just as readily, so
the search cannot tell the two apart.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..runs.record import Trajectory, window
from .motion import canonical_cycle, classified_run, label

if TYPE_CHECKING:
    from ...fmi.fmu import GearFMU
    from ..settings import Settings

__all__ = ["TRANSIENT", "SettledRun", "cycles_agree", "labelled_run", "next_transient", "settled_run"]

#: The label of a run that had not settled by the cap.
TRANSIENT = "transient"


@dataclass
class SettledRun:
    r"""A settled label and the window it was read from.

    Attributes
    ----------
    run : Trajectory
        The last record window (its section points and exponents).
    motion : str
        The label, or ``"transient"`` when the run had not settled by the cap.
    period : int or None
    settled : bool or None
        None where the run was labelled without settling (:func:`labelled_run` with ``settle`` off).
    transient : int
        Forcing periods integrated before the last window.
    spread : float
        \|λ_max(last window) − λ_max(the window before)\| (NaN with one window).
    guess : str
        The last window's own label (what a ``"transient"`` run looked like when the cap was reached).
    """

    run: Trajectory
    motion: str
    period: int | None
    settled: bool | None
    transient: int
    spread: float
    guess: str


def cycles_agree(a: np.ndarray, b: np.ndarray, period: int, ptol: float) -> bool:
    """Return whether the last ``period`` section points of two windows are one cycle (up to a cyclic shift).

    Parameters
    ----------
    a, b : ndarray
        The section points of the two windows.
    period : int
        The cycle's length.
    ptol : float
        Relative tolerance.

    Returns
    -------
    bool
        True where they agree.
    """
    scale = max(1.0, float(np.max(np.ptp(np.vstack([a, b]), axis=0))))
    return bool(np.max(np.abs(canonical_cycle(a, period) - canonical_cycle(b, period))) <= ptol * scale)


def _agree(first: tuple[Trajectory, str, int | None], second: tuple[Trajectory, str, int | None], ptol: float,
           long_enough: bool) -> bool:
    (r1, m1, p1), (r2, m2, p2) = first, second
    if m1 != m2:
        return False
    if m1 == "periodic":
        return p1 is not None and p1 == p2 and cycles_agree(r1.points, r2.points, p1, ptol)
    if m1 in ("chaotic", "quasi-periodic"):
        return long_enough
    return m1 == "unbounded"


def next_transient(t: int, settings: Settings) -> int:
    """Return the transient of the window after one of ``t`` periods: doubled, one record further at least.

    The cap itself is the last; :func:`settled_run` follows this schedule and the probabilities' work
    accounting replays it.

    Parameters
    ----------
    t : int
        The last window's transient.
    settings : Settings
        ``record`` and ``settle_cap``.

    Returns
    -------
    int
        The next window's transient.
    """
    return min(max(2 * t, t + settings.record + 1), settings.settle_cap)


def settled_run(fmu: GearFMU, params: Mapping[str, float], settings: Settings) -> SettledRun:
    """Label one run on ``fmu`` once two consecutive record windows agree (rules in the module docstring).

    Parameters
    ----------
    fmu : GearFMU
        An instance of a model with state, frequency and exponent roles (it is reset).
    params : mapping
        Parameter and input values (the initial state included).
    settings : Settings
        Transient (the first window's), record (each window's), the classification settings, settle_cap and
        settle_aperiodic.

    Returns
    -------
    SettledRun
        The last window's run and label, whether it settled, after how many periods, and the spread.
    """
    st = settings
    run, motion, period = classified_run(fmu, params, st.transient, st.record, st.max_period, st.ptol,
                                         st.chaos_margin)
    t, spread = int(st.transient), math.nan
    while not run.unbounded:
        if t >= st.settle_cap:
            return SettledRun(run, TRANSIENT, period, False, t, spread, motion)
        t_next = next_transient(t, st)
        nxt = window(fmu, run.params, t_next, st.record)
        m2, p2 = label(nxt.points, float(nxt.exponents[0]), nxt.unbounded, st.max_period, st.ptol, st.chaos_margin)
        spread = abs(float(nxt.exponents[0]) - float(run.exponents[0]))
        if _agree((run, motion, period), (nxt, m2, p2), st.ptol, t_next >= st.settle_aperiodic):
            return SettledRun(nxt, m2, p2, True, t_next, spread, m2)
        run, motion, period, t = nxt, m2, p2, t_next
    return SettledRun(run, motion, period, True, t, spread, motion)


def decays(fmu: GearFMU, params: Mapping[str, float]) -> float:
    """Return ζT, the damping times in one forcing period of ``params`` (NaN for a model without a damping role).

    Parameters
    ----------
    fmu : GearFMU
        The instance (its model's damping and frequency roles).
    params : mapping
        Parameter values (start values where not given).

    Returns
    -------
    float
        ζ · 2π/ω, or NaN.
    """
    model = fmu.model
    name = model.roles.damping
    if name is None or not model.roles.frequency:
        return math.nan
    zeta = float(params.get(name, model.variables[name].start))
    return zeta * model.forcing_period(params)


def labelled_run(fmu: GearFMU, params: Mapping[str, float], settings: Settings) -> SettledRun:
    """Label one run as ``settings`` say: :func:`settled_run` with ``settle``, else one window after the transient.

    The one place where classify and the grid workers choose between the two (``settled`` is None without
    ``settle``).

    Parameters
    ----------
    fmu : GearFMU
        The instance (it is reset).
    params : mapping
        Parameter and input values.
    settings : Settings
        The settings (``settle`` chooses).

    Returns
    -------
    SettledRun
        The run and its label.
    """
    st = settings.for_decay(decays(fmu, params))
    if st.settle:
        return settled_run(fmu, params, st)
    run, motion, period = classified_run(fmu, params, st.transient, st.record, st.max_period, st.ptol,
                                         st.chaos_margin)
    return SettledRun(run, motion, period, None, int(st.transient), math.nan, motion)
