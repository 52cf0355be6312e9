"""Invalid values and out-of-sequence calls: fmi2Error with a clear message, nothing lost."""

import math

import numpy as np
import pytest

from gearfmu.fmi.fmu import FMUError, GearFMU

PERIOD = 2 * np.pi

INVALID = [
    ("xi", -0.01),
    ("omega_h", 0.0),
    ("omega_h", -1.0),
    ("b", -0.1),
    ("b_c", 0.0),
    ("module", 0.0),
    ("module", -5.0),
    ("rtol", 0.0),
    ("rtol", -1e-9),
    ("z1", 0),
    ("z2", -3),
]


@pytest.mark.parametrize(("name", "value"), INVALID)
def test_invalid_parameter_is_rejected_naming_variable_and_value(gear, name, value):
    with pytest.raises(FMUError) as info:
        gear.setup({name: value})
    text = str(info.value)
    assert f"{name} = {value:g}" in text
    assert "fmi2Error" in text


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name", ["s", "xi", "F_m", "F_h", "phi_h", "x0", "v0", "dT", "gamma", "atol"])
def test_non_finite_values_are_rejected_everywhere(gear, name, value):
    with pytest.raises(FMUError) as info:
        gear.setup({name: value})
    assert name in str(info.value) and ("nan" in str(info.value) or "inf" in str(info.value))


def test_thermal_interference_at_initialization(gear):
    with pytest.raises(FMUError) as info:
        gear.setup({"dT": 400.0})
    text = str(info.value)
    assert "closed the backlash" in text and "b_eff = " in text and "dT = 400" in text


def test_thermal_interference_in_step_mode_keeps_the_old_value(gear):
    gear.setup({"dT": 50.0})
    gear.advance(PERIOD)
    before = gear.get(["b_eff", "x"])
    with pytest.raises(FMUError) as info:
        gear.set({"dT": 400.0})
    assert "closed the backlash" in str(info.value) and "not applied" in str(info.value)
    assert np.array_equal(gear.get(["b_eff", "x"]), before)
    gear.advance(PERIOD)  # continues normally


def test_zero_effective_backlash_is_valid(gear):
    gear.setup({"b": 0.0, "dT": 0.0, "x0": 0.2})
    assert gear.get(["b_eff"])[0] == 0.0
    gear.advance(10 * PERIOD)
    assert np.isfinite(gear.get(["x"])[0])


@pytest.mark.parametrize("h", [0.0, -1.0, math.nan, math.inf])
def test_doStep_with_bad_step_size(gear, h):
    gear.setup({})
    with pytest.raises(FMUError) as info:
        gear.advance(h)
    assert "communicationStepSize" in str(info.value)
    assert np.array_equal(gear.get(["x", "v"]), [0.0, 0.0])  # nothing was lost: the values read as before ...
    with pytest.raises(FMUError, match="not allowed in state 'error'"):  # ... in the standard's error state
        gear.advance(PERIOD)
    gear.setup({})  # from which a reset recovers
    gear.advance(PERIOD)


def test_doStep_communication_point_must_match(gear):
    gear.setup({})
    gear.advance(1.0)
    blob = gear.save_state()
    gear.time = 1.5  # the master lost track
    with pytest.raises(FMUError) as info:
        gear.advance(1.0)
    assert "does not match the FMU time" in str(info.value)
    gear.restore_state(blob)  # restoring a state taken before recovers from the error state
    assert gear.time == 1.0
    gear.advance(1.0)


def test_doStep_before_initialization(fmu_file):
    with GearFMU(fmu_file) as g:
        with pytest.raises(FMUError) as info:
            g.advance(1.0)
        assert "not allowed in state 'instantiated'" in str(info.value)


def test_fixed_parameter_cannot_be_set_after_initialization(gear):
    gear.setup({})
    with pytest.raises(FMUError) as info:
        gear.set({"s": 0.2})
    assert "fixed parameter" in str(info.value)
    with pytest.raises(FMUError) as info:
        gear.set({"x": 0.2})
    assert "not a parameter or an input" in str(info.value)


def test_rejected_calls_lose_nothing(gear, fmu_file):
    """A run with rejected calls sprinkled in equals a clean run bit for bit."""
    with GearFMU(fmu_file) as clean:
        clean.setup({"s": 0.5, "dT": 60.0})
        for k in range(1, 21):
            clean.advance_to(k * PERIOD)
        expected = clean.get(["x", "v", "lyap_sum"])
    gear.setup({"s": 0.5, "dT": 60.0})
    for k in range(1, 21):
        for bad in ({"dT": math.nan}, {"dT": 1e4}, {"xi": 0.3}):
            with pytest.raises(FMUError):
                gear.set(bad)
        blob = gear.save_state()
        with pytest.raises(FMUError):
            gear.advance(-1.0)
        gear.restore_state(blob)  # the refused step left the instance in the error state
        gear.advance_to(k * PERIOD)
    assert np.array_equal(gear.get(["x", "v", "lyap_sum"]), expected)


def test_unknown_variable_name_gives_a_hint(gear):
    with pytest.raises(KeyError) as info:
        gear.setup({"omega": 1.0})
    assert "omega_h" in str(info.value)


def test_unbounded_motion_is_discarded(gear):
    from gearfmu.fmi.fmu import UnboundedMotion

    # damped Mathieu equation inside its first instability tongue
    gear.setup({"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.5, "F_h": 0.0, "F_m": 0.0, "x0": 0.01,
                "x_max": 100.0})
    with pytest.raises(UnboundedMotion) as info:
        gear.advance(5000.0)
    assert "unbounded" in str(info.value)
    assert gear.terminated()
    assert 0 < gear.time < 5000.0
    with pytest.raises(FMUError, match="not allowed in state 'step failed'"):  # FMI 2.0 stepFailed
        gear.advance(1.0)


def test_messages_reach_the_instance_that_logged_them(fmu_file):
    with GearFMU(fmu_file, instance_name="a") as a, GearFMU(fmu_file, instance_name="b") as b:
        with pytest.raises(FMUError, match="xi = -1"):
            a.setup({"xi": -1.0})
        with pytest.raises(FMUError, match="b = -2"):
            b.setup({"b": -2.0})
        assert not any("b = -2" in m for m in a.messages)
        assert not any("xi = -1" in m for m in b.messages)


def test_communication_time_never_drifts_from_the_master(gear):
    """1e5 doSteps of one forcing period at master times t0 + n*h: every one accepted, no drift."""
    gear.setup({})
    h = 2 * np.pi
    do_step, comp = gear._doStep, gear._component
    for n in range(100_000):
        assert do_step(comp, n * h, h, 1) == 0
    master = 100_000 * h
    fmu = gear.fmu_time()
    assert abs(fmu - master) <= 2 * np.spacing(master)  # cp + h vs n*h: at most rounding
    # and the FMU takes the master's next point as it is
    assert do_step(comp, master, h, 1) == 0
    assert gear.fmu_time() == master + h


def test_overflowing_step_is_refused_and_the_instance_stays_usable(gear):
    gear.setup({}, start_time=1e308)
    comp, do_step = gear._component, gear._doStep
    before = gear.get(["x", "v", "b_eff"])
    assert do_step(comp, 1e308, 1e308, 1) == 3  # t_end = +inf
    assert any("overflows" in m for m in gear.messages)
    assert np.array_equal(gear.get(["x", "v", "b_eff"]), before)  # nothing changed, in the error state
    gear.setup({}, start_time=1e308)  # a reset recovers
    gear.set({"dT": 60.0})


def test_communication_point_tolerance_does_not_grow_with_the_step(gear):
    gear.setup({})
    comp, do_step = gear._component, gear._doStep
    assert do_step(comp, 0.2, 1e12, 1) == 3  # 0.2 is not the FMU's time 0, however long the step
    assert any("does not match" in m for m in gear.messages)
    gear.setup({})
    assert do_step(comp, 0.0, 1.0, 1) == 0


@pytest.mark.parametrize("model", ["SpurGearMesh", "SpurGearPair"])
def test_zero_absolute_tolerance_is_refused_at_set_time(model):
    from gearfmu.fmi.fmu import FMUError, GearFMU

    with GearFMU(model=model) as g, pytest.raises(FMUError, match="atol = 0 is invalid"):
        g.setup({"atol": 0.0, "method": 1} if model == "SpurGearMesh" else {"atol": 0.0})


@pytest.mark.parametrize("method", [0, 1])
@pytest.mark.parametrize("b", [1e-12, 1e-9])
def test_tiny_backlash_runs(gear, method, b):
    gear.setup({"b": b, "dT": 0.0, "s": 0.3, "method": method})
    gear.advance(200 * 2 * np.pi)
    assert np.isfinite(gear.get(["x"])[0]) and gear.get(["n_events"])[0] > 100


def test_a_sweep_up_to_the_interference_limit_runs(fmu_file):
    import gearfmu

    lo, hi = 200.0, 300.0  # b' > 0 at lo, thermal interference at hi
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        try:
            ok = gearfmu.simulate({"dT": mid}, t_end=1e-3).b_eff >= 0
        except RuntimeError:
            ok = False
        lo, hi = (mid, hi) if ok else (lo, mid)
    values = lo - np.array([1e-2, 1e-5, 1e-8, 0.0])  # b' down to ~1e-13
    res = gearfmu.sweep("dT", values, transient=100, record=16, jobs=1, fmu=fmu_file, progress=False)
    assert not np.any(res.motion == "unbounded") and np.all(np.isfinite(res.lambda_max))


def test_an_input_that_overflows_an_output_is_refused():
    from gearfmu.fmi.fmu import FMUError, GearFMU

    with GearFMU(model="DriveTorques") as g:
        g.setup({})
        g.advance(0.1)
        with pytest.raises(FMUError, match="tau_2 would be inf"):
            g.set({"w_2": 1e300})  # tau_2 = c_load w_2 |w_2| overflows
        g.set({"w_2": 10.0})  # the instance is still usable
        g.advance(0.1)
        assert np.all(np.isfinite(g.get(["tau_1", "tau_2"])))


def test_a_step_that_overflows_an_output_is_not_taken():
    from gearfmu.fmi.fmu import FMUError, GearFMU

    with GearFMU(model="GearThermal") as g:
        g.setup({"hA": 1e-300, "C_th": 1.0})  # the rate (P_loss - hA dT) / C_th stays finite, dT_inf does not
        g.set({"P_loss": 1e300})
        before, blob = g.get(["dT"]), g.save_state()
        with pytest.raises(FMUError, match="is not finite"):
            g.advance(1.0)
        assert np.array_equal(g.get(["dT"]), before)  # rolled back (read in the error state)
        g.restore_state(blob)  # recovered by restoring a state
        g.set({"P_loss": 10.0})
        g.advance(1.0)
        assert np.isfinite(g.get(["dT"])[0])


def test_parameters_that_overflow_an_output_are_refused_at_initialization():
    """Found by the fuzzer: hA dT_0 = inf was an fmi2OK initialization whose own FMU state
    could not be restored (a non-finite output in the blob). Refused now, and the instance is reusable."""
    from gearfmu.fmi.fmu import FMUError, GearFMU

    with GearFMU(model="GearThermal") as g:
        with pytest.raises(FMUError, match="output Q_out would be inf"):
            g.setup({"hA": 1e300, "dT_0": 1e300})
        g.setup({"hA": 5.0, "dT_0": 1.0})
        g.restore_state(g.save_state())
        g.advance(1.0)
