"""The chunk store of a resumable run: every finished chunk on disk at once, a run never lost.

Written with :mod:`gearfmu.files` (atomic renames, deterministic ``.npz``), so a reader or a resumed run sees a
whole file or none.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import zipfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..files import atomic_write, load_npz, save_npz
from .rundir import NoRunError, recover

__all__ = ["ChunkStore", "SettingsMismatch", "atomic_write", "load_npz", "save_npz",
           "settings_difference"]


class SettingsMismatch(ValueError):
    """``--resume`` with other settings than the run in the directory; the message names them."""


def _describe(value: Any) -> str:
    text = json.dumps(value, sort_keys=True)
    return text if len(text) <= 40 else f"{text[:37]}..."


def settings_difference(old: Mapping[str, Any], new: Mapping[str, Any]) -> list[str]:
    """Return every setting that differs between two run configurations, e.g. ``transient (1000 -> 500)``.

    Parameters
    ----------
    old, new : mapping
        The two configurations (``run.json``).

    Returns
    -------
    list of str
        One entry per differing setting.
    """
    out = []
    for key in sorted(set(old) | set(new)):
        if key not in new:
            out.append(f"{key} (only in the stored run)")
        elif key not in old:
            out.append(f"{key} (not in the stored run)")
        elif old[key] != new[key]:
            if isinstance(old[key], dict) and isinstance(new[key], dict):
                out.extend(f"{key}.{d}" for d in settings_difference(old[key], new[key]))
            else:
                out.append(f"{key} ({_describe(old[key])} -> {_describe(new[key])})")
    return out


def _report(line: str) -> None:
    print(f"gearfmu: {line}", file=sys.stderr)


class ChunkStore:
    """The directory of one resumable run: ``run.json`` (its settings) and ``chunks/chunk_NNNNNN.npz``.

    Every chunk file records the run it belongs to (``_run``: a hash of ``run.json``), its index and its
    swept values; on resume a chunk that is damaged, truncated or from another run is reported on one line
    and recomputed, never used. ``run.json`` is written with the first finished chunk, so a run that fails
    before computing anything (bad settings, an unreachable scheduler) leaves the directory as it was.

    Replacing a run is not the store's work: :class:`~gearfmu.engine.rundir.RunDirectory` runs a replacement in a
    fresh staging folder and exchanges it with the old run once it has completed. Opening a store finishes or
    undoes what a killed exchange left (:func:`~gearfmu.engine.rundir.recover`).

    Parameters
    ----------
    out : path-like
        The run directory (created with the first chunk).
    config : dict
        The run's settings; written to ``run.json`` on a new run, compared with it on resume.
    resume : bool
        Continue the run already in ``out`` (its finished chunks are loaded, not recomputed).
    report : callable, optional
        Receives one line per chunk that cannot be used (default: printed to stderr).

    Raises
    ------
    FileExistsError
        ``out`` holds a run and ``resume`` is not given.
    NoRunError
        ``resume`` on a directory without a run.
    SettingsMismatch
        ``resume`` with other settings than the run in ``out`` (the message names them), or a ``run.json``
        that is not a JSON object.
    """

    def __init__(self, out: str | os.PathLike[str], config: Mapping[str, Any], resume: bool,
                 report: Callable[[str], None] = _report) -> None:
        self.out = Path(out)
        self.report = report
        cfg_file = self.out / "run.json"
        self._text = json.dumps(config, sort_keys=True, indent=1)
        self.run_hash = hashlib.sha256(self._text.encode()).hexdigest()[:32]
        self.chunk_dir = self.out / "chunks"
        recover(self.out, report)
        self._written = False
        if not cfg_file.is_file():
            if resume:
                raise NoRunError(f"{self.out} holds no run to resume (no run.json); run without --resume")
            return
        if not resume:
            raise FileExistsError(f"{self.out} holds a run already; pass --resume (resume=True) to finish it, "
                                  "--force (force=True) to replace it, or choose another directory")
        diff = settings_difference(_stored_config(cfg_file), json.loads(self._text))
        if diff:
            raise SettingsMismatch(f"the run in {self.out} has other settings: {'; '.join(diff)}; resume it "
                                   "with its own settings, or pass --force to replace it")
        self._written = True

    def begin(self) -> None:
        """Write ``run.json`` now (a run of several phases, each with a store of its own under ``chunks/``).

        Afterwards the directory holds the run, and a resume compares its settings with it.
        """
        if not self._written:
            atomic_write(self.out / "run.json", lambda tmp: tmp.write_text(self._text))
            self._written = True

    def path(self, index: int) -> Path:
        """Return the file of chunk ``index``.

        Parameters
        ----------
        index : int
            The chunk.

        Returns
        -------
        Path
            Its file.
        """
        return self.chunk_dir / f"chunk_{index:06d}.npz"

    def load(self, index: int, values: Sequence[float] | None = None) -> dict[str, np.ndarray] | None:
        """Return the stored arrays of chunk ``index`` (without the record fields), or None.

        None when it has not finished, and also, with a one-line report, when the file is damaged,
        truncated, or belongs to another run, another chunk or other values: the caller recomputes it.

        Parameters
        ----------
        index : int
            The chunk.
        values : sequence of float, optional
            The values it must hold.

        Returns
        -------
        dict or None
            Its arrays, or None.
        """
        f = self.path(index)
        if not f.is_file():
            return None
        try:
            arrays = load_npz(f)
        except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as exc:
            return self.reject(index, f"damaged or truncated ({type(exc).__name__})")
        why = self._foreign(arrays, index, values)
        if why:
            return self.reject(index, why)
        return {k: v for k, v in arrays.items() if not k.startswith("_")}

    def reject(self, index: int, why: str) -> None:
        """Report chunk ``index`` as unusable (it is recomputed and overwritten).

        Parameters
        ----------
        index : int
            The chunk.
        why : str
            The reason, reported on one line.
        """
        self.report(f"{self.path(index).name} in {self.chunk_dir} is {why}; recomputing it")
        return None

    def _foreign(self, arrays: Mapping[str, np.ndarray], index: int, values: Sequence[float] | None) -> str:
        if "_run" not in arrays or "_index" not in arrays:
            return "not a chunk of a gearfmu run (no run record)"
        if str(arrays["_run"]) != self.run_hash:
            return f"from another run (run {str(arrays['_run'])[:12]}, this run {self.run_hash[:12]})"
        if int(arrays["_index"]) != index:
            return f"chunk {int(arrays['_index'])} of this run, not chunk {index}"
        if values is not None and not np.array_equal(arrays.get("_values"), np.asarray(values, dtype=float)):
            return "for other values than this chunk's"
        return ""

    def save(self, index: int, arrays: Mapping[str, np.ndarray], values: Sequence[float] = ()) -> None:
        """Store chunk ``index`` with its run record (atomically); the first save also writes run.json.

        Parameters
        ----------
        index : int
            The chunk.
        arrays : mapping
            Its arrays.
        values : sequence of float
            The values it holds.
        """
        record = {"_run": np.array(self.run_hash), "_index": np.array(index, dtype=np.int64),
                  "_values": np.asarray(values, dtype=float)}
        if self._written:
            save_npz(self.path(index), {**arrays, **record})
            return
        atomic_write(self.out / "run.json", lambda tmp: tmp.write_text(self._text))  # creates the directories
        save_npz(self.path(index), {**arrays, **record})
        self._written = True


def _stored_config(cfg_file: Path) -> dict[str, Any]:
    """Return the settings stored in ``run.json``, refusing one that is damaged or not a JSON object."""
    try:
        old = json.loads(cfg_file.read_text())
    except (ValueError, UnicodeDecodeError):
        raise SettingsMismatch(f"{cfg_file} is damaged (not JSON); pass --force to replace the run") from None
    if not isinstance(old, dict):
        raise SettingsMismatch(f"{cfg_file} is not a gearfmu run (JSON {type(old).__name__}, not an object); "
                               "pass --force to replace it") from None
    return old
