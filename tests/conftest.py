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


def build_test_model(c_file: Path, out_dir: Path) -> Path:
    """Build a test-only model (one C file over the product's FMI layer and integrator) into an FMI 2.0 FMU."""
    import subprocess
    import zipfile

    import fmpy

    from gearfmu.fmi.build import compile_flags, compiler, fmi_headers, include_flags, source_dir

    src = source_dir()
    name = c_file.stem.title().replace("_", "")
    core = [src / f for f in ("fmi/fmu_state.c", "fmi/gf_common.c", "fmi/model.c", "integrators/integrator.c")]
    gen = out_dir / "gen_model_description"
    subprocess.run([compiler(), "-std=c99", "-O0", "-Wall", "-Wextra", "-Wpedantic", "-Werror", *include_flags(), "-o",
                    str(gen), str(src / "tools" / "gen_model_description.c"), *map(str, core), str(c_file), "-lm"],
                   check=True, capture_output=True, text=True)
    xml = subprocess.run([str(gen), "fmi2_layer.c", "instance.c", *(p.name for p in core), c_file.name], check=True,
                         capture_output=True, text=True).stdout
    lib = out_dir / (name + fmpy.sharedLibraryExtension)
    subprocess.run([compiler(), *compile_flags(), "-Werror", *include_flags(), f"-I{fmi_headers()}", "-o", str(lib),
                    str(src / "fmi" / "fmi2_layer.c"), str(src / "fmi" / "instance.c"), *map(str, core), str(c_file),
                    "-lm"],
                   check=True, capture_output=True, text=True)
    target = out_dir / f"{name}.fmu"
    with zipfile.ZipFile(target, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(lib, f"binaries/{fmpy.platform}/{lib.name}")
    return target


@pytest.fixture(scope="session")
def duffing_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """DuffingChain (tests/models/duffing_chain.c): a second forced model, four states, no contact."""
    return build_test_model(Path(__file__).parent / "models" / "duffing_chain.c",
                            tmp_path_factory.mktemp("duffing"))
