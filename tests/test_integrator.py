"""Unit tests of the C integrator on problems with known solutions (tests/c/test_integrator.c):
order of convergence, dense-output accuracy, event location on known roots, bookkeeping.
Built with AddressSanitizer and UBSan."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from gearfmu.fmi.build import compiler, include_flags, source_dir

HERE = Path(__file__).parent


def test_integrator_unit_tests(tmp_path):
    if shutil.which(compiler()) is None:
        pytest.skip("no C compiler")
    src = source_dir()
    exe = tmp_path / "test_integrator"
    cmd = [compiler(), "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *include_flags(), "-o", str(exe),
           str(HERE / "c" / "test_integrator.c"), str(src / "integrators" / "integrator.c"),
           str(src / "fmi" / "gf_common.c"), "-lm"]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    run = subprocess.run([str(exe)], capture_output=True, text=True, env=env, timeout=120)
    report = run.stdout + run.stderr
    assert run.returncode == 0 and ", 0 failed" in run.stdout, report
    assert "runtime error" not in report and "Sanitizer" not in report, report


def test_semi_analytic_unit_tests(tmp_path):
    """tests/c/test_semi_analytic.c: closed-form linear cases, the state-transition matrix, crossing location and a
    double crossing inside one sub-interval, the grid's limits."""
    if shutil.which(compiler()) is None:
        pytest.skip("no C compiler")
    src = source_dir()
    exe = tmp_path / "test_semi_analytic"
    cmd = [compiler(), "-std=c99", "-g", "-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all",
           "-fno-omit-frame-pointer", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *include_flags(), "-o", str(exe),
           str(HERE / "c" / "test_semi_analytic.c"), str(src / "integrators" / "semi_analytic.c"),
           str(src / "fmi" / "gf_common.c"), "-lm"]
    build = subprocess.run(cmd, capture_output=True, text=True)
    assert build.returncode == 0, build.stderr
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1")
    run = subprocess.run([str(exe)], capture_output=True, text=True, env=env, timeout=120)
    assert run.returncode == 0 and ", 0 failed" in run.stdout, run.stdout + run.stderr
