"""A model added by copying one folder builds, validates and passes the parametrised tests, no other file edited.

tests/models/LinearOscillator/ (a forced, damped linear oscillator with Co-Simulation and Model Exchange) is
copied into an empty folder named by ``$GEARFMU_MODEL_PATH``, and the tests that are parametrised over the models
run on it in a fresh pytest process: the FMI 2.0 and 3.0 builds and their validation (fmpy, fmutool), the model
structure probed against what it declares, the state-machine enumeration, Model Exchange against Co-Simulation
and its directional derivatives, a bounded fuzz run, the sanitizer harness, FMU states across processes, the
cross-check experiment and the FMU's documentation — all from the folder's ``cases.json`` and ``about.md``. The
unchanged-results and win64 comparisons keep their own baselines and are not part of it.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from gearfmu.fmi.build import MODEL_PATH, MODELS

HERE = Path(__file__).parent
MODEL = "LinearOscillator"
FILES = ["test_fmi3.py", "test_model_structure.py", "test_conformance.py", "test_model_exchange.py", "test_fuzz.py",
         "test_c_sanitizers.py", "test_state_across_processes.py", "test_cross_check.py", "test_fmi_ls_ref.py",
         "test_fmu_documentation.py", "test_terminals.py"]


def test_the_test_model_is_not_shipped():
    assert MODEL not in MODELS


def test_a_model_in_a_copied_folder_passes_the_parametrised_tests(tmp_path):
    models = tmp_path / "models"
    shutil.copytree(HERE / "models" / MODEL, models / MODEL)
    env = dict(os.environ, **{MODEL_PATH: str(models), "GEARFMU_FUZZ_SECONDS": "2"})
    env.pop("GEARFMU_CACHE", None)  # the child keeps its own cache
    res = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rA", "-k", MODEL,
                          *(str(HERE / f) for f in FILES)], capture_output=True, text=True, env=env, cwd=HERE.parent,
                         timeout=1200)
    report = res.stdout[-6000:] + res.stderr[-2000:]
    assert res.returncode == 0, report
    passed = re.findall(rf"^PASSED tests/(test_\w+\.py)::\w+\[[^\]]*{MODEL}", res.stdout, re.M)
    assert set(FILES) - {"test_terminals.py"} <= set(passed), report  # every file ran it; no terminals: skipped
    assert len(passed) >= 25 and "failed" not in res.stdout.splitlines()[-1], report
