"""The documentation every FMU carries: ``documentation/index.html`` and ``documentation/licenses/``.

The page is generated at build time from the model description that the C variable table wrote (every variable
with causality, variability, unit, start value, range and meaning; the default experiment; the model's version
and instantiation token), together with a short account of each model kept here: what it is, its equations in
words and symbols, how the FMU integrates them and where that has limits, and how to cite it. FMI 2.0 §2.4 and
FMI 3.0 §2.5 name ``documentation/index.html`` as the entry point and ``documentation/licenses/`` as the place
of the licence texts.
"""

from __future__ import annotations

import html
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from .model import Model, Variable
from .sources import model_dir

__all__ = ["ABOUT_SECTIONS", "VARIABLE_COLUMNS", "About", "about", "documentation_page", "variable_rows"]


@dataclass(frozen=True)
class About:
    """What a model is, beyond its variable table.

    Attributes
    ----------
    summary : str
        One paragraph: what the model represents and how it is meant to be connected.
    equations : tuple of str
        The model's equations, one per line, in plain text with Unicode symbols.
    words : str
        The equations in words: what each term means.
    integration : str
        How the FMU advances them, and the limits of that (work limit, refused steps, tolerances).
    """

    summary: str
    equations: tuple[str, ...]
    words: str
    integration: str


_PAPER = ("“Nonlinear dynamics analysis of multifactor low-speed heavy-load gear system with temperature effect "
          "considered”")

def about(model: str) -> About:
    """Return what ``fmu_src/models/<Model>/about.md`` says of a model.

    The file has four sections, ``## Summary``, ``## Equations`` (one per line in a fenced block), ``## In words``
    and ``## Integration``; the prose of each is one paragraph (its line breaks are spaces).

    Parameters
    ----------
    model : str
        A model name (:func:`gearfmu.fmi.sources.model_dirs`).

    Returns
    -------
    About
        Its four parts.

    Raises
    ------
    ValueError
        The file lacks a section (the message names it and the file).
    """
    path = model_dir(model) / "about.md"
    sections: dict[str, list[str]] = {}
    current = None
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("## "):
            current = sections.setdefault(line[3:].strip(), [])
        elif current is not None:
            current.append(line)
    missing = [k for k in ABOUT_SECTIONS if k not in sections]
    if missing:
        raise ValueError(f"{path} has no section {', '.join('## ' + k for k in missing)}")

    def prose(name: str) -> str:
        return " ".join(" ".join(sections[name]).split())

    equations = tuple(line for line in sections["Equations"] if line.strip() and not line.startswith("```"))
    return About(prose("Summary"), equations, prose("In words"), prose("Integration"))


#: The sections of a model's ``about.md``, in order.
ABOUT_SECTIONS: tuple[str, ...] = ("Summary", "Equations", "In words", "Integration")


#: The columns of a model's variable table, in the FMU's ``documentation/index.html`` and on the site.
VARIABLE_COLUMNS = ("name", "value reference", "causality", "variability", "type", "unit", "start", "min", "max",
                    "meaning")


def _cell(text: object) -> str:
    return f"<td>{html.escape(str(text))}</td>"


def _number(x: float | None) -> str:
    if x is None or (isinstance(x, float) and math.isinf(x)):
        return ""
    return f"{x:.10g}"


def _cells(v: Variable) -> tuple[str, ...]:
    start = _number(v.start) if v.settable else ""
    if v.type == "Boolean" and v.start is not None and v.settable:
        start = "true" if v.start else "false"
    return (v.name, str(v.value_reference), v.causality, v.variability, v.type, v.unit or "", start,
            _number(v.min), _number(v.max), v.description)


def variable_rows(model: Model) -> list[tuple[str, ...]]:
    """Return a model's variable table as text, one row per variable.

    The one source of the table in the FMU's ``documentation/index.html`` and of the site's model reference.

    Parameters
    ----------
    model : Model
        A model read from its model description (:meth:`Model.from_xml`).

    Returns
    -------
    list of tuple of str
        One tuple per variable, in value-reference order, with the fields :data:`VARIABLE_COLUMNS` names
        (empty strings where a variable has no unit, start value or bound).
    """
    return [_cells(v) for v in model.variables.values()]


def _row(cells: tuple[str, ...]) -> str:
    return "<tr>" + "".join(_cell(c) for c in cells) + "</tr>"


_STYLE = ("body{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}"
          "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}"
          "pre{background:#f4f4f4;padding:0.6em}")


def documentation_page(model_description: str, package_version: str) -> str:
    """Return ``documentation/index.html`` of an FMU.

    Parameters
    ----------
    model_description : str
        The text of the FMU's own ``modelDescription.xml``.
    package_version : str
        The gearfmu version that built the FMU (for the citation).

    Returns
    -------
    str
        A self-contained HTML page (no scripts, no external resources).
    """
    model = Model.from_xml(model_description)
    description = ET.fromstring(model_description).get("description", "")
    info = about(model.name)
    e = html.escape
    start, stop, step = model.experiment
    rows = "\n".join(_row(cells) for cells in variable_rows(model))
    equations = "\n".join(e(line) for line in info.equations)
    fmi = model.fmi_version
    header = "<tr>" + "".join(f"<th>{e(c)}</th>" for c in VARIABLE_COLUMNS[:6]) + "\n" + "".join(
        f"<th>{e(c)}</th>" for c in VARIABLE_COLUMNS[6:]) + "</tr>"
    cite = (f"{model.name} {model.version} (FMI {fmi} Co-Simulation), built by gearfmu {package_version} from C "
            f"sources, the gearfmu developers, MIT License. The model follows {_PAPER}; equation numbers above refer "
            "to that paper.")
    return f"""<!DOCTYPE html>
<html lang="en">
<head><meta charset="utf-8"><title>{e(model.name)} {e(model.version)}</title><style>{_STYLE}</style></head>
<body>
<h1>{e(model.name)} {e(model.version)}</h1>
<p><em>{e(description)}</em></p>
<p>FMI {e(fmi)} Co-Simulation FMU with its C sources (<code>sources/</code>), built by gearfmu
{e(package_version)}. Instantiation token <code>{e(model.guid)}</code>.</p>
<h2>The model</h2>
<p>{e(info.summary)}</p>
<pre>{equations}</pre>
<p>{e(info.words)}</p>
<h2>Integration and its limits</h2>
<p>{e(info.integration)}</p>
<h2>Variables</h2>
<p>Every value a parameter or input may take is checked against its range; a value outside it is refused with a
message naming the variable, the value and the range, and changes nothing.</p>
<table>
{header}
{rows}
</table>
<h2>Default experiment</h2>
<p>Start time {_number(start)}, stop time {_number(stop)}, communication step {_number(step)}.</p>
<h2>How to cite</h2>
<p>{e(cite)}</p>
<h2>Licence</h2>
<p>MIT License: <a href="licenses/LICENSE.txt">licenses/LICENSE.txt</a>.</p>
</body>
</html>
"""
