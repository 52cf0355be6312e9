"""The grazing scaling laws measured on the FMU: |mu - mu_smooth| ~ delta^(1/2), |z* - z*_smooth| ~ delta^(3/2).

Two different grazings of the period-1 orbit: the loss of drive-flank contact in omega_h (s = 0.1, dT = 50 K)
and the first back-flank contact in dT (s = 0.1). The semi-analytic integrator resolves every excursion; DOP853
(method = 1), which checks for a contact switch at its step ends, steps over the short ones at small delta.
"""

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.orbits.grazing import grazing_scaling
from gearfmu.analysis.orbits.periodic import ContinuationOptions

TIGHT = ContinuationOptions(tol=1e-12)


@pytest.fixture(scope="module")
def grazings():
    w = gearfmu.continuation("omega_h", 1.2, 1.6, {"s": 0.1, "dT": 50.0}, options=TIGHT)
    t = gearfmu.continuation("dT", 200.0, 240.0, {"s": 0.1}, options=TIGHT)
    return {"loss of contact": next(f for f in w.bifurcations if f.test == "grazing free"),
            "back flank": next(f for f in t.bifurcations if f.test == "grazing back")}


@pytest.mark.parametrize("which", ["loss of contact", "back flank"])
def test_the_multipliers_move_like_the_square_root_and_the_orbit_like_the_three_halves_power(grazings, which):
    r = grazing_scaling(grazings[which])
    assert abs(r.multiplier_exponent - 0.5) <= 0.02, r.multiplier_exponent
    assert abs(r.state_exponent - 1.5) <= 0.02, r.state_exponent
    assert r.multiplier_coefficient > 0 and r.state_coefficient > 0
    assert r.delta.min() == pytest.approx(1e-8) and r.delta.max() == pytest.approx(1e-4)
    # on the other side the orbit is the smooth one: its differences are rounding, far below the crossing side's
    assert np.all(r.smooth_side[:, 1] < 1e-12)
    assert np.all(r.smooth_side[:, 0] < 1e-3 * r.multiplier_change)
    # the grazing value is located to rounding: the orbit there touches the surface
    assert abs(r.value - grazings[which].value) < 1e-9 * max(1.0, abs(r.value))


def test_dop853_steps_over_the_short_excursions(grazings):
    r = grazing_scaling(grazings["loss of contact"], {"method": 1, "rtol": 1e-12})
    small = r.delta <= 1e-6
    assert np.all(r.multiplier_change[small] < 1e-12) and np.all(r.state_change[small] < 1e-12)
    assert abs(r.multiplier_exponent - 0.5) > 0.5  # no square root law to be seen


def test_only_a_grazing_has_a_grazing_scaling():
    br = gearfmu.continuation("F_h", 0.05, 0.25, {"s": 0.1, "dT": 50.0})
    pd = next(f for f in br.bifurcations if f.kind == "period-doubling")
    with pytest.raises(ValueError, match="needs a grazing"):
        grazing_scaling(pd)
