"""A bounded libFuzzer run of every model: tests/fuzz/fmi_fuzz.c under ASan/UBSan.

Each model runs through its FMI 2.0 layer for ``GEARFMU_FUZZ_SECONDS`` (default 8), through a Model Exchange
instance for a quarter of that, and through its FMI 3.0
layer for half that, from the committed seed
corpus, with the harness's
oracles (a rejected call changes nothing, an OK doStep lands on cp + h, a state restored from its own
serialization continues bit-identically, no empty message). Skipped, with the reason, where clang or its
libFuzzer runtime is missing. tests/fuzz/README.md says how to run it for longer.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from gearfmu.fmi.build import MODELS, c_sources, fmi_headers, include_flags, model_cases

FUZZ = Path(__file__).parent / "fuzz"
SECONDS = int(os.environ.get("GEARFMU_FUZZ_SECONDS", "8"))  # 8 s FMI 2.0, 4 s FMI 3.0, 2 s ME per model
#: The models with a Model Exchange interface (their cases.json says so), fuzzed through it too (FMI 2.0, GF_FUZZ_ME).
ME_MODELS = [m for m in MODELS if model_cases(m)["model_exchange"] is not False]


def build(model: str, out: Path, fmi: int = 2, me: bool = False) -> Path:
    clang = shutil.which(os.environ.get("GEARFMU_FUZZ_CC", "clang"))
    if clang is None:
        pytest.skip("clang not found: the fuzz run needs clang with libFuzzer (Debian: clang libclang-rt-14-dev)")
    exe = out / f"fuzz_{model}_fmi{fmi}{'_me' if me else ''}"
    defines = ["-DGF_FUZZ_FMI3"] if fmi == 3 else ["-DGF_FUZZ_ME"] if me else []
    cmd = [clang, "-std=c99", "-g", "-O1", "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all",
           f"-fsanitize-coverage-ignorelist={FUZZ / 'coverage_ignore.txt'}",
           "-Wall", "-Wextra", "-Wpedantic", "-Werror", *defines, *include_flags(model), f"-I{fmi_headers()}",
           "-o", str(exe), str(FUZZ / "fmi_fuzz.c"), *map(str, c_sources(model, fmi)), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0 and "fuzzer" in res.stderr and "cannot find" in res.stderr:
        pytest.skip(f"clang has no libFuzzer runtime: {res.stderr.strip().splitlines()[-1]}")
    assert res.returncode == 0, res.stderr
    return exe


@pytest.mark.parametrize("fmi", [2, 3, "me"])
@pytest.mark.parametrize("model", MODELS)
def test_bounded_fuzz_run(model, fmi, tmp_path):
    if fmi == "me" and model not in ME_MODELS:
        pytest.skip(f"{model} has no Model Exchange interface")
    exe = build(model, tmp_path, 2 if fmi == "me" else fmi, me=fmi == "me")
    seconds = SECONDS if fmi == 2 else max(1, SECONDS // 2) if fmi == 3 else max(1, SECONDS // 4)
    corpus = tmp_path / "corpus"  # new inputs go here; the committed seeds are only read
    corpus.mkdir()
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1")
    res = subprocess.run([str(exe), f"-max_total_time={seconds}", "-timeout=10", "-rss_limit_mb=2048", "-max_len=256",
                          f"-artifact_prefix={tmp_path}/", str(corpus), str(FUZZ / "corpus")],
                         capture_output=True, text=True, env=env, timeout=seconds + 300)
    report = res.stderr[-6000:]
    assert res.returncode == 0, report
    assert "Done" in res.stderr and "oracle" not in res.stderr and "runtime error" not in res.stderr, report
