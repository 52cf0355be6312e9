"""The engineer's gear file: units at every entry point, backlash from tolerances, the CLI's --gear."""

from __future__ import annotations

import json
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gearfmu
from gearfmu.gear import TEMPLATE, UnitError, backlash_range, load_gear, parse, read_gear
from gearfmu.gear.file import QUANTITIES
from gearfmu.stiffness import GearPair, gear_parameters, undercut_limit

DATA = Path(__file__).parent / "data" / "gears"
ENGINEER = DATA / "engineer.toml"  # m 4 mm, z 23/67, 40 mm, 20 deg, steel, I 0.0022 / 0.159 kg m2, 900 N m at 300 rpm


def cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "gearfmu", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


def engineer_data() -> dict:
    import tomllib

    return tomllib.loads(ENGINEER.read_text())


def to_toml(data: dict) -> str:
    """The gear file of ``data`` (tables of strings, numbers and lists: their JSON is TOML)."""
    lines = []
    for name, table in data.items():
        lines.append(f"[{name}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def test_the_template_is_the_test_gear_and_reads_back():
    assert ENGINEER.read_text() == TEMPLATE
    g = load_gear(ENGINEER)
    assert (g.pinion.teeth, g.wheel.teeth, g.module, g.pinion.face_width) == (23, 67, 0.004, 0.04)
    assert math.isclose(g.pressure_angle, math.radians(20), rel_tol=1e-15)
    assert g.inertia_of("pinion") == (0.0022, "given") and g.inertia_of("wheel") == (0.159, "given")
    assert math.isclose(g.speed, 300 * 2 * math.pi / 60, rel_tol=1e-15) and g.torque == 900.0 and g.dT == 40.0


def test_params_are_those_of_gear_parameters():
    """The gear file's path gives the API path through gear_parameters exactly (input torque -> wheel torque)."""
    g = load_gear(ENGINEER)
    pair = GearPair(module=0.004, z1=23, z2=67, alpha=g.pressure_angle, face_width=0.04)
    e_a, _ = g.transmission_error()
    gp = gear_parameters(pair, 0.0022, 0.159, 300 * 2 * math.pi / 60, 900 * 67 / 23, g.thermal_scale, e_a,
                         backlash=g.backlash.nominal, xi=0.05, gamma=1.2e-5)
    assert g.params(speed="300 rpm", dT="40 K") == {**gp.params, "dT": 40.0}
    assert g.params(speed=300 * 2 * math.pi / 60, dT=40.0) == g.params(speed="300 rpm", dT="40 K")


def test_classify_with_a_gear_gives_the_api_motion():
    g = load_gear(ENGINEER)
    api = gearfmu.classify(g.params(speed="300 rpm", dT="40 K"))
    out = cli("classify", "--gear", str(ENGINEER), "--set", "speed=300 rpm", "--set", "dT=40 K", "--json")
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert (got["motion"], got["period"]) == (api.motion, api.period)
    assert got["lambda_max"] == pytest.approx(api.lambda_max, abs=1e-12)


def test_map_over_speed_and_temperature_has_no_invalid_cell(tmp_path):
    """10-3000 rpm x 0-80 K on the engineer's gear: every cell runs with the default integrator; files in rpm, K."""
    out = cli("map", "speed", "10rpm", "3000rpm", "--num", "20", "dT", "0K", "80K", "--num", "9", "--gear",
              str(ENGINEER), "--out", str(tmp_path / "m"))
    assert out.returncode == 0, out.stderr
    res = gearfmu.load(tmp_path / "m")
    assert res.motion.shape == (9, 20) and not np.any(res.motion == "invalid")
    x = np.loadtxt(tmp_path / "m" / "axes_x.csv", delimiter=",", skiprows=1)
    header = (tmp_path / "m" / "axes_x.csv").read_text().splitlines()[0]
    assert header == "speed_rpm,omega_h"
    assert x[0, 0] == pytest.approx(10.0, rel=1e-12) and x[-1, 0] == pytest.approx(3000.0, rel=1e-12)
    np.testing.assert_allclose(x[:, 1], res.xvalues, rtol=1e-15)
    assert (tmp_path / "m" / "axes_y.csv").read_text().splitlines()[0] == "dT_K,dT"
    meta = json.loads((tmp_path / "m" / "gear.json").read_text())
    assert [a["unit"] for a in meta["axes"]] == ["rpm", "K"]
    assert (tmp_path / "m" / "lle_map.png").stat().st_size > 0


def test_sweep_in_rpm(tmp_path):
    out = cli("sweep", "speed", "50rpm", "3000rpm", "--num", "4", "--gear", str(ENGINEER), "--transient", "50",
              "--record", "16", "--no-settle", "--out", str(tmp_path / "s"))
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "s" / "axes.csv").read_text().splitlines()[0] == "speed_rpm,omega_h"


def test_gear_init_and_show(tmp_path):
    path = tmp_path / "g.toml"
    assert cli("gear", "init", str(path)).returncode == 0
    again = cli("gear", "init", str(path))
    assert again.returncode == 2 and "exists" in again.stderr and "Traceback" not in again.stderr
    shown = cli("gear", "show", str(path), "--json")
    assert shown.returncode == 0, shown.stderr
    d = json.loads(shown.stdout)
    for key in ("k_m", "stiffness_harmonics", "contact_ratio", "natural_frequency", "mesh_frequency",
                "static_deflection", "b_prime", "parameters", "backlash_normal"):
        assert key in d and "unit" in d[key] and d[key]["from"]
    assert d["mesh_frequency"]["value"] == pytest.approx(23 * 300 / 60)
    assert d["parameters"]["value"]["dT"] == 40.0
    text = cli("gear", "show", str(path)).stdout
    assert "rpm" in text and "N*m" in text and "um" in text


# -- one wrong-unit case per field: one line naming the field and the likely unit, no traceback ----------------
WRONG = [
    (("pinion", "module"), 4, "module = 4 m: did you mean '4 mm'?"),
    (("pinion", "face_width"), 40, "face_width = 40 m: did you mean '40 mm'?"),
    (("wheel", "face_width"), "40 kg", "wheel.face_width"),
    (("pinion", "pressure_angle"), 20, "did you mean '20 deg'?"),
    (("pinion", "teeth"), -23, "pinion.teeth = -23"),
    (("pinion", "teeth"), 12, "z1 = 12 is below the undercut limit"),
    (("pinion", "inertia"), "0.0022 kg", "pinion.inertia"),
    (("pinion", "bore"), 30, "bore = 30 m: did you mean '30 mm'?"),
    (("pinion", "material"), "wood", "pinion.material = 'wood'"),
    (("pinion", "profile_shift"), "0.2 mm", "pinion.profile_shift"),
    (("mesh", "thermal_scale"), 10, "thermal_scale = 10 m: did you mean '10 um'?"),
    (("mesh", "damping"), -0.05, "mesh.damping"),
    (("operating", "speed"), "300 N*m", "operating.speed"),
    (("operating", "torque"), "900 rpm", "operating.torque"),
    (("operating", "dT"), "40 degC", "absolute temperature"),
    (("operating", "dT"), "nan K", "not finite"),
    (("operating", "speed_of"), "shaft", "operating.speed_of"),
    (("tolerances", "grade"), 14, "tolerances.grade = 14"),
    (("tolerances", "pinion_thickness"), [-50, -80], "did you mean '-50 um'?"),
    (("tolerances", "centre_distance"), ["-20 um", "20 um"], "upper allowance is below the lower"),
]


@pytest.mark.parametrize(("where", "value", "message"), WRONG, ids=[f"{w[0]}.{w[1]}={v}" for w, v, _ in WRONG])
def test_a_wrong_unit_is_one_line_naming_the_field(tmp_path, where, value, message):
    data = engineer_data()
    data[where[0]][where[1]] = value
    with pytest.raises(UnitError, match=message.replace("(", r"\(").replace("?", r"\?").replace("*", r"\*")):
        read_gear(data)
    path = tmp_path / "g.toml"
    path.write_text(to_toml(data))
    out = cli("gear", "show", str(path))
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and message.split(":")[0].split(" =")[0] in out.stderr


def test_every_quantity_refuses_a_wrong_dimension():
    for name, (kind, unit, _) in QUANTITIES.items():
        with pytest.raises(UnitError, match=name):
            parse(name, "3 kg*s", kind)
        assert parse(name, f"1 {unit}", kind) > 0


def test_gear_pair_refuses_unit_slips_and_nonsense():
    with pytest.raises(ValueError, match="module = 4 m: did you mean '4 mm'"):
        GearPair(module=4, face_width=0.04)
    with pytest.raises(ValueError, match="face_width = 40 m"):
        GearPair(module=0.004, face_width=40)
    with pytest.raises(ValueError, match="did you mean '20 deg'"):
        GearPair(alpha=20)
    with pytest.raises(ValueError, match="z1 = -23"):
        GearPair(z1=-23)
    with pytest.raises(ValueError, match="nu = nan"):
        GearPair(nu=float("nan"))


def test_profile_shift_moves_the_undercut_limit_and_the_working_geometry():
    assert undercut_limit(math.radians(20)) == pytest.approx(17.097, abs=1e-3)
    GearPair(z1=14, x1=0.2, z2=40)  # 14 teeth with x = 0.2 are free of undercut (limit 13.7)
    g = GearPair(x1=0.3, x2=-0.1)
    inv = math.tan(g.working_pressure_angle) - g.working_pressure_angle
    assert inv == pytest.approx(math.tan(g.alpha) - g.alpha + 2 * math.tan(g.alpha) * 0.2 / 60, rel=1e-13)
    assert g.centre_distance > 0.15  # a positive shift sum spreads the centres
    assert GearPair().centre_distance == pytest.approx(0.15, rel=1e-15)
    assert GearPair().working_pressure_angle == GearPair().alpha


def test_backlash_from_tolerances():
    pair = GearPair(module=0.004, z1=23, z2=67, face_width=0.04)
    b = backlash_range(pair, (-50e-6, -80e-6), (-60e-6, -100e-6), (20e-6, -20e-6))
    ca, sa = math.cos(pair.alpha), math.sin(pair.alpha)
    assert b.normal[0] == pytest.approx(110e-6 * ca - 40e-6 * sa, rel=1e-14)
    assert b.normal[2] == pytest.approx(180e-6 * ca + 40e-6 * sa, rel=1e-14)
    assert b.normal[1] == pytest.approx((b.normal[0] + b.normal[2]) / 2, rel=1e-14)
    assert b.circumferential[1] == pytest.approx(b.normal[1] / ca, rel=1e-14)
    with pytest.raises(ValueError, match="interfere"):
        backlash_range(pair, (10e-6, 0.0), (0.0, -5e-6), (0.0, -30e-6))


def test_a_longer_centre_distance_opens_the_backlash():
    data = engineer_data()
    data["mesh"]["centre_distance"] = "180.01 mm"
    shifted, nominal = read_gear(data).backlash, load_gear(ENGINEER).backlash
    gain = 2 * 10e-6 * math.sin(math.radians(20))
    assert shifted.normal == pytest.approx(tuple(j + gain for j in nominal.normal), rel=1e-9)


def test_the_file_s_tolerances_are_distributions():
    g = load_gear(ENGINEER)
    d = g.distributions()
    lo, _, hi = g.backlash.normal
    k = g.parameters().factors["backlash"][1]
    assert d["b"].support() == pytest.approx((lo * k, hi * k), rel=1e-9)
    assert d["F_h"].support()[0] == pytest.approx(0.0, abs=1e-9)


def test_probability_takes_units_with_a_gear(tmp_path):
    out = cli("probability", "rattle", "--gear", str(ENGINEER), "--uncertain", "dT=uniform:0K:80K", "--n", "8",
              "--method", "sample", "--transient", "20", "--record", "16", "--no-settle", "--json",
              "--out", str(tmp_path / "p"))
    assert out.returncode == 0, out.stderr
    assert 0.0 <= json.loads(out.stdout)["estimate"] <= 1.0


def test_disc_inertia_from_material_and_face_width():
    data = engineer_data()
    del data["pinion"]["inertia"]
    data["pinion"]["bore"] = "30 mm"
    g = read_gear(data)
    i, source = g.inertia_of("pinion")
    r, rb = 0.004 * 23 / 2, 0.015
    assert i == pytest.approx(7850 * math.pi * 0.04 * (r**4 - rb**4) / 2, rel=1e-14) and "hollow steel" in source


def test_output_torque_and_wheel_speed():
    data = engineer_data()
    data["operating"].update(torque="2621.7391304347825 N*m", torque_on="wheel", speed=f"{300 * 23 / 67!r} rpm",
                             speed_of="wheel")
    a, b = read_gear(data).params(), load_gear(ENGINEER).params()
    assert a["F_m"] == pytest.approx(b["F_m"], rel=1e-13) and a["omega_h"] == pytest.approx(b["omega_h"], rel=1e-13)


@pytest.mark.skipif(shutil.which("gearfmu") is None, reason="the console script is not installed")
def test_console_script_has_the_gear_command():
    assert subprocess.run(["gearfmu", "gear", "--help"], capture_output=True, text=True).returncode == 0
