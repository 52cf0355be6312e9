"""Convergence check for the reproduction report.

Classifies the paper's panel points at the default settings (the semi-analytic integrator) and again
with the other integrator (DOP853, method = 1, rtol 1e-11), a 4x longer transient and twice the record.

    python scenarios/convergence_check.py --out DIR [--quick]

A label that survives the finer run is a property of the model, not of the numerics.
"""

import argparse
import csv
from pathlib import Path

from common import PANEL_POINTS as POINTS  # noqa: E402
from common import kind  # noqa: E402

import gearfmu  # noqa: E402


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
