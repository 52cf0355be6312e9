"""Code-quality limits that the project holds itself to (measured, not eyeballed)."""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def test_no_function_above_cyclomatic_complexity_15():
    pytest.importorskip("lizard")
    res = subprocess.run([sys.executable, "-m", "lizard", "-C", "15", "-w", "gearfmu", "fmu_src", "scenarios",
                          "tests"],
                         cwd=ROOT, capture_output=True, text=True)
    assert res.returncode == 0 and "warning" not in res.stdout, res.stdout
