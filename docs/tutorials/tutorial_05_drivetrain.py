"""
5. Drivetrain co-simulation
===========================

SpurGearPair (the dimensional gear pair of eq. 15) between a motor and a load (DriveTorques), with GearThermal
closing the loop: the mesh power loss heats the gears, and the temperature rise shrinks the backlash. Then the
speed-driven mesh (SpurGearMeshCoupling) between two shafts that carry their own inertias (Inertia FMUs), the
coupling schemes and their error, and the same systems as SSP packages in fmpy, OSP libcosim and OMSimulator.
The full studies: ``python scenarios/drivetrain.py``, ``scenarios/coupling_study.py`` and
``scenarios/mesh_coupling.py`` (:doc:`../guide/drivetrain`).
"""

# %%
# The system
# ----------
# :class:`gearfmu.cosim.System` lists the components (an FMU and its parameter values each) and the
# connections (output → input). The thermal time scale is accelerated (C_th = 2 J/K, hA = 0.2 W/K: τ = 10 s)
# so that a short run shows the heating.
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from gearfmu import fmu_path
from gearfmu.cosim import Component, Connection, System, run, run_fmpy_ssp, run_libcosim, write_ssp

motor = {"tau_stall": 120.0, "w_noload": 160.0, "t_ramp": 0.5, "tau_load_0": 2.0, "c_load": 0.01}
system = System(
    [Component("motor", fmu_path("DriveTorques"), motor),
     Component("gear", fmu_path("SpurGearPair"), {"mu": 0.06}),
     Component("thermal", fmu_path("GearThermal"), {"C_th": 2.0, "hA": 0.2})],
    [Connection("motor", "tau_1", "gear", "tau_1"), Connection("motor", "tau_2", "gear", "tau_2"),
     Connection("gear", "w_1", "motor", "w_1"), Connection("gear", "w_2", "motor", "w_2"),
     Connection("gear", "P_loss", "thermal", "P_loss"), Connection("thermal", "dT", "gear", "dT")])
record = {"gear": ["w_1", "w_2", "dte", "b_eff", "P_loss"], "thermal": ["dT"]}

# %%
# Two exchange schemes
# --------------------
# ``"gauss-seidel"`` (the default) exchanges values in the order the FMUs' declared dependencies give, so a
# direct feedthrough sees the same communication point's values; ``"jacobi"`` reads every output before
# setting any input (what libcosim and fmpy's SSP simulation do), so the motor sees the previous step's speed.
t_end, h = 3.0, 5e-4
gs = run(system, t_end, h, record, scheme="gauss-seidel")
ja = run(system, t_end, h, record, scheme="jacobi")
t = gs["time"]
fig, ax = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
ax[0].plot(t, gs["gear.w_1"], label="ω1 gauss-seidel")
ax[0].plot(t, ja["gear.w_1"], "k:", label="ω1 jacobi")
ax[0].set_ylabel("pinion speed (rad/s)")
ax[0].legend(fontsize=8)
ax[1].plot(t, gs["gear.dte"] * 1e6, lw=0.3)
ax[1].plot(t, gs["gear.b_eff"] * 1e6, "r", lw=1, label="±b'")
ax[1].plot(t, -gs["gear.b_eff"] * 1e6, "r", lw=1)
ax[1].set_ylabel("DTE (µm)")
ax[1].legend(fontsize=8)
ax[2].plot(t, gs["thermal.dT"], label="gauss-seidel")
ax[2].plot(t, ja["thermal.dT"], "k:", label="jacobi")
ax[2].set_ylabel("ΔT (K)")
ax[2].set_xlabel("time (s)")
ax[2].legend(fontsize=8)
fig.tight_layout()
print(f"after {t_end:g} s: dT = {gs['thermal.dT'][-1]:.4f} K (gauss-seidel), {ja['thermal.dT'][-1]:.4f} K (jacobi); "
      f"b' = {gs['gear.b_eff'][-1] * 1e6:.2f} µm")

# %%
# The coupling error against the step
# -----------------------------------
# Both schemes hold each input over a step (zero-order hold), so their error falls at first order in the
# step. The mesh vibration is not resolved at these steps, so the error is read from the 0.1 s means of the
# pinion speed (as ``scenarios/coupling_study.py`` does, over 4 s), against a gauss-seidel run at h/16:
t_short, h0 = 1.0, 2e-3


def means(res: dict, step: float) -> np.ndarray:
    """Return the 0.1 s means of the pinion speed."""
    n = int(round(0.1 / step))
    w = res["gear.w_1"][1:]
    return w[: len(w) // n * n].reshape(-1, n).mean(axis=1)


ref = means(run(system, t_short, h0 / 16, {"gear": ["w_1"]}), h0 / 16)
for scheme in ("gauss-seidel", "jacobi"):
    errs = [np.max(np.abs(means(run(system, t_short, h0 / k, {"gear": ["w_1"]}, scheme=scheme), h0 / k) - ref))
            for k in (1, 2, 4)]
    slopes = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    print(f"{scheme:13s} largest error of the 0.1 s means of ω1 at h = 2, 1, 0.5 ms: "
          + ", ".join(f"{e:.3g}" for e in errs) + f" rad/s; observed orders {np.round(slopes, 2)}")

# %%
# The speed-driven mesh between two inertias
# ------------------------------------------
# SpurGearMeshCoupling is SpurGearPair's mesh without its inertias: it reads the shafts' angles and speeds and
# returns the torques averaged over the step, which the ``"sequential"`` scheme hands to the shafts for the very
# step they take; ``derivative="domega"`` also passes each shaft's acceleration as the speed input's
# derivative. Against SpurGearPair (the same mesh code under one integrator) the difference is the coupling
# error alone.
from gearfmu import GearFMU  # noqa: E402 - introduced where it is first used

gear = {"I_1": 0.0015, "I_2": 0.025, "s_1": 0.2}
case = {"w_1_0": 100.0, "w_2_0": 50.0, "tau_1": 20.0, "tau_2": 40.0}
t_end, h = 2e-3, 2e-6
with GearFMU(fmu_path("SpurGearPair")) as g:
    g.setup({**gear, **case, "rtol": 1e-12, "atol": 1e-14})
    phi_2_0 = float(g.get(["phi_2"])[0])
    rows = [g.get(["w_1", "dte"])]
    for k in range(1, int(round(t_end / h)) + 1):
        g.advance_to(k * h)
        rows.append(g.get(["w_1", "dte"]))
pair = np.array(rows)
shafts = System(
    [Component("pinion", fmu_path("Inertia"), {"J": gear["I_1"], "w_0": case["w_1_0"], "tau_b": case["tau_1"]}),
     Component("mesh", fmu_path("SpurGearMeshCoupling"), dict(gear)),
     Component("wheel", fmu_path("Inertia"), {"J": gear["I_2"], "w_0": case["w_2_0"], "phi_0": phi_2_0,
                                              "tau_b": -case["tau_2"]})],
    [Connection("pinion", "phi", "mesh", "phi_1"), Connection("pinion", "omega", "mesh", "w_1", "domega"),
     Connection("wheel", "phi", "mesh", "phi_2"), Connection("wheel", "omega", "mesh", "w_2", "domega"),
     Connection("mesh", "tau_1", "pinion", "tau_a"), Connection("mesh", "tau_2", "wheel", "tau_a")])
co = run(shafts, t_end, h, {"pinion": ["omega"], "mesh": ["dte"]}, scheme="sequential",
         sequence=["mesh", "pinion", "wheel"])
print(f"Inertia–mesh–Inertia vs SpurGearPair over {t_end * 1e3:g} ms at h = {h * 1e6:g} µs: "
      f"max|Δω1| = {np.max(np.abs(co['pinion.omega'] - pair[:, 0])):.2e} rad/s, "
      f"max|Δdte| = {np.max(np.abs(co['mesh.dte'] - pair[:, 1])):.2e} m (max |dte| {np.max(np.abs(pair[:, 1])):.2e} m)")
fig, ax = plt.subplots(figsize=(8, 3))
ax.plot(co["time"] * 1e3, co["mesh.dte"] * 1e6, label="Inertia–SpurGearMeshCoupling–Inertia")
ax.plot(co["time"] * 1e3, pair[:, 1] * 1e6, "k:", label="SpurGearPair")
ax.set_xlabel("time (ms)")
ax.set_ylabel("DTE (µm)")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# SSP packages in fmpy and libcosim
# ---------------------------------
# :func:`gearfmu.cosim.write_ssp` writes the system as an SSP 1.0 package (SystemStructure.ssd, the FMUs,
# parameter values inline or in ``.ssv`` files). fmpy's SSP simulation applies a package's parameter bindings
# only when they are handed to it; :func:`gearfmu.cosim.run_fmpy_ssp` does that. OSP libcosim
# (``pip install '.[cosim]'``) runs the same package.
work = Path(tempfile.mkdtemp())
ssp = write_ssp(system, work / "drivetrain.ssp", stop_time=0.2, step=5e-4)
rec = {"gear": ["w_1"], "thermal": ["dT"]}
mine = run(system, 0.2, 5e-4, rec, scheme="jacobi")
engines = {"fmpy SSP": run_fmpy_ssp(ssp, 0.2, 5e-4, rec)}
try:
    engines["libcosim"] = run_libcosim(ssp, 0.2, 5e-4, rec)
except ImportError as err:
    print("libcosim not installed:", err)
for name, res in engines.items():
    n = min(len(res["time"]), len(mine["time"]))
    print(f"{name:9s} vs gearfmu jacobi over 0.2 s: max|Δω1| = "
          f"{np.max(np.abs(res['gear.w_1'][:n] - mine['gear.w_1'][:n])):.3g} rad/s, "
          f"dT(0.2 s) = {res['thermal.dT'][n - 1]:.9f} K")

# %%
# fmpy's SSP simulation starts every input at 0 (no exchange before its first step), which leaves a small
# offset in the mesh vibration; libcosim and gearfmu's Jacobi master run the same coupling.
#
# In OMSimulator
# --------------
# OMSimulator is not on PyPI and cannot be installed in CI; it was built from source by hand
# (``../shared/tools/build_fmi_tools.sh`` of this project's workspace) and run on the two packages this page
# writes (``write_ssp(system, "drivetrain.ssp", stop_time=0.2, step=5e-4)`` and the same with
# ``parameters="ssv"``). Not executed in this build; the commands and their output as recorded on 2026-12-18:
#
# .. code-block:: text
#
#    $ OMSimulator drivetrain.ssp --stopTime=0.2 --resultFile=inline.csv
#    info:    Set working directory to "/tmp/omsrun/system-wrdkmwkf"
#    info:    Set working directory to "/tmp/omsrun"
#    info:    Result file: inline.csv (bufferSize=1)
#    $ OMSimulator drivetrain_ssv.ssp --stopTime=0.2 --resultFile=ssv.csv
#    info:    Result file: ssv.csv (bufferSize=1)
#    $ python -c "..."   # the last row of each result file
#    inline.csv rows 802 t 0.2 gear.w_1  105.937312417 thermal.dT  0.941021235856
#    ssv.csv rows 802 t 0.2 gear.w_1  105.937312417 thermal.dT  0.941021235856
#
# Inline and ``.ssv`` parameters give the same values, 0 warnings. OMSimulator's own master exchanges and
# records differently (two rows per step), so its ω1 at 0.2 s is that of another coupling: 105.937 rad/s
# against 106.242 for gearfmu's Jacobi master (0.3 rad/s, the size of fmpy's start-up offset above); dT agrees
# to 0.04 %.
plt.show()
