"""Files that survive a kill: atomic writes, deterministic ``.npz``, and the chunk store of a resumable run.

Everything is written to a temporary name beside its target and renamed into
place, so a reader (or a resumed run) sees a whole file or none. ``.npz`` files
carry fixed timestamps: the same arrays give the same bytes.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ChunkStore", "atomic_write", "load_npz", "save_npz"]


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` for a temporary file beside ``path``, then rename it to ``path``.

    Safe against concurrent writers of the same content (each has its own temporary name) and against a
    kill at any moment (the target is either the old file or the whole new one).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.{os.getpid()}.part")
    try:
        write(tmp)
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()
    return target


def save_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> Path:
    """np.savez with fixed timestamps (deterministic bytes), written atomically."""

    def write(tmp: Path) -> None:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for name, arr in arrays.items():
                buf = io.BytesIO()
                np.lib.format.write_array(buf, np.asarray(arr), allow_pickle=False)
                info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
                info.compress_type = zipfile.ZIP_DEFLATED
                z.writestr(info, buf.getvalue())

    return atomic_write(path, write)


def load_npz(path: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """Read every array of an ``.npz`` (no pickles)."""
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


class ChunkStore:
    """The directory of one resumable run: ``run.json`` (its settings) and ``chunks/chunk_NNNNNN.npz``.

    Parameters
    ----------
    out : path-like
        The run directory (created).
    config : dict
        The run's settings; written to ``run.json`` on a new run, compared with it on resume.
    resume : bool
        Continue the run already in ``out`` (its finished chunks are loaded, not recomputed).

    Raises
    ------
    FileExistsError
        ``out`` holds a run and ``resume`` is False.
    ValueError
        ``resume`` with other settings than the run in ``out``.
    """

    def __init__(self, out: str | os.PathLike[str], config: Mapping[str, Any], resume: bool) -> None:
        self.out = Path(out)
        self.out.mkdir(parents=True, exist_ok=True)
        cfg_file = self.out / "run.json"
        text = json.dumps(config, sort_keys=True, indent=1)
        if cfg_file.is_file():
            if not resume:
                raise FileExistsError(f"{self.out} holds a run already; pass resume=True (--resume) to finish it, "
                                      "or choose another directory")
            if cfg_file.read_text() != text:
                raise ValueError(f"the run in {self.out} has other settings; cannot resume it with these")
        else:
            atomic_write(cfg_file, lambda tmp: tmp.write_text(text))
        self.chunk_dir = self.out / "chunks"
        self.chunk_dir.mkdir(exist_ok=True)

    def path(self, index: int) -> Path:
        """Return the file of chunk ``index``."""
        return self.chunk_dir / f"chunk_{index:06d}.npz"

    def load(self, index: int) -> dict[str, np.ndarray] | None:
        """Return the stored arrays of chunk ``index``, or None when it has not finished."""
        f = self.path(index)
        return load_npz(f) if f.is_file() else None

    def save(self, index: int, arrays: Mapping[str, np.ndarray]) -> None:
        """Store chunk ``index`` (atomically)."""
        save_npz(self.path(index), arrays)
