"""SpurGearMesh against an independent scipy reference."""

import numpy as np
import pytest

from gearfmu.reference import effective_half_backlash, reference_orbit

CASES = {
    "defaults": {},
    "two-flank impacts": {"s": 0.45, "b": 0.5, "dT": 0.0, "x0": 0.6, "v0": -0.5},
}


@pytest.mark.parametrize("name", list(CASES))
def test_fmu_matches_scipy_reference_over_50_periods(gear, defaults, name):
    p = dict(defaults, **CASES[name], rtol=1e-10)
    gear.setup(p)
    period = 2 * np.pi / p["omega_h"]
    times = np.arange(51) * period
    xs = [gear.get(["x"])[0]]
    for t in times[1:]:
        gear.advance_to(t)
        xs.append(gear.get(["x"])[0])
    ref = reference_orbit(p, times)
    assert np.max(np.abs(np.array(xs) - ref[:, 0])) < 1e-7
    assert gear.get(["n_events"])[0] > 10, "the orbit should switch contact"


def test_two_flank_case_touches_both_flanks(gear, defaults):
    p = dict(defaults, **CASES["two-flank impacts"])
    gear.setup(p)
    seen = set()
    for k in range(1, 2001):
        gear.advance_to(k * 2 * np.pi / 40)
        seen.add(int(gear.get(["contact"])[0]))
    assert seen == {-1, 0, 1}


def test_effective_backlash_output_is_eq6(gear, defaults):
    for dT in (0.0, 20.0, 50.0, 200.0):
        gear.setup({"dT": dT})
        b_eff, delta_b = gear.get(["b_eff", "delta_b"])
        p = dict(defaults, dT=dT)
        assert b_eff == pytest.approx(effective_half_backlash(p), rel=1e-14, abs=1e-15)
        assert delta_b == pytest.approx((p["b"] - b_eff) * 2 * p["b_c"], rel=1e-12, abs=1e-15)


def test_mesh_force_and_contact_outputs(gear, defaults):
    gear.setup({"x0": 0.9, "v0": 0.0, "dT": 0.0})
    x, b_eff, force, contact = gear.get(["x", "b_eff", "mesh_force", "contact"])
    assert contact == 1
    assert force == pytest.approx((1 + defaults["s"]) * (x - b_eff))
    gear.setup({"x0": -0.9, "dT": 0.0})
    assert gear.get(["contact"])[0] == -1
    gear.setup({"x0": 0.1, "dT": 0.0})
    assert gear.get(["contact", "mesh_force"]).tolist() == [0.0, 0.0]


def test_input_dT_may_change_between_steps(gear, defaults):
    gear.setup({"dT": 20.0})
    b20 = gear.get(["b_eff"])[0]
    gear.advance(1.0)
    gear.set({"dT": 150.0})
    b150 = gear.get(["b_eff"])[0]
    assert b150 < b20
    gear.advance(1.0)
    assert gear.get(["b_eff"])[0] == b150
