"""Sweeps and maps: executors, follow/starts, chunked storage and resume after SIGKILL."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.grids.sweep import SweepResult, default_starts, rounded_grid

VALUES = np.linspace(0.3, 0.8, 20)
OPTS = {"transient": 300, "record": 64}


def same(a: SweepResult, b: SweepResult) -> bool:
    return (np.array_equal(a.poincare_x, b.poincare_x, equal_nan=True)
            and np.array_equal(a.poincare_v, b.poincare_v, equal_nan=True)
            and np.array_equal(a.lambda_max, b.lambda_max, equal_nan=True)
            and np.array_equal(a.period, b.period) and np.array_equal(a.motion, b.motion))


@pytest.fixture(scope="module")
def serial():
    return gearfmu.sweep("s", VALUES, {"dT": 20.0}, jobs=1, starts=2, **OPTS)


def test_shapes_and_metadata(serial):
    assert serial.poincare_x.shape == (20, 2, 64)
    assert serial.lambda_max.shape == serial.period.shape == serial.motion.shape == (20, 2)
    md = serial.metadata
    assert md["param"] == "s" and md["parameters"]["dT"] == 20.0 and len(md["fmu_sha256"]) == 64
    assert {"gearfmu", "fmpy"} <= set(md)
    assert np.array_equal(serial.starts, default_starts(2))


def test_two_jobs_equal_one(serial):
    assert same(serial, gearfmu.sweep("s", VALUES, {"dT": 20.0}, jobs=2, starts=2, **OPTS))


def test_dask_local_cluster_equals_local_run(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        res = gearfmu.sweep("s", VALUES, {"dT": 20.0}, starts=2, scheduler=client.scheduler.address, **OPTS)
    assert same(serial, res)


def test_follow_carries_the_state():
    v = [0.6, 0.6, 0.6]
    res = gearfmu.sweep("s", v, {"dT": 42.0}, follow=True, jobs=1, **OPTS)
    fresh = gearfmu.sweep("s", v, {"dT": 42.0}, follow=False, jobs=1, **OPTS)
    assert np.array_equal(fresh.poincare_x[0], fresh.poincare_x[1])  # same start, same run
    assert not np.array_equal(res.poincare_x[0], res.poincare_x[1])  # continued from the end of the first


def test_intervals_merge_labels(serial):
    ivs = serial.intervals()
    assert ivs[0].start == VALUES[0] and ivs[-1].stop == VALUES[-1]
    for a, b in zip(ivs, ivs[1:], strict=False):
        assert (a.motion, a.period) != (b.motion, b.period)


def test_map2d_shapes():
    m = gearfmu.map2d("dT", [20.0, 100.0, 180.0], "s", [0.1, 0.6], jobs=1, **OPTS)
    assert m.lambda_max.shape == (2, 3) and m.motion.shape == (2, 3)
    assert np.all(m.lambda_max[0] < 0)  # s = 0.1 is periodic at every temperature


def cli(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "gearfmu", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kw)


SWEEP = ["sweep", "s", "0.3", "0.8", "--num", "64", "--set", "dT=50", "--transient", "1000", "--record", "128",
         "--jobs", "1"]


def test_resume_after_sigkill_equals_uninterrupted_run(tmp_path):
    full, cut = tmp_path / "full", tmp_path / "cut"
    p = cli(*SWEEP, "--out", str(full))
    assert p.wait(timeout=300) == 0, p.stderr.read()

    p = cli(*SWEEP, "--out", str(cut), start_new_session=True)
    chunks = cut / "chunks"
    deadline = time.time() + 120
    while time.time() < deadline and len(list(chunks.glob("chunk_*.npz"))) < 2:
        time.sleep(0.01)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    done = len(list(chunks.glob("chunk_*.npz")))
    assert 2 <= done < 8, "the kill should land mid-run"
    assert not (cut / "sweep.npz").exists()

    again = cli(*SWEEP, "--out", str(cut))
    assert again.wait(timeout=300) != 0  # without --resume the directory is refused
    p = cli(*SWEEP, "--out", str(cut), "--resume")
    assert p.wait(timeout=300) == 0, p.stderr.read()
    for name in ("sweep.npz", "intervals.csv", "bifurcation.png"):
        assert (cut / name).read_bytes() == (full / name).read_bytes(), name


def test_resume_refuses_other_settings(tmp_path):
    gearfmu.sweep("s", [0.1, 0.2], {"dT": 50.0}, jobs=1, out=tmp_path, transient=10, record=4)
    with pytest.raises(ValueError, match="other settings"):
        gearfmu.sweep("s", [0.1, 0.2], {"dT": 60.0}, jobs=1, out=tmp_path, transient=10, record=4, resume=True)
    with pytest.raises(FileExistsError):
        gearfmu.sweep("s", [0.1, 0.2], {"dT": 50.0}, jobs=1, out=tmp_path, transient=10, record=4)


def test_resume_recomputes_damaged_and_foreign_chunks(tmp_path):
    """On --resume a truncated or foreign chunk is named on one line and recomputed."""
    args = dict(jobs=1, transient=20, record=8, progress=False)
    values = rounded_grid(0.1, 0.6, 24)  # 3 chunks of 8, the values the CLI runs
    full = gearfmu.sweep("s", values, {"dT": 50.0}, out=tmp_path / "full", **args)
    run = tmp_path / "full" / "chunks"
    other = gearfmu.sweep("s", values, {"dT": 80.0}, out=tmp_path / "other", **args)
    assert not same(full, other)
    (run / "chunk_000000.npz").write_bytes((run / "chunk_000000.npz").read_bytes()[:100])
    (run / "chunk_000002.npz").write_bytes((tmp_path / "other" / "chunks" / "chunk_000002.npz").read_bytes())
    cmd = [sys.executable, "-m", "gearfmu", "sweep", "s", "0.1", "0.6", "--num", "24", "--set", "dT=50",
           "--transient", "20", "--record", "8", "--jobs", "1", "--out", str(tmp_path / "full"), "--resume"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if "recomputing" in ln]
    assert len(lines) == 2 and "chunk_000000.npz" in lines[0] and "chunk_000002.npz" in lines[1]
    assert "truncated" in lines[0] and "another run" in lines[1] and "Traceback" not in res.stderr
    assert same(SweepResult.load(tmp_path / "full" / "sweep.npz"), full)


def test_bad_settings_write_nothing(tmp_path):
    """A value outside its range is refused before run.json or a chunk exists."""
    out = tmp_path / "run"
    with pytest.raises(ValueError, match="xi = -1 is invalid"):
        gearfmu.sweep("s", [0.1, 0.2], {"xi": -1.0}, jobs=1, out=out, transient=10, record=4)
    with pytest.raises(ValueError, match="omega_h = 0 is invalid"):
        gearfmu.sweep("omega_h", [0.0, 1.0], jobs=1, out=out, transient=10, record=4)
    with pytest.raises(KeyError, match="valid names: .*omega_h"):
        gearfmu.sweep("s", [0.1, 0.2], {"nosuch": 1.0}, jobs=1, out=out, transient=10, record=4)
    assert not (out / "run.json").exists() and not list(out.glob("chunks/*"))


def test_sweep_files(tmp_path):
    res = gearfmu.sweep("s", [0.1, 0.2, 0.3], {"dT": 50.0}, jobs=1, out=tmp_path, transient=50, record=8)
    loaded = SweepResult.load(tmp_path / "sweep.npz")
    assert same(res, loaded) and loaded.metadata == res.metadata
    with np.load(tmp_path / "sweep.npz") as z:
        assert {"axis0_names", "axis1_values", "field_section_x", "field_section_v", "field_exponents",
                "field_period", "field_motion", "message", "metadata", "form"} <= set(z.files)
    rows = Path(tmp_path / "intervals.csv").read_text().splitlines()
    assert rows[0] == "start,stop,motion,period" and rows[1].endswith("periodic,1")


def test_fmu_errors_cross_process_boundaries():
    import pickle

    from gearfmu.fmi.fmu import FMUError

    err = FMUError("fmi2SetReal", 3, ["xi = -1 is invalid"])
    back = pickle.loads(pickle.dumps(err))
    assert isinstance(back, FMUError) and back.messages == err.messages and str(back) == str(err)
    # thermal interference inside a worker comes back as the FMU's message, recorded per value
    res = gearfmu.sweep("s", np.linspace(0.1, 0.5, 20), {"b_c": 1e-4, "dT": 150.0}, jobs=2, transient=5, record=4)
    assert set(res.motion[:, 0]) == {"invalid"}
    assert "closed the backlash" in res.message[0, 0]


def thermal_limit(b: float = 0.5, b_c: float = 0.2, gamma: float = 1.2e-5, m: float = 5.0, z: int = 60,
                  alpha: float = np.radians(20)) -> float:
    """Independent root of eq. (6): the dT at which the thermal reduction equals the backlash 2 b b_c."""
    from scipy.optimize import brentq

    def excess(dt: float) -> float:
        e = dt * gamma
        return e * (1 + e) * m * np.pi + m * e * z * np.sin(alpha) / 2 - 2 * b * b_c

    return brentq(excess, 0.0, 1e4, xtol=1e-12)


def test_invalid_points_are_recorded_and_the_sweep_goes_on(tmp_path):
    """DT beyond the interference limit is 'invalid' with its message; the rest runs."""
    limit = thermal_limit()
    assert 240 < limit < 260
    values = np.linspace(200.0, 300.0, 11)
    res = gearfmu.sweep("dT", values, jobs=2, transient=20, record=8, out=tmp_path / "run")
    bad = values > limit
    assert np.array_equal(res.motion[:, 0] == "invalid", bad)
    assert all(m not in ("", "invalid") for m in res.motion[~bad, 0])
    count, first = res.invalid()
    assert count == bad.sum()
    assert "thermal interference" in first and "dT = 250 K" in first
    assert f"largest admissible dT for this gear is {limit:.6g} K" in first
    assert np.all(np.isnan(res.lambda_max[bad, 0])) and np.all(np.isfinite(res.lambda_max[~bad, 0]))
    # the file keeps them, and the intervals name them
    again = gearfmu.SweepResult.load(tmp_path / "run" / "sweep.npz")
    assert np.array_equal(again.message, res.message)
    assert res.intervals()[-1].motion == "invalid"
    assert "invalid" in (tmp_path / "run" / "intervals.csv").read_text()
