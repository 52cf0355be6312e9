"""SpurGearMesh's per-doStep outputs for orbit analysis: the state-transition matrix and the extremes of x."""

import numpy as np
import pytest

T = 2 * np.pi
STM = ["stm_xx", "stm_xv", "stm_vx", "stm_vv"]
CASES = {"paper, s = 0.3": {"s": 0.3},
         "two-flank impacts": {"s": 0.45, "b": 0.5, "dT": 0.0, "x0": 0.6, "v0": -0.5},
         "no backlash": {"b": 0.0, "dT": 0.0, "s": 0.2}}
METHODS = {"semi-analytic": {"method": 0}, "DOP853": {"method": 1, "rtol": 1e-12, "atol": 1e-14}}


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("case", list(CASES))
def test_stm_determinant_is_exp_minus_2_xi_h(gear, defaults, method, case):
    gear.setup({**CASES[case], **METHODS[method]})
    rng = np.random.default_rng(3)
    for h in rng.uniform(0.05, 9.0, 40):  # on and off the sub-interval grid
        gear.advance(h)
        M = gear.get(STM).reshape(2, 2)
        assert np.linalg.det(M) == pytest.approx(np.exp(-2 * defaults["xi"] * h), rel=1e-10)


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("case", list(CASES))
def test_stm_is_the_derivative_of_the_flow(gear, method, case):
    base = {**CASES[case], **METHODS[method]}
    gear.setup(base)
    gear.advance_to(37 * T + 0.3)
    z, t0 = gear.get(["x", "v"]), gear.time
    gear.advance(2.7)
    M = gear.get(STM).reshape(2, 2)

    def flow(z0):
        gear.setup({**base, "x0": float(z0[0]), "v0": float(z0[1])}, start_time=t0)
        gear.advance(2.7)
        return gear.get(["x", "v"])

    eps = 1e-6
    fd = np.column_stack([(flow(z + eps * e) - flow(z - eps * e)) / (2 * eps) for e in np.eye(2)])
    assert np.max(np.abs(M - fd)) < 1e-7


def test_stm_is_the_identity_over_a_step_into_nothing(gear):
    gear.setup({})
    assert gear.get(STM).tolist() == [1.0, 0.0, 0.0, 1.0]  # before the first doStep


@pytest.mark.parametrize("method", list(METHODS))
@pytest.mark.parametrize("case", list(CASES))
def test_extremes_bound_a_dense_trace_and_are_reached(gear, method, case):
    base = {**CASES[case], **METHODS[method]}
    gear.setup(base)
    gear.advance_to(50 * T)
    start = gear.get(["x"])[0]
    gear.advance(T)
    lo, hi = gear.get(["x_lo", "x_hi"])
    gear.setup(base)
    gear.advance_to(50 * T)
    xs = [start]
    for k in range(1, 4001):
        gear.advance_to(50 * T + k * T / 4000)
        xs.append(gear.get(["x"])[0])
    xs = np.array(xs)
    assert lo <= xs.min() + 1e-12 and hi >= xs.max() - 1e-12  # nothing outside [lo, hi]
    # and the located turning points are the true extremes (a 4000-point trace is ~1e-6 off at a turn)
    assert xs.min() - lo < 1e-5 and hi - xs.max() < 1e-5


def test_methods_agree_on_the_extremes(gear):
    out = []
    for method in METHODS.values():
        gear.setup({**CASES["two-flank impacts"], **method})
        gear.advance_to(20 * T)
        gear.advance(T)
        out.append(gear.get(["x_lo", "x_hi"]))
    assert np.max(np.abs(out[0] - out[1])) < 1e-9


@pytest.mark.parametrize("method", list(METHODS))
def test_a_long_chaotic_step_keeps_its_stm_finite(gear, method):
    """e^(lambda t) on a chaotic orbit over 4000 periods leaves the double range; the FMU must not fail."""
    gear.setup({"s": 0.6, "dT": 20.0, **METHODS[method]})  # chaotic (Fig. 7's point)
    gear.advance(4000 * T)
    assert np.all(np.isfinite(gear.get(STM)))
    gear.advance(T)
    M = gear.get(STM).reshape(2, 2)
    assert np.linalg.det(M) == pytest.approx(np.exp(-0.1 * T), rel=1e-9)
