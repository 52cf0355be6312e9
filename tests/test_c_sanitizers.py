"""The C core under AddressSanitizer and UBSan.

tests/c/fmi_harness.c calls every FMI function with bad arguments, out of
sequence and with truncated, corrupted and random serialized states. Any
memory error, leak or undefined behaviour aborts the run.
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from gearfmu.fmi.build import MODELS, c_sources, fmi_headers, include_flags

HERE = Path(__file__).parent


def compiler():
    return os.environ.get("CC", "cc")


@pytest.fixture(scope="module")
def harness(tmp_path_factory):
    if shutil.which(compiler()) is None:
        pytest.skip("no C compiler")
    exe = tmp_path_factory.mktemp("c") / "fmi_harness"
    cmd = [compiler(), "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror",
           *include_flags(), f"-I{fmi_headers()}", "-o", str(exe), str(HERE / "c" / "fmi_harness.c"),
           *map(str, c_sources("SpurGearMesh")), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return exe


def test_fmi_functions_are_sanitizer_clean(harness):
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1:abort_on_error=0",
               UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    res = subprocess.run([str(harness)], capture_output=True, text=True, env=env, timeout=300)
    report = res.stdout + res.stderr
    assert res.returncode == 0, report
    assert "runtime error" not in report and "Sanitizer" not in report, report
    assert ", 0 failed" in res.stdout


def sanitized_run(harness: str, model: str, tmp_path: Path, fmi: int = 2) -> str:
    """Build ``tests/c/<harness>`` with the model's sources (and the FMI 3.0 layer) under ASan/UBSan, run it,
    and return its stdout after checking that it ran clean."""
    if shutil.which(compiler()) is None:
        pytest.skip("no C compiler")
    exe = tmp_path / f"{Path(harness).stem}_{model}"
    cmd = [compiler(), "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *include_flags(),
           f"-I{fmi_headers()}", "-o", str(exe), str(HERE / "c" / harness), *map(str, c_sources(model, fmi)), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    run = subprocess.run([str(exe)], capture_output=True, text=True, env=env, timeout=300)
    report = run.stdout + run.stderr
    assert run.returncode == 0 and "Sanitizer" not in report and "runtime error" not in report, report
    return run.stdout


@pytest.mark.parametrize("model", MODELS)
def test_every_model_is_sanitizer_clean(model, tmp_path):
    """The model-independent run (tests/c/fmi_generic.c) for each FMU's sources."""
    out = sanitized_run("fmi_generic.c", model, tmp_path)
    assert f"{model}: " in out and ", 0 failed" in out


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_layer_is_sanitizer_clean(model, tmp_path):
    """Every fmi3* function of each model (tests/c/fmi3_harness.c), ASan + UBSan."""
    out = sanitized_run("fmi3_harness.c", model, tmp_path, fmi=3)
    assert f"{model} fmi3: " in out and ", 0 failed" in out
