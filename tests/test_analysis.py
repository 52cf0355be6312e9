"""Classification, period detection and spectra on real FMU runs."""

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.labels.motion import detect_period, label


def test_linear_case_is_period_one_with_lle_minus_xi(fmu_file):
    m = gearfmu.classify({"b": 0.0, "dT": 0.0, "s": 0.0})
    assert (m.motion, m.period) == ("periodic", 1)
    assert m.lambda_max == pytest.approx(-0.05, abs=1e-3)
    assert m.lambda_max + m.lambda_2 == pytest.approx(-0.1, abs=1e-6)


def test_damped_mathieu_inside_first_tongue_is_unbounded():
    m = gearfmu.classify({"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.3, "F_h": 0.0, "F_m": 0.0})
    assert m.motion == "unbounded" and m.period is None


def test_damped_mathieu_outside_the_tongue_decays():
    # s < 4 xi: the zero solution is stable
    m = gearfmu.classify({"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.1, "F_h": 0.0, "F_m": 0.0, "x0": 0.1})
    assert m.motion == "periodic" and m.lambda_max < 0


def test_chaotic_point_is_labelled_chaotic():
    m = gearfmu.classify({"s": 0.6, "dT": 20.0})
    assert m.motion == "chaotic" and m.lambda_max > 0.005 and m.period is None


def test_identity_over_a_40_value_sweep():
    res = gearfmu.sweep("s", np.linspace(0.0, 0.8, 40), {"dT": 50.0}, jobs=1)
    assert np.all(np.abs(res.lambda_max + res.lambda_2 + 2 * 0.05) < 1e-6)
    periodic = res.motion == "periodic"
    assert periodic.any()
    lam = res.lambda_max[periodic]
    assert np.all(lam >= -0.05 - 1e-3) and np.all(lam < 0)


def test_detect_period_on_synthetic_orbits():
    rng = np.random.default_rng(1)
    base = rng.normal(size=(5, 2))
    for n in (1, 2, 3, 5):
        pts = np.tile(base[:n], (40, 1))[:100]
        assert detect_period(pts) == n
    assert detect_period(rng.normal(size=(100, 2))) is None
    # below the tolerance, scaled to the attractor size
    pts = np.tile(base[:2], (50, 1)) + 1e-9 * rng.normal(size=(100, 2))
    assert detect_period(pts) == 2


def test_label_rules():
    rng = np.random.default_rng(2)
    cloud = rng.normal(size=(64, 2))
    assert label(cloud, 0.05) == ("chaotic", None)
    assert label(cloud, 0.0) == ("quasi-periodic", None)
    assert label(cloud, -0.04) == ("periodic", None)
    assert label(np.zeros((64, 2)), -0.05) == ("periodic", 1)
    assert label(cloud, 0.1, unbounded=True) == ("unbounded", None)


def test_poincare_samples_once_per_forcing_period():
    pts = gearfmu.poincare({"s": 0.1}, transient=200, record=16)
    assert pts.shape == (16, 2)
    assert np.ptp(pts[:, 0]) < 1e-8  # period-1: one point


def test_spectrum_of_forced_linear_oscillator_peaks_at_mesh_frequency():
    res = gearfmu.simulate({"b": 0.0, "dT": 0.0, "s": 0.0, "omega_h": 0.7}, t_start=300 * 2 * np.pi / 0.7,
                           t_end=364 * 2 * np.pi / 0.7, dt=2 * np.pi / 0.7 / 32)
    freq, amp = gearfmu.spectrum(res)
    k = int(np.argmax(amp[1:])) + 1
    assert freq[k] == pytest.approx(1.0, abs=1e-9)
    # steady-state amplitude of x'' + 2 xi x' + x = F_h w^2 sin(w t)
    w, xi, fh = 0.7, 0.05, 0.05
    assert amp[k] == pytest.approx(fh * w**2 / np.hypot(1 - w**2, 2 * xi * w), rel=2e-3)


def test_simulate_returns_plain_arrays():
    res = gearfmu.simulate({"s": 0.2}, t_end=20.0, dt=0.5)
    assert res.t.shape == res.x.shape == res.v.shape == res.contact.shape == (41,)
    assert res.params["s"] == 0.2 and 0 < res.b_eff < 0.5
    with pytest.raises(KeyError, match="omega_h"):
        gearfmu.simulate({"omega": 1.0})


def test_the_readme_classify_example_prints_what_it_says():
    """README, "Python": the exponent written beside the classify example is what it prints."""
    import re
    from pathlib import Path

    import gearfmu

    text = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    said = re.search(r'gearfmu\.classify\(\{"s": 0\.6, "dT": 20\.0\}\).*\nprint\(m\)\s+# (.+)\.\.\.\)', text)
    assert said, "the README's classify example moved"
    assert str(gearfmu.classify({"s": 0.6, "dT": 20.0})).startswith(said.group(1))
