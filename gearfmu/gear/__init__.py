"""The engineer's path: a gear file with units, backlash from tolerances, operating quantities in rpm, N·m and K.

:func:`load_gear` reads a TOML gear file (:data:`~gearfmu.gear.file.TEMPLATE`) into a :class:`Gear`, whose
``params(speed=..., torque=..., dT=...)`` are SpurGearMesh parameters; :mod:`~gearfmu.gear.units` parses and checks
quantities, :mod:`~gearfmu.gear.backlash` turns allowances into a backlash range. The dimensionless core is unchanged:
a gear only translates.
"""

from .backlash import Backlash, backlash_range
from .file import MATERIALS, QUANTITIES, TEMPLATE, Gear, Material, load_gear, read_gear
from .units import UnitError, parse

__all__ = ["MATERIALS", "QUANTITIES", "TEMPLATE", "Backlash", "Gear", "Material", "UnitError", "backlash_range",
           "load_gear", "parse", "read_gear"]
