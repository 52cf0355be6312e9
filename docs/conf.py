"""Sphinx configuration of the gearfmu documentation site.

Build: ``pip install '.[docs]' && sphinx-build -W --keep-going -b html docs docs/_build/html``.
Warnings are errors. The tutorials in ``docs/tutorials/`` run in the build (sphinx-gallery); the CLI and
model-variable reference pages are generated from the parser and the FMUs' own model descriptions
(``docs/_ext/reference_pages.py``); MathJax is served from the build itself (sphinx-mathjax-offline), as there
is no network here.
"""

from __future__ import annotations

import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

import reference_pages  # noqa: E402  (the local extension, from docs/_ext)

import gearfmu  # noqa: E402

project = "gearfmu"
author = "the gearfmu developers"
copyright = "2026, the gearfmu developers (MIT License)"  # noqa: A001 - Sphinx's name
release = gearfmu.__version__
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # (a module name with hyphens) MathJax 3 copied into _static: no network needed
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "reference_pages",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "tutorials/README.rst"]  # the gallery's README becomes auto_tutorials/index
root_doc = "index"
smartquotes = False  # "--option" stays two hyphens (the CLI reference and the guides quote options)

# Markdown (the guide pages and the reports): $...$ maths and anchors for headings down to level 3
myst_enable_extensions = ["dollarmath", "colon_fence"]
myst_heading_anchors = 3

# API reference: autodoc + numpydoc, members in source order
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the numpydoc sections give the types
autodoc_default_options = {"members": True}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
#: numpydoc validation of every docstring the reference shows: all checks but these three (the API page says
#: why) — SA01 "See Also", EX01 "Examples" (the tutorials are the examples), ES01 "extended summary". PR01 is
#: not asked of a dataclass whose fields are documented under "Attributes" (tests/test_docs.py checks that every
#: field is).
numpydoc_validation_checks = {"all", "SA01", "EX01", "ES01"}
numpydoc_validation_overrides = {"PR01": [r"\nAttributes\n-{4,}\n"]}
#: Module constants (autodata) carry a ``#:`` comment, which numpydoc cannot see: not validated.
numpydoc_validation_exclude = {"^" + name.replace(".", r"\.") + "$" for name in reference_pages.data_names()}

# the tutorials: run at their quick resolution in every build, downloadable as a script and a notebook
sphinx_gallery_conf = {
    "examples_dirs": "tutorials",
    "gallery_dirs": "auto_tutorials",
    "filename_pattern": r"/tutorial_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
    "abort_on_example_error": True,  # a tutorial that fails fails the build
    "reset_modules_order": "both",
    "write_computation_times": False,  # its page loads jQuery, DataTables and Bootstrap from CDNs (unstyled offline)
}

html_theme = "furo"
html_title = f"gearfmu {release}"

html_static_path = ["_static"]
html_css_files = ["gearfmu.css"]
html_show_sourcelink = False
