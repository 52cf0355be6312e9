"""Conformance to the FMI 2.0 and 3.0 Co-Simulation state machines, every model.

``tests/c/fmi_states.c`` drives a fresh instance into each state (instantiated, initialization mode, step mode,
step failed after a discarded step, terminated, error) and calls every FMI function there with valid arguments:
none that the standard forbids in that state may be accepted, and each refusal leaves the instance in the error
state (ASan and UBSan on). Then findings that each failed on an earlier FMI layer, kept as tests: a state
freed through another instance, output derivatives before initialization, status queries in the error state,
calls after a discarded step, and SpurGearMesh's step sizes that led to a permanent error. For the models with a
Model Exchange interface, the same for FMI 2.0 Model Exchange (``tests/c/fmi_states_me.c``).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from gearfmu.fmi.build import MODELS, c_sources, fmi_headers, include_flags, model_cases
from gearfmu.fmi.fmu import FMUError, GearFMU, WorkLimitReached

HERE = Path(__file__).parent


def _run_states(model: str, fmi: int, out: Path, program: str = "fmi_states.c") -> str:
    cc = os.environ.get("CC", "cc")
    if shutil.which(cc) is None:
        pytest.skip("no C compiler")
    exe = out / f"{Path(program).stem}_{model}_{fmi}"
    cmd = [cc, "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
           *(["-DGF_STATES_FMI3"] if fmi == 3 else []), *include_flags(model), f"-I{fmi_headers()}", "-o", str(exe),
           str(HERE / "c" / program), *map(str, c_sources(model, fmi)), "-lm"]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    run = subprocess.run([str(exe)], capture_output=True, text=True, env=env, timeout=600)
    report = run.stdout + run.stderr
    assert run.returncode == 0 and "Sanitizer" not in report and "runtime error" not in report, report
    return run.stdout


# (pairs, forbidden) per table: 6 states for the models whose steps can fail at the work limit, 5 for the others
# (no step-failed state to reach); 30 FMI 2.0 and 49 FMI 3.0 functions
TABLES = {(2, True): (180, 69), (2, False): (150, 59), (3, True): (294, 182), (3, False): (245, 150)}


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_no_forbidden_call_is_accepted(model, fmi, tmp_path):
    out = _run_states(model, fmi, tmp_path)
    m = re.search(r"pairs (\d+), forbidden (\d+), accepted forbidden (\d+)", out)
    assert m, out
    pairs, forbidden, accepted = map(int, m.groups())
    can_fail = model_cases(model)["step_can_fail"]  # a step fails at the work limit: stepFailed too
    assert (pairs, forbidden) == TABLES[fmi, can_fail], out
    assert accepted == 0, out
    if can_fail:
        assert "unreachable 0" in out, out


#: The models with a Model Exchange interface (their cases.json says so).
ME_MODELS = [m for m in MODELS if model_cases(m)["model_exchange"] is not False]


#: (pairs, forbidden, refused allowed) of the Model Exchange tables: FMI 2.0 6 states x 35 functions; FMI 3.0 6 x 32,
#: where the instance is stricter than the standard in 8 pairs (getters when instantiated, setters when terminated,
#: the counts in the error state: refused, never accepted).
ME_TABLES = {2: (210, 92, 0), 3: (192, 70, 8)}


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", ME_MODELS)
def test_no_forbidden_model_exchange_call_is_accepted(model, fmi, tmp_path):
    """Model Exchange (tests/c/fmi_states_me.c): none forbidden accepted; FMI 2.0 also the ME calling sequence,
    restoring an ME state, and a CS state refused by an ME instance."""
    out = _run_states(model, fmi, tmp_path, "fmi_states_me.c")
    m = re.search(r"pairs (\d+), forbidden (\d+), accepted forbidden (\d+), refused allowed (\d+)", out)
    assert m, out
    pairs, forbidden, accepted, refused = map(int, m.groups())
    assert (pairs, forbidden, refused) == ME_TABLES[fmi], out
    assert accepted == 0, out
    assert "FINDINGS" not in out, out


@pytest.fixture
def mesh():
    with GearFMU() as fmu:
        yield fmu


@pytest.mark.parametrize("start, h", [(0.0, 1e-300), (1e17, 1.0), (0.0, 5e-324)])
def test_a_step_too_small_to_move_the_time_completes(mesh, start, h):
    mesh.setup(start_time=start)
    mesh.advance(h)
    assert mesh.fmu_time() == start + h


@pytest.mark.parametrize("start, h", [(0.0, 1e20), (1e17, 100.0), (0.0, 1e9)])
def test_a_step_ending_far_out_is_a_discard_at_the_time_reached(mesh, start, h):
    mesh.setup(start_time=start)
    with pytest.raises(WorkLimitReached):
        mesh.advance(h)
    reached = mesh.fmu_time()
    assert start <= reached < start + h
    mesh.setup()  # never a permanent error: the instance goes on
    mesh.advance(1.0)


def test_output_derivatives_and_status_queries_are_refused_where_forbidden():
    import ctypes

    from gearfmu.fmi.build import fmu_path

    with GearFMU(fmu_path(MODELS[0])) as fmu:
        dll, comp = fmu._slave.dll, fmu._component
        f = dll.fmi2GetRealOutputDerivatives
        f.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p, ctypes.c_void_p]
        assert f(comp, None, 0, None, None) == 3  # nvr = 0 before initialization: fmi2Error
        fmu.setup()
        with pytest.raises(FMUError):
            fmu.advance(-1.0)  # refused: the instance is in the error state
        assert fmu._getRealStatus(comp, 2, ctypes.byref(ctypes.c_double())) == 3
        assert fmu._getBooleanStatus(comp, 3, ctypes.byref(ctypes.c_int())) == 3
        fmu.setup()  # reset recovers
        fmu.advance(1.0)
