"""Settled labels: a label only once two consecutive record windows agree, never from a transient."""

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.labels.settled import cycles_agree
from gearfmu.fmi.model import MESH

TRANSIENT_CHAOS = {MESH.xi: 0.01, MESH.dT: 50.0, MESH.s: 0.6}  # Fig. 18's point: chaotic for ~2000 periods, then P1
ROBUST_CHAOS = {MESH.dT: 20.0, MESH.s: 0.6}                    # Fig. 7's point: chaotic for good


def test_a_chaotic_transient_is_labelled_by_its_final_attractor():
    plain = gearfmu.classify(TRANSIENT_CHAOS, transient=1000, record=256, settle=False)
    assert plain.motion == "chaotic"  # what one window after the usual transient says
    m = gearfmu.classify(TRANSIENT_CHAOS, transient=1000, record=256)  # settled labels are the default
    assert (m.motion, m.period, m.settled) == ("periodic", 1, True)
    assert m.lambda_max == pytest.approx(-0.01, abs=1e-3) and m.transient >= 2000


def test_below_the_cap_a_run_that_has_not_settled_is_transient_never_chaotic():
    m = gearfmu.classify(TRANSIENT_CHAOS, transient=1000, record=256, settle_cap=1500)
    assert (m.motion, m.settled, m.guess, m.transient) == ("transient", False, "chaotic", 1500)  # the cap's window
    assert "not settled by 1500 periods, looked chaotic" in str(m)
    robust = gearfmu.classify(ROBUST_CHAOS, transient=1000, record=256, settle_cap=4000)
    assert robust.motion == "transient"  # chaos needs settle_aperiodic periods before it is a fact


def test_a_robust_chaotic_attractor_stays_chaotic():
    m = gearfmu.classify(ROBUST_CHAOS, transient=1000, record=256)
    assert (m.motion, m.settled) == ("chaotic", True) and m.transient >= 10000
    assert m.lambda_max > 0.01 and m.spread < 0.01
    assert m.as_dict()["settled"] is True and set(m.as_dict()) >= {"transient", "spread", "guess"}


def test_a_periodic_orbit_settles_in_the_second_window():
    m = gearfmu.classify({MESH.s: 0.39, MESH.dT: 50.0}, transient=1000, record=64)
    assert (m.motion, m.period, m.settled, m.transient) == ("periodic", 1, True, 2000)


def test_without_settle_the_label_is_one_window_after_the_transient():
    m = gearfmu.classify({MESH.s: 0.39, MESH.dT: 50.0}, transient=300, record=32, settle=False)
    assert m.settled is None and set(m.as_dict()) == {"motion", "period", "lambda_max", "lambda_2", "contact_facts"}
    assert "settle" not in gearfmu.Settings(settle=False).as_dict()
    assert gearfmu.Settings().settle is True and gearfmu.Settings().as_dict()["settle"] is True


def test_a_sweep_carries_the_settled_fields():
    res = gearfmu.sweep(MESH.s, [0.39, 0.6], {MESH.dT: 20.0}, transient=1000, record=64, settle_cap=4000, jobs=1,
                        progress=False)
    assert res.settled is not None and res.settled.shape == (2, 1)
    assert list(res.motion[:, 0]) == ["periodic", "transient"] and list(res.settled[:, 0]) == [True, False]
    assert res.metadata["settings"]["settle"] is True
    assert "settled" in res.grid.fields and res.grid.fields["guess"][0, 1] == "chaotic"


def test_a_settled_sweep_saves_and_loads_its_fields(tmp_path):
    res = gearfmu.sweep(MESH.s, [0.39], {MESH.dT: 50.0}, transient=100, record=16, settle=True, jobs=1,
                        progress=False, out=tmp_path / "run")
    back = gearfmu.SweepResult.load(tmp_path / "run" / "sweep.npz")
    assert back.settled is not None and np.array_equal(back.settled, res.settled)
    assert np.array_equal(back.grid.fields["transient"], res.grid.fields["transient"])


def test_the_cli_gives_settled_labels(tmp_path):
    import json
    import subprocess
    import sys

    cmd = [sys.executable, "-m", "gearfmu", "classify", "--set", "s=0.6", "--set", "xi=0.01", "--json"]
    out = json.loads(subprocess.run(cmd, capture_output=True, text=True, check=True).stdout)
    assert (out["motion"], out["period"], out["settled"]) == ("periodic", 1, True)
    one = json.loads(subprocess.run([*cmd, "--no-settle"], capture_output=True, text=True, check=True).stdout)
    assert one["motion"] == "chaotic" and "settled" not in one  # one window after the transient


def test_a_panel_shows_the_settled_window():
    """The panel's label is the settled one, and its time history and sections come from after the periods the
    label settled after (the same trajectory)."""
    res, m = gearfmu.analysis.labels.single.panel(TRANSIENT_CHAOS, transient=1000, record=64, periods=4)
    assert (m.motion, m.period, m.settled) == ("periodic", 1, True) and m.transient >= 2000
    assert np.ptp(m.points[:, 0]) < 1e-6  # period-1 section points in the panel's own window
    assert res.t[0] == pytest.approx(m.transient * 2 * np.pi, rel=1e-12)
    _, plain = gearfmu.analysis.labels.single.panel(TRANSIENT_CHAOS, transient=1000, record=64, periods=4, settle=False)
    assert plain.motion == "chaotic" and plain.settled is None


def test_cycles_agree_up_to_a_cyclic_shift():
    a = np.array([[0.1, 0.0], [0.5, 0.2], [0.1, 0.0], [0.5, 0.2]])
    b = np.roll(a, 1, axis=0)
    assert cycles_agree(a, b, 2, 1e-9) and not cycles_agree(a, b + 1e-3, 2, 1e-9)


def test_settings_refuse_a_cap_below_the_transient():
    with pytest.raises(ValueError, match="settle_cap"):
        gearfmu.Settings(transient=2000, settle_cap=1000)
