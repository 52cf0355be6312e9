"""Coupling error of the drivetrain co-simulation against the communication step, for both exchange schemes.

    python scenarios/coupling_study.py --out DIR [--quick]

The drivetrain of scenarios/drivetrain.py (loaded case) runs for T seconds with gearfmu's master at a range of
communication steps h, once with the dependency-ordered exchange ("gauss-seidel": DriveTorques' torque is computed
from the speed of the same communication point) and once with the all-at-once exchange ("jacobi": the torque is
one step old, as in libcosim and fmpy's SSP simulation). The reference is the Gauss-Seidel run at h_ref = h_min / 8.
The error is the relative difference of the pinion speed w_1 (mean over the last 0.1 s: the speed carries the mesh
vibration, which the coarser steps do not resolve) and of the temperature rise dT at T, and the largest difference
of the 0.1 s means of w_1 over the run. Writes DIR/coupling_convergence.png and
DIR/coupling_convergence.json, and prints the table with the observed orders (slope of log error over log h).

What is not explored: other operating points (the rattling case, whose contact losses make the error depend on
where switchings fall), extrapolating or interpolating masters, and a variable step.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gearfmu.cosim import run  # noqa: E402
from gearfmu.studies.drivetrain import RECORD, drivetrain  # noqa: E402

STEPS = (4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4)
#: The exchange schemes compared (gearfmu.cosim.run's "sequential" stepping is studied in mesh_coupling.py).
SCHEMES = ("gauss-seidel", "jacobi")


def window_means(res: dict, name: str, t_end: float, width: float) -> np.ndarray:
    """Means of a recorded variable over consecutive windows of ``width`` seconds (mesh vibration averaged)."""
    t, y = res["time"], res[name]
    edges = np.arange(0.0, t_end + 1e-12, width)
    return np.array([y[(t >= a) & (t < b)].mean() for a, b in zip(edges[:-1], edges[1:], strict=True)])


def errors(res: dict, ref: dict, t_end: float) -> dict[str, float]:
    """Relative errors of the last window's mean w_1 and of dT at t_end; largest error of the window means.

    The pinion speed carries the mesh vibration (about 415 Hz here), which a communication step of 0.5 ms does
    not resolve; its 0.1 s window means are what a drivetrain study reads, and what is compared.
    """
    w, w_ref = window_means(res, "gear.w_1", t_end, 0.1), window_means(ref, "gear.w_1", t_end, 0.1)
    return {"w_1_end": abs(w[-1] / w_ref[-1] - 1.0),
            "dT_end": abs(res["thermal.dT"][-1] / ref["thermal.dT"][-1] - 1.0),
            "w_1_max_abs": float(np.max(np.abs(w - w_ref)))}


def order(hs: list[float], es: list[float]) -> float:
    """Least-squares slope of log error over log step."""
    return float(np.polyfit(np.log(hs), np.log(es), 1)[0])


def figure(study: dict, out: Path) -> Path:
    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
    for scheme, style in zip(SCHEMES, ("o-", "s--"), strict=True):
        rows = study["schemes"][scheme]
        hs = [r["step"] for r in rows]
        axs[0].loglog(hs, [r["w_1_end"] for r in rows], style, label=f"{scheme}: w_1(T)")
        axs[0].loglog(hs, [r["dT_end"] for r in rows], style, alpha=0.5, label=f"{scheme}: ΔT(T)")
        axs[1].loglog(hs, [r["w_1_max_abs"] for r in rows], style, label=scheme)
    axs[0].set_xlabel("communication step h (s)")
    axs[0].set_ylabel("relative error at T")
    axs[1].set_xlabel("communication step h (s)")
    axs[1].set_ylabel("max |w_1 - w_1,ref| of 0.1 s means (rad/s)")
    for ax in axs:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Drivetrain coupling error, T = {study['t_end']:g} s, reference: gauss-seidel at "
                 f"h = {study['reference_step']:g} s")
    fig.tight_layout()
    path = out / "coupling_convergence.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true", help="T = 1 s and three steps (the test's setting)")
    p.add_argument("--t-end", type=float, default=None, help="simulated time T in s (default 4, quick 1)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = STEPS[:3] if args.quick else STEPS
    t_end = args.t_end or (1.0 if args.quick else 4.0)
    system = drivetrain("loaded")
    h_ref = min(steps) / 8
    start = time.perf_counter()
    ref = run(system, t_end, h_ref, RECORD, scheme="gauss-seidel")
    study: dict = {"t_end": t_end, "reference_step": h_ref, "case": "loaded", "schemes": {}}
    for scheme in SCHEMES:
        rows = [{"step": h, **errors(run(system, t_end, h, RECORD, scheme=scheme), ref, t_end)} for h in steps]
        study["schemes"][scheme] = rows
        study[f"order_{scheme}"] = {k: order([r["step"] for r in rows], [r[k] for r in rows])
                                    for k in ("w_1_end", "dT_end", "w_1_max_abs")}
    study["seconds"] = time.perf_counter() - start
    (out / "coupling_convergence.json").write_text(json.dumps(study, indent=1))
    print_table(study, steps)
    print(figure(study, out))
    return 0


def print_table(study: dict, steps: tuple[float, ...]) -> None:
    print(f"coupling error against h (T = {study['t_end']:g} s, reference gauss-seidel at "
          f"h = {study['reference_step']:g} s):")
    keys = ("w_1_end", "dT_end", "w_1_max_abs")
    print(f"{'h (s)':>10s} " + " ".join(f"{s[:5] + ' ' + k:>20s}" for s in SCHEMES for k in keys))
    for i, h in enumerate(steps):
        cells = [study["schemes"][s][i][k] for s in SCHEMES for k in keys]
        print(f"{h:10.3g} " + " ".join(f"{c:20.3e}" for c in cells))
    for s in SCHEMES:
        o = study[f"order_{s}"]
        print(f"observed order, {s}: w_1(T) {o['w_1_end']:.2f}, dT(T) {o['dT_end']:.2f}, "
              f"max w_1 {o['w_1_max_abs']:.2f}")


if __name__ == "__main__":
    raise SystemExit(main())
