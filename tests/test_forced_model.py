"""The analyses on a second forced model: DuffingChain (tests/models/duffing_chain.c), four states, no contact.

Nothing in simulate, poincare, classify, sweep or census may assume SpurGearMesh's two states, its names or its
contact outputs: everything comes from the model description's roles.
"""

import numpy as np
import pytest

import gearfmu
from gearfmu.fmi.fmu import load_model

LINEAR = {"beta": 0.0, "F": 0.3}  # a damped linear chain: every Lyapunov exponent is -zeta


@pytest.fixture(scope="module")
def model(duffing_fmu):
    return load_model(duffing_fmu)


def test_the_model_declares_four_states_and_no_contact(model):
    assert model.roles.state == ("q1", "p1", "q2", "p2") and model.roles.initial_state[0] == "q1_0"
    assert model.roles.contact is None and model.roles.force is None and model.roles.tangents is None


def test_simulate_and_poincare_return_every_state(duffing_fmu, model):
    res = gearfmu.simulate(LINEAR, t_end=5 * model.forcing_period(LINEAR), fmu=duffing_fmu)
    assert list(res.states) == ["q1", "p1", "q2", "p2"] and len(res.t) == 5 * 64 + 1
    assert np.array_equal(res.x, res.states["q1"]) and np.isfinite(res.states["p2"]).all()
    assert np.isnan(res.mesh_force).all() and np.isnan(res.contact).all()  # no force, no contact output
    pts = gearfmu.poincare(LINEAR, transient=50, record=8, fmu=duffing_fmu)
    assert pts.shape == (8, 4) and np.isfinite(pts).all()


def test_classify_finds_the_analytic_exponent_of_the_linear_chain(duffing_fmu, model):
    zeta = model.resolve(None)["zeta"]
    m = gearfmu.classify(LINEAR, transient=300, record=128, fmu=duffing_fmu)
    assert (m.motion, m.period) == ("periodic", 1)
    assert m.lambda_max == pytest.approx(-zeta, abs=1e-3) and m.lambda_2 == pytest.approx(-zeta, abs=1e-3)
    assert m.points.shape == (128, 4)


def test_sweep_with_starts_in_four_dimensions(duffing_fmu, tmp_path):
    values = np.linspace(0.1, 1.0, 6)
    res = gearfmu.sweep("F", values, {"beta": 0.5}, starts=3, transient=200, record=32, jobs=2, fmu=duffing_fmu,
                        progress=False, out=tmp_path / "run")
    assert res.starts.shape == (3, 4) and res.section().shape == (6, 3, 32, 4)
    assert res.state == ("q1", "p1", "q2", "p2") and np.array_equal(res.poincare_x, res.section("q1"))
    assert (res.motion != "invalid").all() and np.isfinite(res.lambda_max).all()
    again = gearfmu.sweep("F", values, {"beta": 0.5}, starts=3, transient=200, record=32, jobs=1, fmu=duffing_fmu,
                          progress=False)
    assert np.array_equal(again.section(), res.section())  # the executor does not change a result
    assert (tmp_path / "run" / "sweep.npz").is_file() and (tmp_path / "run" / "intervals.csv").is_file()


def test_census_identifies_attractors_from_four_dimensional_points(duffing_fmu):
    c = gearfmu.census("F", [0.2, 0.6], {"beta": 0.5}, starts=4, transient=300, record=32, jobs=1,
                       fmu=duffing_fmu, progress=False)
    assert len(c.attractors) == 2 and c.labels.shape == (2, 4)
    for row in c.attractors:
        assert row and sum(a.fraction for a in row) == pytest.approx(1.0)
        assert all(a.points.shape[1] == 4 and a.impacts == "" for a in row)  # no contact outputs: no flanks


def test_basins_on_a_plane_through_the_four_dimensional_initial_state(duffing_fmu, model, tmp_path):
    b = gearfmu.basins({"beta": 0.5, "F": 0.4, "p1_0": 0.2}, x=(-1.0, 1.0), v=(-0.5, 0.5), num=(3, 2),
                       plane=("q1_0", "q2_0"), transient=200, record=16, jobs=1, fmu=duffing_fmu, progress=False)
    assert b.grid.axes[1].names == ("q1_0",) and b.grid.axes[0].names == ("q2_0",) and b.labels.shape == (2, 3)
    assert b.params["p1_0"] == 0.2 and b.params["p2_0"] == 0.0  # the others fixed: given or start values
    assert all(a.points.shape[1] == 4 for a in b.attractors)
    from gearfmu.plots import basins_figure

    fig = basins_figure(b, model=model)
    assert fig.axes[0].get_xlabel().startswith("initial") and "q" in fig.axes[0].get_xlabel()
    default = gearfmu.basins({"beta": 0.5}, num=(2, 2), transient=50, record=8, jobs=1, fmu=duffing_fmu,
                             progress=False)
    assert default.grid.axes[1].names == ("q1_0",) and default.grid.axes[0].names == ("p1_0",)
    with pytest.raises(ValueError, match="initial-state parameters"):
        gearfmu.basins({"beta": 0.5}, num=(2, 2), plane=("q1_0", "beta"), fmu=duffing_fmu, jobs=1)
