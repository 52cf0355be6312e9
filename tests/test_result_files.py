"""Results on disk: two forms (GridResult, Trace), every state and exponent kept, files of gearfmu 0.1 still read.

The result of every analysis, saved and loaded (by its own ``load`` and by ``gearfmu.load``), compares equal
attribute by attribute, for SpurGearMesh and, for sweep, map, basins, census and simulate, for the four-state
DuffingChain (whose states are q1, p1, q2, p2: nothing may come back as x and v); a result records the model that
computed it. The files in tests/data/legacy were written by gearfmu 0.1 in their own layouts (sweep-0.1.0.npz and
map-0.1.0.npz by commit 210e046; the folders of 0.1.0/ by commit bae1b27, with tests/data/legacy/write_results.py):
they load, and what they hold equals the same run today.
"""

from __future__ import annotations

import copy
import dataclasses
import numbers
from pathlib import Path

import numpy as np
import pytest

import gearfmu
from gearfmu import Basins, Branch, Census, MapResult, Probability, ProbabilityMap, Regimes, SweepResult
from gearfmu.analysis.orbits.boundaries import boundary, load_curves
from gearfmu.analysis.probability.estimate import probability
from gearfmu.analysis.probability.maps import probability_map
from gearfmu.engine.grid import GRID_FORM, GridResult
from gearfmu.engine.trace import TRACE_FORM, Trace, form_of, view_of

LEGACY = Path(__file__).parent / "data" / "legacy"
RUN = {"transient": 40, "record": 6, "jobs": 1, "progress": False}


def assert_same(a: object, b: object, where: str = "result") -> None:
    """Equal attribute by attribute, arrays with their dtype and shape (NaN equal to NaN), views by their forms.

    A number equals the same number of another scalar type (a numpy float64 comes back as a float).
    """
    if isinstance(a, numbers.Number) and isinstance(b, numbers.Number) and not isinstance(a, bool | np.bool_):
        assert (a == b) or (a != a and b != b), f"{where}: {a!r} != {b!r}"
        return
    assert type(a) is type(b), f"{where}: {type(a).__name__} != {type(b).__name__}"
    if isinstance(a, SweepResult | MapResult):
        assert_same_grid(a.grid, b.grid)  # type: ignore[attr-defined]
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            assert_same(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, f"{where}: {a.dtype}{a.shape} != {b.dtype}{b.shape}"
        assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), where
    elif isinstance(a, dict):
        assert sorted(a) == sorted(b), f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            assert_same(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), f"{where}: {len(a)} != {len(b)} items"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            assert_same(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def round_trip(result: object, out: Path) -> object:
    """Save a result, load it by its own type and by gearfmu.load: both equal it; return the loaded one."""
    gearfmu.save(result, out)
    again = gearfmu.load(out)
    assert_same(result, again)
    own = type(result).load(out) if not isinstance(result, list) else load_curves(out)  # type: ignore[attr-defined]
    assert_same(result, own)
    return again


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


# ------------------------------------------------------------------------------- every result type, SpurGearMesh

GRAZE = {"s": 0.1, "dT": 50.0}
PROB = {"transient": 100, "record": 32, "progress": False}
U = {"F_h": "uniform:0.02:0.06"}


@pytest.fixture(scope="module")
def branch():
    return gearfmu.continuation("F_h", 0.02, 0.06, {**GRAZE, "omega_h": 1.3})


def test_basins_and_a_census_saved_and_loaded_compare_equal(tmp_path):
    b = gearfmu.basins({"s": 0.3, "dT": 20.0}, x=(-1.0, 1.0), v=(-1.0, 1.0), num=(3, 2), out=tmp_path / "b", **RUN)
    assert_same(b, Basins.load(tmp_path / "b"))  # what the run wrote
    assert form_of(tmp_path / "b" / "basins.npz") == GRID_FORM and view_of(tmp_path / "b" / "basins.npz") == "Basins"
    assert form_of(tmp_path / "b" / "attractors.npz") == TRACE_FORM
    round_trip(b, tmp_path / "b2")
    c = gearfmu.census("s", [0.1, 0.3, 0.6], {"dT": 20.0}, starts=3, out=tmp_path / "c", **RUN)
    assert_same(c, Census.load(tmp_path / "c"))
    assert isinstance(gearfmu.load(tmp_path / "c"), Census)  # the census, not the sweep under it
    round_trip(c, tmp_path / "c2")


def test_a_branch_an_orbit_and_a_time_history_saved_and_loaded_compare_equal(branch, tmp_path):
    assert branch.bifurcations and branch.metadata["model"]["name"] == "SpurGearMesh"
    round_trip(branch, tmp_path / "branch")
    assert form_of(tmp_path / "branch" / "branch.npz") == TRACE_FORM
    switched = gearfmu.continuation("s", 0.78, 0.8, switch=True, max_points=40)
    assert switched.children  # its children are parts of the trace
    round_trip(switched, tmp_path / "switched")
    orbit = gearfmu.periodic_orbit({**GRAZE, "omega_h": 1.3})
    assert orbit.contact is not None
    round_trip(orbit, tmp_path / "orbit")
    res = gearfmu.simulate({"s": 0.6, "dT": 20.0}, t_end=20.0)
    back = round_trip(res, tmp_path / "history")
    assert np.array_equal(back.state("x"), res.x) and back.roles.state == ("x", "v")  # type: ignore[attr-defined]


def test_a_classified_motion_saved_and_loaded_compares_equal(tmp_path):
    settled = gearfmu.classify({"s": 0.3, "dT": 20.0}, transient=200, record=16)
    assert settled.contact is not None and settled.points.shape == (16, 2)
    round_trip(settled, tmp_path / "settled")
    one_window = gearfmu.classify({"s": 0.6, "dT": 20.0}, transient=50, record=8, settle=False)
    assert one_window.settled is None
    round_trip(one_window, tmp_path / "window")


def test_curves_and_regimes_saved_and_loaded_compare_equal(branch, tmp_path):
    f = next(f for f in branch.bifurcations if f.test == "grazing free")
    curve = boundary("grazing", "omega_h", "F_h", f, GRAZE, bounds=((1.2, 1.4), (0.02, 0.06)))
    assert curve.scaling is not None and len(curve) > 10
    round_trip([curve], tmp_path / "curves")
    round_trip(curve.scaling, tmp_path / "scaling")  # also a result of its own (gearfmu.grazing_scaling)
    overlay = gearfmu.map2d("omega_h", [1.2, 1.4], "F_h", [0.02, 0.06], GRAZE, flanks=True, **RUN)
    reg = gearfmu.regimes("omega_h", (1.2, 1.4), "F_h", (0.02, 0.06), GRAZE, seeds=1, resolution=3, overlay=overlay)
    assert reg.seeds and reg.coexist is not None
    back = round_trip(reg, tmp_path / "regimes")
    assert isinstance(back, Regimes) and isinstance(back.overlay, MapResult)


def test_probabilities_saved_and_loaded_compare_equal(tmp_path):
    p = probability("rattle", U, {**GRAZE, "omega_h": 1.3}, method="sample", n=16, jobs=1, **PROB)
    assert isinstance(round_trip(p, tmp_path / "p"), Probability)
    m = probability_map("rattle", U, "omega_h", [1.2, 1.4], "dT", [50.0, 100.0], {"s": 0.1}, method="sample", n=8,
                        jobs=1, **PROB)
    assert isinstance(round_trip(m, tmp_path / "m"), ProbabilityMap)


# ------------------------------------------------------------------------------ the four-state model

def test_four_state_basins_census_motion_and_history_saved_and_loaded_compare_equal(duffing_fmu, tmp_path):
    b = gearfmu.basins({"beta": 0.5, "F": 0.4}, x=(-1.0, 1.0), v=(-0.5, 0.5), num=(3, 2), plane=("q1_0", "q2_0"),
                       fmu=duffing_fmu, **RUN)
    back = round_trip(b, tmp_path / "b")
    assert all(a.points.shape[1] == 4 for a in back.attractors)  # type: ignore[attr-defined]
    assert all(a.state == "q1" and ("q1" in a.label or a.motion != "periodic") for a in back.attractors)  # type: ignore[attr-defined]
    c = gearfmu.census("F", [0.2, 0.6], {"beta": 0.5}, starts=3, fmu=duffing_fmu, **RUN)
    back = round_trip(c, tmp_path / "c")
    assert back.sweep.state == ("q1", "p1", "q2", "p2")  # type: ignore[attr-defined]
    m = gearfmu.classify({"beta": 0.5, "F": 0.4}, transient=100, record=8, fmu=duffing_fmu)
    assert round_trip(m, tmp_path / "m").points.shape == (8, 4)  # type: ignore[attr-defined]
    res = gearfmu.simulate({"beta": 0.5, "F": 0.4}, t_end=10.0, fmu=duffing_fmu)
    back = round_trip(res, tmp_path / "h")
    assert sorted(back.states) == ["p1", "p2", "q1", "q2"] and np.array_equal(back.state("q2"), res.states["q2"])  # type: ignore[attr-defined]
    with pytest.raises(KeyError, match="q1, p1, q2, p2"):
        res.state("x")


# ------------------------------------------------------------------------------ files of gearfmu 0.1

OLD = LEGACY / "0.1.0"


def test_basins_and_census_of_gearfmu_0_1_load_with_what_they_hold():
    old = Basins.load(OLD / "basins")
    new = gearfmu.basins({"s": 0.3, "dT": 20.0}, x=(-1.0, 1.0), v=(-1.0, 1.0), num=(3, 2), **RUN)
    assert np.array_equal(old.labels, new.labels) and np.array_equal(old.x, new.x) and np.array_equal(old.v, new.v)
    assert [x.names for x in old.grid.axes] == [x.names for x in new.grid.axes]
    for a, b in zip(old.attractors, new.attractors, strict=True):
        assert (a.id, a.motion, a.period, a.impacts, a.fraction) == (b.id, b.motion, b.period, b.impacts, b.fraction)
        assert np.allclose(a.points[0], b.points[0], rtol=1e-12, atol=0)  # the CSV held the first point only
    oc = gearfmu.load(OLD / "census")
    nc = gearfmu.census("s", [0.1, 0.3], {"dT": 20.0}, starts=3, **RUN)
    assert isinstance(oc, Census) and np.array_equal(oc.labels, nc.labels) and np.array_equal(oc.values, nc.values)
    assert_same(oc.sweep.grid.fields, nc.sweep.grid.fields)
    assert_same(oc.sweep.grid.axes, nc.sweep.grid.axes)
    assert [[a.label for a in row] for row in oc.attractors] == [[a.label for a in row] for row in nc.attractors]


def test_a_branch_curves_and_regimes_of_gearfmu_0_1_load_as_the_same_runs_today(branch):
    old = Branch.load(OLD / "branch")
    for name in ("values", "points", "multipliers", "stable", "impacts", "extremes"):
        assert np.array_equal(getattr(old, name), getattr(branch, name)), name
    assert_same(old.bifurcations, without_new_variables(copy.deepcopy(branch.bifurcations)))
    (curve,) = load_curves(OLD / "curves")
    f = next(f for f in branch.bifurcations if f.test == "grazing free")
    new = without_new_variables(boundary("grazing", "omega_h", "F_h", f, GRAZE, bounds=((1.2, 1.4), (0.02, 0.06))))
    fill_scaling_params([curve], [new])
    assert_same(curve, new)
    reg = gearfmu.load(OLD / "regimes")
    today = without_new_variables(gearfmu.regimes("omega_h", (1.2, 1.4), "F_h", (0.02, 0.06), GRAZE, seeds=0,
                                                  resolution=3))
    assert isinstance(reg, Regimes) and reg.seeds == [] and reg.overlay is None  # not in the old file
    assert_same(reg.regions, today.regions)
    fill_scaling_params(reg.curves, today.curves)
    assert_same(reg.curves, today.curves)


#: The variables SpurGearMesh 2.4.0 appended, at their start values: gearfmu 0.1's runs knew none of them (and ran
#: as these values do, eq. 6).
NEW_IN_2_4 = {"split_temperatures": 0.0, "gamma_2": 1.2e-5, "gamma_h": 1.2e-5, "dT_2": 50.0, "dT_h": 0.0}


def without_new_variables(result: object) -> object:
    """Drop NEW_IN_2_4 from every ``params`` dict in ``result`` (checking that each holds its start value)."""
    if isinstance(result, list | tuple):
        for item in result:
            without_new_variables(item)
    elif dataclasses.is_dataclass(result):
        for f in dataclasses.fields(result):
            value = getattr(result, f.name)
            if f.name == "params" and isinstance(value, dict):
                for k, start in NEW_IN_2_4.items():
                    if k in value:
                        assert value.pop(k) == start, k
            else:
                without_new_variables(value)
    return result


def fill_scaling_params(old: list, new: list) -> None:
    """gearfmu 0.1 did not write a grazing scaling's parameters: they load empty (never invented); copy today's."""
    for a, b in zip(old, new, strict=True):
        assert (a.scaling is None) == (b.scaling is None)
        if a.scaling is not None:
            assert a.scaling.params == {}
            a.scaling.params.update(b.scaling.params)


def test_probabilities_of_gearfmu_0_1_load_as_the_same_runs_today():
    old = Probability.load(OLD / "probability")
    new = probability("rattle", U, {**GRAZE, "omega_h": 1.3}, method="sample", n=16, jobs=1, **PROB)
    assert_same(old, new)
    old_map = ProbabilityMap.load(OLD / "probability_map")
    new_map = probability_map("rattle", U, "omega_h", [1.2, 1.4], "dT", [50.0, 100.0], {"s": 0.1}, method="sample",
                              n=8, jobs=1, **PROB)
    assert_same(old_map, new_map)


def test_load_names_what_it_cannot_read(tmp_path):
    with pytest.raises(FileNotFoundError, match="holds no result"):
        gearfmu.load(tmp_path)
    np.savez(tmp_path / "other.npz", a=np.arange(3))
    with pytest.raises(ValueError, match="no result file"):
        gearfmu.load(tmp_path / "other.npz")
    with pytest.raises(TypeError, match="not a result"):
        gearfmu.save({"a": 1}, tmp_path / "x")
    with pytest.raises(ValueError, match="not a Trace file"):
        Trace.load(OLD / "branch" / "branch.npz")
