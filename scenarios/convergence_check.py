"""Convergence check for the reproduction report.

Classifies the paper's panel points at the default settings (the semi-analytic integrator) and again
with the other integrator (DOP853, method = 1, rtol 1e-11), a 4x longer transient and twice the record.

    python scenarios/convergence_check.py --out DIR [--quick]

A label that survives the finer run is a property of the model, not of the numerics.
"""

import argparse
import csv
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from common import kind  # noqa: E402

import gearfmu  # noqa: E402

POINTS = [
    ("Fig 5", {"s": 0.1, "dT": 50.0}, "period-1"),
    ("Fig 7", {"s": 0.6, "dT": 20.0}, "period-2"),
    ("Fig 8", {"s": 0.6, "dT": 42.0}, "period-4"),
    ("Fig 9", {"s": 0.6, "dT": 120.0}, "period-2"),
    ("Fig 11", {"s": 0.2, "dT": 50.0}, "period-1"),
    ("Fig 12", {"s": 0.39, "dT": 50.0}, "period-3"),
    ("Fig 13", {"s": 0.45, "dT": 50.0}, "period-2"),
    ("Fig 14", {"s": 0.56, "dT": 50.0}, "period-2"),
    ("Fig 15", {"s": 0.75, "dT": 50.0}, "chaotic"),
    ("Fig 18", {"xi": 0.01, "dT": 50.0, "s": 0.6}, "chaotic"),
    ("Fig 19", {"xi": 0.08, "dT": 50.0, "s": 0.6}, "period-2"),
    ("Fig 20", {"xi": 0.18, "dT": 50.0, "s": 0.6}, "period-1"),
]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true", help="default 600/128 periods, fine 2400/256")
    args = p.parse_args(argv)
    base = (600, 128) if args.quick else (1000, 256)
    fine = (4 * base[0], 2 * base[1])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"{'point':8s} {'params':28s} {'default':>26s} {'fine (DOP853 1e-11)':>26s}  paper")
    with open(out / "convergence_check.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "params", "motion", "lambda_max", "motion_fine", "lambda_max_fine", "paper"])
        for name, params, claim in POINTS:
            a = gearfmu.classify(params, transient=base[0], record=base[1])
            b = gearfmu.classify(dict(params, method=1, rtol=1e-11, atol=1e-14), transient=fine[0], record=fine[1])
            ka, kb = kind(a.motion, a.period), kind(b.motion, b.period)
            text = ", ".join(f"{k}={v:g}" for k, v in params.items())
            print(f"{name:8s} {text:28s} {ka:>14s} {a.lambda_max:+.5f} {kb:>14s} {b.lambda_max:+.5f}  {claim}")
            w.writerow([name, text, ka, repr(a.lambda_max), kb, repr(b.lambda_max), claim])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
