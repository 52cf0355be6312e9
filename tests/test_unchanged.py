"""Results and FMU states unchanged since the last commit that changed them on purpose, against its FMUs.

The FMUs of :data:`BASELINE` are built from git history with that commit's own build module, then, for every model:

- the default experiment through fmpy, FMI 2.0 and FMI 3.0, gives bit-identical outputs;
- an FMU state the old FMI 2.0 build serialized restores in the new one, and the next doStep gives the same
  outputs bit for bit as the old FMU gives from that state.

Skipped where git or the commit is missing (a shallow or exported copy). A change that is meant to change results
moves :data:`BASELINE` forward, in a commit of its own, with the reason in CHANGELOG.md. The baselines so far:
3ae939c (before the version-neutral instance core, which changed no result), 0b80aa1 (the default experiments of
SpurGearPair, GearThermal, Inertia and SpurGearMeshCoupling move: their input start values changed). Models whose
state layout changed on purpose (:data:`STATE_CHANGED`) keep the first check and must refuse the old state by name.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from gearfmu.fmi.build import MODELS, build_fmu
from gearfmu.fmi.fmu import FMUError, GearFMU

BASELINE = "0b80aa1"
ROOT = Path(__file__).resolve().parent.parent
STEP = {"SpurGearMesh": 1.0}  # the others: 0.01 s
#: Models whose state layout changed on purpose since the baseline, with the reason their refusal must name
#: (CHANGELOG.md): their earlier states are refused by name instead of restoring.
STATE_CHANGED = {"SpurGearMeshCoupling": "1.4.0 extrapolates the new inputs dT_2 and dT_h over a step"}

_OLD = """
import json, sys
from pathlib import Path
from gearfmu.fmi.build import MODELS, build_fmu
from gearfmu.fmi.fmu import GearFMU
out = Path(sys.argv[1])
for m in MODELS:
    for fmi in (2, 3):
        build_fmu(m, out / f"fmi{fmi}", fmi)
    with GearFMU(out / "fmi2" / f"{m}.fmu") as f:
        f.setup()
        h = 1.0 if m == "SpurGearMesh" else 0.01
        for _ in range(3):
            f.advance(h)
        (out / f"{m}.state").write_bytes(f.save_state())
        f.advance(h)
        names = json.loads(sys.argv[2])[m]
        (out / f"{m}.json").write_text(json.dumps(f.get(names).tolist()))
"""


def _outputs(fmu: Path) -> list[str]:
    return [v.name for v in read_model_description(str(fmu)).modelVariables if v.causality == "output"]


@pytest.fixture(scope="module")
def old(tmp_path_factory):
    if shutil.which("git") is None:
        pytest.skip("git not found")
    tree = tmp_path_factory.mktemp("baseline") / "tree"
    res = subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), BASELINE],
                         capture_output=True, text=True)
    if res.returncode != 0:
        pytest.skip(f"commit {BASELINE} not available: {res.stderr.strip()}")
    try:
        out = tree.parent / "fmus"
        names = {m: _outputs(build_fmu(m, tree.parent / "new", 2).path) for m in MODELS}
        env = {"PYTHONPATH": str(tree), "PATH": __import__("os").environ.get("PATH", "")}
        run = subprocess.run([sys.executable, "-c", _OLD, str(out), json.dumps(names)], cwd=str(tree), env=env,
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        yield out
    finally:
        subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)], capture_output=True)


def _in_baseline(old: Path, model: str) -> None:
    if not (old / "fmi2" / f"{model}.fmu").is_file():
        pytest.skip(f"{model} is not in the baseline {BASELINE}: a model added since has no earlier results")


def _simulate(fmu: Path) -> np.ndarray:
    result = simulate_fmu(str(fmu), output=_outputs(fmu))
    return np.array([tuple(row) for row in result], dtype=float)


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_default_experiment_is_bit_identical(old, model, fmi, tmp_path):
    _in_baseline(old, model)
    new = build_fmu(model, tmp_path, fmi).path
    assert np.array_equal(_simulate(new), _simulate(old / f"fmi{fmi}" / f"{model}.fmu"), equal_nan=True)


@pytest.mark.parametrize("model", MODELS)
def test_a_state_of_the_previous_release_restores_and_continues_bit_identically(old, model, tmp_path):
    _in_baseline(old, model)
    new = build_fmu(model, tmp_path, 2).path
    if model in STATE_CHANGED:
        with GearFMU(new) as f, pytest.raises(FMUError, match=rf"saved by {model} .*cannot restore it: "
                                              rf"{STATE_CHANGED[model]}"):
            f.setup()
            f.restore_state((old / f"{model}.state").read_bytes())
        return
    with GearFMU(new) as f:
        f.setup()
        f.restore_state((old / f"{model}.state").read_bytes())
        f.advance(STEP.get(model, 0.01))
        got = f.get(_outputs(new))
    expected = np.array(json.loads((old / f"{model}.json").read_text()), dtype=float)
    assert np.array_equal(got, expected, equal_nan=True)
