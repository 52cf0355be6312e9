"""The kinds of bifurcation a boundary curve can be: one registry that the boundaries, the plots and the CLI read.

A :class:`Kind` names the test functions that locate it on an orbit (the keys of a point's test functions: for a
grazing, each condition of :data:`~gearfmu.analysis.orbits.periodic.GRAZING_TESTS`), the colour a curve of each test
is drawn in, the text of its legend, and whether :func:`~gearfmu.analysis.orbits.boundaries.boundary` can follow it
in two parameters (or why not). :func:`register` adds one: it is then a choice of ``gearfmu boundary`` and draws in
the figures with its own colour and legend. What a kind's defining system is (the equation its curve solves) is
still written in :mod:`~gearfmu.analysis.orbits.augmented`; a kind registered without one is refused by
``boundary`` with that reason.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["KINDS", "Kind", "boundary_kinds", "colour_of", "condition_of", "kind_of", "neimark_sacker_condition",
           "neimark_sacker_test", "register", "registry_tests", "second_compound", "toggles"]


@dataclass(frozen=True)
class Kind:
    """One kind of codimension-one point.

    Attributes
    ----------
    name : str
        Its name (``"period-doubling"``): a choice of ``gearfmu boundary KIND``.
    label : str
        What a figure's legend calls its curves (the period is added: ``"fold, P1"``).
    colours : dict
        Test function → the colour of a curve of that test (a matplotlib colour).
    followed : bool
        Whether :func:`~gearfmu.analysis.orbits.boundaries.boundary` can follow it in two parameters.
    refusal : str
        Why ``boundary`` refuses it (where ``followed`` is False, or no defining system is written for it).
    test : callable, optional
        Its test function on a branch, of the monodromy matrix M (a sign change between two points brackets it; NaN
        where it is undefined), under the kind's name: a kind with one is located on every branch. The built-in
        multiplier and grazing tests are written in :mod:`~gearfmu.analysis.orbits.periodic`.
    condition : callable, optional
        The defining condition of its curve, of M (zero on the curve): a kind with one is followed in two parameters
        by :func:`~gearfmu.analysis.orbits.boundaries.boundary` with no other edit.
    events : dict
        Test function → the events of :func:`gearfmu.probability` whose value changes across it (the boundary
        method cuts the uncertain range there).
    """

    name: str
    label: str
    colours: dict[str, str] = field(default_factory=dict)
    followed: bool = True
    refusal: str = ""
    test: Callable[[np.ndarray], float] | None = None
    condition: Callable[[np.ndarray], float] | None = None
    events: dict[str, tuple[str, ...]] = field(default_factory=dict)


#: Every registered kind by name, in the order of the CLI's choices.
KINDS: dict[str, Kind] = {}


def register(kind: Kind) -> Kind:
    """Add a kind (or replace the one of that name).

    Parameters
    ----------
    kind : Kind
        The kind.

    Returns
    -------
    Kind
        The kind registered.

    Raises
    ------
    ValueError
        A test function that another kind already claims.
    """
    for other in KINDS.values():
        shared = set(other.colours) & set(kind.colours)
        if other.name != kind.name and shared:
            raise ValueError(f"kind {kind.name!r}: the test {sorted(shared)[0]!r} belongs to kind {other.name!r}")
    KINDS[kind.name] = kind
    return kind


def boundary_kinds() -> tuple[str, ...]:
    """Return the kinds ``boundary`` takes (those it follows and those it refuses with a reason), in order.

    Returns
    -------
    tuple of str
        Kind names.
    """
    return tuple(k.name for k in KINDS.values() if k.followed or k.refusal)


def kind_of(test: str) -> str:
    """Return the kind whose curves a test function's zero lies on (the test itself where no kind claims it).

    Parameters
    ----------
    test : str
        A test function's name (``"grazing free"``).

    Returns
    -------
    str
        The kind (``"grazing"``).
    """
    return next((k.name for k in KINDS.values() if test in k.colours), test)


def registry_tests(M: np.ndarray) -> dict[str, float]:  # noqa: N803
    """Return the test function of every kind that has one, by kind name, at monodromy matrix M.

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A monodromy matrix.

    Returns
    -------
    dict
        Kind name → its test function's value.
    """
    return {k.name: float(k.test(M)) for k in KINDS.values() if k.test is not None}


def condition_of(name: str) -> Callable[[np.ndarray], float] | None:
    """Return the defining condition a kind registers (None where it has none).

    Parameters
    ----------
    name : str
        The kind.

    Returns
    -------
    callable or None
        Its condition of the monodromy matrix.
    """
    k = KINDS.get(name)
    return k.condition if k is not None else None


def toggles(events: tuple[str, ...]) -> dict[str, tuple[str, ...]]:
    """Return, per event, the test functions across which its value changes (from every kind's ``events``).

    Parameters
    ----------
    events : tuple of str
        The events, in the order wanted.

    Returns
    -------
    dict
        Event → test functions, for the events some test changes.
    """
    out = {e: tuple(t for k in KINDS.values() for t, evs in k.events.items() if e in evs) for e in events}
    return {e: t for e, t in out.items() if t}


def colour_of(test: str) -> str:
    """Return the colour of a curve of a test function (black for a test no kind claims).

    Parameters
    ----------
    test : str
        A curve's test (``Curve.test``).

    Returns
    -------
    str
        A matplotlib colour.
    """
    return next((k.colours[test] for k in KINDS.values() if test in k.colours), "k")


_NONSMOOTH = ("nonsmooth-fold: SpurGearMesh's contact force is continuous, so the grazing correction to its map is "
              "O(delta^(3/2)) and a branch is C1 through a grazing; it can turn there only where a multiplier is +1 "
              "as well, a codimension-two point, not a curve. Follow the grazing or fold curve: the point is a "
              "special point of either.")

def second_compound(M: np.ndarray) -> np.ndarray:  # noqa: N803
    """Return the second compound matrix of M: its eigenvalues are the products μ_i μ_j (i < j) of M's.

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A matrix.

    Returns
    -------
    ndarray, shape (d(d − 1)/2, d(d − 1)/2)
        The 2 × 2 minors of M, rows and columns by the pairs (i < j) in lexicographic order.
    """
    pairs = [(i, j) for i in range(len(M)) for j in range(i + 1, len(M))]
    return np.array([[M[i, k] * M[j, m] - M[i, m] * M[j, k] for k, m in pairs] for i, j in pairs])


def neimark_sacker_condition(M: np.ndarray) -> float:  # noqa: N803
    """Return det(M⊙M − I), M⊙M the second compound: zero where two multipliers have μ_i μ_j = 1.

    On a complex pair that is its modulus 1, a Neimark–Sacker point (for d = 2 the condition is det M − 1); a
    real pair with μ_i μ_j = 1 (a neutral saddle) is zero too and is no bifurcation: the curve it follows is
    the Neimark–Sacker curve only where the pair is complex.

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A monodromy matrix (d ≥ 2).

    Returns
    -------
    float
        The determinant.
    """
    C = second_compound(M)
    return float(np.linalg.det(C - np.eye(len(C))))


def neimark_sacker_test(M: np.ndarray) -> float:  # noqa: N803
    """Return the largest modulus of a complex multiplier, less 1 (NaN while every multiplier is real).

    A sign change along a branch is a complex pair crossing the unit circle (a Neimark–Sacker bifurcation).

    Parameters
    ----------
    M : ndarray, shape (d, d)
        A monodromy matrix.

    Returns
    -------
    float
        The modulus of the largest complex multiplier less 1, or NaN.
    """
    mu = np.linalg.eigvals(M)
    pair = np.abs(mu.imag) > 1e-12
    return float(np.max(np.abs(mu[pair])) - 1.0) if np.any(pair) else math.nan


for _kind in (
    Kind("period-doubling", "period-doubling", {"period-doubling": "C3"},
         events={"period-doubling": ("not-period-1",)}),
    Kind("fold", "fold", {"fold": "C1"}, events={"fold": ("not-period-1",)}),
    Kind("grazing", "grazing", {"grazing drive": "C9", "grazing free": "C2", "grazing back": "C0",
                                "grazing back free": "C4"},
         events={"grazing free": ("rattle",), "grazing back": ("double-flank",)}),
    Kind("nonsmooth-fold", "nonsmooth fold", followed=False, refusal=_NONSMOOTH),
    Kind("growth", "unbounded growth", {"growth": "k", "growth subharmonic": "k"}),
    Kind("neimark-sacker", "Neimark-Sacker", {"neimark-sacker": "C6"}, test=neimark_sacker_test,
         condition=neimark_sacker_condition, events={"neimark-sacker": ("not-period-1",)}),
):
    register(_kind)
