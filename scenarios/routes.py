"""The route-aware comparison: the sequence of regimes along each of the paper's sweeps, against the paper's.

    python scenarios/routes.py --out DIR [--quick] [--grid N] [--num N] [--sweeps NAME ...] [the scenarios' options]

For Fig. 4 and Tables 1-3 (Figs 6, 10, 17), at every value of the sweep, a census from a dense set of starts
(an N x N grid over [-1.5, 1.5]^2, default 16 x 16, plus the rest start) with settled labels
(gearfmu.analysis.labels.settled) gives (a) the start-weighted share of each regime. The regimes form an alphabet:
P1, P2, P4, P>=8 (a period of 8 or more), odd Pn (an odd period above 1), other Pn (6: even, not a power of
two, below 8), QP (quasi-periodic) and chaos; runs not settled are left out of the shares and counted. (b) Per
value the dominant regime (share > 50 %, else "coexist"); runs of equal dominant regimes form our route, and
its edit distance (Levenshtein over the regimes) to the paper's route is given; transitions matched by the
alignment give the shifts of the bifurcation values. A route at distance 0 whose matched transitions lie within
|dp| <= 0.05 for s over 0..0.8 (6.25 % of the range for dT and xi) is "reproduced, shifted" with the largest
shift. (c) The fixed-interval score of scenarios/choices_scan.py (share of each paper row's values with
an attractor of the claimed kind) for comparison. Writes DIR/routes.json and DIR/routes.csv and prints a table.
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np  # noqa: E402
from common import base_params, parser, resolve  # noqa: E402

from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.analysis.grids.sweep import rounded_grid  # noqa: E402
from gearfmu.studies.paper import SWEEPS  # noqa: E402
from gearfmu.studies.routes import compare, dominant, grid_starts, interval_score, paper_route, route, shares  # noqa: E402


def run_sweep(name: str, args: argparse.Namespace, starts: np.ndarray) -> dict:
    """Census with settled labels over one sweep, and the comparisons (a)-(c)."""
    param, rows, (lo, hi), fixed = SWEEPS[name]
    values = rounded_grid(lo, hi, args.num)
    c = census(param, values, base_params(args, **fixed), starts=starts, transient=args.transient,
               record=args.record, settle=True, jobs=args.jobs, progress=False)
    per_value = [shares(row) for row in c.attractors]
    share = [s for s, _ in per_value]
    labels = [dominant(s) for s in share]
    ours = route(values, labels)
    paper = paper_route(rows)
    return {"param": param, "values": values.tolist(), "shares": share,
            "unsettled": [u for _, u in per_value], "dominant": labels, "route": ours, "paper_route": paper,
            "comparison": compare(ours, paper, hi - lo), "interval_score": interval_score(rows, values, share)}


def _print(name: str, r: dict) -> None:
    text = " → ".join(f"{lab} ({a:g}–{b:g})" for lab, a, b in r["route"])
    paper = " → ".join(f"{lab} ({a:g}–{b:g})" for lab, a, b in r["paper_route"])
    unsettled = float(np.mean(r["unsettled"]))
    score = ", ".join("-" if x is None else f"{100 * x:.0f} %" for x in r["interval_score"])
    print(f"\n{name} ({r['param']}):\n  ours:  {text}\n  paper: {paper}\n  {r['comparison']['verdict']}; "
          f"fixed-interval score per paper row: {score}; runs not settled: {100 * unsettled:.1f} %")


def main(argv: list[str] | None = None) -> int:
    p = parser(__doc__.splitlines()[0], quick_num=21, full_num=61)
    p.add_argument("--grid", type=int, default=None, help="N x N starts (default 16; 8 with --quick)")
    p.add_argument("--sweeps", nargs="+", choices=list(SWEEPS), metavar="NAME", help="some of the sweeps")
    args = resolve(p.parse_args(argv))
    n = args.grid or (8 if args.quick else 16)
    starts = grid_starts(n)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = {name: run_sweep(name, args, starts) for name in (args.sweeps or SWEEPS)}
    for name, r in results.items():
        _print(name, r)
    _write(out, results, {"starts": len(starts), "num": args.num, "set": base_params(args)})
    print(f"\nroutes of {len(results)} sweeps from {len(starts)} starts in {time.perf_counter() - t0:.0f} s; "
          f"{out / 'routes.json'}")
    return 0


def _write(out: Path, results: dict, run: dict) -> None:
    """DIR/routes.json (everything) and DIR/routes.csv (per value: the dominant regime and every share)."""
    (out / "routes.json").write_text(json.dumps({**run, "results": results}, indent=1))
    keys = sorted({k for r in results.values() for s in r["shares"] for k in s})
    with open(out / "routes.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["sweep", "value", "dominant", "unsettled", *keys])
        for name, r in results.items():
            for v, lab, u, s in zip(r["values"], r["dominant"], r["unsettled"], r["shares"], strict=True):
                w.writerow([name, repr(v), lab, repr(u), *[repr(s.get(k, 0.0)) for k in keys]])


if __name__ == "__main__":
    raise SystemExit(main())
