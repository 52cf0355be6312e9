"""Benchmark: forcing periods integrated per second per core, in one run.

``python -m gearfmu.bench`` prints:

(a) the FMU through fmpy (a sweep with jobs=1),
(b) the same C model and integrator called directly (fmu_src/tools/bench_direct.c),
(c) scipy ``solve_ivp`` (DOP853, rtol 1e-9) doing the same job in pure Python
    (:func:`gearfmu.reference.variational_orbit`: state + two tangent vectors, restarted
    at every contact switch found by scipy's event location, Gram-Schmidt at each restart),

and the ratios a/b and a/c, plus the speed-up of 2 jobs over 1. All at rtol 1e-9
with the Lyapunov tangent vectors on. Timings are wall-clock on this machine.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .build import compile_flags, compiler, fmu_path, model_sources, source_dir
from .model import MESH
from .sweep import sweep

__all__ = ["main"]


def _direct_library(work: Path) -> ctypes.CDLL:
    src = source_dir()
    lib = work / "bench_direct.so"
    files = [src / f for f in model_sources("SpurGearMesh") if f != "fmi2_layer.c"]
    cmd = [compiler(), *compile_flags(), f"-I{src}", "-o", str(lib), str(src / "tools" / "bench_direct.c"),
           *map(str, files), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    dll = ctypes.CDLL(str(lib))
    dll.gf_bench_sweep.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_double), ctypes.c_int, ctypes.c_double,
                                   ctypes.c_int, ctypes.c_int, ctypes.POINTER(ctypes.c_double)]
    dll.gf_bench_sweep.restype = ctypes.c_int
    return dll


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table."""
    ap = argparse.ArgumentParser(prog="python -m gearfmu.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--values", type=int, default=200, help="sweep values (default 200)")
    ap.add_argument("--transient", type=int, default=1000, help="transient periods per value (default 1000)")
    ap.add_argument("--record", type=int, default=200, help="recorded periods per value (default 200)")
    ap.add_argument("--scipy-values", type=int, default=3,
                    help="values (spread over the sweep) run through scipy (default 3)")
    args = ap.parse_args(argv)

    values = np.linspace(0.0, 0.8, args.values)
    fixed = {MESH.dT: 50.0, MESH.rtol: 1e-9}
    per_value = args.transient + args.record
    periods = args.values * per_value
    fmu = fmu_path("SpurGearMesh")
    rows: list[tuple[str, float]] = []

    t = time.perf_counter()
    res = sweep(MESH.s, values, fixed, transient=args.transient, record=args.record, jobs=1, fmu=fmu, progress=False)
    a = periods / (time.perf_counter() - t)
    rows.append(("(a) FMU through fmpy, jobs=1", a))

    with tempfile.TemporaryDirectory() as tmp:
        dll = _direct_library(Path(tmp))
        lle = (ctypes.c_double * args.values)()
        vals = (ctypes.c_double * args.values)(*values)
        t = time.perf_counter()
        rc = dll.gf_bench_sweep(MESH.s.encode(), vals, args.values, 50.0, args.transient, args.record, lle)
        b = periods / (time.perf_counter() - t)
        if rc != 0:
            raise RuntimeError(f"bench_direct failed ({rc})")
    rows.append(("(b) C model + integrator, no FMI", b))
    same = np.allclose(np.array(lle), res.lambda_max[:, 0], rtol=0, atol=1e-12)

    from .fmu import GearFMU
    from .reference import variational_orbit

    with GearFMU(fmu) as g:
        p = g.model.resolve(fixed)
    t = time.perf_counter()
    picks = values[np.linspace(0, len(values) - 1, args.scipy_values).astype(int)]  # spread over the sweep
    for s in picks:
        variational_orbit(dict(p, **{MESH.s: float(s)}), per_value * 2 * np.pi)
    c = args.scipy_values * per_value / (time.perf_counter() - t)
    rows.append(("(c) scipy solve_ivp DOP853 (Python RHS)", c))

    t = time.perf_counter()
    sweep(MESH.s, values, fixed, transient=args.transient, record=args.record, jobs=2, fmu=fmu, progress=False)
    two = periods / (time.perf_counter() - t)
    rows.append(("(a) FMU through fmpy, jobs=2 (total)", two))

    print(f"SpurGearMesh benchmark: {args.values} values x ({args.transient} + {args.record}) periods, "
          f"rtol 1e-9, LLE on; {os.cpu_count()} cores; Python {sys.version.split()[0]}")
    print(f"{'path':44s} {'periods/s':>12s}")
    for name, speed in rows:
        print(f"{name:44s} {speed:12.0f}")
    print(f"a/b = {a / b:.3f}   a/c = {a / c:.0f}   2 jobs / 1 job = {two / a:.2f}")
    print(f"FMU and direct C give the same exponents: {same}")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
