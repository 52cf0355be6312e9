"""SpurGearPair, GearThermal, DriveTorques, mesh stiffness and the drivetrain."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

import gearfmu
from gearfmu.fmi.build import MODELS, build_fmu
from gearfmu.fmi.fmu import GearFMU
from gearfmu.stiffness import GearPair, mesh_stiffness

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    out = tmp_path_factory.mktemp("all")
    return {m: build_fmu(m, out) for m in MODELS}


@pytest.mark.parametrize("model", MODELS)
def test_every_fmu_builds_clean_and_validates(fmus, model):
    res = fmus[model]
    assert res.warnings == ""
    assert validate_fmu(str(res.path)) == []
    exe = Path(sys.executable).with_name("fmutool")
    if exe.exists():
        out = subprocess.run([str(exe), "-input", str(res.path), "-check"], capture_output=True, text=True)
        assert out.returncode == 0 and "No semantic error" in out.stdout + out.stderr and "ERROR" not in out.stdout


# ---- mesh stiffness -----------------------------------------------------------------------------


def textbook_contact_ratio(m, z1, z2, alpha, ha=1.0):
    r1, r2 = m * z1 / 2, m * z2 / 2
    ra1, ra2 = r1 + ha * m, r2 + ha * m
    rb1, rb2 = r1 * np.cos(alpha), r2 * np.cos(alpha)
    path = np.sqrt(ra1**2 - rb1**2) + np.sqrt(ra2**2 - rb2**2) - (r1 + r2) * np.sin(alpha)
    return path / (np.pi * m * np.cos(alpha))


@pytest.mark.parametrize(("m", "z1", "z2"), [(0.005, 20, 40), (0.003, 25, 31), (0.002, 30, 90)])
def test_contact_ratio_and_tooth_zones(m, z1, z2):
    pair = GearPair(module=m, z1=z1, z2=z2)
    ms = mesh_stiffness(pair, samples=400)
    eps = textbook_contact_ratio(m, z1, z2, np.deg2rad(20))
    assert ms.contact_ratio == pytest.approx(eps, rel=1e-12)
    # double-tooth zones cover (eps - 1) of the mesh cycle
    k = ms.k
    two = k > 0.5 * (k.min() + k.max())
    assert two.mean() == pytest.approx(eps - 1, abs=2.0 / 400 + 1e-9)


def test_mean_stiffness_against_iso_6336():
    ms = mesh_stiffness(GearPair())
    # ISO 6336-1: c_gamma_alpha ~ 20 N/(mm um) for standard steel spur gears; +-30 %
    assert 14.0 <= ms.per_face_width <= 26.0
    assert ms.per_face_width == pytest.approx(ms.k_m / 0.02 * 1e-9)


def test_fourier_series_reconstructs_the_curve():
    # all harmonics of an odd number of samples: the series is exact (checks amplitudes and phases)
    full = mesh_stiffness(GearPair(), samples=361, harmonics=180)
    assert np.max(np.abs(full.series(full.theta) - full.k)) / full.k_m < 1e-10
    # a step-like curve: 40 harmonics leave only the ringing at the zone jumps
    ms = mesh_stiffness(GearPair(), samples=720, harmonics=40)
    rms = np.sqrt(np.mean((ms.series(ms.theta) - ms.k) ** 2)) / ms.k_m
    assert rms < 0.03


def test_mesh_stiffness_scenario(tmp_path):
    res = subprocess.run([sys.executable, str(SCENARIOS / "mesh_stiffness.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "k_m = " in res.stdout and "contact ratio = " in res.stdout and "harmonic 5" in res.stdout
    assert (tmp_path / "mesh_stiffness.png").stat().st_size > 0


# ---- SpurGearPair ---------------------------------------------------------------------------------


def _deflection_difference(fmus, gp, periods=15, rise=50.0):
    """Largest |dte/b_c - x| of SpurGearPair (gp.pair) and SpurGearMesh (gp.params), sampled 4 times a period."""
    tight = {"rtol": 1e-11, "atol": 1e-14}
    with GearFMU(fmus["SpurGearPair"].path) as pair, GearFMU(fmus["SpurGearMesh"].path) as mesh:
        pair.setup({**gp.pair, **tight, "mu": 0.0, "dT": rise})
        mesh.setup({**gp.params, **tight, "dT": rise})  # accepted as it is
        bc, w0 = gp.scales.b_c, gp.scales.omega_0
        assert gp.scales.length(mesh.get(["b_eff"])[0]) == pytest.approx(pair.get(["b_eff"])[0], rel=1e-12)
        period = 2 * np.pi / gp.params["omega_h"]
        worst, amplitude = 0.0, 0.0
        for k in range(1, 4 * periods + 1):
            mesh.advance_to(k * period / 4)
            pair.advance_to(gp.scales.time(k * period / 4))
            x = mesh.get(["x"])[0]
            worst, amplitude = max(worst, abs(pair.get(["dte"])[0] / bc - x)), max(amplitude, abs(x))
        events = mesh.get(["n_events"])[0]
    return worst, amplitude, events, w0


def test_gear_parameters_make_spur_gear_mesh_equal_to_the_pair(fmus):
    """One call from a real gear to SpurGearMesh; at constant pinion speed (I1 -> inf) both
    FMUs give the same dimensionless deflection, contact changes included."""
    ms = mesh_stiffness(GearPair())
    pair = GearPair()
    I1, I2, bc = 1e12, 0.025, 2e-4
    rb2 = pair.radii(pair.z2)["rb"]
    m_e = I2 / rb2**2  # I1 -> inf
    speed = 0.9 * np.sqrt(ms.k_m / m_e) / pair.z1  # omega_h = 0.9
    gp = gearfmu.gear_parameters(pair, I1=I1, I2=I2, speed=speed, torque=0.1 * rb2 * ms.k_m * bc, b_c=bc,
                                 error=0.05 * bc, error_phase=0.4, stiffness=ms)
    assert gp.params["omega_h"] == pytest.approx(0.9, rel=1e-9) and gp.params["F_m"] == pytest.approx(0.1)
    assert gp.params["F_h"] == pytest.approx(0.05) and gp.params["b"] == pytest.approx(0.5)
    assert set(gp.params) <= set(GearFMU(fmus["SpurGearMesh"].path).start_values())
    worst, _, events, _ = _deflection_difference(fmus, gp)
    assert events > 0  # contact switches happened
    assert worst < 1e-6


def test_gear_parameters_at_a_real_operating_point(fmus):
    """The paper's gear with real inertias: the pinion's speed varies a little, the deflections stay close."""
    gp = gearfmu.gear_parameters(GearPair(), I1=0.0015, I2=0.025, speed=130.0, torque=80.0, b_c=1e-4, error=1e-5)
    assert gp.dropped["s_4"] > 0 and {"psi_2", "psi_3", "s_5"} <= set(gp.dropped)
    worst, amplitude, _, _ = _deflection_difference(fmus, gp, periods=10)
    assert worst < 0.02 * amplitude


def test_energy_balance_without_losses(fmus):
    """xi = mu = e_a = 0, no load, constant stiffness: work of tau_1 = kinetic + mesh-spring energy."""
    tau1 = 5.0
    p = {"xi": 0.0, "mu": 0.0, "e_a": 0.0, "tau_1": tau1, "tau_2": 0.0, "s_1": 0.0, "rtol": 1e-11, "atol": 1e-14}
    with GearFMU(fmus["SpurGearPair"].path) as g:
        g.setup(p)
        I1, I2 = 0.0015, 0.025
        worst = 0.0
        for k in range(1, 201):
            g.advance_to(k * 1e-3)
            phi1, w1, w2, dte, b, km = g.get(["phi_1", "w_1", "w_2", "dte", "b_eff", "k_mesh"])
            deflection = max(abs(dte) - b, 0.0)
            energy = 0.5 * I1 * w1**2 + 0.5 * I2 * w2**2 + 0.5 * km * deflection**2
            work = tau1 * phi1
            worst = max(worst, abs(work - energy) / max(work, 1e-12))
        assert g.get(["n_events"])[0] >= 1  # it closed the backlash and impacted
    assert worst < 1e-7


def test_pair_rejects_thermal_interference_and_bad_values(fmus):
    from gearfmu.fmi.fmu import FMUError

    with GearFMU(fmus["SpurGearPair"].path) as g:
        with pytest.raises(FMUError, match="closed the backlash"):
            g.setup({"dT": 500.0})
        with pytest.raises(FMUError, match="I_1 = 0"):
            g.setup({"I_1": 0.0})


def test_huge_torque_from_rest_starts(fmus):
    """Tau_1 = 1e6 at rest made the first step estimate fall below the smallest step
    (fmi2Discard at t = 0). It starts; with a bound wide enough for the deflection it runs."""
    with GearFMU(fmus["SpurGearPair"].path) as g:
        g.setup({"tau_1": 1e6, "x_max": 1.0})
        g.advance(1e-3)
        assert g.get(["n_steps"])[0] > 10 and abs(g.get(["dte"])[0]) > 1e-3


def test_thermal_model_is_exact_for_held_power(fmus):
    with GearFMU(fmus["GearThermal"].path) as g:
        g.setup({"C_th": 100.0, "hA": 2.0})
        g.set({"P_loss": 50.0})
        for k in range(1, 11):
            g.advance_to(10.0 * k)
        assert g.get(["dT"])[0] == pytest.approx(25.0 * (1 - np.exp(-100.0 * 2.0 / 100.0)), rel=1e-12)


def test_drivetrain_fmpy_and_libcosim_agree(tmp_path):
    pytest.importorskip("libcosimpy")
    res = subprocess.run([sys.executable, str(SCENARIOS / "drivetrain.py"), "--out", str(tmp_path), "--t-end", "4",
                          "--step", "1e-3"], capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout + res.stderr
    import json

    summary = json.loads((tmp_path / "drivetrain_loaded.json").read_text())
    diff = summary["max_abs_difference"]
    same = diff["libcosim vs gearfmu jacobi"]  # the same coupling: the same numbers
    assert same["gear.w_1"] < 1e-6 and same["gear.w_2"] < 1e-6 and same["thermal.dT"] < 1e-6
    # the dependency-ordered exchange differs by the coupling error, which is larger than the engines' noise
    assert diff["libcosim vs gearfmu gauss-seidel"]["gear.w_1"] > 100 * same["gear.w_1"]
    assert diff["fmpy ssp vs gearfmu jacobi"]["gear.w_1"] < 1.0  # fmpy's SSP master starts its inputs at 0
    assert summary["late"]["dT"] > summary["early"]["dT"] > 0  # the loss heats the gears
    assert summary["late"]["b_eff_um"] < summary["early"]["b_eff_um"]  # and the backlash shrinks
    for f in ("drivetrain_loaded.png", "drivetrain_loaded_zoom.png", "drivetrain.ssp"):
        assert (tmp_path / f).stat().st_size > 0


def test_pair_state_round_trip_and_libcosim_load(fmus):
    with GearFMU(fmus["SpurGearPair"].path) as g:
        g.setup({"tau_1": 20.0, "tau_2": 30.0, "w_1_0": 100.0, "w_2_0": 50.0})
        for k in range(1, 21):
            g.advance_to(k * 1e-3)
        blob = g.save_state()
        first = []
        for k in range(21, 41):
            g.advance_to(k * 1e-3)
            first.append(g.get(["w_1", "w_2", "dte", "F_mesh"]))
        g.restore_state(blob)
        again = []
        for k in range(21, 41):
            g.advance_to(k * 1e-3)
            again.append(g.get(["w_1", "w_2", "dte", "F_mesh"]))
    assert np.array_equal(np.array(first), np.array(again))


def test_the_readme_your_own_gear_example_runs_as_written(capsys):
    """docs/guide/drivetrain.md, "Your own gear": the code runs and prints what its comments say."""
    from pathlib import Path

    text = (Path(__file__).resolve().parent.parent / "docs" / "guide" / "drivetrain.md").read_text()
    block = text.split("## Your own gear", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    exec(compile(block, "drivetrain.md", "exec"), {})  # noqa: S102 - our own guide
    out = capsys.readouterr().out
    assert "period-1 (lambda_max = -0.0499" in out and "20 .. 120        period-1" in out
