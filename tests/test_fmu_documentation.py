"""Inside every FMU: documentation/index.html from the model table, the licence, the filled metadata."""

from __future__ import annotations

import html
import subprocess
import sys
import zipfile
from html.parser import HTMLParser
from importlib.metadata import metadata

import pytest
from fmpy import read_model_description

import gearfmu
from gearfmu.fmi.build import MODELS, fmu_path, license_file
from gearfmu.fmi.documentation import about
from gearfmu.fmi.model import Model

VOID = {"meta", "br", "hr", "img", "link", "input"}


class _Page(HTMLParser):
    """Collects table rows and checks that every opened element is closed in order."""

    def __init__(self) -> None:
        super().__init__()
        self.open: list[str] = []
        self.rows: list[list[str]] = []
        self.cell: list[str] | None = None
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag in VOID:
            return
        self.open.append(tag)
        if tag == "tr":
            self.rows.append([])
        if tag in ("td", "th"):
            self.cell = []
        if tag == "a":
            self.links.append(dict(attrs)["href"])

    def handle_endtag(self, tag):
        assert self.open and self.open[-1] == tag, (tag, self.open)
        self.open.pop()
        if tag in ("td", "th"):
            self.rows[-1].append("".join(self.cell or []))
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell.append(data)


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_the_fmu_carries_its_documentation_and_licence(model, fmi):
    fmu = fmu_path(model, fmi)
    with zipfile.ZipFile(fmu) as z:
        page = z.read("documentation/index.html").decode()
        licence = z.read("documentation/licenses/LICENSE.txt")
        described = Model.from_xml(z.read("modelDescription.xml"))
    assert licence == license_file().read_bytes()
    parser = _Page()
    parser.feed(page)
    parser.close()
    assert parser.open == []
    assert "licenses/LICENSE.txt" in parser.links
    table = {row[0]: row for row in parser.rows[1:]}
    assert list(table) == list(described.variables)  # every variable, in value-reference order
    for name, v in described.variables.items():
        row = table[name]
        assert row[1:6] == [str(v.value_reference), v.causality, v.variability, v.type, v.unit or ""]
        assert row[9] == v.description
    start, stop, step = described.experiment
    assert f"stop time {stop:.10g}" in page and f"communication step {step:.10g}" in page
    for line in about(model).equations:
        assert html.escape(line) in page
    assert f"{model} {described.version}" in page and f"gearfmu {gearfmu.__version__}" in page


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_the_model_description_names_author_version_copyright_licence_and_tool(model, fmi):
    md = read_model_description(str(fmu_path(model, fmi)))
    assert md.author == "the gearfmu developers"
    assert md.version and md.version[0].isdigit()
    assert md.copyright == "Copyright (c) 2026 the gearfmu developers"
    assert md.license.startswith("MIT License")
    assert md.generationTool == f"gearfmu {gearfmu.__version__}"


def test_fmpy_info_shows_the_generation_tool():
    out = subprocess.run([sys.executable, "-m", "fmpy.command_line", "info", str(fmu_path("SpurGearMesh"))],
                         capture_output=True, text=True)
    if out.returncode != 0:  # fmpy's entry point moved between versions
        out = subprocess.run(["fmpy", "info", str(fmu_path("SpurGearMesh"))], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert f"gearfmu {gearfmu.__version__}" in out.stdout


def test_the_package_names_its_licence():
    meta = metadata("gearfmu")
    assert meta.get("License-Expression") == "MIT" or meta.get("License") == "MIT"
    assert license_file().read_text().startswith("MIT License")
