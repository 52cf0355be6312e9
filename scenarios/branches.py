"""Every branch continued: each periodic family a census finds, continued up and down, with up and down follows.

    python scenarios/branches.py --out DIR [--quick] [--sweeps NAME ...] [the scenarios' options]

For each of the paper's sweeps (Fig. 4, Tables 1-3), a census with settled labels from the documented 20 starts
(scenarios/choices_scan.py) at a few values finds the periodic families; each family (a periodic attractor with
a global id, matched value to value) is continued with gearfmu.continuation from the first value where it is
found, upwards to the end of the range and downwards to its start (switch=True: period doublings are followed
onto the doubled branch), and every fold, period doubling and grazing met on the way is listed. Beside them, a
sweep with --follow from rest upwards, and one downwards from the last state of the upward one, show where the
followed state jumps: a jump at different values up and down is a hysteresis loop. So do follows up and down
from every other settled attractor of the census (from the first value where it is found; at most four per
sweep): a follow that stays on its attractor past where the follow from rest jumps shows the loop the follow
from rest cannot. Writes DIR/branches.json and
one figure per sweep (DIR/branches_<table>.png): the continued branches (stable solid, unstable dashed) and the
two follows' section points (the hysteresis loops) over the census's section points of every start.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from common import base_params, parser, resolve  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.attractors import census  # noqa: E402
from gearfmu.analysis.grids.sweep import rounded_grid  # noqa: E402
from gearfmu.analysis.orbits.periodic import OrbitError  # noqa: E402
from gearfmu.plots import branch_segments  # noqa: E402
from gearfmu.studies.paper import STARTS, SWEEPS  # noqa: E402


def families(c: gearfmu.Census) -> dict[int, tuple[float, int, np.ndarray]]:
    """Return each periodic family of a census: id -> (first value where found, period, one section point)."""
    out: dict[int, tuple[float, int, np.ndarray]] = {}
    for value, row in zip(c.values, c.attractors, strict=True):
        for a in row:
            if a.motion == "periodic" and a.period and a.id not in out and len(a.points):
                out[a.id] = (float(value), int(a.period), a.points[0].copy())
    return out


def _branch_record(b: object) -> dict:
    """Return a branch (and its children) as JSON: values, stability, period, bifurcations, why it stopped."""
    return {"period": b.period, "values": [float(v) for v in b.values], "stable": [bool(s) for s in b.stable],
            "impacts": [str(i) for i in b.impacts], "stopped": b.stopped,
            "bifurcations": [{"kind": f.kind, "value": float(f.value), "detail": f.detail} for f in b.bifurcations],
            "children": [_branch_record(ch) for ch in b.children]}


def continue_family(param: str, lo: float, hi: float, params: dict, value: float, period: int,
                    point: np.ndarray) -> dict[str, object]:
    """Continue one family up (to hi) and down (to lo) from its first orbit; what failed is said."""
    out: dict[str, object] = {}
    for name, stop in (("up", hi), ("down", lo)):
        if abs(stop - value) < 1e-12:
            continue
        try:
            out[name] = gearfmu.continuation(param, value, stop, params, period=period, guess=point, switch=True)
        except (OrbitError, ValueError) as exc:  # no orbit near the census point (e.g. it was a long period)
            out[name] = f"not continued: {exc}"
    return out


def follows(param: str, lo: float, hi: float, params: dict, num: int, args: object) -> tuple:
    """Up from rest and down from the up follow's last state, both with --follow."""
    values = rounded_grid(lo, hi, num)
    up = gearfmu.sweep(param, values, params, follow=True, transient=args.transient, record=32, jobs=1,
                       progress=False)
    down = gearfmu.sweep(param, values[::-1], params, follow=True, starts=[up.section()[-1, 0, -1]],
                         transient=args.transient, record=32, jobs=1, progress=False)
    return up, down


#: The most attractors (besides the one reached from rest) followed from, per sweep.
MAX_OTHER_FOLLOWS = 4


def other_follows(c: gearfmu.Census, param: str, params: dict, num: int, args: object, up: object
                  ) -> list[tuple[str, str, object]]:
    """Follow every other settled attractor of the census up and down from the first value where it is found.

    "Other": a periodic, chaotic or quasi-periodic attractor (a census id) whose section points lie more than
    1e-3 from where the follow from rest is at that value. A follow from such a state that stays on its
    attractor past where the follow from rest jumps is a hysteresis loop the follow from rest cannot show.
    Returns (direction, the attractor's label and value, the follow's SweepResult), at most
    :data:`MAX_OTHER_FOLLOWS` attractors (the first found along the sweep).
    """
    full = rounded_grid(float(c.values[0]), float(c.values[-1]), num)
    rest = up.section()[:, 0, -1]  # where the follow from rest is, per value of its grid
    seen: set[int] = set()
    out = []
    followed = 0
    for value, row in zip(c.values, c.attractors, strict=True):
        near = rest[int(np.argmin(np.abs(up.values - value)))]
        for a in row:
            if a.id in seen or a.motion not in ("periodic", "chaotic", "quasi-periodic") or not len(a.points):
                continue
            seen.add(a.id)
            if np.min(np.linalg.norm(a.points - near, axis=1)) <= 1e-3 or followed == MAX_OTHER_FOLLOWS:
                continue
            followed += 1
            for direction, vals in (("up", full[full > value]), ("down", full[full < value][::-1])):
                if len(vals):
                    sw = gearfmu.sweep(param, np.concatenate([[value], vals]), params, follow=True,
                                       starts=[a.points[0]], transient=args.transient, record=32, jobs=1,
                                       progress=False)
                    out.append((direction, f"{a.label.split(',')[0]} at {param} = {value:.4g}", sw))
    return out


def _plot(name: str, param: str, fams: dict, up: object, down: object, path: Path,
          c: gearfmu.Census | None = None, others: list | None = None) -> None:
    """Draw the continued branches over the census (every start's section points) and the follows."""
    fig, ax = plt.subplots(figsize=(8, 5))
    if c is not None:
        px = c.sweep.poincare_x  # (values, starts, record)
        ax.plot(np.repeat(c.values, px.shape[1] * px.shape[2]), px.ravel(), ".", ms=2.5, color="0.75",
                label=f"census ({px.shape[1]} starts, settled)", zorder=0)
    colours = ("tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink", "tab:olive", "tab:cyan",
               "tab:gray")  # up to 4 attractors, up and down
    extra = [(sw, colour, f"follow {d} from {lab}") for (d, lab, sw), colour in
             zip(others or [], colours, strict=False)]
    for sw, colour, label in ((up, "tab:blue", "follow up (from rest)"), (down, "tab:red", "follow down"), *extra):
        xs = np.repeat(sw.values, sw.poincare_x.shape[2])
        ax.plot(xs, sw.poincare_x[:, 0, :].ravel(), ".", ms=1.5, color=colour, alpha=0.5, label=label)
    for branches in fams.values():
        for b in (x for x in branches.values() if not isinstance(x, str)):
            stack = [b]
            while stack:
                br = stack.pop()
                stack += br.children
                for k in range(br.points.shape[1]):
                    y = br.points[:, k, 0]
                    for flag, style, lw, colour in ((True, "-", 1.2, "k"), (False, "--", 0.8, "0.3")):
                        ax.plot(br.values, np.where(branch_segments(br.stable, flag), y, np.nan), style, lw=lw,
                                color=colour)
    ax.set_xlabel(param)
    ax.set_ylabel("x on the Poincaré section")
    ax.set_title(f"{name}: every periodic family continued (solid stable, dashed unstable)", fontsize=10)
    for handle in ax.legend(fontsize=8, loc="best", markerscale=5).legend_handles:
        handle.set_alpha(1.0)  # the follows' colours told apart in the legend, not 8 faint dots
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_sweep(name: str, args: object, out: Path) -> dict:
    """Census, families, continuation up and down, follows; the JSON record of one sweep."""
    param, _, (lo, hi), fixed = SWEEPS[name]
    params = base_params(args, **fixed)
    c = census(param, rounded_grid(lo, hi, args.num), params, starts=np.array(STARTS), transient=args.transient,
               record=args.record, settle=True, jobs=args.jobs, progress=False)
    fams = {fid: continue_family(param, lo, hi, params, v, p, z) for fid, (v, p, z) in families(c).items()}
    up, down = follows(param, lo, hi, params, 4 * args.num, args)
    others = other_follows(c, param, params, 4 * args.num, args, up)
    slug = name.split(" (")[0].lower().replace(" ", "").replace(".", "")
    _plot(name, param, fams, up, down, out / f"branches_{slug}.png", c, others)
    record = {str(fid): {d: (b if isinstance(b, str) else _branch_record(b)) for d, b in br.items()}
              for fid, br in fams.items()}
    return {"param": param, "families": record, "follow_up": up.intervals().__str__(),
            "follow_down": down.intervals().__str__(),
            "follow_from_others": [{"direction": d, "from": lab, "intervals": sw.intervals().__str__()}
                                   for d, lab, sw in others]}


def _print(name: str, r: dict) -> None:
    print(f"\n{name}: {len(r['families'])} periodic families (numbered here; the census numbers every attractor, "
          f"the non-periodic ones too)")
    for k, (fid, br) in enumerate(r["families"].items(), start=1):
        tag = f"family {k} (census attractor #{fid})"
        for d, b in br.items():
            if isinstance(b, str):
                print(f"  {tag} {d}: {b}")
                continue
            kinds = ", ".join(f"{f['kind']} at {f['value']:.6g}" for f in b["bifurcations"]) or "none"
            print(f"  {tag} P{b['period']} {d} from {b['values'][0]:.6g}: over {min(b['values']):.6g} .. "
                  f"{max(b['values']):.6g} ({b['stopped']}); {kinds}")
    print("  follow up:\n    " + r["follow_up"].replace("\n", "\n    "))
    print("  follow down:\n    " + r["follow_down"].replace("\n", "\n    "))
    for f in r.get("follow_from_others", []):
        print(f"  follow {f['direction']} from {f['from']}:\n    " + f["intervals"].replace("\n", "\n    "))


def main(argv: list[str] | None = None) -> int:
    p = parser(__doc__.splitlines()[0], quick_num=7, full_num=21)
    p.add_argument("--sweeps", nargs="+", choices=list(SWEEPS), metavar="NAME", help="some of the sweeps")
    args = resolve(p.parse_args(argv))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    results = {}
    for name in args.sweeps or SWEEPS:
        results[name] = run_sweep(name, args, out)
        _print(name, results[name])
    (out / "branches.json").write_text(json.dumps(results, indent=1))
    print(f"\nbranches of {len(results)} sweeps in {time.perf_counter() - t0:.0f} s; {out / 'branches.json'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
