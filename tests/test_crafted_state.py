"""A crafted FMU state (valid checksum, out-of-range fields) is refused, naming the field.

Each blob below is a real serialization with one field rewritten and its FNV-1a checksum recomputed, so the
integrity check passes and only validation can stop it. The instance that refuses it keeps running.
"""

from __future__ import annotations

import struct

import numpy as np
import pytest

from gearfmu.fmi.build import fmu_path
from gearfmu.fmi.fmu import FMUError, GearFMU

HEADER = 108  # fmu_state.h: magic, version, size, GUID, sizes, FMI state, flags, four times


def fnv1a(data: bytes) -> int:
    h = 2166136261
    for byte in data:
        h = ((h ^ byte) * 16777619) & 0xFFFFFFFF
    return h


def sizes(blob: bytes) -> tuple[int, int, int]:
    return struct.unpack_from("<3I", blob, 56)


def rewrite(blob: bytes, offset: int, value: float) -> bytes:
    """The blob with the double at `offset` replaced and the checksum made to match."""
    b = bytearray(blob)
    struct.pack_into("<d", b, offset, value)
    struct.pack_into("<I", b, len(b) - 4, fnv1a(bytes(b[:-4])))
    return bytes(b)


def var_offset(g: GearFMU, name: str) -> int:
    return HEADER + 8 * g.variable(name).value_reference


def d_offset(blob: bytes, k: int) -> int:
    n_vars, n_y, _ = sizes(blob)
    return HEADER + 8 * (n_vars + n_y + k)


def test_recomputed_checksum_is_what_the_tests_assume(gear):
    gear.setup({})
    gear.advance(1.0)
    blob = gear.save_state()
    assert struct.unpack_from("<I", blob, len(blob) - 4)[0] == fnv1a(blob[:-4])
    gear.restore_state(rewrite(blob, var_offset(gear, "x0"), 0.25))  # an admissible change is accepted


MESH_CASES = [
    # (what, where, value, the words the refusal must contain)
    ("mode out of range", ("d", 0), 7.0, "contact region = 7"),
    ("mode huge (UB as an int)", ("d", 0), 1e300, "contact region"),
    ("surface code", ("d", 9), -3.0, "contact surface = -3"),
    ("negative step size", ("d", 1), -1.0, "step size = -1"),
    ("fractional counter", ("d", 2), 2.5, "n_steps = 2.5"),
    ("negative counter", ("d", 4), -1.0, "n_events = -1"),
    ("unbounded flag", ("d", 5), 0.5, "unbounded flag = 0.5"),
    ("negative b_eff", ("d", 6), -0.2, "b_eff = -0.2"),
    ("negative damping", ("v", "xi"), -1.0, "xi = -1"),
    ("zero frequency", ("v", "omega_h"), 0.0, "omega_h = 0"),
    ("Integer parameter beyond int", ("v", "z1"), 1e10, "z1 = 1e+10 is not an Integer"),
    ("fractional Integer", ("v", "method"), 0.5, "method = 0.5"),
    ("method out of range", ("v", "method"), 5.0, "method = 5"),
    ("Integer output beyond int", ("v", "contact"), -1e12, "contact"),
    ("work limit 0", ("v", "max_steps_per_call"), 0.0, "max_steps_per_call = 0"),
]


@pytest.mark.parametrize("what, where, value, words", MESH_CASES, ids=[c[0] for c in MESH_CASES])
def test_mesh_refuses_crafted_field(gear, what, where, value, words):
    gear.setup({"s": 0.6, "dT": 40.0})
    gear.advance(10.0)
    blob = gear.save_state()
    before = gear.get(["x", "v", "b_eff"])
    offset = d_offset(blob, where[1]) if where[0] == "d" else var_offset(gear, where[1])
    with pytest.raises(FMUError) as info:
        gear.restore_state(rewrite(blob, offset, value))
    assert words in str(info.value), str(info.value)
    assert "refused" in str(info.value)
    # nothing changed, and the instance goes on
    assert np.array_equal(gear.get(["x", "v", "b_eff"]), before)
    gear.advance(1.0)


def test_mesh_combination_refused_by_prepare(gear):
    """Each field in range but together inadmissible (thermal interference): SetFMUstate refuses it."""
    gear.setup({})
    gear.advance(1.0)
    blob = gear.save_state()
    with pytest.raises(FMUError, match="thermal interference"):
        gear.restore_state(rewrite(blob, var_offset(gear, "dT"), 400.0))
    gear.advance(1.0)


def test_outputs_are_recomputed_not_restored(gear):
    """A forged output value in a blob is not reported: outputs come from the restored state."""
    gear.setup({})
    gear.advance(3.0)
    blob = gear.save_state()
    good = gear.get(["mesh_force", "b_eff"])
    forged = rewrite(blob, var_offset(gear, "mesh_force"), 123.0)
    forged = rewrite(forged, var_offset(gear, "b_eff"), 9.0)
    gear.restore_state(forged)
    assert np.array_equal(gear.get(["mesh_force", "b_eff"]), good)


PAIR_CASES = [
    ("teeth beyond int (hung before)", "z1", 1e10, "z1 = 1e+10 is not an Integer"),
    ("zero inertia", "I_1", 0.0, "I_1 = 0"),
    ("negative backlash", "backlash", -1e-4, "backlash = -0.0001"),
]


@pytest.mark.parametrize("what, name, value, words", PAIR_CASES, ids=[c[0] for c in PAIR_CASES])
def test_pair_refuses_crafted_field(what, name, value, words):
    with GearFMU(fmu_path("SpurGearPair")) as g:
        g.setup({"tau_1": 10.0, "tau_2": 20.0})
        g.advance(1e-3)
        blob = g.save_state()
        with pytest.raises(FMUError) as info:
            g.restore_state(rewrite(blob, var_offset(g, name), value))
        assert words in str(info.value), str(info.value)
        g.advance(1e-3)


def test_pair_refuses_crafted_mode():
    with GearFMU(fmu_path("SpurGearPair")) as g:
        g.setup({})
        g.advance(1e-3)
        blob = g.save_state()
        with pytest.raises(FMUError, match="contact region = 1e"):
            g.restore_state(rewrite(blob, d_offset(blob, 0), 1e200))
