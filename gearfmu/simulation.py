"""Run the gear-mesh FMU: time histories and stroboscopic Poincaré samples.

System definition (the FMU and a parameter mapping) is kept apart from the
analysis: these functions return plain numpy arrays.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .fmu import GearFMU, UnboundedMotion

__all__ = ["Result", "SectionRun", "forcing_period", "poincare", "section_run", "simulate"]

_TRACE = ("x", "v", "mesh_force", "contact")


@dataclass
class Result:
    """A sampled time history of one run.

    Attributes
    ----------
    t, x, v, mesh_force, contact : ndarray
        Samples at the communication points (``contact`` as float: +1, 0, -1).
    params : dict
        Every parameter and input value of the run.
    b_eff : float
        The effective half backlash b' of the run (an FMU output).
    """

    t: np.ndarray
    x: np.ndarray
    v: np.ndarray
    mesh_force: np.ndarray
    contact: np.ndarray
    params: dict[str, float] = field(default_factory=dict)
    b_eff: float = float("nan")

    @property
    def omega_h(self) -> float:
        """Mesh frequency of the run."""
        return float(self.params.get("omega_h", 1.0))


def forcing_period(params: Mapping[str, float]) -> float:
    """Return the forcing period 2π/omega_h."""
    return 2.0 * np.pi / float(params.get("omega_h", 1.0))


def _full_params(fmu: GearFMU, params: Mapping[str, float] | None) -> dict[str, float]:
    full = fmu.start_values()
    for name, value in (params or {}).items():
        fmu.variable(name)  # unknown names fail early, with a hint
        full[name] = float(value)
    return full


def simulate(
    params: Mapping[str, float] | None = None,
    t_end: float | None = None,
    dt: float | None = None,
    t_start: float = 0.0,
    fmu: GearFMU | None = None,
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
        Samples before ``t_start`` are integrated but not returned (transient).
    fmu : GearFMU, optional
        An instance to reuse (it is reset); by default a new one is made.

    Returns
    -------
    Result
        Samples from ``t_start`` to ``t_end``.
    """
    own = fmu is None
    g = GearFMU() if fmu is None else fmu
    try:
        full = _full_params(g, params)
        period = forcing_period(full)
        t_end = 200 * period if t_end is None else float(t_end)
        dt = period / 64 if dt is None else float(dt)
        if not dt > 0:
            raise ValueError(f"dt = {dt} must be > 0")
        if not t_end > t_start >= 0:
            raise ValueError(f"need 0 <= t_start < t_end, got t_start = {t_start}, t_end = {t_end}")
        g.setup(params)
        if t_start > 0:
            g.advance_to(t_start)
        n = int(np.floor((t_end - t_start) / dt * (1 + 1e-12))) + 1
        times = t_start + dt * np.arange(n)
        out = np.empty((n, len(_TRACE)))
        read, _ = g.reader(_TRACE[:3])
        out[0, :3] = read()
        out[0, 3] = g.get(["contact"])[0]
        for i in range(1, n):
            g.advance_to(times[i])
            out[i, :3] = read()
            out[i, 3] = g.get(["contact"])[0]
        b_eff = float(g.get(["b_eff"])[0])
        return Result(times, out[:, 0], out[:, 1], out[:, 2], out[:, 3], full, b_eff)
    finally:
        if own:
            g.close()


@dataclass
class SectionRun:
    """Raw outcome of one stroboscopic run (see :func:`section_run`).

    Attributes
    ----------
    points : ndarray, shape (m, 2)
        Section points (x, v); m < record if the motion became unbounded.
    exponents : ndarray, shape (2,)
        (λ1, λ2) per unit time over the recorded window (NaN if unbounded).
    final : ndarray, shape (2,)
        The state (x, v) at the end of the run.
    unbounded : bool
        The FMU left ``|x| <= x_max``.
    """

    points: np.ndarray
    exponents: np.ndarray
    final: np.ndarray
    unbounded: bool


def with_start(params: Mapping[str, float] | None, x0: tuple[float, float] | None) -> dict[str, float]:
    """Return a copy of ``params`` with the initial state (x, v) = ``x0`` applied, if given."""
    p = dict(params or {})
    if x0 is not None:
        p["x0"], p["v0"] = float(x0[0]), float(x0[1])
    return p


def section_run(fmu: GearFMU, params: Mapping[str, float], transient: int, record: int) -> SectionRun:
    """Run ``transient`` forcing periods in one doStep, then record ``record`` section points.

    Parameters
    ----------
    fmu : GearFMU
        The instance (it is reset).
    params : mapping
        Parameter values by name.
    transient, record : int
        Forcing periods before and during recording.
    """
    if transient < 0 or record < 1:
        raise ValueError(f"need transient >= 0 and record >= 1, got {transient}, {record}")
    full = _full_params(fmu, params)
    period = forcing_period(full)
    fmu.setup(params)
    read, _ = fmu.reader(("x", "v", "lyap_sum", "lyap_sum2"))
    pts = np.empty((record, 2))
    try:
        if transient:
            fmu.advance_to(transient * period)
        start = read().copy()
        for k in range(record):
            fmu.advance_to((transient + k + 1) * period)
            pts[k] = read()[:2]
    except UnboundedMotion:
        done = max(0, int(round(fmu.time / period)) - transient)
        return SectionRun(pts[: min(done, record)], np.full(2, np.nan), read()[:2].copy(), True)
    end = read()
    return SectionRun(pts, (end[2:] - start[2:]) / (record * period), end[:2].copy(), False)


def poincare(
    params: Mapping[str, float] | None = None,
    transient: int = 1000,
    record: int = 256,
    x0: tuple[float, float] | None = None,
    fmu: GearFMU | None = None,
) -> np.ndarray:
    """Return stroboscopic samples (x, v) at t = k·2π/omega_h after a transient.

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
    x0 : (float, float), optional
        Initial state (x, v); overrides ``params['x0']``, ``params['v0']``.
    fmu : GearFMU, optional
        An instance to reuse.

    Returns
    -------
    ndarray, shape (record, 2)
        The section points (x, v); fewer rows if the motion became unbounded.
    """
    own = fmu is None
    g = GearFMU() if fmu is None else fmu
    try:
        return section_run(g, with_start(params, x0), transient, record).points
    finally:
        if own:
            g.close()
