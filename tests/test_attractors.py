"""Basins of attraction and attractor census (gearfmu.analysis.attractors)."""

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.attractors import Basins, basins, census, identify
from gearfmu.analysis.orbits.periodic import periodic_orbit

POINT = {"s": 0.6, "dT": 50.0}  # Fig. 6's coexisting period-1 and period-3 attractors
GRID = dict(num=(12, 10), transient=400, record=48, progress=False)


@pytest.fixture(scope="module")
def grid(fmu_file):
    return basins(POINT, jobs=1, fmu=fmu_file, **GRID)


def test_basins_find_both_attractors_of_a_multistart_sweep(grid, fmu_file):
    res = gearfmu.sweep("s", [0.6], {"dT": 50.0}, starts=16, transient=400, record=48, jobs=1, fmu=fmu_file,
                        progress=False)
    seen = {(str(m), int(p)) for m, p in zip(res.motion[0], res.period[0], strict=True)}
    assert seen == {("periodic", 1), ("periodic", 3)}  # the sweep's starts see two attractors
    kinds = sorted((a.motion, a.period) for a in grid.attractors)
    assert kinds == [("periodic", 1), ("periodic", 3)]
    assert sum(a.fraction for a in grid.attractors) == pytest.approx(1.0)
    assert grid.labels.shape == (10, 12) and set(np.unique(grid.labels)) == {a.id for a in grid.attractors}
    for a in grid.attractors:
        assert a.impacts == "drive" and np.mean(grid.labels == a.id) == pytest.approx(a.fraction)


def test_attractors_are_the_orbits_newton_finds(grid, fmu_file):
    for a in grid.attractors:
        o = periodic_orbit(POINT, period=a.period, guess=a.points[0], fmu=fmu_file)
        assert o.stable and np.max(np.abs(o.points[0] - a.points[0])) < 1e-5


def test_labels_identical_with_two_jobs_and_dask(grid, fmu_file, tmp_path):
    two = basins(POINT, jobs=2, fmu=fmu_file, out=tmp_path / "b2", **GRID)
    assert np.array_equal(two.labels, grid.labels)
    assert (tmp_path / "b2" / "basins.npz").is_file() and (tmp_path / "b2" / "attractors.csv").is_file()
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        dask = basins(POINT, scheduler=client, fmu=fmu_file, **GRID)
    assert np.array_equal(dask.labels, grid.labels)


def test_basins_resume(fmu_file, tmp_path):
    first = basins(POINT, jobs=1, fmu=fmu_file, out=tmp_path / "r", **GRID)
    again = basins(POINT, jobs=1, fmu=fmu_file, out=tmp_path / "r", resume=True, **GRID)
    assert np.array_equal(first.labels, again.labels)
    assert isinstance(again, Basins)


def test_identify_groups_cycles_up_to_a_shift_and_chaotic_clouds_by_overlap():
    rng = np.random.default_rng(0)
    cyc = np.array([[0.1, 0.2], [0.5, -0.3], [0.9, 0.0]])
    shifted = [np.tile(np.roll(cyc, -k, axis=0), (4, 1)) for k in range(3)]  # one P3 cycle, three phases
    cloud = rng.uniform(-1, 1, (12, 2))
    same_cloud = cloud[::-1] + 1e-4 * rng.standard_normal(cloud.shape)  # the same chaotic set, other order
    other_cloud = rng.uniform(3, 4, (12, 2))
    pts = np.stack([*shifted, cloud, same_cloud, other_cloud, np.full((12, 2), np.nan)])
    motion = np.array(["periodic"] * 3 + ["chaotic"] * 3 + ["unbounded"])
    period = np.array([3, 3, 3, 0, 0, 0, 0])
    labels, groups = identify(pts, motion, period, np.zeros(7))
    assert labels[0] == labels[1] == labels[2]
    assert labels[3] == labels[4] != labels[5]
    assert len(groups) == 4 and groups[labels[6]]["motion"] == "unbounded"


def test_census_counts_attractors_per_value(fmu_file, tmp_path):
    c = census("s", [0.45, 0.6], {"dT": 50.0}, starts=16, transient=400, record=48, jobs=1, fmu=fmu_file,
               progress=False, out=tmp_path)
    assert [len(row) for row in c.attractors] == [1, 2]
    for row in c.attractors:
        assert sum(a.fraction for a in row) == pytest.approx(1.0)
    p1_ids = {a.id for row in c.attractors for a in row if a.period == 1}
    assert len(p1_ids) == 1  # the period-1 attractor keeps its id from one value to the next
    assert (tmp_path / "census.npz").is_file() and (tmp_path / "attractors.csv").is_file()
