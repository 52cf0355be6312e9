"""gearfmu.analysis.runs.record: one recording pass — section points, exponents, contacts, a dense trace of one run."""

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.labels.single import panel
from gearfmu.analysis.runs.record import record

T = 2 * np.pi


def test_section_points_are_the_stroboscopic_state(gear):
    run = record(gear, {"s": 0.3}, transient=50, record=8)
    assert run.points.shape == (8, 2) and run.contacts.shape == (8,)
    assert not run.unbounded and run.period == T
    # the same samples, one doStep at a time by hand
    gear.setup({"s": 0.3})
    gear.advance_to(50 * T)
    for k in range(8):
        gear.advance_to((50 + k + 1) * T)
        assert np.array_equal(gear.get(["x", "v"]), run.points[k])
        assert gear.get(["contact"])[0] == run.contacts[k]
    assert np.array_equal(gear.get(["x", "v"]), run.final)


def test_exponents_satisfy_the_trace_identity(gear):
    run = record(gear, {"s": 0.45, "dT": 50.0}, transient=200, record=64)
    assert run.exponents.sum() == pytest.approx(-0.1, abs=1e-6)


def test_dense_trace_and_sections_come_from_one_run(gear):
    run = record(gear, {"s": 0.45}, transient=100, record=16, samples=32, trace_periods=4)
    assert len(run.t) == 4 * 32 + 1 and run.t[0] == 100 * T
    x = run.trace["x"]
    # every 32nd trace sample is a section point of the same run, bit for bit
    assert np.array_equal(x[32::32], run.points[:4, 0])
    assert np.array_equal(run.trace["v"][32::32], run.points[:4, 1])
    assert set(run.trace) == {"x", "v", "mesh_force", "contact"}
    assert run.flanks == "drive" and set(run.trace["contact"]) == {0, 1}  # separates, never hits the back flank


def test_flanks_without_backlash_are_both(gear):
    run = record(gear, {"b": 0.0, "dT": 0.0, "s": 0.0}, transient=100, record=4, samples=32, trace_periods=2)
    assert run.flanks == "both"


def test_trace_may_outlast_the_section_record(gear):
    run = record(gear, {"s": 0.3}, transient=10, record=2, samples=8, trace_periods=5)
    assert len(run.points) == 2 and len(run.t) == 5 * 8 + 1
    assert np.array_equal(run.trace["x"][16], run.points[1, 0])


def test_panel_time_history_and_points_share_the_run():
    res, motion = panel({"s": 0.75, "dT": 50.0}, transient=300, record=64, periods=10)
    assert len(res.t) == 10 * 64 + 1
    assert np.array_equal(res.x[64::64], motion.points[:10, 0])
    assert res.roles.state == ("x", "v") and res.b_eff == pytest.approx(0.3995, abs=1e-4)


def test_unbounded_run_keeps_what_it_recorded(gear):
    # damped Mathieu inside the first tongue: grows without bound
    params = {"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.3, "F_h": 0.0, "F_m": 0.0, "x0": 0.1, "x_max": 10.0}
    run = record(gear, params, transient=0, record=500)
    assert run.unbounded and 0 < len(run.points) < 500 and np.all(np.isfinite(run.points))
    assert np.all(np.isnan(run.exponents))


def test_bad_arguments(gear):
    with pytest.raises(ValueError, match="record >= 1"):
        record(gear, {}, transient=10, record=0)


def test_classify_unchanged_by_the_pass(gear):
    m = gearfmu.classify({"s": 0.39, "dT": 50.0}, transient=300, record=64, settle=False, fmu=gear)
    run = record(gear, {"s": 0.39, "dT": 50.0}, transient=300, record=64)
    assert np.array_equal(m.points, run.points) and m.lambda_max == run.exponents[0]
