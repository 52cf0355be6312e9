"""FMI-LS-REF (github modelica/fmi-ls-ref) in every FMI 3.0 FMU: the experiment and its reference result.

The manifest validates against the layered standard's own schema (tests/data/fmi-ls-ref, its by-URL imports mapped
to fmpy's FMI 3.0 schemas, offline); every file it names is in the archive; the FMU run on that experiment meets
that reference; a broken manifest is refused.
"""

from __future__ import annotations

import io
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest
import xmlschema

from gearfmu.fmi.build import MODELS, fmu_path
from gearfmu.fmi.cross_check import LS_REF_DIR, case_of, simulate_case

SCHEMA = Path(__file__).resolve().parent / "data" / "fmi-ls-ref" / "fmi3LayeredStandardReferenceManifest.xsd"
FMI3 = Path(fmpy.__file__).resolve().parent / "schema" / "fmi3"


def _offline(url: str) -> str:
    """Map the schema's by-URL imports (github raw fmi-standard/schema/...) to fmpy's local FMI 3.0 schemas."""
    name = url.rsplit("/", 1)[-1]
    return (FMI3 / name).as_uri() if url.startswith("http") and (FMI3 / name).is_file() else url


@pytest.fixture(scope="module")
def schema():
    return xmlschema.XMLSchema(str(SCHEMA), uri_mapper=_offline)


@pytest.mark.parametrize("model", MODELS)
def test_every_fmi3_fmu_carries_its_experiment_and_reference(schema, model, tmp_path):
    fmu = fmu_path(model, fmi=3)
    with zipfile.ZipFile(fmu) as z:
        manifest = z.read(f"{LS_REF_DIR}/fmi-ls-manifest.xml")
        schema.validate(io.BytesIO(manifest))
        names = set(z.namelist())
        related = schema.to_dict(io.BytesIO(manifest))["Related"]
        for r in related:
            assert f"{LS_REF_DIR}/{r['@source']}" in names, r
        ref_text = z.read(f"{LS_REF_DIR}/{model}_ref.csv").decode()
    assert {r["@role"] for r in related} >= {"experiment/validation", "result"}
    (tmp_path / "ref.csv").write_text(ref_text)
    ref = np.genfromtxt(tmp_path / "ref.csv", delimiter=",", names=True)
    res = simulate_case(fmu, model)  # the FMI 3.0 Co-Simulation FMU on the experiment it carries
    case = case_of(model)
    for name in case.outputs:
        err = float(np.max(np.abs(res[name] - ref[name]))) / max(1.0, float(np.max(np.abs(ref[name]))))
        assert err <= case.tolerance, f"{model}.{name}: {err:.3g}"


def test_a_broken_manifest_is_refused(schema):
    with zipfile.ZipFile(fmu_path("SpurGearMesh", fmi=3)) as z:
        text = z.read(f"{LS_REF_DIR}/fmi-ls-manifest.xml").decode()
    for broken in (text.replace('role="result"', 'role="results"'),
                   text.replace("org.fmi-standard.fmi-ls-ref", "org.example.other"),
                   text.replace(' source="SpurGearMesh_ref.csv"', "")):
        assert broken != text
        with pytest.raises(xmlschema.XMLSchemaValidationError):
            schema.validate(io.BytesIO(broken.encode()))
