"""The registry of bifurcation kinds: the CLI's choices, the figures' colours and legends, boundary's refusals.

A kind registered here (a dummy condition, no defining system) is a choice of ``gearfmu boundary`` and draws with
its own colour and legend, with no other file edited; ``boundary`` refuses to follow it and says why. A kind
registered with a test function and a condition is located on branches and followed in two parameters.
"""

import matplotlib.colors
import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.orbits import kinds
from gearfmu.analysis.orbits.boundaries import Curve
from gearfmu.cli import build_parser, main
from gearfmu.plots import regimes_figure

DUMMY = kinds.Kind("dummy", "a dummy boundary", {"dummy test": "C7"})


@pytest.fixture()
def dummy(monkeypatch):
    monkeypatch.setitem(kinds.KINDS, DUMMY.name, DUMMY)
    return DUMMY


def _boundary_choices() -> list[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    kind = next(a for a in sub.choices["boundary"]._actions if a.dest == "kind")
    return list(kind.choices)


def test_the_built_in_kinds_and_their_order():
    assert _boundary_choices() == ["period-doubling", "fold", "grazing", "nonsmooth-fold", "growth", "neimark-sacker"]
    assert kinds.colour_of("grazing free") == "C2" and kinds.colour_of("no such test") == "k"
    assert kinds.colour_of("neimark-sacker") == "C6"  # followed in two parameters (tests/test_neimark_sacker.py)


def test_a_registered_kind_is_a_choice_of_the_cli_and_draws_with_its_own_colour_and_legend(dummy, capsys, tmp_path):
    assert _boundary_choices()[-1] == "dummy"
    m = 5
    curve = Curve("dummy", ("omega_h", "F_h"), np.linspace(1.0, 1.2, m), np.linspace(0.02, 0.04, m),
                  np.zeros((m, 1, 2)), np.full((m, 2), 0.5 + 0j), np.zeros((m, 2)), np.array(["drive"] * m), 1,
                  "dummy test", "")
    fig = regimes_figure([curve])
    (line,) = [ln for ln in fig.axes[0].get_lines() if ln.get_label() == "a dummy boundary, P1"]
    assert matplotlib.colors.to_rgba(line.get_color()) == matplotlib.colors.to_rgba("C7")
    assert "a dummy boundary, P1" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    rc = main(["boundary", "dummy", "omega_h", "1", "2", "F_h", "0", "0.1", "--start", "1.5,0.05", "--out",
               str(tmp_path / "b")])
    assert rc == 2 and "dummy: no defining system" in capsys.readouterr().err and not (tmp_path / "b").exists()
    with pytest.raises(ValueError, match="no defining system"):
        gearfmu.boundary("dummy", "omega_h", "F_h", (1.5, 0.05), bounds=((1.0, 2.0), (0.0, 0.1)))


def test_a_kind_may_not_claim_another_kinds_test():
    with pytest.raises(ValueError, match="the test 'fold' belongs to kind 'fold'"):
        kinds.register(kinds.Kind("second fold", "fold again", {"fold": "C5"}))
    assert "second fold" not in kinds.KINDS


def _largest_at(M):  # noqa: N803
    return float(np.max(np.abs(np.linalg.eigvals(M)))) - 0.9


#: A kind whose registry entry is all there is: its test function (located on every branch) and its condition
#: (followed in two parameters): the largest multiplier's modulus at 0.9.
AT = kinds.Kind("mu-0.9", "largest multiplier 0.9", {"mu-0.9": "C8"}, test=_largest_at, condition=_largest_at)


def test_a_kind_with_a_test_and_a_condition_is_located_and_followed_with_no_other_edit(monkeypatch):
    monkeypatch.setitem(kinds.KINDS, AT.name, AT)
    assert "mu-0.9" in _boundary_choices()
    br = gearfmu.continuation("s", 0.1, 0.8, {"dT": 50.0})
    found = [f for f in br.bifurcations if f.kind == "mu-0.9"]
    assert found and abs(float(np.max(np.abs(found[0].multipliers))) - 0.9) < 1e-8
    c = gearfmu.boundary("mu-0.9", "s", "dT", found[0], {}, bounds=((0.1, 0.8), (30.0, 80.0)),
                         options=gearfmu.ContinuationOptions(max_points=25, tol=1e-11))
    assert c.kind == "mu-0.9" and c.label == "largest multiplier 0.9, P1" and len(c) > 10
    np.testing.assert_allclose(np.max(np.abs(c.multipliers), axis=1), 0.9, atol=1e-8)
