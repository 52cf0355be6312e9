"""Mesh stiffness of a documented example gear pair (potential-energy method).

    python scenarios/mesh_stiffness.py --out DIR

Example: the paper's gear data (m = 5 mm, z1 = 20, z2 = 40, alpha = 20 deg) with face width 20 mm, steel
(E = 206 GPa, nu = 0.3), standard addendum/dedendum (ha = 1, c = 0.25), bore radius = root radius / 2.
Prints k_m, the harmonics and the contact ratio; plots the stiffness over one mesh cycle with its
truncated Fourier series.
"""

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from gearfmu.stiffness import GearPair, mesh_groups, mesh_stiffness  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--module", type=float, default=5.0, help="module in mm (default 5)")
    p.add_argument("--z1", type=int, default=20)
    p.add_argument("--z2", type=int, default=40)
    p.add_argument("--width", type=float, default=20.0, help="face width in mm (default 20)")
    p.add_argument("--alpha", type=float, default=20.0, help="pressure angle in deg (default 20)")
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
    groups = mesh_groups(ms, I1=0.0015, I2=0.025, w1=130.0, b_c=1e-4, tau_2=80.0, e_a=1e-5)
    summary = {"k_m": ms.k_m, "k_m_per_face_width_N_per_mm_um": ms.per_face_width,
               "contact_ratio": ms.contact_ratio, "amplitudes": ms.amplitudes.tolist(),
               "phases": ms.phases.tolist(), "k_min": float(ms.k.min()), "k_max": float(ms.k.max()),
               "spur_gear_mesh_groups_example": groups}
    (out / "mesh_stiffness.json").write_text(json.dumps(summary, indent=1))
    np.savetxt(out / "mesh_stiffness.csv", np.column_stack([ms.theta, ms.k]), delimiter=",",
               header="theta,k", comments="")
    print(f"k_m = {ms.k_m:.4g} N/m  ({ms.per_face_width:.2f} N/(mm um); ISO 6336-1 c_gamma_alpha ~ 20)")
    print(f"contact ratio = {ms.contact_ratio:.4f};  k from {ms.k.min():.4g} to {ms.k.max():.4g} N/m")
    for i, (a, ph) in enumerate(zip(ms.amplitudes, ms.phases, strict=True), start=1):
        print(f"  harmonic {i}: k_{i}/k_m = {a:.4f}, phase {ph:+.4f} rad")
    print("SpurGearMesh groups at w1 = 130 rad/s, I1 = 0.0015, I2 = 0.025 kg m^2, b_c = 0.1 mm, tau_2 = 80 N m: "
          + ", ".join(f"{k} = {v:.4g}" for k, v in groups.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
