"""The joint scan of the choices the paper leaves open.

Its sample of the box, the parameters of a combination, the period-doubling cascade a route holds, and where the
thermal line first shows it.

A combination is a dict of the choices: ``b_c_mm`` (the thermal scale, mm), ``sign`` (of the thermal term of eqs.
(6)-(7): +1 reads b' = b - Δb₁/2b_c, heating eats backlash), ``phi_h`` (the phase of the error excitation),
``F_h_scale`` (the excitation amplitude over the paper's), ``s2``, ``s3`` (higher stiffness harmonics) and, for
Table 3, ``s``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .routes import Route, regime, route

__all__ = ["CASCADE", "CHEAP_STARTS", "DEFAULTS", "F_H", "INTERFERENCE", "REFUSED", "cascade", "on_thermal_line",
           "params_of", "refusal", "sample", "start_route", "thermal_onsets"]

#: The defaults of every choice (our reading of the paper), the first combination of each sweep.
DEFAULTS: dict[str, float] = {"b_c_mm": 0.2, "sign": 1, "phi_h": 0.0, "F_h_scale": 1.0, "s2": 0.0, "s3": 0.0}
#: The paper's F_h.
F_H = 0.05
#: The route's label where b' < 0 (the FMU refuses the point).
INTERFERENCE = "interference"
#: The route's label where the FMU refuses the point for another reason (e.g. a Taylor series not converged).
REFUSED = "refused"
#: The five starts of the screen.
CHEAP_STARTS = [(0.0, 0.0), (0.8, 0.0), (0.8, -0.5), (-0.8, 0.0), (-0.8, 0.5)]
#: The paper's period-doubling route of Fig. 10 / Table 2 and where its runs start: P2 from s = 0.4, P4 from
#: 0.464, chaos from 0.47.
CASCADE = (("P2", 0.4), ("P4", 0.464), ("chaos", 0.47))


def sample(n: int, table3: bool, thermal: int = 0, seed: int = 0) -> list[dict[str, float]]:
    """Return the defaults, the thermal line and n - 1 combinations of a scrambled Sobol' sample of the box.

    The thermal line is the defaults with b_c alone at ``thermal`` log-spaced values over the scale's range (the
    thermal scale as a continuous choice, both signs of the thermal term).

    Parameters
    ----------
    n : int
        The defaults and n - 1 sampled combinations.
    table3 : bool
        Sample s too (Table 3 sweeps xi at a chosen s).
    thermal : int
        Values of the thermal line (half per sign).
    seed : int
        Seed of the scrambling.

    Returns
    -------
    list of dict
        The combinations.
    """
    from scipy.stats import qmc

    dims = 7 if table3 else 6
    u = qmc.Sobol(dims, scramble=True, seed=seed).random(max(1, 2 ** math.ceil(math.log2(max(n, 2)))))[: n - 1]
    out = [dict(DEFAULTS, **({"s": 0.6} if table3 else {}))]
    for sign in (1, -1):
        out += [dict(out[0], b_c_mm=float(bc), sign=sign) for bc in np.geomspace(0.04, 3.2, thermal // 2)]
    for r in u:
        c = {"b_c_mm": float(0.04 * (3.2 / 0.04) ** r[0]), "sign": 1 if r[1] < 0.5 else -1,
             "phi_h": float(2 * math.pi * r[2]), "F_h_scale": float(0.5 * 4.0 ** r[3]), "s2": float(0.1 * r[4]),
             "s3": float(0.1 * r[5])}
        if table3:
            c["s"] = float(0.1 + 0.7 * r[6])
        out.append(c)
    return out


def params_of(choice: Mapping[str, float], fixed: Mapping[str, float]) -> dict[str, float]:
    """Return the FMU parameters of one combination (dT negated for the other sign where dT is fixed).

    Parameters
    ----------
    choice : mapping
        The combination.
    fixed : mapping
        The sweep's fixed parameters.

    Returns
    -------
    dict
        SpurGearMesh's parameters.
    """
    p = dict(fixed)
    p.update(b_c=choice["b_c_mm"] * 1e-3, phi_h=choice["phi_h"], F_h=F_H * choice["F_h_scale"], s2=choice["s2"],
             s3=choice["s3"])
    if "s" in choice:
        p["s"] = choice["s"]
    if "dT" in p:
        p["dT"] = choice["sign"] * p["dT"]
    return p


def start_route(values: Sequence[float] | np.ndarray, motion: np.ndarray, period: np.ndarray) -> Route:
    """Return one start's own route: its regime per value (what a single-start diagram shows).

    Parameters
    ----------
    values : sequence of float
        The swept values.
    motion, period : ndarray
        The start's labels per value.

    Returns
    -------
    list of (str, float, float)
        The route (:func:`gearfmu.studies.routes.route`).
    """
    labels = [regime(str(m), int(p)) or str(m) for m, p in zip(motion, period, strict=True)]
    return route(values, labels)


def refusal(messages: np.ndarray) -> str | None:
    """Return the route's label of a value whose every start the FMU refused.

    Parameters
    ----------
    messages : ndarray of str
        The FMU's message per start (empty where it ran).

    Returns
    -------
    str or None
        :data:`INTERFERENCE` or :data:`REFUSED`; None where some start ran.
    """
    if not all(str(m) for m in messages):
        return None
    return INTERFERENCE if all("thermal interference" in str(m) for m in messages) else REFUSED


def cascade(ours: Route) -> dict[str, Any] | None:
    """Return where a route holds the period-doubling cascade: consecutive runs P2 → P4 → (P>=8 or chaos).

    Parameters
    ----------
    ours : list of (str, float, float)
        A route.

    Returns
    -------
    dict or None
        The first value of its P2 and P4 runs and of the first chaos run after them (None where there is none),
        and the largest shift of these from the paper's (:data:`CASCADE`); None where the route has no cascade.
    """
    labels = [r[0] for r in ours]
    for i in range(len(labels) - 2):
        if labels[i:i + 2] == ["P2", "P4"] and labels[i + 2] in ("P>=8", "chaos"):
            chaos = next((ours[j][1] for j in range(i + 2, len(ours)) if labels[j] == "chaos"), None)
            at = {"P2": ours[i][1], "P4": ours[i + 1][1], "chaos": chaos}
            return {**at, "shift": max(abs(at[k] - v) for k, v in CASCADE if at[k] is not None)}
    return None


def on_thermal_line(c: Mapping[str, float]) -> bool:
    """Return whether a combination lies on the thermal line (the defaults but b_c and the sign).

    Parameters
    ----------
    c : mapping
        A combination.

    Returns
    -------
    bool
        True on the thermal line.
    """
    return c["s2"] == 0.0 and c["phi_h"] == 0.0 and c["F_h_scale"] == 1.0 and c["s3"] == 0.0


def thermal_onsets(combos: Sequence[Mapping[str, float]], routes: Mapping[int, Route]) -> dict[str, int]:
    """Return the thermal line's cascade onsets: per sign the smallest b_c with it, and the ``best`` one.

    Parameters
    ----------
    combos : sequence of mapping
        The combinations.
    routes : mapping
        Index of a thermal-line combination → its route.

    Returns
    -------
    dict
        ``"onset, <reading of the sign>"`` → index per sign, and ``"best"``: the index whose cascade lies nearest
        the paper's.
    """
    found = [(i, cascade(r)) for i, r in routes.items()]
    hits = [(i, c) for i, c in found if c is not None]
    out: dict[str, int] = {}
    for sign, tag in ((1, "b' = b - Delta_b1/2b_c"), (-1, "b' = b + Delta_b1/2b_c")):
        mine = [(i, c) for i, c in hits if combos[i]["sign"] == sign]
        if mine:
            out[f"onset, {tag}"] = min(mine, key=lambda ic: combos[ic[0]]["b_c_mm"])[0]
    if hits:
        out["best"] = min(hits, key=lambda ic: (ic[1]["shift"], ic[0]))[0]
    return out
