"""
6. Tolerances: probabilities of rattle and double-flank impacts
===============================================================

A designer knows an accuracy grade, a backlash tolerance and a range of temperatures, not the gear that will be
built. :func:`gearfmu.probability` turns uncertain inputs into the probability of an event — ``"rattle"``
(contact lost somewhere in the settled record window), ``"double-flank"`` (a back-flank contact there),
``"chaotic"``, ``"not-period-1"`` or a function of a run — either by sampling (scrambled Sobol' points, an
interval over independent scramblings) or, where the period-1 orbit decides the event, exactly from its
continued boundaries. The full study: ``python scenarios/tolerance_study.py --out DIR``.
"""

# %%
# One uncertain input, two methods
# --------------------------------
# The transmission-error amplitude F_h uniform on [0.02, 0.06] at s = 0.1, ΔT = 50 K, ω_h = 1.3. The period-1
# orbit starts to rattle at F_h = 0.041183, so the exact probability is the share of the support above it.
import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.plots import probability_figure, probability_map_figure

params = {"s": 0.1, "omega_h": 1.3}
uncertain = {"F_h": "uniform:0.02:0.06"}
exact = gearfmu.probability("rattle", uncertain, params, method="boundary")
print(f"boundary: P(rattle) = {exact.estimate:.7f}  [{exact.interval[0]:.7f}, {exact.interval[1]:.7f}]; {exact.note}")
print(f"          {exact.periods:,.0f} forcing periods integrated")
quick = {"transient": 300, "record": 32, "jobs": 2, "progress": False}
sampled = gearfmu.probability("rattle", uncertain, params, method="sample", n=256, **quick)
print(f"sampled:  P(rattle) = {sampled.estimate:.4f}  [{sampled.interval[0]:.4f}, {sampled.interval[1]:.4f}] "
      f"from {sampled.runs} runs, {sampled.periods:,.0f} periods; unsettled {sampled.unsettled}")
probability_figure(sampled)

# %%
# A gear's tolerance class as distributions
# -----------------------------------------
# :meth:`GearParameters.tolerances <gearfmu.GearParameters.tolerances>` turns an accuracy grade (ISO 1328-1's
# single pitch tolerance f_pT; the **assumption** that the transmission-error amplitude is uniform on
# [0, f_pT]), a backlash tolerance and a temperature range into distributions of the model's parameters.
# For the paper's gear (m = 5 mm, z = 20/40) at 80 N m and 4500 rpm:
pair = gearfmu.GearPair(module=0.005, z1=20, z2=40, face_width=0.02)
gp = gearfmu.gear_parameters(pair, I1=0.0015, I2=0.025, speed=4500 * 2 * np.pi / 60, torque=80.0, b_c=1e-4)
for grade in (5, 6, 8):
    dists = gp.tolerances(grade=grade, backlash=(2e-4, 3e-5), dT=(40.0, 60.0))
    fixed = {k: v for k, v in gp.params.items() if k not in dists}
    res = gearfmu.probability("rattle", dists, fixed, method="sample", n=64, **quick)
    print(f"grade {grade}: {', '.join(f'{k} ~ {d}' for k, d in dists.items())}")
    print(f"         P(rattle) = {res.estimate:.2f} [{res.interval[0]:.2f}, {res.interval[1]:.2f}] ({res.runs} runs)")

# %%
# The interval can be very narrow: each of the 8 scramblings of 8 Sobol' points puts one point in each eighth
# of F_h's support, and here rattle is decided by F_h (b and ΔT shift the drive-flank orbit, they do not change
# whether it loses contact), so the scramblings agree.

# %%
# A map over the operating range, two events from the same runs
# -------------------------------------------------------------
# :func:`gearfmu.probability_map` estimates the probability of an event at every cell of a grid;
# :func:`gearfmu.probability_maps` counts several events from the same runs. Grade 8 and the backlash tolerance,
# over pinion speed × ΔT (the map runs in ω_h, drawn in rpm), 16 samples a cell — a quick look; the study runs 64.
dists = gp.tolerances(grade=8, backlash=(2e-4, 3e-5))
rpm = np.linspace(3000, 8000, 8)
speed_param, omega_h = gp.model_value("speed", rpm * 2 * np.pi / 60)
in_rpm = ((lambda w: np.interp(w, omega_h, rpm), "pinion speed (rpm)"), (lambda t: t, "ΔT (K)"))
fixed = {k: v for k, v in gp.params.items() if k not in dists and k != speed_param}
maps = gearfmu.probability_maps(["rattle", "double-flank"], dists, speed_param, omega_h, "dT",
                                np.linspace(20, 220, 5), fixed, n=16, **quick)
for event, pm in maps.items():
    probability_map_figure(pm, title=f"P({event}), grade 8, backlash 0.2 ± 0.03 mm", axes=in_rpm)
    print(event, "\n", np.round(pm.estimate, 2))

# %%
# Not tried here: other error distributions (e.g. normal within the tolerance), correlated inputs, load or
# speed as uncertain; a probability is never stronger than the distributions put in.
plt.show()
