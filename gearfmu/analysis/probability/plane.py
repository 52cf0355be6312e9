"""The boundary method with two uncertain inputs: the event's region bounded by curves, integrated exactly.

With two independent uncertain inputs u1, u2 (densities f1, f2) and an event the period-1 orbit decides,
:func:`gearfmu.regimes` over their supports gives every curve of the orbit there. Where the only curves are the
event's own (the grazing that starts or ends it: no period doubling or fold of the orbit inside the box), the
probability is

    P = ∫ f1(u1) Σ_k ±F2(c_k(u1)) du1,

with c_k(u1) the curves' crossings of the line u1 = const and the sign alternating from the event's state at
u2's lower end. The outer integral is composite Gauss–Legendre on 48 panels of 4 nodes; each crossing is solved on
its line by Newton on the curve's defining system (the orbit equations plus the grazing condition, u1 held) from
the curve's polyline, so the inner value is exact to 1e-10; the state at u2's lower end is the orbit's there. The
quadrature's error is estimated by the same rule on 24 panels (the kinks where a curve enters or leaves the box
limit its order), and is the interval's half-width.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ...engine.execution import on_instance
from ...fmi.fmu import FMULike, instance
from ..orbits.augmented import Augmented
from ..orbits.periodic import OrbitError, Shooter, periodic_orbit
from ..orbits.regimes import orbit_state, regimes, state_is_event
from .uncertainty import Distribution

__all__ = ["boundary_probability_2d"]

_PANELS = 48


class NotDecided(ValueError):
    """Raised where the two-input boundary method does not apply; the message says why."""


def boundary_probability_2d(event: str, toggles: tuple[str, ...], dists: dict[str, Distribution],
                            params: dict[str, float], fmu: FMULike) -> tuple[float, float, list[Any], float,
                                                                                 dict[str, float], Any]:
    """Return P, its quadrature error, the curves, the periods integrated, the sensitivity and a predictor.

    Parameters
    ----------
    event : str
        The event.
    toggles : tuple of str
        The curve conditions that switch the event.
    dists : dict
        Input name → :class:`~gearfmu.analysis.probability.uncertainty.Distribution`.
    params : dict
        The other parameters.
    fmu : model name, FMU path or GearFMU
        The FMU.

    Returns
    -------
    probability : float
        P.
    error : float
        The quadrature's error estimate.
    curves : list
        The curves that bound the event's region.
    periods : float
        Forcing periods integrated.
    sensitivity : dict
        Input name → change of P per unit shift.
    predictor : callable
        Predicts a sample's label.

    Raises
    ------
    NotDecided
        The orbit's other curves (period doublings, folds, other grazings of the same event) cross the box,
        or a crossing cannot be solved.
    """
    (n1, d1), (n2, d2) = dists.items()
    box = (d1.support(), d2.support())
    with instance(fmu) as g:
        t0 = g.integrated
        # on g itself, so that g.integrated counts the regimes' work in the periods this method reports
        reg = regimes(n1, box[0], n2, box[1], params, seeds=2, resolution=9, fmu=g, execution=on_instance(g))
        own = [c for c in reg.curves if c.test in toggles and c.period == 1]
        if any(c.kind in ("period-doubling", "fold") and c.test not in toggles for c in reg.curves):
            raise NotDecided("a period doubling or fold of the period-1 orbit crosses the box: the attractor there "
                             "is another, or several coexist")
        sh = Shooter(g, params, 1)
        solver = _Crossings(sh, (n1, n2), box, own)
        nodes, weights = _nodes(*box[0], _PANELS)
        values = np.array([solver.inner(event, float(u), d2, params, g) for u in nodes])
        coarse_nodes, coarse_weights = _nodes(*box[0], _PANELS // 2)
        coarse = np.array([solver.inner(event, float(u), d2, params, g)[0] for u in coarse_nodes])
        f1 = np.asarray(d1.pdf(nodes), dtype=float)
        p = float(np.sum(weights * f1 * values[:, 0]))
        err = abs(p - float(np.sum(coarse_weights * np.asarray(d1.pdf(coarse_nodes)) * coarse)))
        T = 2 * np.pi / float(g.model.resolve(params).get(g.model.roles.frequency, 1.0))
        periods = (g.integrated - t0) / T
    # shifting u1's distribution by +1 changes P by ∫ f1 G' (G the inner value); u2's by ∫ f1 (its inner change)
    sens = {n1: float(np.sum(weights * f1 * np.gradient(values[:, 0], nodes))),
            n2: float(np.sum(weights * f1 * values[:, 1]))}
    return p, err, own, periods, sens, lambda x: solver.predict(event, params, fmu, x)


def _nodes(lo: float, hi: float, panels: int) -> tuple[np.ndarray, np.ndarray]:
    """Return composite 4-point Gauss–Legendre nodes and weights on [lo, hi]."""
    x, w = np.polynomial.legendre.leggauss(4)
    edges = np.linspace(lo, hi, panels + 1)
    h = np.diff(edges) / 2
    mid = (edges[:-1] + edges[1:]) / 2
    return (mid[:, None] + h[:, None] * x[None]).ravel(), (h[:, None] * w[None]).ravel()


class _Crossings:
    """The crossings of the lines u1 = const with the event's curves, solved exactly on each line."""

    def __init__(self, sh: Shooter, names: tuple[str, str], box: tuple[tuple[float, float], ...], curves: list[Any]):
        self.sh, self.names, self.box, self.curves = sh, names, box, curves
        self.systems = {c.test: Augmented(sh, names, box, c.test) for c in curves}

    def crossings(self, u1: float) -> list[tuple[float, np.ndarray, str]]:
        """Return (u2, section point, test) of every curve crossing u1 (polyline guesses, not yet solved)."""
        out = []
        for c in self.curves:
            a = c.p1 - u1
            for k in np.flatnonzero((a[:-1] == 0) | (a[:-1] * a[1:] < 0)):
                w = a[k] / (a[k] - a[k + 1]) if a[k] != a[k + 1] else 0.0
                out.append((float(c.p2[k] + w * (c.p2[k + 1] - c.p2[k])),
                            c.points[k, 0] + w * (c.points[k + 1, 0] - c.points[k, 0]), c.test))
        return sorted(out, key=lambda t: t[0])

    def solved(self, u1: float) -> list[float]:
        """Return the exact u2 of every crossing at u1 (Newton on the curve's system with u1 held)."""
        out = []
        for v, z, test in self.crossings(u1):
            sys = self.systems[test]
            y = np.concatenate([z, sys.u([u1, v])])
            try:
                st = sys.solve(y, 1e-12, {0: float(sys.u([u1, v])[0])})
            except (OrbitError, np.linalg.LinAlgError):
                raise NotDecided(f"a crossing of the {test} curve at {self.names[0]} = {u1:g} could not be "
                                 "solved") from None
            out.append(float(sys.p(st.y[sys.d:])[1]))
        return sorted(out)

    def start_state(self, event: str, u1: float, params: dict[str, float], g: Any) -> bool:
        lo2 = self.box[1][0]
        try:
            o = periodic_orbit({**params, self.names[0]: u1, self.names[1]: lo2}, fmu=g)
        except OrbitError:
            raise NotDecided(f"no period-1 orbit at {self.names[0]} = {u1:g}, {self.names[1]} = {lo2:g}") from None
        return state_is_event(event, orbit_state(o))

    def inner(self, event: str, u1: float, d2: Distribution, params: dict[str, float], g: Any
              ) -> tuple[float, float]:
        """Return P(event | u1) and its change when d2 shifts by +1.

        P(event | u1) is the sum over the event's segments of u2 of their probability under d2; the change is the
        sum over those segments of f2(a) − f2(b) (their ends inside the support).
        """
        cuts = self.solved(u1)
        on = self.start_state(event, u1, params, g)
        edges = [self.box[1][0], *cuts, self.box[1][1]]
        total, shift = 0.0, 0.0
        for k, (a, b) in enumerate(zip(edges[:-1], edges[1:], strict=True)):
            if on:
                total += float(d2.cdf(b) - d2.cdf(a))
                shift += (float(d2.pdf(a)) if k else 0.0) - (float(d2.pdf(b)) if k < len(edges) - 2 else 0.0)
            on = not on
        return total, shift

    def predict(self, event: str, params: dict[str, float], fmu: FMULike, x: np.ndarray) -> np.ndarray:
        """Return the predicted event label of samples (u1, u2), for the simulated check.

        The state at u2's lower end, flipped by each crossing below u2.
        """
        out = np.zeros(len(x), dtype=np.int8)
        with instance(fmu) as g:
            for i, (u1, u2) in enumerate(x[:, :2]):
                on = self.start_state(event, float(u1), params, g)
                below = sum(v < u2 for v, _, _ in self.crossings(float(u1)))
                out[i] = int(on ^ (below % 2 == 1))
        return out
