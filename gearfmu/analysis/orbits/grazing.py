r"""How a periodic orbit changes at a grazing: the square-root and three-halves scaling laws, measured.

At a grazing the orbit touches a contact surface x = ±b' with v = 0. On the side of the parameter where it
crosses the surface (gains a short contact or a short free flight), the map near the grazing is the smooth
map composed with a discontinuity map. For a piecewise-smooth flow that is continuous with a discontinuous
Jacobian, as SpurGearMesh's contact law, that correction is O(δ^{3/2}) with δ the distance of the parameter
from its grazing value (di Bernardo, Budd, Champneys & Kowalczyk, *Piecewise-smooth Dynamical Systems*,
Springer 2008, §4.4 and ch. 7; Dankowicz & Nordmark 2000). So, against the orbit that does not switch (the
*smooth branch*, continued analytically through the grazing),

    \|μ − μ_smooth\| ~ C_μ δ^{1/2},        ‖z* − z*_smooth‖ ~ C_z δ^{3/2},

and on the other side the orbit *is* the smooth one. :func:`grazing_scaling` measures both: it locates the
grazing value to rounding (Newton on the orbit equations plus the grazing condition), computes the orbits at
δ = 1e-8 … 1e-4 on both sides with Newton polished to rounding, takes the smooth branch from its own side (a
degree-5 interpolation through the grazing orbit and five orbits at up to ``span`` on the side that does
not switch, extrapolated across: its error is far below the measured differences), and fits exponent and
coefficient of each law by least squares in log–log.

The semi-analytic integrator (``method = 0``) locates every switching exactly, however short the excursion;
an integrator that checks the sign at its step ends, DOP853 (``method = 1``), steps over excursions shorter
than a step and so sees the smooth orbit at small δ: docs/integrators.md shows both.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.trace import Trace, npz_path
from ...fmi.fmu import FMULike, instance
from .augmented import Augmented
from .periodic import GRAZING_TESTS, Bifurcation, OrbitError, Shooter

__all__ = ["GrazingScaling", "grazing_scaling"]


@dataclass
class GrazingScaling:
    r"""The measured scaling of an orbit at a grazing (:func:`grazing_scaling`).

    Attributes
    ----------
    param : str
        The parameter.
    value : float
        Its grazing value, located to rounding.
    test : str
        The grazing condition (a key of :data:`gearfmu.analysis.orbits.periodic.GRAZING_TESTS`).
    crossing : int
        +1 or −1: the orbit crosses the surface for param = value + crossing·δ.
    delta : ndarray, shape (k,)
        The distances δ.
    multiplier_change : ndarray, shape (k,)
        \|μ − μ_smooth\| on the crossing side (the larger of the d matched multipliers).
    state_change : ndarray, shape (k,)
        ‖z* − z*_smooth‖₂ of the section point on the crossing side.
    smooth_side : ndarray, shape (k, 2)
        The same two differences on the other side (rounding: the orbit is the smooth one there).
    multiplier_exponent, multiplier_coefficient : float
        The fit \|μ − μ_smooth\| = C δ^a (theory: a = 1/2).
    state_exponent, state_coefficient : float
        The fit ‖z* − z*_smooth‖ = C δ^a (theory: a = 3/2).
    params : dict
        The parameters of the run (the integrator's among them).
    """

    param: str
    value: float
    test: str
    crossing: int
    delta: np.ndarray
    multiplier_change: np.ndarray
    state_change: np.ndarray
    smooth_side: np.ndarray
    multiplier_exponent: float
    multiplier_coefficient: float
    state_exponent: float
    state_coefficient: float
    params: dict[str, float]

    def as_dict(self) -> dict[str, object]:
        """Return the fit and the data as JSON-ready values.

        Returns
        -------
        dict
            JSON-ready values (lists, numbers, strings), one key per field.
        """
        return {"param": self.param, "value": self.value, "test": self.test, "crossing": self.crossing,
                "delta": self.delta.tolist(), "multiplier_change": self.multiplier_change.tolist(),
                "state_change": self.state_change.tolist(), "smooth_side": self.smooth_side.tolist(),
                "multiplier_exponent": self.multiplier_exponent, "multiplier_coefficient": self.multiplier_coefficient,
                "state_exponent": self.state_exponent, "state_coefficient": self.state_coefficient,
                "params": self.params}

    def save(self, out: str | os.PathLike[str]) -> Path:
        """Write ``grazing_scaling.npz`` (a :class:`~gearfmu.engine.trace.Trace`: a row per δ) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed), or the ``.npz`` file.

        Returns
        -------
        Path
            The file.
        """
        d = self.as_dict()
        columns = {k: getattr(self, k) for k in _SCALING_ARRAYS}
        meta = {k: v for k, v in d.items() if k not in _SCALING_ARRAYS}
        return Trace(columns, meta).save(npz_path(out, "grazing_scaling", create=True), view="GrazingScaling")

    @classmethod
    def load(cls, out: str | os.PathLike[str]) -> GrazingScaling:
        """Read a scaling that :meth:`save` wrote.

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``grazing_scaling.npz``).

        Returns
        -------
        GrazingScaling
            The scaling as it was saved.
        """
        tr = Trace.load(npz_path(out, "grazing_scaling"))
        return cls.from_dict({**tr.metadata, **tr.columns})

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> GrazingScaling:
        """Rebuild the scaling from :meth:`as_dict` (a record without ``params``, of gearfmu 0.1, gives none).

        Parameters
        ----------
        d : mapping
            The record.

        Returns
        -------
        GrazingScaling
            The scaling.
        """
        arrays = [np.asarray(d[k], dtype=float) for k in _SCALING_ARRAYS]
        return cls(d["param"], d["value"], d["test"], d["crossing"], *arrays, d["multiplier_exponent"],
                   d["multiplier_coefficient"], d["state_exponent"], d["state_coefficient"], dict(d.get("params", {})))


_SCALING_ARRAYS = ("delta", "multiplier_change", "state_change", "smooth_side")


def _fixed_point(sh: Shooter, z: np.ndarray, params: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Return the fixed point of P^n near z, Newton polished until the step stops shrinking, and its M."""
    d = len(z)
    last = math.inf
    for _ in range(60):
        pz, M, _, _ = sh.flow(z, params)
        dz = np.linalg.solve(M - np.eye(d), -(pz - z))
        step = float(np.max(np.abs(dz)))
        z = z + dz
        if step >= last or step < 1e-17:
            return z, sh.flow(z, params)[1]
        last = step
    raise OrbitError(f"Newton did not settle near {z.tolist()} at {params!r}")


def _matched(mu: np.ndarray, ref: np.ndarray) -> float:
    r"""Return the largest \|μ_i − ref_π(i)\| under the pairing π that makes it smallest (d = 2: two pairings)."""
    from itertools import permutations

    return min(float(np.max(np.abs(mu - ref[list(p)]))) for p in permutations(range(len(mu))))


def _fit(delta: np.ndarray, change: np.ndarray) -> tuple[float, float]:
    ok = change > 0
    if ok.sum() < 2:
        return math.nan, math.nan
    a, c = np.polyfit(np.log(delta[ok]), np.log(change[ok]), 1)
    return float(a), float(math.exp(c))


def grazing_scaling(start: Bifurcation, params: Mapping[str, float] | None = None, *,
                    deltas: np.ndarray | None = None, span: float = 1e-3, fmu: FMULike = None) -> GrazingScaling:
    """Measure the square-root and three-halves laws at a grazing of a branch.

    ``|μ − μ_smooth| ~ δ^(1/2)`` for the multipliers and ``‖z* − z*_smooth‖ ~ δ^(3/2)`` for the orbit.

    Parameters
    ----------
    start : Bifurcation
        A grazing from :func:`gearfmu.continuation` (``kind == "grazing"``).
    params : mapping, optional
        Parameters that replace the bifurcation's (e.g. ``{"method": 1}`` for DOP853).
    deltas : ndarray, optional
        The distances δ (default 1e-8 … 1e-4, two per decade).
    span : float
        The smooth branch is interpolated through orbits at up to ``span`` on its own side.
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.

    Returns
    -------
    GrazingScaling
        The distances, the measured changes and the fitted exponents and coefficients.

    Raises
    ------
    ValueError
        ``start`` is not a grazing.
    OrbitError
        An orbit near the grazing could not be found.
    """
    if start.kind != "grazing" or start.test not in GRAZING_TESTS:
        raise ValueError(f"grazing_scaling needs a grazing bifurcation, got {start.kind!r} ({start.test!r})")
    ds = np.logspace(-8, -4, 9) if deltas is None else np.asarray(deltas, dtype=float)
    full = {**start.parameters(), **(params or {})}
    with instance(fmu) as g:
        sh = Shooter(g, full, start.period)
        sys = Augmented(sh, (start.param,), [(start.value, start.value + 1.0)], start.test)  # u = p − p_g
        st = sys.solve(np.append(np.asarray(start.point, dtype=float), 0.0), 1e-14)
        d = sys.d
        z_g, p_g = st.y[:d], start.value + float(st.y[d])
        orbit = {0.0: (z_g, st.M)}

        def at(delta: float) -> tuple[np.ndarray, np.ndarray]:
            if delta not in orbit:
                orbit[delta] = _fixed_point(sh, z_g.copy(), sh.with_params({start.param: p_g + delta}))
            return orbit[delta]

        probe = sh.flow(at(1e-6)[0], sh.with_params({start.param: p_g + 1e-6}))[2:]
        side_test = GRAZING_TESTS[start.test].value(probe[0][0], probe[0][1], probe[1])
        crossing = 1 if (side_test > 0) == (GRAZING_TESTS[start.test].crossing > 0) else -1
        nodes = np.array([0.0] + [-crossing * span * k / 5 for k in range(1, 6)])
        zs = np.array([at(float(x))[0] for x in nodes])
        Ms = np.array([at(float(x))[1].ravel() for x in nodes])
        cz = np.polyfit(nodes / span, zs, 5)
        cm = np.polyfit(nodes / span, Ms, 5)

        def change(delta: float) -> tuple[float, float]:
            z, M = at(delta)
            z_s = np.array([np.polyval(cz[:, i], delta / span) for i in range(d)])
            M_s = np.array([np.polyval(cm[:, i], delta / span) for i in range(d * d)]).reshape(d, d)
            return (_matched(np.linalg.eigvals(M), np.linalg.eigvals(M_s)), float(np.linalg.norm(z - z_s)))

        cross = np.array([change(crossing * float(x)) for x in ds])
        other = np.array([change(-crossing * float(x)) for x in ds])
    a_mu, c_mu = _fit(ds, cross[:, 0])
    a_z, c_z = _fit(ds, cross[:, 1])
    return GrazingScaling(start.param, p_g, start.test, crossing, ds, cross[:, 0], cross[:, 1], other, a_mu, c_mu,
                          a_z, c_z, full)
