"""Declared <ModelStructure> dependencies and each model's own DefaultExperiment.

The declarations come from the C dependency tables. Here they are checked against the FMUs themselves: every
dependency seen by perturbing one parameter or input (at initialization) or one input (in step mode, without a
step) must be declared. A state output reads no input.
"""

from __future__ import annotations

import math

import pytest
from fmpy import read_model_description

from gearfmu.fmi.build import MODELS, fmu_path, model_cases
from gearfmu.fmi.fmu import FMUError, GearFMU


def declared(model: str) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    md = read_model_description(str(fmu_path(model)))
    outputs = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    initial = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.initialUnknowns}
    return outputs, initial


def perturbed(v, x: float) -> float | None:
    for nx in ((x + 1,) if v.type == "Integer" else (x * 1.1 + 0.013, x * 0.9 - 0.013)):
        if v.min <= nx <= v.max:
            return nx
    return None


def _initial(g: GearFMU, base: dict, outs: list[str], knowns: list) -> dict[str, set[str]]:
    """Outputs after initialization that change when one parameter or input is perturbed."""
    g.setup(base)
    ref = g.get(outs)
    init: dict[str, set[str]] = {o: set() for o in outs}
    for v in knowns:
        nx = perturbed(v, base.get(v.name, v.start))
        if nx is None:
            continue
        try:
            g.setup({**base, v.name: nx})
        except FMUError:  # e.g. thermal interference
            continue
        for o, a, b in zip(outs, ref, g.get(outs), strict=True):
            if a != b:
                init[o].add(v.name)
    return init


def _step(g: GearFMU, base: dict, outs: list[str], knowns: list) -> dict[str, set[str]]:
    """Outputs in step mode that change at once when one input is perturbed (direct feedthrough)."""
    step: dict[str, set[str]] = {o: set() for o in outs}
    h = g.model.experiment[2]
    for v in (v for v in knowns if v.causality == "input"):
        g.setup(base)
        g.advance(10 * h)
        before = g.get(outs)
        g.set({v.name: perturbed(v, base.get(v.name, v.start))})
        for o, a, b in zip(outs, before, g.get(outs), strict=True):
            if a != b:
                step[o].add(v.name)
    return step


def observed(model: str, base: dict) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    with GearFMU(fmu_path(model)) as g:
        outs = [v.name for v in g.model.variables.values() if v.causality == "output"]
        knowns = [v for v in g.model.variables.values() if v.causality in ("parameter", "input")]
        init = _initial(g, base, outs, knowns)
        step = _step(g, base, outs, knowns)
    return step, init


@pytest.mark.parametrize("model", MODELS)
def test_every_seen_dependency_is_declared(model):
    outputs, initial = declared(model)
    for base in model_cases(model)["structure_probes"]:  # states in contact and moving: dependencies show
        step, init = observed(model, base)
        for o in outputs:
            assert step[o] <= outputs[o], f"{model}.{o} reads {step[o] - outputs[o]} directly, undeclared"
            assert init[o] <= initial[o], f"{model}.{o} depends on {init[o] - initial[o]} at init, undeclared"


@pytest.mark.parametrize("model", MODELS)
def test_state_outputs_read_no_input(model):
    outputs, _ = declared(model)
    with GearFMU(fmu_path(model)) as g:
        for name in g.model.roles.state:
            assert outputs[name] == set(), name
    if model == "DriveTorques":
        assert outputs == {"tau_1": {"w_1"}, "tau_2": {"w_2"}}
    if model == "SpurGearPair":  # the torques only accelerate: no output feeds them through
        assert all(not ({"tau_1", "tau_2"} & deps) for deps in outputs.values())


def test_each_model_has_its_own_default_experiment():
    seen = {}
    for model in MODELS:
        de = read_model_description(str(fmu_path(model))).defaultExperiment
        seen[model] = (float(de.startTime), float(de.stopTime), float(de.stepSize))
    assert seen["SpurGearMesh"] == pytest.approx((0.0, 20 * math.pi, 2 * math.pi / 50))
    assert len(set(seen.values())) == len(MODELS)
    # SpurGearPair: the step resolves a mesh period at 300 rad/s (z1 = 20) with ten steps
    assert seen["SpurGearPair"][2] <= 2 * math.pi / (20 * 300) / 10
    assert seen["GearThermal"][1] >= 5 * 3000.0 / 5.0  # five time constants C_th / hA
