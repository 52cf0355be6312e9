r"""Periodic orbits, their Floquet multipliers, and their continuation in a parameter, on the FMU itself.

:func:`periodic_orbit` finds a fixed point of the ``period``-fold stroboscopic map P^n (the state after
n forcing periods) by Newton shooting: the FMU integrates one doStep of n·T from the guess and reports the
state-transition matrix of that doStep (``stm_*``, from its tangent dynamics, saltation matrix I), which is
the exact Jacobian of P^n. Its eigenvalues are the orbit's Floquet multipliers; trace J = −2ξ makes
μ1·μ2 = exp(−2ξ·nT) exactly, so a Neimark–Sacker bifurcation (\|μ\| = 1 with μ complex) cannot occur for ξ > 0.

:func:`continuation` follows an orbit in any parameter of the FMU by pseudo-arclength continuation
(Keller 1977; the predictor–corrector in Allgower & Georg, *Introduction to Numerical Continuation Methods*,
SIAM 2003, ch. 2), passing folds, and locates bifurcations on the branch by sign changes of test functions
(Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., Springer 2004, §10.2): det(M + I) for a
period doubling (μ = −1), det(M − I) for a fold (μ = +1), μ1μ2 − 1 for a Neimark–Sacker pair, and the
distances of the orbit's extremes of x to ±b' for a **grazing** bifurcation, where the orbit gains or loses
contact with a flank (the non-smooth bifurcation of impact oscillators: di Bernardo, Budd, Champneys &
Kowalczyk, *Piecewise-smooth Dynamical Systems*, Springer 2008, ch. 4). Each is located by regula falsi on the
arclength to \|Δparam\| ≤ 1e-10. A branch that turns back at a grazing with no multiplier through +1
is a ``nonsmooth-fold``.

Everything the FMU describes through roles (state, initial state, frequency, clearance, stm, extremes) is
read from its model description; plain arrays out, as in scipy.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ...engine.execution import Execution
from ...engine.grid import model_record
from ...engine.trace import Trace, form_of, npz_path, plain
from ...files import csv_number
from ...fmi.fmu import FMUError, FMULike, GearFMU, instance
from ..continuation.core import Rules, locate, tangent, walk
from ..grids.tasks import run_tasks
from ..runs.contact import Contact, trace_contact
from ..runs.record import flank_name
from .kinds import kind_of, registry_tests

__all__ = ["GRAZING_TESTS", "Bifurcation", "Branch", "ContinuationOptions", "Orbit", "OrbitError", "Shooter",
           "continuation", "flanks_touched", "grazing_distance", "grazing_tests", "load_bifurcations",
           "multiplier_tests", "periodic_orbit", "save_branch", "shifted_det"]


class OrbitError(RuntimeError):
    """Newton shooting or continuation failed; the message says why and what was tried."""


@dataclass
class Orbit:
    r"""A periodic orbit of the stroboscopic map.

    Attributes
    ----------
    period : int
        n: the orbit closes after n forcing periods.
    points : ndarray, shape (n, d)
        Its section points (the state at t = k·T, k = 0..n-1, from the fixed point).
    multipliers : ndarray of complex, shape (d,)
        Floquet multipliers of the n-fold map, largest modulus first.
    stable : bool
        All multipliers inside the unit circle.
    exponents : ndarray, shape (d,)
        ln\|μ\| / (n·T), the Lyapunov exponents of the orbit.
    impacts : str
        Flanks touched over the orbit: ``"none"``, ``"drive"``, ``"back"`` or ``"both"``.
    grazing : float
        Distance of the nearest extreme of x over the orbit to ±b' (0: the orbit grazes a surface).
    extremes : tuple of float
        (min x, max x) over the orbit.
    params : dict
        Every parameter of the run (the initial state set to the fixed point).
    iterations : int
        Newton iterations used.
    residual : float
        \|P^n(z) − z\| at the fixed point.
    clearance : float
        b' of the run (0 for a model without a clearance).
    contact : Contact or None
        Contact facts over one cycle of the orbit (:mod:`gearfmu.analysis.runs.contact`): whether it loses contact,
        the share of time out of contact, the flanks touched, impacts and their velocities (None for a model
        without a clearance).
    """

    period: int
    points: np.ndarray
    multipliers: np.ndarray
    stable: bool
    exponents: np.ndarray
    impacts: str
    grazing: float
    extremes: tuple[float, float]
    params: dict[str, float]
    iterations: int
    residual: float
    clearance: float = 0.0
    contact: Contact | None = None

    def trace(self) -> Trace:
        """Return the orbit as its persisted form: one row per section point, the rest in its metadata.

        Returns
        -------
        Trace
            Column ``points``; metadata every other attribute (multipliers as [re, im], the contact facts as a
            record, ``contact_facts``).
        """
        meta = {"period": self.period, "multipliers": plain(self.multipliers), "stable": bool(self.stable),
                "exponents": plain(self.exponents), "impacts": self.impacts, "grazing": self.grazing,
                "extremes": plain(self.extremes), "params": self.params, "iterations": self.iterations,
                "residual": self.residual, "clearance": self.clearance,
                "contact_facts": None if self.contact is None else dataclasses.asdict(self.contact)}
        return Trace({"points": self.points}, meta)

    @classmethod
    def from_trace(cls, trace: Trace) -> Orbit:
        """Rebuild the orbit from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Orbit
            The orbit.
        """
        m = trace.metadata
        contact = None if m["contact_facts"] is None else Contact(**m["contact_facts"])
        return cls(int(m["period"]), trace.columns["points"], np.array([complex(*z) for z in m["multipliers"]]),
                   m["stable"], np.array(m["exponents"], dtype=float), m["impacts"], m["grazing"],
                   (m["extremes"][0], m["extremes"][1]), dict(m["params"]), m["iterations"], m["residual"],
                   m["clearance"], contact)

    def save(self, out: str | Path) -> Path:
        """Write ``orbit.npz`` (:meth:`trace`) into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed), or the ``.npz`` file.

        Returns
        -------
        Path
            The file.
        """
        return self.trace().save(npz_path(out, "orbit", create=True), view="Orbit")

    @classmethod
    def load(cls, out: str | Path) -> Orbit:
        """Read an orbit that :meth:`save` wrote.

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``orbit.npz``).

        Returns
        -------
        Orbit
            The orbit as it was saved.
        """
        return cls.from_trace(Trace.load(npz_path(out, "orbit")))

    @property
    def state(self) -> np.ndarray:
        """The fixed point (the first section point)."""
        return self.points[0]


class Shooter:
    """The n-fold stroboscopic map of one FMU and its Jacobian (one doStep each).

    Parameters
    ----------
    fmu : GearFMU
        An open FMU whose model declares a state, an initial state, a frequency, an STM and extremes.
    params : mapping, optional
        The parameters (the others keep their start values).
    period : int
        The n of the map P^n (n forcing periods).
    """

    def __init__(self, fmu: GearFMU, params: Mapping[str, float] | None, period: int) -> None:
        model = fmu.model
        model.require("state", "initial_state", "frequency", "stm", "extremes")
        if period < 1:
            raise ValueError(f"period must be >= 1, got {period}")
        self.fmu, self.model, self.n = fmu, model, int(period)
        self.params = model.resolve(params)
        self.T = model.forcing_period(self.params)
        roles = model.roles
        self.state_names = roles.state
        self.stm_names, self.extreme_names, self.clearance = roles.stm, roles.extremes, roles.clearance

    def with_params(self, values: Mapping[str, float]) -> dict[str, float]:
        """Return the map's parameters with ``values`` replaced.

        Parameters
        ----------
        values : mapping
            Parameter values by name.

        Returns
        -------
        dict
            The parameters.
        """
        p = dict(self.params)
        p.update(values)
        return p

    def flow(self, z: np.ndarray, params: Mapping[str, float] | None = None, periods: int | None = None
             ) -> tuple[np.ndarray, np.ndarray, tuple[float, float], float]:
        """Return the state after ``periods`` (default n) forcing periods from z at t = 0; its STM, extremes, b'.

        Parameters
        ----------
        z : ndarray
            The start state.
        params : mapping, optional
            Parameters that replace the map's.
        periods : int, optional
            Forcing periods (default n).

        Returns
        -------
        state : ndarray
            The end state.
        stm : ndarray
            The state-transition matrix over the flow.
        extremes : (float, float)
            Smallest and largest x along it.
        b : float
            The clearance b'.
        """
        p = self.model.with_state(dict(params if params is not None else self.params), [float(x) for x in z])
        T = self.model.forcing_period(p)
        try:
            self.fmu.setup(p)
        except FMUError as exc:  # parameters the FMU refuses (e.g. thermal interference)
            raise OrbitError(f"the FMU refused the parameters: {exc}") from None
        try:
            self.fmu.advance((periods or self.n) * T)
        except FMUError as exc:
            raise OrbitError(f"the orbit from {list(map(float, z))} left the FMU's bound or failed: {exc}") from None
        state = self.fmu.get(self.state_names)
        stm = self.fmu.get(self.stm_names).reshape(len(z), len(z))
        lo, hi = self.fmu.get(self.extreme_names)
        b = float(self.fmu.get([self.clearance])[0]) if self.clearance else 0.0
        return state, stm, (float(lo), float(hi)), b


@dataclass(frozen=True)
class GrazingTest:
    """One grazing condition: an extreme of x over the orbit on a contact surface ±b'.

    Attributes
    ----------
    extreme : str
        ``"min"`` or ``"max"``: which extreme of x.
    surface : int
        +1: the drive-flank surface x = b'; −1: the back-flank surface x = −b'.
    crossing : int
        The sign of the test value (extreme − surface) on the side where the orbit crosses the surface
        (gains a contact switching).
    meaning : str
        What the orbit gains on that side.
    """

    extreme: str
    surface: int
    crossing: int
    meaning: str

    @property
    def flank(self) -> str:
        """``"drive"`` or ``"back"``: the flank whose surface is grazed."""
        return "drive" if self.surface > 0 else "back"

    def value(self, lo: float, hi: float, b: float) -> float:
        """Return the test value: the extreme minus the surface (0 at the grazing)."""
        return (lo if self.extreme == "min" else hi) - self.surface * b


#: The four grazing conditions of an orbit, by the name its test function has on a branch.
GRAZING_TESTS = {
    "grazing drive": GrazingTest("max", +1, +1, "drive-flank contact"),
    "grazing free": GrazingTest("min", +1, -1, "loss of drive-flank contact (free flight)"),
    "grazing back": GrazingTest("min", -1, -1, "back-flank contact"),
    "grazing back free": GrazingTest("max", -1, +1, "loss of back-flank contact"),
}


def shifted_det(M: np.ndarray, sign: float) -> float:  # noqa: N803
    """Return det(M + sign·I): zero where M has the multiplier −sign (+1: a period doubling, −1: a fold).

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A monodromy matrix.
    sign : float
        +1 or −1.

    Returns
    -------
    float
        The determinant.
    """
    return float(np.linalg.det(M + sign * np.eye(len(M))))


def multiplier_tests(M: np.ndarray) -> dict[str, float]:  # noqa: N803
    """Return the test functions of the real multiplier crossings: det(M + I) and det(M − I) by kind.

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A monodromy matrix.

    Returns
    -------
    dict
        ``"period-doubling"`` → det(M + I), ``"fold"`` → det(M − I): a sign change brackets the crossing.
    """
    return {"period-doubling": shifted_det(M, 1.0), "fold": shifted_det(M, -1.0)}


def grazing_tests(lo: float, hi: float, b: float) -> dict[str, float]:
    """Return the four grazing test values of an orbit with extremes ``lo``, ``hi`` of x at clearance b'.

    Parameters
    ----------
    lo, hi : float
        The orbit's smallest and largest x.
    b : float
        The clearance b'.

    Returns
    -------
    dict
        Test name (:data:`GRAZING_TESTS`) → value (0 at that grazing).
    """
    return {key: g.value(lo, hi, b) for key, g in GRAZING_TESTS.items()}


def flanks_touched(lo: float, hi: float, b: float) -> str:
    """Return the flanks an orbit with extremes ``lo``, ``hi`` of x touches at clearance b'.

    Parameters
    ----------
    lo, hi : float
        The orbit's smallest and largest x.
    b : float
        The clearance b'.

    Returns
    -------
    str
        ``"none"``, ``"drive"``, ``"back"`` or ``"both"``.
    """
    return flank_name(hi > b, lo < -b)


def grazing_distance(lo: float, hi: float, b: float) -> float:
    """Return the distance of the nearest extreme of x (``lo`` or ``hi``) to a contact surface ±b'.

    Parameters
    ----------
    lo, hi : float
        The orbit's smallest and largest x.
    b : float
        The clearance b'.

    Returns
    -------
    float
        The distance (≥ 0).
    """
    return float(min(abs(hi - b), abs(lo + b), abs(lo - b), abs(hi + b)))


def _newton(sh: Shooter, z: np.ndarray, params: Mapping[str, float], tol: float, max_iter: int
            ) -> tuple[np.ndarray, int, float]:
    """Damped Newton on P^n(z) − z = 0 at fixed parameters."""
    res_norm = math.inf
    for it in range(1, max_iter + 1):
        pz, M, _, _ = sh.flow(z, params)
        r = pz - z
        res_norm = float(np.max(np.abs(r)))
        if res_norm <= tol * max(1.0, float(np.max(np.abs(z)))):
            return z, it - 1, res_norm
        A = M - np.eye(len(z))
        if abs(np.linalg.det(A)) < 1e-14 * max(1.0, float(np.max(np.abs(M))) ** 2):
            raise OrbitError(f"singular Jacobian at z = {z.tolist()}: a Floquet multiplier is at mu = +1 "
                             f"(a fold of the orbit); multipliers {np.linalg.eigvals(M).tolist()}")
        dz = np.linalg.solve(A, -r)
        lam = 1.0
        for _ in range(12):  # halve the step while the residual does not decrease
            try:
                pz2 = sh.flow(z + lam * dz, params)[0]
            except OrbitError:
                lam *= 0.5
                continue
            if float(np.max(np.abs(pz2 - (z + lam * dz)))) < res_norm or lam < 1e-3:
                break
            lam *= 0.5
        z = z + lam * dz
    raise OrbitError(f"Newton shooting did not converge after {max_iter} iterations (residual {res_norm:.3g}, "
                     f"tol {tol:g}); tried damped steps from the guess; give a better guess (e.g. a state on "
                     f"the attractor) or another period")


def _orbit(sh: Shooter, z: np.ndarray, params: dict[str, float], iterations: int, residual: float) -> Orbit:
    """Section points, multipliers, impacts of the converged fixed point z."""
    _, M, _, _ = sh.flow(z, params)
    mu = np.linalg.eigvals(M).astype(complex)
    mu = mu[np.argsort(-np.abs(mu))]
    pts = [np.array(z, dtype=float)]
    lo, hi, b = math.inf, -math.inf, 0.0
    cur = np.array(z, dtype=float)
    for _ in range(sh.n):
        cur, _, (l1, h1), b = sh.flow(cur, params, periods=1)
        lo, hi = min(lo, l1), max(hi, h1)
        pts.append(cur)
    T = sh.model.forcing_period(params)
    exps = np.log(np.abs(mu)) / (sh.n * T)
    full = sh.model.with_state(dict(params), [float(x) for x in z])
    return Orbit(sh.n, np.array(pts[:-1]), mu, bool(np.all(np.abs(mu) < 1.0)), exps, flanks_touched(lo, hi, b),
                 grazing_distance(lo, hi, b), (lo, hi), full, iterations, residual, b)


def periodic_orbit(params: Mapping[str, float] | None = None, period: int = 1, guess: object = None,
                   tol: float = 1e-10, *, fmu: FMULike = None, max_iter: int = 40,
                   transient: int = 500) -> Orbit:
    """Find a periodic orbit by Newton shooting on the ``period``-fold stroboscopic map.

    Parameters
    ----------
    params : mapping, optional
        Parameter and input values (the others keep their start values).
    period : int
        The orbit's period n in forcing periods.
    guess : sequence of float, optional
        A state near the orbit's section point; None: the state after ``transient`` periods from the
        initial state in ``params``.
    tol : float
        Convergence: ``|P^n(z) − z| <= tol·max(1, |z|)``.
    fmu : GearFMU or path, optional
        The FMU (an open instance is reused; default: the built SpurGearMesh).
    max_iter : int
        Newton iterations before giving up.
    transient : int
        Forcing periods simulated for the default guess.

    Returns
    -------
    Orbit
        Its section points, Floquet multipliers, stability, exponents, flank contacts and distance from
        grazing.

    Raises
    ------
    OrbitError
        No convergence, a singular Jacobian (μ = +1), or the orbit leaving the FMU's bound; the message says
        what was tried.
    """
    with instance(fmu) as g:
        sh = Shooter(g, params, period)
        if guess is None:
            z0 = np.array([float(sh.params[n]) for n in g.model.roles.initial_state])
            z = sh.flow(z0, sh.params, periods=transient)[0]
        else:
            z = np.asarray(guess, dtype=float)
        z, it, res = _newton(sh, z, sh.params, tol, max_iter)
        orbit = _orbit(sh, z, sh.params, it, res)
        g.setup(orbit.params)  # one cycle from the fixed point, densely traced
        orbit.contact = trace_contact(g, g.model.forcing_period(orbit.params), orbit.period)
        return orbit


# ------------------------------------------------------------------------------------------- continuation

@dataclass(frozen=True)
class ContinuationOptions:
    r"""Step control, size and tolerances of a continuation (one-parameter branches and two-parameter curves).

    Attributes
    ----------
    step : float or None
        First arclength step (default: the range over 200; for a curve, 1/200 of the box, whose sides are
        scaled to 1).
    max_step : float or None
        Largest arclength step (default: the range over 50; for a curve, 1/50 of the box).
    min_step : float
        Smallest step before the corrector is declared failed.
    growth : float
        Step factor after a step whose corrector converged at the first try.
    max_points : int
        Most points on a branch or curve.
    tol : float
        Newton tolerance of the shooting and of the corrector (max-norm of the residual, relative to
        max(1, \|y\|)).
    locate_tol : float
        Bifurcations and special points are located until two consecutive estimates of the parameter differ
        by at most this.
    """

    step: float | None = None
    max_step: float | None = None
    min_step: float = 1e-9
    growth: float = 1.4
    max_points: int = 2000
    tol: float = 1e-10
    locate_tol: float = 1e-10

    def __post_init__(self) -> None:
        for name in ("min_step", "growth", "tol", "locate_tol"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ValueError(f"ContinuationOptions.{name} = {v!r} is invalid: it must be finite and > 0")
        for name in ("step", "max_step"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ValueError(f"ContinuationOptions.{name} = {v!r} is invalid: it must be None or > 0")
        if self.max_points < 1:
            raise ValueError(f"ContinuationOptions.max_points = {self.max_points!r} is invalid: it must be >= 1")


@dataclass
class Bifurcation:
    r"""A bifurcation located on a branch.

    Attributes
    ----------
    kind : str
        ``"period-doubling"`` (μ = −1), ``"fold"`` (μ = +1), ``"neimark-sacker"`` (complex \|μ\| = 1) or
        ``"grazing"`` (an extreme of x reaches ±b': a flank contact is gained or lost).
    value : float
        The parameter value.
    point : ndarray
        The orbit's section point there.
    multipliers : ndarray of complex
        The Floquet multipliers there.
    detail : str
        What changes (e.g. ``"impacts drive -> both"``).
    param : str
        The continuation parameter of the branch it was found on.
    period : int
        The period n of that branch's orbits.
    test : str
        The test function that changed sign (``"period-doubling"``, ``"grazing free"``, ...: for a grazing,
        which condition of :data:`GRAZING_TESTS`).
    params : dict
        The branch's other parameters (``param`` itself at ``value``).
    """

    kind: str
    value: float
    point: np.ndarray
    multipliers: np.ndarray
    detail: str = ""
    param: str = ""
    period: int = 1
    test: str = ""
    params: dict[str, float] = field(default_factory=dict)

    def parameters(self) -> dict[str, float]:
        """Every parameter at the bifurcation: the branch's, with ``param`` at ``value``.

        Returns
        -------
        dict
            Parameter name → value.
        """
        return {**self.params, **({self.param: self.value} if self.param else {})}


@dataclass
class Branch:
    """A continued branch of periodic orbits.

    Attributes
    ----------
    param : str
        The continuation parameter.
    period : int
        The orbits' period n.
    values : ndarray, shape (m,)
    points : ndarray, shape (m, n, d)
        Section points of each orbit.
    multipliers : ndarray of complex, shape (m, d)
    stable : ndarray of bool, shape (m,)
    impacts : ndarray of str, shape (m,)
    extremes : ndarray, shape (m, 2)
        Min and max of x over each orbit.
    bifurcations : list of Bifurcation
    children : list of Branch
        Branches switched to at period doublings (``switch=True``).
    params : dict
        The fixed parameters.
    stopped : str
        Why the continuation ended: ``"end of range"`` (it passed the range's end), ``"max points"``
        (``max_points`` orbits), ``"stalled at ..."`` (over 50 points the parameter moved less than 1e-3 of
        the range while the orbit changed: an asymptote, e.g. an orbit growing without bound), or
        ``"corrector failed at <param> = <value>"`` (no orbit within the smallest arclength step: a fold it
        could not turn, a grazing, the orbit leaving the FMU's bound).
    metadata : dict
        The model that computed it (name, version, GUID, states) and the continuation options.
    """

    param: str
    period: int
    values: np.ndarray
    points: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    impacts: np.ndarray
    extremes: np.ndarray
    bifurcations: list[Bifurcation] = field(default_factory=list)
    children: list[Branch] = field(default_factory=list)
    params: dict[str, float] = field(default_factory=dict)
    stopped: str = ""
    metadata: dict[str, Any] = field(default_factory=dict)

    def trace(self) -> Trace:
        """Return the branch as its persisted form: one row per orbit, its children as parts.

        Returns
        -------
        Trace
            Columns ``values``, ``points``, ``multipliers``, ``stable``, ``impacts``, ``extremes``; metadata
            ``param``, ``period``, ``params``, ``stopped``, ``bifurcations`` (this branch's) and :attr:`metadata`.
        """
        columns = {"values": self.values, "points": self.points, "multipliers": self.multipliers,
                   "stable": self.stable, "impacts": self.impacts.astype(str), "extremes": self.extremes}
        meta = {"param": self.param, "period": self.period, "params": self.params, "stopped": self.stopped,
                "bifurcations": [bifurcation_record(f) for f in self.bifurcations], "metadata": self.metadata}
        return Trace(columns, meta, tuple(c.trace() for c in self.children))

    @classmethod
    def from_trace(cls, trace: Trace) -> Branch:
        """Rebuild a branch from its persisted form (:meth:`trace`).

        Parameters
        ----------
        trace : Trace
            The form.

        Returns
        -------
        Branch
            The branch, its children included.
        """
        c, m = trace.columns, trace.metadata
        return cls(m["param"], int(m["period"]), c["values"], c["points"], c["multipliers"], c["stable"],
                   c["impacts"], c["extremes"], [bifurcation_of(r) for r in m["bifurcations"]],
                   [cls.from_trace(p) for p in trace.parts], dict(m["params"]), m["stopped"], dict(m["metadata"]))

    def save(self, out: str | Path) -> Path:
        """Write ``branch.npz`` (:meth:`trace`) and ``bifurcations.csv`` into ``out``.

        Parameters
        ----------
        out : str or path-like
            The directory (created if needed).

        Returns
        -------
        Path
            The directory.
        """
        return save_branch(self, out)

    @classmethod
    def load(cls, out: str | Path) -> Branch:
        """Read a branch that :meth:`save` wrote, or a gearfmu 0.1 ``branch.npz`` (its own layout).

        Parameters
        ----------
        out : str or path-like
            The directory (or its ``branch.npz``).

        Returns
        -------
        Branch
            The branch as it was saved.
        """
        f = npz_path(out, "branch")
        if form_of(f):
            return cls.from_trace(Trace.load(f))
        return _legacy_branch(f)

    def all_bifurcations(self) -> list[tuple[int, Bifurcation]]:
        """Every bifurcation of this branch and its children, with the period of its branch.

        Returns
        -------
        list of (int, Bifurcation)
            The period of the branch each bifurcation lies on, and the bifurcation, this branch's first.
        """
        out = [(self.period, b) for b in self.bifurcations]
        for c in self.children:
            out += c.all_bifurcations()
        return out


@dataclass
class _BranchPoint:
    """One corrected point of the branch: y = (z, p), its residual and Jacobian, what the flow gave."""

    y: np.ndarray
    F: np.ndarray
    J: np.ndarray
    M: np.ndarray
    lo: float
    hi: float
    b: float

    @property
    def z(self) -> np.ndarray:
        return self.y[:-1]

    @property
    def p(self) -> float:
        return float(self.y[-1])

    def tests(self) -> dict[str, float]:
        return {**multiplier_tests(self.M), **registry_tests(self.M), **grazing_tests(self.lo, self.hi, self.b)}


class OrbitProblem:
    r"""The periodic orbit in one parameter as a continuation problem: F(z, p) = P^n(z; p) − z.

    Its Jacobian is [M − I, ∂P/∂p] (M the FMU's state-transition matrix over n periods, ∂P/∂p by central
    differences with δ = 1e-6·max(1, \|p\|)); its test functions are det(M ± I), the Neimark–Sacker test and
    the grazing conditions (:meth:`_BranchPoint.tests`).

    Parameters
    ----------
    sh : Shooter
        The orbit's shooter (model, other parameters, period).
    param : str
        The continued parameter.
    """

    def __init__(self, sh: Shooter, param: str) -> None:
        if param not in sh.params:
            raise KeyError(f"{param!r} is not a parameter of {sh.model.name}")
        self.sh, self.param = sh, param

    def evaluate(self, y: np.ndarray) -> _BranchPoint:
        """Return the point at y = (z, p): residual P^n(z; p) − z, Jacobian, STM, extremes.

        Parameters
        ----------
        y : ndarray
            The section point and the parameter.

        Returns
        -------
        _BranchPoint
            The point.
        """
        z, p = y[:-1], float(y[-1])
        pz, M, (lo, hi), b = self.sh.flow(z, self.sh.with_params({self.param: p}))
        dp = 1e-6 * max(1.0, abs(p))
        fp = self.sh.flow(z, self.sh.with_params({self.param: p + dp}))[0]
        fm = self.sh.flow(z, self.sh.with_params({self.param: p - dp}))[0]
        J = np.hstack([M - np.eye(len(z)), ((fp - fm) / (2 * dp))[:, None]])
        return _BranchPoint(y.copy(), pz - z, J, M, lo, hi, b)

    def tests(self, point: _BranchPoint, tangent: np.ndarray) -> dict[str, float]:
        """Return the test functions at a point (the tangent is not read).

        Parameters
        ----------
        point : _BranchPoint
            The point.
        tangent : ndarray
            Its tangent.

        Returns
        -------
        dict
            Test name → value.
        """
        return point.tests()

    def parameters(self, point: _BranchPoint) -> np.ndarray:
        """Return the continued parameter's value at a point.

        Parameters
        ----------
        point : _BranchPoint
            The point.

        Returns
        -------
        ndarray, shape (1,)
            p.
        """
        return point.y[-1:]


def orbit_rules(opts: ContinuationOptions) -> Rules:
    """Return the core's rules for a branch of periodic orbits (12 Newton iterations, no polish, 80 to locate).

    Parameters
    ----------
    opts : ContinuationOptions
        Tolerances and step control.

    Returns
    -------
    Rules
        A location retries the bracket's midpoint where the corrector fails at the secant's point, and stops
        only once the bracket is within 1e-3 of the step.
    """
    return Rules(tol=opts.tol, max_iter=12, failures=(OrbitError, ValueError), min_step=opts.min_step,
                 growth=opts.growth, locate_iterations=80, locate_tol=opts.locate_tol, locate_bracket=1e-3,
                 locate_retry=True)


def _turned(c: OrbitProblem, a: _BranchPoint, ta: np.ndarray, b: _BranchPoint, tb: np.ndarray) -> Bifurcation | None:
    """Return a nonsmooth fold: the branch turns back at a grazing with no multiplier through +1 (or None)."""
    if float(ta[-1]) * float(tb[-1]) >= 0.0:
        return None
    fa, fb = a.tests(), b.tests()
    if (fa["fold"] > 0) != (fb["fold"] > 0):
        return None  # a smooth fold: reported by its test function
    grazed = [k for k in GRAZING_TESTS if (fa[k] > 0) != (fb[k] > 0)]
    if not grazed:
        return None
    pt = b if abs(fb[grazed[0]]) < abs(fa[grazed[0]]) else a
    mu = np.linalg.eigvals(pt.M).astype(complex)
    return Bifurcation("nonsmooth-fold", pt.p, pt.z.copy(), mu[np.argsort(-np.abs(mu))],
                       f"turns at a grazing ({grazed[0]}) with no multiplier through +1", c.param, c.sh.n,
                       grazed[0], dict(c.sh.params))


def _bifurcations(c: OrbitProblem, rules: Rules, a: _BranchPoint, ta: np.ndarray, b: _BranchPoint, sigma: float
                  ) -> list[Bifurcation]:
    fa, fb = a.tests(), b.tests()
    found = []
    for key, va in fa.items():
        vb = fb[key]
        if math.isnan(va) or math.isnan(vb) or va == 0.0 or (va > 0) == (vb > 0):
            continue
        pt = locate(c, a, ta, sigma, key, va, vb, rules)[0]
        mu = np.linalg.eigvals(pt.M).astype(complex)
        kind = kind_of(key)
        detail = ""
        if kind == "grazing":
            before, after = flanks_touched(a.lo, a.hi, a.b), flanks_touched(b.lo, b.hi, b.b)
            free_a, free_b = a.lo < a.b and a.hi > -a.b, b.lo < b.b and b.hi > -b.b
            detail = (f"impacts {before} -> {after}" if before != after
                      else f"free flight {'gained' if free_b and not free_a else 'lost'} ({key})")
        found.append(Bifurcation(kind, pt.p, pt.z.copy(), mu[np.argsort(-np.abs(mu))], detail, c.param, c.sh.n, key,
                                 dict(c.sh.params)))
    return sorted(found, key=lambda f: f.value)


def _record(branch: dict[str, list], pt: _BranchPoint, sh: Shooter, param: str) -> None:
    p = sh.with_params({param: pt.p})
    pts = [pt.z.copy()]
    cur = pt.z.copy()
    for _ in range(sh.n - 1):
        cur = sh.flow(cur, p, periods=1)[0]
        pts.append(cur)
    mu = np.linalg.eigvals(pt.M).astype(complex)
    branch["values"].append(pt.p)
    branch["points"].append(np.array(pts))
    branch["multipliers"].append(mu[np.argsort(-np.abs(mu))])
    branch["extremes"].append((pt.lo, pt.hi))
    branch["impacts"].append(flanks_touched(pt.lo, pt.hi, pt.b))


def continuation(param: str, start: float, stop: float, params: Mapping[str, float] | None = None,
                 period: int = 1, guess: object = None, step: float | None = None, max_points: int = 2000,
                 switch: bool = False, out: str | Path | None = None, *, fmu: FMULike = None,
                 tol: float = 1e-10, max_step: float | None = None, options: ContinuationOptions | None = None,
                 execution: Execution | None = None) -> Branch:
    r"""Continue a periodic orbit in ``param`` from ``start`` to ``stop`` (pseudo-arclength, passes folds).

    Method: predictor along the branch's tangent (the null vector of [M − I, ∂P/∂p], M the FMU's
    state-transition matrix over n periods, ∂P/∂p by central differences with δ = 1e-6·max(1, \|p\|)), Newton
    corrector on the pseudo-arclength system to ``tol``; step control: the arclength step starts at
    ``step`` (default ``|stop − start|/200``), grows ×1.4 after a step whose corrector converged at once, halves on
    a failed one, stays within [1e-9, ``max_step``] (default ``|stop − start|/50``). Between consecutive points
    the test functions (see the module docstring) are checked for sign changes; each change is located by
    regula falsi on the arclength until \|Δparam\| ≤ ``options.locate_tol`` (1e-10).

    Parameters
    ----------
    param : str
        Any parameter of the FMU (s, dT, xi, omega_h, F_m, F_h, phi_h, b_c, ...).
    start, stop : float
        The range; the continuation stops when the parameter leaves it (or after ``max_points``).
    params : mapping, optional
        The other parameters.
    period : int
        The orbit's period n in forcing periods.
    guess : sequence of float, optional
        A state near the orbit at ``start`` (default: a transient from the initial state).
    step : float, optional
        Initial arclength step.
    max_points : int
        Most points on the branch.
    switch : bool
        At a period doubling also continue the doubled branch (period 2n), as a child branch.
    out : path, optional
        Write ``branch.npz`` and ``bifurcations.csv`` there.
    fmu : GearFMU or path, optional
        The FMU (default: the built SpurGearMesh).
    tol : float
        Newton tolerance (shooting and corrector).
    max_step : float, optional
        Largest arclength step.
    options : ContinuationOptions, optional
        Step control, size and tolerances in one object; given, it replaces ``step``, ``max_step``,
        ``max_points`` and ``tol``.
    execution : Execution, optional
        With ``switch``: continue the doubled branches side by side on the grid engine (``jobs``, ``scheduler``)
        once the branch is done. Default: one after the other in this process. The branches are the same.

    Returns
    -------
    Branch
        The orbits along the branch with their multipliers, stability, contacts and bifurcations (and the
        doubled branches as children with ``switch``).

    Raises
    ------
    OrbitError
        No orbit at ``start``.
    """
    opts = options if options is not None else ContinuationOptions(step=step, max_step=max_step,
                                                                   max_points=max_points, tol=tol)
    with instance(fmu) as g:
        branch = _continue(g, param, float(start), float(stop), params, period, guess, switch, opts, execution)
        branch.metadata = {"model": model_record(g.model), "options": dataclasses.asdict(opts)}
    if out is not None:
        save_branch(branch, out)
    return branch


@dataclass
class _Run:
    """What one continuation needs besides the current point."""

    g: GearFMU
    sh: Shooter
    c: OrbitProblem
    rules: Rules
    param: str
    lo: float
    hi: float
    stop: float
    base: dict[str, float]
    switch: bool
    options: ContinuationOptions


def _handle_bifurcations(run: _Run, found: list[Bifurcation], bifs: list[Bifurcation], doubled: list[Bifurcation]
                         ) -> None:
    for f in found:
        if not run.lo - 1e-9 <= f.value <= run.hi + 1e-9:
            continue
        bifs.append(f)
        if run.switch and f.kind == "period-doubling":
            doubled.append(f)  # its doubled branch is continued once this branch is done


@dataclass(frozen=True)
class SwitchTask:
    """The doubled branch born at a period doubling, continued to ``stop`` (a task of the grid engine)."""

    param: str
    f: Bifurcation
    stop: float
    base: dict[str, float]
    period: int
    options: ContinuationOptions

    def __call__(self, fmu: GearFMU) -> str:
        """Continue the doubled branch on ``fmu``; return it as text (``""`` where it could not be started)."""
        child = _switch(fmu, Shooter(fmu, self.base, self.period), self.param, self.f, self.stop, self.base,
                        self.period, self.options)
        return "" if child is None else child.trace().to_text()


def _children(run: _Run, doubled: list[Bifurcation], execution: Execution | None) -> list[Branch]:
    """Return the doubled branches of the period doublings met: one after the other, or side by side on the engine."""
    if execution is None:
        return [c for f in doubled
                if (c := _switch(run.g, run.sh, run.param, f, run.stop, run.base, run.sh.n, run.options)) is not None]
    tasks = [SwitchTask(run.param, f, run.stop, run.base, run.sh.n, run.options) for f in doubled]
    texts = []
    for r in run_tasks("branches", tasks, fmu=run.g.path, execution=execution, metadata={"analysis": "continue"}):
        if not r.ok:
            raise OrbitError(f"the FMU refused a doubled branch: {r.message}")
        texts.append(r.text)
    return [Branch.from_trace(Trace.from_text(t)) for t in texts if t]


@dataclass
class _BranchWalker:
    """What a branch's walk does at each step: bifurcations (and switching), the record, when to stop."""

    run: _Run
    rec: dict[str, list]
    bifs: list[Bifurcation] = field(default_factory=list)
    doubled: list[Bifurcation] = field(default_factory=list)

    def before(self, a: _BranchPoint) -> None:
        """Nothing to prepare."""

    def failed(self, a: _BranchPoint, n: int) -> str:
        """Return why the walk stops: the corrector failed from a."""
        return f"corrector failed at {self.run.param} = {a.p:.9g}"

    def accept(self, a: _BranchPoint, ta: np.ndarray, b: _BranchPoint, tb: np.ndarray, ds: float, n: int
               ) -> tuple[list[_BranchPoint], str]:
        """Locate the bifurcations between a and b, record b; stop at the range's end or a stall."""
        run = self.run
        found = _bifurcations(run.c, run.rules, a, ta, b, ds)
        turned = _turned(run.c, a, ta, b, tb)
        _handle_bifurcations(run, found + ([turned] if turned is not None else []), self.bifs, self.doubled)
        _record(self.rec, b, run.sh, run.param)
        if not (run.lo - 1e-12 <= b.p <= run.hi + 1e-12):
            return [b], "end of range"
        values, span = self.rec["values"], run.hi - run.lo
        if len(values) > 50 and abs(b.p - values[-51]) < 1e-3 * span:
            return [b], (f"stalled at {run.param} = {b.p:.9g}: over 50 points the orbit changed (x in [{b.lo:.4g}, "
                         f"{b.hi:.4g}]) but {run.param} moved less than 1e-3 of the range (an asymptote: the orbit "
                         "grows without bound)")
        return [b], ""


def _continue(g: GearFMU, param: str, start: float, stop: float, params: Mapping[str, float] | None, period: int,
              guess: object, switch: bool, opts: ContinuationOptions, execution: Execution | None = None) -> Branch:
    base = dict(params or {})
    base[param] = start
    orbit = periodic_orbit(base, period, guess, opts.tol, fmu=g)
    sh = Shooter(g, base, period)
    c = OrbitProblem(sh, param)
    rules = orbit_rules(opts)
    span = abs(stop - start)
    ds = opts.step or span / 200.0
    ds_max = opts.max_step or span / 50.0
    run = _Run(g, sh, c, rules, param, min(start, stop), max(start, stop), stop, base, switch, opts)
    a = c.evaluate(np.append(orbit.state, start))
    t = tangent(a.J, np.append(np.zeros(len(orbit.state)), 1.0 if stop >= start else -1.0))
    rec: dict[str, list] = {"values": [], "points": [], "multipliers": [], "extremes": [], "impacts": []}
    _record(rec, a, sh, param)
    w = _BranchWalker(run, rec)
    stopped = walk(c, w, a, t, ds, ds_max, rules, opts.max_points).stopped
    children = _children(run, w.doubled, execution) if w.doubled else []
    mult = np.array(rec["multipliers"])
    return Branch(param, period, np.array(rec["values"]), np.array(rec["points"]), mult,
                  np.all(np.abs(mult) < 1.0, axis=1), np.array(rec["impacts"]), np.array(rec["extremes"]),
                  w.bifs, children, sh.params, stopped)


def _switch(g: GearFMU, sh: Shooter, param: str, f: Bifurcation, stop: float, base: dict[str, float],
            period: int, opts: ContinuationOptions) -> Branch | None:
    """Start the period-2n branch at a period doubling: a guess off the PD point along μ = −1's eigenvector."""
    _, M, _, _ = sh.flow(f.point, sh.with_params({param: f.value}))
    w, v = np.linalg.eig(M)
    e = np.real(v[:, int(np.argmin(np.abs(w + 1.0)))])
    direction = 1.0 if stop >= f.value else -1.0
    for dp in (1e-4, 1e-3, 1e-2):
        p1 = f.value + direction * dp * max(1.0, abs(f.value))
        for eps in (1e-2, 3e-2, 1e-1):
            try:
                o = periodic_orbit({**base, param: p1}, 2 * period, f.point + eps * e, opts.tol, fmu=g)
            except OrbitError:
                continue
            if float(np.max(np.abs(o.points[0] - o.points[period]))) > 1e-6:  # truly doubled
                return _continue(g, param, p1, stop, base, 2 * period, o.state, False, opts)
    return None


def save_branch(branch: Branch, out: str | Path) -> Path:
    """Write ``branch.npz`` (the branch's :class:`~gearfmu.engine.trace.Trace`) and ``bifurcations.csv`` into ``out``.

    Parameters
    ----------
    branch : Branch
        The branch.
    out : str or path-like
        The directory (created if needed).

    Returns
    -------
    Path
        The directory.
    """
    import csv


    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    branch.trace().save(d / "branch.npz", view="Branch")
    with open(d / "bifurcations.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["period", "kind", "value", "section_x", "section_v", "mu1_re", "mu1_im", "mu2_re", "mu2_im",
                    "detail"])
        for n, f in branch.all_bifurcations():
            mu = f.multipliers
            w.writerow([n, f.kind, csv_number(f.value), *map(csv_number, f.point[:2]), csv_number(mu[0].real),
                        csv_number(mu[0].imag), csv_number(mu[-1].real), csv_number(mu[-1].imag), f.detail])
    return d


def bifurcation_record(f: Bifurcation) -> dict[str, Any]:
    """Return a bifurcation as JSON-ready values (multipliers as [re, im]).

    Parameters
    ----------
    f : Bifurcation
        The bifurcation.

    Returns
    -------
    dict
        One key per attribute.
    """
    return {"kind": f.kind, "value": f.value, "point": [float(v) for v in f.point],
            "multipliers": [[float(m.real), float(m.imag)] for m in f.multipliers], "detail": f.detail,
            "param": f.param, "period": f.period, "test": f.test, "params": f.params}


def bifurcation_of(r: Mapping[str, Any]) -> Bifurcation:
    """Return the bifurcation of a record written by :func:`bifurcation_record`.

    Parameters
    ----------
    r : mapping
        The record.

    Returns
    -------
    Bifurcation
        The bifurcation.
    """
    return Bifurcation(r["kind"], r["value"], np.array(r["point"], dtype=float),
                       np.array([complex(*m) for m in r["multipliers"]], dtype=complex), r["detail"], r["param"],
                       r["period"], r["test"], dict(r["params"]))


def _legacy_branch(f: Path) -> Branch:
    """Return the branch of a gearfmu 0.1 ``branch.npz`` (arrays per branch, children as ``child<k>_*``)."""
    import json

    with np.load(f, allow_pickle=False) as z:
        bifs = [bifurcation_of(r) for r in json.loads(str(z["bifurcations"]))] if "bifurcations" in z.files else []
        param, params = str(z["param"]), json.loads(str(z["params"]))

        def read(prefix: str) -> Branch:
            n = int(z[f"{prefix}period"])
            kids = []
            while f"{prefix}child{len(kids)}_values" in z.files:
                kids.append(read(f"{prefix}child{len(kids)}_"))
            return Branch(param, n, z[f"{prefix}values"], z[f"{prefix}points"], z[f"{prefix}multipliers"],
                          z[f"{prefix}stable"], np.array(z[f"{prefix}impacts"].tolist(), dtype=str),  # U8 then
                          z[f"{prefix}extremes"], [], kids, params)

        root = read("")
    _assign_bifurcations(root, bifs)
    return root


def _assign_bifurcations(root: Branch, bifs: list[Bifurcation]) -> None:
    """Give each bifurcation of a gearfmu 0.1 file (one list, in ``all_bifurcations`` order) to its branch.

    Depth first, as the list was written: a branch takes the bifurcations that lie on it (its period, within its
    parameter range); any left (none in a file written by gearfmu 0.1) go to the root.
    """
    todo = list(bifs)

    def walk(b: Branch) -> None:
        while todo and todo[0].period == b.period and len(b.values) and \
                float(b.values.min()) - 1e-12 <= todo[0].value <= float(b.values.max()) + 1e-12:
            b.bifurcations.append(todo.pop(0))
        for c in b.children:
            walk(c)

    walk(root)
    root.bifurcations.extend(todo)


def load_bifurcations(path: str | Path) -> list[Bifurcation]:
    """Read the bifurcations of a ``branch.npz`` written by :func:`save_branch` (its children's included).

    Parameters
    ----------
    path : str or path-like
        The ``branch.npz``.

    Returns
    -------
    list of Bifurcation
        The bifurcations.

    Raises
    ------
    ValueError
        A file without them (written before they were saved, or not a branch).
    """
    f = npz_path(path, "branch")
    if not form_of(f):
        with np.load(f, allow_pickle=False) as z:
            if "bifurcations" not in z.files:
                raise ValueError(f"{f} holds no bifurcations: write it again with this version of gearfmu continue")
    return [b for _, b in Branch.load(f).all_bifurcations()]
