"""Shared fixtures: one SpurGearMesh FMU built per test session."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

# Keep the FMU cache of the test session out of the user's home.
os.environ.setdefault("GEARFMU_CACHE", tempfile.mkdtemp(prefix="gearfmu-test-cache-"))

from gearfmu.build import build_fmu  # noqa: E402
from gearfmu.fmu import GearFMU  # noqa: E402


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
