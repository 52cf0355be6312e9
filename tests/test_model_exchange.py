"""Model Exchange: SpurGearMesh under the importer's solver, FMI 2.0 and 3.0.

fmpy's CVode (rtol 1e-10) on the ME interface against the CS FMU's semi-analytic integration (exact between
contact switchings), in a periodic case over 50 forcing periods and in the paper's chaotic case over 10; the
largest Lyapunov exponent from the ME derivatives and directional derivatives (a tangent vector integrated beside
the state) against the CS FMU's; directional derivatives against central differences, on both flanks and in the
gap; event indicators that move with dT between steps; a grazing start (x = b', v = 0) without chattering; the
calling sequence of the standard, FMU states, and refusals.
"""

from __future__ import annotations

import ctypes
import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from scipy.integrate import solve_ivp

from gearfmu.fmi.build import MODELS, BuildError, build_fmu, fmu_path, model_cases
from gearfmu.fmi.fmu import GearFMU

PERIOD = 2 * math.pi
CHAOTIC = {"s": 0.6, "dT": 20.0}


@pytest.fixture(scope="module", params=[2, 3])
def both(request) -> tuple[str, int]:
    return str(fmu_path("SpurGearMesh", request.param, "both")), request.param


def at(result: np.ndarray, times: np.ndarray) -> np.ndarray:
    """The rows of an fmpy ME result at the communication points (fmpy adds rows at state events)."""
    idx = np.searchsorted(result["time"], times + 1e-9 * np.maximum(1.0, np.abs(times)), side="right") - 1
    assert np.allclose(result["time"][idx], times, rtol=0, atol=1e-8)
    return result[idx]


@pytest.mark.parametrize("case, start, periods", [("periodic", {}, 50), ("chaotic", CHAOTIC, 10)])
def test_cvode_on_model_exchange_agrees_with_co_simulation(both, case, start, periods):
    fmu, _ = both
    kw = dict(start_values=start, stop_time=periods * PERIOD, output_interval=PERIOD / 50, output=["x", "v"])
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, **kw)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", **kw)
    m = at(me, cs["time"])
    assert len(me) > len(cs)  # the contact switchings were located as state events
    assert np.max(np.abs(m["x"] - cs["x"])) < 1e-6
    assert np.max(np.abs(m["v"] - cs["v"])) < 1e-6


class ME2:
    """SpurGearMesh's FMI 2.0 ME interface driven by hand (fmpy's FMU2Model), in continuous-time mode."""

    def __init__(self, params: dict[str, float] | None = None) -> None:
        path = fmu_path("SpurGearMesh", 2, "both")
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        from fmpy import extract

        self.dir = extract(str(path))
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=self.dir, modelIdentifier="SpurGearMesh",
                             instanceName="me")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        if params:
            self.fmu.setReal([self.vr[k] for k in params], list(params.values()))
        self.fmu.exitInitializationMode()
        self.fmu.newDiscreteStates()
        self.fmu.enterContinuousTimeMode()
        self.x = ctypes.c_double * 2

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        self.fmu.setTime(t)
        self.fmu.setContinuousStates(self.x(*y[:2]), 2)
        dx = self.x()
        self.fmu.getDerivatives(dx, 2)
        out = [dx[0], dx[1]]
        if len(y) > 2:  # a tangent vector: J w from the directional derivatives
            out += self.fmu.getDirectionalDerivative([self.vr["v"], self.vr["der(v)"]], [self.vr["x"], self.vr["v"]],
                                                     list(y[2:]))
        return np.array(out)

    def directional(self, unknowns: list[str], knowns: list[str], seed: list[float]) -> list[float]:
        return list(self.fmu.getDirectionalDerivative([self.vr[u] for u in unknowns], [self.vr[k] for k in knowns],
                                                      seed))

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def test_the_exponent_from_model_exchange_agrees_with_co_simulation():
    periods = 300
    me = ME2(CHAOTIC)
    try:
        y, total = np.array([0.0, 0.0, 1.0, 0.0]), 0.0
        for k in range(periods):  # Benettin: the tangent vector renormalised once a period
            sol = solve_ivp(me.rhs, (k * PERIOD, (k + 1) * PERIOD), y, method="DOP853", rtol=1e-11, atol=1e-12)
            y = sol.y[:, -1]
            norm = math.hypot(y[2], y[3])
            total += math.log(norm)
            y[2:] /= norm
    finally:
        me.close()
    with GearFMU() as cs:
        cs.setup(CHAOTIC)
        cs.advance(periods * PERIOD)
        lle_cs = cs.get(["lyap_sum"])[0] / (periods * PERIOD)
    lle_me = total / (periods * PERIOD)
    assert lle_cs > 0.01  # chaotic (0.0276 over these 300 periods)
    assert abs(lle_me - lle_cs) < 1e-2, (lle_me, lle_cs)


@pytest.mark.parametrize("x, v", [(0.9, 0.3), (0.1, -0.2), (-0.8, 0.1)])  # drive flank, gap, back flank
def test_directional_derivatives_agree_with_central_differences(x, v):
    me = ME2({"s": 0.3, "dT": 60.0})
    try:
        t = 1.3
        unknowns = ["der(v)", "mesh_force", "b_eff", "gap_drive", "gap_back", "x", "v"]
        me.rhs(t, np.array([x, v]))
        exact = {k: me.directional(unknowns, [k], [1.0]) for k in ("x", "v", "dT")}

        def values(state, temperature):
            me.fmu.setReal([me.vr["dT"]], [temperature])
            me.rhs(t, np.array(state))
            return np.array(me.fmu.getReal([me.vr[u] for u in unknowns]))

        h = 1e-6
        for k, (dx, dv, dd) in {"x": (h, 0, 0), "v": (0, h, 0), "dT": (0, 0, 1e-3)}.items():
            step = h if k != "dT" else 1e-3
            diff = (values([x + dx, v + dv], 60.0 + dd) - values([x - dx, v - dv], 60.0 - dd)) / (2 * step)
            np.testing.assert_allclose(exact[k], diff, rtol=1e-6, atol=1e-8, err_msg=k)
    finally:
        me.close()


def test_event_indicators_move_with_dT_between_steps():
    me = ME2()
    try:
        ind = ctypes.c_double * 2
        me.rhs(0.0, np.array([0.2, 0.0]))
        z = ind()
        me.fmu.getEventIndicators(z, 2)
        b50 = me.fmu.getReal([me.vr["b_eff"]])[0]
        assert list(z) == pytest.approx([0.2 - b50, 0.2 + b50], abs=1e-15)
        me.fmu.enterEventMode()
        me.fmu.setReal([me.vr["dT"]], [150.0])  # the gears heat up: b' shrinks, the drive surface comes nearer
        me.fmu.newDiscreteStates()
        me.fmu.enterContinuousTimeMode()
        me.fmu.getEventIndicators(z, 2)
        b150 = me.fmu.getReal([me.vr["b_eff"]])[0]
        assert b150 < b50
        assert list(z) == pytest.approx([0.2 - b150, 0.2 + b150], abs=1e-15)
    finally:
        me.close()


def test_a_grazing_start_neither_chatters_nor_stalls(both):
    """x0 = b' with v0 = 0 and a load that holds the teeth together: the indicator touches zero and stays off it."""
    fmu, _ = both
    with GearFMU() as g:
        g.setup()
        b = g.get(["b_eff"])[0]
    steps = []
    start = {"x0": b, "v0": 0.0}
    kw = dict(start_values=start, stop_time=5 * PERIOD, output_interval=PERIOD / 50, output=["x", "gap_drive"])
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                      step_finished=lambda *a: steps.append(1) or True, **kw)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", **kw)
    events = len(me) - len(cs)
    assert events < 20  # a handful of switchings over 5 periods, not a storm at the surface
    assert np.max(np.abs(at(me, cs["time"])["x"] - cs["x"])) < 1e-6


def test_co_simulation_only_outputs_read_nan_under_model_exchange(both):
    fmu, _ = both
    res = simulate_fmu(fmu, fmi_type="ModelExchange", stop_time=1.0, output_interval=0.1,
                       output=["lyap_sum", "stm_xx", "x_lo", "n_steps", "mesh_force"])
    for name in ("lyap_sum", "stm_xx", "x_lo", "n_steps"):
        assert np.all(np.isnan(res[name])), name
    assert np.all(np.isfinite(res["mesh_force"]))
    md = read_model_description(fmu)
    descriptions = {v.name: v.description for v in md.modelVariables}
    assert "NaN under Model Exchange" in descriptions["lyap_sum"]


def test_the_calling_sequence_and_refusals():
    me = ME2()
    try:
        me.fmu.enterEventMode()
        with pytest.raises(FMICallException):  # the states are set in continuous-time mode only
            me.fmu.setContinuousStates((ctypes.c_double * 2)(0, 0), 2)
        me.fmu.reset()  # the error state recovers by reset
        me.fmu.setupExperiment(startTime=0.0)
        me.fmu.enterInitializationMode()
        me.fmu.exitInitializationMode()
        me.fmu.newDiscreteStates()
        me.fmu.enterContinuousTimeMode()
        with pytest.raises(FMICallException):  # three states for two
            me.fmu.setContinuousStates((ctypes.c_double * 3)(0, 0, 0), 3)
    finally:
        me.fmu.freeInstance()


def test_fmu_states_round_trip_under_model_exchange():
    me = ME2(CHAOTIC)
    try:
        y = np.array([0.0, 0.0])
        sol = solve_ivp(me.rhs, (0, 3 * PERIOD), y, method="DOP853", rtol=1e-10, atol=1e-12)
        me.rhs(sol.t[-1], sol.y[:, -1])
        state = me.fmu.getFMUstate()
        blob = me.fmu.serializeFMUstate(state)
        before = me.fmu.getReal([me.vr["x"], me.vr["der(v)"]])
        me.rhs(0.0, np.array([0.5, 0.5]))
        me.fmu.setFMUstate(me.fmu.deSerializeFMUstate(blob))
        assert me.fmu.getReal([me.vr["x"], me.vr["der(v)"]]) == before
    finally:
        me.close()


def test_an_unknown_interface_is_refused_before_anything_is_built(tmp_path):
    with pytest.raises(BuildError, match="interface must be one of cs, me, both"):
        build_fmu("DriveTorques", tmp_path, interface="mx")
    assert not list(tmp_path.iterdir())


# ---- the other models with a Model Exchange interface ----

def _me_checks(check: str) -> list[str]:
    """The models whose cases.json asks for a Model Exchange check (``against_co_simulation``, ``derivatives``)."""
    return [m for m in MODELS if check in (model_cases(m)["model_exchange"] or {})]


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", _me_checks("against_co_simulation"))
def test_model_exchange_agrees_with_co_simulation_for_the_other_models(model, fmi):
    case = model_cases(model)["model_exchange"]["against_co_simulation"]
    start, outputs, stop = case["start_values"], case["outputs"], case["stop"]
    fmu = str(fmu_path(model, fmi, "both"))
    kw = dict(start_values=start, stop_time=stop, output_interval=stop / 100, output=outputs)
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, **kw)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", **kw)  # exact steps for inputs held constant
    m = at(me, cs["time"])
    for name in outputs:
        scale = max(1.0, float(np.max(np.abs(cs[name]))))
        assert np.max(np.abs(m[name] - cs[name])) <= 1e-6 * scale, name


def test_spur_gear_pair_under_model_exchange_agrees_with_co_simulation():
    """Over 0.1 s at 100 rad/s under load (the teeth part and meet again at the start), to 1e-6 of each range."""
    fmu = str(fmu_path("SpurGearPair", 2, "both"))
    start = {"w_1_0": 100.0, "w_2_0": 50.0, "tau_1": 20.0, "tau_2": 40.0}
    names = ["phi_1", "w_1", "phi_2", "w_2", "dte"]
    kw = dict(stop_time=0.1, output_interval=1e-4, output=names)
    me = simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, start_values=start,
                      **kw)
    cs = simulate_fmu(fmu, fmi_type="CoSimulation", start_values={**start, "rtol": 1e-12}, **kw)
    m = at(me, cs["time"])
    for name in names:
        assert np.max(np.abs(m[name] - cs[name])) <= 1e-6 * np.max(np.abs(cs[name])), name


def _running(model: str):
    """An FMI 2.0 ME instance in continuous-time mode at a point of interest; (fmu, states, inputs, unknowns, x)."""
    from fmpy import extract

    path = fmu_path(model, 2, "me")
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    states = [d.variable.derivative.valueReference for d in md.derivatives]
    inputs = [v.valueReference for v in md.modelVariables if v.causality == "input"]
    unknowns = [d.variable.valueReference for d in md.derivatives] + \
        [o.variable.valueReference for o in md.outputs if o.variable.type == "Real"]
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=model, instanceName="dd")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal(inputs, [3.0 + i for i in range(len(inputs))])
    if model == "SpurGearPair":  # a running mesh: 100 rad/s, 20 um deflection (the angles from initialization)
        fmu.setReal([vr[k] for k in ("w_1_0", "w_2_0", "dte_0")], [100.0, 50.0, 2e-5])
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    fmu.setTime(0.3)  # DriveTorques: within its start-up ramp
    n = len(states)
    x = (ctypes.c_double * n)(*[0.7 + i for i in range(n)])
    if model == "SpurGearPair":
        fmu.getContinuousStates(x, n)
    fmu.setContinuousStates(x, n)
    if model == "SpurGearMeshCoupling":  # a running mesh: the wheel angle that gives 20 um of deflection
        fmu.setReal([vr[k] for k in ("phi_1", "w_1", "phi_2", "w_2", "dT")], [0.3, 100.0, 0.0, 50.0, 20.0])
        x0 = fmu.getReal([vr["dte"]])[0]
        fmu.setReal([vr["phi_2"]], [1e-3])
        rb2 = (x0 - fmu.getReal([vr["dte"]])[0]) / 1e-3
        fmu.setReal([vr["phi_2"]], [(x0 - 2e-5) / rb2])
    return fmu, states, inputs, unknowns, x


@pytest.mark.parametrize("model", _me_checks("derivatives"))
def test_directional_derivatives_of_the_other_models(model):
    """Against central differences in every state and input."""
    fmu, states, inputs, unknowns, x = _running(model)
    n = len(states)
    try:
        def value(known: int, delta: float) -> np.ndarray:
            if known in states:
                y = list(x)
                y[states.index(known)] += delta
                fmu.setContinuousStates((ctypes.c_double * n)(*y), n)
            else:
                fmu.setReal([known], [fmu.getReal([known])[0] + delta])
            out = np.array(fmu.getReal(unknowns))
            if known in states:
                fmu.setContinuousStates(x, n)
            else:
                fmu.setReal([known], [fmu.getReal([known])[0] - delta])
            return out

        step = model_cases(model)["model_exchange"]["derivatives"]  # central differences; rtol of the comparison
        h, rtol = step["step"], step["rtol"]
        for known in states + inputs:
            exact = np.array(fmu.getDirectionalDerivative(unknowns, [known], [1.0]))
            diff = (value(known, h) - value(known, -h)) / (2 * h)
            np.testing.assert_allclose(exact, diff, rtol=rtol, atol=1e-10 + 1e-9 * np.max(np.abs(exact)), err_msg=known)
    finally:
        fmu.terminate()
        fmu.freeInstance()


class MEInstance:
    """An FMI 2.0 ME instance of one of our FMUs, in continuous-time mode after initialization with `params`."""

    def __init__(self, model: str, params: dict[str, float]) -> None:
        from fmpy import extract

        path = fmu_path(model, 2, "me")
        md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.n = len(md.derivatives)
        self.fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path)), modelIdentifier=model,
                             instanceName=model)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.set(params)
        self.fmu.exitInitializationMode()
        self.fmu.newDiscreteStates()
        self.fmu.enterContinuousTimeMode()

    def set(self, values: dict[str, float]) -> None:
        self.fmu.setReal([self.vr[k] for k in values], list(values.values()))

    def get(self, names: list[str]) -> list[float]:
        return self.fmu.getReal([self.vr[k] for k in names])

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def test_inertia_mesh_inertia_under_one_solver_is_the_gear_pair():
    """Two Inertia FMUs and SpurGearMeshCoupling, all Model Exchange, under one scipy solver: the instantaneous
    torques make it one ODE, which is SpurGearPair's (same mesh code): w_1, w_2 and dte over 10 ms against the
    SpurGearPair CS FMU at rtol 1e-12 (from zero deflection the teeth part and hit again at the start)."""
    w1, w2, tau1, tau2 = 100.0, 50.0, 20.0, 40.0
    pinion = MEInstance("Inertia", {"J": 0.0015, "w_0": w1, "tau_b": tau1})
    wheel = MEInstance("Inertia", {"J": 0.025, "w_0": w2, "tau_b": -tau2})
    mesh = MEInstance("SpurGearMeshCoupling", {"I_1": 0.0015, "I_2": 0.025, "w_1": w1, "w_2": w2})
    dx = ctypes.c_double * 2

    def rhs(t: float, y: np.ndarray) -> np.ndarray:
        for inst, (phi, w) in ((pinion, y[:2]), (wheel, y[2:])):
            inst.fmu.setTime(t)
            inst.fmu.setContinuousStates(dx(phi, w), 2)
        mesh.fmu.setTime(t)
        mesh.set({"phi_1": y[0], "w_1": y[1], "phi_2": y[2], "w_2": y[3]})
        t1, t2 = mesh.get(["tau_1", "tau_2"])
        pinion.set({"tau_a": t1})
        wheel.set({"tau_a": t2})
        out = []
        for inst in (pinion, wheel):
            d = dx()
            inst.fmu.getDerivatives(d, 2)
            out += list(d)
        return np.array(out)

    try:
        # the wheel angle at which the deflection is zero, as SpurGearPair starts (dte_0 = 0)
        mesh.set({"phi_1": 0.0, "phi_2": 0.0})
        x0 = mesh.get(["dte"])[0]
        mesh.set({"phi_2": 1e-3})
        rb2 = (x0 - mesh.get(["dte"])[0]) / 1e-3
        y0 = np.array([0.0, w1, x0 / rb2, w2])
        times = np.linspace(0.0, 0.01, 101)
        sol = solve_ivp(rhs, (0.0, 0.01), y0, method="DOP853", rtol=1e-11, atol=1e-12, t_eval=times)
        mesh.set({"phi_1": sol.y[0, -1], "w_1": sol.y[1, -1], "phi_2": sol.y[2, -1], "w_2": sol.y[3, -1]})
    finally:
        for inst in (pinion, wheel, mesh):
            inst.close()
    pair = simulate_fmu(str(fmu_path("SpurGearPair")), start_values={"w_1_0": w1, "w_2_0": w2, "tau_1": tau1,
                                                                     "tau_2": tau2, "rtol": 1e-12},
                        stop_time=0.01, output_interval=1e-4, output=["w_1", "w_2"])
    assert np.max(np.abs(sol.y[1] - pair["w_1"])) < 1e-6 * np.max(np.abs(pair["w_1"]))
    assert np.max(np.abs(sol.y[3] - pair["w_2"])) < 1e-6 * np.max(np.abs(pair["w_2"]))


@pytest.mark.parametrize("fmi, interface", [(2, "both"), (3, "both"), (2, "me")])
@pytest.mark.parametrize("model", MODELS)
def test_the_model_exchange_fmus_pass_the_validators(model, fmi, interface):
    """fmpy's validation (schema and semantics) for every model: both interfaces in one FMU (FMI 2.0 and 3.0) and
    Model Exchange alone (FMI 2.0; its FMI 3.0 twin was validated by hand); fmutool -check on the FMI 2.0 FMUs."""
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    from fmpy.validation import validate_fmu

    fmu = fmu_path(model, fmi, interface)
    assert validate_fmu(str(fmu)) == []
    md = read_model_description(str(fmu))
    assert md.modelExchange is not None and (md.coSimulation is not None) == (interface == "both")
    exe = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    if fmi == 2 and Path(exe).exists():
        res = subprocess.run([exe, "-input", str(fmu), "-check"], capture_output=True, text=True)
        out = res.stdout + res.stderr
        assert res.returncode == 0 and "No semantic error" in out and "ERROR" not in out, out


if __name__ == "__main__":  # the figures docs/guide/fmu.md quotes
    for case, start, periods in (("periodic (defaults)", {}, 50), ("chaotic (s = 0.6, dT = 20 K)", CHAOTIC, 10)):
        path = str(fmu_path("SpurGearMesh", 2, "both"))
        kw = dict(start_values=start, stop_time=periods * PERIOD, output_interval=PERIOD / 50, output=["x", "v"])
        cs = simulate_fmu(path, fmi_type="CoSimulation", **kw)
        me = at(simulate_fmu(path, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10, **kw),
                cs["time"])
        print(f"SpurGearMesh {case}, {periods} periods: largest |x_ME - x_CS| {np.max(np.abs(me['x'] - cs['x'])):.2g}")
    pair = str(fmu_path("SpurGearPair", 2, "both"))
    start = {"w_1_0": 100.0, "w_2_0": 50.0, "tau_1": 20.0, "tau_2": 40.0}
    kw = dict(stop_time=0.1, output_interval=1e-4, output=["phi_1", "w_1", "phi_2", "w_2", "dte"])
    cs = simulate_fmu(pair, fmi_type="CoSimulation", start_values={**start, "rtol": 1e-12}, **kw)
    me = at(simulate_fmu(pair, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-10,
                         start_values=start, **kw), cs["time"])
    worst = max(np.max(np.abs(me[n] - cs[n])) / np.max(np.abs(cs[n])) for n in kw["output"])
    print(f"SpurGearPair, 0.1 s: largest |ME - CS| relative to each state's range {worst:.2g}")
    mex = ME2(CHAOTIC)
    y, total = np.array([0.0, 0.0, 1.0, 0.0]), 0.0
    for k in range(300):
        y = solve_ivp(mex.rhs, (k * PERIOD, (k + 1) * PERIOD), y, method="DOP853", rtol=1e-11, atol=1e-12).y[:, -1]
        total += math.log(math.hypot(y[2], y[3]))
        y[2:] /= math.hypot(y[2], y[3])
    mex.close()
    with GearFMU() as g:
        g.setup(CHAOTIC)
        g.advance(300 * PERIOD)
        lle_cs = g.get(["lyap_sum"])[0] / (300 * PERIOD)
        print(f"LLE over 300 periods: ME {total / (300 * PERIOD):.4f}, CS {lle_cs:.4f}")
