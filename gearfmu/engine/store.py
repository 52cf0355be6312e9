"""The chunk store of a resumable run: every finished chunk on disk at once, a run never lost.

Written with :mod:`gearfmu.files` (atomic renames, deterministic ``.npz``), so a reader or a resumed run sees a
whole file or none.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import sys
import zipfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ..files import atomic_write, load_npz, save_npz

__all__ = ["RESULT_FILES", "ChunkStore", "NoRunError", "SettingsMismatch", "atomic_write", "load_npz", "save_npz",
           "settings_difference"]


class NoRunError(ValueError):
    """``--resume`` on a directory that holds no run (no ``run.json``)."""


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


#: What a run leaves in its directory besides ``run.json`` and ``chunks/``: the result files of every command
#: that writes a run (a replaced run's are moved away with it, so that no stale result stays beside the new one).
RESULT_FILES = ("sweep.npz", "intervals.csv", "map.npz", "basins.npz", "census.npz", "attractors.csv",
                *(f"{stem}.{ext}" for stem in ("bifurcation", "lle_map", "basins", "census")
                  for ext in ("png", "pdf", "svg")))


class ChunkStore:
    """The directory of one resumable run: ``run.json`` (its settings) and ``chunks/chunk_NNNNNN.npz``.

    Every chunk file records the run it belongs to (``_run``: a hash of ``run.json``), its index and its
    swept values; on resume a chunk that is damaged, truncated or from another run is reported on one line
    and recomputed, never used. ``run.json`` is written with the first finished chunk, so a run that fails
    before computing anything (bad settings, an unreachable scheduler) leaves the directory as it was.

    Replacing a run (``force``) deletes nothing up front: the old run stays whole until the new run's first
    chunk has been computed and written (beside it, in a hidden staging directory). Only then are the old
    ``run.json``, ``chunks/`` and result files (:data:`RESULT_FILES`) moved aside, the new run renamed into
    place, and the old one deleted; a failure during that exchange puts the old run back.

    Parameters
    ----------
    out : path-like
        The run directory (created with the first chunk).
    config : dict
        The run's settings; written to ``run.json`` on a new run, compared with it on resume.
    resume : bool
        Continue the run already in ``out`` (its finished chunks are loaded, not recomputed).
    force : bool
        Replace a run already in ``out`` once the new run's first chunk is written. Excludes ``resume``.
    report : callable, optional
        Receives one line per chunk that cannot be used (default: printed to stderr).

    Raises
    ------
    FileExistsError
        ``out`` holds a run and neither ``resume`` nor ``force`` is given.
    NoRunError
        ``resume`` on a directory without a run.
    SettingsMismatch
        ``resume`` with other settings than the run in ``out`` (the message names them), or a ``run.json``
        that is not a JSON object.
    ValueError
        ``resume`` and ``force`` together.
    """

    def __init__(self, out: str | os.PathLike[str], config: Mapping[str, Any], resume: bool,
                 force: bool = False, report: Callable[[str], None] = _report) -> None:
        if resume and force:
            raise ValueError("--resume and --force exclude each other: --resume finishes the run in the "
                             "directory, --force replaces it")
        self.out = Path(out)
        self.report = report
        cfg_file = self.out / "run.json"
        self._text = json.dumps(config, sort_keys=True, indent=1)
        self.run_hash = hashlib.sha256(self._text.encode()).hexdigest()[:32]
        self.chunk_dir = self.out / "chunks"
        _recover_exchange(self.out, report)
        self._replacing = force and cfg_file.is_file()
        self._written = False
        if self._replacing or not cfg_file.is_file():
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
        if self._replacing or not f.is_file():  # a replaced run's chunks are never used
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

        The first save of a replacing run writes into a staging directory and then exchanges the runs
        (see the class docstring).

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
        if not self._replacing:  # atomic_write creates the directories
            atomic_write(self.out / "run.json", lambda tmp: tmp.write_text(self._text))
            save_npz(self.path(index), {**arrays, **record})
        else:
            stage = self.out / f".gearfmu-new-run.{os.getpid()}"
            try:
                atomic_write(stage / "run.json", lambda tmp: tmp.write_text(self._text))
                save_npz(stage / "chunks" / self.path(index).name, {**arrays, **record})
                _exchange(self.out, stage)
            finally:
                shutil.rmtree(stage, ignore_errors=True)
            self._replacing = False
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


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process
        return True
    return True


def _recover_exchange(out: Path, report: Callable[[str], None]) -> None:
    """Finish or undo an exchange of runs that a killed process left half done (see :func:`_exchange`).

    Its folders carry the pid of the process that made them: an old run moved aside while no run.json is in
    place goes back; one whose replacement is in place is deleted; a staging folder is deleted.
    """
    if not out.is_dir():
        return
    for folder in sorted(out.glob(".gearfmu-*-run.*")):
        kind, _, pid = folder.name.rpartition(".")
        if not pid.isdigit() or _pid_alive(int(pid)):
            continue
        if kind == ".gearfmu-old-run" and not (out / "run.json").exists():
            for item in folder.iterdir():  # run.json, chunks/, result files: the new run's half is dropped
                target = out / item.name
                if target.is_dir():
                    shutil.rmtree(target)
                os.replace(item, target)
            report(f"{out}: put back the run that an interrupted --force had moved aside")
        shutil.rmtree(folder, ignore_errors=True)


def _exchange(out: Path, stage: Path) -> None:
    """Move the run in ``out`` aside, move the staged run (run.json, chunks/) into place, delete the old one.

    A failure before the new run is in place moves the old one back.
    """
    old = out / f".gearfmu-old-run.{os.getpid()}"
    old.mkdir()
    names = ["run.json", "chunks", *RESULT_FILES]
    moved: list[str] = []
    try:
        for name in names:
            if (out / name).exists():
                os.replace(out / name, old / name)
                moved.append(name)
        os.replace(stage / "chunks", out / "chunks")
        os.replace(stage / "run.json", out / "run.json")
    except BaseException:
        for name in ("run.json", "chunks"):
            if name in moved and (out / name).exists():
                shutil.rmtree(out / name) if (out / name).is_dir() else (out / name).unlink()
        for name in moved:
            os.replace(old / name, out / name)
        old.rmdir()
        raise
    shutil.rmtree(old, ignore_errors=True)
