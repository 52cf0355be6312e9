"""One way to name the FMU in every analysis: a model name, an FMU path or an open GearFMU."""

from __future__ import annotations

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.labels.motion import classified_run
from gearfmu.fmi import fmu as fmu_module
from gearfmu.fmi.fmu import GearFMU

P = {"s": 0.5, "dT": 50.0}
WINDOW = dict(transient=100, record=16)
QUICK = dict(WINDOW, settle=False)  # one window: classify and poincare read the same run


def _ways(path):
    return {"name": "SpurGearMesh", "path": path, "str": str(path), "default": None}


@pytest.mark.parametrize("how", ["name", "path", "str", "default", "instance"])
def test_every_analysis_takes_a_name_a_path_or_an_instance(how):
    path = gearfmu.fmu_path("SpurGearMesh")
    reference = gearfmu.classify(P, **QUICK)
    with GearFMU(path) as g:
        fmu = g if how == "instance" else _ways(path)[how]
        m = gearfmu.classify(P, fmu=fmu, **QUICK)
        assert (m.motion, m.period, m.lambda_max) == (reference.motion, reference.period, reference.lambda_max)
        assert np.array_equal(gearfmu.poincare(P, fmu=fmu, **WINDOW), m.points)
        assert gearfmu.simulate(P, t_end=5.0, fmu=fmu).x.shape == (51,)  # 5 / (2 pi / 64) + 1
        assert gearfmu.periodic_orbit(P, fmu=fmu).period == 1
        sw = gearfmu.sweep("s", [0.4, 0.5], {"dT": 50.0}, fmu=fmu, jobs=1, progress=False, **QUICK)
        assert sw.lambda_max[1, 0] == reference.lambda_max
        if how == "instance":
            assert g.model.name == "SpurGearMesh" and g.time > 0  # reused, still open


def test_an_unknown_fmu_is_named():
    with pytest.raises(ValueError, match="'NoSuchModel' is neither a model .* nor an FMU file"):
        gearfmu.classify(P, fmu="NoSuchModel", **QUICK)
    assert fmu_module.fmu_file("SpurGearPair").name == "SpurGearPair.fmu"


def test_basins_and_census_are_exported_like_the_other_analyses():
    assert {"basins", "census", "Basins", "Census", "Attractor"} <= set(gearfmu.__all__)
    # at the top they also take gear= (gearfmu.gear.api.accepts_gear), around the same functions
    assert gearfmu.basins.__wrapped__ is gearfmu.analysis.attractors.basins
    assert gearfmu.census.__wrapped__ is gearfmu.analysis.attractors.census


def test_classified_run_leaves_its_callers_parameters_alone():
    """Started on an unstable period-1 orbit, the run is repeated from a perturbed state: the trajectory says
    so, the caller's mapping stays as it was."""
    orbit = gearfmu.periodic_orbit({"s": 0.8, "dT": 50.0}, guess=[0.508, -0.242])
    assert not orbit.stable
    with GearFMU() as g:
        params = g.model.with_state({"s": 0.8, "dT": 50.0}, list(orbit.points[0]))
        before = dict(params)
        run, _, _ = classified_run(g, params, 0, 16)
    assert params == before
    assert run.params["x0"] != before["x0"]  # the repeated run's start


def test_a_branch_says_why_it_stopped():
    full = gearfmu.continuation("s", 0.1, 0.2, {"dT": 50.0})
    assert full.stopped == "end of range" and full.values.max() >= 0.2 - 1e-9
    short = gearfmu.continuation("s", 0.1, 0.8, {"dT": 50.0}, max_points=5)
    assert short.stopped == "max points" and len(short.values) == 5
