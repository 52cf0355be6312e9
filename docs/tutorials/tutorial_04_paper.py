"""
4. Reproducing the paper: what reproduces and what does not
===========================================================

The full account is the :doc:`reproduction report <../reproduction>` (rendered on this site with its
figures; its quick numbers are recomputed by ``python scenarios/report_numbers.py --check``). This tutorial
runs three of its pieces at a quick resolution: Fig. 4, which agrees; Table 2, which does not at the stated
parameters and our default unstated choices; and the variant of the joint scan that brings Fig. 10's
period-doubling route back, shifted. ``python scenarios/paper.py --quick --out out`` runs the whole analysis
(about 45 s on 2 cores), without ``--quick`` at the paper's resolution.
"""

# %%
# Fig. 4: s = 0.1 stays period-1 from 20 to 200 K — agrees
# --------------------------------------------------------
import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.analysis.labels.motion import motion_label
from gearfmu.plots import bifurcation_figure

quick = {"transient": 400, "record": 32, "settle_cap": 3200, "jobs": 2, "progress": False}
fig4 = gearfmu.sweep("dT", np.linspace(20, 200, 37), {"s": 0.1}, starts=3, **quick)
print(fig4.intervals())
print("largest exponent over the sweep:", float(np.nanmax(fig4.lambda_max)))

# %%
# Table 2: the s sweep at 50 K — differs
# --------------------------------------
# The paper's rows, as printed, beside ours from rest (one start) and the attractors of 8 starts:
PAPER_TABLE2 = [(0.0, 0.386, "period-1"), (0.386, 0.4, "period-3"), (0.4, 0.464, "period-2"),
                (0.464, 0.47, "period-4"), (0.47, 0.5, "chaotic"), (0.5, 0.6, "period-2"), (0.6, 0.8, "chaotic")]
values = np.linspace(0.0, 0.8, 401)
ours = gearfmu.sweep("s", values, {"dT": 50.0}, **quick)
print(ours.intervals())
cen = gearfmu.census("s", values[::8], {"dT": 50.0}, starts=8, **quick)
print(f"{'paper row':28s} {'from rest':>10s}  {'from some of 8 starts':>22s}")
for lo, hi, claim in PAPER_TABLE2:
    rest = [motion_label(m, p) == claim for v, m, p in zip(values, ours.motion[:, 0], ours.period[:, 0], strict=True)
            if lo <= v <= hi]
    some = [any(motion_label(a.motion, a.period) == claim for a in row) for v, row in
            zip(cen.values, cen.attractors, strict=True) if lo <= v <= hi]
    share = f"{np.mean(some):.0%}" if some else "(no census value)"
    print(f"{f'{lo:g}-{hi:g} {claim}':28s} {np.mean(rest):>10.0%}  {share:>22s}")

# %%
# Our orbits are period-1 where the paper reports period-2/4 and chaos: the period-1 orbit touches only the
# drive flank here, so ΔT merely shifts it (report §2b). The paper does not state the gear geometry behind
# eq. (6), the phase φ_h, the characteristic length b_c, nor which s Table 3 used; the report scans them one
# at a time and jointly.
bifurcation_figure(ours, title="Fig. 10 / Table 2 at the stated parameters (ours, from rest)")

# %%
# A weaker thermal effect brings the route back, shifted
# ------------------------------------------------------
# With b_c = 0.6 mm (b'(50 K) ≈ 0.47 instead of 0.40) the rest start follows a period-doubling cascade
# P1 → P2 → P4 → P8 → … — the paper's Fig. 10 route, at larger s than the paper's numbers (the joint scan,
# report §2g, finds it for every b_c ≥ 0.51 mm, shifted by 0.06–0.13). The same route, not the same numbers.
variant = gearfmu.sweep("s", np.linspace(0.3, 0.8, 51), {"dT": 50.0, "b_c": 6e-4}, **quick)
print(variant.intervals())
fig = bifurcation_figure(variant, title="s sweep at 50 K with b_c = 0.6 mm (variant)")
for lo, hi, _ in PAPER_TABLE2[2:6]:
    fig.axes[0].axvspan(lo, hi, alpha=0.08, color="C3")
fig.axes[0].text(0.41, fig.axes[0].get_ylim()[1], "paper's P2 … chaos rows", va="top", fontsize=8, color="C3")

# %%
# What was not tried: other damping models, a time-varying load, and the unstated choices beyond those the
# report lists (§5, §2g). A conclusion here is never stronger than that: with the stated values and our
# choices, Tables 1–3 do not reproduce; Fig. 4/5 do.
plt.show()
