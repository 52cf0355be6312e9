"""The route-aware comparison (gearfmu.studies.routes, run by scenarios/routes.py): regimes, dominant labels, routes,
edit distance, shifts."""

import subprocess
import sys
from pathlib import Path

import pytest

from gearfmu.studies import routes

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def test_the_regime_alphabet():
    assert [routes.regime("periodic", p) for p in (1, 2, 3, 4, 5, 6, 8, 16)] == [
        "P1", "P2", "odd Pn", "P4", "odd Pn", "other Pn", "P>=8", "P>=8"]
    assert routes.regime("chaotic", 0) == "chaos" and routes.regime("transient", 0) is None
    assert routes.claim_regime("chaotic") == "chaos" and routes.claim_regime("period-3") == "odd Pn"


def test_dominant_needs_more_than_half():
    assert routes.dominant({"P1": 0.6, "P3": 0.4}) == "P1"
    assert routes.dominant({"P1": 0.5, "P3": 0.5}) == "coexist"


def test_routes_and_their_comparison():
    ours = routes.route([0.0, 0.1, 0.2, 0.3, 0.4], ["P1", "P1", "P2", "P2", "chaos"])
    assert ours == [("P1", 0.0, 0.1), ("P2", 0.2, 0.3), ("chaos", 0.4, 0.4)]
    paper = routes.paper_route([(0.0, 0.15, "period-1"), (0.15, 0.35, "period-2"), (0.35, 0.8, "chaotic")])
    c = routes.compare(ours, paper, 0.8)
    assert c["distance"] == 0 and c["shifts"] == pytest.approx([0.05, 0.05])
    assert c["verdict"].startswith("reproduced, shifted")
    wide = routes.compare(ours, paper, 0.4)  # the same shifts over a shorter range: beyond the tolerance
    assert wide["verdict"].startswith("the same route, shifted by more than the tolerance")
    far = routes.compare(routes.route([0.0, 0.5], ["P1", "P2"]), paper, 0.8)
    assert far["distance"] == 1 and far["verdict"] == "not reproduced (edit distance 1)"


def test_shares_leave_unsettled_runs_out():
    class A:
        def __init__(self, motion, period, fraction):
            self.motion, self.period, self.fraction = motion, period, fraction

    share, unsettled = routes.shares([A("periodic", 1, 0.5), A("transient", 0, 0.25), A("chaotic", 0, 0.25)])
    assert unsettled == 0.25 and share == pytest.approx({"P1": 2 / 3, "chaos": 1 / 3})


def test_a_reduced_run_writes_its_files(tmp_path):
    res = subprocess.run([sys.executable, str(SCENARIOS / "routes.py"), "--out", str(tmp_path), "--quick", "--num",
                          "4", "--grid", "2", "--sweeps", "Fig. 4", "--jobs", "1"], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    assert "Fig. 4 (dT)" in res.stdout and "reproduced" in res.stdout
    assert (tmp_path / "routes.json").is_file() and (tmp_path / "routes.csv").is_file()
