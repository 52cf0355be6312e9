"""Regime boundaries over brute-force maps: the period-1 orbit's curves in (ΔT, s) and (ω_h, F_h), checked cell by cell.

    python scenarios/regime_boundaries.py --out DIR [--quick] [--jobs N] [--only dT_s|omega_F]

For each plane, gearfmu.regimes follows every period-doubling, fold and grazing curve of the period-1 orbit
(seeded along the box edges and three interior lines per parameter), and gearfmu.map2d labels every cell by its
settled period and flank class (single flank / loss of contact / both flanks) from the rest start x = v = 0.
gearfmu.analysis.orbits.regimes.compare_map then takes every pair of neighbouring cells with different labels and asks
the period-1 orbit, continued from one cell to the other, whether it changes stability or contact class between
them; such a change is caused by the orbit and must lie within one cell of a curve. The others (a coexisting
attractor taking over, a chaotic band changing its period) are not the orbit's and are not counted.

Planes (the paper's cell size of Fig. 16, 4 K x 0.02, unless --quick halves the cells per side):
  dT_s     dT 20..240 K x s 0..0.9 (dT past Fig. 16's 200 K and s past its 0.8: the period-1 orbit's back-flank
           grazing lies at 209..223 K and its period doubling at s = 0.791, both just outside Fig. 16's box)
  omega_F  omega_h 0.4..2.5 x F_h 0..0.25 at s = 0.1, dT = 50 K (46 x 41 cells)

Writes per plane DIR/<plane>/ (curves.npz, curves.csv, regimes.npz, map.npz), DIR/regimes_<plane>.png (the curves
over the map) and DIR/checks_<plane>.csv (every pair of cells), and DIR/regime_boundaries.json (the shares and the
pairs not within one cell of a curve).
"""

from __future__ import annotations

import csv
import json
import time
from pathlib import Path

import numpy as np  # noqa: E402
from common import out_dir, run, save  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.orbits.regimes import compare_map, regimes  # noqa: E402
from gearfmu.cli import OneLineParser  # noqa: E402
from gearfmu.plots import regimes_figure  # noqa: E402

PLANES = {
    "dT_s": {"p1": "dT", "r1": (20.0, 240.0), "n1": 56, "p2": "s", "r2": (0.0, 0.9), "n2": 46, "fixed": {}},
    "omega_F": {"p1": "omega_h", "r1": (0.4, 2.5), "n1": 46, "p2": "F_h", "r2": (0.0, 0.25), "n2": 41,
                "fixed": {"s": 0.1, "dT": 50.0}},
}
REST = {"x0": 0.0, "v0": 0.0}


def check_plane(name: str, quick: bool, jobs: int | None, out: Path) -> dict[str, object]:
    """Map, regimes and the cell-by-cell check of one plane; its summary."""
    c = PLANES[name]
    n1, n2 = (c["n1"] + 1) // 2 if quick else c["n1"], (c["n2"] + 1) // 2 if quick else c["n2"]
    params = {**c["fixed"], **REST}
    d = out / name
    t0 = time.perf_counter()
    m = gearfmu.map2d(c["p1"], np.linspace(*c["r1"], n1), c["p2"], np.linspace(*c["r2"], n2), params, flanks=True,
                      jobs=jobs, progress=False)
    d.mkdir(parents=True, exist_ok=True)
    m.save(d / "map.npz")
    t1 = time.perf_counter()
    reg = regimes(c["p1"], c["r1"], c["p2"], c["r2"], params, overlay=m, out=d)
    t2 = time.perf_counter()
    checks = compare_map(m, reg.curves, params)
    t3 = time.perf_counter()
    fig = regimes_figure(reg.curves, m, title=f"Period-1 orbit's boundaries over the settled map from rest "
                         f"({n1} x {n2} cells)")
    save(fig, out / f"regimes_{name}.png", dpi=110)
    with open(out / f"checks_{name}.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["row_a", "col_a", "row_b", "col_b", "label_a", "label_b", "caused", "orbit_a", "orbit_b",
                    "distance_cells", "near"])
        for k in checks:
            w.writerow([*k.a, *k.b, *k.labels, k.caused, *k.orbit, f"{k.distance:.3f}", k.near])
    caused = [k for k in checks if k.caused]
    far = [k for k in caused if not k.near]
    share = 1.0 - len(far) / len(caused) if caused else 1.0
    xs, ys = m.xvalues, m.yvalues
    summary = {
        "plane": name, "cells": [n1, n2], "pairs_changed": len(checks), "caused_by_period_1": len(caused),
        "within_one_cell": len(caused) - len(far), "share": share,
        "not_within_one_cell": [{"a": [float(xs[k.a[1]]), float(ys[k.a[0]])],
                                 "b": [float(xs[k.b[1]]), float(ys[k.b[0]])], "labels": list(k.labels),
                                 "orbit": list(k.orbit), "distance_cells": k.distance} for k in far],
        "curves": [{"label": cv.label, "points": len(cv), "stopped": list(cv.stopped)} for cv in reg.curves],
        "seconds": {"map": t1 - t0, "regimes": t2 - t1, "check": t3 - t2},
    }
    print(f"{name}: {len(reg.curves)} curves; {len(checks)} neighbouring pairs change label, {len(caused)} of them by "
          f"the period-1 orbit, {len(caused) - len(far)} within one cell of a curve ({100 * share:.1f} %); map "
          f"{t1 - t0:.0f} s, regimes {t2 - t1:.0f} s, check {t3 - t2:.0f} s")
    for k in far:
        print(f"  not within one cell: {c['p1']} {xs[k.a[1]]:.4g} -> {xs[k.b[1]]:.4g}, {c['p2']} {ys[k.a[0]]:.4g} -> "
              f"{ys[k.b[0]]:.4g}: {k.labels[0]} | {k.labels[1]} (orbit {k.orbit[0]} -> {k.orbit[1]}, "
              f"{k.distance:.1f} cells)")
    return summary


def main(argv=None):
    p = OneLineParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="half the cells per side")
    p.add_argument("--jobs", type=int, default=None, help="worker processes of the maps (default: all cores)")
    p.add_argument("--only", action="append", choices=sorted(PLANES), help="only these planes (repeatable)")
    args, _ = p.parse_known_args(argv)
    out = out_dir(args)
    results = [check_plane(name, args.quick, args.jobs, out) for name in (args.only or PLANES)]
    (out / "regime_boundaries.json").write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main))
