"""Grazing scaling laws of the period-1 orbit with both integrators: |mu - mu_s| ~ delta^(1/2), |z - z_s| ~ delta^(3/2).

    python scenarios/grazing_scaling.py --out DIR

Two grazings of the period-1 orbit: the loss of drive-flank contact in omega_h (s = 0.1, dT = 50 K, near
omega_h = 1.41) and the first back-flank contact in dT (s = 0.1, near dT = 222 K). For each, with the
semi-analytic integrator (method = 0) and with DOP853 (method = 1, rtol 1e-12), gearfmu.grazing_scaling locates
the grazing to rounding, computes the orbits at delta = 1e-8 ... 1e-4 on both sides, and fits the two laws against
the smooth branch. Prints a table, writes DIR/grazing_scaling.json and DIR/grazing_scaling.png (log-log).
"""

from __future__ import annotations

import json

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from common import out_dir, run, save  # noqa: E402

import gearfmu  # noqa: E402
from gearfmu.analysis.orbits.grazing import grazing_scaling  # noqa: E402
from gearfmu.analysis.orbits.periodic import ContinuationOptions  # noqa: E402
from gearfmu.cli import OneLineParser  # noqa: E402

TIGHT = ContinuationOptions(tol=1e-12)
METHODS = {"semi-analytic (method 0)": {}, "DOP853 (method 1, rtol 1e-12)": {"method": 1, "rtol": 1e-12}}


def grazings() -> dict[str, object]:
    """Return the two grazings, from one-parameter continuations."""
    w = gearfmu.continuation("omega_h", 1.2, 1.6, {"s": 0.1, "dT": 50.0}, options=TIGHT)
    t = gearfmu.continuation("dT", 200.0, 240.0, {"s": 0.1}, options=TIGHT)
    return {"loss of contact in omega_h": next(f for f in w.bifurcations if f.test == "grazing free"),
            "back-flank contact in dT": next(f for f in t.bifurcations if f.test == "grazing back")}


def main(argv=None):
    p = OneLineParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True, help="output directory")
    args, _ = p.parse_known_args(argv)
    out = out_dir(args)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    fig, axs = plt.subplots(1, 2, figsize=(12, 4.8))
    print(f"{'grazing':28s} {'integrator':30s} {'value':>18s} {'mu exponent':>12s} {'C_mu':>9s} "
          f"{'z exponent':>11s} {'C_z':>9s}")
    for k, (name, f) in enumerate(grazings().items()):
        r0 = None
        for label, extra in METHODS.items():
            r = grazing_scaling(f, extra)
            r0 = r0 if extra else r  # the semi-analytic fit draws the reference slopes
            rows.append({"grazing": name, "integrator": label, **r.as_dict()})
            print(f"{name:28s} {label:30s} {r.value:18.12g} {r.multiplier_exponent:12.4f} "
                  f"{r.multiplier_coefficient:9.3g} {r.state_exponent:11.4f} {r.state_coefficient:9.3g}")
            style = "-o" if not extra else "--x"
            axs[k].loglog(r.delta, r.multiplier_change, style, color="C0", label=f"|mu - mu_smooth|, {label}")
            axs[k].loglog(r.delta, r.state_change, style, color="C3", label=f"|z* - z*_smooth|, {label}")
        axs[k].loglog(r.delta, 0.3 * r0.multiplier_coefficient * r.delta ** 0.5, ":", color="0.4", label="delta^(1/2)")
        axs[k].loglog(r.delta, 0.3 * r0.state_coefficient * r.delta ** 1.5, "-.", color="0.4", label="delta^(3/2)")
        axs[k].set_xlabel(f"delta = |{f.param} - {f.param}_grazing| (crossing side)")
        axs[k].set_title(f"{name} ({f.param} = {r.value:.9g})", fontsize=10)
        axs[k].set_ylim(1e-17, 1)
    axs[0].set_ylabel("difference from the smooth branch")
    axs[1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    save(fig, out / "grazing_scaling.png", dpi=110)
    (out / "grazing_scaling.json").write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(run(main))
