"""The engineer's path: a gear file with units, backlash from tolerances, operating quantities in rpm, N·m and K.

:func:`load_gear` reads a TOML gear file (:data:`~gearfmu.gear.file.TEMPLATE`) into a :class:`Gear`, whose
``params(speed=..., torque=..., dT=...)`` are SpurGearMesh parameters; :mod:`~gearfmu.gear.units` parses and checks
quantities, :mod:`~gearfmu.gear.backlash` turns allowances into a backlash range. The dimensionless core is unchanged:
a gear only translates. The file's constants (``TEMPLATE``, ``MATERIALS``, ``QUANTITIES``) are importable from
here and documented in :mod:`gearfmu.gear.file`.
"""

from .backlash import Backlash, backlash_range
from .file import MATERIALS as MATERIALS
from .file import QUANTITIES as QUANTITIES
from .file import TEMPLATE as TEMPLATE
from .file import Gear, Material, load_gear, read_gear
from .units import UnitError, parse

__all__ = ["Backlash", "Gear", "Material", "UnitError", "backlash_range", "load_gear", "parse", "read_gear"]
