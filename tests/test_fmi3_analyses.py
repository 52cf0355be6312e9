"""Every analysis on the FMI 3.0 SpurGearMesh: the same numbers, bit for bit, as on the FMI 2.0 one."""

import numpy as np
import pytest

import gearfmu
from gearfmu.fmi.build import build_fmu
from gearfmu.fmi.fmu import GearFMU, Sampler, UnboundedMotion, load_model
from gearfmu.fmi.model import MESH

CHAOTIC = {MESH.s: 0.6, MESH.dT: 20.0}


@pytest.fixture(scope="module")
def fmu3(tmp_path_factory):
    return build_fmu("SpurGearMesh", tmp_path_factory.mktemp("fmi3"), fmi=3).path


def test_the_model_description_of_either_version_reads_the_same(fmu_file, fmu3):
    m2, m3 = load_model(fmu_file), load_model(fmu3)
    assert (m2.fmi_version, m3.fmi_version) == ("2.0", "3.0")
    declared = {k: v for k, v in m3.variables.items() if v.causality != "independent"}  # FMI 3.0 declares time
    assert m3.roles == m2.roles and declared == m2.variables and m3.guid == m2.guid
    assert m3.output_dependencies == m2.output_dependencies


@pytest.mark.parametrize("native", [True, False])
def test_the_recording_loop_is_bit_identical(fmu_file, fmu3, native):
    out = []
    for path in (fmu_file, fmu3):
        with GearFMU(path) as g:
            g.setup(CHAOTIC)
            g.advance(100 * 2 * np.pi)
            real, ints, _ = Sampler(g, (*g.model.roles.state, *g.model.roles.exponents), (g.model.roles.contact,),
                                    native=native)(2 * np.pi, 40)
            out.append((real, ints, g.time))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
    assert out[0][2] == out[1][2]


def test_classify_sweep_and_orbit_are_bit_identical(fmu_file, fmu3):
    m2, m3 = (gearfmu.classify(CHAOTIC, transient=300, record=64, fmu=f) for f in (fmu_file, fmu3))
    assert m2.as_dict() == m3.as_dict() and np.array_equal(m2.points, m3.points)
    values = np.linspace(0.3, 0.8, 8)
    s2, s3 = (gearfmu.sweep(MESH.s, values, {MESH.dT: 50.0}, transient=200, record=32, jobs=2, fmu=f,
                            progress=False) for f in (fmu_file, fmu3))
    assert np.array_equal(s2.section(), s3.section(), equal_nan=True) and np.array_equal(s2.motion, s3.motion)
    assert np.array_equal(s2.lambda_max, s3.lambda_max)
    o2, o3 = (gearfmu.periodic_orbit({MESH.s: 0.5, MESH.dT: 50.0}, fmu=f) for f in (fmu_file, fmu3))
    assert np.array_equal(o2.multipliers, o3.multipliers) and np.array_equal(o2.state, o3.state)


def test_state_restore_and_unbounded_motion_under_fmi3(fmu3):
    with GearFMU(fmu3) as g:
        g.setup(CHAOTIC)
        g.advance(10.0)
        blob, x = g.save_state(), g.get(g.model.roles.state)
        g.advance(5.0)
        g.restore_state(blob)
        assert g.time == 10.0 and np.array_equal(g.get(g.model.roles.state), x)
        g.setup({**CHAOTIC, MESH.x_max: 0.01})
        with pytest.raises(UnboundedMotion, match="fmi3DoStep returned fmi3Discard"):
            g.advance(100.0)
        assert g.terminated() and 0 < g.time < 100.0
