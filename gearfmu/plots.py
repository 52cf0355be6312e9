"""Matplotlib figures in the paper's layouts. Functions take results and return figures."""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import matplotlib

matplotlib.use("Agg")  # figures are written to files; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .analysis.attractors import Basins, Census
from .analysis.grids.sweep import MapResult, SweepResult  # noqa: E402
from .analysis.labels.motion import Motion, motion_label, spectrum  # noqa: E402
from .analysis.orbits.boundaries import Curve
from .analysis.orbits.kinds import colour_of
from .analysis.orbits.periodic import Branch
from .analysis.orbits.regimes import Regimes, map_labels
from .analysis.probability.estimate import Probability
from .analysis.probability.maps import ProbabilityMap
from .analysis.runs.simulation import Result  # noqa: E402
from .analysis.settings import DEFAULT_CHAOS_MARGIN  # noqa: E402
from .fmi.fmu import load_model
from .fmi.model import SYMBOLS, Model  # noqa: E402

__all__ = ["basins_figure", "bifurcation_figure", "branch_segments", "census_figure", "context", "continuation_figure",
           "distinct_colors", "lle_map_figure", "lle_scale", "panel_figure", "probability_figure",
           "probability_map_axes", "probability_map_figure",
           "regimes_axes", "regimes_figure", "set_title",
           "time_history_figure", "wrap_title"]


def time_history_figure(res: Result) -> Figure:
    """Time history x(t) with the contact state and the effective backlash band.

    Parameters
    ----------
    res : Result
        A run from :func:`gearfmu.simulate`.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    fig, (ax, axc) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, height_ratios=[3, 1])
    ax.plot(res.t, res.x, lw=0.9, color="C0")
    _backlash_band(ax, res.b_eff, lw=0.8, fontsize=8)
    ax.set_ylabel("x (dimensionless)")
    set_title(ax, "Time history", _key_text(res))
    axc.step(res.t, res.contact, where="post", lw=0.8, color="C3")
    axc.set_yticks([-1, 0, 1], ["back", "free", "drive"])
    axc.set_xlabel("t (dimensionless)")
    fig.tight_layout()
    return fig


def _backlash_band(ax: Axes, b_eff: float, lw: float, fontsize: float) -> None:
    """Dashed lines at ±b', labelled with its value (nothing for a model without a clearance)."""
    if not np.isfinite(b_eff):
        return
    for sign in (1, -1):
        ax.axhline(sign * b_eff, color="0.5", lw=lw, ls="--", label=f"±b' = ±{b_eff:.4g}" if sign > 0 else None)
    ax.legend(fontsize=fontsize, loc="best")


def _key_text(res: Result) -> str:
    """``"s = 0.1, ξ = 0.05, ΔT = 50 K"``: the key and the changed parameters of the run's model."""
    return context(res.params)


def context(params: Mapping[str, float], exclude: Iterable[str] = (), model: Model | None = None) -> str:
    """Return the fixed parameters of a figure as its title shows them: ``"s = 0.1, ξ = 0.05, ΔT = 50 K"``.

    The model's key parameters (role ``key``) and every parameter whose value differs from its start value,
    with the paper's symbols, in their display units (``m = 4 mm``, ``α = 20 deg``); ``exclude`` (the swept or
    mapped names) left out, and so is what only chose the work done (the tangents a worker asked for).

    Parameters
    ----------
    params : mapping
        The parameter values.
    exclude : iterable of str
        Names left out (the swept or mapped ones).
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).

    Returns
    -------
    str
        The parameter line.
    """
    m = model if model is not None else load_model()
    skip = set(exclude) | set(m.roles.initial_state) | ({m.roles.tangents} if m.roles.tangents else set())
    starts = m.start_values()
    names = [k for k in m.roles.key if k in params]
    names += sorted(k for k, v in params.items() if k in starts and k not in names and v != starts[k])
    parts = []
    for k in names:
        if k in skip:
            continue
        value, unit = m.displayed(k, params[k])
        parts.append(f"{SYMBOLS.get(k, k)} = {value:.6g}{f' {unit}' if unit else ''}")
    return ", ".join(parts)


def wrap_title(fig: Figure, parts: Iterable[str], fontsize: float) -> str:
    """Join title parts (a heading, then ``"name = value"`` items) into lines that fit the figure's width.

    Lines break between parts, never inside one; the first part (the heading) starts its own line.

    Parameters
    ----------
    fig : Figure
        The figure whose width counts.
    parts : iterable of str
        The heading, then the items.
    fontsize : float
        The title's font size (points).

    Returns
    -------
    str
        The title, with line breaks.
    """
    parts = [p for p in parts if p]
    width = max(20, int(fig.get_figwidth() * 72 / (0.58 * fontsize)))  # characters per line, generously
    lines: list[str] = []
    for i, part in enumerate(parts):
        if i <= 1 or len(lines[-1]) + 2 + len(_plain(part)) > width:
            lines.append(part)
        else:
            lines[-1] += ", " + part
    return "\n".join(lines)


def _plain(text: str) -> str:
    """Return the characters a title part shows (mathtext markup takes no room)."""
    return text.replace("$", "").replace("\\omega", "w").replace("\\varphi", "p")


def set_title(ax: Axes, head: str, fixed: str = "", suptitle: bool = False) -> None:
    """Title ``head`` with the parameter line ``fixed`` (from :func:`context`) wrapped to the figure's width.

    Parameters
    ----------
    ax : Axes
        The axes (or, with ``suptitle``, the figure of the axes).
    head : str
        The heading.
    fixed : str
        The parameter line.
    suptitle : bool
        Title the figure instead of the axes.
    """
    from matplotlib.font_manager import FontProperties

    fig = ax.figure
    size = FontProperties(size=matplotlib.rcParams["figure.titlesize" if suptitle else "axes.titlesize"])
    text = wrap_title(fig, [head, *fixed.split(", ")] if fixed else [head],  # type: ignore[arg-type]
                      size.get_size_in_points())
    if suptitle:
        fig.suptitle(text)  # type: ignore[union-attr]
    else:
        ax.set_title(text)


def _fixed_scale(ax: Axes, points: np.ndarray, portrait: tuple[np.ndarray, np.ndarray]) -> None:
    """Limits for a Poincaré section: at least 10 % of the phase portrait's extent around the points.

    A periodic orbit's points coincide to integrator rounding (1e-10); autoscaling would blow that noise up
    to the whole panel. The window grows with the points' own spread (quasi-periodic, chaotic sections).
    """
    finite = points[np.all(np.isfinite(points), axis=1)]
    if len(finite) == 0:
        return
    for k, (setter, series) in enumerate(((ax.set_xlim, portrait[0]), (ax.set_ylim, portrait[1]))):
        lo, hi = float(finite[:, k].min()), float(finite[:, k].max())
        extent = float(np.ptp(series)) if len(series) else 0.0
        half = max(0.55 * (hi - lo), 0.05 * extent, 1e-6 * max(1.0, abs(lo), abs(hi)))
        mid = 0.5 * (lo + hi)
        setter(mid - half, mid + half)


def bifurcation_figure(res: SweepResult, title: str | None = None, label: str | None = None,
                       values: np.ndarray | None = None) -> Figure:
    """Bifurcation diagram (Poincaré x over the parameter) above the LLE panel (Figs 4, 6, 10, 17).

    With several starts the points are coloured by start and every start's
    LLE is drawn, so coexisting attractors show.

    Parameters
    ----------
    res : SweepResult
        The sweep.
    title : str, optional
        Figure title.
    label : str, optional
        Axis label of the swept parameter (default: its name).
    values : ndarray, optional
        The abscissa of each value in another unit (a gear's rpm; default: the parameter's values).

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    n_starts = res.starts.shape[0]
    xv = res.values if values is None else np.asarray(values, dtype=float)
    fig, (ax, axl) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, height_ratios=[3, 2])
    colors = plt.get_cmap("tab10")
    for j in range(n_starts):
        xs = np.repeat(xv, res.poincare_x.shape[2])
        ys = res.poincare_x[:, j, :].ravel()
        ok = np.isfinite(ys)
        c = "k" if n_starts == 1 else colors(j % 10)
        ax.plot(xs[ok], ys[ok], ".", ms=1.2, color=c, alpha=0.8 if n_starts == 1 else 0.5, rasterized=True)
        axl.plot(xv, res.lambda_max[:, j], "-", lw=0.9, color="C0" if n_starts == 1 else c,
                 label=None if n_starts == 1 else f"start {j}: ({res.starts[j, 0]:.2g}, {res.starts[j, 1]:.2g})")
    ax.set_ylabel(f"{_state_label(0, None)} on the Poincaré section")
    axl.axhline(0.0, color="0.4", lw=0.8)
    axl.set_ylabel("largest Lyapunov exponent λ₁")
    axl.set_xlabel(label or _label_of(res.param, None))
    if n_starts > 1:
        axl.legend(fontsize=7, ncol=2, loc="best")
    bad = res.motion[:, 0] == "invalid"
    if bad.any():
        axl.plot(xv[bad], np.zeros(int(bad.sum())), marker="X", ls="none", color="C3", ms=4, label="invalid")
        axl.legend(fontsize=7, loc="best")
    fixed = context(res.metadata.get("parameters", {}), exclude=[res.param])
    set_title(ax, title or f"Bifurcation diagram over {SYMBOLS.get(res.param, res.param)}", fixed)
    fig.tight_layout()
    return fig


def lle_scale(lam: np.ndarray, margin: float = DEFAULT_CHAOS_MARGIN) -> tuple[float, float, float]:
    """Return the colour bar's ends and the half-width of the colour scale of an LLE map.

    One scale for both signs, centred at 0 (white), so that a barely positive exponent is barely red; the bar spans
    the data and the chaos threshold, no more.

    Parameters
    ----------
    lam : ndarray
        The largest exponents (NaN where none).
    margin : float
        The chaos threshold (exponents above it are chaotic).

    Returns
    -------
    lo, hi : float
        The bar's ends: min(data, −margin) and max(data, 2·margin).
    half : float
        The colour scale's half-width, the larger of -lo and hi.
    """
    finite = np.asarray(lam, dtype=float)[np.isfinite(lam)]
    lo = min(float(finite.min()), -margin) if finite.size else -1.0
    hi = max(float(finite.max()), 2 * margin) if finite.size else 1.0
    return lo, hi, max(abs(lo), abs(hi))


def _edges(values: np.ndarray) -> np.ndarray:
    """Cell edges around grid values (midpoints; the outer cells as wide as their neighbours)."""
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        return np.array([v[0] - 0.5, v[0] + 0.5])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])


def _outline_cells(ax: Axes, xs: np.ndarray, ys: np.ndarray, mask: np.ndarray, label: str) -> None:
    """Outline the cells of a ``nearest`` pcolormesh where ``mask`` holds (one legend entry)."""
    from matplotlib.patches import Rectangle

    ex, ey = _edges(xs), _edges(ys)
    for n, (j, i) in enumerate(zip(*np.nonzero(mask), strict=True)):
        ax.add_patch(Rectangle((ex[i], ey[j]), ex[i + 1] - ex[i], ey[j + 1] - ey[j], fill=False, ec="k", lw=0.9,
                               label=label if n == 0 else None))


def lle_map_figure(res: MapResult, title: str | None = None, xvalues: np.ndarray | None = None,
                   yvalues: np.ndarray | None = None, xlabel: str | None = None, ylabel: str | None = None) -> Figure:
    """Draw a 2-D LLE map on a diverging colour scale centred at 0, the chaos threshold drawn (Fig. 16).

    Both signs share one scale (:func:`lle_scale`): a barely positive cell is pale, not dark red. The threshold above
    which an exponent counts as chaos is a line on the colour bar, and the cells above it are outlined.

    Parameters
    ----------
    res : MapResult
        From :func:`gearfmu.map2d`.
    title : str, optional
        Figure title.
    xvalues, yvalues : ndarray, optional
        The axes' values in other units (a gear's rpm, N·m; default: the parameters' values).
    xlabel, ylabel : str, optional
        Their labels (default: the parameters' symbols).

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    lam = np.ma.masked_invalid(res.lambda_max)
    xs = res.xvalues if xvalues is None else np.asarray(xvalues, dtype=float)
    ys = res.yvalues if yvalues is None else np.asarray(yvalues, dtype=float)
    margin = float(res.metadata.get("settings", {}).get("chaos_margin", DEFAULT_CHAOS_MARGIN))
    lo, hi, half = lle_scale(res.lambda_max, margin)
    mesh = ax.pcolormesh(xs, ys, lam, cmap="RdBu_r", norm=Normalize(-half, half),
                         shading="nearest")
    bar = fig.colorbar(mesh, ax=ax, label=f"largest Lyapunov exponent (line: the chaos threshold {margin:g})")
    bar.ax.set_ylim(lo, hi)  # one scale for both signs: the bar as long on each side of 0 as the data reach
    bar.ax.axhline(margin, color="k", lw=1.5)
    _outline_cells(ax, xs, ys, np.nan_to_num(res.lambda_max, nan=-np.inf) > margin,
                   f"λ > {margin:g} (chaos)")
    for kind, style in (("unbounded", "kx"), ("invalid", "C3+")):
        yy, xx = np.nonzero(res.motion == kind)
        if len(xx):
            ax.plot(xs[xx], ys[yy], style, ms=3, label=kind)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel(xlabel or _label_of(res.px, None))
    ax.set_ylabel(ylabel or _label_of(res.py, None))
    fixed = context(res.metadata.get("parameters", {}), exclude=[res.px, res.py])
    set_title(ax, title or f"Largest Lyapunov exponent over ({SYMBOLS.get(res.px, res.px)}, "
              f"{SYMBOLS.get(res.py, res.py)})", fixed)
    fig.tight_layout()
    return fig


def panel_figure(res: Result, points: np.ndarray, motion: Motion | None = None, title: str | None = None) -> Figure:
    """Four-panel dynamic characteristics (Figs 5, 7-9, 11-15, 18-20).

    Time history, phase portrait with the Poincaré points, FFT spectrum and Poincaré section.

    Parameters
    ----------
    res : Result
        A time history (steady state) from :func:`gearfmu.simulate`.
    points : ndarray, shape (m, 2)
        Poincaré section points, overlaid on the phase portrait.
    motion : Motion, optional
        Its classification, shown in the title.
    title : str, optional
        Figure title (default: the main parameters).

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    fig, axs = plt.subplots(2, 2, figsize=(10, 7.5))
    (a, b), (c, d) = axs
    x_name = res.roles.state[0] if res.roles.state else "state"
    v_label = f"d{x_name}/dt"
    a.plot(res.t, res.x, lw=0.7)
    _backlash_band(a, res.b_eff, lw=0.7, fontsize=7)
    a.set_xlabel("t (dimensionless)")
    a.set_ylabel(x_name)
    a.set_title("(a) time history")
    b.plot(res.x, res.v, lw=0.5, color="C0")
    b.plot(points[:, 0], points[:, 1], ".", color="C3", ms=4)
    b.set_xlabel(x_name)
    b.set_ylabel(v_label)
    b.set_title("(b) phase portrait, Poincaré points in red")
    freq, amp = spectrum(res)
    c.plot(freq, amp, lw=0.8)
    c.set_xlim(0, min(5.0, float(freq[-1])))
    c.set_xlabel(f"frequency / {SYMBOLS.get(res.roles.frequency or '', 'ω')}")
    c.set_ylabel(f"amplitude of {x_name}")
    c.set_title("(c) FFT spectrum")
    d.plot(points[:, 0], points[:, 1], ".", color="k", ms=2)
    _fixed_scale(d, points, (res.x, res.v))
    d.set_xlabel(x_name)
    d.set_ylabel(v_label)
    d.set_title("(d) Poincaré section")
    head = title or "Dynamic characteristics"
    if motion is not None:
        head += f" — {motion_label(motion.motion, motion.period)}, LLE = {motion.lambda_max:.4g}"
    set_title(a, head, _key_text(res), suptitle=True)
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------------------------- attractors, orbits

_BIF_STYLE = {"period-doubling": ("^", "C3"), "fold": ("X", "C1"), "neimark-sacker": ("o", "C4"),
              "grazing": ("D", "C2")}


def _label_of(name: str, model: Model | None) -> str:
    m = model if model is not None else load_model()
    return m.axis_label(name)


def _state_label(k: int, model: Model | None) -> str:
    """Axis label of the k-th state component (x, then v for SpurGearMesh)."""
    m = model if model is not None else load_model()
    return m.axis_label(m.roles.state[k])


def branch_segments(stable: np.ndarray, flag: bool) -> np.ndarray:
    """Return where a branch is drawn in the style of ``flag`` (stable solid, unstable dashed).

    The points of that stability, each run extended by the next point so that the solid and dashed parts meet.

    Parameters
    ----------
    stable : array of bool, shape (m,)
        Each orbit's stability along the branch.
    flag : bool
        True for the stable (solid) parts, False for the unstable (dashed) ones.

    Returns
    -------
    ndarray of bool, shape (m,)
        The points drawn in that style: ``[T, T, F, F, F, T]`` gives ``[T, T, T, F, F, T]`` for the stable parts and
        ``[F, F, T, T, T, T]`` for the unstable ones.
    """
    st = np.asarray(stable, dtype=bool)
    mask = st == flag
    join = np.zeros_like(mask)
    join[1:] = mask[:-1] & ~mask[1:]  # the first point after a run of this style (read from the input alone)
    return mask | join


def _branch_lines(ax: Axes, br: Branch, color: str) -> None:
    """Section-point x of a branch: stable solid, unstable dashed (one line per point of the cycle)."""
    vals, pts, stable = br.values, br.points, br.stable
    for k in range(pts.shape[1]):
        y = pts[:, k, 0]
        for flag, style in ((True, "-"), (False, "--")):
            yy = np.where(branch_segments(stable, flag), y, np.nan)
            ax.plot(vals, yy, style, color=color, lw=1.3,
                    label=(f"period {br.period} ({'stable' if flag else 'unstable'})"
                           if k == 0 else None))


def continuation_figure(branch: Branch, overlay: SweepResult | None = None, model: Model | None = None,
                        title: str | None = None) -> Figure:
    """Continued branches (stable solid, unstable dashed), bifurcations marked, brute-force points underneath.

    Parameters
    ----------
    branch : gearfmu.analysis.orbits.periodic.Branch
        The branch (its children are drawn too).
    overlay : SweepResult, optional
        A sweep over the same parameter, drawn as grey dots.
    model : gearfmu.fmi.model.Model, optional
        For symbols and units (default: SpurGearMesh's).
    title : str, optional
        Figure title.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    fig, (ax, axm) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, height_ratios=[3, 1.4])
    if overlay is not None:
        xs = np.repeat(overlay.values, overlay.poincare_x.shape[1] * overlay.poincare_x.shape[2])
        ys = overlay.poincare_x.ravel()
        ok = np.isfinite(ys)
        ax.plot(xs[ok], ys[ok], ".", ms=1.0, color="0.65", rasterized=True, label="simulation (sweep)")
    branches, k = [branch], 0
    while k < len(branches):  # the branch and its children, breadth first
        branches += branches[k].children
        k += 1
    for i, b in enumerate(branches):
        _branch_lines(ax, b, f"C{i if i < 3 else i + 1}")
        axm.plot(b.values, np.max(np.abs(b.multipliers), axis=1), color=f"C{i if i < 3 else i + 1}", lw=1.1)
    seen = set()
    for _, f in branch.all_bifurcations():
        marker, color = _BIF_STYLE.get(f.kind, ("*", "k"))
        ax.plot([f.value], [f.point[0]], marker, color=color, mec="k", ms=7, zorder=5,
                label=f.kind if f.kind not in seen else None)
        seen.add(f.kind)
    axm.axhline(1.0, color="0.4", lw=0.8)
    axm.set_ylabel("max |μ|")
    ax.set_ylabel(f"{_state_label(0, model)} on the Poincaré section")
    axm.set_xlabel(_label_of(branch.param, model))
    ax.legend(fontsize=7, loc="best")
    set_title(ax, title or f"Continuation of the period-{branch.period} orbit in "
              f"{_label_of(branch.param, model)}",
              context(branch.params, exclude=[branch.param], model=model))
    fig.tight_layout()
    return fig


def basins_figure(res: Basins, model: Model | None = None, title: str | None = None) -> Figure:
    """Draw the basins of attraction: one colour per attractor, its section points, its fraction.

    Parameters
    ----------
    res : Basins
        From :func:`gearfmu.basins`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    title : str, optional
        Figure title.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    attractors = res.attractors
    colors = distinct_colors(max(1, len(attractors)))
    fig, ax = plt.subplots(figsize=(7.5, 6))
    x, v = res.x, res.v
    ax.imshow(res.labels, origin="lower", aspect="auto", cmap=ListedColormap(colors),
              vmin=-0.5, vmax=len(colors) - 0.5, extent=(x[0], x[-1], v[0], v[-1]), interpolation="nearest")
    m = model if model is not None else load_model()
    kx, kv = (m.roles.initial_state.index(res.grid.axes[k].names[0]) for k in (1, 0))  # the plane's states
    for a in attractors:
        if len(a.points):
            ax.plot(a.points[:, kx], a.points[:, kv], "o", ms=4, mfc="w", mec="k")
    ax.legend(handles=[Patch(color=colors[a.id], label=a.label) for a in attractors], fontsize=8, loc="upper right")
    ax.set_xlabel(f"initial {_state_label(kx, m)}")
    ax.set_ylabel(f"initial {_state_label(kv, m)}")
    set_title(ax, title or "Basins of attraction (white dots: the attractors' section points)",
              context(res.params, model=model))
    fig.tight_layout()
    return fig


def _census_fractions(rows: list, ids: list[int], n: int) -> tuple[np.ndarray, dict[int, str]]:
    """Basin fraction of every attractor id at every value, and its legend name (type and flank sets)."""
    frac = np.zeros((len(ids), n))
    kind_of: dict[int, str] = {}
    flanks: dict[int, list[str]] = {}
    for i, row in enumerate(rows):
        for a in row:
            frac[ids.index(a.id), i] = a.fraction
            kind_of.setdefault(a.id, a.label.split(",")[0])
            if a.impacts and a.impacts not in flanks.setdefault(a.id, []):
                flanks[a.id].append(a.impacts)
    return frac, {i: kind_of[i] + (f", {'/'.join(flanks[i])} flank(s)" if flanks.get(i) else "") for i in ids}


def _census_diagram(ax: Axes, res: Census, ids: list[int], colors: list) -> None:
    """Section points of one start per attractor and value, coloured by attractor identity."""
    sw, values = res.sweep, res.values
    for j, gid in enumerate(ids):
        xs, ys = [], []
        for i in range(len(values)):
            starts = np.nonzero(res.labels[i] == gid)[0]
            if len(starts):
                pts = sw.poincare_x[i, starts[0]]
                xs.append(np.full(len(pts), values[i]))
                ys.append(pts)
        if xs:
            ax.plot(np.concatenate(xs), np.concatenate(ys), ".", ms=1.5, color=colors[j],
                    rasterized=True)


def distinct_colors(n: int) -> list[tuple[float, float, float, float]]:
    """Return ``n`` different colours: tab10, then tab20's light shades, tab20b, tab20c, then evenly spaced hues.

    Parameters
    ----------
    n : int
        How many.

    Returns
    -------
    list of RGBA tuples
        The colours.
    """
    base: list[tuple[float, float, float, float]] = []
    for name in ("tab10", "tab20", "tab20b", "tab20c"):
        for c in plt.get_cmap(name).colors:  # type: ignore[attr-defined]
            rgba = tuple(float(x) for x in (*c, 1.0))[:4]
            if rgba not in base:
                base.append(rgba)  # type: ignore[arg-type]
    if n <= len(base):
        return base[:n]
    hsv = plt.get_cmap("hsv")
    return base + [tuple(float(x) for x in hsv(k / (n - len(base) + 1))) for k in range(n - len(base))]  # type: ignore[misc]


def census_figure(res: Census, model: Model | None = None, title: str | None = None) -> Figure:
    """Draw a census: stacked basin fractions above the bifurcation diagram by attractor.

    The stack has one band per attractor, coloured by its type (P1, P2, chaotic, ...); the diagram below
    colours the section points by attractor identity.

    Parameters
    ----------
    res : Census
        From :func:`gearfmu.census`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    title : str, optional
        Figure title.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    values, rows = res.values, res.attractors
    ids = sorted({a.id for row in rows for a in row})
    frac, names = _census_fractions(rows, ids, len(values))
    colors = distinct_colors(len(ids))  # one per attractor id, in the stack and the diagram alike
    fig, (ax, axd) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    ax.stackplot(values, frac, colors=colors, edgecolor="w", lw=0.6, labels=[f"#{i}: {names[i]}" for i in ids])
    ax.set_ylim(0, 1)
    ax.set_ylabel("basin fraction")
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5))
    sw = res.sweep
    _census_diagram(axd, res, ids, colors)
    axd.set_ylabel(f"{_state_label(0, model)} on the Poincaré section")
    axd.set_xlabel(_label_of(res.param, model))
    set_title(ax, title or f"Attractors over {_label_of(res.param, model)} ({sw.starts.shape[0]} starts per value)",
              context(sw.metadata.get("parameters", {}), exclude=[res.param], model=model))
    fig.tight_layout()
    return fig


# ------------------------------------------------------------------------------------------------ regimes

_PERIOD_STYLE = {1: "-", 2: "--", 4: ":"}


def _display(values: np.ndarray, axis: tuple[object, str] | None) -> np.ndarray:
    return np.asarray(axis[0](values)) if axis is not None else np.asarray(values)  # type: ignore[operator]


_FLANK_COLOURS = {"single flank": (0.63, 0.85, 0.61), "loss of contact": (1.0, 0.80, 0.58),
                  "both flanks": (0.62, 0.76, 0.90), "back flank": (0.80, 0.72, 0.90), "no contact": (0.9, 0.9, 0.9)}


def _coarse(label: str) -> str:
    """Group a map label: its flank class, split into period 1 and any other settled motion."""
    head, _, flank = label.partition(" ")
    if head in ("unbounded", "invalid", "transient") or not flank:
        return {"transient": "not settled"}.get(head, head)
    return f"{flank}: {'P1' if head == 'P1' else 'other attractor'}"


def _coarse_colour(name: str) -> tuple[float, float, float]:
    flank, _, which = name.partition(": ")
    base = np.array(_FLANK_COLOURS.get(flank, (0.75, 0.75, 0.75)))
    return tuple(base * 0.72) if which == "other attractor" else tuple(base)  # type: ignore[return-value]


def _categories(ax: Axes, x: np.ndarray, y: np.ndarray, labels: np.ndarray, coarse: bool) -> list[object]:
    """Draw a categorical map (flank class colours, darker where the motion is not period 1); legend handles."""
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    labels = np.vectorize(_coarse)(labels) if coarse else labels
    names = sorted(set(labels.ravel().tolist()))
    colours = [_coarse_colour(n) if n.split(": ")[0] in _FLANK_COLOURS else
               {"unbounded": (0.35, 0.35, 0.35), "not settled": (0.95, 0.95, 0.6), "invalid": (1.0, 1.0, 1.0),
                "unstable: period doubling": (0.95, 0.6, 0.6), "unstable: fold": (0.9, 0.7, 0.5),
                "no orbit": (1.0, 1.0, 1.0)}.get(n, _FLANK_COLOURS.get(n, (0.8, 0.8, 0.8))) for n in names]
    index = np.vectorize(names.index)(labels)
    ax.pcolormesh(x, y, index, cmap=ListedColormap(colours), vmin=-0.5, vmax=len(names) - 0.5, shading="nearest")
    return [Patch(facecolor=c, edgecolor="0.6", label=n) for n, c in zip(names, colours, strict=True)]


def regimes_figure(curves: Iterable[Curve], background: Regimes | MapResult | None = None, model: Model | None = None,
                   title: str | None = None, axes: tuple[tuple[object, str], tuple[object, str]] | None = None,
                   box: tuple[tuple[float, float], tuple[float, float]] | None = None) -> Figure:
    """Boundary curves over a map of regions: the brute-force map's labels or the orbit's regions.

    Parameters
    ----------
    curves : iterable of Curve
        The curves (one colour per condition, one line style per period; legend names each).
    background : MapResult, OrbitRegions or Regimes, optional
        A brute-force map (its cells labelled by settled period and flank class), an orbit grid (its region
        labels), or a Regimes (its map overlay if it has one, else its orbit regions; a census overlay's values where
        attractors coexist as dots).
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    title : str, optional
        Figure title.
    axes : ((function, label), (function, label)), optional
        Display transforms of p1 and p2 (e.g. ω_h to pinion rpm) with their axis labels.
    box : ((lo1, hi1), (lo2, hi2)), optional
        The box the curves were followed in: the axes' limits where no background sets them.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    curves = list(curves)
    coexist = np.zeros((0, 2))
    if isinstance(background, Regimes):
        coexist = background.coexist_points if hasattr(background.overlay, "attractors") else coexist
        background = background.overlay if hasattr(background.overlay, "motion") else background.regions
    fig, ax = plt.subplots(figsize=(10.5, 7.0))
    handles, seen = regimes_axes(ax, curves, background, model, axes)
    if len(coexist):
        tx, ty = axes if axes else (None, None)
        ax.plot(_display(coexist[:, 0], tx), _display(coexist[:, 1], ty), "k.", ms=4,
                label="census: attractors coexist")
        seen.add("census: attractors coexist")
    if box is not None and background is None:
        _box_limits(ax, box, axes)
    _regimes_legends(ax, curves, seen, handles, "map cells" if hasattr(background, "motion") else "the orbit's region")
    set_title(ax, title or "Regime boundaries", "")
    fig.subplots_adjust(left=0.08, right=0.78 if handles else 0.97, top=0.92,
                        bottom=0.17 + 0.035 * ((len(seen) + 1) // 2))
    return fig


def _regimes_legends(ax: Axes, curves: list[Curve], seen: set[str], handles: list[object], cells: str) -> None:
    """Draw the curves' legend below the axes (naming only the symbols drawn) and the background's beside them."""
    marks = _special_marks(curves)
    key = ", ".join(w for m, w in (("o", "o: a codimension-two point"), ("X", "X: a cusp")) if m in marks)
    first = ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), fontsize=8, ncol=2,
                      title=f"curves ({key})" if key else "curves") if seen else None
    if handles:
        if first is not None:
            ax.add_artist(first)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, title=cells)


def _box_limits(ax: Axes, box: tuple[tuple[float, float], tuple[float, float]],
                axes: tuple[tuple[object, str], tuple[object, str]] | None) -> None:
    """Limit the axes to the box the curves were followed in (through the display transforms)."""
    tx, ty = axes if axes else (None, None)
    ax.set_xlim(*_display(np.asarray(box[0], dtype=float), tx))
    ax.set_ylim(*_display(np.asarray(box[1], dtype=float), ty))


def _special_marks(curves: list[Curve]) -> set[str]:
    """Return the markers :func:`_draw_curves` draws for the curves' special points ("o", "X")."""
    kinds = {s.kind for c in curves for s in c.special}
    return ({"X"} if "cusp" in kinds else set()) | ({"o"} if kinds & {"period-doubling", "fold", "grazing"} else set())


def regimes_axes(ax: Axes, curves: list[Curve], background: Regimes | MapResult | None = None,
                 model: Model | None = None, axes: tuple[tuple[object, str], tuple[object, str]] | None = None
                 ) -> tuple[list[object], set[str]]:
    """Draw curves over a background into ``ax`` (as :func:`regimes_figure`, without legends or title).

    Parameters
    ----------
    ax : Axes
        The axes to draw into.
    curves : list of Curve
        The curves.
    background : MapResult, OrbitRegions or Regimes, optional
        As for :func:`regimes_figure`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    axes : ((function, label), (function, label)), optional
        Display transforms of px and py with their axis labels.

    Returns
    -------
    (list, set)
        The background's legend handles and the curves' legend labels.
    """
    tx, ty = axes if axes else (None, None)
    handles = _region_background(ax, background, tx, ty)
    seen = _draw_curves(ax, curves, tx, ty)
    if curves:
        names = curves[0].names
        ax.set_xlabel(tx[1] if tx else _label_of(names[0], model))
        ax.set_ylabel(ty[1] if ty else _label_of(names[1], model))
    return handles, seen


def _region_background(ax: Axes, background: Regimes | MapResult | None, tx: tuple[object, str] | None,
                       ty: tuple[object, str] | None) -> list[object]:
    """Draw the map or orbit grid underneath, limit the axes to it; return its legend handles."""
    if background is None:
        return []
    is_map = hasattr(background, "motion")
    lab = map_labels(background) if is_map else background.labels
    xs = _display(background.xvalues, tx)
    ys = _display(background.yvalues, ty)
    handles = _categories(ax, xs, ys, lab, coarse=is_map)
    ax.set_xlim(xs.min(), xs.max())
    ax.set_ylim(ys.min(), ys.max())
    return handles


def _draw_curves(ax: Axes, curves: list[Curve], tx: tuple[object, str] | None, ty: tuple[object, str] | None
                 ) -> set[str]:
    """Draw each curve and its codimension-two points and cusps; return the legend labels used."""
    seen: set[str] = set()
    for c in curves:
        label = None if c.label in seen else c.label
        seen.add(c.label)
        ax.plot(_display(c.p1, tx), _display(c.p2, ty), _PERIOD_STYLE.get(c.period, "-."),
                color=colour_of(c.test), lw=2.0, label=label)
        for s in c.special:
            if s.kind in ("cusp", "period-doubling", "fold", "grazing"):
                cusp = s.kind == "cusp"
                ax.plot(_display(np.array([s.p1]), tx), _display(np.array([s.p2]), ty), "kX" if cusp else "ko",
                        ms=6, mfc="k" if cusp else "w")
    return seen



# -------------------------------------------------------------------------------------------- probability


def probability_figure(res: Probability, model: Model | None = None) -> Figure:
    """Draw the samples of a probability, coloured by their label, with the estimate in the title.

    One uncertain input: its samples against their label (the boundary method's boundaries as lines); two or
    more: the first two inputs' samples, coloured by label.

    Parameters
    ----------
    res : Probability
        From :func:`gearfmu.probability`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    names, x, lab = res.names, res.samples, res.labels
    fig, ax = plt.subplots(figsize=(8, 4.8))
    colours = {1: "C3", 0: "C0", -1: "0.6", -2: "k"}
    words = {1: f"{res.event}", 0: f"no {res.event}", -1: "not settled",
             -2: "excluded (" + ", ".join(getattr(res, "excluded", {}) or ["refused"]) + ")"}
    for k in (0, 1, -1, -2):
        m = lab == k
        if not m.any():
            continue
        if x.shape[1] >= 2:
            ax.plot(x[m, 0], x[m, 1], ".", color=colours[k], ms=5, label=words[k])
        else:
            ax.plot(x[m, 0], np.full(m.sum(), k), "|", color=colours[k], ms=12, label=words[k])
    for b in res.boundaries:
        ax.axvline(b, color="k", lw=1.2, ls="--")
    if len(names):
        ax.set_xlabel(_label_of(names[0], model))
        if x.shape[1] >= 2:
            ax.set_ylabel(_label_of(names[1], model))
        else:
            ax.set_yticks([-2, -1, 0, 1], ["excluded", "not settled", "no", "yes"])
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    lo, hi = res.interval
    head = (f"P({res.event}) = {res.estimate:.4f} (95 %: {lo:.4f} to {hi:.4f})"
            if np.isfinite(res.estimate) else f"P({res.event}) undefined: no sample ran")
    parts = [str(res.method), f"{res.runs} runs"]
    if getattr(res, "excluded", None):
        jl, jh = res.jammed_interval
        parts.append(f"P(jammed) = {res.jammed:.4f} (95 %: {jl:.4f} to {jh:.4f})")
    set_title(ax, head, ", ".join(parts))
    fig.tight_layout()
    return fig


def probability_map_figure(pm: ProbabilityMap, model: Model | None = None, title: str | None = None,
                           axes: tuple[tuple[object, str], tuple[object, str]] | None = None) -> Figure:
    """Draw a probability map with contour lines at 10 % and 50 % (and 1 % where the boundary method gave it).

    Parameters
    ----------
    pm : ProbabilityMap
        From :func:`gearfmu.probability_map`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    title : str, optional
        Figure title.
    axes : ((function, label), (function, label)), optional
        Display transforms of px and py with their axis labels.

    Returns
    -------
    Figure
        The matplotlib figure.
    """
    fig, ax = plt.subplots(figsize=(8, 5.5))
    mesh = probability_map_axes(ax, pm, model, axes)
    fig.colorbar(mesh, ax=ax, label=f"P({pm.event})")
    unc = ", ".join(f"{k} ~ {v}" for k, v in pm.uncertain.items())
    set_title(ax, title or f"P({pm.event}) with {unc}", "")
    fig.tight_layout()
    return fig


def probability_map_axes(ax: Axes, pm: ProbabilityMap, model: Model | None = None,
                         axes: tuple[tuple[object, str], tuple[object, str]] | None = None) -> object:
    """Draw a probability map into ``ax`` (contours at 10 %, 50 %, and 1 % where exact); return the mesh.

    Parameters
    ----------
    ax : Axes
        The axes to draw into.
    pm : ProbabilityMap
        From :func:`gearfmu.probability_map`.
    model : Model, optional
        For symbols and units (default: SpurGearMesh's).
    axes : ((function, label), (function, label)), optional
        Display transforms of px and py with their axis labels.

    Returns
    -------
    QuadMesh
        The colour mesh (for a colour bar).
    """
    tx, ty = axes if axes else (None, None)
    xs = _display(pm.xvalues, tx)
    ys = _display(pm.yvalues, ty)
    est = np.ma.masked_invalid(pm.estimate)
    mesh = ax.pcolormesh(xs, ys, est, cmap="magma_r", vmin=0.0, vmax=1.0, shading="nearest")
    levels = sorted([0.1, 0.5] + ([0.01] if np.any(pm.method == "boundary") else []))
    if min(est.shape) > 1 and np.isfinite(pm.estimate).sum() > 3:
        styles = {0.01: ":", 0.1: "--", 0.5: "-"}  # black on every part of the pale-to-dark scale
        cs = ax.contour(xs, ys, est, levels=levels, colors="k", linestyles=[styles[v] for v in levels],
                        linewidths=1.3)
        ax.clabel(cs, fmt=lambda v: f"{100 * v:g} %", fontsize=8)
    ax.set_xlabel(tx[1] if tx else _label_of(pm.px, model))
    ax.set_ylabel(ty[1] if ty else _label_of(pm.py, model))
    return mesh
