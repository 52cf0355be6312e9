"""Regime maps from boundaries: every curve in a box, the orbit's regions, a brute-force map checked against them."""

import json

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.orbits.regimes import compare_map, map_labels, orbit_regions, regimes
from gearfmu.analysis.runs.record import FLANK_CLASSES, flank_class
from gearfmu.cli import main

P = {"s": 0.1, "dT": 50.0, "x0": 0.0, "v0": 0.0}
BOX = ((0.4, 2.5), (0.0, 0.25))


@pytest.fixture(scope="module")
def small_map():
    return gearfmu.map2d("omega_h", np.linspace(*BOX[0], 15), "F_h", np.linspace(*BOX[1], 13), P, flanks=True,
                         jobs=2, progress=False)


@pytest.fixture(scope="module")
def reg(small_map):
    return regimes("omega_h", BOX[0], "F_h", BOX[1], P, seeds=1, resolution=15, overlay=small_map)


def test_flank_classes():
    assert flank_class(0.6, 0.9, 0.5) == "single flank"
    assert flank_class(0.2, 0.9, 0.5) == "loss of contact"
    assert flank_class(-0.7, 0.9, 0.5) == "both flanks"
    assert flank_class(-0.9, -0.6, 0.5) == "back flank"
    assert flank_class(-0.2, 0.3, 0.5) == "no contact"
    assert set(FLANK_CLASSES) == {"single flank", "loss of contact", "both flanks", "back flank", "no contact"}


def test_a_map_with_flanks_labels_every_cell_and_round_trips(small_map, tmp_path):
    f = small_map.flanks
    assert f.shape == (13, 15)
    assert f[0, -1] == "single flank"  # small error, far from resonance: permanent contact
    assert f[-1, 5] == "both flanks"  # the largest error near resonance: double-flank impacts
    assert set(np.unique(f)) <= set(FLANK_CLASSES) | {"unbounded"}
    small_map.save(tmp_path / "map.npz")
    back = gearfmu.MapResult.load(tmp_path / "map.npz")
    assert np.array_equal(back.flanks, f)
    assert map_labels(back)[0, -1] == "P1 single flank"


def test_regimes_finds_every_kind_of_curve_and_labels_the_regions(reg):
    kinds = {(c.kind, c.test) for c in reg.curves}
    assert ("period-doubling", "period-doubling") in kinds and ("fold", "fold") in kinds
    assert ("grazing", "grazing free") in kinds and ("grazing", "grazing back") in kinds
    regions = reg.as_dict()["regions"]
    for label in ("single flank", "loss of contact", "both flanks", "unstable: period doubling"):
        assert regions.get(label, 0) > 0, regions
    assert any("already followed" in s for s in reg.skipped)  # a seed on a known curve is not continued twice
    assert reg.coexist is not None and reg.coexist.any()  # other attractors beside the stable period-1 orbit
    assert reg.crossings and all(i < j for i, j, *_ in reg.crossings)
    json.dumps(reg.as_dict())


def test_every_label_change_the_period_1_orbit_causes_lies_within_one_cell_of_a_curve(small_map, reg):
    checks = compare_map(small_map, reg.curves, P)
    caused = [k for k in checks if k.caused]
    assert len(checks) > len(caused) > 10
    assert sum(k.near for k in caused) >= 0.95 * len(caused)


def test_the_orbit_grid_follows_one_orbit_cell_by_cell():
    g = orbit_regions("omega_h", np.linspace(0.6, 1.0, 5), "F_h", np.linspace(0.0, 0.1, 4), P)
    assert g.labels.shape == (4, 5) and np.all(np.isfinite(g.points))
    assert g.labels[0, 0] == "single flank"
    assert np.all(g.clearance > 0.39) and np.all(g.clearance < 0.41)


def test_the_cli_draws_the_regimes_over_a_map(small_map, tmp_path, capsys):
    small_map.save(tmp_path / "map.npz")
    rc = main(["regimes", "omega_h", "0.4", "2.5", "F_h", "0", "0.25", "--set", "s=0.1", "--set", "dT=50",
               "--seeds", "1", "--resolution", "11", "--overlay", str(tmp_path / "map.npz"), "--out",
               str(tmp_path / "r"), "--json"])
    assert rc == 0
    out = json.loads(capsys.readouterr().out)
    assert {c["kind"] for c in out["curves"]} >= {"period-doubling", "fold", "grazing"}
    for name in ("curves.npz", "curves.csv", "regimes.npz", "regimes.png"):
        assert (tmp_path / "r" / name).exists(), name
    rc = main(["regimes", "dT", "20", "200", "F_h", "0", "0.25", "--overlay", str(tmp_path / "map.npz"), "--out",
               str(tmp_path / "bad")])
    assert rc == 2 and "maps (omega_h, F_h)" in capsys.readouterr().err


def test_a_census_overlay_marks_where_attractors_coexist():
    c = gearfmu.census("s", np.linspace(0.55, 0.65, 3), {"dT": 50.0}, starts=6, jobs=2, progress=False)
    reg = regimes("dT", (20.0, 200.0), "s", (0.0, 0.8), {}, seeds=0, resolution=5, overlay=c)
    assert reg.coexist is not None and reg.coexist.shape == (3,)
    assert reg.coexist.any()  # P1 and P3 share the plane at s = 0.6, 50 K
    assert np.all(reg.coexist_points[:, 0] == 50.0)
    with pytest.raises(ValueError, match="runs along s, not along"):
        regimes("omega_h", (0.5, 1.5), "F_h", (0.0, 0.1), {"dT": 50.0}, seeds=0, resolution=3, overlay=c)
