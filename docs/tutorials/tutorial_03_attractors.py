"""
3. Attractors: why a single-start diagram misleads
==================================================

A brute-force bifurcation diagram runs one start per parameter value and plots where it ends. Where two
attractors coexist it shows one of them, chosen by the start, and switches between them in a way that looks
like a bifurcation. This tutorial takes the paper's stiffness sweep at ΔT = 50 K (Fig. 6/10 territory) and
looks at it four ways: one start, many starts (a census), the basins at one value, and the periodic orbits
themselves (continuation) with their boundaries in two parameters. Every label is a *settled* one.
"""

# %%
# Settled labels first
# --------------------
# A label is a fact only once the run has settled: gearfmu continues a run, doubling the transient, until two
# record windows agree (chaos only after 10 000 periods). Fig. 18's point looks chaotic after the usual 1000
# periods and settles on period 1 once the run is continued.
import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.plots import basins_figure, bifurcation_figure, census_figure, continuation_figure

point = {"xi": 0.01, "s": 0.6, "dT": 50.0}
print("one window after 1000 periods:", gearfmu.classify(point, settle=False))
m = gearfmu.classify(point)
print("settled:", m, "| settled =", m.settled, "after", m.transient, "periods")

# %%
# One start per value
# -------------------
# From rest at every s (the classic diagram), at a quick resolution:
values = np.linspace(0.3, 0.8, 51)
quick = {"transient": 400, "record": 32, "settle_cap": 3200, "jobs": 2, "progress": False}
one = gearfmu.sweep("s", values, {"dT": 50.0}, **quick)
print(one.intervals())
bifurcation_figure(one, title="s sweep at ΔT = 50 K, one start (from rest)")

# %%
# Eight starts per value: a census
# --------------------------------
# :func:`gearfmu.census` runs every start to its attractor and identifies the attractors across the runs
# (cycles up to a shift, chaotic sets by overlap), with the share of starts each one takes.
cen = gearfmu.census("s", values[::2], {"dT": 50.0}, starts=8, **quick)
census_figure(cen, title="census: attractors and their basin shares, 8 starts")
row = int(np.argmin(np.abs(cen.values - 0.6)))
print(f"s = {cen.values[row]:.2f}:", [(a.motion, a.period, round(a.fraction, 2)) for a in cen.attractors[row]])

# %%
# Basins at s = 0.6
# -----------------
# Where the census finds two attractors, the plane of initial states is shared between them in finely
# interleaved basins — so a start that moves a little (the follow option of a sweep, or another start
# value) lands on the other attractor.
bas = gearfmu.basins({"s": 0.6, "dT": 50.0}, num=(40, 40), **quick)
basins_figure(bas, title="basins at s = 0.6, ΔT = 50 K (40 × 40 starts)")
print({(a.motion, a.period): round(a.fraction, 2) for a in bas.attractors})

# %%
# The orbits themselves: continuation
# -----------------------------------
# Newton shooting on the stroboscopic map with the FMU's own state-transition matrix, continued in s by
# pseudo-arclength; period doublings, folds and grazings are located to 1e-10 in the parameter, and
# ``switch=True`` follows the doubled branch. Unstable parts (dashed) are what no simulation shows.
br = gearfmu.continuation("s", 0.1, 0.8, {"dT": 50.0}, switch=True)
for period, b in br.all_bifurcations():
    print(f"period-{period} branch: {b.kind:16s} at s = {b.value:.6f}")
continuation_figure(br, overlay=one, title="period-1 branch and its period doubling over the one-start diagram")

# %%
# Boundaries in two parameters
# ----------------------------
# The period doubling found above is a point of a curve in any two parameters. :func:`gearfmu.boundary`
# follows it; here in (ω_h, F_h) at s = 0.1 from a guess near (1, 0.13).
curve = gearfmu.boundary("period-doubling", "omega_h", "F_h", (1.0, 0.13), {"s": 0.1, "dT": 50.0},
                         bounds=((0.4, 2.5), (0.0, 0.25)))
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(curve.p1, curve.p2, "-", lw=1.5, label="period doubling of the period-1 orbit")
for sp in curve.special:
    ax.plot(sp.p1, sp.p2, "ko", ms=4)
ax.set_xlabel("ω_h")
ax.set_ylabel("F_h")
ax.set_xlim(0.4, 2.5)
ax.set_ylim(0, 0.25)
ax.legend(fontsize=8)
fig.tight_layout()
print(f"{len(curve.p1)} points; stopped: {curve.stopped}")

# %%
# What to take from this: the one-start diagram's switches near s = 0.6 are the start landing in one basin
# or the other, not bifurcations; the census and the basins show both attractors, the continuation shows
# the period-1 orbit is stable there and where it loses stability. :func:`gearfmu.regimes` finds every such
# curve in a box and labels the regions (:doc:`../guide/analysis`).
