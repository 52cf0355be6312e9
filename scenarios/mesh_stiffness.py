"""Mesh stiffness of a documented example gear pair (potential-energy method).

    python scenarios/mesh_stiffness.py --out DIR

Example: the paper's gear data (m = 5 mm, z1 = 20, z2 = 40, alpha = 20 deg) with face width 20 mm, steel
(E = 206 GPa, nu = 0.3), standard addendum/dedendum (ha = 1, c = 0.25), bore radius = root radius / 2.
Prints k_m, the harmonics and the contact ratio; plots the stiffness over one mesh cycle with its
truncated Fourier series; and turns the gear at an operating point (--speed, --I1, --I2, --torque, --b-c,
--backlash, --error) into SpurGearMesh parameters with gearfmu.gear_parameters (written to
DIR/mesh_stiffness.json with the scales back to SI).
"""

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gearfmu.stiffness import GearPair, gear_parameters, mesh_stiffness  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--module", type=float, default=5.0, help="module in mm (default 5)")
    p.add_argument("--z1", type=int, default=20)
    p.add_argument("--z2", type=int, default=40)
    p.add_argument("--width", type=float, default=20.0, help="face width in mm (default 20)")
    p.add_argument("--alpha", type=float, default=20.0, help="pressure angle in deg (default 20)")
    p.add_argument("--speed", type=float, default=130.0, help="pinion speed in rad/s (default 130)")
    p.add_argument("--I1", type=float, default=0.0015, help="pinion inertia in kg m^2 (default 0.0015)")
    p.add_argument("--I2", type=float, default=0.025, help="wheel inertia in kg m^2 (default 0.025)")
    p.add_argument("--torque", type=float, default=80.0, help="load torque on the wheel in N m (default 80)")
    p.add_argument("--b-c", type=float, default=0.1, help="length scale b_c in mm (default 0.1)")
    p.add_argument("--backlash", type=float, default=0.2, help="nominal backlash 2b in mm (default 0.2)")
    p.add_argument("--error", type=float, default=0.01, help="transmission-error amplitude in mm (default 0.01)")
    args = p.parse_args(argv)
    pair = GearPair(module=args.module * 1e-3, z1=args.z1, z2=args.z2, alpha=float(np.deg2rad(args.alpha)),
                    face_width=args.width * 1e-3)
    ms = mesh_stiffness(pair)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    deg = np.rad2deg(ms.theta)
    ax.plot(deg, ms.k / 1e8, lw=1.5, label="potential-energy method")
    for n in (1, 3, 5):
        ax.plot(deg, ms.series(ms.theta, n) / 1e8, lw=0.9, ls="--", label=f"Fourier series, {n} harmonic(s)")
    ax.set_xlabel("mesh phase z1·phi_1 (deg)")
    ax.set_ylabel("mesh stiffness (1e8 N/m)")
    ax.set_title(f"Mesh stiffness: m = {args.module:g} mm, z = {args.z1}/{args.z2}, b = {args.width:g} mm, "
                 f"contact ratio {ms.contact_ratio:.3f}")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "mesh_stiffness.png", dpi=110)
    plt.close(fig)
    gp = gear_parameters(pair, I1=args.I1, I2=args.I2, speed=args.speed, torque=args.torque, b_c=args.b_c * 1e-3,
                         error=args.error * 1e-3, backlash=args.backlash * 1e-3, stiffness=ms)
    summary = {"k_m": ms.k_m, "k_m_per_face_width_N_per_mm_um": ms.per_face_width,
               "contact_ratio": ms.contact_ratio, "amplitudes": ms.amplitudes.tolist(),
               "phases": ms.phases.tolist(), "k_min": float(ms.k.min()), "k_max": float(ms.k.max()),
               "spur_gear_mesh_parameters": gp.params, "scales": vars(gp.scales), "dropped": gp.dropped}
    (out / "mesh_stiffness.json").write_text(json.dumps(summary, indent=1))
    np.savetxt(out / "mesh_stiffness.csv", np.column_stack([ms.theta, ms.k]), delimiter=",",
               header="theta,k", comments="")
    print(f"k_m = {ms.k_m:.4g} N/m  ({ms.per_face_width:.2f} N/(mm µm); ISO 6336-1 c_gamma_alpha ~ 20)")
    print(f"contact ratio = {ms.contact_ratio:.4f};  k from {ms.k.min():.4g} to {ms.k.max():.4g} N/m")
    for i, (a, ph) in enumerate(zip(ms.amplitudes, ms.phases, strict=True), start=1):
        print(f"  harmonic {i}: k_{i}/k_m = {a:.4f}, phase {ph:+.4f} rad")
    print(f"SpurGearMesh parameters at w1 = {args.speed:g} rad/s, I1 = {args.I1:g}, I2 = {args.I2:g} kg m^2, "
          f"b_c = {args.b_c:g} mm, tau_2 = {args.torque:g} N m, e_a = {args.error:g} mm, backlash = "
          f"{args.backlash:g} mm: " + ", ".join(f"{k} = {v:.4g}" for k, v in gp.params.items()))
    print(f"  scales: omega_0 = {gp.scales.omega_0:.6g} rad/s, m_e = {gp.scales.m_e:.6g} kg; not representable "
          "in SpurGearMesh: " + ", ".join(f"{k} = {v:.4g}" for k, v in gp.dropped.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
