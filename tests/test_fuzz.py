"""A bounded libFuzzer run of every model (issue 12, item 6): tests/fuzz/fmi_fuzz.c under ASan/UBSan.

Each model runs for ``GEARFMU_FUZZ_SECONDS`` (default 20) from the committed seed corpus, with the harness's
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

from gearfmu.build import MODELS, fmi_headers, model_sources, source_dir

FUZZ = Path(__file__).parent / "fuzz"
SECONDS = int(os.environ.get("GEARFMU_FUZZ_SECONDS", "20"))


def build(model: str, out: Path) -> Path:
    clang = shutil.which(os.environ.get("GEARFMU_FUZZ_CC", "clang"))
    if clang is None:
        pytest.skip("clang not found: the fuzz run needs clang with libFuzzer (Debian: clang libclang-rt-14-dev)")
    exe = out / f"fuzz_{model}"
    src = source_dir()
    cmd = [clang, "-std=c99", "-g", "-O1", "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all",
           "-Wall", "-Wextra", "-Wpedantic", "-Werror", f"-I{src}", f"-I{fmi_headers()}", "-o", str(exe),
           str(FUZZ / "fmi_fuzz.c"), *[str(src / f) for f in model_sources(model)], "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0 and "fuzzer" in res.stderr and "cannot find" in res.stderr:
        pytest.skip(f"clang has no libFuzzer runtime: {res.stderr.strip().splitlines()[-1]}")
    assert res.returncode == 0, res.stderr
    return exe


@pytest.mark.parametrize("model", MODELS)
def test_bounded_fuzz_run(model, tmp_path):
    exe = build(model, tmp_path)
    corpus = tmp_path / "corpus"  # new inputs go here; the committed seeds are only read
    corpus.mkdir()
    env = dict(os.environ, ASAN_OPTIONS="detect_leaks=1", UBSAN_OPTIONS="print_stacktrace=1")
    res = subprocess.run([str(exe), f"-max_total_time={SECONDS}", "-timeout=10", "-rss_limit_mb=2048",
                          f"-artifact_prefix={tmp_path}/", str(corpus), str(FUZZ / "corpus")],
                         capture_output=True, text=True, env=env, timeout=SECONDS + 300)
    report = res.stderr[-6000:]
    assert res.returncode == 0, report
    assert "Done" in res.stderr and "oracle" not in res.stderr and "runtime error" not in res.stderr, report
