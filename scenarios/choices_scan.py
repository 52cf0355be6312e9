"""Which unstated choices, if any, reproduce each row of the paper's Tables 1-3.

    python scenarios/choices_scan.py --out DIR [--quick]

For each table the sweep is run as an attractor census (gearfmu.census) from a documented start set — a
4 x 4 grid over [-1.5, 1.5]^2 plus four states beyond either flank, (±0.8, 0) and (±0.8, ∓0.5) — at the
default choices and with one unstated choice changed at a time (the stated parameters F_m, xi, F_h, b, omega_h
are never changed):

* the thermal scale b_c (nominal backlash 2·b·b_c = b_c mm for b = 0.5): 0.1, 0.2 (default), 0.4, 0.8, 1.6 mm;
* the excitation phase phi_h: 0 (default), pi/2, pi, 3pi/2;
* the transient: 1000 (default) and 4000 periods;
* for Table 3 only, the s behind it: 0.1, 0.3, 0.45, 0.6 (default), 0.8.

A row is scored by the share of its parameter values at which an attractor of the claimed kind exists from
any start ("any start" is what a paper's single diagram could have shown). Prints, for every table, rows x
choices as percentages and writes DIR/choices_scan.csv and DIR/choices_scan.json, and for the default
choices every attractor over each sweep with its basin fraction (DIR/table<k>_census.png, DIR/table<k>_census/).
"""

import argparse
import csv
import json
import math
import time
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import gearfmu  # noqa: E402
from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.plots import census_figure  # noqa: E402
from gearfmu.studies.paper import STARTS, TABLES  # noqa: E402


def variants(table: str) -> dict[str, tuple[dict[str, float], int]]:
    """Choice name -> (parameter overrides, transient)."""
    out: dict[str, tuple[dict[str, float], int]] = {"default": ({}, 1000)}
    for bc in (0.1, 0.4, 0.8, 1.6):
        out[f"b_c = {bc:g} mm"] = ({"b_c": bc * 1e-3}, 1000)  # b_c is in m (SI, SpurGearMesh 2.0.0)
    for k, name in ((1, "pi/2"), (2, "pi"), (3, "3pi/2")):
        out[f"phi_h = {name}"] = ({"phi_h": k * math.pi / 2}, 1000)
    out["transient 4000"] = ({}, 4000)
    if table.startswith("Table 3"):
        for s in (0.1, 0.3, 0.45, 0.8):
            out[f"s = {s:g}"] = ({"s": s}, 1000)
    return out


def interference_limit(fixed: dict[str, float]) -> float:
    """Largest dT (in 1 K steps up to 200) with b' >= 0 for these parameters."""
    for dT in range(200, 0, -1):
        try:
            if gearfmu.simulate({**fixed, "dT": float(dT)}, t_end=1e-3).b_eff >= 0.0:
                return float(dT)
        except RuntimeError:
            continue
    return 0.0


def matches(attractor, claim: str) -> bool:
    if claim == "chaotic":
        return attractor.motion == "chaotic"
    n = int(claim.split("-")[1])
    return attractor.motion == "periodic" and attractor.period == n


def score(rows, values, attractors):
    """Share of the values of each row with an attractor of the claimed kind (None: row outside the range)."""
    out = []
    for a, b, claim in rows:
        idx = [i for i, v in enumerate(values) if a - 1e-12 <= v <= b + 1e-12]
        if not idx:
            nearest = int(np.argmin(np.abs(values - a)))
            idx = [nearest] if abs(values[nearest] - a) <= (values[1] - values[0]) else []
        out.append(None if not idx else float(np.mean([any(matches(t, claim) for t in attractors[i]) for i in idx])))
    return out


def run_table(table: str, out: Path, num: int, record: int, transient: int | None, jobs: int | None,
              settle: bool = True) -> dict:
    """Census of one table's sweep for every choice; the default one's attractors saved with a figure."""
    param, rows, (lo, hi), fixed = TABLES[table]
    results = {}
    for name, (over, default_transient) in variants(table).items():
        params = {**fixed, **over}
        top = min(hi, interference_limit(params)) if param == "dT" else hi
        trans = default_transient if transient is None else transient * (4 if default_transient > 1000 else 1)
        c = census(param, np.linspace(lo, top, num), params, starts=STARTS, transient=trans, record=record,
                   jobs=jobs, progress=False, settle=settle)
        unsettled = int(sum(a.fraction * len(STARTS) for row in c.attractors for a in row if a.motion == "transient"))
        results[name] = {"range": [lo, top], "shares": score(rows, c.values, c.attractors), "transient": unsettled}
        if name == "default":  # every attractor over the sweep, with basin fractions
            slug = table.split(" (")[0].lower().replace(" ", "")
            c.save(out / f"{slug}_census")
            fig = census_figure(c, title=f"{table} at the default choices: attractors from {len(STARTS)} starts")
            fig.savefig(out / f"{slug}_census.png", dpi=110)
            plt.close(fig)
    return results


def print_table(table: str, results: dict) -> None:
    rows = TABLES[table][1]
    print(f"\n{table}: share of each row's values with an attractor of the claimed kind (any of {len(STARTS)} "
          f"starts)")
    names = list(results)
    print("  " + f"{'paper row':24s}" + "".join(f"{n:>15s}" for n in names))
    for i, (a, b, claim) in enumerate(rows):
        cells = [results[n]["shares"][i] for n in names]
        print("  " + f"{f'{a:g}..{b:g} {claim}':24s}"
              + "".join(f"{'-' if c is None else f'{100 * c:.0f} %':>15s}" for c in cells))
    means = {n: np.mean([c for c in results[n]["shares"] if c is not None]) for n in names}
    best = max(means, key=means.get)
    print("  mean over the rows: " + ", ".join(f"{n} {100 * m:.0f} %" for n, m in means.items()))
    unsettled = {n: r.get("transient", 0) for n, r in results.items() if r.get("transient")}
    if unsettled:  # runs not settled by the cap: in no share, counted here
        print("  runs not settled (left out of the shares): " + ", ".join(f"{n} {k}" for n, k in unsettled.items()))
    print(f"  best: {best} ({100 * means[best]:.0f} %)")


def write_files(out: Path, results: dict, num: int, record: int) -> None:
    with open(out / "choices_scan.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["table", "choice", "row", "claim", "share", "range_lo", "range_hi"])
        for table, by_choice in results.items():
            for name, r in by_choice.items():
                for (a, b, claim), share in zip(TABLES[table][1], r["shares"], strict=True):
                    w.writerow([table, name, f"{a:g}..{b:g}", claim, "" if share is None else repr(share), *r["range"]])
    (out / "choices_scan.json").write_text(json.dumps({"starts": STARTS, "num": num, "record": record,
                                                       "results": results}, indent=1))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true", help="31 values per sweep, record 64 (default 61, 128)")
    p.add_argument("--jobs", type=int, default=None)
    p.add_argument("--num", type=int, default=None, help="values per sweep (overrides --quick's)")
    p.add_argument("--transient", type=int, default=None, help="transient of the default runs (1000)")
    p.add_argument("--settle", action=argparse.BooleanOptionalAction, default=True,
                   help="settled labels (the default; gearfmu.analysis.labels.settled; chaos only after 10 000 "
                        "periods); "
                        "--no-settle: one window after the transient")
    args = p.parse_args(argv)
    num, record = (31, 64) if args.quick else (61, 128)
    num = args.num or num
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = {}
    for table in TABLES:
        results[table] = run_table(table, out, num, record, args.transient, args.jobs, args.settle)
        print_table(table, results[table])
    write_files(out, results, num, record)
    print(f"\nchoices scan in {time.perf_counter() - t0:.0f} s; {out / 'choices_scan.csv'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
