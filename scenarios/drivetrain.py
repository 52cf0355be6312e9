"""Drivetrain co-simulation with two-way thermal coupling.

    python scenarios/drivetrain.py --out DIR [--quick]

Motor (DC-motor torque-speed line, ramped in over 0.5 s) -> SpurGearPair -> load (torque ~ speed^2),
with GearThermal closing the loop: the mesh power loss P_loss heats the gears, dT reduces the backlash.
The system runs through gearfmu.cosim (fmpy) with both exchange schemes (dependency-ordered "gauss-seidel", the
default, and "jacobi"), and from the SSP package gearfmu writes (DIR/drivetrain.ssp) through OSP libcosim (with
the [cosim] extra; without it the scenario says so and skips it) and fmpy's own SSP simulation. The agreement of
every engine with gearfmu's master under each scheme is reported as it is: libcosim and fmpy's SSP simulation
exchange all values at once, so they agree with "jacobi" and differ from "gauss-seidel" by the coupling error
(scenarios/coupling_study.py measures it against the step); fmpy's SSP simulation also starts its inputs at 0.

The thermal time scale is accelerated (C_th = 2 J/K, hA = 0.2 W/K: tau = 10 s, steady rise ~100 K)
so that a run of tens of seconds shows the whole heating; real gearboxes take tens of minutes.
"""

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gearfmu.cosim import run, run_fmpy_ssp, run_libcosim, write_ssp  # noqa: E402
from gearfmu.studies.drivetrain import CASES, RECORD, drivetrain  # noqa: E402


def dotted_run(runs):
    """Return the name and run drawn dotted beside gearfmu's master: libcosim where it ran, else the Jacobi master."""
    name = "libcosim" if "libcosim" in runs else "gearfmu jacobi"
    return name, runs[name]


def overview_figure(a, b, other, out, case):
    """Speeds, DTE with +-b', mesh force and dT over the run (gearfmu's master; ``other``, the run ``b``, dotted)."""
    t = a["time"]
    fig, axs = plt.subplots(4, 1, figsize=(9, 9), sharex=True)
    axs[0].plot(t, a["gear.w_1"], label="w_1 (gearfmu)")
    axs[0].plot(t, a["gear.w_2"], label="w_2 (gearfmu)")
    axs[0].plot(b["time"], b["gear.w_1"], "k:", lw=1, label=f"w_1 ({other})")
    axs[0].set_ylabel("speed (rad/s)")
    axs[0].legend(fontsize=8)
    axs[1].plot(t, a["gear.dte"] * 1e6, lw=0.4)
    axs[1].plot(t, a["gear.b_eff"] * 1e6, "r", lw=1, label="b' (half backlash)")
    axs[1].plot(t, -a["gear.b_eff"] * 1e6, "r", lw=1)
    axs[1].set_ylabel("DTE (µm)")
    axs[1].legend(fontsize=8)
    axs[2].plot(t, a["gear.F_mesh"], lw=0.4)
    axs[2].set_ylabel("mesh force (N)")
    axs[3].plot(t, a["thermal.dT"], label="dT (gearfmu)")
    axs[3].plot(b["time"], b["thermal.dT"], "k:", label=f"dT ({other})")
    axs[3].set_ylabel("dT (K)")
    axs[3].set_xlabel("time (s)")
    axs[3].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / f"drivetrain_{case}.png", dpi=100)
    plt.close(fig)


def zoom_figure(a, out, case):
    """Zoom on the first contact loss after start-up (or on the start, where the backlash closes)."""
    t = a["time"]
    lost = np.nonzero((a["gear.contact"] != 1) & (t > 0.05))[0]
    t0 = t[lost[0]] - 0.002 if len(lost) else 0.0
    z = (t >= t0) & (t < t0 + 0.02)
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    ax[0].plot(t[z] * 1e3, (a["gear.dte"][z] - a["gear.b_eff"][z]) * 1e6, ".-", ms=2, lw=0.6)
    ax[0].axhline(0.0, color="r", lw=1)
    ax[0].set_ylabel("x - b' (um); < 0: separated")
    ax[1].step(t[z] * 1e3, a["gear.contact"][z], where="post")
    ax[1].set_yticks([-1, 0, 1], ["back", "free", "drive"])
    ax[1].set_xlabel("time (ms)")
    fig.suptitle(f"{case}: " + ("teeth lose contact and rattle in the backlash" if len(lost)
                                 else "the backlash closes at start-up; contact is never lost afterwards"))
    fig.tight_layout()
    fig.savefig(out / f"drivetrain_{case}_zoom.png", dpi=100)
    plt.close(fig)


def heating_window(a, t0, t1, step):
    """Means and the mesh-frequency force line over [t0, t1) (the effect of heating)."""
    t = a["time"]
    m = (t >= t0) & (t < t1)
    f = a["gear.F_mesh"][m] - a["gear.F_mesh"][m].mean()
    spec = np.abs(np.fft.rfft(f)) * 2 / m.sum()
    freq = np.fft.rfftfreq(m.sum(), step)
    mesh_hz = 20 * a["gear.w_1"][m].mean() / (2 * np.pi)
    k = int(np.argmin(np.abs(freq - mesh_hz)))
    line = float(spec[k]) if mesh_hz < 0.5 / step else None  # above Nyquist: aliased, not reported
    return {"t": [t0, t1], "dT": float(a["thermal.dT"][m].mean()),
            "w_1": float(a["gear.w_1"][m].mean()), "P_loss": float(a["gear.P_loss"][m].mean()),
            "b_eff_um": float(a["gear.b_eff"][m].mean() * 1e6),
            "F_mean": float(a["gear.F_mesh"][m].mean()), "F_mesh_harmonic_N": line,
            "mesh_Hz": float(mesh_hz), "separated_fraction": float(np.mean(a["gear.contact"][m] != 1))}


def max_difference(a, b):
    """Largest |a - b| per recorded variable, on the communication points both have (matched by time)."""
    ta, tb = np.round(a["time"] / 1e-9).astype(np.int64), np.round(b["time"] / 1e-9).astype(np.int64)
    _, ia, ib = np.intersect1d(ta, tb, return_indices=True)
    return {k: float(np.max(np.abs(a[k][ia] - b[k][ib]))) for k in a if k != "time" and k in b}


def engines(system, ssp, t_end, step):
    """Every engine's run: gearfmu's master with both schemes, libcosim (when installed), fmpy's SSP simulation."""
    runs = {"gearfmu gauss-seidel": run(system, t_end, step, RECORD, scheme="gauss-seidel"),
            "gearfmu jacobi": run(system, t_end, step, RECORD, scheme="jacobi")}
    try:
        import libcosimpy  # noqa: F401
    except ImportError:
        print("libcosimpy is not installed (pip install '.[cosim]'): the libcosim run is skipped")
    else:
        runs["libcosim"] = run_libcosim(ssp, t_end, step, RECORD)
    runs["fmpy ssp"] = run_fmpy_ssp(ssp, t_end, step, RECORD)
    return runs


def agreement(runs):
    """Max |difference| of each other engine from gearfmu's master, per scheme."""
    return {f"{other} vs gearfmu {scheme}": max_difference(runs[other], runs[f"gearfmu {scheme}"])
            for other in runs if not other.startswith("gearfmu") for scheme in ("jacobi", "gauss-seidel")}


def print_summary(case, t_end, step, agree, means, windows):
    print(f"drivetrain ({case}): {t_end:g} s at {step:g} s steps; max |difference| between engines:")
    for pair, diff in agree.items():
        print(f"  {pair:40s} " + ", ".join(f"{k} {diff[k]:.3g}" for k in ("gear.w_1", "gear.w_2", "thermal.dT")))
    print("  last-second means (gauss-seidel, jacobi): "
          + ", ".join(f"{k} {v[0]:.5g} / {v[1]:.5g}" for k, v in means.items()))
    for name, w in windows.items():
        print(f"  {name:5s} t = {w['t'][0]:g}-{w['t'][1]:g} s: dT = {w['dT']:.1f} K, b' = {w['b_eff_um']:.1f} um, "
              f"mean F = {w['F_mean']:.0f} N, mesh-frequency F amplitude = "
              + (f"{w['F_mesh_harmonic_N']:.1f} N" if w["F_mesh_harmonic_N"] is not None else "(above Nyquist)")
              + f" at {w['mesh_Hz']:.0f} Hz, P_loss {w['P_loss']:.1f} W, "
              f"separated {100 * w['separated_fraction']:.1f} %")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--quick", action="store_true", help="10 s instead of 40 s")
    p.add_argument("--t-end", type=float, default=None)
    p.add_argument("--step", type=float, default=5e-4, help="communication step in s (default 5e-4)")
    p.add_argument("--case", choices=sorted(CASES), default="loaded", help="operating point (default loaded)")
    p.add_argument("--parameters", choices=("inline", "ssv"), default="inline",
                   help="where the SSP package keeps the parameter values: inline in SystemStructure.ssd (default) "
                        "or in one resources/<component>.ssv file per component")
    args = p.parse_args(argv)
    t_end = args.t_end or (10.0 if args.quick else 40.0)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    system = drivetrain(args.case)
    ssp_name = "drivetrain.ssp" if args.case == "loaded" else f"drivetrain_{args.case}.ssp"
    ssp = write_ssp(system, out / ssp_name, "drivetrain", stop_time=t_end, step=args.step, parameters=args.parameters)
    runs = engines(system, ssp, t_end, args.step)
    a, b = runs["gearfmu gauss-seidel"], runs["gearfmu jacobi"]
    agree = agreement(runs)
    other, dotted = dotted_run(runs)
    overview_figure(a, dotted, other, out, args.case)
    zoom_figure(a, out, args.case)
    windows = {"early": heating_window(a, 1.0, 2.0, args.step),
               "late": heating_window(a, t_end - 1.0, t_end, args.step)}
    tail = a["time"] >= t_end - 1.0
    means = {k: [float(a[k][tail].mean()), float(b[k][tail].mean())]
             for k in ("gear.w_1", "gear.w_2", "thermal.dT", "gear.P_loss")}
    summary = {"case": args.case, "t_end": t_end, "step": args.step, "params": CASES[args.case],
               "engines": sorted(runs), "max_abs_difference": agree, "last_second_means_gauss_seidel_jacobi": means,
               **windows}
    (out / f"drivetrain_{args.case}.json").write_text(json.dumps(summary, indent=1))
    keys = [k for k in a if k != "time"]
    np.savetxt(out / f"drivetrain_{args.case}.csv", np.column_stack([a["time"]] + [a[k] for k in keys]),
               delimiter=",", header=",".join(["time", *keys]), comments="")
    print_summary(args.case, t_end, args.step, agree, means, windows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
