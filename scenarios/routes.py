"""The route-aware comparison: the sequence of regimes along each of the paper's sweeps, against the paper's.

    python scenarios/routes.py --out DIR [--quick] [--grid N] [--num N] [--sweeps NAME ...] [the scenarios' options]

For Fig. 4 and Tables 1-3 (Figs 6, 10, 17), at every value of the sweep, a census from a dense set of starts
(an N x N grid over [-1.5, 1.5]^2, default 16 x 16, plus the rest start) with settled labels
(gearfmu.analysis.settle) gives (a) the start-weighted share of each regime. The regimes form an alphabet:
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
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402
from common import PAPER_FIG4, PAPER_TABLE1, PAPER_TABLE2, PAPER_TABLE3, base_params, parser, resolve  # noqa: E402

from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.analysis.sweep import grid  # noqa: E402

#: name: (swept parameter, the paper's rows, our range, fixed parameters).
SWEEPS = {
    "Fig. 4": ("dT", PAPER_FIG4, (20.0, 200.0), {"s": 0.1}),
    "Table 1 (Fig. 6)": ("dT", PAPER_TABLE1, (20.0, 200.0), {"s": 0.6}),
    "Table 2 (Fig. 10)": ("s", PAPER_TABLE2, (0.0, 0.8), {"dT": 50.0}),
    "Table 3 (Fig. 17)": ("xi", PAPER_TABLE3, (0.005, 0.2), {"dT": 50.0, "s": 0.6}),
}
COEXIST = "coexist"
#: Largest transition shift of a "reproduced, shifted" route, as a share of the sweep's range: 0.05 in s over
#: 0..0.8 (the issue's |dp| <= 0.05), 11 K over 20..200 K, 0.012 in xi over 0.005..0.2.
SHIFT_TOLERANCE = 0.05 / 0.8


def grid_starts(n: int) -> np.ndarray:
    """Return the rest start and an n x n grid of starts over [-1.5, 1.5]^2 (the region the orbits visit)."""
    return np.array([(0.0, 0.0)] + [(x, v) for v in grid(-1.5, 1.5, n) for x in grid(-1.5, 1.5, n)])


def regime(motion: str, period: int) -> str | None:
    """Return the regime of one attractor (None: a run that has not settled, left out of the shares)."""
    if motion == "transient":
        return None
    if motion == "chaotic":
        return "chaos"
    if motion == "quasi-periodic":
        return "QP"
    if motion == "unbounded":
        return "unbounded"
    if motion != "periodic" or not period:
        return "other Pn"
    if period in (1, 2, 4):
        return f"P{period}"
    if period >= 8:
        return "P>=8"
    return "odd Pn" if period % 2 else "other Pn"


def claim_regime(claim: str) -> str:
    """Return the regime of a paper row's claim ('period-2', 'chaotic')."""
    return "chaos" if claim == "chaotic" else regime("periodic", int(claim.split("-")[1])) or ""


def shares(attractors: list) -> tuple[dict[str, float], float]:
    """Start-weighted shares of the settled regimes at one value, and the share of runs not settled."""
    out: dict[str, float] = {}
    unsettled = 0.0
    for a in attractors:
        r = regime(a.motion, a.period)
        if r is None:
            unsettled += a.fraction
        else:
            out[r] = out.get(r, 0.0) + a.fraction
    settled = 1.0 - unsettled
    return ({k: v / settled for k, v in out.items()} if settled > 0 else {}), unsettled


def dominant(share: dict[str, float]) -> str:
    """Return the regime with more than half of the settled starts, else 'coexist'."""
    best = max(share, key=share.get, default=COEXIST)
    return best if share.get(best, 0.0) > 0.5 else COEXIST


def route(values: np.ndarray, labels: list[str]) -> list[tuple[str, float, float]]:
    """Return the runs of equal labels along the values: (label, first value, last value)."""
    out: list[tuple[str, float, float]] = []
    for v, lab in zip(values, labels, strict=True):
        if out and out[-1][0] == lab:
            out[-1] = (lab, out[-1][1], float(v))
        else:
            out.append((lab, float(v), float(v)))
    return out


def paper_route(rows: list[tuple[float, float, str]]) -> list[tuple[str, float, float]]:
    """Return the paper's rows as a route (single-point rows kept; equal neighbours merged)."""
    out: list[tuple[str, float, float]] = []
    for a, b, claim in rows:
        lab = claim_regime(claim)
        if out and out[-1][0] == lab:
            out[-1] = (lab, out[-1][1], float(b))
        else:
            out.append((lab, float(a), float(b)))
    return out


def align(ours: list[str], paper: list[str]) -> tuple[int, list[tuple[int, int]]]:
    """Levenshtein distance between two label sequences and the matched index pairs of one optimal alignment."""
    n, m = len(ours), len(paper)
    d = np.zeros((n + 1, m + 1), dtype=int)
    d[:, 0], d[0, :] = np.arange(n + 1), np.arange(m + 1)
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            d[i, j] = min(d[i - 1, j] + 1, d[i, j - 1] + 1, d[i - 1, j - 1] + (ours[i - 1] != paper[j - 1]))
    pairs, i, j = [], n, m
    while i > 0 and j > 0:
        if ours[i - 1] == paper[j - 1] and d[i, j] == d[i - 1, j - 1]:
            pairs.append((i - 1, j - 1))
            i, j = i - 1, j - 1
        elif d[i, j] == d[i - 1, j - 1] + 1:
            i, j = i - 1, j - 1
        elif d[i, j] == d[i - 1, j] + 1:
            i -= 1
        else:
            j -= 1
    return int(d[n, m]), pairs[::-1]


def compare(ours: list[tuple[str, float, float]], paper: list[tuple[str, float, float]], span: float) -> dict:
    """Edit distance, the shifts of matched transitions (start of each matched run after the first) and a verdict."""
    dist, pairs = align([r[0] for r in ours], [r[0] for r in paper])
    shifts = [ours[i][1] - paper[j][1] for i, j in pairs if j > 0 and i > 0]
    largest = max((abs(s) for s in shifts), default=0.0)
    if dist == 0 and largest <= SHIFT_TOLERANCE * span * (1 + 1e-9):  # grid values carry rounding
        verdict = "reproduced" if largest == 0 else f"reproduced, shifted (largest shift {largest:.3g})"
    elif dist == 0:
        verdict = f"the same route, shifted by more than the tolerance (largest shift {largest:.3g})"
    else:
        verdict = f"not reproduced (edit distance {dist})"
    return {"distance": dist, "shifts": shifts, "largest_shift": largest, "verdict": verdict}


def interval_score(rows: list[tuple[float, float, str]], values: np.ndarray, by_value: list[dict[str, float]]
                   ) -> list[float | None]:
    """(c) Share of each paper row's values at which the claimed regime is present from some start."""
    out = []
    for a, b, claim in rows:
        idx = [i for i, v in enumerate(values) if a - 1e-12 <= v <= b + 1e-12]
        want = claim_regime(claim)
        out.append(None if not idx else float(np.mean([by_value[i].get(want, 0.0) > 0 for i in idx])))
    return out


def run_sweep(name: str, args: argparse.Namespace, starts: np.ndarray) -> dict:
    """Census with settled labels over one sweep, and the comparisons (a)-(c)."""
    param, rows, (lo, hi), fixed = SWEEPS[name]
    values = grid(lo, hi, args.num)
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
