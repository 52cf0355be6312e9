#!/usr/bin/env bash
# An FMU state across processes with Reference-FMUs' fmusim, every model, FMI 2.0 and 3.0 (tutorial 7 records the
# output). By hand, where fmusim is built (../shared/tools/build_fmi_tools.sh builds it), in the project's venv:
#   FMUSIM=/path/to/fmusim bash docs/checks/fmusim_state_round_trip.sh
# Each model runs its default experiment once whole, then its first half with --final-fmu-state-file in one
# process and the rest with --initial-fmu-state-file in another; the restored run's outputs are compared with the
# whole run's at the same times. Start values make the models that stand still by default move.
# fmusim 0.0.39 passes the state where fmi2FreeFMUstate/fmi3FreeFMUState want its address (FMIUtil.c,
# FMISaveFMUStateToFile and FMILoadFMUStateFromFile): our FMUs refuse that with an error, so build fmusim with
# those four calls given &FMUState to run this check.
set -euo pipefail
FMUSIM=${FMUSIM:?set FMUSIM to the fmusim executable}
WORK=$(mktemp -d); cd "$WORK"
declare -A SV=( [SpurGearPair]="--start-value w_1_0 100 --start-value w_2_0 50 --start-value tau_1 20 --start-value tau_2 40"
                [GearThermal]="--start-value P_loss 100" [Inertia]="--start-value tau_a 0.15 --start-value w_0 10"
                [SpurGearMeshCoupling]="--start-value w_1 100 --start-value w_2 49.9 --start-value phi_1 0.002" )
for fmi in 2 3; do
  for m in SpurGearMesh SpurGearPair GearThermal DriveTorques SpurGearMeshCoupling Inertia; do
    f=$(python -c "from gearfmu.fmi.build import fmu_path; print(fmu_path('$m', fmi=$fmi))")
    read T H <<< $(python -c "
from fmpy import read_model_description as r; d=r('$f').defaultExperiment; print(float(d.stopTime), float(d.stepSize))")
    half=$(python -c "print($T/2)")
    $FMUSIM --interface-type cs ${SV[$m]:-} --stop-time $T --output-interval $H --output-file whole.csv $f >/dev/null 2>&1 || echo "$m FMI$fmi: whole run failed"
    $FMUSIM --interface-type cs ${SV[$m]:-} --stop-time $half --output-interval $H --output-file a.csv --final-fmu-state-file s.bin $f >/dev/null 2>&1 || echo "$m FMI$fmi: first half failed"
    half=$(tail -n 1 a.csv | cut -d, -f1)  # where the first run ended (fmusim may stop one step short)
    $FMUSIM --interface-type cs --start-time $half --stop-time $T --output-interval $H --output-file b.csv --initial-fmu-state-file s.bin $f >/dev/null 2>&1 || echo "$m FMI$fmi: second half failed"
    python - "$m" "$fmi" <<'PY'
import sys, numpy as np
m, fmi = sys.argv[1:]
w = np.genfromtxt("whole.csv", delimiter=",", names=True)
b = np.genfromtxt("b.csv", delimiter=",", names=True)
names = [n for n in b.dtype.names if n != "time"]
tb = b["time"][1:]  # the second half's rows after its start
iw = np.array([int(np.argmin(np.abs(w["time"] - t))) for t in tb])
gap = float(np.max(np.abs(w["time"][iw] - tb)))
ok = gap < 1e-9 * max(1.0, float(tb.max()))
diff = max(float(np.max(np.abs(w[n][iw] - b[n][1:]))) for n in names)
moving = max(float(np.ptp(w[n][iw])) for n in names)
print(f"{m:22s} FMI {fmi}: state {len(open('s.bin','rb').read()):5d} bytes, {len(tb)} rows after the restore, "
      f"max |whole - restored| = {diff:.3g} (outputs move by up to {moving:.3g}; times differ by up to {gap:.2g})"
      f"{'' if ok else ' TIME GRID DIFFERS'}")
PY
  done
done
