"""Independent instances: interleaved and in threads."""

from concurrent.futures import ThreadPoolExecutor

import numpy as np

from gearfmu.fmi.fmu import GearFMU

PERIOD = 2 * np.pi
CASES = [
    {"s": 0.1, "dT": 50.0},
    {"s": 0.6, "dT": 42.0, "x0": 0.4},
    {"s": 0.75, "xi": 0.03},
    {"b": 0.0, "dT": 0.0, "omega_h": 2.0, "s": 0.1},
]


def alone(fmu_file, params, n=60):
    with GearFMU(fmu_file) as g:
        g.setup(params)
        rows = []
        for k in range(1, n + 1):
            g.advance_to(k * PERIOD)
            rows.append(g.get(["x", "v", "lyap_sum", "lyap_sum2"]))
        return np.array(rows)


def test_two_interleaved_instances_equal_each_alone(fmu_file):
    a_ref, b_ref = alone(fmu_file, CASES[1]), alone(fmu_file, CASES[2])
    with GearFMU(fmu_file, instance_name="a") as a, GearFMU(fmu_file, instance_name="b") as b:
        a.setup(CASES[1])
        b.setup(CASES[2])
        ra, rb = [], []
        for k in range(1, 61):
            a.advance_to(k * PERIOD)
            b.advance_to(k * PERIOD)
            ra.append(a.get(["x", "v", "lyap_sum", "lyap_sum2"]))
            rb.append(b.get(["x", "v", "lyap_sum", "lyap_sum2"]))
    assert np.array_equal(np.array(ra), a_ref)
    assert np.array_equal(np.array(rb), b_ref)


def test_four_threads_equal_serial_runs(fmu_file):
    serial = [alone(fmu_file, p, 200) for p in CASES]
    with ThreadPoolExecutor(max_workers=4) as pool:
        threaded = list(pool.map(lambda p: alone(fmu_file, p, 200), CASES))
    for s, t in zip(serial, threaded, strict=True):
        assert np.array_equal(s, t)


def test_instances_made_in_threads_leave_the_working_directory_alone(fmu_file):
    import os
    import sys

    cwd = os.getcwd()
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)  # switch threads often, so that loads interleave

    def make_and_close(_):
        for _ in range(10):
            with GearFMU(fmu_file) as g:
                g.setup({})

    try:
        with ThreadPoolExecutor(max_workers=8) as pool:
            list(pool.map(make_and_close, range(8)))
        now = os.getcwd()  # fmpy changes it while it loads a binary; afterwards it must be back
    except FileNotFoundError:
        now = "(deleted: the process was left inside a removed unzip folder)"
    finally:
        sys.setswitchinterval(interval)
        os.chdir(cwd)
    assert now == cwd
