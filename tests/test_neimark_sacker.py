"""Neimark–Sacker: a complex pair of multipliers crossing the unit circle, located on a branch and continued in two
parameters, on a test model where it provably exists.

Eq. 27 cannot have one (det M = e^(−2ξT) < 1 keeps a complex pair inside the circle). ForcedVanDerPol
(``tests/models/ForcedVanDerPol``: x'' − ε(1 − x²)x' + x = F cos ωt) can: det M = exp(ε ∫(1 − x²) dt), above 1
where the forced orbit is small. At ε = 0.3, ω = 1.3 its entrained orbit, followed from F = 1.5 down, loses
stability where a complex pair leaves the circle (F ≈ 1.0176). The checks are against a monodromy matrix computed
independently with scipy (DOP853, rtol 1e-12, Newton shooting on the map): |μ| = 1 to 1e-8 at the located point
and along the curve where the pair is complex, and the located F within 1e-7 of the crossing bisected there.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import build_test_model
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from gearfmu.analysis.orbits.boundaries import boundary
from gearfmu.analysis.orbits.kinds import neimark_sacker_condition, second_compound
from gearfmu.analysis.orbits.periodic import continuation

EPS, OMEGA = 0.3, 1.3


@pytest.fixture(scope="module")
def vdp(tmp_path_factory):
    return build_test_model("ForcedVanDerPol", tmp_path_factory.mktemp("vdp"))


def _rhs(t, y, eps, force, w):
    x, v = y[0], y[1]
    P = y[2:].reshape(2, 2)
    J = np.array([[0.0, 1.0], [-1.0 - 2.0 * eps * x * v, eps * (1.0 - x * x)]])
    return np.concatenate([[v, eps * (1.0 - x * x) * v - x + force * np.cos(w * t)], (J @ P).ravel()])


def _scipy_orbit(z, force, w, eps=EPS):
    """The period-1 orbit near z and its monodromy matrix, by scipy alone."""
    for _ in range(40):
        s = solve_ivp(_rhs, (0.0, 2 * np.pi / w), np.concatenate([z, np.eye(2).ravel()]), args=(eps, force, w),
                      method="DOP853", rtol=1e-12, atol=1e-13)
        pz, M = s.y[:2, -1], s.y[2:, -1].reshape(2, 2)
        if np.max(np.abs(pz - z)) < 1e-12:
            return z, M
        z = z - np.linalg.solve(M - np.eye(2), pz - z)
    raise AssertionError("scipy's Newton did not converge")


def _modulus(force, z, w=OMEGA):
    return float(np.max(np.abs(np.linalg.eigvals(_scipy_orbit(z, force, w)[1]))))


def test_the_second_compound_gives_the_products_of_the_multipliers():
    rng = np.random.default_rng(1)
    M = rng.normal(size=(4, 4))
    mu = np.linalg.eigvals(M)
    products = sorted(mu[i] * mu[j] for i in range(4) for j in range(i + 1, 4))
    np.testing.assert_allclose(sorted(np.linalg.eigvals(second_compound(M))), products, rtol=1e-10, atol=1e-12)
    assert neimark_sacker_condition(M[:2, :2]) == pytest.approx(np.linalg.det(M[:2, :2]) - 1.0, abs=1e-14)


def test_a_neimark_sacker_point_is_located_on_the_branch(vdp):
    br = continuation("F", 1.5, 0.5, {"eps": EPS, "omega": OMEGA}, fmu=vdp)
    ns = [f for f in br.bifurcations if f.kind == "neimark-sacker"]
    assert len(ns) == 1
    f = ns[0]
    z, M = _scipy_orbit(f.point.copy(), f.value, OMEGA)
    mu = np.linalg.eigvals(M)
    assert np.all(np.abs(mu.imag) > 0.5)  # a complex pair (not a neutral saddle)
    assert abs(float(np.max(np.abs(mu))) - 1.0) < 1e-8
    np.testing.assert_allclose(np.abs(f.multipliers), 1.0, atol=1e-8)  # the FMU's own multipliers
    lo, hi = f.value - 1e-3, f.value + 1e-3
    assert (_modulus(lo, z) - 1.0) * (_modulus(hi, z) - 1.0) < 0
    crossing = brentq(lambda force: _modulus(force, z) - 1.0, lo, hi, xtol=1e-12)
    assert abs(f.value - crossing) < 1e-7
    # above the crossing the orbit is stable, below it a torus is born (a complex pair outside the circle)
    assert br.stable[0] and not br.stable[-1]


def test_the_neimark_sacker_curve_is_continued_in_two_parameters(vdp):
    br = continuation("F", 1.5, 0.5, {"eps": EPS, "omega": OMEGA}, fmu=vdp)
    f = next(f for f in br.bifurcations if f.kind == "neimark-sacker")
    c = boundary("neimark-sacker", "F", "omega", f, {"eps": EPS}, bounds=((0.05, 2.5), (0.8, 1.8)), fmu=vdp)
    assert c.kind == "neimark-sacker" and c.label == "Neimark-Sacker, P1" and len(c) > 100
    complex_pair = np.abs(c.multipliers[:, 0].imag) > 1e-3
    assert complex_pair.sum() > 50
    np.testing.assert_allclose(np.abs(c.multipliers[complex_pair]), 1.0, atol=1e-8)
    # the curve ends its complex part where it meets the fold curves (1:1 resonances, a double multiplier +1);
    # between them it follows the neutral saddle (real mu1 mu2 = 1), which is no bifurcation
    assert [s.kind for s in c.special].count("fold") == 2
    for k in np.flatnonzero(complex_pair)[:: max(1, complex_pair.sum() // 6)]:
        _, M = _scipy_orbit(c.points[k, 0].copy(), float(c.p1[k]), float(c.p2[k]))
        assert abs(float(np.max(np.abs(np.linalg.eigvals(M)))) - 1.0) < 1e-8, (c.p1[k], c.p2[k])
