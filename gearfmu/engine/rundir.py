"""Run directories: the one contract of every command that writes ``--out``.

A run directory holds one run: the files its command writes (:data:`COMMANDS` lists them) and, for the commands
that stream chunks, ``run.json`` and ``chunks/``. :class:`RunDirectory` is the only way in:

* a directory that holds a run is refused, naming the command that made it, unless ``resume`` (finish the run, for
  the commands that stream chunks) or ``force`` (replace it) is given;
* ``force`` (and ``resume`` of a command that cannot resume chunk by chunk) runs the new run in a staging folder
  beside the old one, ``DIR/.gearfmu-new-run.PID``, and exchanges the two only once the new run has completed: a
  failure, Ctrl-C or SIGKILL before that leaves the old run as it was. The exchange is a few renames, each one
  atomic, recorded by two marker files so that a kill in the middle of it is rolled forward by the next
  :class:`RunDirectory` (or :class:`~gearfmu.engine.store.ChunkStore`) opened on the directory;
* a run in which no value could be computed raises :class:`NoResultError`: the old run is kept, and a new run
  into a directory that held none leaves nothing behind.

Files in the directory that no command writes (a user's notes) are never moved or deleted.
"""

from __future__ import annotations

import json
import os
import shutil
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["COMMANDS", "RUN_FILES", "NoResultError", "NoRunError", "RunCommand", "RunDirectory", "command_of",
           "held_run", "recover", "require_values", "staged"]


class NoRunError(ValueError):
    """``--resume`` on a directory that holds no run (no ``run.json``)."""

_FIGURES = ("png", "pdf", "svg")


def _figure(stem: str) -> tuple[str, ...]:
    return tuple(f"{stem}.{ext}" for ext in _FIGURES)


@dataclass(frozen=True)
class RunCommand:
    """What one command leaves in its run directory.

    Attributes
    ----------
    name : str
        The command (``gearfmu NAME``).
    resumable : bool
        Whether ``--resume`` finishes an interrupted run chunk by chunk.
    files : tuple of str
        The names its runs write (files, and the ``chunks`` folder).
    marks : tuple of str
        The names that say a directory holds a run of this command (run.json is read for the chunked ones).
    """

    name: str
    resumable: bool
    files: tuple[str, ...]
    marks: tuple[str, ...]


_CHUNKED = ("run.json", "chunks")
_PROBABILITY_FILES = ("probability.npz", "probability.json", *_figure("probability"), "probability_line.json",
                      "probability_map.npz", *_figure("probability_map"))

#: Every command that writes ``--out``, in the order of the guide's contract table.
COMMANDS: dict[str, RunCommand] = {c.name: c for c in (
    RunCommand("simulate", False, ("time_history.npz", "time_history.csv", "params.json", *_figure("time_history")),
               ("time_history.csv",)),
    RunCommand("panel", False, ("panel.npz", *_figure("panel")), ("panel.npz",)),
    RunCommand("sweep", True, (*_CHUNKED, "sweep.npz", "intervals.csv", *_figure("bifurcation")), ("sweep.npz",)),
    RunCommand("map", True, (*_CHUNKED, "map.npz", *_figure("lle_map")), ("map.npz",)),
    RunCommand("basins", True, (*_CHUNKED, "basins.npz", "attractors.npz", "attractors.csv", *_figure("basins")),
               ("basins.npz",)),
    RunCommand("census", True, (*_CHUNKED, "census.npz", "attractors.npz", "attractors.csv", "sweep.npz",
                                "intervals.csv", *_figure("census")), ("census.npz",)),
    RunCommand("continue", False, ("branch.npz", "bifurcations.csv", *_figure("continuation")), ("branch.npz",)),
    RunCommand("regimes", True, (*_CHUNKED, "curves.npz", "curves.csv", "regimes.npz", "overlay",
                                 *_figure("regimes")), ("regimes.npz",)),
    RunCommand("boundary", False, ("curves.npz", "curves.csv", *_figure("boundary")), ("curves.npz",)),
    RunCommand("probability", True, (*_CHUNKED, *_PROBABILITY_FILES),
               ("probability.npz", "probability_line.json", "probability_map.npz")),
)}

#: Every name a run of any command may leave in its directory: what an exchange moves aside.
RUN_FILES: tuple[str, ...] = tuple(dict.fromkeys(n for c in COMMANDS.values() for n in c.files))

#: run.json's ``analysis`` → the command that writes it.
_ANALYSES = {"sweep": "sweep", "map": "map", "basins": "basins", "census": "census", "probability": "probability",
          "probability map": "probability", "regimes": "regimes"}

def command_of(analysis: str) -> str:
    """Return the command whose contract a grid run of ``analysis`` (its run.json ``analysis``) follows.

    Parameters
    ----------
    analysis : str
        The run's analysis (``"sweep"``, ``"probability map"``, ...); any other grid is a sweep's.

    Returns
    -------
    str
        A key of :data:`COMMANDS`.
    """
    return _ANALYSES.get(analysis, "sweep")


_STAGE, _ASIDE = ".gearfmu-new-run", ".gearfmu-old-run"
_COMPLETE, _MOVED = ".gearfmu-complete", ".gearfmu-moved"


class NoResultError(ValueError):
    """A run in which no value could be computed (every value refused): a failure, the old run is kept."""


def require_values(motion: Any, message: Any, what: str) -> None:
    """Raise :class:`NoResultError` where every label of a run is ``"invalid"`` (nothing could be computed).

    Parameters
    ----------
    motion : array of str
        The labels of every point of the run.
    message : array of str
        The FMU's message at each point (the first is quoted).
    what : str
        The run, for the message (``"sweep"``).

    Raises
    ------
    NoResultError
        Every point invalid.
    """
    labels = np.asarray(motion).ravel()
    if labels.size and bool(np.all(labels == "invalid")):
        first = str(np.asarray(message).ravel()[0]) if np.asarray(message).size else "no message"
        raise NoResultError(f"no value of the {what} could be computed: all {labels.size} points were refused; "
                            f"the first: {first}")


def _report(line: str) -> None:
    print(f"gearfmu: {line}", file=sys.stderr)


def held_run(out: str | os.PathLike[str]) -> str | None:
    """Return the command whose run ``out`` holds (``"a gearfmu run"`` if it cannot tell), or None.

    Parameters
    ----------
    out : path-like
        The directory.

    Returns
    -------
    str or None
        The command's name, or None where ``out`` holds no run.
    """
    d = Path(out)
    if not d.is_dir():
        return None
    if (d / "run.json").is_file():
        try:
            record = json.loads((d / "run.json").read_text())
            analysis = record.get("analysis", record.get("kind"))  # "kind" in run directories of gearfmu 0.1
        except (ValueError, UnicodeDecodeError, AttributeError):
            analysis = None
        if analysis in _ANALYSES and not (analysis == "sweep" and (d / "census.npz").exists()):
            return _ANALYSES[analysis]
        return "census" if (d / "census.npz").exists() else "a gearfmu run"
    for cmd in COMMANDS.values():
        if any((d / m).exists() for m in cmd.marks):
            return cmd.name
    return None


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # someone else's process
        return True
    return True


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    elif path.exists() or path.is_symlink():
        path.unlink()


def _move_aside(out: Path, aside: Path) -> None:
    """Move every run file of ``out`` into ``aside``, then mark it done (idempotent)."""
    aside.mkdir(exist_ok=True)
    for name in RUN_FILES:
        if (out / name).exists():
            if (aside / name).exists():
                _remove(aside / name)
            os.replace(out / name, aside / name)
    (aside / _MOVED).touch()


def _move_in(stage: Path, out: Path) -> None:
    """Move every item of the completed ``stage`` into ``out`` (idempotent)."""
    for item in sorted(stage.iterdir()):
        if item.name != _COMPLETE:
            if (out / item.name).exists():
                _remove(out / item.name)
            os.replace(item, out / item.name)


def _exchange(out: Path, stage: Path, aside: Path) -> None:
    """Replace the run in ``out`` by the completed run in ``stage``: the old one aside, the new one in, old deleted.

    Each step is recorded (``stage/.gearfmu-complete``, ``aside/.gearfmu-moved``) so that :func:`recover` rolls a
    killed exchange forward.
    """
    (stage / _COMPLETE).touch()
    if not (aside / _MOVED).exists():
        _move_aside(out, aside)
    _move_in(stage, out)
    shutil.rmtree(aside, ignore_errors=True)
    shutil.rmtree(stage, ignore_errors=True)


def recover(out: str | os.PathLike[str], report: Callable[[str], None] = _report) -> None:
    """Finish or undo what a killed ``force`` left in ``out`` (folders of processes no longer alive).

    A replacement that had completed is exchanged into place (rolled forward); one that had not is deleted, the
    old run staying as it is. A folder of the previous release's exchange (the old run moved aside while no
    ``run.json`` is in place) is put back.

    Parameters
    ----------
    out : path-like
        The run directory.
    report : callable
        Receives one line per recovery.
    """
    d = Path(out)
    if not d.is_dir():
        return
    pids = sorted({f.name.rpartition(".")[2] for f in d.glob(".gearfmu-*-run.*")})
    for pid in pids:
        if not pid.isdigit() or _pid_alive(int(pid)):
            continue
        stage, aside = d / f"{_STAGE}.{pid}", d / f"{_ASIDE}.{pid}"
        if (stage / _COMPLETE).exists():
            _exchange(d, stage, aside)
            report(f"{d}: finished the exchange that an interrupted --force had begun; the new run is in place")
            continue
        line = f"{d}: deleted the unfinished run of an interrupted --force; the previous run is kept"
        shutil.rmtree(stage, ignore_errors=True)
        if aside.exists():  # the previous release's exchange, cut short
            if not (d / "run.json").exists():
                for item in aside.iterdir():
                    if (d / item.name).exists():
                        _remove(d / item.name)
                    os.replace(item, d / item.name)
                line = f"{d}: put back the run that an interrupted --force had moved aside"
            shutil.rmtree(aside, ignore_errors=True)
        report(line)


class RunDirectory:
    """The run directory of one command, entered as a context manager that yields where to write.

    Parameters
    ----------
    out : path-like
        The directory (``--out``).
    command : str
        The command writing it (a key of :data:`COMMANDS`).
    resume : bool
        Finish the run in ``out`` (a command that streams chunks continues it; any other recomputes it beside the
        old one and exchanges at the end).
    force : bool
        Replace the run in ``out``, once the new run has completed.
    report : callable, optional
        Receives one line per recovery of an interrupted exchange.

    Raises
    ------
    FileExistsError
        ``out`` holds a run (the message names its command) and neither ``resume`` nor ``force`` is given.
    NoRunError
        ``resume`` where ``out`` holds no run.
    ValueError
        ``resume`` and ``force`` together; ``resume`` on another command's run; an unknown command.
    """

    def __init__(self, out: str | os.PathLike[str], command: str, *, resume: bool = False, force: bool = False,
                 report: Callable[[str], None] = _report) -> None:
        if command not in COMMANDS:
            raise ValueError(f"unknown command {command!r}: one of {', '.join(COMMANDS)}")
        if resume and force:
            raise ValueError("--resume and --force exclude each other: --resume finishes the run in the "
                             "directory, --force replaces it")
        self.out = Path(out)
        self.command = COMMANDS[command]
        recover(self.out, report)
        held = held_run(self.out)
        if resume:
            self._check_resume(held, NoRunError)
        elif held is not None and not force:
            what = f"a run of 'gearfmu {held}'" if held in COMMANDS else held
            again = "--resume to finish it, " if self.command.resumable and held == command else ""
            raise FileExistsError(f"{self.out} holds {what} already; pass {again}--force to replace it, or choose "
                                  "another directory")
        chunked = (self.out / "run.json").is_file()
        self.staged = held is not None and (force or not chunked)
        self.new = held is None
        self.work = self.out / f"{_STAGE}.{os.getpid()}" if self.staged else self.out

    def _check_resume(self, held: str | None, no_run: type[Exception]) -> None:
        command = self.command.name
        if held is None:
            raise no_run(f"{self.out} holds no run to resume; run without --resume")
        if held in COMMANDS and {held, command} not in ({command}, {"sweep", "census"}):
            raise ValueError(f"{self.out} holds a run of 'gearfmu {held}', not of 'gearfmu {command}': --resume "
                             f"finishes a run of the same command; choose another directory")

    def __enter__(self) -> Path:
        if self.staged:
            _remove(self.work)
        self._created = not self.out.exists()
        self.work.mkdir(parents=True, exist_ok=True)
        return self.work

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None, tb: Any) -> None:
        if self.staged:
            if kind is None:
                _exchange(self.out, self.work, self.out / f"{_ASIDE}.{os.getpid()}")
            else:
                shutil.rmtree(self.work, ignore_errors=True)
            return
        if kind is not None and issubclass(kind, NoResultError) and self.new:
            for name in self.command.files:  # a failed new run leaves the directory as it was
                if (self.out / name).exists():
                    _remove(self.out / name)
        if kind is not None and self._created and self.out.is_dir() and not any(self.out.iterdir()):
            self.out.rmdir()  # a refused first run leaves no empty directory behind


@contextmanager
def staged(execution: Any, command: str) -> Iterator[Any]:
    """Yield ``execution`` with its ``out`` replaced by where the run must write (:class:`RunDirectory`).

    Without ``out`` the execution is yielded as it is. Nested uses (an analysis calling another) are direct: the
    inner one receives ``force=False`` and a fresh directory.

    Parameters
    ----------
    execution : Execution
        Jobs, scheduler, out, resume, force.
    command : str
        The command whose contract applies (a key of :data:`COMMANDS`).

    Yields
    ------
    Execution
        The same, writing into the staging folder where the run is staged, with ``force`` off.
    """
    if execution.out is None:
        yield execution
        return
    rd = RunDirectory(execution.out, command, resume=execution.resume, force=execution.force)
    with rd as work:
        yield replace(execution, out=work, force=False, resume=execution.resume and not rd.staged)
