"""SpurGearMesh's tangents parameter: only the work that is asked for, the state unchanged bit for bit."""

import numpy as np
import pytest

from gearfmu.fmi.fmu import FMUError
from gearfmu.fmi.model import MESH

CASES = {"chaotic": {MESH.s: 0.6, MESH.dT: 20.0}, "periodic": {MESH.s: 0.39, MESH.dT: 50.0},
         "no backlash": {MESH.s: 0.3, MESH.b: 0.0, MESH.dT: 0.0}}


def _record(gear, params, tangents, periods=300):
    roles = gear.model.roles
    gear.setup({**params, roles.tangents: tangents})
    names = (*roles.state, *roles.exponents, *roles.stm, *roles.extremes)
    real, _, _ = gear.sampler(names)(gear.model.forcing_period(params), periods)
    d, e = len(roles.state), len(roles.exponents)
    return real[:, :d], real[:, d:d + e], real[:, d + e:]


@pytest.mark.parametrize("case", list(CASES))
def test_semi_analytic_state_is_bit_identical_for_every_tangents_value(gear, case):
    full = _record(gear, CASES[case], 2)
    for t in (0, 1):
        state, exps, rest = _record(gear, CASES[case], t)
        assert np.array_equal(state, full[0])
        assert np.isnan(rest).all()  # stm and extremes left out
        if t == 1:
            assert np.array_equal(exps, full[1])  # the Lyapunov sums do not depend on the matrix
        else:
            assert np.isnan(exps).all()
    assert np.isfinite(full[1]).all() and np.isfinite(full[2]).all()


def test_dop853_runs_with_every_tangents_value_within_its_tolerance(gear):
    p = {**CASES["periodic"], MESH.method: 1}
    ref = _record(gear, p, 2, periods=50)
    for t in (0, 1):
        state, _, _ = _record(gear, p, t, periods=50)
        assert np.allclose(state, ref[0], rtol=0, atol=1e-6)


def test_the_role_and_the_description_say_what_reads_nan(gear):
    roles = gear.model.roles
    assert roles.tangents is not None and gear.start_values()[roles.tangents] == 2
    for name in (*roles.exponents, *roles.stm, *roles.extremes):
        assert "NaN with tangents" in gear.variable(name).description


@pytest.mark.parametrize("value", [-1, 3, 1.5])
def test_a_tangents_value_out_of_range_is_refused(gear, value):
    with pytest.raises((FMUError, ValueError), match="tangents"):
        gear.setup({gear.model.roles.tangents: value})


def test_a_state_with_outputs_left_out_serializes_and_restores(gear):
    p = CASES["chaotic"]
    gear.setup({**p, gear.model.roles.tangents: 0})
    gear.advance(10 * gear.model.forcing_period(p))
    blob = gear.save_state()
    x = gear.get(gear.model.roles.state)
    gear.advance(gear.model.forcing_period(p))
    gear.restore_state(blob)
    assert np.array_equal(gear.get(gear.model.roles.state), x)
    assert np.isnan(gear.get(gear.model.roles.stm)).all()


def test_sweeps_ask_for_the_lyapunov_vectors_only(fmu_file):
    import gearfmu

    res = gearfmu.sweep(MESH.s, [0.3, 0.39], {MESH.dT: 50.0}, transient=50, record=8, jobs=1, fmu=fmu_file,
                        progress=False)
    from gearfmu.fmi.fmu import load_model

    tangents = load_model(fmu_file).roles.tangents
    assert res.metadata["parameters"][tangents] == 1 and np.isfinite(res.lambda_max).all()
