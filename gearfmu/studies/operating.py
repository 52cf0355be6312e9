"""The two example gears of the operating maps and the tolerance study, and where their backlash closes.

``"paper"``: m = 5 mm, z = 20/40, face 20 mm, I1 = 0.0015, I2 = 0.025 kg m², 80 N·m, backlash 0.2 mm, error
10 µm, b_c = 0.1 mm (the mesh-stiffness example); ``"second"``: m = 4 mm, z = 25/50, face 15 mm, I1 = 0.001,
I2 = 0.012 kg m², 40 N·m (the "your own gear" example of the guide).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ..fmi.build import fmu_path
from ..fmi.fmu import FMUError, GearFMU
from ..stiffness import GearPair

__all__ = ["GEARS", "LOADS", "NOMINAL_DT", "RPM", "thermal_limit"]

#: The gears: geometry, inertias (kg m²), nominal speed (rad/s) and torque (N·m), b_c, error and backlash (m).
GEARS: dict[str, dict[str, Any]] = {
    "paper": {"pair": GearPair(module=0.005, z1=20, z2=40, face_width=0.020), "I1": 0.0015, "I2": 0.025,
              "speed": 130.0, "torque": 80.0, "b_c": 1e-4, "error": 1e-5, "backlash": 2e-4},
    "second": {"pair": GearPair(module=0.004, z1=25, z2=50, face_width=0.015), "I1": 0.001, "I2": 0.012,
               "speed": 150.0, "torque": 40.0, "b_c": 1e-4, "error": 1e-5, "backlash": 2e-4},
}
#: The three load torques, as multiples of the gear's nominal one.
LOADS = (0.5, 1.0, 2.0)
#: rad/s per rpm.
RPM = 2 * np.pi / 60
#: The nominal temperature rise (K).
NOMINAL_DT = 50.0


def thermal_limit(params: Mapping[str, float]) -> float:
    """Return the dT at which the backlash closes (b' = 0), where the FMU starts to refuse (bisection on it).

    Parameters
    ----------
    params : mapping
        SpurGearMesh's parameters.

    Returns
    -------
    float
        The largest dT the FMU accepts (K), to 60 bisections of [0, 1e4].
    """
    lo, hi = 0.0, 1e4
    with GearFMU(fmu_path("SpurGearMesh")) as g:
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            try:
                g.setup(g.model.resolve({**params, "dT": mid}))
                lo = mid
            except FMUError:
                hi = mid
    return lo
