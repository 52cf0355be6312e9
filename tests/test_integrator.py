"""Unit tests of the C integrators on problems with known solutions, without any model or FMI layer, built with
AddressSanitizer and UBSan: DOP853 (tests/c/test_integrator.c: order of convergence, dense-output accuracy, event
location on known roots, bookkeeping) and the semi-analytic integrator (tests/c/test_semi_analytic.c: closed-form
linear cases, the state-transition matrix, crossing location and a double crossing inside one sub-interval, the
grid's limits)."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from gearfmu.fmi.build import compiler, include_flags, source_dir

HERE = Path(__file__).parent


def _run_unit_test(name: str, integrator: str, tmp_path: Path) -> None:
    """Build tests/c/<name>.c with fmu_src/integrators/<integrator> under the sanitizers; it must report 0 failed."""
    if shutil.which(compiler()) is None:
        pytest.skip("no C compiler")
    src = source_dir()
    exe = tmp_path / name
    cmd = [compiler(), "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *include_flags(), "-o", str(exe),
           str(HERE / "c" / f"{name}.c"), str(src / "integrators" / integrator), str(src / "common" / "gf_common.c"),
           "-lm"]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    run = subprocess.run([str(exe)], capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 0 and ", 0 failed" in run.stdout, run.stdout + run.stderr


def test_integrator_unit_tests(tmp_path):
    _run_unit_test("test_integrator", "integrator.c", tmp_path)


def test_semi_analytic_unit_tests(tmp_path):
    _run_unit_test("test_semi_analytic", "semi_analytic.c", tmp_path)
