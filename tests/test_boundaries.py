"""Regime boundaries: two-parameter curves against one-parameter continuations, special points, growth curves.

Every curve here is the real FMU's (SpurGearMesh through fmpy). A point on a curve must be where a
one-parameter continuation through it, in either parameter, locates the same bifurcation (to 1e-7).
"""

import json

import numpy as np
import pytest

import gearfmu
from gearfmu.analysis.orbits.boundaries import boundary, curve_from_special, load_curves, save_curves
from gearfmu.analysis.orbits.periodic import ContinuationOptions, OrbitError
from gearfmu.cli import main

P = {"s": 0.1, "dT": 50.0}
BOX = ((0.4, 2.5), (0.0, 0.25))
TIGHT = ContinuationOptions(tol=1e-12, locate_tol=1e-11, max_points=400)


@pytest.fixture(scope="module")
def seeds():
    """The bifurcations of the period-1 orbit along omega_h at F_h = 0.05 and along F_h at omega_h = 1."""
    along_w = gearfmu.continuation("omega_h", 0.4, 2.5, P, options=TIGHT)
    along_f = gearfmu.continuation("F_h", 0.02, 0.25, {**P, "omega_h": 1.0}, options=TIGHT, switch=True)
    return along_w, along_f


@pytest.fixture(scope="module")
def curves(seeds):
    along_w, along_f = seeds
    pd = next(f for f in along_f.bifurcations if f.kind == "period-doubling")
    fold = next(f for f in along_w.bifurcations if f.kind == "fold")
    graze = next(f for f in along_w.bifurcations if f.test == "grazing free" and f.value > 1.2)
    return {k: boundary(f.kind, "omega_h", "F_h", f, P, bounds=BOX) for k, f in
            (("period-doubling", pd), ("fold", fold), ("grazing", graze))}


def _located(param, value, other, kind, test, guess, period=1):
    """The bifurcation of ``kind`` that a one-parameter continuation in ``param`` through ``value`` locates."""
    h = 0.01 * (BOX[0][1] - BOX[0][0] if param == "omega_h" else BOX[1][1] - BOX[1][0])
    # the arclength counts the state too, which moves faster than the parameter near a fold
    opts = ContinuationOptions(tol=1e-12, locate_tol=1e-11, max_points=2000, step=h / 20, max_step=0.005)
    for a, b in ((value - h, value + h), (value + h, value - h)):
        try:
            br = gearfmu.continuation(param, a, b, {**P, **other}, period=period, guess=guess, options=opts)
        except OrbitError:
            continue
        hits = [f.value for f in br.bifurcations if f.kind == kind and (test is None or f.test == test)]
        if hits:
            return min(hits, key=lambda v: abs(v - value))
    raise AssertionError(f"no {kind} found along {param} near {value}")


@pytest.mark.parametrize("kind", ["period-doubling", "fold", "grazing"])
def test_points_on_a_curve_agree_with_one_parameter_continuations_in_either_parameter(curves, kind):
    c = curves[kind]
    assert len(c) > 30
    test = c.test if kind == "grazing" else None
    t = np.gradient(np.column_stack([c.p1 / 2.1, c.p2 / 0.25]), axis=0)
    slope = np.abs(t[:, 0]) / np.maximum(np.linalg.norm(t, axis=1), 1e-300)
    # points away from the ends and from turning points, where either continuation crosses the curve cleanly
    ok = [i for i in range(5, len(c) - 5) if 0.2 < slope[i] < 0.98]
    for i in [ok[len(ok) // 4], ok[len(ok) // 2], ok[3 * len(ok) // 4]]:
        z = c.points[i, 0]
        w = _located("omega_h", c.p1[i], {"F_h": float(c.p2[i])}, kind, test, z)
        f = _located("F_h", c.p2[i], {"omega_h": float(c.p1[i])}, kind, test, z)
        assert abs(w - c.p1[i]) < 1e-7, (kind, i, w, c.p1[i])
        assert abs(f - c.p2[i]) < 1e-7, (kind, i, f, c.p2[i])


def test_a_period_doubling_curve_has_its_multiplier_at_minus_one_all_along(curves):
    c = curves["period-doubling"]
    mu = c.multipliers
    assert np.max(np.min(np.abs(mu + 1.0), axis=1)) < 1e-8
    # trace J = -2 xi: mu1 mu2 = exp(-2 xi T) at every point
    T = 2 * np.pi / c.p1
    assert np.allclose(np.prod(mu, axis=1).real, np.exp(-2 * 0.05 * T), rtol=1e-8)
    assert all(s.startswith("left the box") for s in c.stopped)


def test_a_grazing_curve_keeps_the_orbits_minimum_on_the_drive_flank_surface(curves):
    c = curves["grazing"]
    assert c.test == "grazing free" and c.flank == "drive"
    assert set(c.impacts) == {"drive"}
    with gearfmu.GearFMU(gearfmu.fmu_path("SpurGearMesh")) as g:
        g.setup(g.model.resolve(P))
        b = float(g.get(["b_eff"])[0])
    assert np.max(np.abs(c.extremes[:, 0] - b)) < 1e-9
    # the grazing laws, measured at its start along the branch's parameter (omega_h)
    assert c.scaling is not None and c.scaling.param == "omega_h"
    assert abs(c.scaling.multiplier_exponent - 0.5) < 0.02 and abs(c.scaling.state_exponent - 1.5) < 0.02


def test_the_fold_curve_has_a_cusp_and_meets_the_back_flank_grazing_where_that_curve_starts(curves):
    c = curves["fold"]
    kinds = [s.kind for s in c.special]
    assert "cusp" in kinds
    graze = next(s for s in c.special if s.kind == "grazing")
    assert graze.test == "grazing back"
    other = curve_from_special(graze, "grazing", "omega_h", "F_h", P, bounds=BOX)
    assert other.test == "grazing back" and other.flank == "back"
    d = np.min(np.hypot(other.p1 - graze.p1, other.p2 - graze.p2))
    assert d < 1e-6
    assert any(s.kind == "fold" and abs(s.p1 - graze.p1) < 1e-4 for s in other.special)


def test_the_period_doubling_curve_of_the_period_2_orbit(seeds):
    _, along_f = seeds
    p2 = next(f for n, f in along_f.all_bifurcations() if n == 2 and f.kind == "period-doubling")
    assert p2.period == 2
    c = boundary("period-doubling", "omega_h", "F_h", p2, P, bounds=BOX, period=2,
                 options=ContinuationOptions(max_points=150, tol=1e-11))
    assert c.period == 2 and c.points.shape[1] == 2 and len(c) > 10
    i = len(c) // 2
    assert np.max(np.min(np.abs(c.multipliers[i] + 1.0))) < 1e-8
    f = _located("F_h", c.p2[i], {"omega_h": float(c.p1[i])}, "period-doubling", None, c.points[i, 0], period=2)
    assert abs(f - c.p2[i]) < 1e-7


def test_growth_curves_are_the_damped_mathieu_tongues():
    # the linear system's subharmonic tongue starts near s = 4 xi at omega_h = 2 (xi = 0.05)
    c = boundary("growth", "omega_h", "s", (2.0, 0.3), {"dT": 50.0}, bounds=((1.5, 2.5), (0.0, 0.6)),
                 tongue="subharmonic")
    tip = next(sp for sp in c.special if sp.kind == "turning" and sp.test == "s")  # the tongue's lowest point
    assert abs(tip.p2 - 4 * 0.05) < 0.002 and abs(tip.p1 - 2.0) < 0.01
    assert c.p2.min() > tip.p2 - 1e-9
    assert np.max(np.min(np.abs(c.multipliers + 1.0), axis=1)) < 1e-8
    # the harmonic tongue does not depend on the clearance: a line of constant s across dT
    h = boundary("growth", "dT", "s", (200.0, 0.74), {}, bounds=((20.0, 240.0), (0.0, 0.9)))
    assert np.ptp(h.p2) < 1e-9 and h.p1.min() == 20.0 and h.p1.max() == 240.0
    assert h.label.startswith("unbounded growth")


def test_curves_round_trip_through_their_files(curves, tmp_path):
    save_curves(list(curves.values()), tmp_path)
    back = load_curves(tmp_path)
    for a, b in zip(curves.values(), back, strict=True):
        assert (a.kind, a.test, a.period, a.names) == (b.kind, b.test, b.period, b.names)
        assert np.array_equal(a.p1, b.p1) and np.array_equal(a.multipliers, b.multipliers)
        assert [s.kind for s in a.special] == [s.kind for s in b.special]
        assert (a.scaling is None) == (b.scaling is None)
        if a.scaling is not None:
            assert b.scaling.state_exponent == a.scaling.state_exponent
    assert (tmp_path / "curves.csv").read_text().count("\n") > sum(len(c) for c in curves.values())


@pytest.mark.parametrize("kwargs, message", [
    ({"kind": "hopf"}, "unknown kind"),
    ({"kind": "nonsmooth-fold"}, "codimension-two"),
    ({"grazing": "sideways"}, "unknown grazing"),
    ({"bounds": ((1.0, 0.5), (0.0, 0.25))}, "lo < hi"),
    ({"p2": "omega_h"}, "two different"),
])
def test_bad_requests_are_refused_with_the_reason(kwargs, message):
    args = {"kind": "grazing", "p1": "omega_h", "p2": "F_h", "start": (1.0, 0.1), "bounds": BOX, **kwargs}
    with pytest.raises(ValueError, match=message):
        boundary(args.pop("kind"), args.pop("p1"), args.pop("p2"), args.pop("start"), P, **args)


def test_a_guess_far_from_any_such_bifurcation_says_what_was_tried():
    with pytest.raises(OrbitError, match="tried continuations"):
        boundary("period-doubling", "omega_h", "F_h", (2.3, 0.02), P, bounds=((2.2, 2.5), (0.0, 0.04)))


def test_the_cli_follows_a_curve_from_a_saved_branch(tmp_path, capsys):
    assert main(["continue", "F_h", "0.05", "0.25", "--set", "s=0.1", "--set", "dT=50", "--out",
                 str(tmp_path / "c")]) == 0
    capsys.readouterr()
    assert main(["boundary", "period-doubling", "omega_h", "0.4", "2.5", "F_h", "0", "0.25", "--set", "s=0.1",
                 "--set", "dT=50", "--from-branch", str(tmp_path / "c" / "branch.npz"), "--out", str(tmp_path / "b"),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    c = out["curves"][0]
    assert c["kind"] == "period-doubling" and len(c["p1"]) > 30
    assert all(s.startswith("left the box") for s in c["stopped"])
    assert (tmp_path / "b" / "boundary.png").stat().st_size > 10_000
    assert (tmp_path / "b" / "curves.npz").exists() and (tmp_path / "b" / "curves.csv").exists()


def test_the_cli_refuses_a_branch_without_that_bifurcation(tmp_path, capsys):
    assert main(["continue", "F_h", "0.05", "0.25", "--set", "s=0.1", "--set", "dT=50", "--out",
                 str(tmp_path / "c")]) == 0
    capsys.readouterr()
    rc = main(["boundary", "grazing", "omega_h", "0.4", "2.5", "F_h", "0", "0.25", "--set", "s=0.1", "--set",
               "dT=50", "--from-branch", str(tmp_path / "c" / "branch.npz"), "--out", str(tmp_path / "b")])
    err = capsys.readouterr().err
    assert rc == 2 and "no grazing" in err and "period-doubling" in err
    assert not (tmp_path / "b").exists()
