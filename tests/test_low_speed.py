"""Every speed down to 1 rpm with the default integrator: the semi-analytic tables hold up to 65536
sub-intervals per forcing period, against DOP853; run lengths scaled by the damping time."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.settings import DECAY_LIMIT, Settings
from gearfmu.gear import load_gear

ENGINEER = Path(__file__).parent / "data" / "gears" / "engineer.toml"


@pytest.mark.parametrize("rpm", [10, 1])
def test_low_speeds_agree_with_dop853(rpm):
    """Settle off, a 3-period transient and 3 recorded periods: the same label, section points within 1e-8."""
    p = load_gear(ENGINEER).params(speed=f"{rpm} rpm", dT="40 K")
    assert 2 * math.pi / p["omega_h"] > 7000  # a forcing period the tables refused before (256 sub-intervals)
    run = dict(transient=3, record=3, settle=False)
    exact = gearfmu.classify(p, **run)
    dop = gearfmu.classify({**p, "method": 1, "rtol": 1e-12, "atol": 1e-14}, **run)
    assert (exact.motion, exact.period) == (dop.motion, dop.period)
    np.testing.assert_allclose(exact.points, dop.points, rtol=1e-8, atol=1e-8)


def test_a_classify_at_one_rpm_takes_a_short_run():
    """A forcing period of thousands of damping times: the defaults shrink to a few periods (Settings.for_decay)."""
    p = load_gear(ENGINEER).params(speed="1 rpm", dT="40 K")
    m = gearfmu.classify(p)
    assert m.motion == "periodic" and m.period == 1 and m.settled
    assert m.transient < 100 and len(m.points) == 16


def test_for_decay_changes_nothing_up_to_its_limit():
    st = Settings()
    assert st.for_decay(DECAY_LIMIT) is st and st.for_decay(math.nan) is st and st.for_decay(1.0) is st
    assert Settings(decay_scaled=False).for_decay(1e6).transient == 1000


def test_for_decay_scales_every_count():
    st = Settings().for_decay(100 * DECAY_LIMIT)
    assert (st.transient, st.record, st.settle_cap, st.settle_aperiodic) == (10, 16, 160, 100)
    st = Settings().for_decay(1e9)
    assert (st.transient, st.record) == (3, 16) and st.settle_cap >= st.transient


def test_the_paper_s_speeds_keep_their_run_lengths():
    """omega_h >= 2 pi xi / DECAY_LIMIT (0.0157 at xi = 0.05) keeps 1000 + 256 periods: the paper's results stand."""
    from gearfmu import GearFMU
    from gearfmu.analysis.labels.settled import decays

    with GearFMU() as g:
        for w in (0.0158, 0.1, 1.0, 3.0):
            assert Settings().for_decay(decays(g, {"omega_h": w})) == Settings()
        assert Settings().for_decay(decays(g, {"omega_h": 0.001})).transient < 1000
