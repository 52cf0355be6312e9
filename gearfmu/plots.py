"""Matplotlib figures in the paper's layouts. Functions take results and return figures."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # figures are written to files; no display needed
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from .simulation import Result  # noqa: E402

__all__ = ["time_history_figure"]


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
    title = ", ".join(f"{k} = {res.params[k]:g}" for k in ("s", "xi", "dT") if k in res.params)
    ax.set_title(f"SpurGearMesh time history ({title})")
    axc.step(res.t, res.contact, where="post", lw=0.8, color="C3")
    axc.set_yticks([-1, 0, 1], ["back", "free", "drive"])
    axc.set_xlabel("t (dimensionless)")
    fig.tight_layout()
    return fig
