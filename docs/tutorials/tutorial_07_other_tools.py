"""
7. Using the FMUs from other tools
==================================

Every gearfmu FMU is a plain FMI archive with its C sources: FMI 2.0 or 3.0, Co-Simulation, Model Exchange or
both, a linux64 binary and optionally a win64 one, a portable state blob, and its own documentation. This page
builds them, runs them through fmpy's Co-Simulation and Model Exchange paths, moves a state from an FMI 2.0 to
an FMI 3.0 instance, and shows what each other tool was tested with. The parts that need tools CI cannot
install (fmusim, the FMU Compliance Checker, OMSimulator) are shown as recorded output with the date they ran.
"""

# %%
# FMI 2.0 and 3.0, Co-Simulation and Model Exchange
# -------------------------------------------------
# ``gearfmu build MODEL --fmi 2|3 --interface cs|me|both`` (or :func:`gearfmu.build_fmu`) writes an archive; the
# same C core answers both standards.
import shutil
import struct
import tempfile
import zipfile
from pathlib import Path

import fmpy
import matplotlib.pyplot as plt
import numpy as np

import gearfmu
from gearfmu.fmi.build import build_fmu

work = Path(tempfile.mkdtemp())
fmus = {}
for fmi in (2, 3):
    for interface in ("cs", "me", "both"):
        result = build_fmu("SpurGearMesh", work / f"fmi{fmi}-{interface}", fmi, interface=interface)
        md = fmpy.read_model_description(str(result.path))
        fmus[fmi, interface] = result.path
        print(f"FMI {md.fmiVersion} {interface:4s}: Co-Simulation {md.coSimulation is not None!s:5s} "
              f"Model Exchange {md.modelExchange is not None!s:5s} {result.path.stat().st_size / 1024:6.0f} KiB")

# %%
# The archive carries its sources, its documentation and its licence:
with zipfile.ZipFile(fmus[3, "both"]) as z:
    for name in sorted(z.namelist()):
        print("  ", name)

# %%
# The same run three ways
# -----------------------
# Co-Simulation: the FMU integrates itself (semi-analytically, exact between contact switchings). Model
# Exchange: fmpy's CVode integrates the FMU's derivatives and stops at the event indicators
# ``gap_drive`` = x − b' and ``gap_back`` = x + b'. Ten forcing periods at the defaults:
T = 2 * np.pi
runs = {
    "FMI 2.0 CS": fmpy.simulate_fmu(str(fmus[2, "cs"]), stop_time=10 * T, output_interval=T / 32, output=["x", "v"]),
    "FMI 3.0 CS": fmpy.simulate_fmu(str(fmus[3, "cs"]), stop_time=10 * T, output_interval=T / 32, output=["x", "v"]),
    "FMI 2.0 ME (CVode)": fmpy.simulate_fmu(str(fmus[2, "me"]), fmi_type="ModelExchange", solver="CVode",
                                            relative_tolerance=1e-10, stop_time=10 * T, output_interval=T / 32,
                                            output=["x", "v"]),
}
ref = runs["FMI 2.0 CS"]
fig, ax = plt.subplots(figsize=(8, 3))
for name, r in runs.items():
    ax.plot(r["time"] / T, r["x"], label=name, lw=1)
    print(f"{name:20s} x(10T) = {r['x'][-1]:.12f}   max|Δx| vs FMI 2.0 CS over the run = "
          f"{np.max(np.abs(np.interp(ref['time'], r['time'], r['x']) - ref['x'])):.2e}")
ax.set_xlabel("forcing periods")
ax.set_ylabel("x")
ax.legend(fontsize=8)
fig.tight_layout()

# %%
# FMI 2.0 and 3.0 give bit-identical Co-Simulation results; Model Exchange agrees to CVode's tolerance.
# The outputs that only the FMU's own integration computes (Lyapunov sums, state-transition matrix, extremes)
# read NaN under Model Exchange, and their descriptions say so.
#
# Platforms
# ---------
# ``gearfmu build --platforms linux64,win64`` cross-compiles the same sources with mingw-w64 into
# ``binaries/win64/``; under wine the DLL runs every model's default experiment bit-identically to the linux64
# binary (``tests/test_windows.py``). Where mingw-w64 is not installed the build says so:
try:
    win = build_fmu("SpurGearMesh", work / "win", 2, platforms=["linux64", "win64"])
    with zipfile.ZipFile(win.path) as z:
        print([n for n in z.namelist() if n.startswith("binaries/")])
except Exception as err:  # noqa: BLE001 - shown as a user would see it
    print(type(err).__name__, ":", err)

# %%
# The state blob: from an FMI 2.0 instance to an FMI 3.0 one
# ----------------------------------------------------------
# ``fmi2SerializeFMUstate`` / ``fmi3SerializeFMUState`` write a portable, versioned little-endian blob (its
# layout is on :doc:`../reference/fmi`): a state written by the FMI 2.0 FMU restores in the FMI 3.0 one and
# continues bit-identically.
with gearfmu.GearFMU(fmus[2, "cs"]) as a:
    a.setup({"s": 0.6, "dT": 20.0})
    a.advance_to(50 * T)
    blob = a.save_state()
    a.advance_to(60 * T)
    x_fmi2 = a.get(["x", "v"])
magic, version, size = blob[:8], *struct.unpack_from("<II", blob, 8)
guid = blob[16:56].rstrip(b"\0").decode()
n_vars, n_y, n_d = struct.unpack_from("<III", blob, 56)
t, = struct.unpack_from("<d", blob, 76)
print(f"magic {magic!r}, format {version}, {size} bytes, GUID {guid}, {n_vars} values, {n_y} states, t = {t:.6f}")
with gearfmu.GearFMU(fmus[3, "cs"]) as b:
    b.setup({"s": 0.6, "dT": 20.0})
    b.restore_state(blob)
    b.advance_to(60 * T)
    x_fmi3 = b.get(["x", "v"])
print("FMI 2.0 continued:", x_fmi2, " FMI 3.0 from the FMI 2.0 blob:", x_fmi3, " identical:",
      bool(np.array_equal(x_fmi2, x_fmi3)))

# %%
# A damaged blob is refused with a message and the instance keeps its state:
with gearfmu.GearFMU(fmus[2, "cs"]) as c:
    c.setup()
    bad = bytearray(blob)
    bad[80] ^= 0xFF
    try:
        c.restore_state(bytes(bad))
    except gearfmu.fmi.fmu.FMUError as err:
        print("refused:", str(err).splitlines()[0][:150])
    print("still at t =", c.fmu_time())

# %%
# Validation
# ----------
# fmpy's validator (the model description against the FMI schema and its rules), for every archive built above:
for (fmi, interface), path in fmus.items():
    problems = fmpy.validation.validate_fmu(str(path))
    print(f"FMI {fmi} {interface:4s}: {len(problems)} problems")
shutil.rmtree(work)

# %%
# What each tool was tested with
# ------------------------------
# In CI (``tests/``): fmpy (every model, FMI 2.0/3.0, CS and ME), OSP libcosim through libcosimpy (FMI 2.0 CS
# and the SSP packages), ``fmutool -check`` (every FMU), ``fmpy compile`` (rebuilds from ``sources/``
# bit-identically), the win64 DLLs under wine. By hand, with the tools built from source (FMU Compliance
# Checker, fmusim 0.0.39 of the Reference FMUs, OMSimulator), on 2026-12-18, for SpurGearMesh (FMI 2.0 and 3.0
# archives with both interfaces, ``gearfmu build SpurGearMesh --interface both [--fmi 3]``); not executed in this
# build:
#
# .. code-block:: text
#
#    $ fmuCheck.linux64 -k cs -s 62.83 -h 0.19635 -o chk_cs.csv fmi2/SpurGearMesh.fmu
#    Checker reported:
#        0 Warning(s)
#        0 Error(s)
#    $ fmuCheck.linux64 -k me -s 62.83 -h 0.19635 -o chk_me.csv fmi2/SpurGearMesh.fmu
#    Checker reported:
#        0 Warning(s)
#        0 Error(s)
#    $ fmusim --interface-type cs --stop-time 62.83185307 --output-interval 0.1963495408 \
#             --output-variable x --output-variable v --output-file cs.csv fmi3/SpurGearMesh.fmu
#    $ fmusim --interface-type me --solver cvode --tolerance 1e-10 --stop-time 62.83185307 \
#             --output-interval 0.1963495408 --output-variable x --output-variable v --output-file me.csv \
#             fmi3/SpurGearMesh.fmu
#    $ tail -n 1 cs.csv me.csv
#    ==> cs.csv <==
#    62.831853056,0.4355446879866951,-0.19704637146905
#    ==> me.csv <==
#    62.831853056,0.435544677154701,-0.1970463625125038
#    $ OMSimulator omsimulator_model_exchange.lua     # docs/checks/; SpurGearMesh.fmu built with --interface me
#    x = 0.43554467785495, v = -0.19704636586398
#    info:    Final Statistics for 'm.root':
#             NumSteps = 3613 NumRhsEvals  = 3619 NumLinSolvSetups = 189
#             NumNonlinSolvIters = 3618 NumNonlinSolvConvFails = 0 NumErrTestFails = 1
#
# fmusim's Co-Simulation run ends at t = 62.831853056 (its own sum of output steps, 1.6e-8 before 20π) with
# x = 0.435544687987; fmusim's CVode and OMSimulator's (Model Exchange, at 20π) agree with it to 1.1e-8 and with
# fmpy's Co-Simulation value at 20π above (0.435544684874) to 1e-8. OMSimulator runs the SSP packages too
# (:doc:`tutorial_05_drivetrain`). libcosim has no FMI 3.0 (libcosim#741), so the FMI 3.0 terminals are
# checked against the standard's schema, not in libcosim.

# %%
# An FMU state across processes
# -----------------------------
# fmusim writes the final FMU state of one run to a file and restores it in another process
# (``--final-fmu-state-file``, ``--initial-fmu-state-file``). ``docs/checks/fmusim_state_round_trip.sh`` does that
# for every model, FMI 2.0 and 3.0: the default experiment whole, then its first half in one process and the rest,
# from the state file alone, in another, with start values of its own (set before the default experiments moved:
# SpurGearPair 1.4.0 and the 1.2.0 releases). Recorded on 2026-12-24 with fmusim 0.0.39; not executed in this build:
#
# .. code-block:: text
#
#    SpurGearMesh         FMI 2: state 632 bytes, 250 rows after the restore, max |whole - restored| = 1.11e-14
#    SpurGearPair         FMI 2: state 648 bytes, 500 rows after the restore, max |whole - restored| = 2.91e-05
#    GearThermal          FMI 2: state 176 bytes, 1500 rows after the restore, max |whole - restored| = 0
#    DriveTorques         FMI 2: state 184 bytes, 1000 rows after the restore, max |whole - restored| = 0
#    SpurGearMeshCoupling FMI 2: state 632 bytes, 4999 rows after the restore, max |whole - restored| = 2.1e-13
#    Inertia              FMI 2: state 192 bytes, 500 rows after the restore, max |whole - restored| = 1.21e-12
#    (FMI 3.0: the same six lines, the same numbers)
#
# Every state restores and the run goes on: the differences are those of fmusim's time grid (the restored run
# counts its communication points from its own start time, so they differ from the whole run's by up to 1.4e-14;
# SpurGearPair's 2.9e-5 is on its mesh stiffness of 4.4e8 N/m, a relative 7e-14). In CI the same round trip runs
# through two Python processes with fmpy and is bit-identical (``tests/test_state_across_processes.py``). Found on
# the way:
# fmusim 0.0.39 passes the FMU state to ``fmi2FreeFMUstate``/``fmi3FreeFMUState`` where the standard passes its
# address. Our FMUs crashed on that (they read the pointer they were given); they now compare it with their live
# states only, answer ``fmi2Error`` with "\*FMUstate is not a state of this instance", and the check above ran with
# fmusim's four calls corrected to ``&FMUState``.
plt.show()
