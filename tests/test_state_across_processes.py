"""An FMU state written by one process and restored in another (what fmusim's --final-fmu-state-file and
--initial-fmu-state-file do), for every model, FMI 2.0 and 3.0, through fmpy alone.

Process A runs twenty steps of the default experiment's step, writing the serialized FMU state to a file halfway;
process B instantiates the FMU afresh, restores that state and runs the last ten steps. Its outputs must equal, bit
for bit, those of process A.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from gearfmu.fmi.build import MODELS, fmu_path

#: One process: run STEPS steps of the default experiment's step size from START (restoring a state first where
#: given), write the outputs after each step and (where asked) the serialized state halfway.
SCRIPT = r"""
import json, sys
import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

path, fmi, start, steps, state_in, state_out, out, values = sys.argv[1:]
fmi, start, steps, values = int(fmi), int(start), int(steps), json.loads(values)
md = read_model_description(path)
unzip = extract(path)
outputs = [v for v in md.modelVariables if v.causality == "output" and v.type in ("Real", "Float64")]
cls = FMU2Slave if fmi == 2 else FMU3Slave
ident = md.coSimulation.modelIdentifier
fmu = cls(guid=md.guid if fmi == 2 else md.instantiationToken, unzipDirectory=unzip, modelIdentifier=ident,
          instanceName="state-test")
fmu.instantiate()
refs = {v.name: v.valueReference for v in md.modelVariables}
vrs, xs = [refs[k] for k in values], [float(x) for x in values.values()]
t0, h = float(md.defaultExperiment.startTime or 0.0), float(md.defaultExperiment.stepSize)
if fmi == 2:
    fmu.setupExperiment(startTime=t0)
    fmu.setReal(vrs, xs)
    fmu.enterInitializationMode(); fmu.exitInitializationMode()
    read = lambda: fmu.getReal([v.valueReference for v in outputs])
else:
    fmu.setFloat64(vrs, xs)
    fmu.enterInitializationMode(startTime=t0); fmu.exitInitializationMode()
    read = lambda: fmu.getFloat64([v.valueReference for v in outputs])
if state_in != "-":
    blob = open(state_in, "rb").read()
    state = fmu.deSerializeFMUstate(blob) if fmi == 2 else fmu.deserializeFMUState(blob)
    fmu.setFMUstate(state) if fmi == 2 else fmu.setFMUState(state)
rows = []
for k in range(start, start + steps):
    if state_out != "-" and k == start + steps // 2:  # the state halfway, written for the other process
        state = fmu.getFMUstate() if fmi == 2 else fmu.getFMUState()
        blob = fmu.serializeFMUstate(state) if fmi == 2 else fmu.serializeFMUState(state)
        open(state_out, "wb").write(bytes(blob))
        fmu.freeFMUstate(state) if fmi == 2 else fmu.freeFMUState(state)
    fmu.doStep(currentCommunicationPoint=t0 + k * h, communicationStepSize=h)
    rows.append([float(x) for x in read()])
fmu.terminate(); fmu.freeInstance()
json.dump({"names": [v.name for v in outputs], "rows": rows}, open(out, "w"))
"""


#: Start values that make each model move over the experiment (several models' own defaults stand still).
MOVING = {"SpurGearPair": {"w_1_0": 100.0, "w_2_0": 50.0, "tau_1": 20.0, "tau_2": 40.0},
          "GearThermal": {"P_loss": 100.0}, "Inertia": {"tau_a": 0.15, "w_0": 10.0},
          "SpurGearMeshCoupling": {"w_1": 100.0, "w_2": 49.9, "phi_1": 0.002}}


def _run(tmp, fmu, fmi, start, steps, state_in="-", state_out="-", tag="x", values=None):
    out = tmp / f"{tag}.json"
    res = subprocess.run([sys.executable, "-c", SCRIPT, str(fmu), str(fmi), str(start), str(steps), str(state_in),
                          str(state_out), str(out), json.dumps(values or {})], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    return json.loads(out.read_text())


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_a_state_saved_in_one_process_continues_in_another(tmp_path, model, fmi):
    fmu = fmu_path(model, fmi=fmi)
    state = tmp_path / "halfway.state"
    whole = _run(tmp_path, fmu, fmi, 0, 20, state_out=state, tag="whole", values=MOVING.get(model, {}))
    assert state.stat().st_size > 0
    second = _run(tmp_path, fmu, fmi, 10, 10, state_in=state, tag="second")  # the state alone carries the run
    rows = np.array(whole["rows"])
    assert np.ptp(rows[10:], axis=0).max() > 0, f"{model}: nothing moves in the second half"
    assert np.array_equal(np.array(second["rows"]), rows[10:]), f"{model} FMI {fmi}: the restored run differs"


FREE_THE_STATE_ITSELF = r"""
import ctypes, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
path = sys.argv[1]
md = read_model_description(path)
fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier)
fmu.instantiate(); fmu.setupExperiment(startTime=0.0); fmu.enterInitializationMode(); fmu.exitInitializationMode()
state = fmu.getFMUstate()
free = fmu.dll["fmi2FreeFMUstate"]  # a function object of its own: none of fmpy's argtypes apply
free.argtypes, free.restype = [ctypes.c_void_p, ctypes.c_void_p], ctypes.c_int
status = free(fmu.component, state)  # the state where its address belongs (fmusim 0.0.39)
print("status", status)
fmu.freeInstance()  # after fmi2Error only freeInstance (or reset): it frees the state too

"""


def test_freeing_the_state_itself_instead_of_its_address_is_an_error_not_a_crash(tmp_path):
    """fmusim 0.0.39 hands fmi2FreeFMUstate the state instead of its address: fmi2Error with a message, no crash."""
    res = subprocess.run([sys.executable, "-c", FREE_THE_STATE_ITSELF, str(fmu_path("SpurGearMesh"))],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "status 3" in res.stdout  # fmi2Error
