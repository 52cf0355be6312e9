"""The paper's unstated choices scanned jointly: each sweep's best combination, scored cheaply first.

    python scenarios/joint_scan.py --out DIR [--quick] [--budget N] [--best K] [--grid N] [--sweeps NAME ...]

The paper leaves open choices that change its routes; here they vary together, never one at a time:

* the thermal scale: b_c, log-uniform over [0.04, 3.2] mm (b'(50 K) from about 0.1 to 0.495 at b = 0.5);
* the sign of the thermal term of eqs. (6)-(7): b' = b - Delta_b1/(2 b_c) (heating eats backlash, our model) or
  b' = b + Delta_b1/(2 b_c) (read as dT -> -dT, since dT enters only through Delta_b1; its pi e^2 term does not
  change sign, a 0.3 % difference at 200 K);
* the excitation phase phi_h over [0, 2 pi);
* a scale of F_h, log-uniform over [0.5, 2] (the one stated parameter varied: its non-dimensionalisation is not);
* the second and third stiffness harmonics s2, s3 over [0, 0.1] each (the paper's k(t) has one);
* for Table 3 only, the s behind it over [0.1, 0.8] (the paper does not state it; 0.6 is Table 1's).

Stage 1 scores, per sweep, the defaults, the thermal line (the defaults with b_c alone at ``--thermal`` log-spaced
values, each sign) and ``--budget`` combinations of a scrambled Sobol sample of the box (scipy.stats.qmc, seed 0)
cheaply: a census at ``--cheap-num`` values from 5 starts (the rest start and
four beyond either flank), one record window after 600 periods (``settle=False``: a screen, not a label). Its
score is, in this order: whether the FMU refused a value for another reason than thermal interference (such a
combination ranks after every other; e.g. the semi-analytic integrator's Taylor series does not converge for some
large s2, s3), the edit distance between the route of dominant regimes and the paper's (scenarios/routes.py;
values where the FMU refused every start are "interference" or "refused" in the route), then the largest shift of
the matched transitions. For the s sweep (Table 2), the thermal-line values where the rest start's own route
(what a single-start diagram shows) holds the period-doubling cascade P2 → P4 → (P>=8 or chaos) in the screen are
run again with settled labels from an 8 x 8 start grid plus the rest start (at most ``--thermal-medium``); the
smallest b_c with the cascade from rest per sign and the one whose cascade lies nearest the paper's are read from
them (with the share of the starts whose own route holds a cascade). Stage 2 runs the route-aware comparison of
scenarios/routes.py (settled labels, an N x N start grid plus the rest start) at the defaults, the ``--best``
combinations of stage 1 and those thermal scales. Writes DIR/joint_scan.json and DIR/joint_scan.csv (every
combination and its scores) and prints, per sweep, the best
combination, its route and what still differs from the paper's.
"""

from __future__ import annotations

import argparse
import csv
import json
import re
import time
from pathlib import Path

import numpy as np  # noqa: E402
from common import kind, parser, print_table, resolve, save  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.analysis.grids.sweep import rounded_grid  # noqa: E402
from gearfmu.plots import bifurcation_figure, continuation_figure  # noqa: E402
from gearfmu.studies.paper import SWEEPS  # noqa: E402
from gearfmu.studies.routes import compare, dominant, grid_starts, paper_route, route, shares  # noqa: E402
from gearfmu.studies.scan import (  # noqa: E402
    CHEAP_STARTS,
    DEFAULTS,
    REFUSED,
    cascade,
    on_thermal_line,
    params_of,
    refusal,
    sample,
    start_route,
    thermal_onsets,
)


def _at_temperature(fig: object, choice: dict) -> object:
    """Say the temperature of the other sign's runs as it is: dT = -50 was run for 50 K with b' = b + Delta_b1/2b_c.

    The figures' parameter lines read ΔT from the run (negated for that sign); a negative temperature is not what
    was studied.
    """
    if choice.get("sign", 1) < 0:
        for ax in fig.axes:  # type: ignore[attr-defined]
            title = ax.get_title()
            m = re.search(r"ΔT = [−-]([0-9.]+) K", title)
            if m:  # the parameter line keeps its width; the reading of the sign goes on a line of its own
                ax.set_title(title.replace(m.group(0), f"ΔT = {m.group(1)} K")
                             + f"\nthe thermal term read as b' = b + Δb₁/2b_c (run as dT = −{m.group(1)})")
        fig.tight_layout()  # type: ignore[attr-defined]  # room for the added line
    return fig


def evaluate(name: str, choice: dict[str, float], num: int, starts: list | np.ndarray, jobs: int | None,
             **run: object) -> dict:
    """One combination on one sweep: the census, its route of dominant regimes and the comparison."""
    param, rows, (lo, hi), fixed = SWEEPS[name]
    values = rounded_grid(lo, hi, num)
    swept = values * choice["sign"] if param == "dT" else values
    c = census(param, swept, params_of(choice, fixed), starts=starts, jobs=jobs, progress=False, **run)
    per_value = [shares(row) for row in c.attractors]
    labels = [refusal(c.sweep.message[i]) or dominant(s) for i, (s, _) in enumerate(per_value)]
    ours = route(values, labels)
    cmp = compare(ours, paper_route(rows), hi - lo)
    refused = int(sum(lab == REFUSED for lab in labels))
    singles = [start_route(values, c.sweep.motion[:, j], c.sweep.period[:, j]) for j in range(len(starts))]
    return {"choice": choice, "route": ours, "comparison": cmp, "refused": refused,
            "score": [int(refused > 0), cmp["distance"], cmp["largest_shift"]],
            "unsettled": float(np.mean([u for _, u in per_value])), "rest_route": singles[0],
            "cascade_share": float(np.mean([cascade(r) is not None for r in singles]))}


def thermal_stage(name: str, combos: list[dict[str, float]], cheap: list[dict], args: argparse.Namespace
                  ) -> tuple[dict[int, dict], dict[str, int]]:
    """Run the thermal-line values whose screen shows the cascade again, settled from an 8 x 8 start grid.

    At most ``--thermal-medium`` of them, half per sign, each sign's smallest b_c first and the others spread
    over the scale; returns their evaluations and the onsets and best thermal scale read from them.
    """
    pick: list[int] = []
    for sign in (1, -1):  # per sign, its smallest b_c with a screened cascade first, the rest spread over the scale
        found = [i for i in range(1, len(combos)) if on_thermal_line(combos[i]) and combos[i]["sign"] == sign
                 and cascade(cheap[i]["rest_route"])]
        n = args.thermal_medium // 2
        pick += [found[k] for k in sorted(set(np.linspace(0, len(found) - 1, n).astype(int)))] if found and n else []
    starts = grid_starts(8)
    medium = {i: evaluate(name, combos[i], args.num, starts, args.jobs, transient=args.transient,
                          record=args.record) for i in pick}
    for d in medium.values():
        d["cascade"] = cascade(d["rest_route"])
    return medium, thermal_onsets(combos, {i: d["rest_route"] for i, d in medium.items()})


def scan_sweep(name: str, args: argparse.Namespace, dense_starts: np.ndarray) -> dict:
    """Run stage 1 (cheap) over the sample, stage 2 (dense, settled) at the best few.

    For the s sweep the thermal line's screened cascades are run again with settled labels from 65 starts first
    (:func:`thermal_stage`), and stage 2 also runs at the onsets and the best thermal scale found there.
    """
    combos = sample(args.budget, name.startswith("Table 3"), args.thermal)
    t0 = time.perf_counter()
    cheap = [evaluate(name, c, args.cheap_num, CHEAP_STARTS, args.jobs, transient=600, record=64, settle=False)
             for c in combos]
    t1 = time.perf_counter()
    order = sorted(range(len(cheap)), key=lambda i: (cheap[i]["score"], i))
    medium, onsets = thermal_stage(name, combos, cheap, args) if SWEEPS[name][0] == "s" else ({}, {})
    t2 = time.perf_counter()
    best = sorted(set(order[: args.best]) | {0} | set(onsets.values()))  # the defaults always, for comparison
    dense = {i: evaluate(name, combos[i], args.num, dense_starts, args.jobs, transient=args.transient,
                         record=args.record) for i in best}
    for d in dense.values():
        d["cascade"] = cascade(d["rest_route"])
    t3 = time.perf_counter()
    top = min(dense, key=lambda i: (dense[i]["score"], i))
    return {"cheap": cheap, "medium": {str(i): d for i, d in medium.items()},
            "dense": {str(i): d for i, d in dense.items()}, "best": top, "thermal": onsets,
            "seconds": {"cheap": round(t1 - t0, 1), "medium": round(t2 - t1, 1), "dense": round(t3 - t2, 1)}}


def figure_set(out: Path, name: str, choice: dict[str, float], args: argparse.Namespace) -> dict:
    """Draw the route at one combination: bifurcation and exponent diagram, continued branches, the table.

    The diagram is from the screen's five starts with settled labels; the continued period-1 branch with
    switching is drawn over it, and so is the family the rest start's cascade runs on (continued upwards from
    its first period-2 orbit, switching at its period doublings); the rest start's intervals are
    printed beside the paper's. Writes DIR/joint_<tag>_bifurcation.png, DIR/joint_<tag>_continuation.png,
    DIR/joint_<tag>_cascade.png (where the rest start has a cascade) and DIR/joint_<tag>_table.csv.
    """
    param, rows, (lo, hi), fixed = SWEEPS[name]
    if param != "s":
        raise ValueError("the figure set is drawn for the s sweep (Table 2 / Fig. 10)")
    tag = "fig10_best"
    params = params_of(choice, fixed)
    values = rounded_grid(lo, hi, args.fig_num)
    sw = gearfmu.sweep(param, values, params, starts=np.array(CHEAP_STARTS), transient=args.transient,
                       record=args.record, jobs=args.jobs, progress=False)
    b_eff = gearfmu.simulate(params, t_end=1.0).b_eff
    title = f"Table 2 / Fig. 10 at b_c = {choice['b_c_mm']:.3g} mm: b'(50 K) = {b_eff:.4f}"
    save(_at_temperature(bifurcation_figure(sw, title=title, label="time-varying stiffness coefficient s"), choice),
         out / f"joint_{tag}_bifurcation.png")
    br = gearfmu.continuation(param, lo, hi, params, switch=True)
    save(_at_temperature(continuation_figure(br, sw, title=f"{title}: the period-1 branch"), choice),
         out / f"joint_{tag}_continuation.png")
    found = {"bifurcations": [(n, f.kind, float(f.value)) for n, f in br.all_bifurcations()], "b_eff": b_eff}
    c = cascade(start_route(sw.values, sw.motion[:, 0], sw.period[:, 0]))
    if c:
        i0 = int(np.argmin(np.abs(sw.values - c["P2"])))
        guess = sw.section()[i0, 0, -1]
        fam = gearfmu.continuation(param, c["P2"], hi, params, period=2, guess=guess, switch=True)
        save(_at_temperature(continuation_figure(fam, sw, title=f"{title}: the cascade's family"), choice),
             out / f"joint_{tag}_cascade.png")
        found["cascade"] = {**c, "bifurcations": [(n, f.kind, float(f.value)) for n, f in fam.all_bifurcations()]}
    ours = [(iv.start, iv.stop, kind(iv.motion, iv.period)) for iv in sw.intervals(0)]
    print_table(f"{title}: the rest start's intervals beside the paper's Table 2", ours, rows)
    for n, kind_, value in found.get("cascade", {}).get("bifurcations", []):
        print(f"  cascade family: {kind_} at s = {value:.6g} (period-{n} branch)")
    with open(out / f"joint_{tag}_table.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["source", "start", "stop", "motion"])
        w.writerows([("paper", a, b, c) for a, b, c in rows] + [("ours", a, b, c) for a, b, c in ours])
    return {**found, "intervals": ours}


def _choice_text(c: dict[str, float]) -> str:
    sign = "-" if c["sign"] > 0 else "+"
    text = (f"b_c = {c['b_c_mm']:.3g} mm (b' = b {sign} Delta_b1/2b_c), phi_h = {c['phi_h']:.2f}, "
            f"F_h x {c['F_h_scale']:.2f}, s2 = {c['s2']:.3f}, s3 = {c['s3']:.3f}")
    return text + (f", s = {c['s']:.3f}" if "s" in c else "")


def _print(name: str, r: dict) -> None:
    d0, best = r["dense"]["0"], r["dense"][str(r["best"])]
    text = " → ".join(f"{lab} ({a:g}–{b:g})" for lab, a, b in best["route"])
    print(f"\n{name}: {len(r['cheap'])} combinations screened in {r['seconds']['cheap']} s, "
          f"{len(r['medium'])} thermal-line values from 65 starts in {r['seconds']['medium']} s, "
          f"{len(r['dense'])} dense in {r['seconds']['dense']} s")
    for i, d in r["medium"].items():
        c = d["cascade"]
        print(f"  thermal line #{i}: b_c = {d['choice']['b_c_mm']:.3g} mm, sign {d['choice']['sign']:+d}: "
              + (f"cascade from rest P2 {c['P2']:.3g}, P4 {c['P4']:.3g}, chaos {c['chaos']}" if c else
                 "no cascade from rest") + f"; {100 * d['cascade_share']:.0f} % of the starts show one")
    print(f"  defaults: {d0['comparison']['verdict']}")
    for tag, i in r.get("thermal", {}).items():
        d = r["dense"][str(i)]
        c = d.get("cascade")
        chaos = f"chaos from {c['chaos']:.3g}" if c and c["chaos"] is not None else "no chaos after it"
        where = (f"P2 from {c['P2']:.3g}, P4 from {c['P4']:.3g}, {chaos} (largest shift {c['shift']:.3g})" if c
                 else "no cascade from rest in the dense census")
        where += f" ({100 * d['cascade_share']:.0f} % of the starts show one)"
        print(f"  thermal line, {tag}: b_c = {d['choice']['b_c_mm']:.3g} mm: {where}; {d['comparison']['verdict']}")
    print(f"  best (#{r['best']}): {_choice_text(best['choice'])}\n    {best['comparison']['verdict']}; "
          f"runs not settled {100 * best['unsettled']:.1f} %\n    route: {text}")


def _write(out: Path, results: dict, run: dict) -> None:
    (out / "joint_scan.json").write_text(json.dumps({**run, "results": results}, indent=1))
    keys = list(DEFAULTS) + ["s"]
    with open(out / "joint_scan.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["sweep", "index", *keys, "cheap_refused", "cheap_distance", "cheap_shift", "dense_refused",
                    "dense_distance", "dense_shift"])
        for name, r in results.items():
            for i, e in enumerate(r["cheap"]):
                d = r["dense"].get(str(i))
                w.writerow([name, i, *[e["choice"].get(k, "") for k in keys], *e["score"],
                            *(d["score"] if d else ["", "", ""])])


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    """Parse the options and fill their quick and full defaults."""
    p = parser(__doc__.splitlines()[0], quick_num=21, full_num=61)
    p.add_argument("--budget", type=int, default=None, help="combinations screened per sweep (default 128; quick 8)")
    p.add_argument("--best", type=int, default=None,
                   help="combinations run densely per sweep besides the defaults (default 2; quick 1)")
    p.add_argument("--thermal", type=int, default=None,
                   help="b_c values of the thermal line, both signs together (default 64; quick 4)")
    p.add_argument("--thermal-medium", type=int, default=None,
                   help="thermal-line values with a screened cascade run again from 65 starts (default 8; quick 2)")
    p.add_argument("--cheap-num", type=int, default=None, help="values of the screen (default 41; quick 11)")
    p.add_argument("--grid", type=int, default=None, help="N x N starts of the dense stage (default 16; quick 6)")
    p.add_argument("--sweeps", nargs="+", choices=list(SWEEPS), metavar="NAME", help="some of the sweeps")
    p.add_argument("--fig-num", type=int, default=None,
                   help="values of the figure set at Table 2's best (default 161; quick 41; 0: none)")
    args = resolve(p.parse_args(argv))
    args.fig_num = args.fig_num if args.fig_num is not None else (41 if args.quick else 161)
    q = args.quick
    args.budget = args.budget or (8 if q else 128)
    args.best = args.best or (1 if q else 2)
    args.cheap_num = args.cheap_num or (11 if q else 41)
    args.thermal = args.thermal if args.thermal is not None else (4 if q else 64)
    args.thermal_medium = args.thermal_medium if args.thermal_medium is not None else (2 if q else 8)
    args.grid = args.grid or (6 if q else 16)
    return args


def main(argv: list[str] | None = None) -> int:
    args = _arguments(argv)
    dense_starts = grid_starts(args.grid)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = {name: scan_sweep(name, args, dense_starts) for name in (args.sweeps or SWEEPS)}
    for name, r in results.items():
        _print(name, r)
    table2 = "Table 2 (Fig. 10)"
    if table2 in results and args.fig_num:
        r = results[table2]
        pick = r["thermal"].get("best", r["best"])  # the thermal scale whose cascade lies nearest the paper's
        r["figure_set"] = figure_set(out, table2, r["dense"][str(pick)]["choice"], args)
    _write(out, results, {"budget": args.budget, "thermal": args.thermal, "best": args.best,
                          "cheap_num": args.cheap_num, "num": args.num, "dense_starts": len(dense_starts)})
    print(f"\njoint scan of {len(results)} sweeps in {time.perf_counter() - t0:.0f} s; {out / 'joint_scan.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
