"""The SSP packages write_ssp writes, validated by pyssp-standard (an SSP library someone else wrote).

Both parameter forms: inline ssv:ParameterSet bindings and resources/<component>.ssv files. A broken description or
parameter file is refused by the same check.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest

pyssp = pytest.importorskip("pyssp_standard", reason="pyssp-standard is in the test extra (pip install '.[test]')")
import xmlschema  # noqa: E402  (a dependency of pyssp-standard)
from pyssp_standard.ssd import SSD  # noqa: E402
from pyssp_standard.ssv import SSV  # noqa: E402

from gearfmu.cosim import write_ssp  # noqa: E402
from gearfmu.studies.drivetrain import drivetrain  # noqa: E402


def _unpacked(ssp: Path, into: Path) -> Path:
    with zipfile.ZipFile(ssp) as z:
        z.extractall(into)
    return into


@pytest.mark.parametrize("parameters", ["inline", "ssv"])
def test_every_package_is_valid_ssp_for_pyssp_standard(tmp_path, parameters):
    ssp = write_ssp(drivetrain("loaded"), tmp_path / "d.ssp", "drivetrain", stop_time=1.0, step=1e-3,
                    parameters=parameters)
    root = _unpacked(ssp, tmp_path / "unzipped")
    ssd = SSD(root / "SystemStructure.ssd")
    ssd.__check_compliance__()  # raises where the description is not schema-valid
    assert {c.name for c in ssd.system.elements} >= {"gear", "thermal"}
    ssvs = sorted((root / "resources").glob("*.ssv"))
    assert bool(ssvs) == (parameters == "ssv")
    for f in ssvs:
        SSV(f).__check_compliance__()
    assert len(ssd.connections()) > 0


def test_a_broken_description_or_parameter_file_is_refused(tmp_path):
    ssp = write_ssp(drivetrain("loaded"), tmp_path / "d.ssp", "drivetrain", stop_time=1.0, step=1e-3, parameters="ssv")
    root = _unpacked(ssp, tmp_path / "unzipped")
    ssd_file = root / "SystemStructure.ssd"
    ssd_file.write_text(ssd_file.read_text().replace("<ssd:Connections>", "<ssd:Connections><ssd:Bogus/>", 1))
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        SSD(ssd_file).__check_compliance__()
    ssv = sorted((root / "resources").glob("*.ssv"))[0]
    ssv.write_text(ssv.read_text().replace("<ssv:Real ", "<ssv:Real bogus=\"1\" ", 1))
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        SSV(ssv).__check_compliance__()
