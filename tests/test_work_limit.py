"""One doStep never runs unbounded — ``max_steps_per_call`` stops it with fmi2Discard.

The limit is set low here so that the tests are quick; the default (about 10 s of work, measured by
``python -m gearfmu.bench --work-limit``) is only checked to be far above any sweep's doStep.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearfmu.fmi.build import fmu_path
from gearfmu.fmi.fmu import GearFMU, UnboundedMotion, WorkLimitReached

LIMIT = 2000


@pytest.mark.parametrize("method", [0, 1])
def test_mesh_stops_at_the_limit_and_continues(fmu_file, method):
    """doStep(0, 1e9) returns Discard at the limit, names it, reports where it stopped, and can go on."""
    with GearFMU(fmu_file) as g:
        g.setup({"method": method, "max_steps_per_call": LIMIT})
        with pytest.raises(WorkLimitReached) as info:
            g.advance(1e9)
        text = str(info.value)
        assert "max_steps_per_call = 2000" in text and "stopped at t =" in text
        reached = g.fmu_time()
        assert 0.0 < reached < 1e9 and g.time == reached
        assert not g.terminated()  # the master may go on: this is not an unbounded motion
        steps = g.get(["n_steps"])[0]
        assert 0 < steps <= LIMIT
        # the state there is valid, and the run continues from it
        x, v = g.get(["x", "v"])
        assert math.isfinite(x) and math.isfinite(v)
        g.advance(1.0)
        assert g.time == pytest.approx(reached + 1.0)


def test_stopped_and_continued_equals_one_step(fmu_file):
    """Work limits cut the run where they like; the trajectory does not notice (semi-analytic: grid points)."""
    T = 2 * np.pi
    with GearFMU(fmu_file) as g:
        g.setup({"max_steps_per_call": 100})
        stops = 0
        while g.time < 50 * T - 1e-9:
            try:
                g.advance(50 * T - g.time)
            except WorkLimitReached:
                stops += 1
        assert stops >= 2  # the limit fired: the run was cut, and continued
        cut = g.get(["x", "v"])
        g.setup({})
        g.advance(50 * T)
        whole = g.get(["x", "v"])
    np.testing.assert_allclose(cut, whole, rtol=0, atol=1e-12)


def test_large_damping_long_step_is_bounded(fmu_file):
    """The issue's case: xi = 1000, doStep of 1e4 with DOP853 (minutes before) stops at the limit."""
    with GearFMU(fmu_file) as g:
        g.setup({"method": 1, "xi": 1000.0, "max_steps_per_call": LIMIT})
        with pytest.raises(WorkLimitReached):
            g.advance(1e4)
        assert g.fmu_time() < 1e4


def test_limit_is_tunable_in_step_mode(fmu_file):
    with GearFMU(fmu_file) as g:
        g.setup({"max_steps_per_call": 10})
        with pytest.raises(WorkLimitReached):
            g.advance(100.0)
        g.set({"max_steps_per_call": 10**6})
        g.advance(100.0)


def test_default_is_far_above_a_sweep_step(fmu_file):
    with GearFMU(fmu_file) as g:
        default = g.start_values()["max_steps_per_call"]
        assert default >= 1e6
        g.setup({})
        g.advance(1000 * 2 * np.pi)  # a transient of 1000 periods in one doStep


def test_pair_stops_at_the_limit():
    with GearFMU(fmu_path("SpurGearPair")) as g:
        g.setup({"max_steps_per_call": LIMIT})
        with pytest.raises(WorkLimitReached) as info:
            g.advance(1e9)
        assert "max_steps_per_call" in str(info.value)
        assert 0.0 < g.fmu_time() < 1e9 and not g.terminated()


def test_unbounded_motion_is_still_terminal(fmu_file):
    """A Discard for an unbounded motion stays what it was (terminated, UnboundedMotion)."""
    with GearFMU(fmu_file) as g:
        g.setup({"x_max": 1e-3})
        with pytest.raises(UnboundedMotion):
            g.advance(10.0)
        assert g.terminated()


@pytest.mark.parametrize("bad", [0, -5])
def test_limit_below_one_is_refused(fmu_file, bad):
    with GearFMU(fmu_file) as g, pytest.raises(Exception, match="max_steps_per_call"):
        g.setup({"max_steps_per_call": bad})
