"""The joint scan of unstated choices (gearfmu.studies.scan, run by scenarios/joint_scan.py): its sample,
parameters, cascade and a small run."""

import json
import math
import subprocess
import sys
from pathlib import Path

from gearfmu.studies import scan as joint_scan

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def test_the_sample_starts_at_the_defaults_then_the_thermal_line_then_sobol():
    combos = joint_scan.sample(5, table3=False, thermal=4)
    assert combos[0] == joint_scan.DEFAULTS and len(combos) == 1 + 4 + 4
    line = combos[1:5]
    assert [c["sign"] for c in line] == [1, 1, -1, -1]
    assert [c["b_c_mm"] for c in line[:2]] == [0.04, 3.2] and all(c["phi_h"] == 0.0 for c in line)
    for c in combos[5:]:
        assert 0.04 <= c["b_c_mm"] <= 3.2 and 0.0 <= c["phi_h"] < 2 * math.pi and 0.5 <= c["F_h_scale"] <= 2.0
        assert 0.0 <= c["s2"] <= 0.1 and 0.0 <= c["s3"] <= 0.1 and c["sign"] in (1, -1)
    assert joint_scan.sample(5, table3=False, thermal=4) == combos  # seeded: the same sample every run
    assert all(0.1 <= c["s"] <= 0.8 for c in joint_scan.sample(4, table3=True))


def test_parameters_of_a_combination():
    c = dict(joint_scan.DEFAULTS, b_c_mm=1.6, sign=-1, F_h_scale=2.0)
    p = joint_scan.params_of(c, {"dT": 50.0})
    assert p["b_c"] == 1.6e-3 and p["dT"] == -50.0 and p["F_h"] == 0.1  # the other sign: dT -> -dT
    assert joint_scan.params_of(joint_scan.DEFAULTS, {"s": 0.6})["F_h"] == joint_scan.F_H


def test_the_cascade_is_found_with_or_without_its_higher_periods():
    route = [("P1", 0.0, 0.38), ("P2", 0.39, 0.45), ("P4", 0.46, 0.46), ("P>=8", 0.465, 0.468),
             ("chaos", 0.47, 0.5), ("P2", 0.51, 0.8)]
    c = joint_scan.cascade(route)
    assert (c["P2"], c["P4"], c["chaos"]) == (0.39, 0.46, 0.47) and math.isclose(c["shift"], 0.01)
    assert joint_scan.cascade([r for r in route if r[0] != "P>=8"])["chaos"] == 0.47
    late = joint_scan.cascade([("P2", 0.4, 0.45), ("P4", 0.46, 0.5), ("P>=8", 0.51, 0.52), ("P1", 0.53, 0.6),
                               ("chaos", 0.61, 0.8)])
    assert late["chaos"] == 0.61 and math.isclose(late["shift"], 0.14)  # the first chaos after the cascade
    assert joint_scan.cascade([("P2", 0.4, 0.45), ("P4", 0.46, 0.5), ("P>=8", 0.51, 0.8)])["chaos"] is None
    assert joint_scan.cascade([("P1", 0, 0.5), ("P2", 0.5, 0.6), ("chaos", 0.6, 0.8)]) is None
    assert joint_scan.cascade([("P2", 0, 0.5), ("P4", 0.5, 0.6)]) is None
    assert joint_scan.cascade([("P2", 0, 0.5), ("P4", 0.5, 0.6), ("P1", 0.6, 0.8), ("chaos", 0.8, 0.8)]) is None


def test_a_small_scan_writes_its_scores_and_the_figure_set(tmp_path):
    args = ["--quick", "--out", str(tmp_path), "--sweeps", "Table 2 (Fig. 10)", "--budget", "2", "--thermal", "2",
            "--cheap-num", "7", "--grid", "2", "--num", "5", "--fig-num", "5", "--jobs", "1", "--transient", "100",
            "--record", "16"]
    res = subprocess.run([sys.executable, str(SCENARIOS / "joint_scan.py"), *args], capture_output=True, text=True,
                         timeout=900)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    out = json.loads((tmp_path / "joint_scan.json").read_text())
    r = out["results"]["Table 2 (Fig. 10)"]
    assert len(r["cheap"]) == 1 + 2 + 1 and "0" in r["dense"]  # defaults, thermal line, Sobol; the defaults dense
    assert r["dense"]["0"]["comparison"]["verdict"] and "figure_set" in r
    assert {"joint_fig10_best_bifurcation.png", "joint_fig10_best_continuation.png", "joint_fig10_best_table.csv",
            "joint_scan.csv"} <= {p.name for p in tmp_path.iterdir()}
