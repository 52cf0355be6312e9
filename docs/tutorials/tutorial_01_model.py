"""
1. The model in five minutes
============================

One FMU, driven by fmpy: a time history of the dimensionless gear mesh of eq. (27), and the thermal backlash
b' against the temperature rise ΔT (eq. 6). Nothing here is specific to gearfmu's Python package but
:func:`gearfmu.fmu_path`, which builds the FMU from its C sources on first use and caches it.
"""

# %%
# The FMU
# -------
# ``SpurGearMesh`` is an FMI 2.0 Co-Simulation FMU (``fmi=3`` gives the FMI 3.0 one). Its variables, their
# units, ranges and meaning are on :doc:`its reference page <../reference/generated/SpurGearMesh>`; fmpy
# reads the same model description.
import fmpy
import matplotlib.pyplot as plt
import numpy as np

import gearfmu

path = gearfmu.fmu_path("SpurGearMesh")
md = fmpy.read_model_description(str(path))
print(md.modelName, md.version, "FMI", md.fmiVersion)
for v in md.modelVariables[:12]:
    print(f"  {v.name:8s} {v.causality:10s} start={v.start!s:8s} {v.description[:60]}")

# %%
# A time history with fmpy
# ------------------------
# The paper's parameters are the FMU's start values (F_m = 0.1, ξ = 0.05, F_h = 0.05, b = 0.5, ω_h = 1,
# s = 0.1, ΔT = 50 K). Time is dimensionless (t = ω₀ t̄), so one forcing period is 2π. fmpy's
# ``simulate_fmu`` calls ``fmi2DoStep`` at each output interval; the FMU integrates between them.
T = 2 * np.pi
res = fmpy.simulate_fmu(str(path), stop_time=60 * T, output_interval=T / 64,
                        start_values={"s": 0.6, "dT": 20.0}, output=["x", "v", "mesh_force", "b_eff", "contact"])
t = res["time"]
fig, ax = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
ax[0].plot(t / T, res["x"], lw=0.7)
ax[0].axhline(res["b_eff"][-1], color="r", lw=0.8, label="+b'")
ax[0].axhline(-res["b_eff"][-1], color="r", lw=0.8, ls="--", label="−b'")
ax[0].set_ylabel("x (dimensionless DTE)")
ax[0].legend(loc="upper right", fontsize=8)
ax[1].plot(t / T, res["mesh_force"], lw=0.7)
ax[1].set_ylabel("k(t) f'(x)")
ax[1].set_xlabel("forcing periods")
fig.suptitle("SpurGearMesh, s = 0.6, ΔT = 20 K (fmpy.simulate_fmu)")
fig.tight_layout()

# %%
# ``contact`` says which flank carries the load: +1 the drive flank, 0 free flight in the backlash, −1 the
# back flank. The share of time in each, over the last 30 periods:
late = t > 30 * T
for c, name in ((1, "drive flank"), (0, "free flight"), (-1, "back flank")):
    print(f"{name:12s} {np.mean(res['contact'][late] == c):6.1%}")

# %%
# b' against ΔT
# -------------
# Heating eats the backlash: b' = b − Δb₁/(2 b_c) with Δb₁ from eq. (6), for the gear data the FMU carries
# as parameters (m = 5 mm, z = 20/40, α = 20°, γ = 1.2·10⁻⁵ 1/K, b_c = 0.2 mm — our choice: the paper does
# not state the geometry). The output ``b_eff`` is b' at the current ΔT; one short run per temperature
# reads it. Beyond the temperature where b' reaches 0 the FMU refuses ΔT with a message (thermal
# interference).
temps = np.linspace(0, 220, 23)
b_eff = [gearfmu.simulate({"dT": float(dT)}, t_end=1.0).b_eff for dT in temps]
fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(temps, b_eff, "o-", ms=3)
ax.set_xlabel("ΔT (K)")
ax.set_ylabel("b' (dimensionless half backlash)")
ax.set_title("Thermal backlash, eq. (6)")
ax.grid(alpha=0.3)
fig.tight_layout()
print({int(T_): round(b, 4) for T_, b in zip(temps[::5], b_eff[::5], strict=True)})

# %%
# A value outside a variable's range is refused by the FMU before anything runs, with a message naming the
# variable and the value; the instance keeps its values:
try:
    gearfmu.simulate({"dT": 400.0}, t_end=1.0)
except Exception as err:  # noqa: BLE001 - shown as the user would see it
    print(type(err).__name__, ":", str(err).splitlines()[0][:160])

# %%
# Where next: :doc:`tutorial_02_your_gear` turns a real gear into these parameters;
# :doc:`tutorial_03_attractors` classifies the motion and shows why one start is not enough.
