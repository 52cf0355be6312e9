"""Matplotlib figures in the paper's layouts. Functions take results and return figures."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # figures are written to files; no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .analysis import Motion, motion_label, spectrum  # noqa: E402
from .simulation import Result  # noqa: E402
from .sweep import MapResult, SweepResult  # noqa: E402

__all__ = ["bifurcation_figure", "lle_map_figure", "panel_figure", "time_history_figure"]


def time_history_figure(res: Result) -> Figure:
    """Time history x(t) with the contact state and the effective backlash band.

    Parameters
    ----------
    res : Result
        A run from :func:`gearfmu.simulate`.

    Returns
    -------
    Figure
    """
    fig, (ax, axc) = plt.subplots(2, 1, figsize=(8, 5), sharex=True, height_ratios=[3, 1])
    ax.plot(res.t, res.x, lw=0.9, color="C0")
    for sign in (1, -1):
        ax.axhline(sign * res.b_eff, color="0.5", lw=0.8, ls="--")
    ax.set_ylabel("x (dimensionless); dashed: ±b'")
    ax.set_title(f"SpurGearMesh time history ({_key_text(res)})")
    axc.step(res.t, res.contact, where="post", lw=0.8, color="C3")
    axc.set_yticks([-1, 0, 1], ["back", "free", "drive"])
    axc.set_xlabel("t (dimensionless)")
    fig.tight_layout()
    return fig


def _key_text(res: Result) -> str:
    """``"s = 0.1, xi = 0.05, dT = 50"``: the key parameters of the run's model."""
    return ", ".join(f"{k} = {res.params[k]:g}" for k in res.roles.key if k in res.params)


def bifurcation_figure(res: SweepResult, title: str | None = None, label: str | None = None) -> Figure:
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
    """
    n_starts = res.starts.shape[0]
    fig, (ax, axl) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True, height_ratios=[3, 2])
    colors = plt.get_cmap("tab10")
    for j in range(n_starts):
        xs = np.repeat(res.values, res.poincare_x.shape[2])
        ys = res.poincare_x[:, j, :].ravel()
        ok = np.isfinite(ys)
        c = "k" if n_starts == 1 else colors(j % 10)
        ax.plot(xs[ok], ys[ok], ".", ms=1.2, color=c, alpha=0.8 if n_starts == 1 else 0.5, rasterized=True)
        axl.plot(res.values, res.lambda_max[:, j], "-", lw=0.9, color="C0" if n_starts == 1 else c,
                 label=None if n_starts == 1 else f"start {j}: ({res.starts[j, 0]:.2g}, {res.starts[j, 1]:.2g})")
    ax.set_ylabel("x on the Poincaré section")
    axl.axhline(0.0, color="0.4", lw=0.8)
    axl.set_ylabel("largest Lyapunov exponent")
    axl.set_xlabel(label or res.param)
    if n_starts > 1:
        axl.legend(fontsize=7, ncol=2, loc="best")
    ax.set_title(title or f"Bifurcation diagram over {res.param}")
    fig.tight_layout()
    return fig


def lle_map_figure(res: MapResult, title: str | None = None) -> Figure:
    """2-D LLE map with a diverging colour scale centred at 0 (Fig. 16)."""
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    lam = np.ma.masked_invalid(res.lambda_max)
    lo = float(np.nanmin(res.lambda_max)) if np.isfinite(res.lambda_max).any() else -1.0
    hi = float(np.nanmax(res.lambda_max)) if np.isfinite(res.lambda_max).any() else 1.0
    norm = TwoSlopeNorm(vcenter=0.0, vmin=min(lo, -1e-6), vmax=max(hi, 1e-6))
    mesh = ax.pcolormesh(res.xvalues, res.yvalues, lam, cmap="RdBu_r", norm=norm, shading="nearest")
    fig.colorbar(mesh, ax=ax, label="largest Lyapunov exponent")
    unb = res.motion == "unbounded"
    if unb.any():
        yy, xx = np.nonzero(unb)
        ax.plot(res.xvalues[xx], res.yvalues[yy], "kx", ms=3, label="unbounded")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel(res.px)
    ax.set_ylabel(res.py)
    ax.set_title(title or f"Largest Lyapunov exponent over ({res.px}, {res.py})")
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
    """
    fig, axs = plt.subplots(2, 2, figsize=(10, 7.5))
    (a, b), (c, d) = axs
    x_name = res.roles.state[0] if res.roles.state else "state"
    v_label = f"d{x_name}/dt"
    a.plot(res.t, res.x, lw=0.7)
    a.set_xlabel("t")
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
    c.set_xlabel("frequency / omega_h")
    c.set_ylabel(f"amplitude of {x_name}")
    c.set_title("(c) FFT spectrum")
    d.plot(points[:, 0], points[:, 1], ".", color="k", ms=2)
    d.set_xlabel(x_name)
    d.set_ylabel(v_label)
    d.set_title("(d) Poincaré section")
    head = title or _key_text(res)
    if motion is not None:
        head += f" — {motion_label(motion.motion, motion.period)}, LLE = {motion.lambda_max:.4g}"
    fig.suptitle(head)
    fig.tight_layout()
    return fig
