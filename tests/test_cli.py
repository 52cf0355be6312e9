"""The gearfmu command line."""

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from gearfmu.engine.trace import Trace


def run(*args, check=True):
    res = subprocess.run([sys.executable, "-m", "gearfmu", *args], capture_output=True, text=True, timeout=600)
    if check:
        assert res.returncode == 0, res.stdout + res.stderr
    return res


@pytest.mark.parametrize("command", ["build", "simulate", "classify", "sweep", "map", "panel"])
def test_help(command):
    assert "usage: gearfmu" in run(command, "--help").stdout


@pytest.mark.parametrize("command", ["simulate", "panel", "sweep", "map", "basins", "census", "continue", "boundary",
                                     "regimes", "probability"])
def test_help_says_what_resume_and_force_do(command):
    text = " ".join(run(command, "--help").stdout.split())
    assert "--resume (where the command has it) finishes the run in DIR" in text and "--force replaces it: the new " \
        "run is computed beside the old one and exchanged with it only once it has completed" in text
    assert "--force" in text.split("--out DIR holds")[0]  # every command that writes --out takes --force


def test_classify_json():
    out = json.loads(run("classify", "--set", "s=0.39", "--set", "dT=50", "--json").stdout)
    assert set(out) >= {"motion", "period", "lambda_max"} and out["motion"] == "periodic"


def test_bad_set_is_a_clear_error():
    res = run("classify", "--set", "s", check=False)
    assert res.returncode == 2 and "NAME=VALUE" in res.stderr
    res = run("classify", "--set", "omega=1", check=False)
    assert res.returncode == 2 and "omega_h" in res.stderr
    res = run("classify", "--set", "xi=-1", check=False)
    assert res.returncode == 2 and "xi = -1" in res.stderr


def test_sweep_map_panel_write_their_files(tmp_path):
    run("sweep", "s", "0", "0.8", "--num", "9", "--set", "dT=50", "--out", str(tmp_path / "sw"),
        "--transient", "100", "--record", "16", "--starts", "2")
    for f in ("sweep.npz", "intervals.csv", "bifurcation.png"):
        assert (tmp_path / "sw" / f).stat().st_size > 0
    run("map", "dT", "20", "200", "--num", "3", "s", "0", "0.8", "--num", "2", "--out", str(tmp_path / "m"),
        "--transient", "50", "--record", "8")
    with np.load(tmp_path / "m" / "map.npz") as z:
        assert z["field_exponents"].shape == (2, 3, 2)  # (s, dT, both exponents)
    assert (tmp_path / "m" / "lle_map.png").stat().st_size > 0
    run("panel", "--set", "s=0.6", "--set", "dT=20", "--out", str(tmp_path / "p"), "--transient", "200")
    assert (tmp_path / "p" / "panel.png").stat().st_size > 0
    panel = Trace.load(tmp_path / "p" / "panel.npz")
    assert panel.metadata["motion"]["motion"] == "chaotic" and panel.parts[0].columns["poincare"].shape[1] == 2


def test_benchmark_runs():
    res = subprocess.run([sys.executable, "-m", "gearfmu.bench", "--values", "4", "--transient", "20", "--record",
                          "10", "--scipy-values", "1", "--dop853-values", "2", "--repeat", "1", "--basins", "6"],
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr
    assert "a/b = " in res.stdout and "a/d = " in res.stdout and "(e) SpurGearPair" in res.stdout
    assert "FMU and direct C give the same exponents: True" in res.stdout


def test_orbit_command_json():
    res = subprocess.run([sys.executable, "-m", "gearfmu", "orbit", "--set", "s=0.5", "--set", "dT=50", "--json"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    o = json.loads(res.stdout)
    assert o["period"] == 1 and o["stable"] and o["impacts"] == "drive" and len(o["multipliers"]) == 2
    assert abs(complex(*o["multipliers"][0]) * complex(*o["multipliers"][1]) - np.exp(-0.1 * 2 * np.pi)) < 1e-9


def test_orbit_command_failure_is_one_line():
    res = subprocess.run([sys.executable, "-m", "gearfmu", "orbit", "--set", "s=2.5", "--set", "x_max=10"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode != 0 and "Traceback" not in res.stderr and "left the FMU's bound" in res.stderr


def test_continue_basins_census_commands(tmp_path):
    run = [sys.executable, "-m", "gearfmu"]
    res = subprocess.run([*run, "continue", "s", "0.1", "0.8", "--set", "dT=50", "--switch", "--out",
                          str(tmp_path / "c"), "--json"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    kinds = [b["kind"] for b in json.loads(res.stdout)["bifurcations"]]
    assert "period-doubling" in kinds
    for f in ("branch.npz", "bifurcations.csv", "continuation.png"):
        assert (tmp_path / "c" / f).is_file()
    res = subprocess.run([*run, "basins", "--set", "s=0.6", "--set", "dT=50", "--num", "8", "6", "--transient", "300",
                          "--record", "32", "--jobs", "1", "--out", str(tmp_path / "b")],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert "attractor 0" in res.stdout and (tmp_path / "b" / "basins.png").is_file()
    res = subprocess.run([*run, "census", "s", "0.5", "0.6", "--num", "3", "--set", "dT=50", "--starts", "4",
                          "--transient", "300", "--record", "32", "--jobs", "1", "--out", str(tmp_path / "n")],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "n" / "census.png").is_file() and (tmp_path / "n" / "census.npz").is_file()


def test_info_lists_every_variable():
    res = subprocess.run([sys.executable, "-m", "gearfmu", "info"], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    lines = [ln.split() for ln in res.stdout.splitlines()[1:]]
    names = {ln[1] for ln in lines}
    assert {"s", "xi", "dT", "x", "method", "stm_xx", "x_hi"} <= names
    alpha = next(ln for ln in res.stdout.splitlines() if " alpha " in ln)
    assert "rad (shown in deg)" in alpha and "parameter" in alpha
    xi = next(ln for ln in res.stdout.splitlines() if " xi " in ln)
    assert ">= 0" in xi
    res = subprocess.run([sys.executable, "-m", "gearfmu", "info", "NoSuchModel"], capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 2 and "Traceback" not in res.stderr and "SpurGearPair" in res.stderr


QUICK = ["--transient", "5", "--record", "4", "--settle-cap", "40", "--jobs", "1"]  # settled, to a small cap

#: Every user error of the CLI's list: (arguments, exit code, words of the one stderr line).
#: OUT is a fresh directory, RUN one that holds a finished run (s 0..1, 3 values, QUICK), FILE a plain file.
CLI_ERRORS = [
    (["sweep", "s", "0", "1", "--jobs", "0", "--num", "3", "--out", "OUT"], 2, "--jobs"),
    (["sweep", "s", "0", "1", "--jobs", "-2", "--num", "3", "--out", "OUT"], 2, "--jobs"),
    (["sweep", "s", "0", "1", "--num", "-3", "--out", "OUT"], 2, "--num"),
    (["simulate", "--samples", "0", "--out", "OUT"], 2, "--samples"),
    (["basins", "--num", "0", "--out", "OUT"], 2, "--num"),
    (["orbit", "--period", "0"], 2, "--period"),
    (["sweep", "s", "0", "1", "--num", "3", "--out", "/proc/no/such/dir"], 1, "/proc/no"),
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "FILE"], 1, "--out is not a directory"),
    (["simulate", "--out", "FILE"], 1, "--out is not a directory"),
    (["sweep", "s", "0", "1", "--num", "3", "--out", "OUT", "--scheduler", "tcp://127.0.0.1:9"], 1,
     "cannot reach the Dask scheduler at tcp://127.0.0.1:9"),
    (["sweep", "s", "0", "1", "--num", "3", "--out", "OUT", "--scheduler", "nosuch"], 2,
     "invalid Dask scheduler address 'nosuch'"),
    (["classify", "--set", "nosuch=1"], 2, "valid names: F_h, F_m, alpha"),
    (["sweep", "nosuch", "0", "1", "--num", "3", "--out", "OUT"], 2, "valid names:"),
    (["classify", "--set", "x=1"], 2, "'x' is an output of SpurGearMesh"),
    (["sweep", "s", "0", "1", "--num", "3", "--set", "xi=-1", "--out", "OUT"], 2, "xi = -1 is invalid"),
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "OUT", "--resume"], 2, "holds no run to resume"),
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "RUN"], 2, "holds a run of 'gearfmu sweep' already"),
    (["sweep", "s", "0", "2", "--num", "3", *QUICK, "--out", "RUN", "--resume"], 2,
     "other settings: values"),
    (["sweep", "s", "0", "1", "--num", "3", "--transient", "7", "--record", "4", "--jobs", "1", "--out", "RUN",
      "--resume"], 2, "settings.transient (5 -> 7)"),
    # a refused start leaves the directory as it was (RUN unchanged, OUT not created)
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "RUN", "--resume", "--force"], 2,
     "argument --force: not allowed with argument --resume"),
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "RUN", "--force", "--scheduler", "tcp://127.0.0.1:9"], 1,
     "cannot reach the Dask scheduler"),
    (["NODASK", "sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "RUN", "--force", "--scheduler",
      "tcp://127.0.0.1:9"], 1, "pip install 'gearfmu[distributed]'"),
    (["NODASK", "census", "s", "0", "1", "--num", "3", *QUICK, "--out", "OUT", "--scheduler", "tcp://127.0.0.1:9"],
     1, "pip install 'gearfmu[distributed]'"),
    (["sweep", "s", "0", "2", "--num", "3", *QUICK, "--out", "RUN", "--force", "--set", "xi=-1"], 2, "xi = -1"),
    #
    (["classify", "--set", "omega_h=0"], 2, "omega_h = 0 is invalid"),
    (["simulate", "--set", "omega_h=0", "--out", "OUT"], 2, "omega_h = 0 is invalid"),
    (["panel", "--set", "omega_h=0", "--out", "OUT"], 2, "omega_h = 0 is invalid"),
    (["orbit", "--set", "omega_h=0"], 2, "omega_h = 0 is invalid"),
    (["continue", "s", "0.1", "0.2", "--set", "omega_h=0", "--out", "OUT"], 2, "omega_h = 0 is invalid"),
    (["continue", "omega_h", "0", "1", "--out", "OUT"], 2, "omega_h = 0 is invalid"),
    (["simulate", "--set", "dT=400", "--out", "OUT"], 2, "largest admissible dT"),
    (["simulate", "--dpi", "100000", "--out", "OUT"], 2, "--dpi: 100000 is too large: it must be <= 1200"),
    (["sweep", "s", "0", "1", "--num", "100000000", "--out", "OUT"], 2, "pass --allow-large"),
    (["map", "s", "0", "1", "--num", "20000", "dT", "20", "30", "--num", "20000", "--out", "OUT"], 2,
     "pass --allow-large"),
    (["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", "LIST", "--resume"], 2, "not a gearfmu run"),
    (["basins", "--num", "5", "6", "7", "--out", "OUT"], 2, "--num takes N (a square grid) or NX NV, not 3"),
    (["sweep", "s", "0", "1", "--num", "3", "--out", ""], 2, "--out is empty"),
    (["continue", "s", "0.1", "0.8", "--set", "dT=50", "--overlay", "MISSING", "--out", "OUT"], 1,
     "--overlay: no such file"),
    (["continue", "dT", "20", "30", "--overlay", "RUN/sweep.npz", "--out", "OUT"], 2,
     "sweeps s, the continuation dT"),
    (["sweep", "s", "0", "1", "--num", "3", "--set", "s=0.3", "--out", "OUT"], 2, "s is swept and also fixed"),
    (["census", "s", "0", "1", "--num", "3", "--set", "s=0.3", "--out", "OUT"], 2, "s is swept and also fixed"),
    (["basins", "--num", "3", "--set", "x0=0.3", "--out", "OUT"], 2, "x0 is swept and also fixed"),
    (["sweep", "s", "nan", "1", "--num", "3", "--out", "OUT"], 2, "'nan' is not a finite number"),
    (["orbit", "--guess", "nan,0"], 2, "two finite numbers"),
]

#: Hides dask from the import system: what a plain ``pip install .`` has.
NO_DASK = "import sys; sys.modules['distributed'] = None; from gearfmu.cli import main; sys.exit(main(sys.argv[1:]))"


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("finished") / "run"
    run("sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", str(out))
    return out


@pytest.mark.parametrize("args, code, words", CLI_ERRORS, ids=[" ".join(c[0][:1] + [c[2]]) for c in CLI_ERRORS])
def test_user_errors_are_one_line_without_traceback(tmp_path, finished_run, args, code, words):
    (tmp_path / "file").write_text("not a directory")
    (tmp_path / "list").mkdir()
    (tmp_path / "list" / "run.json").write_text("[1, 2, 3]")
    where = {"OUT": str(tmp_path / "out"), "RUN": str(finished_run), "FILE": str(tmp_path / "file"),
             "LIST": str(tmp_path / "list"), "MISSING": str(tmp_path / "missing.npz"),
             "RUN/sweep.npz": str(finished_run / "sweep.npz")}
    args = [where.get(a, a) for a in args]
    before = snapshot(finished_run)
    command = [sys.executable, "-c", NO_DASK, *args[1:]] if args[0] == "NODASK" else [sys.executable, "-m",
                                                                                       "gearfmu", *args]
    start = time.monotonic()
    res = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert res.returncode == code, res.stderr
    assert "Traceback" not in res.stderr and "Traceback" not in res.stdout
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr  # one line, usage errors too (no argparse usage block)
    assert words in lines[0], lines[0]
    assert time.monotonic() - start < 60  # an unreachable scheduler fails fast
    assert not (tmp_path / "out").exists()  # a failed start writes no run and makes no directory
    assert snapshot(finished_run) == before  # nor touches the run that is there


def snapshot(directory):
    return {str(p.relative_to(directory)): p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


def test_force_keeps_the_old_run_until_the_new_one_has_completed(tmp_path):
    """--force on a finished run deletes nothing up front, and replaces every result file."""
    args = ["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", str(tmp_path)]
    run(*args)
    (tmp_path / "notes.txt").write_text("mine")
    old = snapshot(tmp_path)
    res = run(*args, "--force", "--resume", check=False)
    assert res.returncode == 2 and snapshot(tmp_path) == old
    run(*args, "--force")  # same settings: recomputed, the same results
    new = snapshot(tmp_path)
    assert set(new) == set(old) and new["sweep.npz"] == old["sweep.npz"] and new["notes.txt"] == b"mine"
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".gearfmu")]


def test_a_killed_worker_is_one_line_and_resume_finishes(tmp_path):
    """A pool worker killed mid-run (as the OOM killer would) stops the run with one line."""
    args = ["sweep", "s", "0.3", "0.8", "--num", "64", "--transient", "20000", "--record", "16", "--no-settle",
            "--jobs", "2", "--out", str(tmp_path)]
    p = subprocess.Popen([sys.executable, "-m", "gearfmu", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True)
    deadline = time.time() + 120
    while time.time() < deadline and not list(tmp_path.glob("chunks/chunk_*.npz")):
        time.sleep(0.05)
    workers = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert workers, "no worker processes"
    os.kill(int(workers[0]), signal.SIGKILL)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 1, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "a worker process died" in lines[0] and "--resume" in lines[0], err
    assert list(tmp_path.glob("chunks/chunk_*.npz"))  # the finished chunks survive
    run(*args, "--resume")
    assert (tmp_path / "sweep.npz").is_file()


def test_force_replaces_a_run(tmp_path):
    args = ["sweep", "s", "0", "1", "--num", "3", *QUICK, "--out", str(tmp_path)]
    run(*args)
    res = run(*args[:-2], "--transient", "6", "--out", str(tmp_path), "--force")
    assert '"transient": 6' in (tmp_path / "run.json").read_text()
    assert "Traceback" not in res.stderr


def test_ctrl_c_says_how_to_finish(tmp_path):
    """SIGINT mid-sweep: one line, exit 130, no worker left behind; --resume then finishes the run."""
    args = ["sweep", "s", "0.3", "0.8", "--num", "64", "--transient", "20000", "--record", "16", "--no-settle",
            "--jobs", "2", "--out", str(tmp_path)]
    # SIGINT is ignored in processes started in the background by a shell (and inherited): restore it
    p = subprocess.Popen([sys.executable, "-m", "gearfmu", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 120
    while time.time() < deadline and not list(tmp_path.glob("chunks/chunk_*.npz")):
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    assert err.strip() == "gearfmu: interrupted — rerun with --resume to finish"
    assert not (tmp_path / "sweep.npz").exists()
    time.sleep(1.0)
    left = subprocess.run(["pgrep", "-f", str(tmp_path)], capture_output=True, text=True).stdout.split()
    assert not left, "worker processes left behind"
    run(*args, "--resume")
    assert (tmp_path / "sweep.npz").is_file()


def test_paper_only_unknown_name_is_one_line(tmp_path):
    from pathlib import Path

    paper = Path(__file__).resolve().parent.parent / "scenarios" / "paper.py"
    res = subprocess.run([sys.executable, str(paper), "--out", str(tmp_path), "--only", "nosuch"],
                         capture_output=True, text=True, timeout=300)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "nosuch" in res.stderr


def test_info_reads_any_fmu_file_in_aligned_columns(tmp_path):
    """`gearfmu info PATH.fmu` for any FMU; columns fit the longest name."""
    from gearfmu.fmi.build import build_fmu

    path = build_fmu("SpurGearPair", tmp_path).path
    res = run("info", str(path))
    head, *rows = res.stdout.splitlines()
    assert head.startswith("SpurGearPair 1.6.0: 56 variables")
    assert any(" max_steps_per_call " in r for r in rows) and any(" der(w_1) " in r for r in rows)
    starts = {next(r.index(f" {c} ") for c in ("parameter", "input", "output", "local") if f" {c} " in r)
              for r in rows}
    assert len(starts) == 1  # the causality column starts at one place on every row
    module = next(r for r in rows if " module " in r)
    assert "m (shown in mm)" in module and "0.005" in module
    bad = run("info", str(tmp_path / "nothing.fmu"), check=False)
    assert bad.returncode == 2 and "is not a readable FMU" in bad.stderr and "Traceback" not in bad.stderr


RUN_COMMANDS = {
    "map": ["map", "s", "0.1", "0.3", "--num", "2", "dT", "20", "40", "--num", "2"],
    "basins": ["basins", "--num", "3", "2", "--set", "s=0.2"],
    "census": ["census", "s", "0.2", "0.3", "--num", "2", "--starts", "2"],
}


@pytest.mark.parametrize("command", list(RUN_COMMANDS))
def test_force_keeps_every_run_commands_old_run_until_the_new_one_has_completed(tmp_path, command, capsys):
    """Map, basins and census: a refused --force changes nothing; a good one replaces all."""
    from gearfmu import cli

    out = tmp_path / "run"
    base = [*RUN_COMMANDS[command], "--transient", "5", "--record", "8", "--jobs", "1", "--out", str(out)]
    assert cli.main(base) == 0
    old = snapshot(out)
    assert cli.main([*base, "--force", "--set", "xi=-1"]) == 2 and snapshot(out) == old
    assert cli.main([*base, "--force", "--scheduler", "tcp://127.0.0.1:9"]) == 1 and snapshot(out) == old
    replaced = [*RUN_COMMANDS[command], "--transient", "6", "--record", "8", "--jobs", "1", "--out", str(out)]
    assert cli.main([*replaced, "--force"]) == 0
    assert '"transient": 6' in (out / "run.json").read_text() and set(snapshot(out)) == set(old)
    assert not [p for p in out.iterdir() if p.name.startswith(".gearfmu")]
    capsys.readouterr()
