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
    assert ("period-doubling", 0.7908) in kinds  # the README's continuation value 0.790814
    assert p1[0]["up"]["children"] and p1[0]["up"]["children"][0]["period"] == 2
    assert "period-1" in out["follow_up"] and (tmp_path / "branches_table2.png").is_file()
