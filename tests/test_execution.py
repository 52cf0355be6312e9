"""Settings and Execution objects, typed chunks, executors, the scheduling loop (settings, execution, grid)."""

import sys
from pathlib import Path

import numpy as np
import pytest

from gearfmu.analysis.grids.workers import Classify
from gearfmu.analysis.settings import Settings, split_options
from gearfmu.engine.execution import Execution, make_executor
from gearfmu.engine.grid import Chunk, run_chunk, run_chunks
from gearfmu.engine.store import ChunkStore
from gearfmu.fmi.fmu import load_model


def test_settings_validate_and_serialize():
    one_window = {"transient": 1000, "record": 256, "max_period": 64, "ptol": 1e-6, "chaos_margin": 2e-3}
    assert Settings(settle=False).as_dict() == one_window
    assert Settings().as_dict() == {**one_window, "settle": True, "settle_cap": 16000, "settle_aperiodic": 10000}
    with pytest.raises(ValueError, match="record >= 2"):
        Settings(record=1)


def test_split_options_overrides_and_names_the_valid_ones():
    s, e = split_options(Settings(transient=5), Execution(jobs=3), {"record": 9, "out": "D"})
    assert (s.transient, s.record, e.jobs, e.out) == (5, 9, 3, "D")
    with pytest.raises(TypeError, match="unknown option.*valid: .*jobs"):
        split_options(None, None, {"job": 2})


def test_chunk_result_round_trip(tmp_path, fmu_file, defaults):
    st = Settings(transient=20, record=4)
    chunk = _chunk(fmu_file, defaults, 0, (0.3, 0.31), (0.0, 0.0), st)
    r = run_chunk(str(fmu_file), chunk)
    store = ChunkStore(tmp_path, {"analysis": "test"}, False, False)
    store.save(0, r, chunk.values)
    back = ChunkStore(tmp_path, {"analysis": "test"}, True, False).load(0, chunk.values)
    assert back is not None and all(np.array_equal(r[k], back[k]) for k in r)


def _chunk(fmu_file, defaults, index, values, state, st, points=True, **kw):
    fixed = {k: v for k, v in defaults.items() if k != "s"}
    worker = Classify(points=points)
    return Chunk(index, ("s",), tuple((v,) for v in values), fixed, worker, st,
                 worker.fields(load_model(fmu_file), st), state=state, **kw)


def test_executor_choice():
    assert type(make_executor(1, None, 10)).__name__ == "_Serial"
    assert type(make_executor(4, None, 1)).__name__ == "_Serial"
    pool = make_executor(2, None, 10)
    try:
        assert type(pool).__name__ == "_Pool" and pool.capacity == 4
    finally:
        pool.shutdown()


def test_follow_chain_starts_from_the_predecessor(fmu_file, defaults):
    st = Settings(transient=50, record=4)
    a = _chunk(fmu_file, defaults, 0, (0.3, 0.31), (0.0, 0.0), st, follow=True, slot=(0, 0))
    b = _chunk(fmu_file, defaults, 1, (0.32,), (9.0, 9.0), st, follow=True, after=0, slot=(0, 2))
    res = run_chunks([a, b], fmu_file, Execution(jobs=1, progress=False), None, "test")
    direct = run_chunk(str(fmu_file), _chunk(fmu_file, defaults, 1, (0.32,), tuple(res[0]["final"]), st,
                                             follow=True))
    assert np.array_equal(res[1]["section_x"], direct["section_x"])


def test_map_chunks_ship_no_points(fmu_file, defaults):
    res = run_chunk(str(fmu_file), _chunk(fmu_file, defaults, 0, (0.3,), (0.0, 0.0),
                                          Settings(transient=20, record=8), points=False))
    assert not any(k.startswith("section_") for k in res) and np.isfinite(res["exponents"]).all()


def _proc_stat(pid: int) -> list[str] | None:
    """Fields of /proc/PID/stat after the command name (state first), or None when it is gone."""
    try:
        return (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return None


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_workers_exit_when_the_master_is_killed(tmp_path):
    import signal
    import subprocess
    import time

    script = tmp_path / "run.py"
    script.write_text("import numpy as np, gearfmu\n"
                      "gearfmu.sweep('s', np.linspace(0, 0.8, 4000), {}, transient=3000, record=200, jobs=2,"
                      " progress=False)\n")
    master = subprocess.Popen([sys.executable, str(script)])
    workers: list[int] = []
    for _ in range(150):  # wait for the pool's two workers
        time.sleep(0.1)
        workers = [int(d.name) for d in Path("/proc").iterdir()
                   if d.name.isdigit() and (st := _proc_stat(int(d.name))) and int(st[1]) == master.pid]
        if len(workers) >= 2:
            break
    assert len(workers) >= 2, "the pool did not start"
    master.send_signal(signal.SIGKILL)
    master.wait()
    deadline = time.time() + 10
    alive = workers
    while alive and time.time() < deadline:
        time.sleep(0.2)
        alive = [w for w in workers if (st := _proc_stat(w)) is not None and st[0] != "Z"]
    assert not alive, f"workers {alive} outlived their master"
