"""The defining systems of the two-parameter boundaries: a periodic orbit plus one bifurcation condition.

:class:`Augmented` is the shooting equations of the period-n orbit with one more equation (a multiplier at −1 or
+1 through a minimally augmented determinant, or a grazing condition on the orbit's extremes) in k scaled
parameters; :class:`LinearLimit` is the same for the both-flank linear system (the growth tongues, where no
bounded orbit is left to shoot). :func:`gearfmu.analysis.orbits.boundaries.boundary` follows them with the one
pseudo-arclength continuation of :mod:`gearfmu.analysis.continuation.core`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ...fmi.model import MESH
from .kinds import condition_of, registry_tests
from .periodic import (
    GRAZING_TESTS,
    Bifurcation,
    ContinuationOptions,
    OrbitError,
    Shooter,
    grazing_tests,
    multiplier_tests,
    shifted_det,
)

__all__ = ["GROWTH_TESTS", "SIGN", "WRITTEN", "Augmented", "Evaluation", "LinearLimit", "growth_seeds",
           "growth_start", "is_defined"]

#: The conditions of a ``growth`` curve: the linear both-flank system's multiplier at +1 (its harmonic
#: parametric-resonance tongue) or at −1 (its subharmonic tongue).
GROWTH_TESTS = {"growth": -1.0, "growth subharmonic": 1.0}
#: The sign of each multiplier condition: M + sign·I is singular on the curve.
SIGN = {"period-doubling": 1.0, "fold": -1.0, **GROWTH_TESTS}
#: The kinds (:mod:`gearfmu.analysis.orbits.kinds`) whose defining system is written here: a multiplier at −1 or
#: +1 (:class:`Augmented`), a grazing condition (:class:`Augmented`), a growth tongue (:class:`LinearLimit`).
WRITTEN = ("period-doubling", "fold", "grazing", "growth")


def is_defined(kind: str) -> bool:
    """Return whether a kind's curve has a defining system: written here, or its registered condition.

    Parameters
    ----------
    kind : str
        The kind (:mod:`gearfmu.analysis.orbits.kinds`).

    Returns
    -------
    bool
        True where :func:`gearfmu.analysis.orbits.boundaries.boundary` can set up its curve.
    """
    return kind in WRITTEN or condition_of(kind) is not None



@dataclass
class Evaluation:
    """One evaluation of the defining system at y = (z, u).

    Attributes
    ----------
    y : ndarray
        The point (orbit state z, scaled parameters u).
    F : ndarray
        The residual there.
    J : ndarray
        Its Jacobian.
    M : ndarray
        The orbit's monodromy matrix.
    lo, hi : float
        Min and max of x over the orbit.
    b : float
        The half backlash b' there.
    """

    y: np.ndarray
    F: np.ndarray
    J: np.ndarray
    M: np.ndarray
    lo: float
    hi: float
    b: float

    def tests(self, d: int) -> dict[str, float]:
        """Return the test functions here: det(M + I), det(M − I) and the grazing conditions (each by name).

        Parameters
        ----------
        d : int
            The state dimension.

        Returns
        -------
        dict
            Test name → value (a sign change between two points brackets a special point).
        """
        return {**multiplier_tests(self.M), **registry_tests(self.M), **grazing_tests(self.lo, self.hi, self.b)}

    def multipliers(self) -> np.ndarray:
        """Return the Floquet multipliers here, largest modulus first.

        Returns
        -------
        ndarray of complex
            The eigenvalues of the monodromy matrix.
        """
        mu = np.linalg.eigvals(self.M).astype(complex)
        return mu[np.argsort(-np.abs(mu))]


def _bordered(M: np.ndarray, sign: float, border: tuple[np.ndarray, np.ndarray]) -> float:  # noqa: N803
    """Return g of the minimally augmented system [[M + sign·I, b], [cᵀ, 0]] [w; g] = [0; 1]."""
    bb, cc = border
    n = len(M)
    A = np.zeros((n + 1, n + 1))
    A[:n, :n] = M + sign * np.eye(n)
    A[:n, n], A[n, :n] = bb, cc
    rhs = np.zeros(n + 1)
    rhs[n] = 1.0
    return float(np.linalg.solve(A, rhs)[n])


class Augmented:
    """The periodic-orbit equations plus one bifurcation condition, in k scaled parameters.

    With k = 1 the system is square (a bifurcation point on a line: :meth:`solve`); with k = 2 its solutions
    form a curve (:func:`boundary`).

    Parameters
    ----------
    sh : Shooter
        The n-fold map.
    names : sequence of str
        The k free parameters.
    box : sequence of (lo, hi)
        Their scaling: u = (p − lo)/(hi − lo).
    test : str
        ``"period-doubling"``, ``"fold"`` or a key of :data:`GRAZING_TESTS`.
    """

    def __init__(self, sh: Shooter, names: Sequence[str], box: Sequence[tuple[float, float]], test: str) -> None:
        for n in names:
            if n not in sh.params:
                raise KeyError(f"{n!r} is not a parameter of {sh.model.name}")
        if test not in SIGN and test not in GRAZING_TESTS and condition_of(test) is None:
            raise ValueError(f"unknown condition {test!r}: use period-doubling, fold, a kind with a registered "
                             f"condition or one of {list(GRAZING_TESTS)}")
        self.sh, self.names, self.test = sh, tuple(names), test
        self.lo = np.array([float(b[0]) for b in box])
        self.span = np.array([float(b[1]) - float(b[0]) for b in box])
        if np.any(~(self.span > 0)):
            raise ValueError(f"every box side needs lo < hi, got {list(box)}")
        self.d = len(sh.state_names)
        self.border: tuple[np.ndarray, np.ndarray] | None = None
        self.origin: Bifurcation | None = None  # the bifurcation of a branch the curve started from
        self.transient = 500  # periods of the transient whose end guesses an orbit at a (p1, p2) guess

    def p(self, u: np.ndarray) -> np.ndarray:
        """Return the parameter values of scaled values u.

        Parameters
        ----------
        u : ndarray
            Scaled parameter values (the box mapped to the unit square).

        Returns
        -------
        ndarray
            The parameter values.
        """
        return self.lo + np.asarray(u, dtype=float) * self.span

    def u(self, p: Sequence[float]) -> np.ndarray:
        """Return the scaled values of parameter values p.

        Parameters
        ----------
        p : sequence of float
            Parameter values.

        Returns
        -------
        ndarray
            The scaled values.
        """
        return (np.asarray(p, dtype=float) - self.lo) / self.span

    def params(self, u: np.ndarray) -> dict[str, float]:
        """Return every parameter at scaled values u.

        Parameters
        ----------
        u : ndarray
            Scaled parameter values (the box mapped to the unit square).

        Returns
        -------
        dict
            Every parameter by name, the two at ``u``.
        """
        return self.sh.with_params(dict(zip(self.names, map(float, self.p(u)), strict=True)))

    def set_border(self, M: np.ndarray) -> None:  # noqa: N803 - M: the monodromy matrix
        """Take the bordering vectors of the μ = ∓1 condition from M (the last accepted point).

        Parameters
        ----------
        M : ndarray
            The state-transition matrix over n periods at that point.
        """
        if self.test in SIGN:
            U, _, Vt = np.linalg.svd(M + SIGN[self.test] * np.eye(len(M)))
            self.border = (U[:, -1].copy(), Vt[-1].copy())

    def condition(self, M: np.ndarray, lo: float, hi: float, b: float) -> float:  # noqa: N803
        """Return g: 0 on the bifurcation.

        Parameters
        ----------
        M : ndarray
            The state-transition matrix over n periods.
        lo, hi : float
            The orbit's smallest and largest x.
        b : float
            The clearance b'.

        Returns
        -------
        float
            The defining condition g (0 on the curve).
        """
        if self.test in GRAZING_TESTS:
            return GRAZING_TESTS[self.test].value(lo, hi, b)
        registered = condition_of(self.test)
        if registered is not None:
            return float(registered(M))
        if self.border is None:
            self.set_border(M)
        return _bordered(M, SIGN[self.test], self.border)  # type: ignore[arg-type]

    def evaluate(self, y: np.ndarray) -> Evaluation:
        """Return the residual [P^n(z) − z, g] and its Jacobian in (z, u) at y = (z, u).

        ∂P/∂z is the FMU's state-transition matrix; the other derivatives are forward differences (step 1e-7,
        relative for z): the Jacobian steers Newton and the predictor only, the residual alone decides
        where a point lies. One flow per state component and parameter besides the point's own.

        Parameters
        ----------
        y : ndarray
            The unknowns: the section point z and the scaled parameters u.

        Returns
        -------
        Evaluation
            The residual, its Jacobian and what the flow gave on the way (STM, extremes, b').
        """
        d, k = self.d, len(self.names)
        z, u = y[:d], y[d:]
        pz, M, (lo, hi), b = self.sh.flow(z, self.params(u))
        g0 = self.condition(M, lo, hi, b)
        J = np.zeros((d + 1, d + k))
        J[:d, :d] = M - np.eye(d)
        for i in range(d):
            h = 1e-7 * max(1.0, abs(float(z[i])))
            e = np.zeros(d)
            e[i] = h
            J[d, i] = (self.condition(*self._flow_data(z + e, u)) - g0) / h
        for j in range(k):
            h = 1e-7
            e = np.zeros(k)
            e[j] = h
            fp, Mp, (lp, hp), bp = self.sh.flow(z, self.params(u + e))
            J[:d, d + j] = (fp - pz) / h
            J[d, d + j] = (self.condition(Mp, lp, hp, bp) - g0) / h
        return Evaluation(y.copy(), np.append(pz - z, g0), J, M, lo, hi, b)

    def _flow_data(self, z: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, float, float, float]:
        _, M, (lo, hi), b = self.sh.flow(z, self.params(u))
        return M, lo, hi, b

    def solve(self, y: np.ndarray, tol: float, fixed: dict[int, float] | None = None, max_iter: int = 30
              ) -> Evaluation:
        """Solve the system by Newton with the parameters in ``fixed`` (index → scaled value) held.

        Square once k − len(fixed) = 1. Iterates until the residual is below ``tol`` and then polishes
        with up to two more steps while the step shrinks.

        Parameters
        ----------
        y : ndarray
            The starting unknowns (z, u).
        tol : float
            Residual tolerance.
        fixed : dict, optional
            Index of a scaled parameter → its held value.
        max_iter : int
            Newton iterations before giving up.

        Returns
        -------
        Evaluation
            The converged point.

        Raises
        ------
        OrbitError
            No convergence within ``max_iter`` iterations, or a singular Jacobian.
        """
        d, k = self.d, len(self.names)
        y = np.array(y, dtype=float)
        fixed = fixed or {}
        for j, v in fixed.items():
            y[d + j] = v
        free = [i for i in range(d + k) if i - d not in fixed]
        if len(free) != d + 1:
            raise ValueError(f"solve needs exactly one free parameter, got {len(free) - d}")
        last, polish = math.inf, 0
        for _ in range(max_iter):
            st = self.evaluate(y)
            res = float(np.max(np.abs(st.F)))
            if res <= tol * max(1.0, float(np.max(np.abs(y)))):
                polish += 1
                if polish > 2:
                    return st
            dy = np.linalg.solve(st.J[:, free], -st.F)
            step = float(np.max(np.abs(dy)))
            if polish and step >= last:
                return st
            last = step
            y[free] = y[free] + dy
        raise OrbitError(f"no {self.test} point near {self.params(y[d:])!r} within {max_iter} Newton steps")


class LinearLimit(Augmented):
    """The growth condition: the linear both-flank system's monodromy with a multiplier at ±1.

    The same interface as :class:`Augmented` with no orbit unknowns (d = 0): y is the scaled parameters
    alone. The linear system is the model with its clearance closed (b' = 0: ``b = 0`` and ``gamma = 0``),
    whose state-transition matrix over n periods is its monodromy from any state.

    Parameters
    ----------
    sh : Shooter
        The stroboscopic map of the model.
    names : sequence of str
        The two parameters.
    box : sequence of (float, float)
        Their ranges.
    test : str
        A key of :data:`GROWTH_TESTS`: ``"growth"`` (μ = +1) or ``"growth subharmonic"`` (μ = −1).
    """

    def __init__(self, sh: Shooter, names: Sequence[str], box: Sequence[tuple[float, float]], test: str) -> None:
        if test not in GROWTH_TESTS:
            raise ValueError(f"unknown growth condition {test!r}: use one of {', '.join(GROWTH_TESTS)}")

        for name in (MESH.b, MESH.gamma):
            if name not in sh.params:
                raise TypeError(f"{sh.model.name} has no {name}: its clearance cannot be closed for the linear limit")
        super().__init__(sh, names, box, test)
        self.closed = {MESH.b: 0.0, MESH.gamma: 0.0}
        self.d = 0
        self.z = np.zeros(len(sh.state_names))
        self.z[0] = 1.0

    def params(self, u: np.ndarray) -> dict[str, float]:
        """Return every parameter at scaled values u, with the clearance closed.

        Parameters
        ----------
        u : ndarray
            Scaled parameter values (the box mapped to the unit square).

        Returns
        -------
        dict
            Every parameter by name, with ``b = 0`` and ``gamma = 0``.
        """
        return {**super().params(u), **self.closed}

    def monodromy(self, u: np.ndarray) -> np.ndarray:
        """Return the linear system's state-transition matrix over n periods at scaled values u.

        Parameters
        ----------
        u : ndarray
            Scaled parameter values (the box mapped to the unit square).

        Returns
        -------
        ndarray
            The monodromy matrix.
        """
        return self.sh.flow(self.z, self.params(u))[1]

    def evaluate(self, y: np.ndarray) -> Evaluation:
        """Return the residual [g] and its Jacobian in u at y = u.

        Parameters
        ----------
        y : ndarray
            The scaled parameters.

        Returns
        -------
        Evaluation
            The residual and its Jacobian.
        """
        k = len(self.names)
        M = self.monodromy(y)
        J = np.zeros((1, k))
        for j in range(k):
            e = np.zeros(k)
            e[j] = 1e-6
            gp, gm = (self.condition(self.monodromy(y + sg * e), 0, 0, 0) for sg in (1.0, -1.0))
            J[0, j] = (gp - gm) / 2e-6
        return Evaluation(np.array(y, dtype=float), np.array([self.condition(M, 0, 0, 0)]), J, M, math.nan, math.nan,
                      math.nan)


def growth_seeds(sys: LinearLimit, samples: int = 200) -> list[tuple[float, float]]:
    """Return the points on the box's edges where the growth condition changes sign (located by bisection).

    Parameters
    ----------
    sys : LinearLimit
        The growth condition over the box.
    samples : int
        Points per edge where the sign is sampled.

    Returns
    -------
    list of (float, float)
        The seeds, in parameter values.
    """
    out = []
    sign = SIGN[sys.test]
    for j in range(2):
        for edge in (0.0, 1.0):
            t = np.linspace(0.0, 1.0, samples)
            u = np.zeros((samples, 2))
            u[:, j], u[:, 1 - j] = t, edge
            g = [shifted_det(sys.monodromy(v), sign) for v in u]
            for i in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
                a, b, ga = float(t[i]), float(t[i + 1]), g[i]
                for _ in range(50):
                    m = 0.5 * (a + b)
                    v = np.array([m, edge]) if j == 0 else np.array([edge, m])
                    gm = shifted_det(sys.monodromy(v), sign)
                    a, b, ga = (m, b, gm) if (gm > 0) == (ga > 0) else (a, m, ga)
                v = np.array([0.5 * (a + b), edge]) if j == 0 else np.array([edge, 0.5 * (a + b)])
                out.append(tuple(float(x) for x in sys.p(v)))
    return out


def growth_start(sys: LinearLimit, p: list[float], opts: ContinuationOptions) -> Evaluation:
    """Return the growth point nearest the guess on the lines through it along p1, then p2.

    Parameters
    ----------
    sys : LinearLimit
        The linear system.
    p : list of float
        The guess (p1, p2).
    opts : ContinuationOptions
        Its tolerance is the solve's.

    Returns
    -------
    Evaluation
        The point on the growth curve.

    Raises
    ------
    OrbitError
        Neither line crosses the multiplier condition in the box.
    """
    sign = SIGN[sys.test]
    u0 = sys.u(p)
    for j in range(2):
        t = np.linspace(0.0, 1.0, 201)
        u = np.tile(u0, (len(t), 1))
        u[:, j] = t
        g = np.array([shifted_det(sys.monodromy(v), sign) for v in u])
        hits = np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)
        if len(hits):
            i = int(hits[np.argmin(np.abs(t[hits] - u0[j]))])
            y = u[i] + (u[i + 1] - u[i]) * g[i] / (g[i] - g[i + 1])
            sys.set_border(sys.monodromy(y))
            return sys.solve(y, opts.tol, {1 - j: float(u0[1 - j])})
    mu = "+1" if sign < 0 else "-1"
    raise OrbitError(f"no {sys.test} on the lines through {p} in the box: the linear system's multiplier {mu} "
                     "is not crossed there")
