"""Building, packaging and the source-FMU path."""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy
import fmpy.validation
import numpy as np
import pytest

from gearfmu.fmi.build import build_fmu, fmu_path, source_dir

MODEL = "SpurGearMesh"


def test_build_is_warning_free(built):
    assert built.warnings == ""


def test_archive_layout(fmu_file):
    names = set(zipfile.ZipFile(fmu_file).namelist())
    assert "modelDescription.xml" in names
    assert f"binaries/{fmpy.platform}/{MODEL}{fmpy.sharedLibraryExtension}" in names
    assert "sources/buildDescription.xml" in names
    for f in ("fmi2_layer.c", "instance.c", "integrator.c", "gear_physics.c", "spur_gear_mesh.c", "model.h",
              "integrator.h"):
        assert f"sources/{f}" in names
    # the FMI headers come from the importing tool, never from the FMU
    assert not any(Path(n).name.startswith("fmi2") and n.endswith(".h") for n in names)


def test_committed_model_description_is_the_generated_one(fmu_file):
    generated = zipfile.ZipFile(fmu_file).read("modelDescription.xml").decode()
    committed = (source_dir() / "models" / MODEL / "modelDescription.xml").read_text()
    assert generated == committed, "run `gearfmu build -o /tmp` and copy its modelDescription.xml"


@pytest.mark.skipif(shutil.which("nm") is None, reason="needs binutils nm")
def test_only_fmi2_symbols_are_exported(fmu_file, tmp_path):
    lib = tmp_path / "lib.so"
    lib.write_bytes(zipfile.ZipFile(fmu_file).read(f"binaries/{fmpy.platform}/{MODEL}.so"))
    out = subprocess.run(["nm", "-D", "--defined-only", str(lib)], capture_output=True, text=True, check=True)
    symbols = [line.split()[-1] for line in out.stdout.splitlines() if line.split()[1:2] == ["T"]]
    assert symbols and all(s.startswith("fmi2") for s in symbols), symbols


def test_cli_build_writes_fmu_and_prints_path(tmp_path):
    res = subprocess.run([sys.executable, "-m", "gearfmu", "build", "-o", str(tmp_path / "d")],
                         capture_output=True, text=True, check=True)
    paths = [Path(line) for line in res.stdout.strip().splitlines()]
    from gearfmu.fmi.build import MODELS

    assert paths == [(tmp_path / "d" / f"{m}.fmu").resolve() for m in MODELS]  # all models by default
    assert all(p.is_file() for p in paths)
    res = subprocess.run([sys.executable, "-m", "gearfmu", "build", MODEL, "-o", str(tmp_path / "e")],
                         capture_output=True, text=True, check=True)
    assert Path(res.stdout.strip()) == (tmp_path / "e" / f"{MODEL}.fmu").resolve()


def test_fmpy_validate_passes(fmu_file):
    res = subprocess.run([sys.executable, "-m", "fmpy", "validate", str(fmu_file)], capture_output=True, text=True)
    assert res.returncode == 0, res.stdout + res.stderr
    assert fmpy.validation.validate_fmu(str(fmu_file)) == []


def test_simulate_fmu_with_defaults(fmu_file):
    res = fmpy.simulate_fmu(str(fmu_file))
    assert len(res) > 10 and np.all(np.isfinite(res["x"]))


def strip_binaries(src: Path, dst: Path) -> None:
    with zipfile.ZipFile(src) as zin, zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            if not item.filename.startswith("binaries/"):
                zout.writestr(item, zin.read(item))


def test_fmpy_compile_from_sources_gives_bit_identical_results(fmu_file, tmp_path):
    src_only = tmp_path / f"{MODEL}.fmu"
    strip_binaries(fmu_file, src_only)
    assert not any(n.startswith("binaries/") for n in zipfile.ZipFile(src_only).namelist())
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    res = subprocess.run([sys.executable, "-m", "fmpy", "compile", str(src_only)], capture_output=True,
                         text=True, env=env)
    assert res.returncode == 0, res.stdout + res.stderr
    names = zipfile.ZipFile(src_only).namelist()
    assert f"binaries/{fmpy.platform}/{MODEL}{fmpy.sharedLibraryExtension}" in names
    opts = {"stop_time": 200 * np.pi, "output_interval": np.pi / 8,
            "start_values": {"s": 0.6, "dT": 42.0, "rtol": 1e-10}, "output": ["x", "v", "lyap_sum"]}
    ours = fmpy.simulate_fmu(str(fmu_file), **opts)
    rebuilt = fmpy.simulate_fmu(str(src_only), **opts)
    for name in ("x", "v", "lyap_sum"):
        assert np.array_equal(ours[name], rebuilt[name]), name


def test_fmu_path_builds_once_and_caches(tmp_path, monkeypatch):
    monkeypatch.setenv("GEARFMU_CACHE", str(tmp_path / "cache"))
    first = fmu_path(MODEL)
    stamp = first.stat().st_mtime_ns
    second = fmu_path(MODEL)
    assert first == second and second.stat().st_mtime_ns == stamp
    assert first.parent.parent == tmp_path / "cache"


def test_fmu_path_rebuilds_when_a_source_changes(tmp_path, monkeypatch):
    import gearfmu.fmi.build as b

    copy = tmp_path / "fmu_src"
    shutil.copytree(source_dir(), copy)
    monkeypatch.setenv("GEARFMU_CACHE", str(tmp_path / "cache"))
    monkeypatch.setattr(b, "source_dir", lambda: copy)
    first = b.fmu_path(MODEL)
    with open(copy / "physics" / "gear_physics.c", "a") as f:
        f.write("\n/* a comment changes the hash */\n")
    second = b.fmu_path(MODEL)
    assert first != second and first.is_file() and second.is_file()


def test_build_reports_a_missing_compiler(tmp_path, monkeypatch):
    from gearfmu.fmi.build import BuildError

    monkeypatch.setenv("CC", "no-such-compiler-xyz")
    with pytest.raises(BuildError, match="no-such-compiler-xyz"):
        build_fmu(MODEL, tmp_path)


def test_every_fmu_says_when_it_was_generated(fmu_file, monkeypatch):
    """generationDateAndTime: the release date (reproducible), or SOURCE_DATE_EPOCH where set."""
    from fmpy import read_model_description

    from gearfmu.fmi.build import RELEASE_DATE, generation_date

    assert read_model_description(str(fmu_file)).generationDateAndTime == RELEASE_DATE
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1767225600")
    assert generation_date() == "2026-01-01T00:00:00Z"
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "yesterday")
    with pytest.raises(ValueError, match="SOURCE_DATE_EPOCH"):
        generation_date()
