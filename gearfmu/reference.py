"""An independent scipy reference of SpurGearMesh: the tests' cross-check and the benchmark's baseline.

Eq. (27) of the paper with the thermal backlash of eqs. (6)-(8), written
again from the paper (not from the C code) and integrated by scipy's DOP853
(rtol = atol = 1e-12 for the accuracy tests). Integration stops at every
crossing of x = +-b' (terminal events) and restarts there, so no scipy step
straddles a kink. No analysis path of gearfmu uses it: the equations of
motion that gearfmu runs live once, in C. Parameters are a full mapping of
SpurGearMesh's parameter values (e.g. ``GearFMU().start_values()`` updated).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .fmi.model import MESH as M

__all__ = ["effective_half_backlash", "reference_orbit", "variational_orbit"]


def effective_half_backlash(p: dict) -> float:
    """Return b' = b - Delta_b1 / (2 b_c), Delta_b1 from eq. (6).

    Parameters
    ----------
    p : dict
        The parameters of eq. (27) and (6), SpurGearMesh's names.

    Returns
    -------
    float
        The effective half backlash b'.
    """
    e = p[M.dT] * p[M.gamma]
    m = p[M.module]
    delta_b1 = e * (1 + e) * m * np.pi + m * e * (p[M.z1] + p[M.z2]) * np.sin(p[M.alpha]) / 2
    return p[M.b] - delta_b1 / (2 * p[M.b_c])


def reference_orbit(p: dict, times: np.ndarray, rtol: float = 1e-12, atol: float = 1e-12,
                    max_step: float = np.inf) -> np.ndarray:
    """Return x, v at ``times`` (starting at times[0] from x0, v0).

    scipy looks for a switching only as a sign change between step ends: ``max_step`` bounds how short
    an excursion across a contact surface it can still see.

    Parameters
    ----------
    p : dict
        The parameters of eq. (27) and (6), SpurGearMesh's names. With ``x0``, ``v0``.
    times : ndarray
        Increasing output times.
    rtol, atol : float
        The tolerances of scipy's DOP853.
    max_step : float
        Largest step.

    Returns
    -------
    ndarray, shape (len(times), 2)
        The state x, v at ``times``.
    """
    b = effective_half_backlash(p)
    w = p[M.omega_h]
    s1, s2, s3 = p[M.s], p.get(M.s2, 0.0), p.get(M.s3, 0.0)

    def rhs(t, y, region):
        x, v = y
        fp = {1: x - b, 0: 0.0, -1: x + b}[region]
        k = 1 + s1 * np.cos(w * t) + s2 * np.cos(2 * w * t) + s3 * np.cos(3 * w * t)
        force = p[M.F_m] + p[M.F_h] * w**2 * np.sin(w * t + p[M.phi_h])
        return [v, force - 2 * p[M.xi] * v - k * fp]

    def region_of(x, v):
        if x > b or (x == b and v > 0):
            return 1
        if x < -b or (x == -b and v < 0):
            return -1
        return 0

    def surface(sign: int, direction: int):
        def g(t, y, region):
            return y[0] - sign * b

        g.terminal = True
        g.direction = direction
        return g

    # The exit surfaces of each region, crossed only in the outward direction,
    # so that a restart on a surface does not stop at once.
    exits = {
        0: [(surface(+1, +1), 1), (surface(-1, -1), -1)],
        1: [(surface(+1, -1), 0)],
        -1: [(surface(-1, +1), 0)],
    }
    y = np.array([p[M.x0], p[M.v0]], dtype=float)
    t = float(times[0])
    region = region_of(*y)
    out = [y.copy()]
    for t1 in times[1:]:
        while t < t1:
            events = [g for g, _ in exits[region]]
            sol = solve_ivp(rhs, (t, t1), y, method="DOP853", rtol=rtol, atol=atol,
                            events=events, args=(region,), max_step=max_step)
            t, y = float(sol.t[-1]), sol.y[:, -1]
            if sol.status == 1:
                k = min((i for i, e in enumerate(sol.t_events) if len(e)), key=lambda i: sol.t_events[i][0])
                region = exits[region][k][1]
        out.append(y.copy())
    return np.array(out)


def variational_orbit(p: dict, t_end: float, rtol: float = 1e-9, atol: float = 1e-12) -> tuple[np.ndarray, np.ndarray]:
    """Do the FMU's job in pure Python: state + two tangent vectors, stopping at every contact switch.

    Integrates x, v and two tangent vectors (w' = J w) to ``t_end`` with DOP853,
    restarting at each crossing of x = +-b' (terminal events), and
    re-orthonormalises the tangent vectors (Gram-Schmidt) at every restart.
    Used by the benchmark (gearfmu.bench) as the pure-Python baseline.

    Parameters
    ----------
    p : dict
        The parameters of eq. (27) and (6), SpurGearMesh's names.
    t_end : float
        End time (dimensionless).
    rtol, atol : float
        The tolerances of scipy's DOP853.

    Returns
    -------
    state : ndarray, shape (2,)
        The state x, v at ``t_end``.
    sums : ndarray, shape (2,)
        The accumulated ln-stretches of the two tangent vectors.
    """
    b = effective_half_backlash(p)
    w = p[M.omega_h]
    two_xi = 2 * p[M.xi]

    def rhs(t, y, region):
        x, v = y[0], y[1]
        k = 1 + p[M.s] * np.cos(w * t)
        fp = {1: x - b, 0: 0.0, -1: x + b}[region]
        c = k if region else 0.0
        force = p[M.F_m] + p[M.F_h] * w**2 * np.sin(w * t + p[M.phi_h])
        return [v, force - two_xi * v - k * fp, y[3], -c * y[2] - two_xi * y[3], y[5], -c * y[4] - two_xi * y[5]]

    def surface(sign, direction):
        def g(t, y, region):
            return y[0] - sign * b

        g.terminal = True
        g.direction = direction
        return g

    exits = {0: [(surface(1, 1), 1), (surface(-1, -1), -1)], 1: [(surface(1, -1), 0)], -1: [(surface(-1, 1), 0)]}
    x0, v0 = p[M.x0], p[M.v0]
    region = 1 if x0 > b else (-1 if x0 < -b else 0)
    y = np.array([x0, v0, 1.0, 0.0, 0.0, 1.0])
    t, sums = 0.0, np.zeros(2)
    while t < t_end:
        sol = solve_ivp(rhs, (t, t_end), y, method="DOP853", rtol=rtol, atol=atol,
                        events=[g for g, _ in exits[region]], args=(region,))
        t, y = float(sol.t[-1]), sol.y[:, -1].copy()
        if sol.status == 1:
            k = min((i for i, e in enumerate(sol.t_events) if len(e)), key=lambda i: sol.t_events[i][0])
            region = exits[region][k][1]
        w1, w2 = y[2:4], y[4:6]
        n1 = np.linalg.norm(w1)
        w1 = w1 / n1
        w2 = w2 - (w2 @ w1) * w1
        n2 = np.linalg.norm(w2)
        sums += np.log([n1, n2])
        y[2:4], y[4:6] = w1, w2 / n2
    return y[:2], sums
