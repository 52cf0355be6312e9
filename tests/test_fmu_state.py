"""FMU state get/set and serialization."""

import re
import struct

import numpy as np
import pytest
from fmpy import read_model_description

from gearfmu.fmi.fmu import FMUError

PERIOD = 2 * np.pi
OUT = ["x", "v", "lyap_sum", "lyap_sum2", "mesh_force", "b_eff", "n_steps"]


def test_capability_flags(fmu_file):
    cs = read_model_description(str(fmu_file)).coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate


def run(gear, n):
    rows = []
    for _ in range(n):
        gear.advance(PERIOD)
        rows.append(gear.get(OUT))
    return np.array(rows)


def test_get_set_state_continues_bit_identically(gear):
    gear.setup({"s": 0.6, "dT": 42.0})
    run(gear, 30)
    slave = gear._slave
    state = slave.getFMUstate()
    t = gear.time
    first = run(gear, 20)
    slave.setFMUstate(state)
    gear.time = t
    again = run(gear, 20)
    slave.freeFMUstate(state)
    assert np.array_equal(first, again)


def test_serialize_round_trip_continues_bit_identically(gear, fmu_file):
    from gearfmu.fmi.fmu import GearFMU

    gear.setup({"s": 0.75, "dT": 50.0, "x0": 0.3})
    run(gear, 40)
    blob = gear.save_state()
    first = run(gear, 25)
    # into a fresh instance of the same FMU
    with GearFMU(fmu_file, instance_name="other") as other:
        other.restore_state(blob)
        assert other.time == pytest.approx(40 * PERIOD)
        again = run(other, 25)
    assert np.array_equal(first, again)
    # and back into the original, after it moved on
    gear.restore_state(blob)
    assert np.array_equal(run(gear, 25), first)


def test_blob_is_versioned_and_explicit(gear):
    gear.setup({})
    blob = gear.save_state()
    assert blob[:8] == b"GEARFMU\0"
    version, size = struct.unpack_from("<II", blob, 8)
    assert version == 2 and size == len(blob)
    assert gear.model.guid.encode() in blob[16:56]


def corrupt(blob, i):
    b = bytearray(blob)
    b[i] ^= 0x5A
    return bytes(b)


BAD = {
    "truncated": lambda b: b[:-1],
    "truncated header": lambda b: b[:20],
    "empty": lambda b: b"",
    "foreign": lambda b: b"PK\x03\x04" + bytes(200),
    "bad magic": lambda b: corrupt(b, 0),
    "other version": lambda b: b[:8] + struct.pack("<I", 99) + b[12:],
    "flipped value byte": lambda b: corrupt(b, 200),
    "flipped checksum": lambda b: corrupt(b, len(b) - 1),
    "other guid": lambda b: b[:17] + b"0" + b[18:],
    "appended": lambda b: b + b"\0",
}

EXPECT = {
    "truncated": "truncated",
    "truncated header": "truncated",
    "empty": "truncated",
    "foreign": "magic",
    "bad magic": "magic",
    "other version": "version",
    "flipped value byte": "corrupted",
    "flipped checksum": "corrupted",
    "other guid": "belongs to model",
    "appended": "bytes",
}


@pytest.mark.parametrize("kind", list(BAD))
def test_bad_blob_is_rejected_with_a_message_and_loses_nothing(gear, kind):
    gear.setup({"s": 0.3})
    run(gear, 5)
    blob = gear.save_state()
    reference = run(gear, 3)
    gear.restore_state(blob)
    with pytest.raises(FMUError) as info:
        gear.restore_state(BAD[kind](blob))
    assert EXPECT[kind] in str(info.value)
    # the instance is untouched and continues exactly as before
    assert np.array_equal(run(gear, 3), reference)


# ---- states saved by earlier releases -----------------------------------------------

DATA = __import__("pathlib").Path(__file__).resolve().parent / "data"


def test_a_state_of_an_incompatible_earlier_release_is_refused_naming_both_versions(gear):
    """SpurGearMesh 2.0.0 put module, b_c and delta_b into m: a 1.2.0 blob (mm values) must not restore."""
    blob = (DATA / "SpurGearMesh-1.2.0.state").read_bytes()  # written by the 1.2.0 build (tests/data/README.md)
    gear.setup({"s": 0.3})
    run(gear, 2)
    reference = gear.save_state()
    with pytest.raises(FMUError) as info:
        gear.restore_state(blob)
    text = str(info.value)
    assert "saved by SpurGearMesh 1.2.0" in text and f"this FMU is SpurGearMesh {gear.model.version}" in text
    assert "in m since 2.0.0" in text
    assert gear.save_state() == reference  # nothing lost


def test_a_state_of_2_0_0_is_refused_naming_both_versions(gear):
    """SpurGearMesh 2.1.0 added the tangents parameter: a 2.0.0 state holds one variable less."""
    blob = (DATA / "SpurGearMesh-2.0.0.state").read_bytes()
    gear.setup({"s": 0.3})
    reference = gear.save_state()
    with pytest.raises(FMUError, match=r"saved by SpurGearMesh 2\.0\.0; this FMU is SpurGearMesh 2\.\d\.\d.*tangents"):
        gear.restore_state(blob)
    assert gear.save_state() == reference  # nothing lost


def test_a_state_of_a_compatible_earlier_release_restores_and_continues():
    """SpurGearPair 1.2.0 changed behaviour (the tolerance rule), not its state: a 1.1.0 blob restores."""
    import json

    from gearfmu.fmi.build import fmu_path
    from gearfmu.fmi.fmu import GearFMU

    saved = json.loads((DATA / "SpurGearPair-1.1.0.json").read_text())
    with GearFMU(fmu_path("SpurGearPair")) as g:
        assert g.model.version == "1.6.0"
        g.setup(saved["params"])
        g.restore_state((DATA / "SpurGearPair-1.1.0.state").read_bytes())
        names = list(saved["outputs"])
        assert g.time == saved["time"] and list(g.get(names)) == list(saved["outputs"].values())
        g.advance(1e-4)
        assert list(g.get(names)) == pytest.approx(list(saved["after_step_1e-4"].values()), rel=1e-12, abs=1e-15)


def test_a_state_of_another_model_names_this_model_and_version(gear):
    version = re.escape(gear.model.version)
    with pytest.raises(FMUError, match=rf"belongs to model \{{a063730e.* \(SpurGearMesh {version}\)"):
        gear.restore_state((DATA / "SpurGearPair-1.1.0.state").read_bytes())


def as_release(blob: bytes, guid: bytes, n_vars: int) -> bytes:
    """The blob an earlier release with ``n_vars`` variables (a prefix of today's) would have written."""
    import struct

    header, values = 108, 8
    now = struct.unpack_from("<I", blob, 56)[0]
    cut = bytearray(blob[:header + values * n_vars] + blob[header + values * now:-4] + b"\0\0\0\0")
    cut[16:16 + len(guid)] = guid
    struct.pack_into("<I", cut, 12, len(cut))
    struct.pack_into("<I", cut, 56, n_vars)
    h = 2166136261  # FNV-1a over everything before the checksum
    for byte in bytes(cut[:-4]):
        h = ((h ^ byte) * 16777619) & 0xFFFFFFFF
    struct.pack_into("<I", cut, len(cut) - 4, h)
    return bytes(cut)


SGM_2_1_0, SGM_2_2_0 = b"{c3a8e41d-7b25-4f96-8d0e-2e5b9a17f604}", b"{34b459e9-da8a-4eff-9d20-b65053df4b22}"
SGM_VARS_2_2 = 40  # before 2.3.0 appended der(v), gap_drive and gap_back


@pytest.mark.parametrize("guid", [SGM_2_1_0, SGM_2_2_0])
def test_a_state_of_2_1_0_or_2_2_0_restores(gear, guid):
    """2.1.1 only refined grids 2.1.0 refused, 2.2.0 conformed the state machine, 2.3.0 appended the Model Exchange
    variables: a state of 2.1.0 or 2.2.0 (40 variables) restores, the appended ones computed from it."""
    gear.setup({"s": 0.3})
    gear.advance(10.0)
    blob = as_release(gear.save_state(), guid, SGM_VARS_2_2)
    x, acc = gear.get(["x", "der(v)"])
    gear.advance(5.0)
    gear.restore_state(blob)
    assert list(gear.get(["x", "der(v)"])) == [x, acc]
