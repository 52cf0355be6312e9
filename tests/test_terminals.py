"""FMI 3.0 terminals: rotational flanges and heat ports in terminalsAndIcons/terminalsAndIcons.xml.

Valid against FMI 3.0's schema (shipped with fmpy), every member an input or output of the model with a kind
that fits its causality, terminals of connected components matching member by member (an output meets an input, an
outflow an inflow), and the naming table of docs/guide/drivetrain.md for the FMI 2.0 FMUs equal to what the
FMUs declare.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import fmpy
import pytest
from lxml import etree

from gearfmu.fmi.build import MODELS, fmu_path, model_dir, source_dir
from gearfmu.fmi.model import Model

README = Path(__file__).resolve().parent.parent / "docs" / "guide" / "drivetrain.md"  # the naming table
SCHEMA = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
FLANGE, HEAT = "org.gearfmu.CausalRotationalFlange", "org.gearfmu.CausalThermalPort"


def terminals(model: str) -> tuple[Model, dict[str, tuple[str, dict[str, tuple[str, str]]]]]:
    """Return the model and its terminals: name -> (kind, member -> (variable, variableKind))."""
    with zipfile.ZipFile(fmu_path(model, 3)) as z:
        root = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
        described = Model.from_xml(z.read("modelDescription.xml"))
    out = {}
    for t in root.iterfind("Terminals/Terminal"):
        members = {m.get("memberName"): (m.get("variableName"), m.get("variableKind"))
                   for m in t.iterfind("TerminalMemberVariable")}
        out[t.get("name")] = (t.get("terminalKind"), members)
    return described, out


def _with_terminals(model: str) -> None:
    """Skip a model of one's own without terminals; every model gearfmu ships has them."""
    with zipfile.ZipFile(fmu_path(model, 3)) as z:
        if "terminalsAndIcons/terminalsAndIcons.xml" in z.namelist():
            return
    assert source_dir() not in model_dir(model).parents, f"{model} is shipped without terminals"
    pytest.skip(f"{model} declares no terminals")


@pytest.mark.parametrize("model", MODELS)
def test_terminals_are_valid_against_the_fmi3_schema(model):
    _with_terminals(model)
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    with zipfile.ZipFile(fmu_path(model, 3)) as z:
        doc = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    assert schema.validate(doc), schema.error_log


@pytest.mark.parametrize("model", MODELS)
def test_every_member_is_an_input_or_output_of_a_fitting_kind(model):
    _with_terminals(model)
    described, found = terminals(model)
    assert found
    for kind, members in found.values():
        assert kind in (FLANGE, HEAT)
        assert set(members) <= ({"phi", "w", "tau"} if kind == FLANGE else {"dT", "Q_flow"})
        for member, (variable, vkind) in members.items():
            v = described.variable(variable)
            assert v.causality in ("input", "output")
            assert vkind == ("signal" if member in ("phi", "w", "dT") else vkind)
            assert vkind in (("inflow", "outflow") if member in ("tau", "Q_flow") else ("signal",))


def test_fmi2_fmus_carry_no_terminals():
    for model in MODELS:
        assert "terminalsAndIcons/terminalsAndIcons.xml" not in zipfile.ZipFile(fmu_path(model)).namelist()


@pytest.mark.parametrize("a, ta, b, tb", [
    ("Inertia", "flange_a", "SpurGearMeshCoupling", "flange_1"),
    ("Inertia", "flange_a", "SpurGearMeshCoupling", "flange_2"),
    ("DriveTorques", "motor", "SpurGearPair", "flange_1"),
    ("DriveTorques", "load", "SpurGearPair", "flange_2"),
    ("DriveTorques", "motor", "Inertia", "flange_b"),
    ("GearThermal", "heat_port", "SpurGearPair", "heat_port"),
    ("GearThermal", "heat_port", "SpurGearMeshCoupling", "heat_port"),
    ("GearThermal", "heat_port", "SpurGearMesh", "heat_port"),
])
def test_the_drivetrain_terminals_connect_member_by_member(a, ta, b, tb):
    ma, found_a = terminals(a)
    mb, found_b = terminals(b)
    kind_a, members_a = found_a[ta]
    kind_b, members_b = found_b[tb]
    assert kind_a == kind_b
    common = set(members_a) & set(members_b)
    assert common and ("tau" in common or "dT" in common)
    for member in common:
        (va, ka), (vb, kb) = members_a[member], members_b[member]
        assert {ma.variable(va).causality, mb.variable(vb).causality} == {"input", "output"}, member
        if ka != "signal":
            assert {ka, kb} == {"inflow", "outflow"}, member


def test_readme_maps_the_fmi2_names_to_the_terminals():
    text = README.read_text()
    for model in MODELS:
        _, found = terminals(model)
        for name, (kind, members) in found.items():
            short = "flange" if kind == FLANGE else "heat port"
            mapped = ", ".join(f"`{m}` = `{v}` ({k})" for m, (v, k) in members.items())
            assert f"| {model} | `{name}` | {short} | {mapped} |" in text
