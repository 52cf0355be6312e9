"""The example drivetrain: motor (DriveTorques) → SpurGearPair → load, with GearThermal closing the loop.

The mesh power loss P_loss heats the gears, dT reduces the backlash. Two cases: ``"loaded"`` (a loaded drive at
130 rad/s, far below the mesh resonance, permanent contact) and ``"rattle"`` (a light load at about 1450 rad/s, the
mesh frequency near the mesh resonance: the teeth lose contact and rattle). The thermal time scale is accelerated
(``"loaded"``: C_th = 2 J/K, hA = 0.2 W/K, tau = 10 s) so that a run of tens of seconds shows the whole heating.
"""

from __future__ import annotations

from ..cosim import Component, Connection, System
from ..fmi.build import fmu_path

__all__ = ["CASES", "RECORD", "drivetrain"]

#: The two cases: the motor's and the thermal model's parameters.
CASES: dict[str, dict[str, dict[str, float]]] = {
    "loaded": {"motor": {"tau_stall": 120.0, "w_noload": 160.0, "t_ramp": 0.5, "tau_load_0": 2.0, "c_load": 0.01},
               "thermal": {"C_th": 2.0, "hA": 0.2}},
    "rattle": {"motor": {"tau_stall": 40.0, "w_noload": 1800.0, "t_ramp": 0.5, "tau_load_0": 0.5, "c_load": 2.7e-5},
               "thermal": {"C_th": 20.0, "hA": 2.0}},
}
#: What the examples record of each component.
RECORD = {"gear": ["w_1", "w_2", "dte", "F_mesh", "P_loss", "b_eff", "contact"], "thermal": ["dT"]}


def drivetrain(case: str = "loaded") -> System:
    """Return the example system of one case: its components and connections.

    Parameters
    ----------
    case : {"loaded", "rattle"}
        The case (:data:`CASES`).

    Returns
    -------
    System
        The motor, gear and thermal components, connected both ways.
    """
    return System(
        [Component("motor", fmu_path("DriveTorques"), dict(CASES[case]["motor"])),
         Component("gear", fmu_path("SpurGearPair"), {"mu": 0.06}),
         Component("thermal", fmu_path("GearThermal"), dict(CASES[case]["thermal"]))],
        [Connection("motor", "tau_1", "gear", "tau_1"), Connection("motor", "tau_2", "gear", "tau_2"),
         Connection("gear", "w_1", "motor", "w_1"), Connection("gear", "w_2", "motor", "w_2"),
         Connection("gear", "P_loss", "thermal", "P_loss"), Connection("thermal", "dT", "gear", "dT")])
