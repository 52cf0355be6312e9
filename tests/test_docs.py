"""The documentation site: generated reference pages, docstrings, and the built site in a browser.

* The CLI and model-variable reference pages are generated from the parser and the FMUs' model descriptions
  (``docs/_ext/reference_pages.py``); these tests fail if an option, a command, a variable or a public name is
  missing from them, and check the built HTML too where the site has been built.
* numpydoc's validation over every public function and class (the same checks as the build: all but SA01, EX01
  and ES01; PR01 not asked of a dataclass whose fields are documented under "Attributes", and then every field
  must be).
* The built ``index.html`` and every tutorial page open in headless Chromium with their figures loaded and
  their equations typeset; a screenshot of each goes to ``docs/_build/screenshots/``. Skipped with the reason
  where Chromium or the built site is missing (under CI the site must have been built: ``.ci/run`` builds it).
"""

from __future__ import annotations

import argparse
import dataclasses
import html
import importlib
import inspect
import os
import re
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
BUILT = DOCS / "_build" / "html"

def _load(path: Path):
    """Import a module from its file (the site's own generator, docs/_ext/reference_pages.py)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


reference_pages = _load(DOCS / "_ext" / "reference_pages.py")

from gearfmu.cli import build_parser  # noqa: E402
from gearfmu.fmi.build import MODELS  # noqa: E402
from gearfmu.fmi.model import Model  # noqa: E402

#: numpydoc checks the site does not ask (conf.py says the same).
NOT_ASKED = {"SA01", "EX01", "ES01"}


def commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))  # noqa: SLF001
    return {"": parser, **subs.choices}


def option_names(parser: argparse.ArgumentParser) -> list[str]:
    out = []
    for a in parser._actions:  # noqa: SLF001
        if isinstance(a, argparse._SubParsersAction):  # noqa: SLF001
            continue
        out.extend(a.option_strings or [a.metavar or a.dest])
    return out


def test_the_cli_page_has_every_command_and_option():
    page = reference_pages.cli_page()
    for name, parser in commands().items():
        section = page if not name else page.split(f"``gearfmu {name}``\n", 1)[1].split("\n.. _cli-", 1)[0]
        assert name == "" or f".. _cli-{name}:" in page, f"command {name} is missing"
        for option in option_names(parser):
            assert f"``{option}``" in section, f"gearfmu {name}: {option} is missing"


def test_an_option_added_to_the_parser_appears_on_the_page(monkeypatch):
    """The page is generated from the parser itself: a new option shows without anyone writing it down."""
    import gearfmu.cli

    original = gearfmu.cli.build_parser

    def extended() -> argparse.ArgumentParser:
        p = original()
        sub = next(a for a in p._actions if isinstance(a, argparse._SubParsersAction))  # noqa: SLF001
        sub.choices["classify"].add_argument("--brand-new", help="an option nobody documented")
        return p

    monkeypatch.setattr(gearfmu.cli, "build_parser", extended)
    assert "an option nobody documented" in reference_pages.cli_page()


@pytest.mark.parametrize("model", MODELS)
def test_the_model_page_has_every_variable(model):
    text = reference_pages.model_description(model)
    page = reference_pages.model_page(model)
    m = Model.from_xml(text)
    assert f"{m.name} {m.version}" in page
    for name, v in m.variables.items():
        cell = reference_pages._escape(f"{name} ({v.value_reference})")  # noqa: SLF001
        assert f"   * - {cell}\n" in page, f"{model}: {name} is missing"
        if v.description:
            assert reference_pages._escape(v.description) in page  # noqa: SLF001


def test_the_api_page_has_every_public_name():
    page = reference_pages.api_page()
    names = reference_pages.api_names()
    import gearfmu

    assert set(names["gearfmu"]) == {n for n in gearfmu.__all__ if not n.startswith("__")}
    for module, members in names.items():
        for n in members:
            assert re.search(rf"^\.\. auto(class|function|data):: {re.escape(module)}\.{re.escape(n)}$", page, re.M), n
    # independently of the generator: every module's __all__, each name documented at the top or in its module
    import pkgutil

    shown = set(re.findall(r"^\.\. auto(?:class|function|data):: (\S+)$", page, re.M))
    top = {id(getattr(gearfmu, n)) for n in names["gearfmu"]}
    for info in pkgutil.walk_packages(gearfmu.__path__, "gearfmu."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        for n in getattr(mod, "__all__", []):
            obj = getattr(mod, n)
            home = getattr(obj, "__module__", info.name) if inspect.isclass(obj) or callable(obj) else info.name
            if id(obj) in top or home != info.name:
                continue  # documented at the top, or where it is defined
            assert f"{info.name}.{n}" in shown, f"{info.name}.{n} is not on the API page"


def public_objects() -> list[tuple[str, object]]:
    out = []
    for module, members in reference_pages.api_names().items():
        mod = importlib.import_module(module)
        for n in members:
            obj = getattr(mod, n)
            if not (inspect.isclass(obj) or inspect.isfunction(obj)):
                continue
            qual = f"{obj.__module__}.{obj.__qualname__}"
            out.append((qual, obj))
            if inspect.isclass(obj):
                for a, v in vars(obj).items():
                    if not a.startswith("_") and (inspect.isfunction(v) or isinstance(v, (property, classmethod,
                                                                                           staticmethod))):
                        out.append((f"{qual}.{a}", v))
    return out


def undocumented_fields(obj: object, doc: str) -> list[str]:
    """The fields of a dataclass that its Attributes section does not name."""
    rest = doc.split("\nAttributes\n", 1)[1]
    section = re.split(r"\n(?:Methods|Notes|Examples|References|See Also)\n-{4,}\n", rest)[0]
    names = {n.strip() for line in section.splitlines() if line and not line[0].isspace()
             for n in line.split(" :")[0].split(",")}
    return [f.name for f in dataclasses.fields(obj) if not f.name.startswith("_") and f.name not in names]


def docstring_problems(qual: str, obj: object, validate) -> list[str]:
    result = validate(qual)
    doc = "\n" + (result.get("docstring") or "")
    has_attributes = re.search(r"\nAttributes\n-{4,}\n", doc) is not None
    out = [f"{qual}: {code} {message}" for code, message in result["errors"]
           if code not in NOT_ASKED and not (code == "PR01" and has_attributes)]
    if dataclasses.is_dataclass(obj) and has_attributes and (missing := undocumented_fields(obj, doc)):
        out.append(f"{qual}: fields not under Attributes: {missing}")
    return out


def test_every_public_docstring_passes_numpydoc_validation():
    validate = pytest.importorskip("numpydoc.validate").validate
    objects = public_objects()
    failures = [p for qual, obj in objects for p in docstring_problems(qual, obj, validate)]
    assert len(objects) > 300
    assert not failures, "\n".join(failures)


def built() -> Path:
    if not (BUILT / "index.html").is_file():
        if os.environ.get("CI"):
            pytest.fail(f"{BUILT} is not built: .ci/run builds the site before the tests")
        pytest.skip("the site is not built (pip install '.[docs]' && sphinx-build -W --keep-going -b html docs "
                    "docs/_build/html)")
    return BUILT


def test_every_docs_link_of_the_sources_lands_on_its_object():
    """The "[docs]" back-links of the highlighted sources point at an anchor that exists (not the page's top)."""
    site = built()
    links = bad = 0
    for page in sorted((site / "_modules").rglob("*.html")):
        for href in re.findall(r'<a class="viewcode-back" href="([^"]+)"', page.read_text()):
            target, _, anchor = href.partition("#")
            links += 1
            bad += anchor not in set(re.findall(r'id="([^"]+)"', (page.parent / target).resolve().read_text()))
    assert links > 200 and bad == 0, f"{bad} of {links} back-links point at no anchor"


def test_the_site_loads_nothing_from_the_network():
    """No page pulls scripts or styles from a CDN (sphinx-gallery's timing page did: jQuery, DataTables)."""
    site = built()
    remote = [f"{p.relative_to(site)}: {m}" for p in site.rglob("*.html")
              for m in re.findall(r'<(?:script|link)[^>]+(?:src|href)="(https?://[^"]+)"', p.read_text())]
    assert not remote, "\n".join(remote[:10])
    assert not list(site.rglob("sg_execution_times.html"))


def test_the_built_reference_pages_list_every_option_and_variable():
    site = built()
    cli = html.unescape(re.sub(r"<[^>]+>", "", (site / "reference" / "generated" / "cli.html").read_text()))
    for name, parser in commands().items():
        for option in option_names(parser):
            assert option in cli, f"gearfmu {name}: {option} is not on the built page"
    for model in MODELS:
        page = html.unescape(re.sub(r"<[^>]+>", "",
                                    (site / "reference" / "generated" / f"{model}.html").read_text()))
        for name in Model.from_xml(reference_pages.model_description(model)).variables:
            assert name in page, f"{model}: {name} is not on the built page"


TUTORIALS = sorted(p.stem for p in (DOCS / "tutorials").glob("tutorial_*.py"))


def browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not chromium or not driver:
        pytest.skip("Chromium and ChromeDriver are not installed (Debian: apt-get install chromium chromium-driver)")
    webdriver = pytest.importorskip("selenium.webdriver")
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1280,2000",
                "--allow-file-access-from-files"):
        options.add_argument(arg)
    return webdriver.Chrome(service=webdriver.ChromeService(executable_path=driver), options=options)


PAGE_STATE = """
const imgs = Array.from(document.images);
return {ready: document.readyState === 'complete',
        title: document.title,
        images: imgs.length,
        figures: imgs.filter(i => i.src.includes('sphx_glr_')).length,
        broken: imgs.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src),
        math: document.querySelectorAll('mjx-container').length,
        rawmath: document.querySelectorAll('.math').length,
        wide: Array.from(document.querySelectorAll('div.math > mjx-container'))
                   .filter(m => m.getBoundingClientRect().width > m.parentElement.clientWidth + 1)
                   .map(m => Array.from(m.innerText).slice(0, 60).join('')),
        bars: Array.from(document.querySelectorAll('div.math'))
                   .filter(e => getComputedStyle(e).overflowY !== 'hidden' && e.scrollHeight > e.clientHeight + 1)
                   .map(e => Array.from(e.innerText).slice(0, 40).join('')),
        clipped: Array.from(document.querySelectorAll('div.math > mjx-container')).filter(m => {
                     const r = m.getBoundingClientRect(), p = m.parentElement.getBoundingClientRect();
                     return r.top < p.top - 1 || r.bottom > p.bottom + 1; })
                   .map(m => Array.from(m.innerText).slice(0, 40).join('')),
        text: document.body.innerText.length};
"""


@pytest.fixture(scope="module")
def chrome():
    site = built()
    driver = browser()
    yield driver, site
    driver.quit()


@pytest.mark.parametrize("page", ["index", "guide/model", "integrators", *(f"auto_tutorials/{t}" for t in TUTORIALS)])
def test_the_page_renders_with_its_figures_in_chromium(chrome, page):
    import time

    driver, site = chrome
    path = site / f"{page}.html"
    assert path.is_file(), f"{page}.html was not built"
    driver.get(path.as_uri())
    deadline = time.monotonic() + 60
    state = driver.execute_script(PAGE_STATE)
    while (not state["ready"] or state["broken"] or state["math"] < state["rawmath"]) and time.monotonic() < deadline:
        time.sleep(0.25)  # images decode and MathJax typesets after the load event
        state = driver.execute_script(PAGE_STATE)
    shots = site.parent / "screenshots"
    shots.mkdir(exist_ok=True)
    driver.save_screenshot(str(shots / f"{page.replace('/', '_')}.png"))
    assert state["text"] > 500, f"{page}: almost no text rendered"
    assert not state["broken"], f"{page}: images not loaded: {state['broken']}"
    assert state["images"] >= 1 or page.startswith(("guide/", "integrators")), f"{page}: no image"
    if page.startswith("auto_tutorials/"):
        assert state["figures"] >= 1, f"{page}: the tutorial's figures are missing"
    assert state["math"] >= state["rawmath"], f"{page}: {state['rawmath']} equations, {state['math']} typeset"
    assert not state["wide"], f"{page}: display equations wider than the page at 1280 px: {state['wide']}"
    assert not state["bars"], f"{page}: display equations with a scroll bar: {state['bars']}"
    assert not state["clipped"], f"{page}: display equations cut off: {state['clipped']}"
