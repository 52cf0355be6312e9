"""The orbit analyses on the grid engine: the regimes' phases and a curve's two directions as engine tasks give the
same result on any number of jobs, and a regimes run killed with SIGKILL resumes to the same bytes."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gearfmu.analysis.orbits.boundaries import boundary
from gearfmu.analysis.orbits.periodic import ContinuationOptions, continuation, periodic_orbit
from gearfmu.analysis.orbits.regimes import orbit_regions, regimes
from gearfmu.engine.execution import Execution
from gearfmu.engine.trace import Trace

BOX = ("omega_h", (0.6, 1.5), "F_h", (0.02, 0.14))
FIXED = {"s": 0.1, "dT": 50.0}
GEARFMU = [sys.executable, "-m", "gearfmu"]
CLI = ["regimes", "omega_h", "0.6", "1.5", "F_h", "0.02", "0.14", "--set", "s=0.1", "--set", "dT=50",
       "--resolution", "25", "--seeds", "2", "--jobs", "2"]


def _same_curves(a, b):
    assert len(a) == len(b)
    for c, d in zip(a, b, strict=True):
        assert (c.kind, c.test, c.stopped) == (d.kind, d.test, d.stopped)
        for name in ("p1", "p2", "points", "multipliers", "extremes"):
            np.testing.assert_array_equal(getattr(c, name), getattr(d, name), err_msg=name)
        assert [(s.kind, s.p1, s.p2) for s in c.special] == [(s.kind, s.p1, s.p2) for s in d.special]


def test_a_trace_travels_as_text_bit_for_bit():
    cols = {"a": np.array([1 / 3, np.nan, -0.0]), "m": np.array([1 + 2j, np.inf, -1j]), "s": np.array(["x", "yz", ""])}
    t = Trace(cols, {"k": [0.1, None]}, (Trace({"z": np.arange(6.0).reshape(2, 3)}),))
    u = Trace.from_text(t.to_text())
    for k, v in t.columns.items():
        assert u.columns[k].dtype == v.dtype and u.columns[k].tobytes() == v.tobytes()
    assert u.metadata == t.metadata and u.parts[0].columns["z"].tobytes() == t.parts[0].columns["z"].tobytes()


def test_a_curve_followed_both_ways_side_by_side_is_the_same_curve():
    start = [f for f in continuation("F_h", 0.05, 0.25, {**FIXED, "omega_h": 1.0}).bifurcations
             if f.kind == "period-doubling"][0]
    kw = dict(bounds=((0.2, 3.0), (0.0, 0.6)), options=ContinuationOptions(max_points=40, tol=1e-11))
    here = boundary("period-doubling", "omega_h", "F_h", start, FIXED, **kw)
    engine = boundary("period-doubling", "omega_h", "F_h", start, FIXED, execution=Execution(jobs=2, progress=False),
                      **kw)
    _same_curves([here], [engine])


def test_regimes_are_the_same_on_one_and_two_jobs():
    one = regimes(*BOX, FIXED, resolution=15, seeds=1, execution=Execution(jobs=1, progress=False))
    two = regimes(*BOX, FIXED, resolution=15, seeds=1, execution=Execution(jobs=2, progress=False))
    assert one.curves, "the box has curves"
    _same_curves(one.curves, two.curves)
    np.testing.assert_array_equal(one.regions.labels, two.regions.labels)
    np.testing.assert_array_equal(one.regions.points, two.regions.points)
    assert one.skipped == two.skipped
    assert [f.value for f in one.seeds] == [f.value for f in two.seeds]


def test_the_orbit_grid_follows_rows_from_the_first_column():
    xs, ys = np.linspace(0.6, 1.5, 7), np.linspace(0.02, 0.14, 5)
    g = orbit_regions("omega_h", xs, "F_h", ys, FIXED, execution=Execution(jobs=2, progress=False))
    assert g.labels.shape == (5, 7) and np.all(np.isfinite(g.points))
    # each cell of the first column is the orbit continued from the cell below, each other cell from its left
    for (i, j), (k, m) in [((1, 0), (0, 0)), ((4, 0), (3, 0)), ((2, 1), (2, 0)), ((3, 6), (3, 5))]:
        o = periodic_orbit({**FIXED, "omega_h": float(xs[j]), "F_h": float(ys[i])}, 1, g.points[k, m], 1e-10,
                           max_iter=25)
        np.testing.assert_allclose(o.state, g.points[i, j], rtol=0, atol=1e-9)
        assert float(np.max(np.abs(o.multipliers))) == pytest.approx(g.mu_max[i, j], abs=1e-8)


def _pieces(out: Path) -> int:
    return len(list(out.glob("chunks/*/chunks/*.npz")))


def test_a_regimes_run_killed_with_sigkill_resumes_to_the_same_bytes(tmp_path):
    whole = subprocess.run([*GEARFMU, *CLI, "--out", str(tmp_path / "whole")], capture_output=True, text=True,
                           timeout=600)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "cut"
    p = subprocess.Popen([*GEARFMU, *CLI, "--out", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                         start_new_session=True)
    t0 = time.monotonic()
    while _pieces(out) < 4 and p.poll() is None:
        assert time.monotonic() - t0 < 300, "no piece of the run was stored"
        time.sleep(0.02)
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait(timeout=30)
    if (out / "regimes.npz").exists():
        pytest.fail("the run ended before it was killed: make it longer")
    done = _pieces(out)
    refused = subprocess.run([*GEARFMU, *CLI, "--out", str(out)], capture_output=True, text=True, timeout=600)
    assert refused.returncode != 0 and "--resume" in refused.stderr
    again = subprocess.run([*GEARFMU, *CLI, "--resume", "--out", str(out)], capture_output=True, text=True,
                           timeout=600)
    assert again.returncode == 0, again.stderr
    assert done >= 4 and _pieces(out) > done
    for name in ("regimes.npz", "curves.npz", "curves.csv"):
        assert (out / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name


def test_doubled_branches_continued_on_the_engine_are_the_same_branches():
    here = continuation("s", 0.1, 0.8, {"dT": 50.0}, switch=True)
    engine = continuation("s", 0.1, 0.8, {"dT": 50.0}, switch=True, execution=Execution(jobs=2, progress=False))
    assert len(here.children) == len(engine.children) == 1
    for a, b in zip(here.children, engine.children, strict=True):
        for name in ("values", "points", "multipliers", "stable", "extremes"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
        assert [(f.kind, f.value) for f in a.bifurcations] == [(f.kind, f.value) for f in b.bifurcations]
        assert (a.stopped, a.period, a.params) == (b.stopped, b.period, b.params)


def test_regimes_on_a_dask_cluster_are_the_same_as_on_one_job():
    distributed = pytest.importorskip("distributed")
    kw = dict(resolution=11, seeds=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl, \
            distributed.Client(cl) as client:
        dask = regimes(*BOX, FIXED, execution=Execution(scheduler=client, progress=False), **kw)
    one = regimes(*BOX, FIXED, execution=Execution(jobs=1, progress=False), **kw)
    _same_curves(one.curves, dask.curves)
    np.testing.assert_array_equal(one.regions.labels, dask.regions.labels)
    np.testing.assert_array_equal(one.regions.points, dask.regions.points)
