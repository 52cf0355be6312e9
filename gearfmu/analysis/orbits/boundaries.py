"""Regime boundaries: codimension-one bifurcations of a periodic orbit continued in two parameters.

:func:`boundary` follows a curve in the plane of two parameters (p1, p2) along which the period-n orbit of
the FMU has one bifurcation: a **period doubling** (a Floquet multiplier μ = −1), a **fold** (μ = +1) or a
**grazing** (an extreme of x over the orbit on a contact surface x = ±b': the orbit gains or loses a flank
contact). The unknowns are y = (z, u1, u2), the section point z of the orbit and the two parameters scaled
to the box, u_k = (p_k − lo_k)/(hi_k − lo_k); the defining system is

    P^n(z; p) − z = 0,        g(z; p) = 0,

with P^n the n-fold stroboscopic map (one doStep of the FMU, whose state-transition matrix M is the exact
∂P^n/∂z) and g the bifurcation condition:

- μ = ∓1: the minimally augmented condition of Govaerts (*Numerical Methods for Bifurcations of Dynamical
  Equilibria*, SIAM 2000, §4.4; Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §10.2.2):
  g solves [[M ± I, b], [cᵀ, 0]] [w; g] = [0; 1], with b, c the left and right singular vectors of M ± I
  for its smallest singular value at the last accepted point (g = 0 exactly where M ± I is singular);
- grazing: the located extreme of x over the n periods (the FMU's x_lo or x_hi, whose turning point
  v = 0 it locates) minus the surface, e.g. x_lo − b' for the loss of drive-flank contact.

The curve is followed both ways from its start by pseudo-arclength continuation (Keller 1977; Allgower &
Georg 2003, ch. 2): a tangent predictor (the null vector of the (d+1)×(d+2) Jacobian; ∂P/∂u and every
derivative of g by forward differences) and a Newton corrector on the system bordered with the arclength
condition. Along the curve the other conditions are watched, and each sign change is located as a
**special point**: where the curve meets a grazing or a period doubling (a codimension-two point: the other
curve through it can be started from it), where it turns in p1 or p2, and where the orbit's period
changes (a period-2n orbit that collapses onto its period-n orbit). A curve stops at the box, after
``options.max_points`` points each way, when it closes, when the period changes, when it stalls (over 50
points the orbit changes but the parameters move less than 1e-3 of the box: an asymptote, e.g. a fold whose
orbit grows without bound), or when the corrector fails (at a grazing of the orbit, said so);
:attr:`Curve.stopped` says which, each way.

``"growth"`` is the boundary of unbounded motion: where the *linear* both-flank system x'' + 2ξx' +
k(t)x = 0 (the model with b' = 0, which every motion far larger than b' follows) has a multiplier at +1 (test
``"growth"``: the edge of its harmonic parametric-resonance tongue, where the period-1 orbit's amplitude grows
without bound, a fold at infinity) or at −1 (``"growth subharmonic"``: its subharmonic tongue). It depends on
the parameters of k(t), ξ and ω_h only, not on b', F_m or F_h; its defining system is the minimally augmented
condition on that system's monodromy (:class:`LinearLimit`), with no orbit unknowns.

``"nonsmooth-fold"`` (a branch that turns at a grazing with no multiplier through +1) is accepted as a
kind, and the one-parameter continuation reports such a turning when it meets one. In SpurGearMesh's
continuous contact law (the vector field continuous, its Jacobian not) the grazing correction to the map is
O(δ^{3/2}) (:mod:`gearfmu.analysis.orbits.grazing`): the fixed point is C¹ through every grazing, so a branch
can only turn where M − I is singular, a fold at a grazing. That is a codimension-two point of the plane,
found here as a special point of a grazing or fold curve, not a curve: :func:`boundary` says so instead of
following one.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.execution import Execution
from ...engine.trace import Trace, form_of, npz_path
from ...files import csv_number
from ...fmi.fmu import FMULike, GearFMU, instance
from ..continuation.core import Rules, locate, tangent, walk
from ..grids.tasks import run_tasks
from ..settings import Settings
from .augmented import (
    SIGN,
    Augmented,
    Evaluation,
    LinearLimit,
    growth_start,
    is_defined,
)
from .grazing import GrazingScaling, grazing_scaling
from .kinds import KINDS, boundary_kinds
from .periodic import (
    GRAZING_TESTS,
    Bifurcation,
    ContinuationOptions,
    OrbitError,
    Shooter,
    continuation,
    flanks_touched,
    grazing_tests,
    periodic_orbit,
)

__all__ = ["Curve", "SpecialPoint", "boundary", "curve_from_special", "load_curves", "save_curves"]

_STALL = 50  # a curve whose parameters move less than 1e-3 of the box over this many points has stalled


@dataclass
class SpecialPoint:
    """A point on a curve where a second condition holds (codimension two), or where the curve turns.

    Attributes
    ----------
    kind : str
        ``"period-doubling"``, ``"fold"`` or ``"grazing"`` (the curve meets that curve: it crosses it, and
        the other curve can be started here); ``"turning"`` (the curve turns back in ``param``);
        ``"cusp"`` (the curve reverses: two fold curves meet); ``"period change"`` (the orbit's period drops
        to a divisor of n: the curve ends).
    p1, p2 : float
        The parameter values.
    point : ndarray, shape (d,)
        The orbit's section point.
    multipliers : ndarray of complex, shape (d,)
    test : str
        The condition that holds there (a key of :data:`GRAZING_TESTS` for a grazing, the parameter's name
        for a turning).
    detail : str
        In words.
    period : int
        The orbit's period n.
    index : int
        It lies between the curve's points ``index − 1`` and ``index``.
    """

    kind: str
    p1: float
    p2: float
    point: np.ndarray
    multipliers: np.ndarray
    test: str
    detail: str
    period: int
    index: int


@dataclass
class Curve:
    """A codimension-one boundary continued in two parameters (:func:`boundary`).

    Attributes
    ----------
    kind : str
        ``"period-doubling"``, ``"fold"``, ``"grazing"`` or ``"growth"``.
    names : tuple of str
        (p1, p2): the two parameters.
    p1, p2 : ndarray, shape (m,)
        Their values along the curve, in order of arclength.
    points : ndarray, shape (m, n, d)
        The orbit's n section points at each point of the curve.
    multipliers : ndarray of complex, shape (m, d)
        Its Floquet multipliers, largest modulus first.
    extremes : ndarray, shape (m, 2)
        Min and max of x over the orbit.
    impacts : ndarray of str, shape (m,)
        Flanks the orbit touches.
    period : int
        n.
    test : str
        The condition: the kind, or for a grazing its key in :data:`GRAZING_TESTS` (``"grazing free"``:
        the minimum of x on +b', loss of drive-flank contact).
    flank : str
        For a grazing, ``"drive"`` or ``"back"``: the flank whose surface is grazed ("" otherwise).
    special : list of SpecialPoint
        The special points met, in order along the curve.
    stopped : tuple of str
        Why it ended, backward and forward from the start.
    start : int
        Index of the start point in the arrays.
    params : dict
        The other parameters.
    scaling : GrazingScaling or None
        For a grazing curve started from a bifurcation of a branch: the square-root and three-halves laws
        measured there along that branch's parameter (:func:`gearfmu.grazing_scaling`).
    """

    kind: str
    names: tuple[str, str]
    p1: np.ndarray
    p2: np.ndarray
    points: np.ndarray
    multipliers: np.ndarray
    extremes: np.ndarray
    impacts: np.ndarray
    period: int
    test: str
    flank: str
    special: list[SpecialPoint] = field(default_factory=list)
    stopped: tuple[str, str] = ("", "")
    start: int = 0
    params: dict[str, float] = field(default_factory=dict)
    scaling: GrazingScaling | None = None

    @property
    def label(self) -> str:
        """A name for legends: e.g. ``"grazing: loss of drive-flank contact (free flight), P1"``."""
        if self.kind == "growth":
            tongue = "subharmonic" if self.test.endswith("subharmonic") else "harmonic"
            return f"unbounded growth: the linear system's {tongue} tongue"
        what = (f"grazing: {GRAZING_TESTS[self.test].meaning}" if self.kind == "grazing" else
                KINDS[self.kind].label if self.kind in KINDS else self.kind)
        return f"{what}, P{self.period}"

    def __len__(self) -> int:
        return len(self.p1)

    def trace(self) -> Trace:
        """Return the curve as its persisted form: one row per point of the curve.

        Returns
        -------
        Trace
            Columns ``p1``, ``p2``, ``points``, ``multipliers``, ``extremes``, ``impacts``; the rest in its
            metadata (the special points and the grazing scaling as JSON-ready records).
        """
        columns = {"p1": self.p1, "p2": self.p2, "points": self.points, "multipliers": self.multipliers,
                   "extremes": self.extremes, "impacts": self.impacts.astype(str)}
        meta = {"kind": self.kind, "names": list(self.names), "period": self.period, "test": self.test,
                "flank": self.flank, "stopped": list(self.stopped), "start": self.start, "params": self.params,
                "special": [_special_dict(s) for s in self.special],
                "scaling": self.scaling.as_dict() if self.scaling is not None else None}
        return Trace(columns, meta)

    @classmethod
    def from_trace(cls, trace: Trace) -> Curve:
        """Rebuild a curve from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Curve
            The curve.
        """
        c, m = trace.columns, trace.metadata
        return _curve(m, c["p1"], c["p2"], c["points"], c["multipliers"], c["extremes"], c["impacts"])


# ------------------------------------------------------------------------------------------------ starting


def _start_point(sys: Augmented, start: object, kind: str, test: str | None, period: int, g: GearFMU,
                 opts: ContinuationOptions) -> tuple[Evaluation, str]:
    """Return the first point on the curve and its condition, from a Bifurcation, a SpecialPoint or a guess."""
    if isinstance(start, (Bifurcation, SpecialPoint)):
        cond, free = _condition_of(sys, start, kind, test)
        sys.origin = start if isinstance(start, Bifurcation) else None
        p = _plane_point(start, *sys.names)
    else:
        p = [float(v) for v in start]  # type: ignore[union-attr]
        if len(p) != 2:
            raise ValueError(f"start must be a Bifurcation, a SpecialPoint or (p1, p2), got {start!r}")
        return _from_guess(sys, p, kind, test, period, g, opts)
    if cond == "grazing":
        raise ValueError("say which grazing: grazing= one of " + ", ".join(GRAZING_TESTS))
    return _refine(sys, np.asarray(start.point, dtype=float), p, cond, kind, free, opts)


def _condition_of(sys: Augmented, start: Bifurcation | SpecialPoint, kind: str, test: str | None) -> tuple[str, int]:
    """Return the curve's condition from a start point, and which parameter was free where it was found."""
    if isinstance(start, SpecialPoint):
        return test or (start.test if kind == "grazing" and start.kind == "grazing" else kind), 0
    if kind == "grazing" and start.kind != "grazing" and test is None:
        raise ValueError(f"a grazing curve from a {start.kind} bifurcation needs its condition: grazing=...")
    cond = test or ((start.test or start.kind) if kind == "grazing" else kind)
    return cond, (sys.names.index(start.param) if start.param in sys.names else 0)


def _refine(sys: Augmented, z: np.ndarray, p: list[float], cond: str, kind: str, free: int,
            opts: ContinuationOptions) -> tuple[Evaluation, str]:
    """Return the start point solved from (z, p), with one parameter held (the other first, then this one)."""
    sys.test = cond if cond in GRAZING_TESTS or cond in SIGN else kind
    u = sys.u(p)
    y = np.concatenate([z, u])
    sys.set_border(sys.sh.flow(z, sys.params(u))[1])
    other = 1 - free
    try:
        return sys.solve(y, opts.tol, {other: float(u[other])}), sys.test
    except (OrbitError, np.linalg.LinAlgError):
        return sys.solve(y, opts.tol, {free: float(u[free])}), sys.test


def _from_guess(sys: Augmented, p: list[float], kind: str, test: str | None, period: int, g: GearFMU,
                opts: ContinuationOptions) -> tuple[Evaluation, str]:
    """Return the bifurcation nearest the guess by one-parameter continuations along p1, then p2, through it."""
    box = [(float(lo), float(lo + sp)) for lo, sp in zip(sys.lo, sys.span, strict=True)]
    best: tuple[float, Bifurcation] | None = None
    for j in range(2):
        best = _nearest_on_line(sys, p, j, box[j], kind, test, period, g, opts.tol)
        if best is not None:
            break
    if best is None:
        raise OrbitError(f"no {test or kind} of the period-{period} orbit on the lines through {p} in the box "
                         f"{box}: tried continuations along {sys.names[0]} and {sys.names[1]} both ways")
    return _start_point(sys, best[1], kind, test, period, g, opts)


def _nearest_on_line(sys: Augmented, p: list[float], j: int, side: tuple[float, float], kind: str,
                     test: str | None, period: int, g: GearFMU, tol: float) -> tuple[float, Bifurcation] | None:
    """Return the bifurcation of ``kind`` nearest p along parameter j (continued both ways), with its distance."""
    name = sys.names[j]
    base = {**sys.sh.params, sys.names[1 - j]: p[1 - j]}
    try:  # the orbit at the guess, from a transient of the settings' length
        z0 = periodic_orbit({**base, name: p[j]}, period, fmu=g, transient=sys.transient).state
    except (OrbitError, ValueError):
        z0 = None
    best: tuple[float, Bifurcation] | None = None
    for stop in (side[1], side[0]):
        if stop == p[j]:
            continue
        try:
            br = continuation(name, p[j], stop, base, period=period, guess=z0, fmu=g,
                              options=ContinuationOptions(tol=tol))  # not limited by the curve's size
        except OrbitError:
            continue
        for f in br.bifurcations:
            dist = abs(f.value - p[j]) / (side[1] - side[0])
            if f.kind == kind and (test is None or f.test == test) and (best is None or dist < best[0]):
                best = (dist, f)
    return best


# ---------------------------------------------------------------------------------------------- following


def _period_collapse(sh: Shooter, z: np.ndarray, params: dict[str, float]) -> int | None:
    """Return the smallest proper divisor m of n with P^m(z) = z (to 1e-7), or None."""
    for m in range(1, sh.n):
        if sh.n % m == 0 and float(np.max(np.abs(sh.flow(z, params, periods=m)[0] - z))) < 1e-7:
            return m
    return None


def _tests(sys: Augmented, st: Evaluation, t: np.ndarray) -> dict[str, float]:
    # a growth curve has no orbit: the multiplier tests there are its own condition's
    out = {} if isinstance(sys, LinearLimit) else {k: v for k, v in st.tests(sys.d).items() if k != sys.test}
    for j, n in enumerate(sys.names):
        out[f"turning {n}"] = float(t[sys.d + j])
    return out


class CurveProblem:
    """A boundary's defining system as a continuation problem (:mod:`gearfmu.analysis.continuation.core`).

    Its test functions are the orbit's other multiplier tests and grazing conditions, and one turning test per
    parameter (the tangent's component along it).

    Parameters
    ----------
    sys : Augmented
        The defining system.
    """

    def __init__(self, sys: Augmented) -> None:
        self.sys = sys

    def evaluate(self, y: np.ndarray) -> Evaluation:
        """Return the defining system's point at y (:meth:`Augmented.evaluate`).

        Parameters
        ----------
        y : ndarray
            The unknowns (z, u).

        Returns
        -------
        Evaluation
            The point.
        """
        return self.sys.evaluate(y)

    def tests(self, point: Evaluation, tangent: np.ndarray) -> dict[str, float]:
        """Return the test functions at a point.

        Parameters
        ----------
        point : Evaluation
            The point.
        tangent : ndarray
            Its tangent.

        Returns
        -------
        dict
            Test name → value.
        """
        return _tests(self.sys, point, tangent)

    def parameters(self, point: Evaluation) -> np.ndarray:
        """Return the two parameters' values at a point.

        Parameters
        ----------
        point : Evaluation
            The point.

        Returns
        -------
        ndarray, shape (2,)
            (p1, p2).
        """
        return self.sys.p(point.y[self.sys.d:])


def curve_rules(opts: ContinuationOptions) -> Rules:
    """Return the core's rules for a boundary curve: 10 Newton iterations and a polish, jumps, 60 to locate.

    Parameters
    ----------
    opts : ContinuationOptions
        Tolerances and step control.

    Returns
    -------
    Rules
        A converged point is evaluated once more (a Newton step above 1e-6 there fails it); after halving the
        step, jumps of 1e-3, 3e-3 and 1e-2 are tried (across a non-smooth point such as a grazing).
    """
    return Rules(tol=opts.tol, max_iter=10, polish=1, polish_step=1e-6,
                 failures=(OrbitError, ValueError, np.linalg.LinAlgError), min_step=opts.min_step,
                 jumps=(1e-3, 3e-3, 1e-2), growth=opts.growth, locate_iterations=60, locate_tol=opts.locate_tol)


def _special(sys: Augmented, key: str, st: Evaluation, index: int) -> SpecialPoint:
    p = sys.p(st.y[sys.d:])
    if key.startswith("turning "):
        kind, test, detail = "turning", key.split(" ", 1)[1], f"the curve turns back in {key.split(' ', 1)[1]}"
    elif key in GRAZING_TESTS:
        kind, test, detail = "grazing", key, f"meets the grazing curve: {GRAZING_TESTS[key].meaning}"
    else:
        kind, test, detail = key, key, f"meets the {key} curve"
    return SpecialPoint(kind, float(p[0]), float(p[1]), st.y[:sys.d].copy(), st.multipliers(), test, detail,
                        sys.sh.n, index)


def _failed(sys: Augmented, a: Evaluation, index: int, special: list[tuple[int, SpecialPoint]]) -> str:
    """Why the corrector stopped at a; at a grazing of the orbit (the usual reason) mark it as a special point."""
    p = sys.p(a.y[sys.d:])
    where = f"{sys.names[0]} = {p[0]:.9g}, {sys.names[1]} = {p[1]:.9g}"
    near = {k: abs(v) for k, v in grazing_tests(a.lo, a.hi, a.b).items() if k != sys.test}
    key = min(near, key=near.__getitem__)
    if near[key] < 1e-4:
        special.append((index, _special(sys, key, a, 0)))
        return f"met the grazing curve ({GRAZING_TESTS[key].meaning}) at {where}: the corrector fails at this " \
               "non-smooth point"
    return f"corrector failed at {where}"


def _specials(sys: Augmented, a: Evaluation, ta: np.ndarray, b: Evaluation, tb: np.ndarray, ds: float, index: int,
              opts: ContinuationOptions) -> list[tuple[int, SpecialPoint]]:
    """Return the special points between consecutive points a and b (a cusp where the curve turns in both)."""
    fa, fb = _tests(sys, a, ta), _tests(sys, b, tb)
    found = []
    for key, va in fa.items():
        vb = fb[key]
        if key.startswith("turning ") and max(abs(va), abs(vb)) < 1e-5:
            continue  # a tangent component at rounding level: the curve runs along that parameter
        if va != 0.0 and (va > 0) != (vb > 0) and math.isfinite(va) and math.isfinite(vb):
            st, _ = locate(CurveProblem(sys), a, ta, ds, key, va, vb, curve_rules(opts))
            found.append((index, _special(sys, key, st, 0)))
    turns = [sp for _, sp in found if sp.kind == "turning"]
    if len(turns) == 2:  # both parameters turn at once: the curve reverses, a cusp
        cusp = turns[0]
        cusp.kind, cusp.test, cusp.detail = "cusp", "cusp", "the curve reverses (a cusp: it turns in both parameters)"
        found = [(i, sp) for i, sp in found if sp is not turns[1]]
    return found


@dataclass
class Direction:
    """The points of one direction of a curve."""

    states: list[Evaluation]
    special: list[tuple[int, SpecialPoint]]
    stopped: str


def _inside(sys: Augmented, y: np.ndarray) -> bool:
    u = y[sys.d:]
    return bool(np.all(u >= -1e-12) and np.all(u <= 1 + 1e-12))


def _to_edge(sys: Augmented, a: Evaluation, b: Evaluation, opts: ContinuationOptions) -> Evaluation | None:
    """Return the point where the curve leaves the box between a (inside) and b (outside)."""
    ua, ub = a.y[sys.d:], b.y[sys.d:]
    for j in range(len(ua)):
        for edge in (0.0, 1.0):
            if (ua[j] - edge) * (ub[j] - edge) < 0:
                w = (edge - ua[j]) / (ub[j] - ua[j])
                try:
                    return sys.solve(a.y + w * (b.y - a.y), opts.tol, {j: edge})
                except (OrbitError, np.linalg.LinAlgError):
                    return None
    return None


@dataclass
class _CurveWalker:
    """What a curve's walk does at each step: special points, the box's edge, period changes, closing, stalls."""

    sys: Augmented
    opts: ContinuationOptions
    home: np.ndarray | None
    states: list[Evaluation]
    special: list[tuple[int, SpecialPoint]] = field(default_factory=list)

    def before(self, a: Evaluation) -> None:
        """Take the bordering vectors from a."""
        self.sys.set_border(a.M)

    def failed(self, a: Evaluation, n: int) -> str:
        """Return why no step from a converged (a grazing met is marked as a special point)."""
        return _failed(self.sys, a, n, self.special)

    def accept(self, a: Evaluation, ta: np.ndarray, b: Evaluation, tb: np.ndarray, ds: float, n: int
               ) -> tuple[list[Evaluation], str]:
        """Locate the special points between a and b; keep b, or the edge point where the curve leaves the box."""
        sys = self.sys
        self.special += _specials(sys, a, ta, b, tb, ds, n, self.opts)
        if not _inside(sys, b.y):
            edge = _to_edge(sys, a, b, self.opts)
            p = sys.p((edge or a).y[sys.d:])  # no edge point: a lies on the edge already (a seed on a box side)
            return ([edge] if edge is not None else []), \
                f"left the box at {sys.names[0]} = {p[0]:.9g}, {sys.names[1]} = {p[1]:.9g}"
        self.states.append(b)
        return [b], self._stop(b, ds)

    def _stop(self, b: Evaluation, ds: float) -> str:
        sys, states = self.sys, self.states
        collapsed = _period_collapse(sys.sh, b.y[:sys.d], sys.params(b.y[sys.d:])) if sys.sh.n > 1 and sys.d \
            else None
        if collapsed is not None:
            self.special.append((len(states) - 1, SpecialPoint(
                "period change", *map(float, sys.p(b.y[sys.d:])), b.y[:sys.d].copy(), b.multipliers(), sys.test,
                f"the period-{sys.sh.n} orbit is a period-{collapsed} orbit here", sys.sh.n, 0)))
            return f"the period changed to {collapsed}"
        if self.home is not None and len(states) > 4 and float(np.linalg.norm(b.y[sys.d:] - self.home)) < 0.5 * ds:
            return "closed: the curve returned to its start"
        if len(states) > _STALL and float(np.linalg.norm(b.y[sys.d:] - states[-_STALL].y[sys.d:])) < 1e-3:
            p = sys.p(b.y[sys.d:])
            return (f"stalled at {sys.names[0]} = {p[0]:.9g}, {sys.names[1]} = {p[1]:.9g}: over {_STALL} points "
                    f"the orbit changed (x in [{b.lo:.4g}, {b.hi:.4g}]) but the parameters moved less than 1e-3 "
                    "of the box (an asymptote of the curve)")
        return ""


def _walk(sys: Augmented, first: Evaluation, t: np.ndarray, opts: ContinuationOptions, ds: float, ds_max: float,
          home: np.ndarray | None) -> Direction:
    """Follow the curve from ``first`` along tangent t until it stops (the core's walk)."""
    w = _CurveWalker(sys, opts, home, [first])
    done = walk(CurveProblem(sys), w, first, t, ds, ds_max, curve_rules(opts), opts.max_points)
    return Direction(done.points, w.special, done.stopped)


def boundary(kind: str, p1: str, p2: str, start: object, params: Mapping[str, float] | None = None, *,
             bounds: Sequence[tuple[float, float]], period: int = 1, grazing: str | None = None,
             tongue: str = "harmonic", fmu: FMULike = None, settings: Settings | None = None,
             options: ContinuationOptions | None = None, out: str | Path | None = None,
             execution: Execution | None = None) -> Curve:
    """Continue a codimension-one bifurcation of a period-n orbit in two parameters, both ways from ``start``.

    See the module docstring for the defining systems and the special points.

    Parameters
    ----------
    kind : str
        ``"period-doubling"`` (μ = −1), ``"fold"`` (μ = +1), ``"grazing"`` (an extreme of x on ±b'),
        ``"growth"`` (the boundary of unbounded motion: the linear both-flank system's μ = +1, or −1 with
        ``tongue="subharmonic"``) or ``"nonsmooth-fold"`` (refused with the reason: in this model it is a
        codimension-two point).
    p1, p2 : str
        The two parameters (any parameter or input of the FMU: s, dT, omega_h, F_h, xi, F_m, ...).
    start : Bifurcation, SpecialPoint or (float, float)
        A bifurcation from :func:`gearfmu.continuation` (its parameter must be p1 or p2), a special point of
        another curve (to branch there), or a guess (p1, p2): then the nearest bifurcation of ``kind`` on
        the lines through the guess along p1 (else p2) is the start.
    params : mapping, optional
        The other parameters.
    bounds : ((lo1, hi1), (lo2, hi2))
        The box the curve is followed in; its sides also scale the arclength.
    period : int
        The orbit's period n in forcing periods.
    grazing : str, optional
        Which grazing (a key of :data:`gearfmu.analysis.orbits.periodic.GRAZING_TESTS`: ``"grazing free"``,
        ``"grazing back"``, ...); default: the start's, or the nearest one to a guess.
    tongue : str
        For ``"growth"``: ``"harmonic"`` (μ = +1) or ``"subharmonic"`` (μ = −1).
    fmu : GearFMU or path, optional
        Default: the built SpurGearMesh.
    settings : Settings, optional
        Its ``transient``: the periods run from the start state to guess the orbit at a (p1, p2) guess
        (default 500).
    options : ContinuationOptions, optional
        Step control (in the box scaled to the unit square; default first step 1/200, largest 1/50),
        points per direction, tolerances (default tol 1e-11).
    out : path, optional
        Write ``curves.npz`` and ``curves.csv`` there (:func:`save_curves`).
    execution : Execution, optional
        Follow the two directions side by side on the grid engine (``jobs``, ``scheduler``; with ``out`` the
        directions' chunks go to ``out/chunks/``). Default: one after the other in this process. The curve is the
        same either way.

    Returns
    -------
    Curve
        The parameter values along the curve, the orbit's section points and multipliers there, its special
        points and why it stopped each way.

    Raises
    ------
    ValueError
        An unknown kind or grazing condition, a bad box, a nonsmooth fold.
    OrbitError
        No start point.
    """
    box = _check_request(kind, p1, p2, grazing, bounds)
    opts = options if options is not None else ContinuationOptions(tol=1e-11)
    with instance(fmu) as g:
        sh = Shooter(g, params, period)
        if kind == "growth":
            test = "growth subharmonic" if tongue == "subharmonic" else "growth"
            sys: Augmented = LinearLimit(sh, (p1, p2), box, test)
            first = growth_start(sys, _plane_point(start, p1, p2), opts)
        else:
            sys = Augmented(sh, (p1, p2), box, kind if kind != "grazing" else (grazing or "grazing free"))
            if settings is not None:
                sys.transient = int(settings.transient)
            first, test = _start_point(sys, start, kind, grazing, period, g, opts)
        curve = _follow(sys, first, kind, test, opts, None if execution is None else (g.path, execution))
        if kind == "grazing" and sys.origin is not None and sys.origin.kind == "grazing":
            curve.scaling = _scaling(sys.origin, g)
    if out is not None:
        save_curves([curve], out)
    return curve


def _scaling(origin: Bifurcation, g: GearFMU) -> GrazingScaling | None:
    """Return the grazing scaling at the curve's start, or None where an orbit near it cannot be found."""
    try:
        return grazing_scaling(origin, fmu=g)
    except (OrbitError, np.linalg.LinAlgError):
        return None


def _check_request(kind: str, p1: str, p2: str, grazing: str | None, bounds: Sequence[tuple[float, float]]
                   ) -> list[tuple[float, float]]:
    """Refuse what cannot be followed, with the reason; return the box."""
    if kind not in boundary_kinds():
        raise ValueError(f"unknown kind {kind!r}: use one of {', '.join(boundary_kinds())}")
    if not KINDS[kind].followed:
        raise ValueError(KINDS[kind].refusal)
    if not is_defined(kind):
        raise ValueError(f"{kind}: no defining system is written for it (gearfmu.analysis.orbits.augmented), so "
                         "its curves cannot be followed yet")
    if grazing is not None and grazing not in GRAZING_TESTS:
        raise ValueError(f"unknown grazing condition {grazing!r}: use one of {', '.join(GRAZING_TESTS)}")
    if p1 == p2:
        raise ValueError("boundary needs two different parameters")
    box = [(float(lo), float(hi)) for lo, hi in bounds]
    if len(box) != 2:
        raise ValueError(f"bounds must be ((lo1, hi1), (lo2, hi2)), got {bounds!r}")
    return box


def _plane_point(start: object, p1: str, p2: str) -> list[float]:
    """Return the (p1, p2) of a start: a Bifurcation's parameters, a SpecialPoint's, or the pair itself."""
    if isinstance(start, Bifurcation):
        full = start.parameters()
        return [float(full[p1]), float(full[p2])]
    if isinstance(start, SpecialPoint):
        return [start.p1, start.p2]
    return [float(v) for v in start]  # type: ignore[union-attr]


def curve_from_special(point: SpecialPoint, kind: str, p1: str, p2: str, params: Mapping[str, float] | None = None,
                       **options: object) -> Curve:
    """Start the other curve through a special point (e.g. the period doubling met by a grazing curve).

    ``kind`` defaults the grazing condition to the point's own.

    Parameters
    ----------
    point : SpecialPoint
        A special point of a curve.
    kind : str
        The kind of the other curve (as for :func:`boundary`).
    p1, p2 : str
        The two parameters.
    params : mapping, optional
        The other parameters.
    **options
        Further arguments of :func:`boundary` (``bounds=``, ``period=``, ``grazing=`` ...).

    Returns
    -------
    Curve
        The other curve.
    """
    grazing = point.test if kind == "grazing" and point.kind == "grazing" else options.pop("grazing", None)
    return boundary(kind, p1, p2, point, params, grazing=grazing, period=point.period, **options)  # type: ignore[arg-type]


@dataclass(frozen=True)
class WalkTask:
    """One direction of a curve as a task of the grid engine (:mod:`gearfmu.analysis.grids.tasks`).

    The worker rebuilds the defining system from what it is made of (its class, the parameters, the box, the
    condition) and walks from ``first`` along ``t``: what :func:`_walk` does in this process, there.
    """

    growth: bool
    names: tuple[str, str]
    box: tuple[tuple[float, float], ...]
    test: str
    params: dict[str, float]
    period: int
    first: Evaluation
    t: np.ndarray
    opts: ContinuationOptions
    ds: float
    ds_max: float
    home: np.ndarray | None

    def __call__(self, fmu: GearFMU) -> str:
        """Walk on ``fmu`` and return the direction as text (:func:`direction_text`)."""
        sh = Shooter(fmu, self.params, self.period)
        cls = LinearLimit if self.growth else Augmented
        sys = cls(sh, self.names, list(self.box), self.test)
        return direction_text(_walk(sys, self.first, self.t, self.opts, self.ds, self.ds_max, self.home))


#: A direction's columns as text: column → attribute of :class:`Evaluation`, in the order of its fields.
_EVALUATION_COLUMNS = dict(zip(("point", "residual", "jacobian", "monodromy", "low", "high", "clearance"),
                               (f.name for f in dataclasses.fields(Evaluation)), strict=True))


def direction_text(d: Direction) -> str:
    """Return a direction of a curve as text that :func:`direction_of` reads back bit for bit.

    Parameters
    ----------
    d : Direction
        Its points (evaluations of the defining system), special points and why it stopped.

    Returns
    -------
    str
        A :class:`~gearfmu.engine.trace.Trace` as text.
    """
    cols = {k: np.array([getattr(st, attr) for st in d.states]) for k, attr in _EVALUATION_COLUMNS.items()}
    meta = {"stopped": d.stopped, "special": [[i, _special_dict(sp)] for i, sp in d.special]}
    return Trace(cols, meta).to_text()


def direction_of(text: str) -> Direction:
    """Return the direction that :func:`direction_text` wrote.

    Parameters
    ----------
    text : str
        The text.

    Returns
    -------
    Direction
        The same points, special points and reason.
    """
    tr = Trace.from_text(text)
    c = tr.columns
    names = list(_EVALUATION_COLUMNS)
    states = [Evaluation(*(c[n][k] for n in names[:4]), *(float(c[n][k]) for n in names[4:])) for k in range(len(tr))]
    return Direction(states, [(int(i), _special_of(r)) for i, r in tr.metadata["special"]], tr.metadata["stopped"])


def _walks(sys: Augmented, first: Evaluation, t: np.ndarray, opts: ContinuationOptions, ds: float, ds_max: float,
           engine: tuple[Path, Execution] | None) -> tuple[Direction, Direction]:
    """Return the forward and backward directions: one after the other here, or side by side on the engine."""
    home = first.y[sys.d:].copy()
    closed = Direction([first], [], "closed: the curve returned to its start")
    if engine is None:
        fwd = _walk(sys, first, t, opts, ds, ds_max, home)
        return fwd, closed if fwd.stopped.startswith("closed") else _walk(sys, first, -t, opts, ds, ds_max, None)
    fmu, ex = engine
    box = tuple((float(lo), float(lo + span)) for lo, span in zip(sys.lo, sys.span, strict=True))
    made = dict(growth=isinstance(sys, LinearLimit), names=sys.names, box=box, test=sys.test,
                params=dict(sys.sh.params), period=sys.sh.n, first=first, opts=opts, ds=ds, ds_max=ds_max)
    res = run_tasks("walks", [WalkTask(t=t, home=home, **made), WalkTask(t=-t, home=None, **made)], fmu=fmu,
                    execution=ex, metadata={"analysis": "boundary"})
    for r in res:
        if not r.ok:
            raise OrbitError(f"the FMU refused a step of the curve: {r.message}")
    fwd = direction_of(res[0].text)
    # the backward walk ran beside the forward one; a closed curve has no backward direction (as one after the other)
    return fwd, closed if fwd.stopped.startswith("closed") else direction_of(res[1].text)


def _follow(sys: Augmented, first: Evaluation, kind: str, test: str, opts: ContinuationOptions,
            engine: tuple[Path, Execution] | None = None) -> Curve:
    ds = opts.step or 1.0 / 200.0
    ds_max = opts.max_step or 1.0 / 50.0
    t = tangent(first.J, None)
    fwd, bwd = _walks(sys, first, t, opts, ds, ds_max, engine)
    states = bwd.states[:0:-1] + fwd.states
    nb = len(bwd.states) - 1
    special = [(nb - i + 1, sp) for i, sp in reversed(bwd.special)] + [(nb + i, sp) for i, sp in fwd.special]
    for i, sp in special:
        sp.index = i
    return _assemble(sys, states, kind, test, [sp for _, sp in special], (bwd.stopped, fwd.stopped), nb)


def _assemble(sys: Augmented, states: list[Evaluation], kind: str, test: str, special: list[SpecialPoint],
              stopped: tuple[str, str], start: int) -> Curve:
    sh, d = sys.sh, sys.d
    p = np.array([sys.p(st.y[d:]) for st in states])
    pts, mult, ext, imp = [], [], [], []
    for st in states:
        params = sys.params(st.y[d:])
        cur, orbit = st.y[:d].copy(), [st.y[:d].copy()]
        for _ in range(sh.n - 1 if d else 0):
            cur = sh.flow(cur, params, periods=1)[0]
            orbit.append(cur)
        pts.append(np.array(orbit))
        mult.append(st.multipliers())
        ext.append((st.lo, st.hi))
        imp.append(flanks_touched(st.lo, st.hi, st.b) if d else "")
    flank = GRAZING_TESTS[test].flank if test in GRAZING_TESTS else ""
    fixed = {k: v for k, v in sh.params.items() if k not in sys.names}
    return Curve(kind, sys.names, p[:, 0], p[:, 1], np.array(pts), np.array(mult), np.array(ext), np.array(imp),
                 sh.n, test, flank, special, stopped, start, fixed)


# ------------------------------------------------------------------------------------------------- files


def _mu_fields(mu: np.ndarray) -> list[str]:
    """Return the first and last multipliers as four CSV numbers (re, im, re, im)."""
    return [csv_number(mu[0].real), csv_number(mu[0].imag), csv_number(mu[-1].real), csv_number(mu[-1].imag)]


def save_curves(curves: Sequence[Curve], out: str | Path, name: str = "curves") -> Path:
    """Write ``<name>.npz`` (a :class:`~gearfmu.engine.trace.Trace` whose parts are the curves) and ``<name>.csv``.

    The CSV has one row per curve point (curve, kind, test, period, p1, p2, the first section point's state
    components in the model's order — x, v for SpurGearMesh —, the multipliers) and, after the points, one
    row per special point (``special`` in the row column).

    Parameters
    ----------
    curves : sequence of Curve
        The curves.
    out : str or path-like
        The directory (created if needed).
    name : str
        The files' stem.

    Returns
    -------
    Path
        The directory.
    """
    import csv


    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    Trace({}, {}, tuple(c.trace() for c in curves)).save(d / f"{name}.npz", view="Curves")
    with open(d / f"{name}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["curve", "point", "row", "kind", "test", "period", "p1_name", "p1", "p2_name", "p2", "state_0",
                    "state_1", "mu1_re", "mu1_im", "mu2_re", "mu2_im", "detail"])
        for k, c in enumerate(curves):
            for i in range(len(c)):
                mu = c.multipliers[i]
                w.writerow([k, "curve", i, c.kind, c.test, c.period, c.names[0], csv_number(c.p1[i]), c.names[1],
                            csv_number(c.p2[i]), *map(csv_number, c.points[i, 0, :2]), *_mu_fields(mu), ""])
            for i, sp in enumerate(c.special):
                w.writerow([k, "special", i, sp.kind, sp.test, sp.period, c.names[0], csv_number(sp.p1), c.names[1],
                            csv_number(sp.p2), *map(csv_number, sp.point[:2]), *_mu_fields(sp.multipliers),
                            sp.detail])
    return d


def _special_dict(s: SpecialPoint) -> dict[str, object]:
    return {"kind": s.kind, "p1": s.p1, "p2": s.p2, "point": [float(v) for v in s.point],
            "multipliers": [[float(m.real), float(m.imag)] for m in s.multipliers], "test": s.test,
            "detail": s.detail, "period": s.period, "index": s.index}


def _special_of(s: Mapping[str, Any]) -> SpecialPoint:
    """Return the special point of a record written by :func:`_special_dict`."""
    return SpecialPoint(s["kind"], s["p1"], s["p2"], np.array(s["point"], dtype=float),
                        np.array([complex(*m) for m in s["multipliers"]], dtype=complex), s["test"], s["detail"],
                        s["period"], s["index"])


def _curve(meta: Mapping[str, Any], *arrays: np.ndarray) -> Curve:
    """Return the curve of its metadata and its arrays (p1, p2, points, multipliers, extremes, impacts)."""
    special = [_special_of(s) for s in meta["special"]]
    p1, p2, points, mu, extremes, impacts = arrays
    return Curve(meta["kind"], (meta["names"][0], meta["names"][1]), p1, p2, points, mu, extremes, impacts,
                 meta["period"], meta["test"], meta["flank"], special, (meta["stopped"][0], meta["stopped"][1]),
                 meta["start"], dict(meta["params"]), _scaling_of(meta.get("scaling")))


def load_curves(path: str | Path) -> list[Curve]:
    """Read the curves written by :func:`save_curves`, or by gearfmu 0.1 (its own layout, the same content).

    Parameters
    ----------
    path : str or path-like
        ``curves.npz`` or its folder.

    Returns
    -------
    list of Curve
        The curves.
    """
    import json

    f = npz_path(path, "curves")
    if form_of(f):
        return [Curve.from_trace(p) for p in Trace.load(f).parts]
    with np.load(f, allow_pickle=False) as z:  # gearfmu 0.1: curve<k>_* arrays and a JSON record per curve
        return [_curve(json.loads(str(z[f"curve{k}_meta"])), *(z[f"curve{k}_{n}"] for n in _ARRAYS[:-1]),
                       np.array(z[f"curve{k}_impacts"].tolist(), dtype=str))  # written as U8: as wide as today's
                for k in range(int(z["count"]))]


_ARRAYS = ("p1", "p2", "points", "multipliers", "extremes", "impacts")


def _scaling_of(d: Mapping[str, Any] | None) -> GrazingScaling | None:
    """Return the GrazingScaling written by :func:`save_curves` (None if there was none)."""
    return None if d is None else GrazingScaling.from_dict(d)
