"""The win64 binaries: cross-compiled with mingw-w64, only FMI functions exported, only KERNEL32 and msvcrt
imported, and under wine the same default experiment as the linux64 binary.

``tests/c/fmi_run.c`` is one program for both platforms: built with mingw it loads the DLL and runs under wine,
built natively it loads the linux64 library of the same FMU; each writes the default experiment's scalar Real
outputs as CSV at every communication point, and the two must agree to 1e-8 relative to each column's largest
magnitude (different libm implementations may round a last bit differently). Skipped, with the reason, where
mingw-w64 or wine is not installed (``.ci/run`` installs both where it can). ``python tests/test_windows.py``
prints the largest difference per model and FMI version.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description

from gearfmu.fmi.build import MODELS, BuildError, build_fmu, fmi_headers, platform_compiler

HERE = Path(__file__).parent
MINGW_OBJDUMP = "x86_64-w64-mingw32-objdump"
TOLERANCE = 1e-8


def _mingw() -> str:
    try:
        return platform_compiler("win64")
    except BuildError as exc:
        pytest.skip(str(exc))


def _wine() -> str:
    for name in ("wine64", "wine"):
        if shutil.which(name):
            return name
    if os.path.exists("/usr/lib/wine/wine64"):
        return "/usr/lib/wine/wine64"
    pytest.skip("wine is not installed (Debian: apt-get install wine64)")


@pytest.fixture(scope="module")
def work(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("win64")


@pytest.fixture(scope="module")
def fmus(work: Path) -> dict[tuple[str, int], Path]:
    _mingw()
    return {(m, v): build_fmu(m, work / f"fmi{v}", fmi=v, platforms=["linux64", "win64"]).path
            for m in MODELS for v in (2, 3)}


def _harness(work: Path, fmi: int, windows: bool) -> Path:
    exe = work / f"fmi_run{fmi}{'.exe' if windows else ''}"
    if exe.exists():
        return exe
    cc = _mingw() if windows else os.environ.get("CC", "cc")
    flags = ["-D__USE_MINGW_ANSI_STDIO=1", "-static"] if windows else ["-ldl"]
    cmd = [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Wpedantic", "-Werror", f"-I{fmi_headers()}",
           *(["-DGF_RUN_FMI3"] if fmi == 3 else []), "-o", str(exe), str(HERE / "c" / "fmi_run.c"), *flags]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    return exe


def _experiment(fmu: Path) -> tuple[str, list[str], list[str]]:
    """Return (token, [start, stop, step], value references of the scalar Real outputs)."""
    md = read_model_description(str(fmu))
    ex = md.defaultExperiment
    refs = [str(v.valueReference) for v in md.modelVariables
            if v.causality == "output" and v.type in ("Real", "Float64") and not getattr(v, "dimensions", None)]
    return md.guid, [repr(float(ex.startTime)), repr(float(ex.stopTime)), repr(float(ex.stepSize))], refs


def _unpack(fmu: Path, work: Path, member: str) -> Path:
    target = work / fmu.parent.name / Path(member).name
    with zipfile.ZipFile(fmu) as z:
        target.write_bytes(z.read(member))
    return target


def run_both(fmu: Path, fmi: int, work: Path) -> tuple[np.ndarray, np.ndarray]:
    """Run the default experiment of ``fmu`` with its linux64 and (under wine) its win64 binary."""
    model = fmu.stem
    folders = ("x86_64-linux", "x86_64-windows") if fmi == 3 else ("linux64", "win64")
    so = _unpack(fmu, work, f"binaries/{folders[0]}/{model}.so")
    dll = _unpack(fmu, work, f"binaries/{folders[1]}/{model}.dll")
    token, times, refs = _experiment(fmu)
    native = subprocess.run([str(_harness(work, fmi, False)), str(so), token, *times, *refs],
                            capture_output=True, text=True, timeout=600)
    assert native.returncode == 0, native.stderr
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(work / "wineprefix"), WINEDLLOVERRIDES="mscoree,mshtml=")
    wine = subprocess.run([_wine(), str(_harness(work, fmi, True)), str(dll), token, *times, *refs],
                          capture_output=True, text=True, timeout=600, env=env)
    assert wine.returncode == 0, wine.stderr
    return _csv(native.stdout), _csv(wine.stdout)


def _csv(text: str) -> np.ndarray:
    return np.array([[float(x) for x in line.split(",")] for line in text.splitlines() if line.strip()])


def largest_relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |a - b| over every column, relative to that column's largest magnitude (NaN must match NaN)."""
    assert a.shape == b.shape
    assert np.array_equal(np.isnan(a), np.isnan(b))
    a, b = np.nan_to_num(a), np.nan_to_num(b)
    scale = np.maximum(np.max(np.abs(a), axis=0), np.finfo(float).tiny)
    return float(np.max(np.abs(a - b) / scale))


def _objdump(dll: Path) -> str:
    if shutil.which(MINGW_OBJDUMP) is None:
        pytest.skip(f"{MINGW_OBJDUMP} is not installed (Debian: binutils-mingw-w64-x86-64)")
    return subprocess.run([MINGW_OBJDUMP, "-p", str(dll)], capture_output=True, text=True, check=True).stdout


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_the_dll_exports_only_fmi_functions_and_imports_only_kernel32_and_msvcrt(fmus, work, model, fmi):
    folder = "x86_64-windows" if fmi == 3 else "win64"
    dump = _objdump(_unpack(fmus[model, fmi], work, f"binaries/{folder}/{model}.dll"))
    imports = set(re.findall(r"DLL Name: (\S+)", dump))
    assert {i.lower() for i in imports} == {"kernel32.dll", "msvcrt.dll"}, imports
    table = dump.split("[Ordinal/Name Pointer] Table", 1)[1].split("\n\n", 1)[0]
    exports = re.findall(r"\]\s+(\S+)", table)
    assert exports and all(e.startswith(f"fmi{fmi}") for e in exports), exports
    assert f"fmi{fmi}DoStep" in exports


@pytest.mark.parametrize("fmi", [2, 3])
@pytest.mark.parametrize("model", MODELS)
def test_the_win64_binary_under_wine_agrees_with_linux64(fmus, work, model, fmi):
    native, windows = run_both(fmus[model, fmi], fmi, work)
    assert len(native) > 10
    assert largest_relative_difference(native, windows) <= TOLERANCE


def test_an_unknown_platform_is_refused_before_anything_is_built(tmp_path):
    with pytest.raises(BuildError, match="unknown platform 'win32'"):
        build_fmu("Inertia", tmp_path, platforms=["linux64", "win32"])
    assert not list(tmp_path.iterdir())


if __name__ == "__main__":  # the agreement figures of the closing note
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        w = Path(tmp)
        for m in MODELS:
            for v in (2, 3):
                fmu = build_fmu(m, w / f"fmi{v}", fmi=v, platforms=["linux64", "win64"]).path
                a, b = run_both(fmu, v, w)
                print(f"{m:22s} FMI {v}.0: {a.shape[0]} rows x {a.shape[1] - 1} outputs, largest relative "
                      f"difference {largest_relative_difference(a, b):.3g}, bit-identical {np.array_equal(a, b)}")
