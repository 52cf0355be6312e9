"""Checks made before anything runs: parameter values, the output directory, the size of a result.

Every command and every analysis that takes parameter values asks :func:`check_values` first, so a value
that the FMU refuses (out of its range, non-finite, fractional for an Integer) or that leaves a derived
quantity undefined (the forcing period 2π/ω_h at ω_h = 0) is refused in one place, naming the variable and
value, before a file is written or a run is started. :func:`check_out` tests that a directory can be
written without leaving one behind, and :func:`check_result_size` refuses a run whose result arrays would
not fit the stated memory budget unless it is asked for explicitly.
"""

from __future__ import annotations

import errno
import math
import os
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from .fmu import FMUError, GearFMU, fmu_file, load_model

if TYPE_CHECKING:
    from .fmu import FMULike

__all__ = ["MEMORY_BUDGET", "check_out", "check_result_size", "check_values", "grid_bytes", "values_span"]

#: Bytes the result arrays of one run may take without ``allow_large=True`` (``--allow-large``).
MEMORY_BUDGET = 2 * 2**30


def values_span(values: Mapping[str, float | Iterable[float]]) -> dict[str, tuple[float, float]]:
    """Return each name's smallest and largest value (a number, or an iterable of them).

    Parameters
    ----------
    values : mapping
        Name → a number or an iterable of numbers.

    Returns
    -------
    dict
        Name → (smallest, largest).
    """
    span: dict[str, tuple[float, float]] = {}
    for name, vals in values.items():
        seq = [float(vals)] if isinstance(vals, int | float) else [float(v) for v in vals]  # type: ignore[union-attr]
        if any(math.isnan(v) for v in seq):
            span[name] = (math.nan, math.nan)
        elif seq:
            span[name] = (min(seq), max(seq))
    return span


def check_values(values: Mapping[str, float | Iterable[float]], fmu: FMULike = None,
                 initialize: bool = False) -> None:
    """Refuse, before anything runs, every value the FMU refuses or that leaves a derived quantity undefined.

    Each name's smallest and largest value is set on a fresh instance, so the FMU's own range check
    answers (it knows strict bounds such as ``omega_h > 0`` and the Integer variables); the forcing
    frequency must give a finite, positive forcing period. With ``initialize`` (one parameter set, not a
    grid) the instance is also initialized, which refuses combinations such as thermal interference.

    Parameters
    ----------
    values : mapping
        A value, or the values of a grid, by variable name.
    fmu : model name, FMU path or GearFMU, optional
        The FMU (default SpurGearMesh; resolved by :func:`gearfmu.fmi.fmu.fmu_file`).
    initialize : bool
        Initialize with the values (each name must have one value).

    Raises
    ------
    KeyError
        An unknown name (with the valid names).
    ValueError
        A refused value; the message names the variable and the value.
    """
    path = fmu_file(fmu)
    model = load_model(path)
    span = values_span(values)
    model.resolve({name: lo for name, (lo, _) in span.items()})  # unknown names and outputs: KeyError
    with GearFMU(path, instance_name="preflight") as g:
        try:
            for name, (lo, hi) in span.items():
                for value in dict.fromkeys((lo, hi)):
                    g.set({name: value})
            if model.roles.frequency in span:
                for w in span[model.roles.frequency]:
                    model.forcing_period({model.roles.frequency: w})
            if initialize:
                g.setup({name: lo for name, (lo, _) in span.items()})
        except FMUError as exc:  # the FMU's own message names the variable and the value
            text = exc.messages[-1] if exc.messages else str(exc)
            raise ValueError(text.split(": ", 1)[-1]) from None


def check_out(text: str | os.PathLike[str], option: str = "--out") -> Path:
    """Return ``text`` as a directory that can be written, leaving the file system as it was.

    A missing directory is created to test it and removed again (with every parent made for the test):
    the run creates it when it writes its first file.

    Parameters
    ----------
    text : str or path-like
        The directory's name.
    option : str
        The option it came from (for the message).

    Returns
    -------
    Path
        The directory.

    Raises
    ------
    ValueError
        An empty name.
    NotADirectoryError, PermissionError, OSError
        ``text`` (or a parent) is a file, is not writable, or cannot be created; the error names it.
    """
    if not str(text).strip():
        raise ValueError(f"{option} is empty: name a directory (e.g. {option} out)")
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, f"{option} is not a directory", str(out))
    made = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".gearfmu-probe-")
        os.close(fd)
        os.unlink(probe)
    except PermissionError as exc:
        raise PermissionError(errno.EACCES, f"{option} is not writable", str(exc.filename or out)) from None
    finally:
        for p in made:  # deepest first
            if p.is_dir():
                p.rmdir()
    return out


#: Bytes a grid point's result takes besides its section points: two exponents, the period, the motion
#: label and the message (as numpy stores them), and the grid value itself.
POINT_BYTES = 2 * 8 + 8 + 16 * 4 + 64 * 4 + 8


def grid_bytes(points: int, record: int, keep_points: bool = True, dim: int = 2) -> int:
    """Return the bytes of the result arrays of ``points`` grid points (``record`` section points each).

    Parameters
    ----------
    points : int
        Grid points.
    record : int
        Section points per grid point.
    keep_points : bool
        Whether the section points are kept.
    dim : int
        State dimension.

    Returns
    -------
    int
        Bytes.
    """
    return int(points) * ((int(record) * dim * 8 if keep_points else 0) + POINT_BYTES)


def check_result_size(nbytes: int, what: str, allow_large: bool = False) -> None:
    """Refuse a run whose result arrays would take more than :data:`MEMORY_BUDGET` bytes.

    Parameters
    ----------
    nbytes : int
        The result arrays' size.
    what : str
        What is run (for the message).
    allow_large : bool
        Run it anyway.

    Raises
    ------
    ValueError
        ``nbytes`` over the budget and not ``allow_large``; the message says how much and how to run it.
    """
    if nbytes > MEMORY_BUDGET and not allow_large:
        raise ValueError(f"{what} would need {nbytes / 2**30:.3g} GiB for its result arrays, more than the "
                         f"{MEMORY_BUDGET / 2**30:g} GiB budget; make the grid or --record smaller, or pass "
                         "--allow-large (allow_large=True) to run it anyway")
