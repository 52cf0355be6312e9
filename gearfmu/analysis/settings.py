"""The one settings object of the analyses, and how a call's keyword options split into it and Execution.

:class:`Settings` says how each grid point is run and labelled (transient, record, classification
tolerances); :class:`gearfmu.engine.execution.Execution` says where the points run and where they are stored. Every
analysis takes both (``settings=``, ``execution=``) and any of their fields by name as a keyword option.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..engine.execution import Execution
from ..fmi.validation import check_result_size, grid_bytes

__all__ = ["DEFAULT_CHAOS_MARGIN", "DEFAULT_MAX_PERIOD", "DEFAULT_PTOL", "DEFAULT_SETTLE_APERIODIC",
           "DEFAULT_SETTLE_CAP", "DECAY_LIMIT", "Settings", "split_options"]

DEFAULT_PTOL = 1e-6
DEFAULT_CHAOS_MARGIN = 2e-3
DEFAULT_MAX_PERIOD = 64
#: Most forcing periods a settled label may integrate before its last record window
#: (:mod:`gearfmu.analysis.labels.settled`).
DEFAULT_SETTLE_CAP = 16000
#: Fewest forcing periods before the last window of a settled chaotic or quasi-periodic label.
DEFAULT_SETTLE_APERIODIC = 10000
#: Damping times per forcing period above which :meth:`Settings.for_decay` shortens the run lengths.
DECAY_LIMIT = 20.0


@dataclass(frozen=True)
class Settings:
    """How each value is run and classified (the same for every value of a sweep, map, basin grid ...).

    Attributes
    ----------
    transient : int
        Forcing periods discarded per run (integrated in one doStep).
    record : int
        Forcing periods recorded on the Poincaré section.
    max_period, ptol, chaos_margin
        Classification settings (:mod:`gearfmu.analysis.labels.motion`).
    settle : bool
        Give a label only once the run has settled (:func:`gearfmu.analysis.labels.settled.settled_run`): the transient
        doubles until two consecutive record windows agree; a run that has not settled by ``settle_cap`` periods
        is labelled ``"transient"``. On by default; ``settle=False`` labels from one window after the transient
        (the benchmark's fixed work, and the one-window numbers the report quotes beside the settled ones).
    settle_cap : int
        The most periods integrated before the last window of a settled label.
    settle_aperiodic : int
        The fewest periods integrated before the last window of a settled chaotic or quasi-periodic label (a
        long chaotic transient agrees with itself window after window).
    decay_scaled : bool
        Shorten the run lengths where one forcing period holds more than :data:`DECAY_LIMIT` damping times (a
        low speed): :meth:`for_decay`, applied to each run by the model's damping role. On by default.
    """

    transient: int = 1000
    record: int = 256
    max_period: int = DEFAULT_MAX_PERIOD
    ptol: float = DEFAULT_PTOL
    chaos_margin: float = DEFAULT_CHAOS_MARGIN
    settle: bool = True
    settle_cap: int = DEFAULT_SETTLE_CAP
    settle_aperiodic: int = DEFAULT_SETTLE_APERIODIC
    decay_scaled: bool = True

    def __post_init__(self) -> None:
        if self.transient < 0 or self.record < 2:
            raise ValueError(f"need transient >= 0 and record >= 2, got {self.transient}, {self.record}")
        if self.settle and self.settle_cap < self.transient:
            raise ValueError(f"settle_cap = {self.settle_cap} is below transient = {self.transient}")
        check_result_size(grid_bytes(1, self.record), f"one run of {self.record} section points")

    def as_dict(self) -> dict[str, Any]:
        """Return the settings as written into run.json and result metadata (settle only where it is on).

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        out = {"transient": int(self.transient), "record": int(self.record), "max_period": int(self.max_period),
               "ptol": float(self.ptol), "chaos_margin": float(self.chaos_margin)}
        if self.settle:
            out.update(settle=True, settle_cap=int(self.settle_cap), settle_aperiodic=int(self.settle_aperiodic))
        if not self.decay_scaled:
            out["decay_scaled"] = False
        return out

    def for_decay(self, decays: float) -> Settings:
        """Return the settings of a run whose forcing period holds ``decays`` damping times.

        The run lengths count forcing periods; what a transient needs is damping times. Where one period holds
        n = ζT > :data:`DECAY_LIMIT` damping times (T = 2π/ω; a low speed, where the natural frequency is many
        times the mesh frequency), every count N becomes ceil(N · DECAY_LIMIT / n): as many damping times as N
        periods hold at n = DECAY_LIMIT, at least 3 periods of transient and 16 recorded (period-8 motions are
        still told apart). Nothing changes where n <= DECAY_LIMIT (ω >= 2πζ / DECAY_LIMIT ≈ 0.0157 at ζ = 0.05)
        or with ``decay_scaled`` off.

        Parameters
        ----------
        decays : float
            The damping times ζT per forcing period (NaN or 0: no damping role; nothing changes).

        Returns
        -------
        Settings
            These settings, or a copy with shorter ``transient``, ``record``, ``settle_cap`` and
            ``settle_aperiodic``.
        """
        if not self.decay_scaled or not (decays > DECAY_LIMIT) or not math.isfinite(decays):
            return self
        f = DECAY_LIMIT / decays
        transient = min(self.transient, max(3, math.ceil(self.transient * f)))
        record = min(self.record, max(16, math.ceil(self.record * f)))
        cap = min(self.settle_cap, max(transient, math.ceil(self.settle_cap * f)))
        aperiodic = min(self.settle_aperiodic, max(transient, math.ceil(self.settle_aperiodic * f)))
        return dataclasses.replace(self, transient=transient, record=record, settle_cap=cap,
                                   settle_aperiodic=aperiodic)


def split_options(settings: Settings | None, execution: Execution | None,
                  options: Mapping[str, Any]) -> tuple[Settings, Execution]:
    """Build the Settings and Execution of a call from objects and/or keyword options.

    ``options`` may name any field of either (``transient=``, ``jobs=``, ``out=`` ...); they override
    the given objects.

    Parameters
    ----------
    settings : Settings or None
        Given settings.
    execution : Execution or None
        Given execution.
    options : mapping
        Keyword options.

    Returns
    -------
    settings : Settings
        The settings.
    execution : Execution
        The execution.

    Raises
    ------
    TypeError
        An unknown option; the message lists the valid ones.
    """
    s_fields = {f.name for f in dataclasses.fields(Settings)}
    e_fields = {f.name for f in dataclasses.fields(Execution)}
    unknown = set(options) - s_fields - e_fields
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(sorted(unknown))}; valid: "
                        f"{', '.join(sorted(s_fields | e_fields))}")
    s = dataclasses.replace(settings or Settings(), **{k: v for k, v in options.items() if k in s_fields})
    e = dataclasses.replace(execution or Execution(), **{k: v for k, v in options.items() if k in e_fields})
    return s, e
