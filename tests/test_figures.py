"""Figures carry their context; --format and --dpi; panel (d) at a fixed scale; tables."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.labels.single import panel
from gearfmu.plots import bifurcation_figure, context, lle_map_figure, panel_figure

QUICK = dict(transient=50, record=8, jobs=1, progress=False)


def test_bifurcation_figure_names_the_fixed_parameters_with_units_and_symbols():
    res = gearfmu.sweep("dT", np.linspace(20.0, 100.0, 4), {"xi": 0.08, "F_h": 0.07}, **QUICK)
    fig = bifurcation_figure(res)
    top, bottom = fig.axes
    title = top.get_title()
    assert "ΔT" in title and "s = 0.1" in title and "ξ = 0.08" in title and "$F_h$ = 0.07" in title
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


# ---------------------------------------------------------------------------- titles: every fixed parameter

EIGHT = {"s": 0.3, "xi": 0.07, "dT": 60.0, "F_m": 0.12, "F_h": 0.06, "b": 0.45, "omega_h": 1.1, "phi_h": 0.2,
         "s2": 0.01}


def _inside(fig, text):
    fig.canvas.draw()
    box = text.get_window_extent(fig.canvas.get_renderer())
    frame = fig.bbox
    return box.x0 >= frame.x0 - 0.5 and box.x1 <= frame.x1 + 0.5 and box.y1 <= frame.y1 + 0.5


def test_titles_with_eight_changed_parameters_fit_the_figure():
    from gearfmu.plots import time_history_figure

    res = gearfmu.simulate(EIGHT, t_end=20.0)
    fig = time_history_figure(res)
    assert _inside(fig, fig.axes[0].title) and "ΔT = 60 K" in fig.axes[0].get_title()
    sw = gearfmu.sweep("s", [0.2, 0.3], {k: v for k, v in EIGHT.items() if k != "s"}, **QUICK)
    fig = bifurcation_figure(sw)
    assert _inside(fig, fig.axes[0].title)
    title = fig.axes[0].get_title()
    assert r"$\omega_h$ = 1.1" in title and "omega_h" not in title.replace(r"\omega_h", "")
    res, motion = panel(EIGHT, transient=20, record=8, periods=4)
    fig = panel_figure(res, motion.points, motion)
    assert _inside(fig, fig._suptitle) and fig.axes[2].get_xlabel() == r"frequency / $\omega_h$"


def test_time_history_writes_the_backlash_value():
    from gearfmu.plots import time_history_figure

    res = gearfmu.simulate({"dT": 50.0}, t_end=10.0)
    labels = [t.get_text() for t in time_history_figure(res).axes[0].get_legend().get_texts()]
    assert labels == [f"±b' = ±{res.b_eff:.4g}"] and labels[0].startswith("±b' = ±0.399")
    res, motion = panel({"dT": 50.0}, transient=20, record=8, periods=4)
    labels = [t.get_text() for t in panel_figure(res, motion.points, motion).axes[0].get_legend().get_texts()]
    assert labels == [f"±b' = ±{res.b_eff:.4g}"]


def test_continuation_basins_census_titles_name_the_parameters():
    from gearfmu.analysis.attractors import basins, census
    from gearfmu.analysis.orbits.periodic import continuation
    from gearfmu.plots import basins_figure, census_figure, continuation_figure

    branch = continuation("s", 0.1, 0.12, {"dT": 60.0, "xi": 0.07})
    title = continuation_figure(branch).axes[0].get_title()
    assert "ΔT = 60 K" in title and "ξ = 0.07" in title and "s =" not in title
    b = basins({"s": 0.2, "dT": 60.0}, num=(3, 2), transient=20, record=8, jobs=1, progress=False)
    assert "ΔT = 60 K" in basins_figure(b).axes[0].get_title()
    c = census("s", [0.2, 0.3], {"dT": 60.0}, starts=2, **dict(QUICK, transient=20))
    title = census_figure(c).axes[0].get_title()
    assert "ΔT = 60 K" in title and "s =" not in title


def test_census_legend_gives_every_attractor_its_own_colour():
    from types import SimpleNamespace

    from gearfmu.analysis.attractors import Attractor
    from gearfmu.plots import census_figure, distinct_colors

    rows = [[Attractor(k, "periodic", 1, np.zeros((1, 2)), -0.05, "drive", 1 / 30) for k in range(30)]]
    sweep = SimpleNamespace(poincare_x=np.zeros((1, 30, 1)), starts=np.zeros((30, 2)), metadata={"parameters": {}})
    res = SimpleNamespace(values=np.array([0.5]), attractors=rows, labels=np.arange(30)[None, :], sweep=sweep,
                          param="s")
    handles = census_figure(res).axes[0].get_legend().legend_handles
    colours = [tuple(np.round(h.get_facecolor(), 6)) for h in handles]
    assert len(handles) == 30 and len(set(colours)) == 30  # P1 x 30: the same type, 30 colours
    assert len(set(distinct_colors(200))) == 200


def test_a_scenario_figure_shows_the_values_set_on_its_command_line(monkeypatch, tmp_path, scenario_module):
    common = scenario_module("common")

    titles = []
    monkeypatch.setattr(common, "save", lambda fig, path, dpi=100: titles.append(fig.axes[0].get_title()))
    args = common.resolve(common.parser("test").parse_args(
        ["--out", str(tmp_path), "--quick", "--num", "2", "--transient", "5", "--record", "8", "--starts", "1",
         "--jobs", "1", "--set", "module=0.004"]))
    common.sweep_scenario("t", "s", 0.1, 0.2, common.base_params(args, dT=50.0), args, None, "s", "Stiffness")
    assert titles and all("m = 4 mm" in t and "ΔT = 50 K" in t for t in titles)


def test_grid_values_are_the_values_a_user_types(tmp_path):
    from gearfmu.analysis.grids.sweep import rounded_grid

    assert rounded_grid(0, 1, 101)[67] == 0.67 and list(rounded_grid(0.6, 0.7, 11))[5:8] == [0.65, 0.66, 0.67]
    cmd = [sys.executable, "-m", "gearfmu", "sweep", "s", "0.6", "0.7", "--num", "11", "--transient", "5",
           "--record", "8", "--jobs", "1", "--out", str(tmp_path)]
    assert subprocess.run(cmd, capture_output=True, text=True, timeout=300).returncode == 0
    text = (tmp_path / "intervals.csv").read_text()
    assert "99999" not in text and "00000" not in text
    assert list(gearfmu.SweepResult.load(tmp_path / "sweep.npz").values)[5:8] == [0.65, 0.66, 0.67]


def test_drivetrain_names_the_run_it_draws(scenario_module):
    drivetrain = scenario_module("drivetrain")

    assert drivetrain.dotted_run({"gearfmu jacobi": 1, "libcosim": 2}) == ("libcosim", 2)
    assert drivetrain.dotted_run({"gearfmu jacobi": 1, "fmpy ssp": 3}) == ("gearfmu jacobi", 1)


def test_branch_segments_join_without_running_on():
    from gearfmu.plots import branch_segments

    st = np.array([True, True, False, False, False, True])
    assert branch_segments(st, True).tolist() == [True, True, True, False, False, True]
    assert branch_segments(st, False).tolist() == [False, False, True, True, True, True]
    assert branch_segments(np.array([False, True, True]), True).tolist() == [False, True, True]
    assert branch_segments(np.array([], dtype=bool), True).tolist() == []


def test_the_unstable_part_of_a_branch_is_dashed():
    """The Mathieu orbit x = 0 loses stability at the tongue's edge: stable solid before it, dashed after it."""
    from gearfmu.analysis.orbits.periodic import continuation
    from gearfmu.plots import continuation_figure

    br = continuation("s", 0.0, 0.4, {"b": 0.0, "dT": 0.0, "F_m": 0.0, "F_h": 0.0, "omega_h": 2.0},
                      guess=[0.0, 0.0])
    st = np.asarray(br.stable)
    first = int(np.argmin(st))
    assert st[:first].all() and not st[first:].any() and 0 < first < len(st) - 2  # one change of stability
    ax = continuation_figure(br).axes[0]
    lines = {ln.get_linestyle(): np.isfinite(np.asarray(ln.get_ydata(), dtype=float)) for ln in ax.lines
             if len(ln.get_xdata()) == len(st)}
    assert lines["-"].tolist() == [True] * (first + 1) + [False] * (len(st) - first - 1)
    assert lines["--"].tolist() == [False] * first + [True] * (len(st) - first)


def test_lle_map_scales_both_signs_alike_and_marks_the_threshold():
    """A barely positive cell is pale, not dark red; the threshold is drawn and the cells above it outlined."""
    from matplotlib.patches import Rectangle

    from gearfmu.analysis.grids.sweep import map2d
    from gearfmu.plots import lle_scale

    assert lle_scale(np.array([-0.05, 1e-4])) == (-0.05, 4e-3, 0.05)  # the bar reaches 2x the threshold
    assert lle_scale(np.array([-0.05, 0.03, np.nan])) == (-0.05, 0.03, 0.05)
    res = map2d("s", [0.53, 0.62, 0.71], "dT", [12.0, 38.0], {}, transient=300, record=64, jobs=1, progress=False,
                settle=False)
    fig = lle_map_figure(res)
    ax, bar = fig.axes[0], fig.axes[1]
    mesh = ax.collections[0]
    lo, hi, half = lle_scale(res.lambda_max)
    assert (mesh.norm.vmin, mesh.norm.vmax) == (-half, half) and float(mesh.norm(0.0)) == 0.5
    assert bar.get_ylim() == pytest.approx((lo, hi))
    assert any(np.allclose(ln.get_ydata(), 2e-3) for ln in bar.lines)  # the chaos threshold on the bar
    above = int(np.sum(np.nan_to_num(res.lambda_max, nan=-1) > 2e-3))
    assert above == 2 and len([p for p in ax.patches if isinstance(p, Rectangle)]) == above
