"""The registry of bifurcation kinds: the CLI's choices, the figures' colours and legends, boundary's refusals.

A kind registered here (a dummy condition, no defining system) is a choice of ``gearfmu boundary`` and draws with
its own colour and legend, with no other file edited; ``boundary`` refuses to follow it and says why.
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
