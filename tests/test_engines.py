"""Other FMI engines run the FMU: OSP libcosim and fmutool -check."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gearfmu.fmi.fmu import GearFMU

STEP = 0.1
N = 400


def fmpy_trajectory(fmu_file, params):
    with GearFMU(fmu_file) as g:
        g.setup(params)
        xs = [g.get(["x"])[0]]
        for k in range(1, N):
            g.advance_to(k * STEP)
            xs.append(g.get(["x"])[0])
    return np.array(xs)


def test_libcosim_runs_the_fmu_and_matches_fmpy(fmu_file):
    libcosimpy = pytest.importorskip("libcosimpy")
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    assert libcosimpy
    log_output_level(CosimLogLevel.ERROR)
    params = {"s": 0.45, "dT": 0.0, "x0": 0.6, "v0": -0.5}
    execution = CosimExecution.from_step_size(int(round(STEP * 1e9)))  # libcosim counts nanoseconds
    slave = CosimLocalSlave(fmu_path=str(fmu_file), instance_name="gear")
    idx = execution.add_local_slave(slave)
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(idx)}
    for name, value in params.items():
        execution.real_initial_value(idx, refs[name], value)
    series = CosimObserver.create_time_series()
    execution.add_observer(series)
    series.start_time_series(idx, value_reference=refs["x"], variable_type=CosimVariableType.REAL)
    assert execution.simulate_until(int(round(N * STEP * 1e9)))
    times, steps, values = series.time_series_real_samples(idx, refs["x"], from_step=0, sample_count=N)
    n = len(values)
    assert n >= N - 1
    assert list(steps) == list(range(n))
    assert np.allclose(np.array(times) * 1e-9, np.arange(n) * STEP)
    np.testing.assert_allclose(values, fmpy_trajectory(fmu_file, params)[:n], rtol=0, atol=1e-12)


def fmutool() -> list[str]:
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    return [exe] if Path(exe).exists() else []


@pytest.mark.skipif(not fmutool(), reason="fmu-manipulation-toolbox is not installed")
def test_fmutool_check_passes(fmu_file):
    res = subprocess.run([*fmutool(), "-input", str(fmu_file), "-check"], capture_output=True, text=True)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    assert "compliant with FMI-2.0" in out
    assert "No semantic error" in out
    assert "ERROR" not in out
