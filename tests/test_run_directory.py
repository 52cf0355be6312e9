"""The run-directory contract of every command that writes --out (gearfmu.engine.rundir).

Refused without --force, replaced with it, the old run kept through a failure, a run without values, and a SIGKILL
at any moment (the kill test drives the real CLI in a subprocess).
"""

import hashlib
import io
import os
import random
import signal
import subprocess
import sys
import time
import zipfile

import pytest

from gearfmu import cli
from gearfmu.engine.rundir import COMMANDS, recover

QUICK = ["--transient", "20", "--record", "8"]

#: One quick run of every command that writes --out ("OUT" stands for the directory).
RUNS = {
    "simulate": ["simulate", "--periods", "3", "--set", "s=0.1", "--out", "OUT"],
    "panel": ["panel", *QUICK, "--periods", "2", "--set", "s=0.1", "--out", "OUT"],
    "sweep": ["sweep", "s", "0", "0.3", "--num", "3", *QUICK, "--no-settle", "--jobs", "1", "--out", "OUT"],
    "map": ["map", "s", "0", "0.3", "--num", "2", "F_h", "0.04", "0.06", "--num", "2", *QUICK, "--no-settle", "--jobs",
            "1", "--out", "OUT"],
    "basins": ["basins", "--num", "2", *QUICK, "--no-settle", "--jobs", "1", "--set", "s=0.1", "--out", "OUT"],
    "census": ["census", "s", "0.1", "0.2", "--num", "2", "--starts", "2", *QUICK, "--no-settle", "--jobs", "1",
               "--out", "OUT"],
    "continue": ["continue", "s", "0.1", "0.12", "--set", "dT=50", "--period", "1", "--guess", "0.1,0", "--out",
                 "OUT"],
    "boundary": ["boundary", "period-doubling", "omega_h", "0.9", "1.1", "F_h", "0.1", "0.2", "--set", "s=0.1",
                 "--set", "dT=50", "--start", "1,0.13", "--period", "1", "--max-points", "5", "--out", "OUT"],
    "regimes": ["regimes", "omega_h", "0.9", "1.1", "F_h", "0.1", "0.2", "--set", "s=0.1", "--set", "dT=50",
                "--seeds", "0", "--resolution", "3", "--period", "1", "--max-points", "5", "--out", "OUT"],
    "probability": ["probability", "rattle", "--uncertain", "F_h=uniform:0.02:0.06", "--set", "s=0.1", "--set",
                    "omega_h=1.3", "--method", "boundary", "--out", "OUT"],
}

#: The same runs with other settings, so that a replacement is told from the old run.
OTHER = {"simulate": ("--periods", "4"), "panel": ("--periods", "3"), "sweep": ("--num", "4"),
         "map": ("--set", "xi=0.06"), "basins": ("--set", "xi=0.06"), "census": ("--set", "xi=0.06"),
         "continue": ("--set", "xi=0.06"), "boundary": ("--set", "xi=0.06"), "regimes": ("--set", "xi=0.06"),
         "probability": ("--set", "xi=0.06")}

#: Commands whose runs all fail where the thermal expansion closes the backlash (dT = 1e6 K).
NO_VALUES = ["sweep", "map", "basins", "census", "continue"]


def argv(command, out, *extra):
    return [str(out) if a == "OUT" else a for a in RUNS[command]] + list(extra)


def content(path):
    """A file's content, where an .npz is compared by its arrays (its zip entries carry the time of writing)."""
    data = path.read_bytes()
    if path.suffix != ".npz":
        return hashlib.sha256(data).hexdigest()
    with zipfile.ZipFile(io.BytesIO(data)) as z:
        return {n: hashlib.sha256(z.read(n)).hexdigest() for n in sorted(z.namelist())}


def snapshot(directory, figures=True):
    return {str(p.relative_to(directory)): (content(p) if figures or p.suffix != ".png" else "figure")
            for p in sorted(directory.rglob("*")) if p.is_file()}


def test_the_contract_table_names_every_command():
    assert set(RUNS) == set(COMMANDS)


@pytest.mark.parametrize("command", list(RUNS))
def test_a_run_is_refused_naming_its_command_and_force_replaces_it(tmp_path, command, capsys):
    out = tmp_path / "run"
    assert cli.main(argv(command, out)) == 0
    (out / "notes.txt").write_text("mine")
    old, old_results = snapshot(out), snapshot(out, figures=False)
    capsys.readouterr()
    for cmd in (command, "sweep" if command != "sweep" else "map"):  # the same command, and another one
        assert cli.main(argv(cmd, out)) == 2
        err = capsys.readouterr().err
        assert f"holds a run of 'gearfmu {command}' already" in err and "--force" in err, err
        assert snapshot(out) == old
    assert cli.main(argv(command, out, *OTHER[command], "--force")) == 0
    new = snapshot(out, figures=False)
    assert set(new) == set(old_results) and new != old_results
    assert (out / "notes.txt").read_text() == "mine"
    assert not [p for p in out.iterdir() if p.name.startswith(".gearfmu")]


@pytest.mark.parametrize("command", NO_VALUES)
def test_force_with_no_computable_value_fails_and_keeps_the_old_run(tmp_path, command, capsys):
    out = tmp_path / "run"
    assert cli.main(argv(command, out)) == 0
    old = snapshot(out)
    capsys.readouterr()
    assert cli.main(argv(command, out, "--set", "dT=1e6", "--force")) == 2
    err = capsys.readouterr().err
    assert "thermal interference" in err, err
    assert snapshot(out) == old and not [p for p in out.iterdir() if p.name.startswith(".gearfmu")]


@pytest.mark.parametrize("command", ["sweep", "map", "basins", "continue"])
def test_a_first_run_with_no_computable_value_leaves_nothing(tmp_path, command, capsys):
    out = tmp_path / "run"
    assert cli.main(argv(command, out, "--set", "dT=1e6")) == 2
    assert not out.exists() or not list(out.iterdir())


def _gearfmu(*args):
    return [sys.executable, "-m", "gearfmu", *args]


KILLED = ["sweep", "s", "0", "0.4", "--num", "30", "--transient", "300", "--record", "30", "--no-settle", "--jobs",
          "1"]


def test_sigkill_of_force_at_random_moments_leaves_a_complete_run(tmp_path):
    """Ten SIGKILLs of `gearfmu sweep --force` at random moments: each leaves the old run or the new one."""
    old_dir, new_dir = tmp_path / "old", tmp_path / "new"
    subprocess.run(_gearfmu(*argv("sweep", old_dir)), check=True, capture_output=True, timeout=300)
    t0 = time.perf_counter()
    subprocess.run(_gearfmu(*KILLED, "--out", str(new_dir)), check=True, capture_output=True, timeout=300)
    duration = time.perf_counter() - t0
    old, new = snapshot(old_dir, figures=False), snapshot(new_dir, figures=False)
    rng = random.Random(35)
    seen = []
    for k in range(10):
        out = tmp_path / f"kill{k}"
        subprocess.run(["cp", "-a", str(old_dir), str(out)], check=True)
        proc = subprocess.Popen(_gearfmu(*KILLED, "--out", str(out), "--force"), stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL, start_new_session=True)
        time.sleep(rng.uniform(0.0, 1.1) * duration)
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:  # it had finished
            pass
        proc.wait(timeout=60)
        lines = []
        recover(out, lines.append)  # what the next command on the directory does first
        now = snapshot(out, figures=False)
        assert now in (old, new), f"kill {k}: neither the old run nor the new one: {sorted(now)}"
        assert not [p for p in out.iterdir() if p.name.startswith(".gearfmu")]
        seen.append("old" if now == old else "new")
    assert "old" in seen, seen  # at least one kill hit the run before its exchange
