"""Lyapunov outputs lyap_sum / lyap_sum2 against analytic facts."""

import numpy as np
import pytest

PERIOD = 2 * np.pi


def exponents(gear, params, t1, t2):
    gear.setup(params)
    gear.advance_to(t1)
    a = gear.get(["lyap_sum", "lyap_sum2"])
    gear.advance_to(t2)
    b = gear.get(["lyap_sum", "lyap_sum2"])
    return (b - a) / (t2 - t1)


@pytest.mark.parametrize(
    "params",
    [
        {},
        {"s": 0.75},
        {"s": 0.6, "dT": 80.0},
        {"xi": 0.01},
        {"xi": 0.18, "s": 0.3, "dT": 150.0},
        {"s": 0.45, "dT": 0.0, "x0": 0.6, "v0": -0.5, "phi_h": 1.0, "s2": 0.05, "s3": 0.02},
    ],
)
def test_exponents_sum_to_trace_of_jacobian(gear, defaults, params):
    xi = params.get("xi", defaults["xi"])
    lam = exponents(gear, params, 50 * PERIOD, 150 * PERIOD)
    assert lam.sum() == pytest.approx(-2 * xi, abs=1e-6)


@pytest.mark.parametrize("xi", [0.01, 0.05, 0.2])
def test_linear_oscillator_lle_is_minus_xi(gear, xi):
    lam = exponents(gear, {"b": 0.0, "dT": 0.0, "s": 0.0, "xi": xi}, 200.0, 2200.0)
    assert lam[0] == pytest.approx(-xi, abs=1e-4)


def test_damped_mathieu_lle(gear):
    lam = exponents(gear, {"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.1, "F_h": 0.0}, 200.0, 2200.0)
    assert lam[0] == pytest.approx(-0.025015, abs=1e-4)


def test_lyap_sum_starts_at_zero_and_is_continuous_across_doSteps(gear):
    gear.setup({"s": 0.3})
    assert gear.get(["lyap_sum", "lyap_sum2"]).tolist() == [0.0, 0.0]
    gear.advance_to(100 * PERIOD)
    one = gear.get(["lyap_sum"])[0]
    gear.setup({"s": 0.3})
    for k in range(1, 101):
        gear.advance_to(k * PERIOD)
    many = gear.get(["lyap_sum"])[0]
    # the same integral whatever the communication grid (within tolerance)
    assert many == pytest.approx(one, abs=1e-6)
