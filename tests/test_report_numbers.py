"""docs/reproduction.md quotes no stale quick number: scenarios/report_numbers.py recomputes them."""

import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parent.parent / "scenarios" / "report_numbers.py"


def test_every_quick_number_of_the_report_holds():
    res = subprocess.run([sys.executable, str(SCRIPT), "--check"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "every quick number holds" in res.stdout
