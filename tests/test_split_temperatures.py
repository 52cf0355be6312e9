"""Eq. 6 generalised: pinion, wheel and housing each with their own temperature rise and expansion coefficient
(SpurGearMesh 2.4.0, SpurGearPair 1.6.0, SpurGearMeshCoupling 1.4.0)."""

from __future__ import annotations

import pytest

from gearfmu import GearFMU, fmu_path

MODELS = ["SpurGearMesh", "SpurGearPair", "SpurGearMeshCoupling"]
SPLIT = {"split_temperatures": 1}


def _backlash(model: str, params: dict) -> tuple[float, float]:
    with GearFMU(fmu_path(model)) as g:
        g.setup(params)
        delta_b, b_eff = g.get(["delta_b", "b_eff"])
        return float(delta_b), float(b_eff)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("rise", [0.0, 40.0, 80.0, 123.456])
def test_equal_gears_and_a_rigid_housing_are_eq_6_bit_for_bit(model, rise):
    eq6 = _backlash(model, {"dT": rise, "gamma": 1.7e-5})
    split = _backlash(model, {**SPLIT, "dT": rise, "gamma": 1.7e-5, "dT_2": rise, "gamma_2": 1.7e-5, "dT_h": 60.0,
                              "gamma_h": 0.0})
    assert split == eq6  # exactly: the generalisation repeats eq. 6's operations in this case


@pytest.mark.parametrize("model", MODELS)
def test_an_aluminium_housing_gains_backlash_as_it_warms(model):
    steel = {**SPLIT, "dT": 40.0, "dT_2": 40.0, "gamma_h": 1.2e-5}
    aluminium = {**steel, "gamma_h": 2.3e-5}
    cold_housing = _backlash(model, {**aluminium, "dT_h": 0.0})
    warm = [_backlash(model, {**aluminium, "dT_h": t}) for t in (20.0, 40.0)]
    assert warm[0][1] > cold_housing[1] and warm[1][1] > warm[0][1]  # b' grows with the housing's temperature
    assert _backlash(model, {**aluminium, "dT_h": 40.0})[0] < 0.0  # more than the gears took: backlash gained
    assert _backlash(model, {**steel, "dT_h": 40.0})[0] > 0.0  # steel in steel: the teeth still thicken


@pytest.mark.parametrize("model", MODELS)
def test_a_hotter_wheel_closes_more_backlash(model):
    base = {**SPLIT, "dT": 40.0, "dT_h": 0.0}
    assert _backlash(model, {**base, "dT_2": 60.0})[1] < _backlash(model, {**base, "dT_2": 40.0})[1]


def test_the_split_values_follow_the_formula():
    """Delta_b1 = m pi [e1 (1 + e1) + e2 (1 + e2)] / 2 + m [e1 z1 + e2 z2 - e_h (z1 + z2)] sin(alpha) / 2."""
    import math

    p = {**SPLIT, "dT": 30.0, "gamma": 1.1e-5, "dT_2": 50.0, "gamma_2": 1.3e-5, "dT_h": 20.0, "gamma_h": 2.3e-5,
         "module": 0.004, "z1": 23, "z2": 67}
    e1, e2, eh = 30.0 * 1.1e-5, 50.0 * 1.3e-5, 20.0 * 2.3e-5
    m, a = 0.004, 0.3490658503988659
    expected = m * math.pi * (e1 * (1 + e1) + e2 * (1 + e2)) / 2 + m * (e1 * 23 + e2 * 67 - eh * 90) * math.sin(a) / 2
    assert _backlash("SpurGearMesh", p)[0] == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("model", MODELS)
def test_interference_names_all_three_temperatures(model):
    from gearfmu.fmi.fmu import FMUError

    with GearFMU(fmu_path(model)) as g, pytest.raises(FMUError, match=r"dT_2 = 900 K \(wheel\), dT_h = 0 K"):
        g.setup({**SPLIT, "dT": 0.0, "dT_2": 900.0, "dT_h": 0.0})


def test_the_coupling_extrapolates_the_wheel_and_housing_temperatures_over_a_step():
    """Like dT, dT_2 and dT_h follow their input derivatives over a doStep (FMI 2.0 canInterpolateInputs)."""
    base = {**SPLIT, "dT": 40.0, "dT_2": 40.0, "dT_h": 10.0, "gamma_h": 2.3e-5}
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(base)
        g.set_derivatives({"dT_2": 100.0, "dT_h": 50.0})
        g.advance(0.1)
        moved = float(g.get(["b_eff"])[0])
    assert moved == pytest.approx(_backlash("SpurGearMeshCoupling", {**base, "dT_2": 50.0, "dT_h": 15.0})[1],
                                  rel=1e-12)
