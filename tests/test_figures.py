"""Issue 12, item 12: figures carry their context; --format and --dpi; panel (d) at a fixed scale; tables."""

from __future__ import annotations

import subprocess
import sys

import numpy as np

import gearfmu
from gearfmu.analysis import panel
from gearfmu.plots import bifurcation_figure, context, lle_map_figure, panel_figure

QUICK = dict(transient=50, record=8, jobs=1, progress=False)


def test_bifurcation_figure_names_the_fixed_parameters_with_units_and_symbols():
    res = gearfmu.sweep("dT", np.linspace(20.0, 100.0, 4), {"xi": 0.08, "F_h": 0.07}, **QUICK)
    fig = bifurcation_figure(res)
    top, bottom = fig.axes
    title = top.get_title()
    assert "ΔT" in title and "s = 0.1" in title and "ξ = 0.08" in title and "F_h = 0.07" in title
    assert "ΔT =" not in title  # the swept parameter is not a fixed one
    assert bottom.get_xlabel() == "ΔT (K)" and "λ" in bottom.get_ylabel()


def test_context_shows_key_and_changed_parameters():
    text = context({"s": 0.2, "xi": 0.05, "dT": 50.0, "b": 0.4, "F_m": 0.1, "x0": 0.3})
    assert text == "s = 0.2, ξ = 0.05, ΔT = 50 K, b = 0.4"  # F_m is at its start value; x0 is a state
    assert context({"s": 0.2, "dT": 50.0}, exclude=["s"]) == "ΔT = 50 K"


def test_map_figure_labels_both_axes():
    res = gearfmu.map2d("dT", [20.0, 80.0], "s", [0.1, 0.3], **QUICK)
    ax = lle_map_figure(res).axes[0]
    assert ax.get_xlabel() == "ΔT (K)" and ax.get_ylabel() == "s" and "ξ = 0.05" in ax.get_title()


def test_periodic_section_is_drawn_at_a_fixed_scale():
    """A period-1 orbit's section points coincide to ~1e-10: panel (d) must not autoscale onto that noise."""
    res, motion = panel({"s": 0.1, "dT": 50.0}, transient=500, record=32, periods=10)
    assert motion.motion == "periodic" and motion.period == 1
    assert np.ptp(motion.points[:, 0]) < 1e-6
    d = panel_figure(res, motion.points, motion).axes[3]
    width = np.diff(d.get_xlim())[0]
    assert width >= 0.1 * np.ptp(res.x) * 0.99
    lo, hi = d.get_xlim()
    assert lo < motion.points[0, 0] < hi


def test_intervals_print_as_a_table():
    res = gearfmu.sweep("s", np.linspace(0.1, 0.3, 3), **QUICK)
    lines = str(res.intervals()).splitlines()
    assert lines[0].split() == ["s", "from", "to", "motion"]
    assert lines[1].split()[1] == ".." and lines[1].split()[-1].startswith("period")
    assert res.intervals()[0].start == 0.1  # still a list of Interval


def test_cli_format_and_dpi(tmp_path):
    cmd = [sys.executable, "-m", "gearfmu", "sweep", "s", "0.1", "0.3", "--num", "3", "--transient", "20",
           "--record", "4", "--jobs", "1", "--format", "svg", "--dpi", "50", "--out", str(tmp_path / "s")]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "s" / "bifurcation.svg").read_text().lstrip().startswith("<?xml")
    assert not (tmp_path / "s" / "bifurcation.png").exists()
    res = subprocess.run([sys.executable, "-m", "gearfmu", "simulate", "--periods", "2", "--transient", "2",
                          "--format", "pdf", "--out", str(tmp_path / "p")], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "p" / "time_history.pdf").read_bytes()[:4] == b"%PDF"
    assert res.stdout.strip().endswith("time_history.pdf")
