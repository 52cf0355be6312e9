"""Continued period-1 branches (with doubled branches) over the multi-start diagrams of Figs 6, 10 and 17.

    python scenarios/continuation_overlays.py --out DIR [--quick]

For each figure, at the default unstated choices and at the best single choice of scenarios/choices_scan.py
(b_c = 1.6 mm for Fig. 10, s = 0.8 for Fig. 17; Fig. 6 has none that reproduces Table 1, so phi_h = pi/2, the
best by the scan's mean), a multi-start sweep (the documented start set) and the continuation of the period-1
orbit with switching at period doublings; writes DIR/<name>.png and prints each branch's bifurcations,
stability and flanks.
"""

import argparse
import math
from pathlib import Path

import numpy as np

import gearfmu  # noqa: E402
from gearfmu.plots import continuation_figure  # noqa: E402
from gearfmu.studies.paper import STARTS  # noqa: E402

CASES = [  # name, param, lo, hi, fixed
    ("fig06_default", "dT", 20.0, 200.0, {"s": 0.6}),
    ("fig06_phi_pi2", "dT", 20.0, 200.0, {"s": 0.6, "phi_h": math.pi / 2}),
    ("fig10_default", "s", 0.0, 0.8, {"dT": 50.0}),
    ("fig10_bc1.6", "s", 0.0, 0.8, {"dT": 50.0, "b_c": 1.6e-3}),  # b_c in m: 1.6 mm
    ("fig17_default", "xi", 0.2, 0.005, {"dT": 50.0, "s": 0.6}),
    ("fig17_s0.8", "xi", 0.2, 0.005, {"dT": 50.0, "s": 0.8}),
]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true", help="61 sweep values (default 121)")
    p.add_argument("--jobs", type=int, default=None)
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    num = 61 if args.quick else 121
    for name, param, lo, hi, fixed in CASES:
        values = np.linspace(min(lo, hi), max(lo, hi), num)
        sw = gearfmu.sweep(param, values, fixed, starts=STARTS, transient=1000, record=64, jobs=args.jobs,
                           progress=False)
        br = gearfmu.continuation(param, lo, hi, fixed, switch=True)
        fig = continuation_figure(br, sw, title=f"{name}: period-1 branch over {len(STARTS)}-start simulation")
        fig.savefig(out / f"{name}.png", dpi=110)
        print(f"{name}:")
        for n, f in br.all_bifurcations():
            print(f"  {f.kind} at {param} = {f.value:.6g} (period-{n} branch) {f.detail}")
        for b in [br, *br.children]:
            print(f"  period-{b.period} branch: {param} {b.values.min():.4g}..{b.values.max():.4g}, "
                  f"{100 * b.stable.mean():.0f} % stable, flanks: {', '.join(sorted(set(map(str, b.impacts))))}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
