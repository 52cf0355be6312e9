"""The semi-analytic integrator (method = 0, the default) against DOP853 (method = 1) and scipy."""

import numpy as np
import pytest

from gearfmu.analysis.runs.record import record
from gearfmu.fmi.fmu import GearFMU, Sampler
from gearfmu.reference import reference_orbit

T = 2 * np.pi
TIGHT = {"rtol": 1e-12, "atol": 1e-14}  # DOP853 as the cross-check: far tighter than its default

# Periodic cases (negative largest exponent) covering every term of eq. (27) and the clearance cases.
PERIODIC = {
    "paper": {},
    "harmonics and phase": {"s": 0.3, "s2": 0.1, "s3": 0.05, "phi_h": 0.7},
    "omega_h 0.7": {"omega_h": 0.7},
    "omega_h 1.6": {"omega_h": 1.6, "s": 0.2},
    "no backlash (b' = 0)": {"b": 0.0, "dT": 0.0},
    "no error excitation (F_h = 0)": {"F_h": 0.0},
    "hot, small b'": {"dT": 150.0, "s": 0.2},
    # F_h* ~ 3.336e-4 is the contact-loss (grazing) bifurcation of the paper's case:
    "grazing, no contact loss": {"F_h": 3.3e-4},  # stays 1.8e-6 above the surface
    # short excursions into free flight; below F_h ~ 7e-4 DOP853's sampled event detection misses some of
    # the shortest ones in the transient (test_double_crossing_inside_one_sub_interval has the sharp case)
    "grazing, short excursions": {"F_h": 8e-4},
}


def _both(gear: GearFMU, params: dict, transient: int = 200, n: int = 20):
    return [record(gear, {**params, **TIGHT, "method": m}, transient, n) for m in (0, 1)]


@pytest.mark.parametrize("name", list(PERIODIC))
def test_methods_agree_on_periodic_cases(gear, defaults, name):
    sa, dop = _both(gear, PERIODIC[name])
    assert not sa.unbounded and not dop.unbounded
    assert sa.exponents[0] < -1e-3, "a periodic case"
    assert np.max(np.abs(sa.points - dop.points)) < 1e-9
    assert np.max(np.abs(sa.exponents - dop.exponents)) < 1e-6
    xi = dict(defaults, **PERIODIC[name])["xi"]
    assert sa.exponents.sum() == pytest.approx(-2 * xi, abs=1e-10)  # trace of the Jacobian


def test_methods_agree_when_dT_changes_between_steps(gear):
    runs = []
    for m in (0, 1):
        gear.setup({**TIGHT, "method": m, "dT": 50.0})
        gear.advance_to(100 * T)
        gear.set({"dT": 80.0})  # b' shrinks between two doSteps
        pts = []
        for k in range(1, 41):
            gear.advance_to((100 + k) * T)
            if k == 20:
                gear.set({"dT": 30.0})
            pts.append(gear.get(["x", "v", "lyap_sum"]))
        runs.append(np.array(pts))
    assert np.max(np.abs(runs[0] - runs[1])) < 1e-9


def test_off_grid_communication_steps(gear):
    rng = np.random.default_rng(7)
    steps = rng.uniform(0.01, 1.3, 400)  # neither the sub-intervals nor the period divide these
    times = np.cumsum(steps)
    out = []
    for m in (0, 1):
        gear.setup({**TIGHT, "method": m, "s": 0.3})
        rows = []
        for t in times:
            gear.advance_to(t)
            rows.append(gear.get(["x", "v", "lyap_sum", "lyap_sum2"]))
        out.append(np.array(rows))
    assert np.max(np.abs(out[0][:, :2] - out[1][:, :2])) < 1e-9
    assert np.max(np.abs(out[0][:, 2:] - out[1][:, 2:])) < 1e-8
    # the semi-analytic path does not depend on where the communication points fall
    gear.setup({"s": 0.3})
    gear.advance_to(times[-1])
    assert np.max(np.abs(gear.get(["x", "v"]) - out[0][-1, :2])) < 1e-12


def test_double_crossing_inside_one_sub_interval(gear):
    """A 3e-6 deep, 0.016 long excursion out of contact, both end points of its sub-interval in contact."""
    gear.setup({"F_h": 3.4e-4})
    gear.advance_to(300 * T)
    x0, v0 = gear.get(["x", "v"])
    p = gear.model.resolve({"F_h": 3.4e-4, "x0": x0, "v0": v0})
    gear.setup(p)
    for k in range(1, 6):
        gear.advance_to(k * T)
    assert gear.get(["n_events"])[0] == 10  # leaves and re-enters contact once per period
    # scipy only sees a switching between step ends: with steps of 0.002 it cannot miss this one
    ref = reference_orbit(p, np.arange(6) * T, max_step=0.002)[-1]
    assert np.max(np.abs(gear.get(["x", "v"]) - ref)) < 1e-10


@pytest.mark.parametrize("case", [{}, {"s": 0.45, "b": 0.5, "dT": 0.0, "x0": 0.6, "v0": -0.5}],
                         ids=["paper", "two-flank impacts"])
def test_at_least_as_accurate_as_dop853_at_its_default_tolerance(gear, defaults, case):
    p = dict(defaults, **case)
    times = np.arange(51) * T
    ref = reference_orbit(p, times)  # rtol 1e-12
    errors = []
    for extra in ({"method": 0}, {"method": 1, "rtol": 1e-9}):
        gear.setup({**case, **extra})
        xs = [gear.get(["x"])[0]]
        for t in times[1:]:
            gear.advance_to(t)
            xs.append(gear.get(["x"])[0])
        errors.append(np.max(np.abs(np.array(xs) - ref[:, 0])))
    assert errors[0] <= errors[1], errors
    assert errors[0] < 1e-9


def test_save_restore_off_grid_continues_bit_identically(gear, fmu_file):
    gear.setup({"s": 0.75, "dT": 50.0, "x0": 0.3})
    gear.advance_to(40 * T + 0.123)  # inside a sub-interval
    blob = gear.save_state()

    def go(g):
        rows = []
        for _ in range(29):
            g.advance(0.37)
            rows.append(g.get(["x", "v", "lyap_sum", "lyap_sum2", "n_events"]))
        return np.array(rows)

    first = go(gear)
    with GearFMU(fmu_file, instance_name="other") as other:
        other.restore_state(blob)
        assert np.array_equal(go(other), first)
    gear.restore_state(blob)
    assert np.array_equal(go(gear), first)


def test_c_and_python_recording_loops_make_the_same_calls(gear):
    names = (["x", "v", "lyap_sum", "lyap_sum2"], ["contact"])
    native = Sampler(gear, *names)
    if not native.native:
        pytest.skip("the C recording loop could not be built")
    runs = []
    for sampler in (native, Sampler(gear, *names, native=False)):
        gear.setup({"s": 0.4})
        gear.advance_to(50 * T)
        real, ints, done = sampler(T, 30)
        runs.append((real, ints, done, gear.time))
    assert runs[0][2] == runs[1][2] == 30 and runs[0][3] == runs[1][3]
    assert np.array_equal(runs[0][0], runs[1][0]) and np.array_equal(runs[0][1], runs[1][1])


def test_sampler_reports_unbounded_motion_with_what_it_recorded(gear):
    from gearfmu.fmi.fmu import UnboundedMotion

    gear.setup({"s": 2.5, "x_max": 5.0})  # parametric instability: |x| grows without bound
    with pytest.raises(UnboundedMotion) as info:
        gear.sampler(["x", "v"])(T, 500)
    assert 0 < info.value.done < 500
    assert np.all(np.abs(info.value.real[: info.value.done, 0]) <= 5.0)


def test_too_long_a_period_names_the_limit_and_the_alternative(gear):
    from gearfmu.fmi.fmu import FMUError

    gear.setup({"omega_h": 0.01})  # refused before SpurGearMesh 2.5.0 (256 sub-intervals per period at most)
    gear.advance(10.0)
    with pytest.raises(FMUError, match=r"w = 1e-05 is too low.*lowest w it runs is .*method = 1"):
        gear.setup({"omega_h": 1e-5})  # a period of 6.3e5: beyond the tables' 65536 sub-intervals
    gear.setup({"omega_h": 1e-5, "method": 1})
    gear.advance(10.0)
    assert np.isfinite(gear.get(["x"])[0])


def test_a_grid_whose_series_do_not_converge_is_refined(gear, defaults):
    # the paper's gear at 80 N m and 3340 rpm: the rate bound gives 16 sub-intervals of rate 1.46 each, too long
    # for the degree-28 series with these harmonics (SpurGearMesh 2.1.0 refused it); 32 converge
    case = {"s": 0.29898, "s2": 0.10566, "s3": 0.034446, "F_m": 0.017961, "F_h": 0.1, "b": 1.0, "b_c": 1e-4,
            "omega_h": 0.35, "phi_h": 3.5878}
    p = dict(defaults, **case)
    times = np.arange(21) * 2 * np.pi / 0.35
    ref = reference_orbit(p, times)
    gear.setup(case)
    xs = [gear.get(["x"])[0]]
    for t in times[1:]:
        gear.advance_to(t)
        xs.append(gear.get(["x"])[0])
    assert np.max(np.abs(np.array(xs) - ref[:, 0])) < 1e-9


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_a_start_on_a_contact_surface_at_rest_is_integrated(side):
    """x0 = +-b' with v0 = 0: the switching function has a double zero at the start (found by the Model Exchange
    grazing test; the semi-analytic integrator chattered there before SpurGearMesh 2.3.0). Against the scipy
    reference with a short maximum step."""
    with GearFMU() as g:
        g.setup()
        b = g.get(["b_eff"])[0]
        params = {**g.start_values(), "x0": side * b, "v0": 0.0}
        g.setup({"x0": side * b, "v0": 0.0})
        g.advance(4 * np.pi)
        end = g.get(["x", "v"])
    ref = reference_orbit(params, np.array([0.0, 4 * np.pi]), rtol=1e-13, atol=1e-14, max_step=0.01)[-1]
    np.testing.assert_allclose(end, ref, rtol=0, atol=1e-11)
