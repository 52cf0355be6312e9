"""Shared machinery of the paper scenarios: options, runs, files and the side-by-side tables.

Every choice the paper leaves open is an option here and is written into each
scenario's metadata: the initial state (--x0, --v0), whether a sweep carries
the state from value to value (--follow, --down), the phase of the error
excitation (--phi-h), the number of starts of the multi-start diagram
(--starts), the gear geometry and length scale behind Delta_b1 (--set), and
the resolution (--num, --transient, --record; --quick for a fast pass).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.analysis.grids.sweep import SweepResult, default_starts, rounded_grid
from gearfmu.analysis.labels.motion import motion_label
from gearfmu.analysis.labels.single import panel
from gearfmu.cli import OneLineParser, parse_assignments
from gearfmu.fmi.validation import check_out
from gearfmu.plots import bifurcation_figure, lle_map_figure, panel_figure
from gearfmu.studies.paper import PANEL_POINTS, PAPER_FIG4, PAPER_TABLE1, PAPER_TABLE2, PAPER_TABLE3  # noqa: F401 - the figure scripts' rows

kind = motion_label  # 'period-n' for periodic motion with a detected period, else the motion label

def parser(description: str, quick_num: int = 60, full_num: int = 400) -> argparse.ArgumentParser:
    """Return the parser with the options every scenario shares."""
    p = OneLineParser(description=description)
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="reduced resolution (minutes on 2 cores)")
    p.add_argument("--num", type=int, default=None, help=f"sweep values (default {full_num}; quick {quick_num})")
    p.add_argument("--transient", type=int, default=None, help="transient periods (default 1000; quick 600)")
    p.add_argument("--record", type=int, default=None, help="recorded periods (default 256; quick 128)")
    p.add_argument("--starts", type=int, default=None, help="starts of the multi-start diagram (default 6; quick 4)")
    p.add_argument("--x0", type=float, default=0.0, help="initial x of the single-start run (default 0)")
    p.add_argument("--v0", type=float, default=0.0, help="initial v of the single-start run (default 0)")
    p.add_argument("--phi-h", type=float, default=0.0, help="phase of the error excitation in rad (default 0)")
    p.add_argument("--follow", action="store_true", help="carry the state from value to value")
    p.add_argument("--down", action="store_true", help="sweep downwards (with --follow: the other branch)")
    p.add_argument("--set", action="append", metavar="NAME=VALUE", help="any other parameter (repeatable)")
    p.add_argument("--jobs", type=int, default=None, help="worker processes (default: all cores)")
    p.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"), default=None,
                   help="sweep range instead of the paper's (e.g. to stay below thermal interference)")
    p.set_defaults(quick_num=quick_num, full_num=full_num)
    return p


def resolve(args: argparse.Namespace) -> argparse.Namespace:
    """Fill resolution defaults from --quick."""
    q = args.quick
    args.num = args.num or (args.quick_num if q else args.full_num)
    args.transient = args.transient if args.transient is not None else (600 if q else 1000)
    args.record = args.record or (128 if q else 256)
    args.starts = args.starts or (4 if q else 6)
    return args


def base_params(args: argparse.Namespace, **fixed: float) -> dict[str, float]:
    """Return the scenario's fixed parameters with the command-line choices applied."""
    params = dict(fixed)
    params["phi_h"] = args.phi_h
    params.update(parse_assignments(args.set))
    return params


def choices(args: argparse.Namespace) -> dict[str, object]:
    """Every open choice, for the metadata."""
    keys = ("quick", "num", "transient", "record", "starts", "x0", "v0", "phi_h", "follow", "down", "set", "range")
    return {k: getattr(args, k) for k in keys}


def out_dir(args: argparse.Namespace) -> Path:
    """Return --out, checked but not created.

    It is created once there is something to write into it: a refused start leaves the file system as it was.
    """
    return check_out(args.out)


def save(fig: plt.Figure, path: Path, dpi: int = 100) -> None:
    """Write a figure and release it."""
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _single(res: SweepResult) -> SweepResult:
    return res.take(starts=[0])


def _share(ours: Sequence[tuple[float, float, str]], lo: float, hi: float, step: float) -> dict[str, float]:
    """Share of the grid values in [lo, hi] that each of our labels takes."""
    weights: dict[str, float] = {}
    for a, b, label in ours:
        w = min(b, hi) - max(a, lo)
        if w >= -1e-12:
            weights[label] = weights.get(label, 0.0) + w + step
    total = sum(weights.values())
    return {k: v / total for k, v in sorted(weights.items(), key=lambda kv: -kv[1])} if total else {}


def print_table(title: str, ours: Sequence[tuple[float, float, str]],
                paper: Sequence[tuple[float, float, str]] | None) -> None:
    """Print the comparison row by row: each of the paper's intervals with what we find over the same range."""
    print(f"\n{title}")
    if not paper:
        for a, b, label in ours:
            print(f"  {a:8.4g} .. {b:<8.4g} {label}")
        return
    gaps = [ours[i + 1][0] - ours[i][1] for i in range(len(ours) - 1)]
    step = min([g for g in gaps if g > 0], default=0.0)
    print(f"  {'paper':30s}  ours over the same range (share of the values)")
    for a, b, claim in paper:
        share = _share(ours, a, b, step)
        text = ", ".join(f"{k} {100 * v:.0f} %" for k, v in list(share.items())[:4]) or "(outside our range)"
        if len(share) > 4:
            text += f", {len(share) - 4} more"
        print(f"  {f'{a:g} .. {b:g} {claim}':30s}  {text}")
    print(f"  our intervals: {len(ours)} (all in the _intervals.csv file)")


def sweep_scenario(name: str, param: str, lo: float, hi: float, fixed: dict[str, float],
                   args: argparse.Namespace, paper: Sequence[tuple[float, float, str]] | None,
                   axis_label: str, title: str) -> SweepResult:
    """Run a single- and multi-start sweep; write PNGs, CSVs and metadata; print the table."""
    out = out_dir(args)
    if args.range:
        lo, hi = args.range
    values = rounded_grid(lo, hi, args.num)
    if args.down:
        values = values[::-1]
    starts = default_starts(args.starts, args.x0, args.v0)
    t0 = time.perf_counter()
    res = gearfmu.sweep(param, values, fixed, transient=args.transient, record=args.record, follow=args.follow,
                        starts=starts, jobs=args.jobs, progress=None)
    if args.down:  # store in increasing order
        order = np.argsort(res.values)
        res = res.take(values=order)
    seconds = time.perf_counter() - t0
    out.mkdir(parents=True, exist_ok=True)
    single = _single(res)
    save(bifurcation_figure(single, title=f"{title} — start ({args.x0:g}, {args.v0:g})", label=axis_label),
         out / f"{name}.png")
    save(bifurcation_figure(res, title=f"{title} — {len(starts)} starts", label=axis_label),
         out / f"{name}_multistart.png")
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow([param, "start", "x0", "v0", "motion", "period", "lambda_max", "lambda_2"])
        for i, v in enumerate(res.values):
            for j in range(len(starts)):
                w.writerow([repr(float(v)), j, starts[j, 0], starts[j, 1], res.motion[i, j],
                            int(res.period[i, j]) or "", repr(float(res.lambda_max[i, j])),
                            repr(float(res.lambda_2[i, j]))])
    ours = [(iv.start, iv.stop, kind(iv.motion, iv.period)) for iv in res.intervals(0)]
    with open(out / f"{name}_intervals.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["start", "stop", "motion"])
        w.writerows(ours)
    meta = {"scenario": name, "param": param, "range": [lo, hi], "fixed": fixed, "choices": choices(args),
            "seconds": round(seconds, 2), "sweep": res.metadata}
    (out / f"{name}.json").write_text(json.dumps(meta, indent=1, sort_keys=True))
    print_table(f"{title}: motion intervals of start 0 ({args.num} values)", ours, paper)
    counts = {kind(m, int(p) or None): 0 for m, p in zip(res.motion.ravel(), res.period.ravel(), strict=True)}
    for m, p in zip(res.motion.ravel(), res.period.ravel(), strict=True):
        counts[kind(m, int(p) or None)] += 1
    print(f"  all {len(starts)} starts: " + ", ".join(f"{k} x{v}" for k, v in sorted(counts.items())))
    return res


def panel_scenario(name: str, cases: Sequence[tuple[str, dict[str, float], str | None]],
                   args: argparse.Namespace) -> list[gearfmu.Motion]:
    """Four-panel figures for each case; writes PNG, time-history CSV and Poincaré CSV."""
    out = out_dir(args)
    motions = []
    print(f"\n{name}: dynamic characteristics (start ({args.x0:g}, {args.v0:g}))")
    print(f"  {'case':18s} {'ours':28s} paper")
    for tag, params, claim in cases:
        res, m = panel(params, transient=args.transient, record=args.record, periods=40, x0=(args.x0, args.v0))
        out.mkdir(parents=True, exist_ok=True)
        save(panel_figure(res, m.points, m), out / f"{name}_{tag}.png", dpi=90)
        np.savetxt(out / f"{name}_{tag}_time.csv", np.column_stack([res.t, res.x, res.v, res.mesh_force]),
                   delimiter=",", header="t,x,v,mesh_force", comments="")
        np.savetxt(out / f"{name}_{tag}_poincare.csv", m.points, delimiter=",", header="x,v", comments="")
        (out / f"{name}_{tag}.json").write_text(json.dumps(
            {"scenario": name, "case": tag, "params": m.params, "motion": m.as_dict(), "choices": choices(args),
             "paper": claim}, indent=1, sort_keys=True))
        print(f"  {tag:18s} {str(m):28s} {claim or ''}")
        motions.append(m)
    return motions


def map_scenario(name: str, args: argparse.Namespace, fixed: dict[str, float], nx: int, ny: int) -> None:
    """LLE map over (dT, s)."""
    out = out_dir(args)
    t0 = time.perf_counter()
    res = gearfmu.map2d("dT", rounded_grid(20, 200, nx), "s", rounded_grid(0.0, 0.8, ny), dict(fixed, x0=args.x0,
                        v0=args.v0), transient=args.transient, record=args.record, jobs=args.jobs, progress=None)
    seconds = time.perf_counter() - t0
    out.mkdir(parents=True, exist_ok=True)
    save(lle_map_figure(res, title="Largest Lyapunov exponent over (dT, s)"), out / f"{name}.png")
    res.save(out / f"{name}.npz")
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["dT", "s", "lambda_max", "motion", "period"])
        for iy, s in enumerate(res.yvalues):
            for ix, dT in enumerate(res.xvalues):
                w.writerow([repr(float(dT)), repr(float(s)), repr(float(res.lambda_max[iy, ix])),
                            res.motion[iy, ix], int(res.period[iy, ix]) or ""])
    (out / f"{name}.json").write_text(json.dumps({"scenario": name, "fixed": fixed, "choices": choices(args),
                                                  "grid": [nx, ny], "seconds": round(seconds, 2),
                                                  "map": res.metadata}, indent=1, sort_keys=True))
    low, high = res.yvalues < 0.4, res.yvalues > 0.4
    lam = res.lambda_max
    print(f"\n{name}: LLE over dT 20..200 x s 0..0.8 ({nx} x {ny})")
    print(f"  s < 0.4: max LLE {np.nanmax(lam[low]):+.4f}, positive at {int(np.sum(lam[low] > 2e-3))} of "
          f"{lam[low].size} points   (paper: negative everywhere)")
    print(f"  s > 0.4: max LLE {np.nanmax(lam[high]):+.4f}, positive at {int(np.sum(lam[high] > 2e-3))} of "
          f"{lam[high].size} points   (paper: varies with temperature)")


def run(main_fn, argv: Sequence[str] | None = None) -> int:  # noqa: ANN001 - the scenario's main
    """Run a scenario's main with friendly errors."""
    try:
        main_fn(argv)
    except (ValueError, KeyError, RuntimeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


__all__ = ["base_params", "map_scenario", "panel_scenario", "parser", "resolve", "sweep_scenario"]
