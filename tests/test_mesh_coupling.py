"""SpurGearMeshCoupling (shaft angles and speeds in, step-averaged torques out) and Inertia.

The averaged force is checked against an independent scipy quadrature of the mesh law written here from the
paper's formulas (involute base radii, eq. (6) backlash, dead zone, stiffness harmonic, transmission error); the
coupled system Inertia -> mesh -> Inertia against SpurGearPair, the single FMU with the same gear.
"""

from __future__ import annotations

import importlib.util
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from scipy.integrate import quad
from scipy.optimize import brentq

from gearfmu.fmi.build import fmu_path
from gearfmu.fmi.fmu import FMUError, GearFMU, WorkLimitReached

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "mesh_coupling.py"

# the FMU's defaults, restated
MODULE, Z1, Z2, ALPHA, K_M, S_1, XI = 0.005, 20, 40, math.radians(20.0), 4e8, 0.1, 0.05
BACKLASH, E_A, GAMMA, I_1, I_2 = 2e-4, 1e-5, 1.2e-5, 0.0015, 0.025
RB1, RB2 = MODULE * Z1 / 2 * math.cos(ALPHA), MODULE * Z2 / 2 * math.cos(ALPHA)


def half_backlash(temp: float) -> float:
    e = temp * GAMMA
    return BACKLASH / 2 - (e * (1 + e) * MODULE * math.pi + MODULE * e * (Z1 + Z2) * math.sin(ALPHA) / 2) / 2


def extrapolated(u: dict, der: dict):
    """The motion over a step: every input linear, the angles with the speeds as slopes."""
    v1, v2 = der.get("phi_1", u["w_1"]), der.get("phi_2", u["w_2"])

    def at(s: float) -> tuple[float, float, float, float, float]:
        return (u["phi_1"] + v1 * s, u["w_1"] + der.get("w_1", 0.0) * s, u["phi_2"] + v2 * s,
                u["w_2"] + der.get("w_2", 0.0) * s, u.get("dT", 0.0) + der.get("dT", 0.0) * s)
    return at


def mesh_force(phi1, w1, phi2, w2, temp) -> tuple[float, float]:
    """Mesh force F and deflection x at one point of the motion; independent of gear_mesh.h."""
    m_e = I_1 * I_2 / (I_1 * RB2 ** 2 + I_2 * RB1 ** 2)
    c = 2 * XI * math.sqrt(K_M * m_e)
    th = Z1 * phi1
    x = RB1 * phi1 - RB2 * phi2 - E_A * math.cos(th)
    xd = RB1 * w1 - RB2 * w2 + E_A * Z1 * w1 * math.sin(th)
    b = half_backlash(temp)
    f = x - b if x > b else (x + b if x < -b else 0.0)
    return c * xd + K_M * (1 + S_1 * math.cos(th)) * f, x


def averaged_force(u: dict, der: dict, h: float) -> float:
    """Mean of F over the step by adaptive quadrature, split where |x| = b'."""
    at = extrapolated(u, der)

    def g(s: float, side: float) -> float:
        state = at(s)
        return mesh_force(*state)[1] - side * half_backlash(state[4])

    grid = np.linspace(0.0, h, 4001)
    kinks = []
    for side in (1.0, -1.0):
        vals = [g(s, side) for s in grid]
        kinks += [brentq(g, a, b, args=(side,), xtol=1e-18) for a, b, ga, gb in
                  zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True) if (ga < 0) != (gb < 0)]
    edges = [0.0, *sorted(kinks), h]
    total = sum(quad(lambda s: mesh_force(*at(s))[0], a, b, epsabs=0, epsrel=1e-13, limit=400)[0]
                for a, b in zip(edges[:-1], edges[1:], strict=True))
    return total / h


def inputs_at(x: float, vrel: float, phi_1: float = 0.3, w_1: float = 100.0, temp: float = 0.0) -> dict:
    """Inputs with deflection x and relative speed r_b1 w_1 - r_b2 w_2 = vrel (TE included in x)."""
    e = E_A * math.cos(Z1 * phi_1)
    return {"phi_1": phi_1, "w_1": w_1, "phi_2": (RB1 * phi_1 - x - e) / RB2, "w_2": (RB1 * w_1 - vrel) / RB2,
            "dT": temp}


CASES = {
    "in contact": (inputs_at(1.5e-4, 0.002), {}, 2e-5),
    "parting, with derivatives": (inputs_at(1.2e-4, -0.05, temp=20.0), {"w_1": 300.0, "w_2": -50.0, "dT": 400.0},
                                  1e-3),
    "rattle over mesh periods": (inputs_at(0.0, 0.4, phi_1=1.0, w_1=150.0), {"w_2": 20.0}, 4e-3),
}


@pytest.mark.parametrize("case", CASES)
def test_averaged_force_matches_an_independent_quadrature(case):
    u, der, h = CASES[case]
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(u)
        if der:
            g.set_derivatives(der)
        g.advance(h)
        F, tau_1, tau_2, events = g.get(["F_mesh", "tau_1", "tau_2", "n_events"])
    ref = averaged_force(u, der, h)
    assert F == pytest.approx(ref, rel=1e-9, abs=1e-6), case
    assert tau_1 == -RB1 * F and tau_2 == RB2 * F  # reaction torques in the base-radius ratio
    if case != "in contact":
        assert events >= 1


def test_outputs_follow_the_latest_inputs():
    u = inputs_at(1.5e-4, 0.002)
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(u)
        F0, dte0 = g.get(["F_mesh", "dte"])
        assert F0 == pytest.approx(mesh_force(*extrapolated(u, {})(0.0))[0], rel=1e-12)  # before a step: at the inputs
        assert dte0 == pytest.approx(1.5e-4, rel=1e-9)
        h = 1e-5
        g.advance(h)
        F, dte = g.get(["F_mesh", "dte"])
        assert dte == pytest.approx(mesh_force(*extrapolated(u, {})(h))[1], rel=1e-9)  # at the step end
        g.set({"w_1": u["w_1"] + 1.0})  # a speed: the deflection stays, the average too
        assert g.get(["dte", "F_mesh"]).tolist() == [dte, F]
        g.set({"phi_1": u["phi_1"] + 1e-4})  # an angle: the deflection moves
        assert g.get(["dte"])[0] != dte and g.get(["F_mesh"])[0] == F


def test_input_derivatives_are_checked_and_refusals_change_nothing():
    md = read_model_description(str(fmu_path("SpurGearMeshCoupling")))
    assert md.coSimulation.canInterpolateInputs
    assert not read_model_description(str(fmu_path("Inertia"))).coSimulation.canInterpolateInputs
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(inputs_at(1.5e-4, 0.0))
        blob = g.save_state()
        for bad, words in (({"w_1": 1.0}, "order 2 of w_1"), ({"tau_1": 1.0}, "not a Real input"),
                           ({"k_m": 1.0}, "not a Real input")):
            with pytest.raises(FMUError) as err:
                g.set_derivatives(bad, order=2 if "order" in words else 1)
            assert words in str(err.value)
            assert g.save_state() == blob
    with GearFMU(fmu_path("Inertia")) as g:
        g.setup({})
        with pytest.raises(FMUError, match="canInterpolateInputs = false"):
            g.set_derivatives({"tau_a": 1.0})


def test_derivatives_set_before_initialization_apply_to_the_first_step():
    """fmi2SetRealInputDerivatives is allowed when instantiated, in initialization and in step mode (FMI 2.0)."""
    import fmpy
    from fmpy.fmi2 import FMU2Slave

    path = str(fmu_path("SpurGearMeshCoupling"))
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = fmpy.extract(path)
    u = inputs_at(1.5e-4, 0.01)

    def first_step(when: str | None) -> float:
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier)
        s.instantiate()
        s.setReal([vr[k] for k in u], list(u.values()))
        for stage in ("instantiated", "initialization", "step"):
            if when == stage:
                s.setRealInputDerivatives([vr["w_1"]], [1], [5e3])
            if stage == "instantiated":
                s.setupExperiment(startTime=0.0)
                s.enterInitializationMode()
            elif stage == "initialization":
                s.exitInitializationMode()
        s.doStep(0.0, 1e-5)
        F = s.getReal([vr["F_mesh"]])[0]
        s.terminate()
        s.freeInstance()
        return F

    results = [first_step(w) for w in ("instantiated", "initialization", "step")]
    assert results[0] == results[1] == results[2] != first_step(None)


def test_derivatives_hold_for_one_step():
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(inputs_at(1.5e-4, 0.01))
        g.set_derivatives({"w_1": 5e3})
        g.advance(1e-5)
        after = g.save_state()
        g.advance(1e-5)
        second = g.get(["F_mesh"])[0]
        g.restore_state(after)
        g.set_derivatives({"w_1": 0.0})
        g.advance(1e-5)
        assert g.get(["F_mesh"])[0] == second


def test_work_limit_and_extrapolated_interference_refuse_without_advancing():
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup({**inputs_at(1.5e-4, 0.0), "max_steps_per_call": 4})
        with pytest.raises(WorkLimitReached, match="quadrature pieces"):
            g.advance(1e-3)  # mesh phase 2 rad: 8 pieces
        assert g.fmu_time() == 0.0 and not g.terminated()
        g.advance(4e-4)  # 0.8 rad: 4 pieces
        assert g.fmu_time() == pytest.approx(4e-4)
    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(inputs_at(1.5e-4, 0.0, temp=100.0))
        g.set_derivatives({"dT": 1e6})
        with pytest.raises(WorkLimitReached, match="thermal interference at the end of the step"):
            g.advance(1e-3)
        assert g.fmu_time() == 0.0 and not g.terminated()


def test_inertia_steps_exactly_under_constant_torque():
    with GearFMU(fmu_path("Inertia")) as g:
        g.setup({"J": 0.02, "phi_0": 1.0, "w_0": -3.0, "tau_a": 0.5, "tau_b": 0.3})
        for h in (1e-3, 0.25, 0.01, 2.0):
            g.advance(h)
        t, a = g.fmu_time(), 0.8 / 0.02
        phi, omega, domega = g.get(["phi", "omega", "domega"])
        assert omega == pytest.approx(-3.0 + a * t, rel=1e-14)
        assert phi == pytest.approx(1.0 - 3.0 * t + 0.5 * a * t * t, rel=1e-14)
        assert domega == a


def _scenario():
    spec = importlib.util.spec_from_file_location("mesh_coupling", SCENARIO)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_coupled_shafts_match_spur_gear_pair_with_second_order_in_the_step():
    sc = _scenario()
    study = sc.convergence(0.003, (8e-6, 4e-6, 2e-6))
    rows = study["variants"]["sequential+a"]
    for key in ("w_1", "w_2", "dte"):
        errs = [r[key] for r in rows]
        assert errs[0] / errs[1] > 3.3 and errs[1] / errs[2] > 3.3, (key, errs)  # second order
    assert rows[-1]["w_1"] < 1e-2 and rows[-1]["dte"] < 3e-8  # the stated tolerance at h = 2 us (docs/guide)
    plain = [r["w_1"] for r in study["variants"]["sequential"]]
    assert 1.7 < plain[0] / plain[1] < 2.3  # without speed derivatives: first order (the damping force)


def test_undamped_coupling_keeps_its_energy():
    energy = _scenario().energy_drift(0.005, 4e-6)
    for variant in ("sequential+a", "sequential"):
        e = energy[variant]
        assert e["max"] < 1e-2 and e["last_tenth"] <= 1.2 * e["first_tenth"], (variant, e)
    jacobi = energy["gauss-seidel"]  # torques a step old: the energy grows
    assert "diverged" in jacobi or jacobi["last_tenth"] > 10 * jacobi["first_tenth"]


def test_scenario_quick(tmp_path):
    res = subprocess.run([sys.executable, str(SCENARIO), "--quick", "--out", str(tmp_path)], capture_output=True,
                         text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "mesh_coupling.png").is_file() and (tmp_path / "mesh_coupling.json").is_file()
    assert "observed order, sequential+a" in res.stdout


def test_coupled_system_runs_in_libcosim_as_in_gearfmus_jacobi_master(tmp_path):
    """The three FMUs in another engine: OSP libcosim runs the SSP package with the Jacobi exchange."""
    pytest.importorskip("libcosimpy")
    from gearfmu.cosim import run, run_libcosim, write_ssp

    sc = _scenario()
    phi_2_0, _ = sc.reference(sc.GEAR, sc.CASE, 2e-6, 2e-6)
    system = sc.coupled_system(sc.GEAR, sc.CASE, phi_2_0, derivatives=False)
    # states and step results only: libcosim samples an instantaneous output such as dte before the exchange
    # (at the mesh's extrapolated step end), gearfmu's master after it (at the shafts' new angles)
    record = {"pinion": ["omega", "phi"], "wheel": ["omega"], "mesh": ["tau_1", "F_mesh"]}
    t_end, h = 1e-3, 2e-6
    ssp = write_ssp(system, tmp_path / "shafts.ssp", "shafts", stop_time=t_end, step=h)
    theirs = run_libcosim(ssp, t_end, h, record)
    ours = run(system, t_end, h, record, scheme="jacobi")
    n = min(len(theirs["time"]), len(ours["time"]))
    assert n > 400 and np.allclose(theirs["time"][:n], ours["time"][:n], rtol=0, atol=1e-12)
    assert len(zipfile.ZipFile(ssp).namelist()) == 3  # SystemStructure.ssd and each FMU once
    for key in ("pinion.omega", "pinion.phi", "wheel.omega", "mesh.tau_1", "mesh.F_mesh"):
        scale = np.max(np.abs(ours[key][:n]))
        assert np.max(np.abs(theirs[key][:n] - ours[key][:n])) <= 1e-9 * scale, key


def test_a_restored_state_whose_derived_values_overflow_is_refused():
    """Found by the fuzzer: a crafted state with xi = 1e308 (in range) restored after a step gave an infinite damping
    coefficient while every output (a step average) stayed finite, so the state could not be restored from its own
    serialization. Every value of the state must be finite, not only the outputs."""
    import struct

    from test_crafted_state import rewrite, var_offset

    with GearFMU(fmu_path("SpurGearMeshCoupling")) as g:
        g.setup(inputs_at(1.5e-4, 0.0))
        g.advance(1e-5)
        blob = g.save_state()
        F = g.get(["F_mesh"])[0]
        with pytest.raises(FMUError, match="internal state value .* would be inf"):
            g.restore_state(rewrite(blob, var_offset(g, "xi"), 1e308))
        assert g.get(["F_mesh"])[0] == F and g.save_state() == blob  # nothing changed
        assert struct.unpack_from("<d", blob, var_offset(g, "xi"))[0] == 0.05
