"""Dependency-ordered coupling, and the drivetrain SSP for every engine."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
from lxml import etree

from gearfmu.cosim import (
    Component,
    Connection,
    System,
    exchange_order,
    run,
    run_fmpy_ssp,
    ssp_parameter_set,
    write_ssp,
)
from gearfmu.fmi.build import fmu_path
from gearfmu.studies.drivetrain import RECORD, drivetrain

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"

OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"


def test_exchange_order_follows_the_declared_feedthrough():
    order = [(c.src, c.out_var) for c in exchange_order(drivetrain("loaded"))]
    # the motor's torques are read after the speeds they are computed from were set
    assert order.index(("gear", "w_1")) < order.index(("motor", "tau_1"))
    assert order.index(("gear", "w_2")) < order.index(("motor", "tau_2"))
    # the gear's loss reads dT directly (through b'): the temperature goes first
    assert order.index(("thermal", "dT")) < order.index(("gear", "P_loss"))


def test_an_algebraic_loop_is_named():
    motor = fmu_path("DriveTorques")
    loop = System([Component("a", motor), Component("b", motor)],
                  [Connection("a", "tau_1", "b", "w_1"), Connection("b", "tau_1", "a", "w_1")])
    with pytest.raises(ValueError, match="algebraic loop .*a.tau_1.*b.tau_1"):
        exchange_order(loop)
    run(loop, 0.01, 1e-3, {"a": ["tau_1"]}, scheme="jacobi")  # Jacobi has no order to find
    with pytest.raises(ValueError, match="scheme must be one of"):
        run(loop, 0.01, 1e-3, {}, scheme="newton")


def test_gauss_seidel_feeds_the_same_points_speed_through():
    """With the ordered exchange the motor torque at t_k comes from w_1(t_k); with Jacobi from w_1(t_{k-1})."""
    system = drivetrain("loaded")
    h = 1e-3
    rec = {"gear": ["w_1", "tau_1"], "motor": ["tau_1"]}
    gs, ja = run(system, 1.0, h, rec), run(system, 1.0, h, rec, scheme="jacobi")
    motor = dict(system.component("motor").params)
    ramp = np.clip(gs["time"] / motor["t_ramp"], 0.0, 1.0)
    expected = ramp * motor["tau_stall"] * (1 - gs["gear.w_1"] / motor["w_noload"])
    np.testing.assert_allclose(gs["gear.tau_1"], expected, rtol=1e-12, atol=1e-12)  # what the gear was given
    ramp_j = np.clip(ja["time"][1:] / motor["t_ramp"], 0.0, 1.0)
    delayed = ramp_j * motor["tau_stall"] * (1 - ja["gear.w_1"][:-1] / motor["w_noload"])
    np.testing.assert_allclose(ja["gear.tau_1"][1:], delayed, rtol=1e-12, atol=1e-12)


def ssd_of(path: Path) -> bytes:
    return zipfile.ZipFile(path).read("SystemStructure.ssd")


def test_drivetrain_ssp_is_valid_ssp_1_0_with_the_omsimulator_annotation(tmp_path):
    ssp = write_ssp(drivetrain("loaded"), tmp_path / "drivetrain.ssp", "drivetrain", stop_time=1.0, step=5e-4)
    schema_dir = Path(fmpy.__file__).parent / "ssp" / "schema"
    schema = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureDescription.xsd")))
    doc = etree.fromstring(ssd_of(ssp))
    assert schema.validate(doc), schema.error_log
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon", "oms": OMS}
    master = doc.findall("ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/oms:Annotations/"
                         "oms:SimulationInformation/oms:FixedStepMaster", ns)
    assert len(master) == 1 and master[0].get("description") == "oms-ma"
    assert float(master[0].get("stepSize")) == 5e-4 and float(master[0].get("relativeTolerance")) > 0
    info = doc.findall("ssd:DefaultExperiment/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']/"
                       "oms:Annotations/oms:SimulationInformation", ns)
    assert len(info) == 1 and info[0].get("resultFile")
    # a broken package fails the same check
    bad = etree.fromstring(ssd_of(ssp).replace(b"<ssd:Elements>", b"<ssd:Elementz>", 1).replace(
        b"</ssd:Elements>", b"</ssd:Elementz>", 1))
    assert not schema.validate(bad)


def test_drivetrain_ssp_runs_in_fmpys_ssp_simulation(tmp_path):
    system = drivetrain("loaded")
    ssp = write_ssp(system, tmp_path / "drivetrain.ssp", "drivetrain", stop_time=1.0, step=1e-3)
    res = run_fmpy_ssp(ssp, 1.0, 1e-3, RECORD)
    ours = run(system, 1.0, 1e-3, RECORD, scheme="jacobi")
    assert res["gear.w_1"][-1] > 100.0  # the motor spun the gears up: the parameters were applied
    k = np.rint(res["time"][:900] / 1e-3).astype(int)  # the same communication points
    assert np.allclose(ours["time"][k], res["time"][:900], rtol=0, atol=1e-9)
    assert np.max(np.abs(res["gear.w_1"][:900] - ours["gear.w_1"][k])) < 0.5  # fmpy starts its inputs at 0


def test_the_parameter_set_for_fmpys_ssp_simulation_holds_every_binding(tmp_path):
    """What to hand fmpy's simulate_ssp, which ignores a package's own bindings."""
    system = drivetrain("rattle")
    ssp = write_ssp(system, tmp_path / "rattle.ssp", "drivetrain", stop_time=1.0, step=1e-3)
    values = {p.name: p.value for p in ssp_parameter_set(ssp).parameters}
    expected = {f"{c.name}.{k}" for c in system.components for k in c.params}
    assert expected and expected <= set(values)


def test_coupling_study_quick(tmp_path):
    out = subprocess.run([sys.executable, str(SCENARIOS / "coupling_study.py"), "--quick", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    study = json.loads((tmp_path / "coupling_convergence.json").read_text())
    for scheme in ("gauss-seidel", "jacobi"):
        errs = [r["w_1_max_abs"] for r in study["schemes"][scheme]]
        assert errs[0] > errs[-1] > 0  # the coupling error shrinks with the step
        assert 0.7 < study[f"order_{scheme}"]["w_1_max_abs"] < 1.5  # first order (a zero-order hold)
    assert (tmp_path / "coupling_convergence.png").stat().st_size > 0


def test_parameter_values_in_ssv_files_are_valid_and_read_by_fmpy(tmp_path):
    system = drivetrain("rattle")
    ssp = write_ssp(system, tmp_path / "ssv.ssp", "drivetrain", stop_time=1.0, step=1e-3, parameters="ssv")
    schema_dir = Path(fmpy.__file__).parent / "ssp" / "schema"
    ssd_schema = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureDescription.xsd")))
    ssv_schema = etree.XMLSchema(etree.parse(str(schema_dir / "SystemStructureParameterValues.xsd")))
    doc = etree.fromstring(ssd_of(ssp))
    assert ssd_schema.validate(doc), ssd_schema.error_log
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    bindings = doc.findall(".//ssd:ParameterBinding", ns)
    assert bindings and all(b.get("source", "").endswith(".ssv") and len(b) == 0 for b in bindings)  # no inline set
    with zipfile.ZipFile(ssp) as z:
        for b in bindings:
            assert ssv_schema.validate(etree.fromstring(z.read(b.get("source")))), ssv_schema.error_log
    inline = write_ssp(system, tmp_path / "inline.ssp", "drivetrain", stop_time=1.0, step=1e-3)
    values = {p.name: p.value for p in ssp_parameter_set(ssp).parameters}
    assert values == {p.name: p.value for p in ssp_parameter_set(inline).parameters}
    expected = {f"{c.name}.{k}" for c in system.components for k in c.params}
    assert expected and expected <= set(values)
    with pytest.raises(ValueError, match="parameters must be one of"):
        write_ssp(system, tmp_path / "x.ssp", parameters="json")


def test_an_ssv_package_runs_in_fmpy_and_libcosim_as_the_inline_one(tmp_path):
    pytest.importorskip("libcosimpy")
    from gearfmu.cosim import run_libcosim

    system = drivetrain("loaded")  # its thermal model: C_th = 2 J/K, hA = 0.2 W/K (start values 3000, 5)
    bare = System([Component(c.name, c.fmu, {}) for c in system.components], system.connections)
    rec = {"gear": ["w_1", "dte"], "thermal": ["dT"]}
    runs = {}
    for place, sysm in (("inline", system), ("ssv", system), ("bare", bare)):
        ssp = write_ssp(sysm, tmp_path / f"{place}.ssp", "drivetrain", stop_time=0.2, step=1e-3,
                        parameters="inline" if place == "inline" else "ssv")
        runs[place] = (run_fmpy_ssp(ssp, 0.2, 1e-3, rec), run_libcosim(ssp, 0.2, 1e-3, rec))
    for engine in (0, 1):
        a, b, c = (runs[p][engine] for p in ("inline", "ssv", "bare"))
        for key in ("gear.w_1", "gear.dte", "thermal.dT"):
            assert np.array_equal(a[key], b[key]), key
        assert b["thermal.dT"][-1] > 100 * c["thermal.dT"][-1] > 0  # the .ssv's C_th and hA were applied


def test_an_ssp_of_fmi3_fmus_with_terminals_and_ssv_files_loads_in_fmpys_ssp_reader(tmp_path):
    """fmpy's SSP reader takes it; its SSP simulation and libcosim run FMI 2.0 FMUs only (libcosim #741)."""
    from fmpy.ssp.ssd import find_components, read_ssd

    from gearfmu.fmi.fmu import load_model

    base = drivetrain("loaded")
    system = System([Component(c.name, fmu_path(load_model(c.fmu).name, 3), c.params) for c in base.components],
                    base.connections)
    ssp = write_ssp(system, tmp_path / "fmi3.ssp", "drivetrain", stop_time=1.0, step=1e-3, parameters="ssv")
    components = {c.name: c for c in find_components(read_ssd(str(ssp)).system)}
    assert set(components) == {c.name for c in system.components}
    with zipfile.ZipFile(ssp) as z:
        for comp in components.values():
            with zipfile.ZipFile(z.open(comp.source)) as fmu:
                assert "terminalsAndIcons/terminalsAndIcons.xml" in fmu.namelist()
            assert comp.parameterBindings[0].source.endswith(".ssv")
    values = {p.name for p in ssp_parameter_set(ssp).parameters}
    assert values == {f"{c.name}.{k}" for c in system.components for k in c.params}
