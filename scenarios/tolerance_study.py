"""Tolerances as probabilities: P(rattle) and P(double-flank impacts) over speed x temperature rise, per accuracy grade.

    python scenarios/tolerance_study.py --out DIR [--quick] [--gear paper|second] [--gear-file g.toml] [--jobs N]

For the two gears of scenarios/operating_map.py at their nominal load: the transmission-error amplitude and the
backlash are uncertain (gearfmu.GearParameters.tolerances), the operating point (speed, dT) is the map's grid, and
gearfmu.probability_maps samples each cell (scrambled Sobol', 8 replicates; a start per sample from the start
region; settled labels) for ISO 1328-1:2013 accuracy grades 5, 6 and 8. Both events come from the same runs.

Assumptions (stated, not from the paper): the amplitude e_a of the first harmonic of the transmission error is the
pinion's single pitch deviation, uniform on [0, f_pT] with f_pT = (0.001 d + 0.4 m + 5) sqrt(2)^(grade - 5) um
(ISO 1328-1:2013, d and m in mm; the pinion's reference diameter), so F_h = e_a / b_c is uniform on [0, f_pT / b_c];
the backlash 2b is uniform on 0.2 +- 0.03 mm; rattle is any loss of drive-flank contact in the settled record
window, double-flank impacts any back-flank contact there. Runs not settled by the cap (4000 periods here) are left
out of a cell's estimate.

With ``--gear-file FILE`` (a gear file, ``gearfmu gear init``) the study runs on that gear instead, at its operating
torque: the backlash uniform over the range its tooth-thickness and centre-distance allowances give
(gearfmu.gear.backlash_range; the assumption above where the file gives no allowances), the grades as above.

Writes DIR/tolerance_<gear>.png (two rows: rattle, double flank; a column per grade), DIR/tolerance_<gear>.json
(every cell's estimate and interval) and prints per grade the probabilities at a reference operating point.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from common import out_dir, run, save  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.probability.maps import probability_maps  # noqa: E402
from gearfmu.cli import OneLineParser  # noqa: E402
from gearfmu.plots import probability_map_axes  # noqa: E402
from gearfmu.studies.operating import GEARS, RPM, thermal_limit  # noqa: E402

GRADES = (5, 6, 8)
EVENTS = ("rattle", "double-flank")
BACKLASH_TOLERANCE = 3e-5  # m: 2b = 0.2 +- 0.03 mm
REFERENCE = (5000.0, 50.0)  # rpm, K: the point the printed table quotes


def from_file(path: str) -> tuple[str, dict[str, object], object]:
    """Return a gear file as the study's gear: its name, a spec like GEARS' and the backlash distribution."""
    gear = gearfmu.load_gear(path)
    gp = gear.parameters()
    spec = {"pair": gear.pair, "torque": gear.wheel_torque(gear.torque), "b_c": gear.thermal_scale,
            "backlash": gear.backlash.nominal if gear.backlash else 2e-4, "gp": gp}
    backlash = gear.distributions().get("b")
    return Path(path).stem, spec, backlash


def one_gear(name: str, quick: bool, jobs: int | None, out: Path, spec: dict[str, object] | None = None,
             backlash: object = None) -> dict[str, object]:
    spec = spec or GEARS[name]
    t0 = time.perf_counter()
    gp = spec.get("gp") or gearfmu.gear_parameters(spec["pair"], spec["I1"], spec["I2"], spec["speed"],
                                                   spec["torque"], spec["b_c"], spec["error"],
                                                   backlash=spec["backlash"])
    limit = thermal_limit(gp.params)
    rpm = np.linspace(1000.0, 8000.0, 5 if quick else 9)
    dts = np.linspace(20.0, 0.9 * limit, 4 if quick else 6)
    ws = np.array([gp.model_value("speed", r * RPM)[1] for r in rpm])
    fig, axs = plt.subplots(len(EVENTS), len(GRADES), figsize=(14, 7.5), sharex=True, sharey=True)
    to_rpm = (lambda w: np.asarray(w) / gp.factors["speed"][1] / RPM, "pinion speed (rpm)")
    cells, table = {}, []
    mesh = None
    for j, grade in enumerate(GRADES):
        unc = gp.tolerances(grade=grade, backlash=(spec["backlash"], BACKLASH_TOLERANCE))
        if backlash is not None:  # the gear file's allowances
            unc["b"] = backlash
        maps = probability_maps(list(EVENTS), unc, "omega_h", ws, "dT", dts, gp.params, n=16 if quick else 64,
                                transient=300, record=64, settle_cap=4000, jobs=jobs, progress=False)
        for i, ev in enumerate(EVENTS):
            m = maps[ev]
            mesh = probability_map_axes(axs[i, j], m, axes=(to_rpm, (np.asarray, "temperature rise ΔT (K)")))
            f_pt = unc["F_h"].args[1] * spec["b_c"] * 1e6
            axs[i, j].set_title(f"P({ev}), grade {grade} (f_pT = {f_pt:.1f} µm)", fontsize=10)
            if i or j:
                axs[i, j].set_ylabel("" if j else axs[i, j].get_ylabel())
            cells[f"{ev} grade {grade}"] = {"estimate": m.estimate.tolist(), "low": m.low.tolist(),
                                            "high": m.high.tolist()}
            ri = int(np.argmin(np.abs(dts - REFERENCE[1])))
            rj = int(np.argmin(np.abs(rpm - REFERENCE[0])))
            table.append({"event": ev, "grade": grade, "rpm": float(rpm[rj]), "dT": float(dts[ri]),
                          "estimate": float(m.estimate[ri, rj]), "interval": [float(m.low[ri, rj]),
                                                                              float(m.high[ri, rj])]})
        runs = maps[EVENTS[0]].runs
    fig.colorbar(mesh, ax=axs, label="probability", shrink=0.8)
    spread = ("backlash from the file's allowances" if backlash is not None
              else f"backlash {spec['backlash'] * 1e3:g} ± {BACKLASH_TOLERANCE * 1e3:g} mm")
    fig.suptitle(f"{name} gear (m = {spec['pair'].module * 1e3:g} mm, z = {spec['pair'].z1}/{spec['pair'].z2}, "
                 f"{spec['torque']:.4g} N m on the wheel): F_h from ISO 1328-1:2013 grades, {spread}", fontsize=11)
    save(fig, out / f"tolerance_{name}.png", dpi=100)
    seconds = time.perf_counter() - t0
    summary = {"gear": name, "rpm": rpm.tolist(), "dT": dts.tolist(), "thermal_limit_K": limit, "cells": cells,
               "reference": table, "runs_per_grade": runs, "seconds": seconds}
    (out / f"tolerance_{name}.json").write_text(json.dumps(summary, indent=1))
    print(f"{name} gear: {len(GRADES)} grades x {len(rpm)} x {len(dts)} cells, {runs} runs per grade, {seconds:.0f} s")
    for row in table:
        lo, hi = row["interval"]
        print(f"  P({row['event']:12s}) grade {row['grade']} at {row['rpm']:.0f} rpm, {row['dT']:.0f} K: "
              f"{row['estimate']:.3f} [{lo:.3f}, {hi:.3f}]")
    return summary


def main(argv=None):
    p = OneLineParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="a 5 x 4 grid, 16 samples per cell")
    p.add_argument("--gear", action="append", choices=sorted(GEARS), help="only these gears (repeatable)")
    p.add_argument("--gear-file", metavar="FILE", default=None,
                   help="a gear file (gearfmu gear init FILE): run the study on it (its allowances give the backlash)")
    p.add_argument("--jobs", type=int, default=None, help="worker processes (default: all cores)")
    args, _ = p.parse_known_args(argv)
    out = out_dir(args)
    out.mkdir(parents=True, exist_ok=True)
    if args.gear_file:
        name, spec, backlash = from_file(args.gear_file)
        one_gear(name, args.quick, args.jobs, out, spec, backlash)
        return 0
    for name in args.gear or GEARS:
        one_gear(name, args.quick, args.jobs, out)
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main))
