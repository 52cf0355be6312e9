"""Contact facts (gearfmu.analysis.runs.contact): analytic traces, the FMU's orbit against the scipy reference, CLI."""

import json
import math

import numpy as np
import pytest

from gearfmu.analysis.labels.single import classify
from gearfmu.analysis.orbits.periodic import periodic_orbit
from gearfmu.analysis.runs.contact import contact_facts
from gearfmu.cli import main
from gearfmu.reference import effective_half_backlash, reference_orbit

RATTLE = {"s": 0.1, "dT": 50.0, "omega_h": 1.3, "F_h": 0.05}  # loses drive-flank contact once per period
HELD = {**RATTLE, "F_h": 0.03}  # permanent drive-flank contact


@pytest.mark.parametrize("sign", [1, -1])
def test_a_cosine_trace_has_its_exact_facts(sign):
    """x = ±(0.25 + 0.7 cos t) at b' = 0.5: contact while cos t > 0.25/0.7, one impact a period at 0.7 sin(...)."""
    t = np.linspace(0, 20 * np.pi, 2561)
    x, v = sign * (0.25 + 0.7 * np.cos(t)), sign * (-0.7 * np.sin(t))
    c = contact_facts(t, x, v, 0.5, 2 * np.pi)
    flank, other = ("drive", "back") if sign > 0 else ("back", "drive")
    share = math.acos(0.25 / 0.7) / math.pi
    assert c.flanks == flank and c.loses_contact and c.rattles and c.periods == pytest.approx(10)
    assert getattr(c, f"{flank}_time") == pytest.approx(share, abs=1e-9)
    assert c.out_of_contact == pytest.approx(1 - share, abs=1e-9) and getattr(c, f"{other}_time") == 0
    assert c.impacts == {flank: 1.0, other: 0.0}
    assert c.impact_velocity[flank] == pytest.approx(0.7 * math.sin(math.acos(0.25 / 0.7)), abs=1e-6)
    assert math.isnan(c.impact_velocity[other])


def test_contact_facts_refuse_a_bad_trace():
    with pytest.raises(ValueError, match="two samples"):
        contact_facts(np.array([0.0]), np.array([0.0]), np.array([0.0]), 0.5, 1.0)
    with pytest.raises(ValueError, match="b' = -1"):
        contact_facts(np.arange(3.0), np.zeros(3), np.zeros(3), -1.0, 1.0)


def test_the_orbit_that_loses_contact_says_so_as_the_reference_does():
    o = periodic_orbit(RATTLE)
    assert o.extremes[0] < o.clearance and o.impacts == "drive"  # touches only the drive flank, but not always
    c = o.contact
    assert c.loses_contact and c.rattles and c.flanks == "drive" and c.impacts == {"drive": 1.0, "back": 0.0}
    p = dict(o.params)  # every parameter, the initial state at the fixed point
    T = 2 * math.pi / RATTLE["omega_h"]
    t = np.linspace(0, T, 20001)
    xv = reference_orbit(p, t, max_step=T / 200)
    ref = contact_facts(t, xv[:, 0], xv[:, 1], effective_half_backlash(p), T)
    assert abs(o.clearance - effective_half_backlash(p)) < 1e-12
    assert c.out_of_contact == pytest.approx(ref.out_of_contact, abs=1e-6)
    assert c.impact_velocity["drive"] == pytest.approx(ref.impact_velocity["drive"], abs=1e-6)


def test_an_orbit_in_permanent_contact_does_not_rattle():
    c = periodic_orbit(HELD).contact
    assert not c.loses_contact and not c.rattles and c.flanks == "drive" and c.out_of_contact == 0
    assert c.drive_time == 1.0 and c.impacts == {"drive": 0.0, "back": 0.0}


def test_classify_carries_the_contact_facts():
    m = classify(RATTLE, transient=200, record=16)
    assert m.contact.rattles and m.contact.flanks == "drive" and m.as_dict()["contact_facts"]["rattles"] is True
    assert "loses contact" in str(m)


def test_cli_orbit_classify_and_simulate_report_contact(tmp_path, capsys):
    args = [a for k, v in RATTLE.items() for a in ("--set", f"{k}={v}")]
    assert main(["orbit", *args]) == 0
    text = capsys.readouterr().out
    assert "flanks touched: drive" in text and "impacts: drive 1/period (|v| up to 0.07622)" in text
    assert "loses contact 17.7 % of the time" in text  # the guide quotes this line
    assert main(["orbit", *args, "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["contact_facts"]["loses_contact"] is True
    assert main(["classify", *args, "--transient", "200", "--record", "16", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["contact_facts"]["flanks"] == "drive"
    assert main(["simulate", *args, "--out", str(tmp_path / "sim")]) == 0
    assert "loses contact" in capsys.readouterr().out
