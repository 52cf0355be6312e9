"""SpurGearMesh's two integrators against each other and against scipy: the figures of docs/integrators.md.

    python scenarios/integrator_check.py

Prints (1) the semi-analytic integrator (method = 0) against DOP853 (method = 1, rtol 1e-12) on periodic
cases: largest differences of 20 section points and of the exponents, and lambda_1 + lambda_2 + 2 xi;
(2) a grazing orbit whose excursions out of contact last 0.016 (3e-6 deep) inside one 0.39-long sub-interval:
both methods and scipy with steps <= 0.002 over 5 periods from the same state, with the switchings each saw;
(3) the error of x over 50 periods against scipy at rtol 1e-12 (semi-analytic, DOP853 at its default 1e-9).
"""

import numpy as np

from gearfmu.analysis.runs.record import record
from gearfmu.fmi.fmu import GearFMU
from gearfmu.fmi.model import MESH
from gearfmu.reference import reference_orbit

T = 2 * np.pi
TIGHT = {MESH.rtol: 1e-12, "atol": 1e-14}
PERIODIC = {
    "paper": {},
    "s = 0.3, s2 = 0.1, s3 = 0.05, phi_h = 0.7": {MESH.s: 0.3, MESH.s2: 0.1, MESH.s3: 0.05, MESH.phi_h: 0.7},
    "omega_h = 0.7": {MESH.omega_h: 0.7},
    "omega_h = 1.6, s = 0.2": {MESH.omega_h: 1.6, MESH.s: 0.2},
    "b' = 0": {MESH.b: 0.0, MESH.dT: 0.0},
    "F_h = 0": {MESH.F_h: 0.0},
    "dT = 150 K, s = 0.2": {MESH.dT: 150.0, MESH.s: 0.2},
    "grazing, F_h = 3.3e-4": {MESH.F_h: 3.3e-4},
    "short excursions, F_h = 8e-4": {MESH.F_h: 8e-4},
}


def periodic_cases(g: GearFMU) -> None:
    print("(1) semi-analytic vs DOP853 (rtol 1e-12), 200 transient + 20 recorded periods")
    print(f"    {'case':44s} {'max |dP|':>9s} {'max |dlam|':>10s} {'lam1+lam2+2xi':>14s}")
    for name, p in PERIODIC.items():
        sa, dop = (record(g, {**p, **TIGHT, MESH.method: m}, 200, 20) for m in (0, 1))
        xi = g.model.resolve(p)[MESH.xi]
        print(f"    {name:44s} {np.max(np.abs(sa.points - dop.points)):9.1e} "
              f"{np.max(np.abs(sa.exponents - dop.exponents)):10.1e} {sa.exponents.sum() + 2 * xi:14.1e}")


def grazing(g: GearFMU) -> None:
    p0 = {MESH.F_h: 3.4e-4}
    g.setup(p0)
    g.advance_to(300 * T)
    x0, v0 = g.get(["x", "v"])
    p = g.model.resolve({**p0, MESH.x0: float(x0), MESH.v0: float(v0)})
    ref = reference_orbit(p, np.arange(6) * T, max_step=0.002)[-1]
    print("(2) grazing orbit, F_h = 3.4e-4, 5 periods from the same state; scipy DOP853 rtol 1e-12, steps <= 0.002")
    for m, extra in ((0, {}), (1, {MESH.rtol: 1e-9}), (1, TIGHT)):
        g.setup({**p, **extra, MESH.method: m})
        for k in range(1, 6):
            g.advance_to(k * T)
        state = g.get(["x", "v"])
        label = "semi-analytic" if m == 0 else f"DOP853 rtol {g.model.resolve(extra)[MESH.rtol]:g}"
        print(f"    {label:22s} |state - scipy| = {np.max(np.abs(state - ref)):.1e}, "
              f"switchings {int(g.get(['n_events'])[0])} (10 in 5 periods)")


def accuracy(g: GearFMU) -> None:
    print("(3) max |x - scipy (rtol 1e-12)| over 50 periods")
    for name, case in (("paper", {}),
                       ("two-flank impacts", {MESH.s: 0.45, MESH.b: 0.5, MESH.dT: 0.0, MESH.x0: 0.6, MESH.v0: -0.5})):
        p = g.model.resolve(case)
        ref = reference_orbit(p, np.arange(51) * T)
        out = []
        for extra in ({MESH.method: 0}, {MESH.method: 1, MESH.rtol: 1e-9}):
            g.setup({**case, **extra})
            xs = [g.get(["x"])[0]]
            for k in range(1, 51):
                g.advance_to(k * T)
                xs.append(g.get(["x"])[0])
            out.append(np.max(np.abs(np.array(xs) - ref[:, 0])))
        print(f"    {name:20s} semi-analytic {out[0]:.1e}   DOP853 (rtol 1e-9) {out[1]:.1e}")


def main() -> None:
    with GearFMU() as g:
        periodic_cases(g)
        grazing(g)
        accuracy(g)


if __name__ == "__main__":
    main()
