"""Every branch continued (scenarios/branches.py): each periodic family of a census, up and down, with follows."""

import json
import subprocess
import sys
from pathlib import Path

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def test_the_period_doubling_of_fig_10s_branch_is_found_and_followed(tmp_path):
    res = subprocess.run([sys.executable, str(SCENARIOS / "branches.py"), "--out", str(tmp_path), "--quick",
                          "--sweeps", "Table 2 (Fig. 10)", "--jobs", "1"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    out = json.loads((tmp_path / "branches.json").read_text())["Table 2 (Fig. 10)"]
    p1 = [f for f in out["families"].values() if "up" in f and f["up"]["period"] == 1]
    assert p1, out["families"].keys()
    kinds = [(b["kind"], round(b["value"], 4)) for b in p1[0]["up"]["bifurcations"]]
    assert ("period-doubling", 0.7908) in kinds  # README's and docs/guide/analysis.md's 0.790814
    assert p1[0]["up"]["children"] and p1[0]["up"]["children"][0]["period"] == 2
    assert "period-1" in out["follow_up"] and (tmp_path / "branches_table2.png").is_file()


def test_every_other_attractor_is_followed_up_and_down(tmp_path):
    """Fig. 17's P3 family (folds at xi = 0.0293 and 0.0592) is never reached from rest; followed from its own
    state it stays P3 inside its folds in both directions (a hysteresis loop), then jumps to the P1."""
    res = subprocess.run([sys.executable, str(SCENARIOS / "branches.py"), "--out", str(tmp_path), "--quick",
                          "--sweeps", "Table 3 (Fig. 17)", "--jobs", "1"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    out = json.loads((tmp_path / "branches.json").read_text())["Table 3 (Fig. 17)"]
    p3 = [f for f in out["follow_from_others"] if f["from"].startswith("P3")]
    assert {f["direction"] for f in p3} == {"up", "down"}, out["follow_from_others"]
    for f in p3:
        assert "period-3" in f["intervals"] and "period-1" in f["intervals"]
