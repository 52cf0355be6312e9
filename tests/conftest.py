"""Shared fixtures: one SpurGearMesh FMU built per test session."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

# Keep the FMU cache of the test session out of the user's home.
os.environ.setdefault("GEARFMU_CACHE", tempfile.mkdtemp(prefix="gearfmu-test-cache-"))

from gearfmu.fmi.build import build_fmu  # noqa: E402
from gearfmu.fmi.fmu import GearFMU  # noqa: E402


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory):
    """The build result (path + compiler diagnostics) of a fresh SpurGearMesh build."""
    return build_fmu("SpurGearMesh", tmp_path_factory.mktemp("fmu"))


@pytest.fixture(scope="session")
def fmu_file(built) -> Path:
    return built.path


@pytest.fixture()
def gear(fmu_file):
    with GearFMU(fmu_file) as g:
        yield g


@pytest.fixture(scope="session")
def defaults(fmu_file) -> dict:
    with GearFMU(fmu_file) as g:
        return g.start_values()


#: The test models (not shipped), each in a folder laid out as fmu_src/models/<Model>/.
TEST_MODELS = Path(__file__).parent / "models"


def build_test_model(model: str, out_dir: Path) -> Path:
    """Build a test-only model of :data:`TEST_MODELS` into an FMI 2.0 FMU, as the product's models are built."""
    import os

    from gearfmu.fmi.build import MODEL_PATH, build_fmu

    before = os.environ.get(MODEL_PATH)
    os.environ[MODEL_PATH] = os.pathsep.join(p for p in (before, str(TEST_MODELS)) if p)
    try:
        return build_fmu(model, out_dir).path
    finally:
        if before is None:
            del os.environ[MODEL_PATH]
        else:
            os.environ[MODEL_PATH] = before


@pytest.fixture(scope="session")
def duffing_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """DuffingChain (tests/models/DuffingChain/): a second forced model, four states, no contact."""
    return build_test_model("DuffingChain", tmp_path_factory.mktemp("duffing"))


@pytest.fixture()
def scenario_module():
    """Load a script of scenarios/ by its file (no sys.path change): ``scenario_module("common")``.

    For the tests of a script's own drawing and option helpers; the study logic is in gearfmu.studies.
    """
    import importlib.util
    import sys

    scenarios = Path(__file__).resolve().parent.parent / "scenarios"

    def load(name: str):
        spec = importlib.util.spec_from_file_location(f"scenario_{name}", scenarios / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[spec.name] = module
        spec.loader.exec_module(module)
        return module

    return load
