"""gearfmu.engine.store: atomic writes, deterministic npz, the chunk store of a resumable run."""

import os

import numpy as np
import pytest

from gearfmu.engine.rundir import NoResultError, RunDirectory, held_run, recover, require_values
from gearfmu.engine.store import (
    ChunkStore,
    NoRunError,
    SettingsMismatch,
    atomic_write,
    load_npz,
    save_npz,
    settings_difference,
)


def test_save_npz_is_deterministic(tmp_path):
    arrays = {"a": np.arange(5.0), "b": np.array(["x", "yy"])}
    save_npz(tmp_path / "1.npz", arrays)
    save_npz(tmp_path / "2.npz", arrays)
    assert (tmp_path / "1.npz").read_bytes() == (tmp_path / "2.npz").read_bytes()
    back = load_npz(tmp_path / "1.npz")
    assert np.array_equal(back["a"], arrays["a"]) and list(back["b"]) == ["x", "yy"]


def test_atomic_write_leaves_old_file_when_writer_fails(tmp_path):
    target = tmp_path / "f.txt"
    target.write_text("old")

    def failing(tmp):
        tmp.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError):
        atomic_write(target, failing)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.txt"]  # no temporary left behind


def test_chunk_store_new_resume_and_mismatch(tmp_path):
    store = ChunkStore(tmp_path / "run", {"analysis": "sweep", "n": 1}, resume=False)
    assert store.load(0) is None
    store.save(0, {"period": np.array([1, 2])})
    with pytest.raises(FileExistsError, match="holds a run already"):
        ChunkStore(tmp_path / "run", {"analysis": "sweep", "n": 1}, resume=False)
    with pytest.raises(ValueError, match="other settings"):
        ChunkStore(tmp_path / "run", {"analysis": "sweep", "n": 2}, resume=True)
    again = ChunkStore(tmp_path / "run", {"analysis": "sweep", "n": 1}, resume=True)
    assert np.array_equal(again.load(0)["period"], [1, 2]) and again.load(1) is None
    assert sorted(os.listdir(tmp_path / "run" / "chunks")) == ["chunk_000000.npz"]


CONFIG = {"analysis": "sweep", "transient": 100, "values": [0.1, 0.2]}


def stored_run(tmp_path):
    store = ChunkStore(tmp_path / "run", CONFIG, resume=False)
    for i in range(3):
        store.save(i, {"period": np.array([i, i])}, values=(0.1 * i, 0.1 * i + 0.05))
    return store


def reopen(tmp_path, reports):
    return ChunkStore(tmp_path / "run", CONFIG, resume=True, report=reports.append)


def test_damaged_truncated_and_foreign_chunks_are_reported_and_not_used(tmp_path):
    """A chunk file is used only if it is whole and of this run, chunk and values."""
    store = stored_run(tmp_path)
    # truncated
    f0 = store.path(0)
    f0.write_bytes(f0.read_bytes()[:-20])
    # foreign: chunk 1 of a run with other settings, copied in
    other = ChunkStore(tmp_path / "other", dict(CONFIG, transient=5), resume=False)
    other.save(1, {"period": np.array([7, 7])}, values=(0.1, 0.15))
    store.path(1).write_bytes(other.path(1).read_bytes())
    # garbage
    (store.chunk_dir / "chunk_000003.npz").write_bytes(b"not a zip at all")
    reports: list[str] = []
    again = reopen(tmp_path, reports)
    assert again.load(0, (0.0, 0.05)) is None and again.load(1, (0.1, 0.15)) is None
    assert again.load(3, ()) is None
    assert np.array_equal(again.load(2, (0.2, 0.25))["period"], [2, 2])
    assert len(reports) == 3 and all("\n" not in r and "recomputing" in r for r in reports)
    assert "truncated" in reports[0] and "another run" in reports[1] and "chunk_000003" in reports[2]
    # the right file but asked for other values, or moved to another index
    assert again.load(2, (0.3, 0.35)) is None and "other values" in reports[-1]
    store.path(2).rename(store.path(4))
    assert again.load(4) is None and "chunk 2 of this run" in reports[-1]


def test_run_json_waits_for_the_first_chunk_and_resume_needs_a_run(tmp_path):
    """Nothing computed, nothing written; --resume on an empty directory is refused."""
    ChunkStore(tmp_path / "run", CONFIG, resume=False)
    assert not (tmp_path / "run" / "run.json").exists()
    with pytest.raises(NoRunError, match="holds no run"):
        ChunkStore(tmp_path / "empty", CONFIG, resume=True)


def test_other_settings_are_named_and_force_replaces(tmp_path):
    stored_run(tmp_path)
    with pytest.raises(SettingsMismatch) as info:
        ChunkStore(tmp_path / "run", dict(CONFIG, transient=500, record=8), resume=True)
    text = str(info.value)
    assert "transient (100 -> 500)" in text and "record (not in the stored run)" in text and "values" not in text
    with pytest.raises(FileExistsError, match="--force"):
        ChunkStore(tmp_path / "run", dict(CONFIG, transient=500), resume=False)
    assert settings_difference({"a": {"b": 1}}, {"a": {"b": 2}}) == ["a.b (1 -> 2)"]


def snapshot(run):
    return {str(p.relative_to(run)): p.read_bytes() for p in sorted(run.rglob("*")) if p.is_file()}


def test_force_keeps_the_old_run_until_the_new_one_has_completed(tmp_path):
    """The old run (settings, chunks, result files) stays whole while the new one runs beside it."""
    stored_run(tmp_path)
    run = tmp_path / "run"
    (run / "sweep.npz").write_bytes(b"old result")
    (run / "bifurcation.png").write_bytes(b"old figure")
    (run / "notes.txt").write_text("the user's own file")
    before = snapshot(run)
    with RunDirectory(run, "sweep", force=True) as work:
        assert work != run and work.parent == run and not any(work.iterdir())  # a fresh staging folder
        new = ChunkStore(work, dict(CONFIG, transient=500), resume=False)
        assert all(new.load(i) is None for i in range(3))
        new.save(1, {"period": np.array([7])}, [0.5])
        (work / "sweep.npz").write_bytes(b"new result")
        assert {k: v for k, v in snapshot(run).items() if not k.startswith(".gearfmu")} == before
    names = sorted(str(p.relative_to(run)) for p in run.rglob("*"))
    assert names == ["chunks", "chunks/chunk_000001.npz", "notes.txt", "run.json", "sweep.npz"]  # no stale figure
    assert '"transient": 500' in (run / "run.json").read_text()
    again = ChunkStore(run, dict(CONFIG, transient=500), resume=True)
    assert list(again.load(1, [0.5])["period"]) == [7]
    with pytest.raises(ValueError, match="exclude each other"):
        RunDirectory(run, "sweep", resume=True, force=True)


def test_a_failed_or_interrupted_replacement_leaves_the_old_run(tmp_path):
    stored_run(tmp_path)
    run = tmp_path / "run"
    before = snapshot(run)
    for error in (OSError("disk gone"), KeyboardInterrupt(), NoResultError("nothing computed")):
        with pytest.raises(type(error)), RunDirectory(run, "sweep", force=True) as work:
            ChunkStore(work, dict(CONFIG, transient=500), resume=False).save(0, {"period": np.array([7])}, [0.0])
            raise error
        assert snapshot(run) == before and sorted(p.name for p in run.iterdir()) == ["chunks", "run.json"]


def test_a_refused_run_names_the_command_that_made_the_directory(tmp_path):
    stored_run(tmp_path)
    with pytest.raises(FileExistsError, match="holds a run of 'gearfmu sweep' already; pass --resume to finish it"):
        RunDirectory(tmp_path / "run", "sweep")
    with pytest.raises(FileExistsError, match="holds a run of 'gearfmu sweep' already; pass --force"):
        RunDirectory(tmp_path / "run", "continue")
    with pytest.raises(ValueError, match="not of 'gearfmu map'"):
        RunDirectory(tmp_path / "run", "map", resume=True)
    (tmp_path / "c").mkdir()
    (tmp_path / "c" / "branch.npz").write_bytes(b"a branch")
    assert held_run(tmp_path / "c") == "continue" and held_run(tmp_path / "nothing") is None
    with pytest.raises(NoRunError, match="holds no run"):
        RunDirectory(tmp_path / "nothing", "sweep", resume=True)
    assert not (tmp_path / "nothing").exists()


def test_a_new_run_without_any_value_leaves_nothing(tmp_path):
    run = tmp_path / "fresh"
    with pytest.raises(NoResultError), RunDirectory(run, "sweep") as work:
        assert work == run
        ChunkStore(work, CONFIG, resume=False).save(0, {"period": np.array([7])}, [0.0])
        require_values(np.array(["invalid", "invalid"]), np.array(["refused", "refused"]), "sweep")
    assert not run.exists()
    require_values(np.array(["invalid", "periodic"]), np.array(["refused", ""]), "sweep")  # one value: an answer


@pytest.mark.parametrize("step", range(7))  # 3 renames aside, 3 in; 6: every rename done, the folders left
def test_an_exchange_killed_at_any_rename_is_rolled_forward(tmp_path, monkeypatch, step):
    """A kill between any two renames of the exchange: the next open finishes it (the new run, whole)."""
    stored_run(tmp_path)
    run = tmp_path / "run"
    (run / "sweep.npz").write_bytes(b"old result")
    (run / "notes.txt").write_text("the user's own file")
    with RunDirectory(tmp_path / "reference", "sweep") as ref:
        ChunkStore(ref, dict(CONFIG, transient=500), resume=False).save(0, {"period": np.array([7])}, [0.0])
        (ref / "sweep.npz").write_bytes(b"new result")
    expected = {**snapshot(tmp_path / "reference"), "notes.txt": b"the user's own file"}
    real, calls = os.replace, []

    def killed(src, dst):
        calls.append(src)
        if len(calls) > step:
            raise SystemExit("killed")  # what SIGKILL leaves: no cleanup below this point runs
        return real(src, dst)

    dead = 2**22 + 4321  # beyond pid_max here: no such process
    monkeypatch.setattr(os, "getpid", lambda: dead)
    monkeypatch.setattr("gearfmu.engine.rundir.shutil.rmtree", lambda *a, **k: None)  # a kill cleans up nothing
    try:
        with RunDirectory(run, "sweep", force=True) as work:
            ChunkStore(work, dict(CONFIG, transient=500), resume=False).save(0, {"period": np.array([7])}, [0.0])
            (work / "sweep.npz").write_bytes(b"new result")
            monkeypatch.setattr(os, "replace", killed)
    except SystemExit:
        pass
    monkeypatch.undo()
    reports = []
    recover(run, reports.append)
    assert snapshot(run) == expected
    assert len(reports) == 1 and sorted(p.name for p in run.iterdir()) == [
        "chunks", "notes.txt", "run.json", "sweep.npz"]


def test_a_run_json_that_is_not_an_object_is_refused(tmp_path):
    (tmp_path / "run.json").write_text("[1, 2]")
    with pytest.raises(SettingsMismatch, match="not a gearfmu run"):
        ChunkStore(tmp_path, CONFIG, resume=True)
    assert settings_difference({"a": {"b": 1}}, {"a": {"b": 2}}) == ["a.b (1 -> 2)"]


def test_an_exchange_cut_short_by_a_kill_is_undone_on_the_next_open(tmp_path):
    """A SIGKILL between the exchange's renames leaves the old run aside: the next open puts it back."""
    stored_run(tmp_path)
    run = tmp_path / "run"
    before = {p.relative_to(run): p.read_bytes() for p in run.rglob("*") if p.is_file()}
    dead = 2**22 + 12345  # beyond pid_max here: no such process
    aside = run / f".gearfmu-old-run.{dead}"
    aside.mkdir()
    for name in ("run.json", "chunks"):
        os.replace(run / name, aside / name)  # what a kill right after moving the old run aside leaves
    (run / f".gearfmu-new-run.{dead}").mkdir()  # and its staging folder
    (run / "chunks").mkdir()  # the new run's chunks were already in place, its run.json not yet
    (run / "chunks" / "chunk_000000.npz").write_bytes(b"the new run's first chunk")
    reports = []
    again = ChunkStore(run, CONFIG, resume=True, report=reports.append)
    assert {p.relative_to(run): p.read_bytes() for p in run.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in run.iterdir()) == ["chunks", "run.json"]
    assert len(reports) == 1 and "put back" in reports[0] and again.load(0, (0.0, 0.05)) is not None
