"""Operating map of a real gear: its regime boundaries over pinion speed (rpm) x temperature rise (K), at three loads.

    python scenarios/operating_map.py --out DIR [--quick] [--gear paper|second] [--rpm LO HI]

A gear (geometry and steel through gearfmu.stiffness, inertias, nominal backlash, transmission-error amplitude,
load) becomes SpurGearMesh parameters through gearfmu.gear_parameters, whose conversions (GearParameters.factors)
map the pinion speed to omega_h, the load torque to F_m and the error to F_h. For each load torque (half, the
nominal, twice the nominal) gearfmu.regimes follows every boundary curve of the period-1 orbit over
(omega_h, dT), drawn with the speed in rpm: its grazings (loss of drive-flank contact: rattle; back-flank
contact: double-flank impacts), folds, period doublings and growth curves, over the orbit's regions (single
flank / loss of contact / both flanks / unstable). The table gives, per speed: the period-1 orbit's state at
50 K; the largest dT without back-flank contact (the first back-flank grazing of the period-1 orbit continued
in dT from the coldest at that speed; "none below" where it keeps off the back flank up to the range's end,
95 % of the dT at which the backlash closes); and the largest transmission-error amplitude with permanent
single-flank contact (a one-parameter continuation of the period-1 orbit in F_h from zero at the nominal dT: its
first loss-of-contact grazing; 0 where the mesh stiffness alone makes the teeth separate).

In this model dT moves only b': while the orbit keeps off the back flank its motion relative to the drive flank
does not depend on dT, so loss of contact and the largest error do not depend on dT, and every dT boundary is
a back-flank one.

Gears (--gear, default both):
  paper   m = 5 mm, z = 20/40, b = 20 mm, steel; I1 = 0.0015, I2 = 0.025 kg m^2; load 80 N m; backlash 0.2 mm;
          error 10 um; b_c = 0.1 mm (scenarios/mesh_stiffness.py's example)
  second  m = 4 mm, z = 25/50, b = 15 mm, steel; I1 = 0.001, I2 = 0.012 kg m^2; load 40 N m; backlash 0.2 mm;
          error 10 um; b_c = 0.1 mm (the "your own gear" example of docs/guide/drivetrain.md)

Writes DIR/operating_map_<gear>.png (three panels), DIR/operating_map_<gear>.csv (the table),
DIR/operating_map_<gear>.json (curves per load, the table, timings) and DIR/<gear>_<torque>Nm/ (curves.npz,
curves.csv, regimes.npz).
"""

from __future__ import annotations

import csv
import json
import os
import time
from pathlib import Path

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from common import out_dir, run, save  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.orbits.periodic import ContinuationOptions, OrbitError  # noqa: E402
from gearfmu.analysis.orbits.regimes import regimes  # noqa: E402
from gearfmu.cli import OneLineParser  # noqa: E402
from gearfmu.plots import regimes_axes  # noqa: E402
from gearfmu.studies.operating import GEARS, LOADS, NOMINAL_DT, RPM, thermal_limit  # noqa: E402


def largest_error(params: dict[str, float], f_hi: float) -> float:
    """Return the largest F_h with permanent single-flank contact at these parameters (0 if none)."""
    start = 1e-6
    try:
        o = gearfmu.periodic_orbit({**params, "F_h": start})
    except OrbitError:
        return float("nan")
    if o.extremes[0] <= o.clearance:
        return 0.0
    try:
        br = gearfmu.continuation("F_h", start, f_hi, params, guess=o.state,
                                  options=ContinuationOptions(max_points=600, tol=1e-11))
    except OrbitError:
        return float("nan")
    hits = [f.value for f in br.bifurcations if f.test == "grazing free"]
    return min(hits) if hits else float("inf")


def along_dT(params: dict[str, float], grid: object, box: tuple[float, float]) -> tuple[str, float, str]:
    """Follow the period-1 orbit at one speed from the coldest dT upwards.

    Returns its state at the nominal dT, the dT of its first back-flank contact (inf: none in the box; 0:
    already at the coldest) and a note where the continuation stopped short.
    """
    from gearfmu.analysis.orbits.regimes import orbit_state

    i0 = int(np.argmin(np.abs(grid.yvalues - box[0])))
    near = np.argsort(np.abs(grid.xvalues - params["omega_h"]))[:2]
    guesses = [grid.points[i0, j] for j in near if np.all(np.isfinite(grid.points[i0, j]))] + [None]
    for z in guesses:
        try:
            br = gearfmu.continuation("dT", box[0], box[1], params, guess=z,
                                      options=ContinuationOptions(max_points=800, tol=1e-11))
            break
        except OrbitError:
            continue
    else:
        return "not found", float("nan"), "no period-1 orbit at the coldest dT"
    k = int(np.argmin(np.abs(br.values - NOMINAL_DT)))
    try:
        state = orbit_state(gearfmu.periodic_orbit({**params, "dT": NOMINAL_DT}, guess=br.points[k, 0]))
    except OrbitError:
        state = "not found"
    backs = [f.value for f in br.bifurcations if f.test == "grazing back"]
    if br.impacts[0] in ("back", "both"):
        return state, 0.0, "back-flank contact already at the coldest dT"
    if backs:
        return state, min(backs), ""
    if br.stopped != "end of range":
        return state, float("nan"), f"followed to dT = {br.values.max():.4g} K only: {br.stopped}"
    return state, float("inf"), ""


def _setup(name: str, rpm: tuple[float, float]) -> tuple[object, float, tuple[float, float], tuple[float, float]]:
    """Return the gear's parameters, its thermal limit, and the (omega_h, dT) box."""
    spec = GEARS[name]
    gp = gearfmu.gear_parameters(spec["pair"], spec["I1"], spec["I2"], spec["speed"], spec["torque"], spec["b_c"],
                                 spec["error"], backlash=spec["backlash"])
    limit = thermal_limit(gp.params)
    w_box = tuple(float(gp.model_value("speed", r * RPM)[1]) for r in rpm)
    return gp, limit, w_box, (0.0, 0.95 * limit)


def one_load(name: str, k: float, rpm: tuple[float, float], quick: bool, out: Path) -> dict[str, object]:
    """Regimes of one load (written to DIR/<gear>_<torque>Nm) and its table rows; runs in a worker process."""
    spec = GEARS[name]
    gp, _, w_box, dT_box = _setup(name, rpm)
    torque = k * spec["torque"]
    params = gp.at(torque=torque)
    d = out / f"{name}_{torque:g}Nm"
    reg = regimes("omega_h", w_box, "dT", dT_box, params, seeds=1 if quick else 3, resolution=21 if quick else 41,
                  out=d)
    rows = []
    for r in np.linspace(*rpm, 5 if quick else 9):
        w = float(gp.model_value("speed", r * RPM)[1])
        at = {**params, "omega_h": w}
        f_max = largest_error({**at, "dT": NOMINAL_DT}, 20 * params["F_h"])
        state, back, note = along_dT(at, reg.regions, dT_box)
        rows.append({"torque_Nm": torque, "rpm": float(r), "omega_h": w,
                     f"period_1_orbit_at_{NOMINAL_DT:g}K": state, "largest_dT_without_back_flank_K": back,
                     "dT_note": note, "largest_error_single_flank_um": f_max * spec["b_c"] * 1e6,
                     "error_searched_up_to_um": 20 * params["F_h"] * spec["b_c"] * 1e6})
    return {"torque_Nm": torque, "F_m": params["F_m"], "dir": str(d), "rows": rows,
            "curves": [{"label": c.label, "points": len(c), "stopped": list(c.stopped)} for c in reg.curves],
            "regions": reg.as_dict()["regions"]}


def one_gear(name: str, rpm: tuple[float, float], quick: bool, out: Path, jobs: int) -> dict[str, object]:
    """Make the map, table and figure of one gear (its three loads on ``jobs`` processes)."""
    from concurrent.futures import ProcessPoolExecutor

    spec = GEARS[name]
    t0 = time.perf_counter()
    gp, limit, w_box, dT_box = _setup(name, rpm)
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        loads = list(pool.map(one_load, [name] * len(LOADS), LOADS, [rpm] * len(LOADS), [quick] * len(LOADS),
                              [out] * len(LOADS)))
    table = [row for load in loads for row in load.pop("rows")]
    _figure(name, spec, limit, gp, loads, out)
    with open(out / f"operating_map_{name}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    seconds = time.perf_counter() - t0
    summary = {"gear": name, "thermal_limit_K": limit, "dT_box": list(dT_box), "rpm": list(rpm),
               "omega_h_box": list(w_box), "params": gp.params, "loads": loads, "table": table, "seconds": seconds,
               "jobs": jobs}
    (out / f"operating_map_{name}.json").write_text(json.dumps(summary, indent=1))
    print(f"{name} gear: backlash closes at dT = {limit:.1f} K; {seconds:.0f} s on {jobs} processes")
    key = f"period_1_orbit_at_{NOMINAL_DT:g}K"
    head = f"P1 orbit at {NOMINAL_DT:g} K"
    print(f"  {'load':>6s} {'rpm':>7s} {head:>26s} {'largest dT, no back flank':>26s} "
          f"{'largest error, single flank':>28s}")
    for row in table:
        dt, e = row["largest_dT_without_back_flank_K"], row["largest_error_single_flank_um"]
        text = f"none below {dT_box[1]:.0f} K" if dt == float("inf") else f"{dt:.1f} K"
        etext = f"> {row['error_searched_up_to_um']:.0f} um" if e == float("inf") else f"{e:.2f} um"
        print(f"  {row['torque_Nm']:6g} {row['rpm']:7.0f} {row[key]:>26s} {text:>26s} {etext:>28s}")
    return summary


def _figure(name: str, spec: dict, limit: float, gp: object, loads: list[dict], out: Path) -> None:
    from gearfmu.analysis.orbits.boundaries import load_curves
    from gearfmu.analysis.orbits.regimes import load_orbit_regions

    to_rpm = (lambda w: np.asarray(w) / gp.factors["speed"][1] / RPM, "pinion speed (rpm)")
    fig, axs = plt.subplots(1, len(loads), figsize=(16, 6.2), sharey=True)
    handles, seen = [], {}
    for ax, load in zip(axs, loads, strict=True):
        handles, _ = regimes_axes(ax, load_curves(load["dir"]), load_orbit_regions(load["dir"]),
                                  axes=(to_rpm, (np.asarray, "temperature rise ΔT (K)")))
        ax.set_title(f"load {load['torque_Nm']:g} N m (F_m = {load['F_m']:.4g})", fontsize=10)
        for line in ax.get_lines():
            if line.get_label() and not line.get_label().startswith("_"):
                seen.setdefault(line.get_label(), line)
    fig.legend(list(seen.values()), list(seen), loc="lower center", ncol=3, fontsize=8)
    axs[-1].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7,
                   title="period-1 orbit")
    fig.suptitle(f"Operating map of the {name} gear (m = {spec['pair'].module * 1e3:g} mm, z = {spec['pair'].z1}/"
                 f"{spec['pair'].z2}, error {spec['error'] * 1e6:g} um, backlash {spec['backlash'] * 1e3:g} mm; "
                 f"the backlash closes at dT = {limit:.1f} K)", fontsize=11)
    fig.subplots_adjust(left=0.05, right=0.86, top=0.88, bottom=0.22, wspace=0.08)
    save(fig, out / f"operating_map_{name}.png", dpi=100)


def main(argv=None):
    p = OneLineParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--quick", action="store_true", help="coarser grids, one interior seed line, five table speeds")
    p.add_argument("--gear", action="append", choices=sorted(GEARS), help="only these gears (repeatable)")
    p.add_argument("--rpm", nargs=2, type=float, default=(1000.0, 16000.0), metavar=("LO", "HI"),
                   help="pinion speed range in rpm (default 1000 16000)")
    p.add_argument("--jobs", type=int, default=None, help="processes for the three loads (default: up to 3 cores)")
    args, _ = p.parse_known_args(argv)
    out = out_dir(args)
    out.mkdir(parents=True, exist_ok=True)
    jobs = args.jobs or min(len(LOADS), os.cpu_count() or 1)
    for name in args.gear or GEARS:
        one_gear(name, tuple(args.rpm), args.quick, out, jobs)
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main))
