"""The route-aware comparison: the sequence of regimes along a sweep, against the paper's.

At every value of a sweep the start-weighted share of each regime (:func:`shares`); the regimes form an alphabet
(:func:`regime`): P1, P2, P4, P>=8 (a period of 8 or more), odd Pn (an odd period above 1), other Pn (6: even, not
a power of two, below 8), QP and chaos; runs not settled are left out. Per value the dominant regime (share above
one half, else ``"coexist"``); runs of equal dominant regimes form a route (:func:`route`), compared with the
paper's (:func:`paper_route`) by its edit distance and the shifts of the matched transitions (:func:`compare`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from ..analysis.grids.sweep import rounded_grid
from ..analysis.labels.motion import label_runs

__all__ = ["COEXIST", "SHIFT_TOLERANCE", "align", "claim_regime", "compare", "dominant", "grid_starts",
           "interval_score", "paper_route", "regime", "route", "shares"]

#: The label of a value where no regime holds more than half of the settled starts.
COEXIST = "coexist"
#: Largest transition shift of a "reproduced, shifted" route, as a share of the sweep's range: 0.05 in s over
#: 0..0.8, 11 K over 20..200 K, 0.012 in xi over 0.005..0.2.
SHIFT_TOLERANCE = 0.05 / 0.8

Route = list[tuple[str, float, float]]


def grid_starts(n: int) -> np.ndarray:
    """Return the rest start and an n x n grid of starts over [-1.5, 1.5]^2 (the region the orbits visit).

    Parameters
    ----------
    n : int
        Starts per axis.

    Returns
    -------
    ndarray, shape (1 + n * n, 2)
        The rest start (0, 0) first.
    """
    return np.array([(0.0, 0.0)] + [(x, v) for v in rounded_grid(-1.5, 1.5, n) for x in rounded_grid(-1.5, 1.5, n)])


def regime(motion: str, period: int) -> str | None:
    """Return the regime of one attractor.

    Parameters
    ----------
    motion : str
        Its motion label (:mod:`gearfmu.analysis.labels.motion`).
    period : int
        Its period (0 where not periodic).

    Returns
    -------
    str or None
        The regime; None for a run that has not settled (left out of the shares).
    """
    if motion == "transient":
        return None
    if motion == "chaotic":
        return "chaos"
    if motion == "quasi-periodic":
        return "QP"
    if motion == "unbounded":
        return "unbounded"
    if motion != "periodic" or not period:
        return "other Pn"
    if period in (1, 2, 4):
        return f"P{period}"
    if period >= 8:
        return "P>=8"
    return "odd Pn" if period % 2 else "other Pn"


def claim_regime(claim: str) -> str:
    """Return the regime of a paper row's claim.

    Parameters
    ----------
    claim : str
        As the paper prints it: ``"period-2"``, ``"chaotic"``.

    Returns
    -------
    str
        The regime (:func:`regime`).
    """
    return "chaos" if claim == "chaotic" else regime("periodic", int(claim.split("-")[1])) or ""


def shares(attractors: Iterable[Any]) -> tuple[dict[str, float], float]:
    """Return the start-weighted shares of the settled regimes at one value, and the share not settled.

    Parameters
    ----------
    attractors : iterable of Attractor
        The attractors at the value (``motion``, ``period``, ``fraction``).

    Returns
    -------
    shares : dict
        Regime → its share of the settled starts.
    unsettled : float
        The share of the starts whose runs had not settled.
    """
    out: dict[str, float] = {}
    unsettled = 0.0
    for a in attractors:
        r = regime(a.motion, a.period)
        if r is None:
            unsettled += a.fraction
        else:
            out[r] = out.get(r, 0.0) + a.fraction
    settled = 1.0 - unsettled
    return ({k: v / settled for k, v in out.items()} if settled > 0 else {}), unsettled


def dominant(share: dict[str, float]) -> str:
    """Return the regime with more than half of the settled starts.

    Parameters
    ----------
    share : dict
        Regime → share (:func:`shares`).

    Returns
    -------
    str
        That regime, else :data:`COEXIST`.
    """
    best = max(share, key=lambda k: share[k], default=COEXIST)
    return best if share.get(best, 0.0) > 0.5 else COEXIST


def route(values: Sequence[float] | np.ndarray, labels: Sequence[str]) -> Route:
    """Return the runs of equal labels along the values.

    Parameters
    ----------
    values : sequence of float
        The swept values.
    labels : sequence of str
        One label per value.

    Returns
    -------
    list of (str, float, float)
        (label, first value, last value) per run.
    """
    return [(str(lab), a, b) for lab, a, b in label_runs(labels, values)]


def paper_route(rows: Sequence[tuple[float, float, str]]) -> Route:
    """Return the paper's rows as a route (single-point rows kept; equal neighbours merged).

    Parameters
    ----------
    rows : sequence of (float, float, str)
        The paper's rows (:mod:`gearfmu.studies.paper`).

    Returns
    -------
    list of (str, float, float)
        (regime, first value, last value) per run.
    """
    runs = label_runs([claim_regime(claim) for _, _, claim in rows], [a for a, _, _ in rows], [b for _, b, _ in rows])
    return [(str(lab), a, b) for lab, a, b in runs]


def align(ours: Sequence[str], paper: Sequence[str]) -> tuple[int, list[tuple[int, int]]]:
    """Return the Levenshtein distance of two label sequences and the matched pairs of one optimal alignment.

    Parameters
    ----------
    ours, paper : sequence of str
        The two sequences.

    Returns
    -------
    distance : int
        The edit distance.
    pairs : list of (int, int)
        Indices of the equal labels the alignment matches, in order.
    """
    n, m = len(ours), len(paper)
    d = np.zeros((n + 1, m + 1), dtype=int)
    d[:, 0], d[0, :] = np.arange(n + 1), np.arange(m + 1)
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d[i, j] = min(d[i - 1, j] + 1, d[i, j - 1] + 1, d[i - 1, j - 1] + (ours[i - 1] != paper[j - 1]))
    pairs, i, j = [], n, m
    while i > 0 and j > 0:
        if ours[i - 1] == paper[j - 1] and d[i, j] == d[i - 1, j - 1]:
            pairs.append((i - 1, j - 1))
            i, j = i - 1, j - 1
        elif d[i, j] == d[i - 1, j - 1] + 1:
            i, j = i - 1, j - 1
        elif d[i, j] == d[i - 1, j] + 1:
            i -= 1
        else:
            j -= 1
    return int(d[n, m]), pairs[::-1]


def compare(ours: Route, paper: Route, span: float) -> dict[str, Any]:
    """Compare two routes: edit distance, the shifts of matched transitions and a verdict.

    Parameters
    ----------
    ours, paper : list of (str, float, float)
        The routes (:func:`route`, :func:`paper_route`).
    span : float
        The sweep's range (the shift tolerance is :data:`SHIFT_TOLERANCE` of it).

    Returns
    -------
    dict
        ``distance``, ``shifts`` (the start of each matched run after the first, ours minus the paper's),
        ``largest_shift`` and ``verdict``.
    """
    dist, pairs = align([r[0] for r in ours], [r[0] for r in paper])
    shifts = [ours[i][1] - paper[j][1] for i, j in pairs if j > 0 and i > 0]
    largest = max((abs(s) for s in shifts), default=0.0)
    if dist == 0 and largest <= SHIFT_TOLERANCE * span * (1 + 1e-9):  # grid values carry rounding
        verdict = "reproduced" if largest == 0 else f"reproduced, shifted (largest shift {largest:.3g})"
    elif dist == 0:
        verdict = f"the same route, shifted by more than the tolerance (largest shift {largest:.3g})"
    else:
        verdict = f"not reproduced (edit distance {dist})"
    return {"distance": dist, "shifts": shifts, "largest_shift": largest, "verdict": verdict}


def interval_score(rows: Sequence[tuple[float, float, str]], values: Sequence[float] | np.ndarray,
                   by_value: Sequence[dict[str, float]]) -> list[float | None]:
    """Return the share of each paper row's values at which the claimed regime is present from some start.

    Parameters
    ----------
    rows : sequence of (float, float, str)
        The paper's rows.
    values : sequence of float
        The swept values.
    by_value : sequence of dict
        The regimes' shares per value (:func:`shares`).

    Returns
    -------
    list of float or None
        Per row; None where no value lies in it.
    """
    out: list[float | None] = []
    for a, b, claim in rows:
        idx = [i for i, v in enumerate(values) if a - 1e-12 <= v <= b + 1e-12]
        want = claim_regime(claim)
        out.append(None if not idx else float(np.mean([by_value[i].get(want, 0.0) > 0 for i in idx])))
    return out
