"""
2. Your own gear
================

From a gear data sheet to answers in engineering units: a gear file (mm, deg, rpm, N·m, K, µm) → what follows
from it → the motion at an operating point → a sweep across temperature → an operating map of speed against
torque. The dimensionless model stays underneath; every number in and out is in the units of the data sheet.
The guide page :doc:`../guide/gear` lists the file's fields.
"""

# %%
# The gear file
# -------------
# ``gearfmu gear init g.toml`` writes a commented template: a steel pair of module 4 mm with 23 and 67 teeth,
# 40 mm face width, 20°, inertias 0.0022 and 0.159 kg·m², 900 N·m on the pinion at 300 rpm, ΔT 40 K, ISO 1328
# grade 6 and the tooth-thickness and centre-distance allowances of its drawing. Here it is written from
# Python and read back with :func:`gearfmu.load_gear`.
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.analysis.labels.motion import motion_label
from gearfmu.gear import TEMPLATE

path = Path(tempfile.mkdtemp()) / "g.toml"
path.write_text(TEMPLATE)
print(TEMPLATE[TEMPLATE.index("[pinion]"):TEMPLATE.index("[wheel]")])
gear = gearfmu.load_gear(path)

# %%
# What follows from it
# --------------------
# The same as ``gearfmu gear show g.toml``: every derived quantity with its unit and the inputs it came from —
# the mesh stiffness of the geometry (potential-energy method) and its harmonics, the natural and mesh
# frequencies, the static deflection, the backlash range from the allowances, b′ at the temperature.
for name, q in gear.derived().items():
    if name != "parameters":
        value = q["value"]
        text = ", ".join(f"{v:.4g}" for v in value) if isinstance(value, list) else f"{value:.6g}"
        print(f"{name:26s} {text} {q['unit']}")

ms = gear.stiffness
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(np.degrees(ms.theta), ms.k / 1e6)
ax.axhline(ms.k_m / 1e6, color="k", lw=0.8, ls=":", label="k_m")
ax.set_xlabel("mesh phase z1·φ1 (deg)")
ax.set_ylabel("mesh stiffness (N/µm)")
ax.legend()
fig.tight_layout()

# %%
# The motion at an operating point
# --------------------------------
# Every analysis takes ``gear=``; its ``params`` may then hold the operating quantities with their units. At
# 300 rpm the mesh frequency (115 Hz) is far below the natural frequency (4.5 kHz): the teeth stay in contact.
m = gearfmu.classify({"speed": "300 rpm", "dT": "40 K"}, gear=gear)
print(m)
scales = gear.parameters().scales  # the way back to SI: lengths, times, forces
b_hot = gear.derived(dT=40.0)["b_prime"]["value"]  # x is measured from the middle of the backlash
print(f"tooth deflection on the section: {scales.length(m.points[0, 0] - b_hot) * 1e6:.2f} µm "
      f"(static deflection {gear.derived()['static_deflection']['value']:.2f} µm; the rest is the transmission "
      "error's phase there)")

# %%
# Across temperature
# ------------------
# A sweep's axis may be an operating quantity, in SI (K for a temperature rise). At 50 N·m and 9000 rpm the
# teeth lose contact; heating eats the backlash (the hot backlash 2b′b_c printed below), while the label stays
# what the last line says.
temps = np.linspace(0.0, 80.0, 17)
sw = gearfmu.sweep("dT", temps, {"speed": "9000 rpm", "torque": "50 N*m"}, gear=gear, transient=300,
                   record=32, jobs=2, progress=False)
x_um = scales.length(sw.poincare_x) * 1e6
fig, ax = plt.subplots(figsize=(7, 3))
ax.plot(np.repeat(temps, x_um.shape[-1]), x_um.ravel(), "k.", ms=2)
ax.set_xlabel("ΔT (K)")
ax.set_ylabel("transmission error at the sections (µm)")
fig.tight_layout()
for t, mo, p in zip(temps[::4], sw.motion[::4, 0], sw.period[::4, 0], strict=True):
    hot = gear.derived(dT=float(t))["b_prime_length"]["value"]
    print(f"dT = {t:4.0f} K: hot backlash {hot:6.1f} µm, {motion_label(mo, p)}")

# %%
# An operating map: speed × torque
# --------------------------------
# A map over pinion speed (rad/s in, rpm out) and input torque (N·m) at 40 K, towards the mesh resonance
# (z1·speed = the natural frequency: about 11 600 rpm). ``gearfmu map speed 3000rpm 14000rpm --num 24 torque
# 20N*m 900N*m --num 10 --gear g.toml --set "dT=40 K" --out DIR`` is the same from the command line, with the
# axes in rpm and N·m in ``axes_x.csv``, ``axes_y.csv`` and the figure.
rpm = np.linspace(3000.0, 14000.0, 24)
torque = np.linspace(20.0, 900.0, 10)
mp = gearfmu.map2d("speed", rpm * 2 * np.pi / 60, "torque", torque, {"dT": "40 K"}, gear=gear, transient=300,
                   record=32, jobs=2, progress=False)
names = np.vectorize(motion_label)(mp.motion, mp.period)
labels = sorted({str(n) for n in names.ravel()})
print({lab: int(np.sum(names == lab)) for lab in labels})
code = np.vectorize(labels.index)(names)
fig, ax = plt.subplots(figsize=(7, 3.5))
im = ax.pcolormesh(rpm, torque, code, shading="nearest", cmap=plt.get_cmap("tab10", len(labels)))
cb = fig.colorbar(im, ticks=range(len(labels)))
cb.ax.set_yticklabels(labels)
ax.set_xlabel("pinion speed (rpm)")
ax.set_ylabel("input torque (N·m)")
ax.set_title("motion at each operating point, ΔT = 40 K (settled labels)")
fig.tight_layout()
