"""Uncertain inputs: a small set of distributions, parsed from text, sampled by inverse CDF.

A :class:`Distribution` is one of

- ``uniform:LO:HI`` — uniform on [LO, HI];
- ``normal:MEAN:SD[:LO:HI]`` — normal, truncated to [LO, HI] where given (``-inf``/``inf`` allowed), as physics
  needs (a backlash or an error amplitude is never negative);
- ``triangular:LO:MODE:HI`` — triangular on [LO, HI] with its peak at MODE;
- ``fixed:VALUE`` — no uncertainty (a point mass, for maps that hold one input).

They are scipy.stats distributions underneath (``uniform``, ``truncnorm``, ``triang``): :meth:`Distribution.ppf`
maps points of the unit cube (random or scrambled Sobol') to samples, :meth:`Distribution.cdf` gives the exact
probability of an interval. Tolerance classes of gears (an accuracy grade, a backlash tolerance) become
distributions in :mod:`gearfmu.stiffness` (:func:`gearfmu.stiffness.single_pitch_tolerance`,
``GearParameters.tolerances``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy import stats

__all__ = ["DISTRIBUTIONS", "Distribution", "parse_distribution", "parse_uncertain"]

#: The distribution names and their parameters, as written after the name.
DISTRIBUTIONS = {"uniform": "LO:HI", "normal": "MEAN:SD[:LO:HI]", "triangular": "LO:MODE:HI", "fixed": "VALUE"}


@dataclass(frozen=True)
class Distribution:
    """One uncertain input's distribution.

    Attributes
    ----------
    family : str
        ``"uniform"``, ``"normal"``, ``"triangular"`` or ``"fixed"``.
    args : tuple of float
        As in :data:`DISTRIBUTIONS` (for ``normal`` always four: mean, sd, lo, hi).
    """

    family: str
    args: tuple[float, ...]

    def __post_init__(self) -> None:
        _check(self.family, self.args)

    @classmethod
    def uniform(cls, lo: float, hi: float) -> Distribution:
        """Return the uniform distribution on [lo, hi].

        Parameters
        ----------
        lo, hi : float
            The bounds, lo < hi.

        Returns
        -------
        Distribution
            The distribution.
        """
        return cls("uniform", (float(lo), float(hi)))

    @classmethod
    def normal(cls, mean: float, sd: float, lo: float = -math.inf, hi: float = math.inf) -> Distribution:
        """Return the normal distribution (mean, sd), truncated to [lo, hi].

        Parameters
        ----------
        mean, sd : float
            Mean and standard deviation (sd > 0).
        lo, hi : float
            Truncation bounds (infinite: none).

        Returns
        -------
        Distribution
            The distribution.
        """
        return cls("normal", (float(mean), float(sd), float(lo), float(hi)))

    @classmethod
    def triangular(cls, lo: float, mode: float, hi: float) -> Distribution:
        """Return the triangular distribution on [lo, hi] with its peak at mode.

        Parameters
        ----------
        lo, mode, hi : float
            Bounds and peak, lo <= mode <= hi, lo < hi.

        Returns
        -------
        Distribution
            The distribution.
        """
        return cls("triangular", (float(lo), float(mode), float(hi)))

    @classmethod
    def fixed(cls, value: float) -> Distribution:
        """Return a point mass at value.

        Parameters
        ----------
        value : float
            The value.

        Returns
        -------
        Distribution
            The point mass.
        """
        return cls("fixed", (float(value),))

    def _frozen(self):  # noqa: ANN202 - a scipy frozen distribution
        a = self.args
        if self.family == "uniform":
            return stats.uniform(a[0], a[1] - a[0])
        if self.family == "normal":
            return stats.truncnorm((a[2] - a[0]) / a[1], (a[3] - a[0]) / a[1], loc=a[0], scale=a[1])
        return stats.triang((a[1] - a[0]) / (a[2] - a[0]), loc=a[0], scale=a[2] - a[0])

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """Return the values at probabilities u in [0, 1) (inverse CDF).

        Parameters
        ----------
        u : ndarray
            Probabilities in [0, 1).

        Returns
        -------
        ndarray
            The quantiles, shape of ``u``.
        """
        u = np.asarray(u, dtype=float)
        if self.family == "fixed":
            return np.full(u.shape, self.args[0])
        return np.asarray(self._frozen().ppf(u), dtype=float)

    def cdf(self, x: float | np.ndarray) -> float | np.ndarray:
        """Return P(X <= x).

        Parameters
        ----------
        x : float or ndarray
            Values.

        Returns
        -------
        float or ndarray
            The probabilities.
        """
        if self.family == "fixed":
            return np.where(np.asarray(x) >= self.args[0], 1.0, 0.0)
        return self._frozen().cdf(x)

    def pdf(self, x: float | np.ndarray) -> float | np.ndarray:
        """Return the density at x (0 for a point mass).

        Parameters
        ----------
        x : float or ndarray
            Values.

        Returns
        -------
        float or ndarray
            The densities.
        """
        if self.family == "fixed":
            return np.zeros_like(np.asarray(x, dtype=float))
        return self._frozen().pdf(x)

    def support(self, mass: float = 1e-12) -> tuple[float, float]:
        """Return the range holding all but ``mass`` of the probability (the exact bounds where finite).

        Parameters
        ----------
        mass : float
            The probability left out, half on each side where a bound is infinite.

        Returns
        -------
        (float, float)
            The range.
        """
        if self.family == "fixed":
            return self.args[0], self.args[0]
        f = self._frozen()
        return float(f.ppf(mass / 2)), float(f.ppf(1 - mass / 2))

    def mean(self) -> float:
        """Return the mean.

        Returns
        -------
        float
            The mean of the (truncated) distribution.
        """
        return self.args[0] if self.family == "fixed" else float(self._frozen().mean())

    def __str__(self) -> str:
        a = self.args
        if self.family == "normal" and math.isinf(a[2]) and math.isinf(a[3]):
            a = a[:2]
        return ":".join([self.family, *(f"{v:g}" for v in a)])


def _check(family: str, a: tuple[float, ...]) -> None:
    if family not in DISTRIBUTIONS:
        raise ValueError(f"unknown distribution {family!r}: use one of " +
                         ", ".join(f"{k}:{v}" for k, v in DISTRIBUTIONS.items()))
    need = {"uniform": 2, "normal": 4, "triangular": 3, "fixed": 1}[family]
    if len(a) != need:
        raise ValueError(f"{family} takes {DISTRIBUTIONS[family]}, got {len(a)} numbers")
    finite = a[:2] if family == "normal" else a
    if not all(math.isfinite(v) for v in finite) or any(math.isnan(v) for v in a):
        raise ValueError(f"{family}:{':'.join(map(str, a))}: its numbers must be finite (the bounds of normal may be "
                         "-inf/inf)")
    problem = _SHAPE[family](a)
    if problem:
        raise ValueError(problem)


_SHAPE = {
    "uniform": lambda a: "" if a[0] < a[1] else f"uniform:{a[0]:g}:{a[1]:g}: LO must be below HI",
    "normal": lambda a: (f"normal:{a[0]:g}:{a[1]:g}: the standard deviation must be > 0" if not a[1] > 0 else
                         "" if a[2] < a[3] else f"normal: the truncation bounds need LO < HI, got {a[2]:g} and "
                                                f"{a[3]:g}"),
    "triangular": lambda a: "" if a[0] <= a[1] <= a[2] and a[0] < a[2] else
    f"triangular:{a[0]:g}:{a[1]:g}:{a[2]:g}: needs LO <= MODE <= HI and LO < HI",
    "fixed": lambda a: "",
}


def parse_distribution(text: str) -> Distribution:
    """Return the distribution written as ``NAME:ARG:ARG...`` (:data:`DISTRIBUTIONS`).

    Parameters
    ----------
    text : str
        E.g. ``"uniform:0.02:0.06"`` or ``"normal:1e-4:1e-5:0:inf"``.

    Returns
    -------
    Distribution
        The distribution.

    Raises
    ------
    ValueError
        An unknown name, a wrong number of arguments, a non-number, a non-positive standard deviation, empty
        bounds.
    """
    family, *rest = text.strip().split(":")
    if family not in DISTRIBUTIONS:
        raise ValueError(f"unknown distribution {family!r} in {text!r}: use one of " +
                         ", ".join(f"{k}:{v}" for k, v in DISTRIBUTIONS.items()))
    try:
        args = tuple(float(v) for v in rest)
    except ValueError:
        raise ValueError(f"{text!r}: {family} takes numbers {DISTRIBUTIONS[family]}") from None
    if family == "normal" and len(args) == 2:
        args = (*args, -math.inf, math.inf)
    return Distribution(family, args)


def parse_uncertain(items: Mapping[str, object] | None) -> dict[str, Distribution]:
    """Return the uncertain inputs as distributions (values may be Distribution objects or their text).

    Parameters
    ----------
    items : mapping, optional
        Input name → :class:`Distribution` or its text.

    Returns
    -------
    dict
        Input name → :class:`Distribution`.

    Raises
    ------
    ValueError
        A text that :func:`parse_distribution` refuses.
    """
    out = {}
    for name, d in (items or {}).items():
        out[name] = d if isinstance(d, Distribution) else parse_distribution(str(d))
    return out
