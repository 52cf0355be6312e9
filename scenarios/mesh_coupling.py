"""SpurGearMeshCoupling between two Inertia FMUs against SpurGearPair, for a range of communication steps.

    python scenarios/mesh_coupling.py --out DIR [--quick]

The system: Inertia "pinion" (J = I_1, driven by tau_1 on its tau_b input) -> SpurGearMeshCoupling "mesh" ->
Inertia "wheel" (J = I_2, loaded by -tau_2), the mesh's angle and speed inputs from the shafts and its averaged
torques back to their tau_a inputs. The same gear as one FMU is SpurGearPair (the same stiffness, transmission error,
backlash and damping code, gear_mesh.h) run at rtol = 1e-12, which is the reference: the difference is the coupling
error alone. The case: pinion at 100 rad/s under 20 N.m against a 40 N.m load (balanced), stiffness harmonic
s_1 = 0.2, from zero deflection: the teeth part and hit again in the first milliseconds (contact changes), then
settle into mesh vibration.

Three master variants, each at each step h (gearfmu.cosim.run):
  * "sequential+a": the mesh steps first and hands its step-averaged torques to the shafts for the same step; the
    shafts' accelerations (at the start of the step: from the previous step's torques) go to the mesh as the speed
    inputs' derivatives (fmi2SetRealInputDerivatives), so it extrapolates the speeds linearly (the angles are
    linear in either case, with the speeds as slopes);
  * "sequential": the same without derivatives (speeds constant over a step);
  * "gauss-seidel": every FMU steps from the same exchanged values (no feedthrough here, so this is what a
    Jacobi master such as libcosim or fmpy's SSP simulation does): the shafts use the previous step's torque.
The errors are the largest differences over the run of w_1, w_2 and dte (the dynamic transmission error), with the
observed orders (slope of log error over log h). A second run checks power across the interface: with no damping,
no excitation and no backlash (a linear two-inertia oscillator), the total energy of shafts and mesh spring must not
drift. Writes DIR/mesh_coupling.png and DIR/mesh_coupling.json and prints the tables.

What is not explored: other operating points (rattling at light load, where the error depends on where contact
changes fall), variable steps, other inertia ratios, and engines other than gearfmu's master for the sequential
scheme (libcosim and fmpy step all FMUs from the same values; their result is the "gauss-seidel" column).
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

from gearfmu.cosim import Component, Connection, System, run  # noqa: E402
from gearfmu.fmi.build import fmu_path  # noqa: E402
from gearfmu.fmi.fmu import FMUError, GearFMU  # noqa: E402

#: The gear (SpurGearPair names; the mesh shares every parameter but the initial state and the torques).
GEAR = {"I_1": 0.0015, "I_2": 0.025, "s_1": 0.2}
CASE = {"w_1_0": 100.0, "w_2_0": 50.0, "tau_1": 20.0, "tau_2": 40.0}
#: The linear, undamped case of the energy check.
LINEAR = {"I_1": 0.0015, "I_2": 0.025, "s_1": 0.0, "xi": 0.0, "e_a": 0.0, "backlash": 0.0, "gamma": 0.0}
LINEAR_CASE = {"w_1_0": 100.0, "w_2_0": 49.9, "tau_1": 0.0, "tau_2": 0.0}
STEPS = (16e-6, 8e-6, 4e-6, 2e-6, 1e-6)
VARIANTS = {"sequential+a": ("sequential", True), "sequential": ("sequential", False),
            "gauss-seidel": ("gauss-seidel", False)}
RECORD_PAIR = ["w_1", "w_2", "dte"]


def reference(gear: dict, case: dict, t_end: float, h: float) -> tuple[float, np.ndarray]:
    """SpurGearPair sampled every h: the wheel's start angle and rows (w_1, w_2, dte)."""
    with GearFMU(fmu_path("SpurGearPair")) as g:
        g.setup({**gear, **case, "rtol": 1e-12, "atol": 1e-14})
        phi_2_0 = float(g.get(["phi_2"])[0])
        n = int(round(t_end / h))
        rows = [g.get(RECORD_PAIR)]
        for k in range(1, n + 1):
            g.advance_to(k * h)
            rows.append(g.get(RECORD_PAIR))
    return phi_2_0, np.array(rows)


def coupled_system(gear: dict, case: dict, phi_2_0: float, derivatives: bool) -> System:
    """Inertia -> SpurGearMeshCoupling -> Inertia with the gear's inertias, start speeds and torques."""
    a = "domega" if derivatives else None
    pinion = {"J": gear["I_1"], "w_0": case["w_1_0"], "tau_b": case["tau_1"]}
    wheel = {"J": gear["I_2"], "w_0": case["w_2_0"], "phi_0": phi_2_0, "tau_b": -case["tau_2"]}
    return System(
        [Component("pinion", fmu_path("Inertia"), pinion),
         Component("mesh", fmu_path("SpurGearMeshCoupling"), dict(gear)),
         Component("wheel", fmu_path("Inertia"), wheel)],
        [Connection("pinion", "phi", "mesh", "phi_1"), Connection("pinion", "omega", "mesh", "w_1", a),
         Connection("wheel", "phi", "mesh", "phi_2"), Connection("wheel", "omega", "mesh", "w_2", a),
         Connection("mesh", "tau_1", "pinion", "tau_a"), Connection("mesh", "tau_2", "wheel", "tau_a")])


def coupled(gear: dict, case: dict, phi_2_0: float, t_end: float, h: float, variant: str) -> np.ndarray:
    """Run one variant coupled; return rows (w_1, w_2, dte) at the communication points."""
    scheme, derivatives = VARIANTS[variant]
    res = run(coupled_system(gear, case, phi_2_0, derivatives), t_end, h,
              {"pinion": ["omega"], "wheel": ["omega"], "mesh": ["dte"]}, scheme=scheme,
              sequence=["mesh", "pinion", "wheel"])
    return np.column_stack([res["pinion.omega"], res["wheel.omega"], res["mesh.dte"]])


def order(steps: list[float], errs: list[float]) -> float:
    """Least-squares slope of log error over log step."""
    return float(np.polyfit(np.log(steps), np.log(errs), 1)[0])


def convergence(t_end: float, steps: tuple[float, ...]) -> dict:
    """Largest errors of each variant at each step against SpurGearPair."""
    study: dict = {"t_end": t_end, "gear": GEAR, "case": CASE, "variants": {}}
    refs, ref_seconds = {}, {}
    for h in steps:
        t0 = time.perf_counter()
        refs[h] = reference(GEAR, CASE, t_end, h)
        ref_seconds[h] = time.perf_counter() - t0
    study["reference_seconds"] = [ref_seconds[h] for h in steps]
    for variant in VARIANTS:
        rows = []
        for h in steps:
            phi_2_0, ref = refs[h]
            t0 = time.perf_counter()
            got = coupled(GEAR, CASE, phi_2_0, t_end, h, variant)
            seconds = time.perf_counter() - t0
            err = np.abs(got - ref).max(axis=0)
            rows.append({"step": h, "w_1": float(err[0]), "w_2": float(err[1]), "dte": float(err[2]),
                         "seconds": seconds})
        study["variants"][variant] = rows
        study[f"order_{variant}"] = {k: order([r["step"] for r in rows], [r[k] for r in rows])
                                     for k in ("w_1", "w_2", "dte")}
    study["dte_max"] = float(np.abs(refs[steps[-1]][1][:, 2]).max())
    return study


#: Base radii of the default gear (module 5 mm, z1 = 20, z2 = 40, alpha = 20 deg): r_b = module z cos(alpha) / 2.
RB = tuple(0.005 * z * np.cos(np.radians(20.0)) / 2 for z in (20, 40))


def energy_drift(t_end: float, h: float) -> dict:
    """Linear undamped oscillator through the coupling: relative error of its vibration energy.

    The shafts' kinetic energy splits into the rigid rotation (constant: no external torque) and the relative
    motion on the line of action, 1/2 m_e v^2 with v = r_b1 w_1 - r_b2 w_2; with the spring's 1/2 k x^2 that is
    the energy the mesh exchanges, and what must not drift.
    """
    phi_2_0, _ = reference(LINEAR, LINEAR_CASE, h, h)
    m1, m2 = LINEAR["I_1"] / RB[0] ** 2, LINEAR["I_2"] / RB[1] ** 2
    m_e = m1 * m2 / (m1 + m2)
    out = {}
    for variant in VARIANTS:
        scheme, derivatives = VARIANTS[variant]
        try:
            res = run(coupled_system(LINEAR, LINEAR_CASE, phi_2_0, derivatives), t_end, h,
                      {"pinion": ["omega"], "wheel": ["omega"], "mesh": ["dte", "k_mesh"]}, scheme=scheme,
                      sequence=["mesh", "pinion", "wheel"])
        except FMUError as exc:  # the motion grew until an FMU refused a step
            out[variant] = {"diverged": str(exc).splitlines()[0]}
            continue
        v = RB[0] * res["pinion.omega"] - RB[1] * res["wheel.omega"]
        e = 0.5 * m_e * v ** 2 + 0.5 * res["mesh.k_mesh"] * res["mesh.dte"] ** 2
        rel = np.abs(e / e[0] - 1.0)
        out[variant] = {"max": float(rel.max()), "last_tenth": float(rel[-len(rel) // 10:].max()),
                        "first_tenth": float(rel[: len(rel) // 10].max())}
    return out


def linear_maps(omega_h: float) -> dict:
    """Step maps of an undamped linear mesh (Omega = h omega_n, unit step and mass): determinant and spectral radius.

    Sequential: state (x, v), the mesh averages k (x + v h / 2) over the step, the shafts step exactly with it.
    Jacobi: state (x, v, F_prev), the shafts step with the previous step's average, the mesh computes the next.
    """
    k = omega_h ** 2
    sequential = np.array([[1 - k / 2, 1 - k / 4], [-k, 1 - k / 2]])
    jacobi = np.array([[1.0, 1.0, -0.5], [0.0, 1.0, -1.0], [k, k / 2, 0.0]])
    return {name: {"det": float(np.linalg.det(m)), "spectral_radius": float(max(abs(np.linalg.eigvals(m))))}
            for name, m in (("sequential", sequential), ("jacobi", jacobi))}


def figure(study: dict, out: Path) -> Path:
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for variant, style in zip(VARIANTS, ("o-", "s--", "^:"), strict=True):
        rows = study["variants"][variant]
        hs = [r["step"] * 1e6 for r in rows]
        axes[0].loglog(hs, [r["w_1"] for r in rows], style, label=variant)
        axes[1].loglog(hs, [r["dte"] * 1e6 for r in rows], style, label=variant)
    axes[0].set(xlabel="communication step h (µs)", ylabel="max |Δω1| (rad/s)", title="pinion speed")
    axes[1].set(xlabel="communication step h (µs)", ylabel="max |Δdte| (µm)", title="transmission error")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle(f"SpurGearMeshCoupling + 2 Inertia FMUs vs SpurGearPair, {study['t_end'] * 1e3:g} ms")
    fig.tight_layout()
    path = out / "mesh_coupling.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="out", help="output directory (default: out)")
    p.add_argument("--quick", action="store_true", help="three steps over 5 ms (a few seconds)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = STEPS[1:4] if args.quick else STEPS
    t_end = 0.005 if args.quick else 0.01
    start = time.perf_counter()
    study = convergence(t_end, steps)
    study["energy_t_end"] = 0.005 if args.quick else 0.05
    study["energy"] = energy_drift(study["energy_t_end"], 4e-6)
    m1, m2 = LINEAR["I_1"] / RB[0] ** 2, LINEAR["I_2"] / RB[1] ** 2
    study["omega_h"] = 4e-6 * float(np.sqrt(4e8 * (m1 + m2) / (m1 * m2)))  # default k_m
    study["linear_maps"] = linear_maps(study["omega_h"])
    study["seconds"] = time.perf_counter() - start
    (out / "mesh_coupling.json").write_text(json.dumps(study, indent=1))
    print(f"coupling error against SpurGearPair (T = {t_end * 1e3:g} ms, max |dte| = {study['dte_max']:.3g} m):")
    print(f"{'h (s)':>10s} " + " ".join(f"{v + ' ' + k:>22s}" for v in VARIANTS for k in ("w_1", "dte")))
    for i, h in enumerate(steps):
        cells = [study["variants"][v][i][k] for v in VARIANTS for k in ("w_1", "dte")]
        print(f"{h:10.3g} " + " ".join(f"{c:22.3e}" for c in cells))
    times = " ".join(f"{h * 1e6:g} us: {r['seconds']:.2f} s (SpurGearPair {t:.2f} s)" for h, r, t in
                     zip(steps, study["variants"]["sequential+a"], study["reference_seconds"], strict=True))
    print(f"wall time of the sequential+a runs (3 FMUs through gearfmu.cosim.run, fmpy calls from Python): {times}")
    for v in VARIANTS:
        o = study[f"order_{v}"]
        print(f"observed order, {v}: w_1 {o['w_1']:.2f}, w_2 {o['w_2']:.2f}, dte {o['dte']:.2f}")
    print(f"vibration energy of the undamped linear case over {study['energy_t_end'] * 1e3:g} ms (relative error, "
          "h = 4 us):")
    for v, e in study["energy"].items():
        bounded = f"max {e.get('max', 0):.2e}, first tenth {e.get('first_tenth', 0):.2e}, last tenth " \
                  f"{e.get('last_tenth', 0):.2e}"
        print(f"  {v}: " + (f"diverged ({e['diverged']})" if "diverged" in e else bounded))
    maps = "; ".join(f"{k}: det {v['det']:.6f}, spectral radius {v['spectral_radius']:.6f}"
                     for k, v in study["linear_maps"].items())
    print(f"linear undamped step maps at Omega = h omega_n = {study['omega_h']:.4f} (h = 4 us): {maps}")
    print(figure(study, out))
    print(f"{study['seconds']:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
