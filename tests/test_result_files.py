"""Grid results on disk: one form (GridResult's), every state and exponent kept, files of gearfmu 0.1 still read.

A sweep or map saved and loaded compares equal field by field, for SpurGearMesh and for the four-state DuffingChain
(whose states are q1, p1, q2, p2: nothing may come back as x and v); the result records the model that computed it.
The files in tests/data/legacy were written by gearfmu 0.1 (commit 210e046, their own layouts): they load, and
their arrays equal those of the same run today.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gearfmu
from gearfmu import MapResult, SweepResult
from gearfmu.engine.grid import GRID_FORM, GridResult

LEGACY = Path(__file__).parent / "data" / "legacy"
RUN = {"transient": 40, "record": 6, "jobs": 1, "progress": False}


def assert_same_grid(a: GridResult, b: GridResult) -> None:
    """Every axis, field, message and the metadata equal (NaN equal to NaN)."""
    assert [x.names for x in a.axes] == [x.names for x in b.axes]
    for x, y in zip(a.axes, b.axes, strict=True):
        assert np.array_equal(x.values, y.values)
    assert sorted(a.fields) == sorted(b.fields)
    for k, v in a.fields.items():
        w = b.fields[k]
        assert v.dtype == w.dtype and v.shape == w.shape, k
        assert np.array_equal(v, w, equal_nan=v.dtype.kind == "f"), k
    assert np.array_equal(a.message, b.message) and a.metadata == b.metadata


def test_a_sweep_saved_and_loaded_compares_equal(tmp_path):
    res = gearfmu.sweep("s", [0.1, 0.3, 0.5], {"dT": 20.0}, starts=2, out=tmp_path / "run", **RUN)
    back = SweepResult.load(tmp_path / "run" / "sweep.npz")
    assert_same_grid(res.grid, back.grid)
    with np.load(tmp_path / "run" / "sweep.npz") as z:
        assert str(z["form"]) == GRID_FORM
    model = back.metadata["model"]
    assert model["name"] == "SpurGearMesh" and model["state"] == ["x", "v"] and model["guid"].startswith("{")
    res.save(tmp_path / "again.npz")
    assert (tmp_path / "again.npz").read_bytes() == (tmp_path / "run" / "sweep.npz").read_bytes()


def test_a_map_keeps_both_exponents_and_the_flanks(tmp_path):
    res = gearfmu.map2d("s", [0.1, 0.5], "dT", [0.0, 40.0], flanks=True, out=tmp_path / "m", **RUN)
    back = MapResult.load(tmp_path / "m" / "map.npz")
    assert_same_grid(res.grid, back.grid)
    assert np.isfinite(back.grid.fields["exponents"][..., 1]).all()  # lambda_2 was dropped by gearfmu 0.1
    assert back.flanks is not None and back.px == "s" and back.py == "dT"


def test_a_four_state_sweep_comes_back_with_its_own_states(duffing_fmu, tmp_path):
    res = gearfmu.sweep("F", [0.2, 0.6], {"beta": 0.5}, starts=3, fmu=duffing_fmu, out=tmp_path / "run", **RUN)
    back = SweepResult.load(tmp_path / "run" / "sweep.npz")
    assert_same_grid(res.grid, back.grid)
    assert back.state == ("q1", "p1", "q2", "p2") and back.section().shape == (2, 3, 6, 4)
    assert back.grid.axes[0].names == ("q1_0", "p1_0", "q2_0", "p2_0")
    assert back.metadata["model"]["state"] == ["q1", "p1", "q2", "p2"]


def test_a_four_state_map_saved_and_loaded_compares_equal(duffing_fmu, tmp_path):
    res = gearfmu.map2d("F", [0.2, 0.6], "beta", [0.0, 0.5], fmu=duffing_fmu, out=tmp_path / "m", **RUN)
    assert_same_grid(res.grid, MapResult.load(tmp_path / "m" / "map.npz").grid)


def test_a_sweep_file_of_gearfmu_0_1_loads_as_the_same_run_today():
    old = SweepResult.load(LEGACY / "sweep-0.1.0.npz")
    new = gearfmu.sweep("s", [0.1, 0.3, 0.5], {"dT": 20.0}, starts=2, **RUN)
    assert old.state == ("x", "v") and old.param == "s"
    for name in ("values", "starts", "poincare_x", "poincare_v", "lambda_max", "lambda_2", "period", "motion",
                 "message"):
        a, b = getattr(old, name), getattr(new, name)
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
    assert sorted(old.grid.fields) == sorted(new.grid.fields)


def test_a_map_file_of_gearfmu_0_1_loads_with_what_it_holds():
    old = MapResult.load(LEGACY / "map-0.1.0.npz")
    new = gearfmu.map2d("s", [0.1, 0.5], "dT", [0.0, 20.0, 40.0], flanks=True, **RUN)
    for name in ("xvalues", "yvalues", "lambda_max", "period", "motion", "flanks", "message"):
        a, b = getattr(old, name), getattr(new, name)
        assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), name
    assert np.isnan(old.grid.fields["exponents"][..., 1]).all()  # not in the old file: NaN, never invented


def test_a_file_that_is_no_grid_result_is_refused_by_name(tmp_path):
    np.savez(tmp_path / "other.npz", a=np.arange(3))
    with pytest.raises(ValueError, match="not a GridResult file"):
        GridResult.load(tmp_path / "other.npz")
