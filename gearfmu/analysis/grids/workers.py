"""The workers the analyses run on the grid engine (:mod:`gearfmu.engine.grid`).

:class:`Classify` records one trajectory at a grid point and labels it (motion, period, Lyapunov exponents,
and, where asked for, the section points, one field per state variable named after it): the worker of
:func:`gearfmu.sweep`, :func:`gearfmu.map2d` (without points), :func:`gearfmu.basins` and
:func:`gearfmu.census` (whose attractors are identified from the points afterwards). :class:`Sections`
records the section points only. Each asks the FMU for only what it reads: where the model has a
``tangents`` parameter, Classify the Lyapunov vectors without the state-transition matrix and extremes,
Sections nothing beside the state.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...engine.grid import Field
from ...fmi.fmu import FMUError, GearFMU
from ...fmi.model import Model
from ..labels.settled import labelled_run
from ..runs.record import Trajectory, flank_class, record
from ..settings import Settings

__all__ = ["Classify", "Sections", "TANGENTS_ALL", "TANGENTS_EXPONENTS", "TANGENTS_NONE", "section_field"]

#: The ``tangents`` setting of a worker that reads the state only.
TANGENTS_NONE = 0

#: The ``tangents`` setting of a worker that reads the Lyapunov sums but not the state-transition matrix.
TANGENTS_EXPONENTS = 1
#: The ``tangents`` setting that computes everything (the Lyapunov vectors, the state-transition matrix and
#: the extremes of x): the model's default.
TANGENTS_ALL = 2


def section_field(name: str) -> str:
    """Return the field of the section points of state variable ``name`` (e.g. ``section_x``).

    Parameters
    ----------
    name : str
        A state variable.

    Returns
    -------
    str
        The field's name.
    """
    return f"section_{name}"


def _sections(fmu: GearFMU, run: Trajectory, record: int) -> dict[str, np.ndarray]:
    """One field of ``record`` section points per state variable (NaN past an unbounded run's end)."""
    out = {}
    for j, name in enumerate(fmu.model.roles.state):
        col = np.full(record, np.nan)
        col[: len(run.points)] = run.points[:, j]
        out[section_field(name)] = col
    return out


@dataclass(frozen=True)
class Classify:
    """Label the motion at a grid point (:func:`gearfmu.analysis.labels.motion.classified_run`).

    Parameters
    ----------
    points : bool
        Return the section points (maps need only exponents and labels).
    flanks : bool
        Also the flank class of the settled motion (:func:`gearfmu.analysis.runs.record.flank_class`): after the
        labelled window, one more window of ``record`` periods in one doStep, whose located extremes of x
        (the model's extremes role) and clearance b' it records (the model then integrates its tangent vectors).
    """

    points: bool = True
    flanks: bool = False

    def fields(self, model: Model, settings: Settings) -> dict[str, Field]:
        """Return the fields: exponents, period, motion (``"invalid"`` where refused) and section points.

        Parameters
        ----------
        model : Model
            The model the grid runs.
        settings : Settings
            The run's settings (transient, record, ...).

        Returns
        -------
        dict
            Field name → :class:`~gearfmu.engine.grid.Field` (dtype and shape per point).
        """
        out = {"exponents": Field((len(model.roles.exponents),), "f8", np.nan), "period": Field((), "i8", 0),
               "motion": Field((), "U16", "invalid")}
        if self.points:
            out.update({section_field(n): Field((settings.record,), "f8", np.nan) for n in model.roles.state})
        if settings.settle:  # the settled label's own fields (gearfmu.analysis.labels.settled)
            out.update(settled=Field((), "?", False), transient=Field((), "i8", 0), spread=Field((), "f8", np.nan),
                       guess=Field((), "U16", ""))
        if self.flanks:
            model.require("extremes", "clearance")
            out.update({"flanks": Field((), "U16", ""), "clearance": Field((), "f8", np.nan),
                        **{name: Field((), "f8", np.nan) for name in model.roles.extremes}})
        return out

    def options(self, model: Model) -> dict[str, float]:
        """Return the FMU options: only the Lyapunov vectors, where the model can leave out the rest.

        Parameters
        ----------
        model : Model
            The model the grid runs.

        Returns
        -------
        dict
            Parameter name → value (``tangents``; the extremes too for flanks).
        """
        if not model.roles.tangents:
            return {}
        return {model.roles.tangents: TANGENTS_ALL if self.flanks else TANGENTS_EXPONENTS}

    def __call__(self, fmu: GearFMU, params: dict[str, float], settings: Settings
                 ) -> tuple[Mapping[str, Any], Sequence[float] | None]:
        """Record and label one trajectory; its fields and final state (None if it became unbounded)."""
        sr = labelled_run(fmu, params, settings)
        run = sr.run
        out: dict[str, Any] = {"exponents": run.exponents, "period": sr.period or 0, "motion": sr.motion}
        if sr.settled is not None:
            out.update(settled=sr.settled, transient=sr.transient, spread=sr.spread, guess=sr.guess)
        if self.points:
            out.update(_sections(fmu, run, settings.record))
        if self.flanks and not run.unbounded:
            out.update(_flanks(fmu, run.period * len(run.points)))  # the record window (shorter at low speed)
        return out, (None if run.unbounded else run.final)


def _flanks(fmu: GearFMU, span: float) -> dict[str, Any]:
    """Return the flank class over one more doStep of ``span`` from where the run ended."""
    roles = fmu.model.roles
    try:
        fmu.advance(span)
    except FMUError:
        return {"flanks": "unbounded"}
    lo, hi = (float(v) for v in fmu.get(roles.extremes))
    b = float(fmu.get([roles.clearance])[0])
    return {"flanks": flank_class(lo, hi, b), roles.extremes[0]: lo, roles.extremes[1]: hi, "clearance": b}


@dataclass(frozen=True)
class Sections:
    """The section points only (the data of a bifurcation diagram), integrated without any tangent vector."""

    def fields(self, model: Model, settings: Settings) -> dict[str, Field]:
        """Return one ``section_<state>`` field per state variable.

        Parameters
        ----------
        model : Model
            The model the grid runs.
        settings : Settings
            The run's settings (transient, record, ...).

        Returns
        -------
        dict
            Field name → :class:`~gearfmu.engine.grid.Field`.
        """
        return {section_field(n): Field((settings.record,), "f8", np.nan) for n in model.roles.state}

    def options(self, model: Model) -> dict[str, float]:
        """Return the FMU options: no tangent vectors, where the model can leave them out.

        Parameters
        ----------
        model : Model
            The model the grid runs.

        Returns
        -------
        dict
            Parameter name → value.
        """
        return {model.roles.tangents: TANGENTS_NONE} if model.roles.tangents else {}

    def __call__(self, fmu: GearFMU, params: dict[str, float], settings: Settings
                 ) -> tuple[Mapping[str, Any], Sequence[float] | None]:
        """Record the section points of one run; its final state (None if it became unbounded)."""
        run = record(fmu, params, settings.transient, settings.record)
        return _sections(fmu, run, settings.record), (None if run.unbounded else run.final)
