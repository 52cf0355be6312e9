"""gearfmu.store: atomic writes, deterministic npz, the chunk store of a resumable run."""

import os

import numpy as np
import pytest

from gearfmu.store import ChunkStore, atomic_write, load_npz, save_npz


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
    store = ChunkStore(tmp_path / "run", {"kind": "sweep", "n": 1}, resume=False)
    assert store.load(0) is None
    store.save(0, {"period": np.array([1, 2])})
    with pytest.raises(FileExistsError, match="holds a run already"):
        ChunkStore(tmp_path / "run", {"kind": "sweep", "n": 1}, resume=False)
    with pytest.raises(ValueError, match="other settings"):
        ChunkStore(tmp_path / "run", {"kind": "sweep", "n": 2}, resume=True)
    again = ChunkStore(tmp_path / "run", {"kind": "sweep", "n": 1}, resume=True)
    assert np.array_equal(again.load(0)["period"], [1, 2]) and again.load(1) is None
    assert sorted(os.listdir(tmp_path / "run" / "chunks")) == ["chunk_000000.npz"]
