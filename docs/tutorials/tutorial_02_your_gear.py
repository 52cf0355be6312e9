"""
2. Your own gear
================

From a real gear to the dimensionless model and back: geometry → mesh stiffness (potential-energy method) →
SpurGearMesh parameters at an operating point → the motion at one point → a sweep across temperature → an
operating map of pinion speed against ΔT. The full-resolution version of the last step is
``python scenarios/operating_map.py --out DIR`` (:doc:`../guide/analysis`).
"""

# %%
# Geometry and mesh stiffness
# ---------------------------
# A steel pair of module 4 mm, 25 and 50 teeth, 15 mm face width. :func:`gearfmu.stiffness.mesh_stiffness`
# sums Hertz, bending, shear and axial compliance of the involute teeth in contact along the mesh cycle and
# gives its Fourier series (eq. 3): the s of the paper is the first harmonic over the mean.
import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.analysis.labels.motion import motion_label
from gearfmu.stiffness import mesh_stiffness

pair = gearfmu.GearPair(module=0.004, z1=25, z2=50, face_width=0.015)
ms = mesh_stiffness(pair)
print(f"k_m = {ms.k_m:.3e} N/m, contact ratio {ms.contact_ratio:.4f}")
print("harmonics k_i/k_m:", np.round(ms.amplitudes, 3))
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(np.degrees(ms.theta), ms.k / 1e6)
ax.axhline(ms.k_m / 1e6, color="k", lw=0.8, ls=":", label="k_m")
ax.set_xlabel("mesh phase z1·φ1 (deg)")
ax.set_ylabel("k (N/µm)")
ax.legend()
fig.tight_layout()

# %%
# SpurGearMesh parameters at an operating point
# ---------------------------------------------
# :func:`gearfmu.gear_parameters` takes the inertias, the pinion speed (rad/s), the wheel torque (N m), the
# characteristic length b_c and the transmission-error amplitude (m), and returns parameters the FMU
# accepts as they are, the scales back to SI, the same model as SpurGearPair parameters, and what the
# dimensionless model cannot represent (``dropped``).
gp = gearfmu.gear_parameters(pair, I1=0.001, I2=0.012, speed=150.0, torque=40.0, b_c=1e-4, error=1e-5)
for k in ("s", "s2", "s3", "xi", "F_m", "F_h", "omega_h", "b"):
    print(f"  {k:8s} {gp.params[k]:.5g}")
print(f"omega_0 = {gp.scales.omega_0:.4g} rad/s, dropped: {sorted(gp.dropped)}")

# %%
# Classify the motion at 50 K
# ---------------------------
# A settled label: the run is continued until two record windows agree (:doc:`../guide/model`).
m = gearfmu.classify({**gp.params, "dT": 50.0}, transient=300, record=64)
print(m)

# %%
# Sweep across temperature
# ------------------------
# ΔT only moves b'. :meth:`SweepResult.intervals <gearfmu.SweepResult.intervals>` gives the motion's
# intervals like the paper's Tables 1–3; ``gp.scales`` turns the section points back into metres.
sw = gearfmu.sweep("dT", np.linspace(20, 120, 21), gp.params, transient=300, record=32, jobs=2, progress=False)
print(sw.intervals())
x_m = gp.scales.length(sw.poincare_x)
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(np.repeat(sw.values, x_m.shape[-1]), (x_m * 1e6).ravel(), "k.", ms=2)
ax.set_xlabel("ΔT (K)")
ax.set_ylabel("DTE at the sections (µm)")
fig.tight_layout()

# %%
# An operating map: pinion speed × ΔT
# -----------------------------------
# ``gp.factors`` says which dimensionless parameter each engineering quantity maps to; the speed maps to
# ω_h. A coarse map2d over pinion speed and ΔT (here 33 × 11 cells at 300 + 32 periods, settled labels — a
# quick look; the scenario runs finer grids and continues the period-1 orbit's boundaries). At this light
# load (F_m ≈ 0.013) the teeth lose contact towards the mesh resonance (ω_h = 1 is about 12 000 rpm for this
# gear's ω₀) and much of the map there is chaotic.
speeds = np.linspace(100.0, 1700.0, 33)                              # rad/s
param, omega_h = gp.model_value("speed", speeds)
others = {k: v for k, v in gp.params.items() if k != param}           # the swept one is not fixed
mp = gearfmu.map2d(param, omega_h, "dT", np.linspace(20, 120, 11), others, transient=300, record=32,
                   jobs=2, progress=False)
names = np.vectorize(motion_label)(mp.motion, mp.period)         # "period-n", "chaotic", ...
labels = sorted({str(n) for n in names.ravel()})
print(names.shape, "(ΔT values, speeds):", {lab: int(np.sum(names == lab)) for lab in labels})
code = np.vectorize(labels.index)(names)
fig, ax = plt.subplots(figsize=(7, 3.5))
im = ax.pcolormesh(speeds * 60 / (2 * np.pi), mp.yvalues, code, shading="nearest",
                   cmap=plt.get_cmap("tab10", len(labels)))
cb = fig.colorbar(im, ticks=range(len(labels)))
cb.ax.set_yticklabels(labels)
ax.set_xlabel("pinion speed (rpm)")
ax.set_ylabel("ΔT (K)")
ax.set_title("motion at each operating point (settled labels)")
fig.tight_layout()
