"""Files that survive a kill: atomic writes and deterministic ``.npz`` files (the package's bottom layer).

Everything is written to a temporary name beside its target and renamed into place, so a reader (or a
resumed run) sees a whole file or none. ``.npz`` files carry fixed timestamps: the same arrays give the same
bytes.
"""

from __future__ import annotations

import io
import os
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np

__all__ = ["atomic_write", "csv_number", "load_npz", "save_npz"]


def atomic_write(path: str | os.PathLike[str], write: Callable[[Path], None]) -> Path:
    """Call ``write(tmp)`` for a temporary file beside ``path``, then rename it to ``path``.

    Safe against concurrent writers of the same content (each has its own temporary name) and against a
    kill at any moment (the target is either the old file or the whole new one).

    Parameters
    ----------
    path : str or path-like
        The target.
    write : callable
        Writes the content to the path it is given.

    Returns
    -------
    Path
        The target.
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
    """Write an ``.npz`` with fixed timestamps (deterministic bytes), atomically.

    Parameters
    ----------
    path : str or path-like
        The file.
    arrays : mapping
        Name → array.

    Returns
    -------
    Path
        The file.
    """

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
    """Read every array of an ``.npz`` (no pickles).

    Parameters
    ----------
    path : str or path-like
        The file.

    Returns
    -------
    dict
        Name → array.
    """
    with np.load(path, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def csv_number(value: object) -> str:
    """One number as a CSV field: the shortest repr of the float that reads back exactly ("nan", "inf" included).

    Parameters
    ----------
    value : float, numpy scalar or None
        The number (None gives the empty field).

    Returns
    -------
    str
        ``repr(float(value))``: ``0.508`` where numpy's own repr would write ``np.float64(0.508)``.
    """
    return "" if value is None else repr(float(value))  # type: ignore[arg-type]
