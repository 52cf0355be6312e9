"""The FMUs in the FMI cross-check's own tools: FMPy's vendor-repository validation and its importer.

``gearfmu build --cross-check DIR`` writes the vendor tree; fmpy.cross_check.validate_vendor_repo finds no problem in
it; FMPy's importer (``python -m fmpy.cross_check --simulate``, its result plots patched out: they need plotly and
kaleido) passes every result; and, since that band is 10 % of each signal's range, our own comparison of the same
Co-Simulation runs with the same references is strict (each case's tolerance, 1e-9 where the model is exact).
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
from fmpy.cross_check.validate_vendor_repo import read_csv, validate_repo

from gearfmu.cli import main
from gearfmu.fmi.build import MODELS
from gearfmu.fmi.cross_check import case_of, simulate_case

IMPORTER = r"""
import runpy, sys
import fmpy.cross_check.cross_check as cc
cc.plot_result = lambda *args, **kwargs: None  # the importer's plots need plotly and kaleido
sys.argv = ["fmpy.cross_check", "--fmus_dir", sys.argv[1] + "/fmus", "--result_dir", sys.argv[1] + "/results",
            "--report", sys.argv[1] + "/report.html", "--simulate"]
runpy.run_module("fmpy.cross_check", run_name="__main__")
"""


@pytest.fixture(scope="module")
def vendor(tmp_path_factory):
    root = tmp_path_factory.mktemp("xc")
    assert main(["build", "--cross-check", str(root), "--platforms", "linux64"]) == 0
    return root


def test_the_vendor_tree_has_every_model_and_no_problem(vendor):
    dirs = sorted(p.relative_to(vendor / "fmus").as_posix() for p in (vendor / "fmus").glob("2.0/*/*/gearfmu/*/*"))
    assert len(dirs) == 2 * len(MODELS) and {d.split("/")[1] for d in dirs} == {"cs", "me"}
    for d in (vendor / "fmus").glob("2.0/*/*/gearfmu/*/*"):
        names = {p.name for p in d.iterdir()}
        assert {f"{d.name}.fmu", f"{d.name}_ref.csv", f"{d.name}_ref.opt", "ReadMe.txt"} <= names, d
        assert (f"{d.name}_in.csv" in names) == bool(case_of(d.name).inputs)
    fmus, results, problems = validate_repo(str(vendor))
    assert fmus == 2 * len(MODELS) and results == 0 and problems == []


def test_fmpys_importer_passes_every_result(vendor):
    res = subprocess.run([sys.executable, "-c", IMPORTER, str(vendor)], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    verdicts = {p.parent.relative_to(vendor / "results").as_posix(): p.name
                for p in (vendor / "results").rglob("*") if p.name in ("passed", "failed", "rejected")}
    assert len(verdicts) == 2 * len(MODELS) and set(verdicts.values()) == {"passed"}, verdicts
    fmus, results, problems = validate_repo(str(vendor))
    assert results == 2 * len(MODELS) and problems == []


@pytest.mark.parametrize("model", MODELS)
def test_co_simulation_meets_the_reference_strictly(vendor, model):
    d = vendor / "fmus" / "2.0" / "cs" / "linux64" / "gearfmu"
    (d,) = d.glob(f"*/{model}")
    ref = read_csv(str(d / f"{model}_ref.csv"))
    res = simulate_case(d / f"{model}.fmu", model)
    case = case_of(model)
    assert np.array_equal(res["time"], ref["time"])
    for name in case.outputs:
        err = float(np.max(np.abs(res[name] - ref[name]))) / max(1.0, float(np.max(np.abs(ref[name]))))
        assert err <= case.tolerance, f"{model}.{name}: {err:.3g} > {case.tolerance:g}"
    assert max(np.ptp(ref[name]) for name in case.outputs) > 0, f"nothing of {model} moves in the experiment"
