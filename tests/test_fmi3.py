"""FMI 3.0 Co-Simulation FMUs from the same C core (``gearfmu build --fmi 3``).

Every model validates (fmpy, fmutool), runs in fmpy with results bit-identical to its FMI 2.0 FMU, declares
its dependencies and its own default experiment, rebuilds from its sources, and shares the FMU-state blob
with the FMI 2.0 FMU.
"""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from gearfmu.fmi.build import MODELS, build_fmu, fmu_path, model_cases


@pytest.fixture(scope="module")
def fmi3(tmp_path_factory):
    out = tmp_path_factory.mktemp("fmi3")
    return {m: build_fmu(m, out, fmi=3).path for m in MODELS}


@pytest.mark.parametrize("model", MODELS)
def test_validates_and_matches_fmi2_bit_for_bit(fmi3, model):
    assert validate_fmu(str(fmi3[model])) == []
    md = read_model_description(str(fmi3[model]))
    assert md.fmiVersion == "3.0" and md.coSimulation.canSerializeFMUstate
    md2 = read_model_description(str(fmu_path(model)))
    assert md.defaultExperiment.stopTime == md2.defaultExperiment.stopTime  # the model's own experiment
    deps3 = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md.outputs}
    deps2 = {u.variable.name: sorted(d.name for d in (u.dependencies or [])) for u in md2.outputs}
    assert deps3 == deps2
    run = model_cases(model)["run"]  # the model's cases.json
    opts = {"output": run["outputs"], "start_values": run["start_values"]}
    a, b = simulate_fmu(str(fmu_path(model)), **opts), simulate_fmu(str(fmi3[model]), **opts)
    assert len(a) == len(b) > 10
    for name in ("time", *run["outputs"]):
        assert np.array_equal(a[name], b[name]), name


@pytest.mark.parametrize("model", MODELS)
def test_fmutool_check(fmi3, model):
    res = subprocess.run(["fmutool", "-input", str(fmi3[model]), "-check"], capture_output=True, text=True,
                         timeout=300)
    text = res.stdout + res.stderr
    assert "compliant with FMI-3.0" in text and "No semantic error" in text, text


def slave3(path: Path, name: str = "a") -> tuple[FMU3Slave, dict[str, int], list[str]]:
    md = read_model_description(str(path))
    messages: list[str] = []

    def log(env, status, category, message):  # noqa: ANN001 - fmpy's callback signature
        messages.append(message.decode())

    s = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate(loggingOn=False, logMessage=log)
    return s, {v.name: v.valueReference for v in md.modelVariables}, messages


def test_state_blob_is_shared_with_fmi2(fmi3):
    """A state serialized by the FMI 2.0 FMU restores in the FMI 3.0 one and continues bit-identically."""
    md2 = read_model_description(str(fmu_path("SpurGearMesh")))
    vr2 = {v.name: v.valueReference for v in md2.modelVariables}
    s2 = FMU2Slave(guid=md2.guid, unzipDirectory=fmpy.extract(str(fmu_path("SpurGearMesh"))),
                   modelIdentifier="SpurGearMesh", instanceName="two")
    s2.instantiate()
    s2.setupExperiment(startTime=0.0)
    s2.enterInitializationMode()
    s2.setReal([vr2["s"]], [0.6])
    s2.exitInitializationMode()
    h = 2 * np.pi
    t = 0.0
    for _ in range(5):
        s2.doStep(t, h)
        t += h
    blob = s2.serializeFMUstate(s2.getFMUstate())
    s2.doStep(t, h)
    expected = s2.getReal([vr2["x"], vr2["v"], vr2["lyap_sum"]])

    s3, vr3, _ = slave3(fmi3["SpurGearMesh"])
    s3.enterInitializationMode()
    s3.exitInitializationMode()
    state = s3.deserializeFMUState(blob)
    s3.setFMUState(state)
    assert s3.getFloat64([vr3["time"]]) == [t]
    s3.doStep(t, h)
    assert s3.getFloat64([vr3["x"], vr3["v"], vr3["lyap_sum"]]) == expected
    s3.freeFMUState(state)
    s3.terminate()
    s3.freeInstance()
    s2.terminate()
    s2.freeInstance()


def test_fmi3_errors_name_fmi3_functions_and_change_nothing(fmi3):
    s, vr, messages = slave3(fmi3["SpurGearMesh"])
    with pytest.raises(FMICallException):
        s.setFloat64([vr["xi"]], [-1.0])
    assert any("fmi3SetFloat64: xi = -1 is invalid" in m for m in messages), messages
    assert not any("fmi2" in m for m in messages)
    s.reset()  # every refusal leaves the instance in the error state: fmi3Reset recovers
    with pytest.raises(FMICallException):
        s.setFloat64([vr["time"]], [1.0])
    s.reset()
    s.enterInitializationMode(startTime=2.0)
    with pytest.raises(FMICallException):
        s.getFloat32([vr["x"]])
    assert any("is not a Float32 variable" in m for m in messages)
    assert s.getFloat64([vr["xi"]]) == [0.05]  # values stay readable in the error state
    s.reset()
    s.enterInitializationMode(startTime=2.0)
    s.exitInitializationMode()
    assert s.getFloat64([vr["time"]]) == [2.0] and s.getFloat64([vr["xi"]]) == [0.05]
    state = s.getFMUState()
    with pytest.raises(FMICallException):
        s.enterStepMode()
    assert any("fmi3EnterStepMode: " in m for m in messages)
    s.setFMUState(state)  # restoring a state recovers too
    s.freeFMUState(state)
    s.doStep(2.0, 1.0)
    assert s.getFloat64([vr["time"]]) == [3.0]
    s.terminate()
    s.freeInstance()


def test_fmi3_exports_only_fmi3_functions(fmi3):
    lib = zipfile.ZipFile(fmi3["SpurGearMesh"])
    so = next(n for n in lib.namelist() if n.startswith("binaries/x86_64-linux/"))
    path = Path(fmpy.extract(str(fmi3["SpurGearMesh"]))) / so
    res = subprocess.run(["nm", "-D", "--defined-only", str(path)], capture_output=True, text=True)
    if res.returncode != 0:
        pytest.skip("nm not available")
    names = [ln.split()[-1] for ln in res.stdout.splitlines() if ln.strip()]
    assert names and all(n.startswith("fmi3") for n in names), [n for n in names if not n.startswith("fmi3")]
    dll = ctypes.CDLL(str(path))
    assert hasattr(dll, "fmi3DoStep") and not hasattr(dll, "fmi2DoStep")


def test_fmi3_source_fmu_rebuilds_bit_identically(fmi3, tmp_path):
    src_only = tmp_path / "SpurGearMesh.fmu"
    with zipfile.ZipFile(fmi3["SpurGearMesh"]) as zin, zipfile.ZipFile(src_only, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if not item.filename.startswith("binaries/"):
                zout.writestr(item, zin.read(item))
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    res = subprocess.run([sys.executable, "-m", "fmpy", "compile", str(src_only)], capture_output=True, text=True,
                         env=env)
    assert res.returncode == 0, res.stdout + res.stderr
    opts = {"output": ["x", "lyap_sum"], "start_values": {"s": 0.6}}
    a, b = simulate_fmu(str(fmi3["SpurGearMesh"]), **opts), simulate_fmu(str(src_only), **opts)
    assert np.array_equal(a["x"], b["x"]) and np.array_equal(a["lyap_sum"], b["lyap_sum"])


def test_cli_builds_fmi3(tmp_path):
    res = subprocess.run([sys.executable, "-m", "gearfmu", "build", "GearThermal", "--fmi", "3", "-o", str(tmp_path)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert read_model_description(res.stdout.strip()).fmiVersion == "3.0"


def test_the_work_limit_is_an_early_return_where_the_importer_allows_it(fmi3):
    """FMI 3.0: with earlyReturnAllowed the work limit ends a doStep with fmi3OK, earlyReturn and lastSuccessfulTime,
    in Step Mode (the next step goes on from there); without it the step is an fmi3Discard and the instance is in
    the step-discarded state, from which restoring an FMU state goes on."""
    path = fmi3["SpurGearMesh"]
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for early in (True, False):
        s = FMU3Slave(guid=md.guid, unzipDirectory=fmpy.extract(str(path)),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName="w")
        s.instantiate(earlyReturnAllowed=early)
        s.setInt32([vr["max_steps_per_call"]], [100])
        s.enterInitializationMode(startTime=0.0)
        s.exitInitializationMode()
        if early:
            _, terminate, returned_early, last = s.doStep(0.0, 1000.0)
            assert returned_early and not terminate and 0.0 < last < 1000.0
            _, _, returned_early, later = s.doStep(last, 1000.0 - last)  # Step Mode: it goes on
            assert later > last
        else:
            state = s.getFMUState()
            with pytest.raises(FMICallException) as info:
                s.doStep(0.0, 1000.0)
            assert info.value.status == 2  # fmi3Discard
            with pytest.raises(FMICallException):
                s.doStep(0.0, 1.0)  # refused after a discarded step
            s.setFMUState(state)
            s.freeFMUState(state)
            s.doStep(0.0, 1.0)
        s.terminate()
        s.freeInstance()
