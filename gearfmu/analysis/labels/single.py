"""Single runs: the motion at one parameter set, and the panel of one run with its label.

The panel is a time history, a section and a spectrum. The classification rules are
:mod:`gearfmu.analysis.labels.motion`'s; with settled labels (``settle``, the default) the label is the settled one
(:func:`gearfmu.analysis.labels.settled.labelled_run`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

from ...fmi.fmu import FMULike, instance
from ..runs.contact import trace_contact
from ..runs.simulation import result_of
from ..settings import Settings
from .motion import Motion, classified_run, motion_of
from .settled import labelled_run

if TYPE_CHECKING:
    from ..runs.simulation import Result

__all__ = ["classify", "panel"]


def _settings(settings: Settings | None, options: Mapping[str, Any], what: str) -> Settings:
    """Return the Settings of a single-run analysis from ``settings`` and Settings fields by name."""
    names = {f.name for f in dataclasses.fields(Settings)}
    unknown = set(options) - names
    if unknown:
        raise TypeError(f"{what}: unknown option(s) {', '.join(sorted(unknown))}; valid: {', '.join(sorted(names))}")
    return dataclasses.replace(settings or Settings(), **options)


def classify(
    params: Mapping[str, float] | None = None,
    *,
    x0: tuple[float, ...] | None = None,
    fmu: FMULike = None,
    settings: Settings | None = None,
    **options: Any,
) -> Motion:
    """Run the FMU and classify the motion (rules in the module docstring).

    Parameters
    ----------
    params : mapping, optional
        Parameter values by name.
    x0 : tuple of float, optional
        Initial state; overrides the initial-state parameters in ``params``.
    fmu : GearFMU, model name or FMU path, optional
        An instance to reuse, or the FMU of a new one (default SpurGearMesh; :func:`gearfmu.fmi.fmu.fmu_file`).
    settings : Settings, optional
        Transient, record and classification settings (:class:`gearfmu.analysis.settings.Settings`).
    **options
        Any field of Settings by name (``transient=300, record=64, max_period=..., ptol=..., chaos_margin=...``),
        overriding ``settings``.

    Returns
    -------
    Motion
        The label (motion and period), the exponents, the section points, the contact facts (does it rattle
        here?) and, with settled labels, whether and after how many periods the run settled.
    """
    st = _settings(settings, options, "classify")
    with instance(fmu) as g:
        p = g.model.with_state(params, x0)
        sr = labelled_run(g, p, st)
        m = motion_of(sr.run, sr.motion, sr.period, sr)
        if not sr.run.unbounded:
            m.contact = trace_contact(g, sr.run.period, st.record)
        return m


def panel(
    params: Mapping[str, float] | None = None,
    *,
    periods: int = 40,
    samples: int = 64,
    x0: tuple[float, ...] | None = None,
    fmu: FMULike = None,
    settings: Settings | None = None,
    **options: Any,
) -> tuple[Result, Motion]:
    """Classify the motion and record its time history in one run (the four-panel figure's data).

    After the transient, ``samples`` trace samples per period cover the first ``periods`` forcing
    periods and the section points of the same run cover ``record`` periods. With ``settle`` (the default) the
    label is the settled one (:func:`gearfmu.analysis.labels.settled.labelled_run`) and the panel's run is the same
    trajectory, its transient the periods the label settled after.

    Parameters
    ----------
    params : mapping, optional
        Parameter values by name.
    periods : int
        Forcing periods of the time history.
    samples : int
        Samples per forcing period.
    x0 : tuple of float, optional
        Initial state, as for :func:`classify`.
    fmu : GearFMU, model name or FMU path, optional
        As for :func:`classify`.
    settings : Settings, optional
        As for :func:`classify`.
    **options
        Any field of Settings by name.

    Returns
    -------
    Result
        The time history (from the end of the transient).
    Motion
        The classification, with the section points.
    """
    st = _settings(settings, options, "panel")
    with instance(fmu) as g:
        p = g.model.with_state(params, x0)
        if not st.settle:
            run, motion, period = classified_run(g, p, st.transient, st.record, st.max_period, st.ptol,
                                                 st.chaos_margin, samples=samples, trace_periods=periods)
            return result_of(g, run), motion_of(run, motion, period)
        sr = labelled_run(g, p, st)  # how long the run takes to settle; then the panel's window from there
        run, _, _ = classified_run(g, p, sr.transient, st.record, st.max_period, st.ptol, st.chaos_margin,
                                   samples=samples, trace_periods=periods)
        return result_of(g, run), motion_of(run, sr.motion, sr.period, sr)
