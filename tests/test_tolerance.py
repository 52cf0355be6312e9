"""The tolerance a master passes and the one a user sets.

FMI 2.0 leaves it to the FMU what it makes of fmi2SetupExperiment's tolerance (FMI 3.0: of
fmi3EnterInitializationMode's). gearfmu's rule: a value of the tolerance parameter (``rtol``) set by the
user with fmi2SetReal before initialization, before or after fmi2SetupExperiment, wins; the master's
tolerance applies only where the user set none; with logging on the FMU says which one it uses.
"""

from __future__ import annotations

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

from gearfmu.fmi.build import build_fmu, fmu_path


def slave(model: str, order: str, fmi: int = 2, tmp=None):  # noqa: ANN001
    path = str(fmu_path(model)) if fmi == 2 else str(build_fmu(model, tmp, fmi=3).path)
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}["rtol"]
    log: list[str] = []

    def logger(env, *args):  # noqa: ANN001, ARG001 - fmpy's callback signatures (FMI 2 and 3)
        log.append(args[-1].decode())

    cls = FMU2Slave if fmi == 2 else FMU3Slave
    s = cls(guid=md.guid, unzipDirectory=fmpy.extract(path), modelIdentifier=md.coSimulation.modelIdentifier)
    s.instantiate(**({"loggingOn": True, "logMessage": logger} if fmi == 3 else {}))
    for step in order.split():
        if step == "user":
            (s.setReal if fmi == 2 else s.setFloat64)([vr], [1e-11])
        elif step == "master" and fmi == 2:
            s.setupExperiment(tolerance=1e-4, startTime=0.0)
        elif step == "none" and fmi == 2:
            s.setupExperiment(startTime=0.0)
    if fmi == 2:
        s.enterInitializationMode()
        s.exitInitializationMode()
        value = s.getReal([vr])[0]
    else:
        s.enterInitializationMode(tolerance=1e-4 if "master" in order else None, startTime=0.0)
        s.exitInitializationMode()
        value = s.getFloat64([vr])[0]
    s.terminate()
    s.freeInstance()
    return value, log


@pytest.mark.parametrize("model", ["SpurGearPair", "SpurGearMesh"])
@pytest.mark.parametrize("order, expected", [("user master", 1e-11), ("master user", 1e-11), ("master", 1e-4),
                                             ("none", 1e-9), ("user none", 1e-11)])
def test_a_users_tolerance_wins_over_the_masters(model, order, expected):
    value, _ = slave(model, order)
    assert value == expected


@pytest.mark.parametrize("order, expected", [("user master", 1e-11), ("master", 1e-4), ("none", 1e-9)])
def test_fmi3_tolerance_of_enter_initialization_mode(tmp_path, order, expected):
    value, log = slave("SpurGearPair", order, fmi=3, tmp=tmp_path)
    assert value == expected
    said = [m for m in log if m.startswith("rtol = ")]
    assert len(said) == 1, log
    words = {"user master": "set by the user (the master's tolerance 0.0001 is not used)",
             "master": "the master's tolerance", "none": "its start value"}[order]
    assert words in said[0], said


def test_the_fmu_logs_which_tolerance_it_uses():
    from gearfmu.fmi.fmu import GearFMU

    with GearFMU(fmu_path("SpurGearPair"), logging=True) as g:
        g.setup({"rtol": 1e-10})
        assert any(m.endswith("rtol = 1e-10, set by the user") for m in g.messages), g.messages
