"""A probability's runs: on a Dask cluster started from the command line that loses a worker, and resumed after
SIGKILL; sample by sample the same labels as a local run, byte-identical files."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from gearfmu.analysis.probability.estimate import Probability, probability

ARGS = ["rattle", "--uncertain", "F_h=uniform:0.02:0.06", "--set", "s=0.1", "--set", "omega_h=1.3", "--method",
        "sample", "--transient", "300", "--record", "32", "--seed", "3"]
LOCAL = {"transient": 300, "record": 32, "seed": 3, "method": "sample", "progress": False}
GEARFMU = [sys.executable, "-m", "gearfmu"]


def _wait_for(cond, timeout, what):
    t0 = time.monotonic()
    while not cond():
        if time.monotonic() - t0 > timeout:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(0.05)


def _chunks(out: Path) -> int:
    d = out / "chunks"
    return len(list(d.iterdir())) if d.exists() else 0


def _kill_group(p: subprocess.Popen) -> None:
    try:
        os.killpg(p.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    p.wait(timeout=30)


def test_resume_after_sigkill_gives_the_same_bytes(tmp_path):
    n = ["--n", "3072", "--jobs", "2"]
    whole = subprocess.run([*GEARFMU, "probability", *ARGS, *n, "--out", str(tmp_path / "whole")],
                           capture_output=True, text=True, timeout=600)
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "cut"
    p = subprocess.Popen([*GEARFMU, "probability", *ARGS, *n, "--out", str(out)], stdout=subprocess.DEVNULL,
                         stderr=subprocess.DEVNULL, start_new_session=True)
    _wait_for(lambda: _chunks(out) >= 2 or p.poll() is not None, 300, "the first chunks")
    _kill_group(p)
    assert not (out / "probability.npz").exists(), "the run ended before it was killed: make it longer"
    done = _chunks(out)
    again = subprocess.run([*GEARFMU, "probability", *ARGS, *n, "--resume", "--out", str(out)], capture_output=True,
                           text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert done >= 2
    for name in ("probability.npz", "probability.json"):
        assert (out / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name


@pytest.fixture
def cluster(tmp_path):
    pytest.importorskip("distributed")
    sched_file = tmp_path / "scheduler.json"
    procs = [subprocess.Popen(["dask", "scheduler", "--scheduler-file", str(sched_file), "--port", "0",
                               "--dashboard-address", ":0"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        _wait_for(sched_file.exists, 60, "the scheduler file")
        for _ in range(2):
            procs.append(subprocess.Popen(["dask", "worker", "--scheduler-file", str(sched_file), "--nworkers", "1",
                                           "--nthreads", "1", "--no-dashboard"], stdout=subprocess.DEVNULL,
                                          stderr=subprocess.DEVNULL, start_new_session=True))
        from distributed import Client

        with Client(scheduler_file=str(sched_file), timeout=60) as c:
            c.wait_for_workers(2, timeout=120)
        yield json.loads(sched_file.read_text())["address"], procs
    finally:
        for p in reversed(procs):
            _kill_group(p)


def test_a_cluster_from_the_command_line_that_loses_a_worker_gives_the_local_labels(tmp_path, cluster):
    address, procs = cluster
    out = tmp_path / "dask"
    p = subprocess.Popen([*GEARFMU, "probability", *ARGS, "--n", "2048", "--scheduler", address, "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    _wait_for(lambda: _chunks(out) >= 2 or p.poll() is not None, 300, "the first chunks on the cluster")
    assert p.poll() is None, "the run ended before a worker was killed: make it longer"
    _kill_group(procs[1])  # one worker (its nanny and process) dies in the middle of the run
    _, err = p.communicate(timeout=600)
    assert p.returncode == 0, err
    saved = Probability.load(out)
    labels, samples = saved.labels, saved.samples
    local = probability("rattle", {"F_h": "uniform:0.02:0.06"}, {"s": 0.1, "omega_h": 1.3}, n=2048, jobs=1, **LOCAL)
    assert np.array_equal(samples, local.samples)
    assert np.array_equal(labels, local.labels)
