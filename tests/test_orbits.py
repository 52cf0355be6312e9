"""Periodic orbits, Floquet multipliers and continuation (gearfmu.analysis.orbits.periodic) against analytic cases, an
independent scipy monodromy, and brute-force simulation."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import gearfmu
from gearfmu.analysis.orbits.periodic import OrbitError, continuation, periodic_orbit

XI = 0.05
LINEAR = {"b": 0.0, "dT": 0.0, "s": 0.0}
MATHIEU = {"b": 0.0, "dT": 0.0, "F_m": 0.0, "F_h": 0.0, "omega_h": 2.0}


def mathieu_monodromy(s: float, xi: float = XI) -> np.ndarray:
    """x'' + 2 xi x' + (1 + s cos 2t) x = 0 over one period pi, by scipy (independent of the FMU)."""

    def f(t, y):
        k = 1 + s * np.cos(2 * t)
        return [y[1], -2 * xi * y[1] - k * y[0], y[3], -2 * xi * y[3] - k * y[2]]

    sol = solve_ivp(f, (0, np.pi), [1, 0, 0, 1], method="DOP853", rtol=1e-13, atol=1e-15)
    return sol.y[:, -1].reshape(2, 2).T


def _same_multipliers(a, b):
    return np.max(np.abs(np.sort_complex(np.asarray(a)) - np.sort_complex(np.asarray(b))))


@pytest.mark.parametrize("omega_h", [1.0, 0.7, 1.6])
def test_linear_oscillator_multipliers(gear, omega_h):
    o = periodic_orbit({**LINEAR, "omega_h": omega_h}, fmu=gear)
    T = 2 * np.pi / omega_h
    mu = np.exp(T * (-XI + 1j * np.sqrt(1 - XI**2)))
    assert _same_multipliers(o.multipliers, [mu, mu.conjugate()]) < 1e-9
    assert o.stable and np.allclose(o.exponents, -XI, atol=1e-9)


def test_mathieu_multipliers_match_scipy(gear):
    for s in (0.1, 0.15, 0.3):
        o = periodic_orbit({**MATHIEU, "s": s}, guess=[0.0, 0.0], fmu=gear)
        assert np.max(np.abs(o.state)) < 1e-12  # the orbit x = 0
        assert _same_multipliers(o.multipliers, np.linalg.eigvals(mathieu_monodromy(s))) < 1e-8


def test_mathieu_period_doubling_at_the_tongue_edge(gear):
    s_ref = brentq(lambda s: np.linalg.det(mathieu_monodromy(s) + np.eye(2)), 0.05, 0.4, xtol=1e-12)
    br = continuation("s", 0.0, 0.4, MATHIEU, guess=[0.0, 0.0], fmu=gear)
    pds = [b for b in br.bifurcations if b.kind == "period-doubling"]
    assert len(pds) == 1 and abs(pds[0].value - s_ref) < 1e-6
    _check_determinants(br, omega_h=2.0)
    assert abs(s_ref - 4 * XI) < 0.01  # near s = 4 xi, as the damped Mathieu tongue says


def _check_determinants(branch, xi=XI, omega_h=1.0):
    T = 2 * np.pi / omega_h
    prod = np.abs(np.prod(branch.multipliers, axis=1))
    assert np.max(np.abs(prod - np.exp(-2 * xi * branch.period * T))) < 1e-9
    for child in branch.children:
        _check_determinants(child, xi, omega_h)


def test_paper_branch_and_its_bifurcations_are_confirmed_by_simulation(gear):
    br = continuation("s", 0.1, 0.8, switch=True, fmu=gear)
    _check_determinants(br)
    assert br.values[0] == pytest.approx(0.1) and br.values[-1] >= 0.8
    assert br.bifurcations, "the period-1 orbit of the paper's case doubles before s = 0.8"
    for b in br.bifurcations:  # every reported bifurcation, confirmed on both sides by simulation
        assert b.kind in ("period-doubling", "grazing"), b
        if b.kind == "period-doubling":
            for side, expect in ((-3e-3, 1), (+3e-3, 2)):
                m = gearfmu.classify({"s": b.value + side}, transient=3000, record=128, fmu=gear)
                assert m.motion == "periodic" and m.period == expect, (b, side, m)
        else:  # the orbit's contacts change: free flight or a flank, seen in a simulation of it
            seen = []
            for side in (-1e-4, 1e-4):
                o = periodic_orbit({"s": b.value + side}, fmu=gear)
                gear.setup(o.params)
                gear.advance(20 * 2 * np.pi)
                seen.append((o.impacts, gear.get(["n_events"])[0] > 0))
            assert seen[0] != seen[1], (b, seen)
    pd = [b for b in br.bifurcations if b.kind == "period-doubling"][0]
    assert np.min(np.abs(pd.multipliers + 1)) < 1e-5
    assert br.children and br.children[0].period == 2  # switched to the doubled branch
    child = br.children[0]
    # the period-2 orbit it follows is the one simulation finds past the doubling (away from it, where the
    # simulation converges fast: next to it a multiplier near -1 makes the transient very long)
    k = int(np.argmin(np.abs(child.values - 0.8)))
    m = gearfmu.classify({"s": float(child.values[k])}, transient=4000, record=128, fmu=gear)
    assert m.period == 2 and child.stable[k]
    assert np.allclose(np.sort(child.points[k][:, 0]), np.sort(m.points[:2, 0]), atol=1e-6)


def test_grazing_is_located_and_confirmed(gear):
    """Raising F_h from 0, the permanent-contact orbit grazes x = b' and gains free flight (F_h* ~ 3.336e-4)."""
    br = continuation("F_h", 0.0, 1e-3, fmu=gear)
    _check_determinants(br)
    gr = [b for b in br.bifurcations if b.kind == "grazing"]
    assert len(gr) == 1 and 3.2e-4 < gr[0].value < 3.5e-4 and "free flight gained" in gr[0].detail
    T = 2 * np.pi
    for side, loses_contact in ((-2e-6, False), (2e-6, True)):
        o = periodic_orbit({"F_h": gr[0].value + side}, fmu=gear)
        gear.setup(o.params)
        gear.advance(20 * T)
        assert (gear.get(["n_events"])[0] > 0) == loses_contact
        assert (o.extremes[0] < gear.get(["b_eff"])[0]) == loses_contact


def test_orbit_fields(gear):
    o = periodic_orbit({}, fmu=gear)
    assert o.points.shape == (1, 2) and o.multipliers.shape == (2,) and o.stable
    assert o.impacts == "drive" and o.grazing > 0
    assert abs(np.prod(o.multipliers)) == pytest.approx(np.exp(-2 * XI * 2 * np.pi), rel=1e-10)
    assert o.params["x0"] == o.state[0]


def test_failures_say_why(gear):
    with pytest.raises(OrbitError, match="did not converge after 2 iterations"):
        periodic_orbit({"s": 0.6, "dT": 20.0}, guess=[1.5, 1.5], max_iter=2, fmu=gear)
    with pytest.raises(OrbitError, match="left the FMU's bound"):
        periodic_orbit({"s": 2.5, "x_max": 10.0}, fmu=gear)  # parametric resonance: no bounded orbit
    with pytest.raises(ValueError):
        periodic_orbit({}, period=0, fmu=gear)
    with pytest.raises(KeyError):
        continuation("nonsense", 0.0, 1.0, fmu=gear)
