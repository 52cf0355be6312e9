"""Every coexisting attractor at the paper's panel points (Figs 5, 7-9, 11-15, 18-20), with basin fractions.

    python scenarios/panel_attractors.py --out DIR [--transient N] [--record N] [--no-settle] [--grid N]

At each point the documented start set of scenarios/choices_scan.py (a 4 x 4 grid over [-1.5, 1.5]^2 and
four states beyond either flank), or with --grid N an N x N grid of starts over [-1.5, 1.5]^2, is run to its
attractors (gearfmu.census at the single value); prints, per point, the paper's claim and every attractor found
with its share of the starts, the flanks it touches and its largest Lyapunov exponent; writes
DIR/panel_attractors.csv. Every label is a settled one (gearfmu.analysis.labels.settled: the transient doubles until two
windows agree; chaos only after 10 000 periods; "transient" where a run has not settled by 16 000), and runs
still transient are counted apart; --no-settle labels from one window after the transient.
"""

import argparse
import csv
from pathlib import Path

import numpy as np  # noqa: E402
from common import PANEL_POINTS as POINTS  # noqa: E402

from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.analysis.grids.sweep import rounded_grid  # noqa: E402
from gearfmu.studies.paper import STARTS  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--transient", type=int, default=1000)
    p.add_argument("--record", type=int, default=128)
    p.add_argument("--jobs", type=int, default=None)
    p.add_argument("--settle", action=argparse.BooleanOptionalAction, default=True,
                   help="settled labels (the default: transient doubling to 16 000 periods); --no-settle: one window")
    p.add_argument("--grid", type=int, default=0, metavar="N", help="an N x N grid of starts instead of the 20")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    side = rounded_grid(-1.5, 1.5, args.grid) if args.grid else []
    starts = STARTS if not args.grid else [(x, v) for v in side for x in side]
    print(f"every attractor from {len(starts)} starts (transient {args.transient}, record {args.record}"
          f"{', settled labels' if args.settle else ''})")
    for name, params, claim in POINTS:
        swept = next(iter(params))
        fixed = {k: v for k, v in params.items() if k != swept}
        c = census(swept, [params[swept]], fixed, starts=np.array(starts, dtype=float), transient=args.transient,
                   record=args.record, jobs=args.jobs, progress=False, settle=args.settle)
        found = sorted(c.attractors[0], key=lambda a: -a.fraction)
        text = "; ".join(f"{a.label} (LLE {a.lambda_max:+.3f})" for a in found)
        where = ", ".join(f"{k}={v:g}" for k, v in params.items())
        print(f"  {name:7s} {where:26s} paper {claim:9s} ours: {text}")
        for a in found:
            rows.append([name, where, claim, a.motion, a.period, repr(a.fraction), a.impacts, repr(a.lambda_max)])
    with open(out / "panel_attractors.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["figure", "parameters", "paper", "motion", "period", "fraction", "impacts", "lambda_max"])
        w.writerows(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
