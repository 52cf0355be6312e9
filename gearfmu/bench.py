"""Benchmark: forcing periods integrated per second per core, every path in one run.

``python -m gearfmu.bench`` prints, for the same SpurGearMesh sweep (``--values`` values of ``s``, each
``--transient`` periods in one doStep and then ``--record`` periods one by one, Lyapunov tangent vectors on):

- (a) the FMU through fmpy (a sweep with jobs=1; semi-analytic integrator, the default ``method = 0``; the
  classify worker asks for the Lyapunov vectors only, ``tangents = 1``),
- (a0) the same grid with the section-points worker (no tangent vectors, ``tangents = 0``),
- (b) the same C model and integrator called directly (fmu_src/tools/bench_direct.c, same compiler flags;
  tangents = 1, and (b0) tangents = 0),
- (c) scipy ``solve_ivp`` (DOP853, rtol 1e-9) doing the same job in pure Python
  (:func:`gearfmu.reference.variational_orbit`: state + two tangent vectors, restarted at every contact
  switch found by scipy's event location, Gram-Schmidt at each restart),
- (d) the FMU with ``method = 1`` (DOP853 with event location, rtol 1e-9),

the ratios a/b, a/c and a/d, the share of (a)'s time spent outside the model and integrator (FMI layer,
fmpy, Python), the speed-up of 2 jobs over 1, and (e) SpurGearPair (DOP853, no tangent vectors) through
fmpy in mesh periods per second. With ``--baseline-mesh OLD.fmu`` (SpurGearMesh built from an earlier commit)
row (a) is also run on OLD.fmu, and (a) and (a0) are given as ratios to it. Timings are wall-clock on this
machine; every row but (c) is repeated ``--repeat`` times, interleaved, and the best of each is reported
(the machine's noise only ever slows a run down). (c) and (d) run on values spread over the sweep (their
rates are per period, so they compare directly). Last, the attractor tools: a one-parameter continuation, one
period-doubling curve of 200 points in two parameters (one core), the regimes of a box and a census of 64
starts x 40 values each on one job and on two (their pieces on the grid engine), the work of an exact
probability against sampling it, and a basins grid (2 jobs). ``--low-speed`` (also part of the full run): the
template gear file's gear (m 4 mm, z 23/67, 900 N m) at 300, 10 and 1 rpm, ΔT 40 K: a classify with the default
settings (settled, run lengths scaled by the damping time) and the cost per natural period of the semi-analytic
integrator (a fixed run on prepared tables), 300 rpm being a speed the 256-sub-interval tables of SpurGearMesh
2.3.0 already ran.
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import os
import platform
import subprocess
import sys
import tempfile
import time
import tomllib
from collections.abc import Callable
from pathlib import Path

import numpy as np

from .analysis.attractors import basins, census
from .analysis.grids.sweep import sweep
from .analysis.grids.workers import Sections
from .analysis.labels.single import classify
from .analysis.orbits.boundaries import boundary
from .analysis.orbits.periodic import ContinuationOptions, continuation
from .analysis.orbits.regimes import regimes
from .analysis.probability.estimate import probability
from .analysis.settings import Settings
from .engine.execution import Execution
from .engine.grid import Axis, Grid, run_grid
from .fmi.build import c_sources, compile_flags, compiler, fmu_path, include_flags, source_dir
from .fmi.fmu import GearFMU, WorkLimitReached
from .fmi.model import MESH, PAIR
from .gear import TEMPLATE, read_gear
from .reference import variational_orbit

__all__ = ["main"]

#: SpurGearPair job of row (e): light load near the mesh resonance (teeth separate and rattle), 2 s.
PAIR_JOB = {PAIR.w_1_0: 1450.0, PAIR.w_2_0: 725.0, PAIR.tau_1: 10.0, PAIR.tau_2: 20.0}
PAIR_T, PAIR_STEP = 2.0, 1e-4


def _direct_library(work: Path) -> ctypes.CDLL:
    src = source_dir()
    lib = work / "bench_direct.so"
    files = [f for f in c_sources("SpurGearMesh") if f.name not in ("fmi2_layer.c", "instance.c")]
    cmd = [compiler(), *compile_flags(), *include_flags(), "-o", str(lib), str(src / "tools" / "bench_direct.c"),
           *map(str, files), "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    dll = ctypes.CDLL(str(lib))
    dll.gf_bench_sweep.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_double), ctypes.c_int, ctypes.c_double,
                                   ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.POINTER(ctypes.c_double)]
    dll.gf_bench_sweep.restype = ctypes.c_int
    return dll


def _spread(values: np.ndarray, n: int) -> np.ndarray:
    return values[np.linspace(0, len(values) - 1, max(1, min(n, len(values)))).astype(int)]


def _timed(fn: Callable[[], object]) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def _pair_periods(g: GearFMU) -> float:
    """Run the SpurGearPair job on an open instance; return the mesh periods it covered.

    doSteps of PAIR_STEP through the C recording loop, reading phi_1 after each (a master's exchange).
    """
    g.setup(PAIR_JOB)
    real, _, _ = g.sampler([PAIR.phi_1])(PAIR_STEP, round(PAIR_T / PAIR_STEP))
    return float(g.model.resolve(None)[PAIR.z1] * real[-1, 0] / (2 * np.pi))


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the table.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status.
    """
    ap = argparse.ArgumentParser(prog="python -m gearfmu.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--values", type=int, default=1000, help="sweep values (default 1000)")
    ap.add_argument("--transient", type=int, default=1000, help="transient periods per value (default 1000)")
    ap.add_argument("--record", type=int, default=200, help="recorded periods per value (default 200)")
    ap.add_argument("--scipy-values", type=int, default=3,
                    help="values (spread over the sweep) run through scipy (default 3)")
    ap.add_argument("--dop853-values", type=int, default=20,
                    help="values (spread over the sweep) run with method = 1 (default 20)")
    ap.add_argument("--repeat", type=int, default=3, help="repetitions of the fast paths, best reported (default 3)")
    ap.add_argument("--basins", type=int, default=200, metavar="N",
                    help="grid of the timed basins run (N x N initial states, 2 jobs; 0: skip; default 200)")
    ap.add_argument("--baseline-mesh", type=Path, default=None, metavar="FMU",
                    help="another SpurGearMesh.fmu (e.g. built from an earlier commit) timed on row (a)'s job")
    ap.add_argument("--baseline-pair", type=Path, default=None, metavar="FMU",
                    help="another SpurGearPair.fmu (e.g. built from an earlier commit) timed on row (e)'s job")
    ap.add_argument("--low-speed", action="store_true",
                    help="only the low-speed row: classify and the cost per natural period at 300, 10 and 1 rpm")
    ap.add_argument("--work-limit", action="store_true",
                    help="only time doSteps that run into the default max_steps_per_call (about 10 s each)")
    args = ap.parse_args(argv)
    if args.work_limit:
        return _work_limit_timings()
    if args.low_speed:
        _low_speed_timings()
        return 0

    values = np.linspace(0.0, 0.8, args.values)
    fixed = {MESH.dT: 50.0, MESH.rtol: 1e-9}
    per_value = args.transient + args.record
    periods = args.values * per_value
    fmu = fmu_path("SpurGearMesh")
    run = dict(transient=args.transient, record=args.record, settle=False, progress=False)  # fixed work: one window
    with tempfile.TemporaryDirectory() as tmp, contextlib.ExitStack() as stack:
        dll = _direct_library(Path(tmp))
        lle = (ctypes.c_double * args.values)()
        vals = (ctypes.c_double * args.values)(*values)

        def direct(tangents: int) -> None:
            if dll.gf_bench_sweep(MESH.s.encode(), vals, args.values, 50.0, tangents, args.transient, args.record,
                                  lle):
                raise RuntimeError("bench_direct failed")

        res = sweep(MESH.s, values, fixed, jobs=1, fmu=fmu, **run)  # warm-up: builds, extracts, loads everything
        jobs = _jobs(args, stack, values, fixed, run, direct)
        best: dict[str, float] = {}
        for _ in range(max(1, args.repeat)):
            for key, (fn, work) in jobs.items():
                best[key] = max(best.get(key, 0.0), work / _timed(fn))
        direct(1)
        same = np.allclose(np.array(lle), res.lambda_max[:, 0], rtol=0, atol=1e-12)

    with GearFMU(fmu) as g:
        p = g.model.resolve(fixed)
    picks = _spread(values, args.scipy_values)
    c = len(picks) * per_value / _timed(
        lambda: [variational_orbit(dict(p, **{MESH.s: float(s)}), per_value * 2 * np.pi) for s in picks])
    print(f"SpurGearMesh benchmark: {args.values} values x ({args.transient} + {args.record}) periods, "
          f"rtol 1e-9; best of {args.repeat}; {os.cpu_count()} cores, {platform.machine()}, "
          f"{platform.processor() or platform.system()}; Python {sys.version.split()[0]}; {periods} periods a row")
    _print_rows(best, c, args)
    print(f"FMU and direct C give the same exponents: {same}")
    _attractor_timings(args.basins)
    _low_speed_timings()
    return 0


def _low_speed_timings() -> None:
    """Time a classify and the integrator's cost per natural period at 300, 10 and 1 rpm on the template gear."""
    gear = read_gear(tomllib.loads(TEMPLATE))
    cells = []
    for rpm in (300, 10, 1):
        p = gear.params(speed=f"{rpm} rpm", dT="40 K")
        period = 2 * np.pi / p[MESH.omega_h]
        t = time.perf_counter()
        m = classify(p)
        t_classify = time.perf_counter() - t
        periods = max(2, round(200 * 243.3 / period))  # about 7700 natural periods at each speed
        with GearFMU() as g:
            g.setup({**p, g.model.roles.tangents: 1})  # the tables are built here
            g.advance(period)
            t = time.perf_counter()
            g.advance(periods * period)  # on prepared tables
            per_natural = (time.perf_counter() - t) / (periods * period / (2 * np.pi)) * 1e6
        cells.append(f"{rpm} rpm: classify {t_classify:.2f} s ({m.motion} {m.period or ''}, {m.transient} + "
                     f"{len(m.points)} periods), {per_natural:.2f} us per natural period")
    print("low speed, the template gear (m 4 mm, z 23/67, 900 N m, dT 40 K), one core: " + "; ".join(cells))


def _jobs(args: argparse.Namespace, stack: contextlib.ExitStack, values: np.ndarray, fixed: dict[str, float],
          run: dict[str, object], direct: Callable[[int], None]) -> dict[str, tuple[Callable[[], object], float]]:
    """Return the timed jobs by key: (function, work in periods or mesh periods)."""
    per_value = args.transient + args.record
    periods = len(values) * per_value
    fmu = fmu_path("SpurGearMesh")
    dop_values = _spread(values, args.dop853_values)
    pair_fmu = stack.enter_context(GearFMU(fmu_path("SpurGearPair")))
    mesh_periods = _pair_periods(pair_fmu)
    sections = Grid((Axis.of(MESH.s, values),))
    st = Settings(transient=args.transient, record=args.record, settle=False)
    jobs: dict[str, tuple[Callable[[], object], float]] = {
        "fmu": (lambda: sweep(MESH.s, values, fixed, jobs=1, fmu=fmu, **run), periods),
        "sections": (lambda: run_grid(sections, Sections(), fixed, fmu=fmu, settings=st,
                                      execution=_serial()), periods),
        "direct": (lambda: direct(1), periods),
        "direct0": (lambda: direct(0), periods),
        "dop853": (lambda: sweep(MESH.s, dop_values, {**fixed, MESH.method: 1}, jobs=1, fmu=fmu, **run),
                   len(dop_values) * per_value),
        "two jobs": (lambda: sweep(MESH.s, values, fixed, jobs=2, fmu=fmu, **run), periods),
        "pair": (lambda: _pair_periods(pair_fmu), mesh_periods),
    }
    if args.baseline_mesh:
        jobs["baseline fmu"] = (lambda: sweep(MESH.s, values, fixed, jobs=1, fmu=args.baseline_mesh, **run),
                                periods)
    if args.baseline_pair:
        base_fmu = stack.enter_context(GearFMU(args.baseline_pair))
        jobs["baseline pair"] = (lambda: _pair_periods(base_fmu), _pair_periods(base_fmu))
    return jobs


def _serial() -> object:
    return Execution(jobs=1, progress=False)


def _print_rows(best: dict[str, float], c: float, args: argparse.Namespace) -> None:
    a, b, d, two = best["fmu"], best["direct"], best["dop853"], best["two jobs"]
    rows = [("(a) FMU through fmpy, jobs=1 (semi-analytic, tangents=1)", a),
            ("(a0) sweep without tangents (section points, tangents=0)", best["sections"]),
            ("(b) C model + integrator, no FMI (tangents=1)", b),
            ("(b0) C model + integrator, no FMI (tangents=0)", best["direct0"]),
            ("(c) scipy solve_ivp DOP853 (Python RHS)", c),
            ("(d) FMU through fmpy, method=1 (DOP853)", d),
            ("(a) FMU through fmpy, jobs=2 (total)", two)]
    if "baseline fmu" in best:
        rows.append((f"(a) on {args.baseline_mesh.name} (--baseline-mesh)", best["baseline fmu"]))
    print(f"{'path':58s} {'periods/s':>12s}")
    for name, speed in rows:
        print(f"{name:58s} {speed:12.0f}")
    print(f"a/b = {a / b:.3f}   a/c = {a / c:.0f}   a/d = {a / d:.1f}   2 jobs / 1 job = {two / a:.2f}")
    if "baseline fmu" in best:
        base = best["baseline fmu"]
        print(f"against {args.baseline_mesh}: (a) {a / base:.2f}x, (a0) {best['sections'] / base:.2f}x its row (a)")
    print(f"share of (a)'s time outside the model and integrator: {100 * max(0.0, 1 - a / b):.0f} %")
    print(f"(e) SpurGearPair FMU (DOP853), doSteps from the C loop: {best['pair']:.0f} mesh periods/s "
          f"(in {PAIR_T} s at w_1 = {PAIR_JOB[PAIR.w_1_0]:g} rad/s, doSteps of {PAIR_STEP:g} s)")
    if args.baseline_pair:
        print(f"    {args.baseline_pair}: {best['baseline pair']:.0f} mesh periods/s; "
              f"this one is {best['pair'] / best['baseline pair']:.2f}x as fast")


#: doSteps far beyond any sweep's: (model, parameters, step size).
WORK_LIMIT_JOBS = (
    ("SpurGearMesh", {MESH.method: 0}, 1e9),
    ("SpurGearMesh", {MESH.method: 1}, 1e9),
    ("SpurGearMesh", {MESH.method: 1, MESH.xi: 1000.0}, 1e4),
    ("SpurGearPair", {}, 1e9),
)


def _work_limit_timings() -> int:
    """Time one doStep that stops at the default work limit, per model and integrator."""
    print(f"doSteps stopped by the default max_steps_per_call; {os.cpu_count()} cores, {platform.machine()}, "
          f"{platform.processor() or platform.system()}")
    for model, params, h in WORK_LIMIT_JOBS:
        with GearFMU(fmu_path(model)) as g:
            g.setup(params)
            limit = g.start_values()[(MESH if model == "SpurGearMesh" else PAIR).max_steps]
            start = time.perf_counter()
            try:
                g.advance(h)
                outcome = "no limit reached"
            except WorkLimitReached:
                outcome = f"stopped at t = {g.time:.6g}"
            seconds = time.perf_counter() - start
        print(f"{model:13s} {str(params):28s} doStep({h:g}): {seconds:5.1f} s for {limit:.3g} steps, {outcome}")
    return 0


def _curve_timing() -> None:
    """Time one period-doubling curve of 201 points in (omega_h, F_h) on one core (two directions of 101)."""
    fixed = {MESH.s: 0.1, MESH.dT: 50.0}
    start = [f for f in continuation(MESH.F_h, 0.05, 0.25, {**fixed, MESH.omega_h: 1.0}).bifurcations
             if f.kind == "period-doubling"][0]
    opts = ContinuationOptions(step=1 / 400, max_step=1 / 400, max_points=101, tol=1e-11)
    t = time.perf_counter()
    c = boundary("period-doubling", MESH.omega_h, MESH.F_h, start, fixed, bounds=((0.2, 3.0), (0.0, 0.6)),
                 options=opts)
    dt = time.perf_counter() - t
    print(f"period-doubling curve of the period-1 orbit in (omega_h, F_h) (s = 0.1, dT = 50 K): {len(c)} points in "
          f"{dt:.2f} s on one core ({dt / len(c) * 1e3:.1f} ms a point); special points: "
          f"{', '.join(sp.kind for sp in c.special) or 'none'}")


def _orbit_engine_timings() -> None:
    """Time the regimes of the period-1 orbit and a census of 64 starts x 40 values on one job and on two."""
    def reg(jobs: int) -> object:
        return regimes(MESH.omega_h, (0.6, 1.5), MESH.F_h, (0.02, 0.14), {MESH.s: 0.1, MESH.dT: 50.0},
                       resolution=41, execution=Execution(jobs=jobs, progress=False))

    def cen(jobs: int) -> object:
        return census(MESH.s, np.linspace(0.1, 0.8, 40), {MESH.dT: 50.0}, starts=64, transient=500, record=64,
                      settle=False, jobs=jobs, progress=False)

    for what, fn in (("regimes in (omega_h, F_h), 41 x 41 cells (s = 0.1, dT = 50 K)", reg),
                     ("census of 64 starts x 40 values of s (500 + 64 periods, dT = 50 K)", cen)):
        best = {1: np.inf, 2: np.inf}
        for _ in range(3):  # best of three, one job and two jobs taking turns
            for jobs in (1, 2):
                best[jobs] = min(best[jobs], _timed(lambda fn=fn, jobs=jobs: fn(jobs)))
        print(f"{what}: {best[1]:.2f} s on 1 job, {best[2]:.2f} s on 2 jobs ({best[1] / best[2]:.2f}x)")


def _probability_timing() -> None:
    """Work of the boundary method against sampling for P(rattle) to a 95 % half-width of 0.01."""
    case, unc = {MESH.s: 0.1, MESH.dT: 50.0, MESH.omega_h: 1.3}, {MESH.F_h: "uniform:0.02:0.06"}
    quick = {"transient": 100, "record": 32, "progress": False}
    t = time.perf_counter()
    b = probability("rattle", unc, case, method="boundary", **quick)
    tb = time.perf_counter() - t
    t = time.perf_counter()
    s = probability("rattle", unc, case, method="sample", sampler="random", n=1024, jobs=2, **quick)
    ts = time.perf_counter() - t
    need = (1.959964 / 0.01) ** 2 * b.estimate * (1 - b.estimate)
    print(f"P(rattle), F_h ~ U(0.02, 0.06) at omega_h = 1.3: boundary method {b.estimate:.6f} exact, "
          f"{b.periods:.0f} forcing periods (continuation and a 16-run check) in {tb:.2f} s; sampling {s.estimate:.4f} "
          f"[{s.interval[0]:.4f}, {s.interval[1]:.4f}] from 1024 runs in {ts:.2f} s on 2 jobs; to a half-width of "
          f"0.01 sampling needs {need:.0f} runs = {need * s.periods / s.runs:.3g} periods, "
          f"{need * s.periods / s.runs / b.periods:.0f}x the boundary method's")


def _attractor_timings(n_basins: int) -> None:
    """Time the continuation of the period-1 orbit (one core) and a basins grid (2 jobs)."""
    t = time.perf_counter()
    branch = continuation(MESH.s, 0.1, 0.8, {MESH.dT: 50.0}, switch=True)
    dt = time.perf_counter() - t
    kinds = ", ".join(f"{f.kind} at {f.value:.6f}" for _, f in branch.all_bifurcations()) or "none"
    print(f"continuation of the period-1 orbit in s from 0.1 to 0.8 (dT = 50 K, with the doubled branch): "
          f"{dt:.2f} s on one core, {len(branch.values)} points; bifurcations: {kinds}")
    _curve_timing()
    _orbit_engine_timings()
    _probability_timing()
    if n_basins:
        t = time.perf_counter()
        res = basins({MESH.s: 0.6, MESH.dT: 50.0}, num=(n_basins, n_basins), transient=500, record=64,
                     settle=False, jobs=2, progress=False)
        dt = time.perf_counter() - t
        found = "; ".join(a.label for a in res.attractors)
        print(f"basins at s = 0.6, dT = 50 K: {n_basins} x {n_basins} initial states x (500 + 64) periods in "
              f"{dt:.1f} s on 2 jobs ({found})")


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
