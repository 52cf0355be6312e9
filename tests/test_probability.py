"""Probabilities under uncertain inputs: distributions, tolerances, the exact boundary method against sampling.

The case: the period-1 orbit at s = 0.1, dT = 50 K, omega_h = 1.3 loses drive-flank contact (rattles) above
F_h* ~ 0.0412 and is stable over F_h in [0.02, 0.06]: with F_h uniform there, P(rattle) = (0.06 - F_h*) / 0.04
exactly.
"""

import json
import math

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.probability.estimate import event_of, probability
from gearfmu.analysis.probability.maps import probability_map
from gearfmu.analysis.probability.uncertainty import Distribution, parse_distribution
from gearfmu.cli import main
from gearfmu.stiffness import single_pitch_tolerance

P = {"s": 0.1, "dT": 50.0, "omega_h": 1.3}
U = {"F_h": "uniform:0.02:0.06"}
QUICK = {"transient": 100, "record": 32, "progress": False}


@pytest.fixture(scope="module")
def exact():
    br = gearfmu.continuation("F_h", 0.02, 0.06, P, options=gearfmu.ContinuationOptions(tol=1e-12))
    (f,) = [f for f in br.bifurcations if f.test == "grazing free"]
    return (0.06 - f.value) / 0.04


def test_distributions_parse_sample_and_refuse():
    d = parse_distribution("normal:50:5:40:60")
    assert d.family == "normal" and d.support() == pytest.approx((40.0, 60.0))
    assert float(d.cdf(50.0)) == pytest.approx(0.5)
    assert parse_distribution("triangular:0:1:4").mean() == pytest.approx(5 / 3)
    u = np.linspace(0.05, 0.95, 7)
    assert np.allclose(parse_distribution("uniform:2:4").ppf(u), 2 + 2 * u)
    assert str(Distribution.normal(1.0, 0.5)) == "normal:1:0.5"
    for text, words in [("gauss:1", "unknown distribution"), ("normal:1:0", "standard deviation"),
                        ("normal:1:-2", "standard deviation"), ("uniform:2:1", "below HI"),
                        ("uniform:1", "takes"), ("triangular:0:5:4", "MODE"), ("uniform:a:b", "numbers")]:
        with pytest.raises(ValueError, match=words):
            parse_distribution(text)


def test_iso_1328_single_pitch_tolerance_both_editions():
    # 2013: (0.001 d + 0.4 m + 5) sqrt(2)^(A-5); 1995: (0.3 (m + 0.4 sqrt d) + 4) 2^((Q-5)/2), in um
    assert single_pitch_tolerance(0.005, 0.1, 5) == pytest.approx(7.1e-6)
    assert single_pitch_tolerance(0.005, 0.1, 7) == pytest.approx(14.2e-6)
    assert single_pitch_tolerance(0.005, 0.1, 5, edition=1995) == pytest.approx(6.7e-6)
    assert single_pitch_tolerance(0.005, 0.1, 6) != pytest.approx(single_pitch_tolerance(0.005, 0.1, 6, 1995))
    for args, words in [((0.005, 0.1, 12), "grade"), ((0.005, 0.1, 6, 2007), "edition"), ((0.0, 0.1, 6), "> 0")]:
        with pytest.raises(ValueError, match=words):
            single_pitch_tolerance(*args)


def test_a_gears_tolerances_are_distributions_of_its_parameters():
    gp = gearfmu.gear_parameters(gearfmu.GearPair(), 0.0015, 0.025, 130.0, 80.0, 1e-4, 1e-5, backlash=2e-4)
    t = gp.tolerances(grade=6, backlash=(2e-4, 3e-5), dT=(40.0, 60.0))
    f_pt = single_pitch_tolerance(0.005, 0.1, 6)
    assert t["F_h"].args == pytest.approx((0.0, f_pt / 1e-4))
    assert t["b"].args == pytest.approx((0.85, 1.15))
    assert t["dT"].args == (40.0, 60.0)


def test_the_boundary_method_is_exact_and_checked(exact):
    r = probability("rattle", U, P, method="boundary", **QUICK)
    assert r.method == "boundary" and r.estimate == pytest.approx(exact, abs=1e-9)
    assert r.check == (16, 16) and len(r.boundaries) == 1
    assert r.interval[1] - r.interval[0] < 1e-7
    assert r.sensitivity["F_h"] == pytest.approx(1 / 0.04)  # shifting F_h up by 1 moves P by the density 25


@pytest.mark.parametrize("n", [256, 1024])
def test_sampled_intervals_cover_the_exact_value(exact, n):
    hits, widths = 0, []
    for seed in range(20):
        r = probability("rattle", U, P, method="sample", sampler="random", n=n, seed=seed, jobs=2, **QUICK)
        hits += r.interval[0] <= exact <= r.interval[1]
        widths.append(r.interval[1] - r.interval[0])
        assert r.unsettled == 0 and r.runs == n
    assert hits >= 17, hits
    # Wilson half-width at p ~ 0.47: 1.96 sqrt(p(1-p)/n)
    assert np.mean(widths) / 2 == pytest.approx(1.96 * math.sqrt(exact * (1 - exact) / n), rel=0.05)


def test_the_boundary_method_needs_ten_times_fewer_periods_than_sampling_to_one_percent(exact):
    b = probability("rattle", U, P, method="boundary", **QUICK)
    s = probability("rattle", U, P, method="sample", sampler="random", n=64, jobs=2, **QUICK)
    runs_needed = (1.96 / 0.01) ** 2 * exact * (1 - exact)  # for a 95 % half-width of 0.01
    sampled = runs_needed * s.periods / s.runs
    assert sampled >= 10 * b.periods, (sampled, b.periods)


def test_auto_samples_where_the_boundary_does_not_decide_and_says_why():
    # at omega_h = 1.6 a coexisting attractor reached from part of the start region rattles: the check disagrees
    r = probability("rattle", U, {**P, "omega_h": 1.6}, n=64, jobs=2, **QUICK)
    assert r.method == "sample (sobol)" and "check disagrees" in r.note
    with pytest.raises(ValueError, match="one or two uncertain inputs"):
        probability("rattle", {**U, "b": "uniform:0.4:0.6", "xi": "uniform:0.04:0.06"}, P, method="boundary",
                    **QUICK)
    r = probability("chaotic", U, P, n=16, jobs=1, **QUICK)
    assert "decides" in r.note and r.estimate == 0.0


def test_events():
    row = {"motion": "periodic", "period": 1, "flanks": "loss of contact"}
    assert event_of("rattle", row) == 1 and event_of("double-flank", row) == 0
    assert event_of("not-period-1", row) == 0 and event_of("chaotic", row) == 0
    assert event_of("not-period-1", {**row, "period": 2}) == 1
    assert event_of("rattle", {**row, "motion": "transient"}) == -1
    assert event_of(lambda r: r["flanks"] == "loss of contact", row) == 1


def test_jobs_1_and_2_give_the_same_labels_and_a_map_draws():
    a = probability("rattle", U, P, method="sample", n=64, jobs=1, **QUICK)
    b = probability("rattle", U, P, method="sample", n=64, jobs=2, **QUICK)
    assert np.array_equal(a.labels, b.labels) and np.array_equal(a.samples, b.samples)
    m = probability_map("rattle", U, "omega_h", [1.2, 1.3, 1.4], "dT", [50.0, 100.0], {"s": 0.1}, method="auto",
                        jobs=2, **QUICK)
    assert m.estimate.shape == (2, 3) and np.all((m.estimate >= 0) & (m.estimate <= 1))
    assert m.estimate[0, 0] > m.estimate[0, 2]  # rattle recedes with speed here
    from gearfmu.plots import probability_map_figure

    probability_map_figure(m)


def test_the_cli_prints_one_json_object_last(tmp_path, capsys):
    rc = main(["probability", "rattle", "--uncertain", "F_h=uniform:0.02:0.06", "--set", "s=0.1", "--set",
               "omega_h=1.3", "--transient", "100", "--record", "32", "--method", "sample", "--n", "64", "--out",
               str(tmp_path / "p"), "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert {"estimate", "interval", "runs", "method"} <= set(out) and out["runs"] == 64
    assert len(out["interval"]) == 2 and out["interval"][0] <= out["estimate"] <= out["interval"][1]
    for name in ("probability.npz", "probability.json", "probability.png", "run.json"):
        assert (tmp_path / "p" / name).exists(), name


@pytest.mark.parametrize("argv, words", [
    (["--uncertain", "F_h=gauss:1"], "unknown distribution"),
    (["--uncertain", "Q=uniform:0:1"], "no variable 'Q'"),
    (["--uncertain", "b=uniform:-0.1:0.5"], "must be >= 0"),
    (["--uncertain", "F_h=normal:0.05:0"], "standard deviation"),
    (["--uncertain", "F_h=uniform:0:0.1", "--n", "0"], "--n"),
    (["--uncertain", "F_h"], "NAME=DIST"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, argv, words):
    out = tmp_path / "p"
    try:
        rc = main(["probability", "rattle", *argv, "--out", str(out)])
    except SystemExit as exc:  # a usage error: argparse's own exit
        rc = exc.code
    assert rc == 2
    err = capsys.readouterr().err.strip()
    assert words in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_two_uncertain_inputs_integrated_over_the_curve_agree_with_sampling():
    unc = {"F_h": "uniform:0.02:0.06", "omega_h": "uniform:1.2:1.45"}
    b = probability("rattle", unc, {"s": 0.1, "dT": 50.0}, method="boundary", **QUICK)
    assert b.method == "boundary" and b.check == (16, 16)
    assert b.interval[1] - b.interval[0] < 1e-3  # the quadrature's error estimate
    s = probability("rattle", unc, {"s": 0.1, "dT": 50.0}, method="sample", sampler="random", n=2048, jobs=2, **QUICK)
    assert s.interval[0] <= b.estimate <= s.interval[1]
    assert b.periods < s.periods / 5
    assert b.sensitivity["F_h"] > 0 > b.sensitivity["omega_h"]  # more error, more rattle; faster, less here


def test_intervals_are_valid_at_zero_and_one():
    """0 of 64 (Sobol' replicates that all agree) has an upper bound near 0.056, never a zero-width interval."""
    from gearfmu.analysis.probability.estimate import clopper_pearson, estimate_interval, wilson

    assert clopper_pearson(0, 64)[1] == pytest.approx(1 - 0.025 ** (1 / 64), rel=1e-9)  # 0.0560
    assert clopper_pearson(64, 64)[0] == pytest.approx(0.025 ** (1 / 64), rel=1e-9)
    lo, hi = clopper_pearson(7, 20)
    assert lo == pytest.approx(0.1539, abs=1e-4) and hi == pytest.approx(0.5922, abs=1e-4)  # textbook values
    assert wilson(0, 64)[1] == pytest.approx(0.0566, abs=1e-4)
    groups = np.repeat(np.arange(8), 8)
    p, (lo, hi) = estimate_interval(np.zeros(64, dtype=np.int8), groups, "sobol")
    assert p == 0.0 and lo == 0.0 and hi == pytest.approx(0.0560, abs=1e-4)
    p, (lo, hi) = estimate_interval(np.ones(256, dtype=np.int8), np.repeat(np.arange(8), 32), "sobol")
    assert p == 1.0 and hi == 1.0 and lo == pytest.approx(0.025 ** (1 / 256), rel=1e-9) and lo < 0.99
    mixed = np.array([0, 1] * 32, dtype=np.int8)  # replicates that spread: the hull is at least the t interval
    p, (lo, hi) = estimate_interval(mixed, groups, "sobol")
    assert lo <= clopper_pearson(32, 64)[0] and hi >= clopper_pearson(32, 64)[1]


def test_jammed_samples_are_reported_with_their_probability():
    """dT ~ uniform(200, 280) K: above 248.5 K the backlash is closed (jammed); those samples are counted apart."""
    r = probability("rattle", {"dT": "uniform:200:280"}, {"s": 0.1, "omega_h": 1.3}, method="sample",
                    sampler="random", n=16, seed=3, **QUICK)
    jammed = int(np.sum(r.samples[:, 0] > 248.542))
    assert jammed > 0 and r.excluded == {"jammed": jammed} and r.asked == 16 and r.runs == 16 - jammed
    assert int(np.sum(r.labels == -2)) == jammed and r.jammed == jammed / 16
    assert r.jammed_interval[0] < r.jammed < r.jammed_interval[1]
    assert f"{16 - jammed} of 16 samples run" in r.summary() and f"{jammed} excluded (jammed {jammed})" in r.summary()


def test_all_jammed_is_an_answer(tmp_path, capsys):
    rc = main(["probability", "rattle", "--uncertain", "F_h=uniform:0.02:0.06", "--set", "s=0.1", "--set", "dT=1e6",
               "--method", "sample", "--n", "16", "--transient", "20", "--record", "8", "--out", str(tmp_path / "p"),
               "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert out["jammed"] == 1.0 and out["excluded"] == {"jammed": 16} and out["runs"] == 0
    assert out["jammed_interval"][0] == pytest.approx(0.025 ** (1 / 16), rel=1e-9)  # 0.794
