"""One pseudo-arclength continuation for every curve the analyses follow.

A :class:`Problem` is a system F(y) = 0 with one unknown more than equations: a periodic orbit in one
parameter (y = (z, p), F = P^n(z; p) − z), the defining system of a boundary in two parameters (y = (z, u),
F = (P^n(z; u) − z, g)), the linear limit's growth condition (y = u, F = g). It evaluates a :class:`Point`
(y, the residual F, its Jacobian J, whatever else it carries) and its test functions there, and names the
continued parameters of a point. The core knows nothing else of it:

- :func:`tangent`: the unit null vector of J, oriented along the previous tangent;
- :func:`correct`: Newton on [F(y), t0·(y − y0) − σ] = 0 from the predictor y0 + σ t0;
- :func:`step`: the next point one arclength step on, halving the step until the corrector converges (then a
  few longer jumps, where a problem asks for them: across a non-smooth point Newton may fail on short steps);
- :func:`locate`: a sign change of a test function between two points, located by regula falsi (Illinois)
  along the arclength;
- :func:`walk`: the loop — step, tangent, the caller's :class:`Walker` (what a point means: bifurcations,
  special points, edges, records, when to stop), step control.

The differences between the problems are data (:class:`Rules`): tolerances, iterations, a polish (a
converged point evaluated once more), the exceptions that mean "no point here", the jumps, how location
stops. The registry of what a test function's zero is called lives with the orbits
(:mod:`gearfmu.analysis.orbits.kinds`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

__all__ = ["Point", "Problem", "Rules", "Walker", "correct", "locate", "step", "tangent", "walk"]


class Point(Protocol):
    """What a problem's evaluation at y gives: at least y, the residual F and its Jacobian J.

    Parameters
    ----------
    *args, **kwargs
        A protocol: not instantiated itself.
    """

    y: np.ndarray
    F: np.ndarray
    J: np.ndarray


class Problem(Protocol):
    """A system F(y) = 0 with one unknown more than equations, and its test functions.

    Parameters
    ----------
    *args, **kwargs
        A protocol: not instantiated itself.
    """

    def evaluate(self, y: np.ndarray) -> Point:
        """Return the point at y: its residual, Jacobian and what else it carries.

        Parameters
        ----------
        y : ndarray
            The unknowns.
        """

    def tests(self, point: Point, tangent: np.ndarray) -> dict[str, float]:
        """Return the test functions at a point (a sign change between two points brackets an event).

        Parameters
        ----------
        point : Point
            The point.
        tangent : ndarray
            Its tangent (for the tests that read it: a turning point).
        """

    def parameters(self, point: Point) -> np.ndarray:
        """Return the continued parameters' values at a point (how far apart two located points are).

        Parameters
        ----------
        point : Point
            The point.
        """


@dataclass(frozen=True)
class Rules:
    """How the corrector, the steps and the location work for one problem.

    Attributes
    ----------
    tol : float
        Converged where the largest component of [F, t0·(y − y0) − σ] is at most tol · max(1, the largest
        component of y) in size.
    max_iter : int
        Newton iterations at most.
    polish : int
        Converged evaluations required besides the first (0: a point is returned as soon as it converges);
        while polishing a Newton step larger than ``polish_step`` fails the point.
    polish_step : float
        See ``polish``.
    failures : tuple of exception types
        What an evaluation raises where there is no point (no orbit, a parameter out of range).
    min_step : float
        The smallest arclength step tried.
    jumps : tuple of float
        Longer steps tried once halving has failed (across a non-smooth point).
    growth : float
        The step's growth after a step whose corrector converged at the first try.
    locate_iterations : int
        Regula falsi iterations at most.
    locate_tol : float
        Location stops where two consecutive located points' parameters differ by at most this...
    locate_bracket : float
        ...and the bracket is at most this fraction of the step (``inf``: any bracket).
    locate_retry : bool
        Where the corrector fails at the secant's point, try the bracket's midpoint before giving up.
    """

    tol: float
    max_iter: int
    polish: int = 0
    polish_step: float = math.inf
    failures: tuple[type[BaseException], ...] = (ValueError,)
    min_step: float = 1e-9
    jumps: tuple[float, ...] = ()
    growth: float = 1.4
    locate_iterations: int = 60
    locate_tol: float = 1e-10
    locate_bracket: float = math.inf
    locate_retry: bool = False


def tangent(J: np.ndarray, prev: np.ndarray | None) -> np.ndarray:  # noqa: N803 - J: the Jacobian
    """Return the unit tangent of a curve: the null vector of its Jacobian, oriented along ``prev``.

    Parameters
    ----------
    J : ndarray, shape (m, m + 1)
        The Jacobian of F at the point.
    prev : ndarray or None
        The previous tangent (None: either orientation).

    Returns
    -------
    ndarray
        The tangent.
    """
    t = np.linalg.svd(J)[2][-1]
    if prev is not None and float(t @ prev) < 0:
        t = -t
    return t / np.linalg.norm(t)


def correct(problem: Problem, y0: np.ndarray, t0: np.ndarray, sigma: float, rules: Rules) -> Point | None:
    """Return the point on the curve at arclength σ from y0 along t0 (Newton from the predictor), or None.

    Parameters
    ----------
    problem : Problem
        The system.
    y0, t0 : ndarray
        The last point and its tangent.
    sigma : float
        The arclength step.
    rules : Rules
        Tolerance, iterations, polish, failures.

    Returns
    -------
    Point or None
        The corrected point, or None where it failed (no point there, a singular system, no convergence).
    """
    y = y0 + sigma * t0
    polish = 0
    for _ in range(rules.max_iter):
        try:
            pt = problem.evaluate(y)
        except rules.failures:
            return None
        g = np.append(pt.F, float(t0 @ (y - y0)) - sigma)
        if np.max(np.abs(g)) <= rules.tol * max(1.0, float(np.max(np.abs(y)))):
            polish += 1
            if polish > rules.polish:
                return pt
        try:
            dy = np.linalg.solve(np.vstack([pt.J, t0]), -g)
        except np.linalg.LinAlgError:
            return None
        if polish and np.max(np.abs(dy)) > rules.polish_step:
            return None
        y = y + dy
    return None


def step(problem: Problem, a: Point, t: np.ndarray, ds: float, rules: Rules) -> tuple[Point | None, float, int]:
    """Return the next point from a along t, the step it took and the corrector's tries.

    ds is halved until the corrector converges (down to ``rules.min_step``); then ``rules.jumps`` are tried.

    Parameters
    ----------
    problem : Problem
        The system.
    a : Point
        The last point.
    t : ndarray
        Its tangent.
    ds : float
        The step to try first.
    rules : Rules
        The corrector's and the steps' rules.

    Returns
    -------
    point : Point or None
        The next point (None: every step failed).
    ds : float
        The step it took (the last one tried where none converged).
    tries : int
        Corrector runs.
    """
    tries = 0
    while ds >= rules.min_step:
        tries += 1
        b = correct(problem, a.y, t, ds, rules)
        if b is not None:
            return b, ds, tries
        ds *= 0.5
    for jump in rules.jumps:
        b = correct(problem, a.y, t, jump, rules)
        if b is not None:
            return b, jump, tries + 1
    return None, ds, tries


def locate(problem: Problem, a: Point, ta: np.ndarray, sigma: float, key: str, fa: float, fb: float,
           rules: Rules) -> tuple[Point, np.ndarray]:
    """Return the zero of test function ``key`` on the arclength from a (tangent ta) to σ, and its tangent.

    Regula falsi with the Illinois modification: the bracket [lo, hi] keeps the sign change; a bisection
    step wherever the secant would leave it (or, with ``rules.locate_retry``, where the corrector fails at the
    secant's point); it stops at a zero, or where two consecutive located points' parameters differ by at
    most ``rules.locate_tol`` (with a bracket of at most ``rules.locate_bracket`` σ).

    Parameters
    ----------
    problem : Problem
        The system.
    a : Point
        The point before the sign change.
    ta : ndarray
        Its tangent.
    sigma : float
        The arclength to the point after it.
    key : str
        The test function.
    fa, fb : float
        Its values at both ends.
    rules : Rules
        The corrector's and the location's rules.

    Returns
    -------
    point : Point
        The located point (a, where no corrector converged).
    tangent : ndarray
        Its tangent.
    """
    lo, hi, f_lo, f_hi, side = 0.0, sigma, fa, fb, 0
    best, tb = a, ta
    p_prev = np.full(len(problem.parameters(a)), np.inf)
    for _ in range(rules.locate_iterations):
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo) if f_hi != f_lo else 0.5 * (lo + hi)
        if not lo < mid < hi:
            mid = 0.5 * (lo + hi)
        pt = correct(problem, a.y, ta, mid, rules)
        if pt is None and rules.locate_retry:
            mid = 0.5 * (lo + hi)
            pt = correct(problem, a.y, ta, mid, rules)
        if pt is None:
            break
        best, tb = pt, tangent(pt.J, ta)
        f = problem.tests(pt, tb)[key]
        p_now = problem.parameters(pt)
        if f == 0.0 or float(np.max(np.abs(p_now - p_prev))) <= rules.locate_tol \
                and hi - lo <= rules.locate_bracket * sigma:
            break
        p_prev = p_now
        if (f > 0) == (f_lo > 0):
            lo, f_lo = mid, f
            f_hi, side = (f_hi * 0.5 if side == -1 else f_hi), -1  # Illinois: the same end kept twice
        else:
            hi, f_hi = mid, f
            f_lo, side = (f_lo * 0.5 if side == 1 else f_lo), 1
    return best, tb


class Walker(Protocol):
    """What a walk along a curve does besides stepping: what each new point means and when to stop.

    Parameters
    ----------
    *args, **kwargs
        A protocol: not instantiated itself.
    """

    def before(self, a: Point) -> None:
        """Prepare the step from a (e.g. the bordering vectors of a defining system).

        Parameters
        ----------
        a : Point
            The last accepted point.
        """

    def failed(self, a: Point, n: int) -> str:
        """Return why the walk stops where no step from a converged.

        Parameters
        ----------
        a : Point
            The last accepted point.
        n : int
            The points so far.
        """

    def accept(self, a: Point, ta: np.ndarray, b: Point, tb: np.ndarray, ds: float, n: int
               ) -> tuple[list[Point], str]:
        """Take the step a → b: return the points to keep, and why the walk stops there ("" to go on).

        Parameters
        ----------
        a : Point
            The last point.
        ta : ndarray
            Its tangent.
        b : Point
            The new point.
        tb : ndarray
            Its tangent.
        ds : float
            The step between them.
        n : int
            The points so far.
        """


@dataclass
class Walk:
    """The points of one walk and why it stopped."""

    points: list[Point] = field(default_factory=list)
    stopped: str = "max points"


def walk(problem: Problem, walker: Walker, first: Point, t: np.ndarray, ds: float, ds_max: float, rules: Rules,
         max_points: int) -> Walk:
    """Follow the curve from ``first`` along t until the walker stops it, or ``max_points``.

    Step control: ds halves on a failed corrector (:func:`step`) and grows by ``rules.growth`` (to at most
    ds_max) after a step whose corrector converged at the first try.

    Parameters
    ----------
    problem : Problem
        The system.
    walker : Walker
        What each step means.
    first : Point
        The start.
    t : ndarray
        Its tangent (the direction of the walk).
    ds, ds_max : float
        The first and the largest arclength step.
    rules : Rules
        The corrector's and the steps' rules.
    max_points : int
        Most points, the start included.

    Returns
    -------
    Walk
        The points (the start first) and why it stopped.
    """
    out = Walk([first])
    a = first
    while len(out.points) < max_points:
        walker.before(a)
        b, ds, tries = step(problem, a, t, ds, rules)
        if b is None:
            out.stopped = walker.failed(a, len(out.points))
            break
        tb = tangent(b.J, t)
        keep, why = walker.accept(a, t, b, tb, ds, len(out.points))
        out.points += keep
        if why:
            out.stopped = why
            break
        a, t = b, tb
        if tries == 1:
            ds = min(ds_max, ds * rules.growth)
    return out
