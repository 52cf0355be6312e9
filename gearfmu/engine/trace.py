"""The persisted form of 1-D sequences: branches, curves, histories, attractor tables, samples.

A :class:`Trace` is the twin of :class:`~gearfmu.engine.grid.GridResult` for results that are a sequence
rather than a grid: named columns of one length (each with any trailing shape: a section point per row, a
set of multipliers per row), a metadata dict (JSON: the model, the parameters, the records that are not
columns), and parts (traces of their own: the branches switched to from a branch, the curves of a set).
:meth:`Trace.save` writes a deterministic ``.npz`` (same content, same bytes) and :meth:`Trace.load` reads it
back exactly: arrays with their dtypes, metadata as saved, parts in order.

The analyses' result types (:class:`~gearfmu.analysis.orbits.periodic.Branch`,
:class:`~gearfmu.analysis.orbits.boundaries.Curve`, :class:`~gearfmu.analysis.runs.simulation.Result`, ...) are
views: they convert to these forms and are rebuilt from them (:mod:`gearfmu.results`).
"""

from __future__ import annotations

import base64
import json
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..files import save_npz

__all__ = ["FORM_KEY", "TRACE_FORM", "VIEW_KEY", "Trace", "form_of", "npz_path", "plain", "view_of"]

#: The persisted form of a :class:`Trace` (the ``form`` entry of its ``.npz``).
TRACE_FORM = "gearfmu.Trace/1"
#: The entry that names a file's form, and the one that names the view that wrote it.
FORM_KEY, VIEW_KEY = "form", "view"


def npz_path(out: str | os.PathLike[str], stem: str, create: bool = False) -> Path:
    """Return the ``.npz`` of a result: ``out`` itself where it names one, else ``out/<stem>.npz``.

    Parameters
    ----------
    out : str or path-like
        A result's directory, or one of its ``.npz`` files.
    stem : str
        The file's stem in the directory (``"sweep"``, ``"branch"``, ...).
    create : bool
        Create the directory (for writing).

    Returns
    -------
    Path
        The file.
    """
    p = Path(out)
    f = p if p.suffix == ".npz" else p / f"{stem}.npz"
    if create:
        f.parent.mkdir(parents=True, exist_ok=True)
    return f


def form_of(path: str | os.PathLike[str]) -> str:
    """Return the form a ``.npz`` holds (``""`` for a file written before the forms: an earlier layout).

    Parameters
    ----------
    path : str or path-like
        The ``.npz`` file.

    Returns
    -------
    str
        E.g. ``"gearfmu.Trace/1"`` or ``"gearfmu.GridResult/1"``.
    """
    with np.load(path, allow_pickle=False) as z:
        return str(z[FORM_KEY]) if FORM_KEY in z.files else ""


def view_of(path: str | os.PathLike[str]) -> str:
    """Return the name of the view that wrote a ``.npz`` (``""`` where none is recorded).

    Parameters
    ----------
    path : str or path-like
        The ``.npz`` file.

    Returns
    -------
    str
        E.g. ``"Branch"``.
    """
    with np.load(path, allow_pickle=False) as z:
        return str(z[VIEW_KEY]) if VIEW_KEY in z.files else ""


@dataclass
class Trace:
    """A 1-D sequence as plain arrays.

    Attributes
    ----------
    columns : dict of ndarray
        Name → array whose first axis runs along the sequence (every column has the same length).
    metadata : dict
        JSON-ready records: the model, the parameters, what is not a column.
    parts : tuple of Trace
        Sequences of their own that belong to this one (a branch's children, the curves of a set).
    """

    columns: dict[str, np.ndarray] = field(default_factory=dict)
    metadata: dict[str, Any] = field(default_factory=dict)
    parts: tuple[Trace, ...] = ()

    def __post_init__(self) -> None:
        self.columns = {str(k): np.asarray(v) for k, v in self.columns.items()}
        lengths = {k: (v.shape[0] if v.ndim else -1) for k, v in self.columns.items()}
        if -1 in lengths.values() or len(set(lengths.values())) > 1:
            raise ValueError(f"a trace's columns must be arrays of one length; got {lengths}")
        self.parts = tuple(self.parts)

    def __len__(self) -> int:
        return next((len(v) for v in self.columns.values()), 0)

    def arrays(self, prefix: str = "") -> dict[str, np.ndarray]:
        """Return the ``.npz`` entries of this trace and its parts (each part under ``part<k>_``).

        Parameters
        ----------
        prefix : str
            Prepended to every entry name.

        Returns
        -------
        dict
            Entry name → array.
        """
        out = {f"{prefix}column_{k}": v for k, v in self.columns.items()}
        out[f"{prefix}metadata"] = np.array(json.dumps(self.metadata, sort_keys=True))
        out[f"{prefix}parts"] = np.array(len(self.parts))
        for k, p in enumerate(self.parts):
            out.update(p.arrays(f"{prefix}part{k}_"))
        return out

    def save(self, path: str | os.PathLike[str], view: str = "") -> Path:
        """Write a deterministic ``.npz`` (same content, same bytes).

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file (replaced atomically).
        view : str
            The name of the view the trace holds (read back by :func:`view_of`).

        Returns
        -------
        Path
            The file.
        """
        arrays = self.arrays()
        arrays[FORM_KEY] = np.array(TRACE_FORM)
        if view:
            arrays[VIEW_KEY] = np.array(view)
        return save_npz(path, arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Trace:
        """Read a file written by :meth:`save`.

        Parameters
        ----------
        path : str or path-like
            The ``.npz`` file.

        Returns
        -------
        Trace
            The trace as it was saved.

        Raises
        ------
        ValueError
            A file of another form (a grid result, or a layout written before the forms).
        """
        with np.load(path, allow_pickle=False) as z:
            form = str(z[FORM_KEY]) if FORM_KEY in z.files else ""
            if form != TRACE_FORM:
                raise ValueError(f"{path} is not a Trace file (its form is {form or 'an earlier layout'!r}): read "
                                 "it with the load() of the result type that wrote it")
            return cls._read(z, "")

    @classmethod
    def _read(cls, z: Mapping[str, np.ndarray], prefix: str) -> Trace:
        head = f"{prefix}column_"
        columns = {k[len(head):]: z[k] for k in z.files if k.startswith(head)}  # type: ignore[attr-defined]
        parts = tuple(cls._read(z, f"{prefix}part{k}_") for k in range(int(z[f"{prefix}parts"])))
        return cls(columns, json.loads(str(z[f"{prefix}metadata"])), parts)

    def to_text(self) -> str:
        """Return the trace as one line of text that :meth:`from_text` reads back bit for bit.

        The form a worker of the grid engine hands a sequence back in (a text field of its grid point):
        every column as its dtype, shape and raw bytes (base64), the metadata as JSON, the parts nested.

        Returns
        -------
        str
            JSON text.
        """
        return json.dumps(self._record(), sort_keys=True)

    def _record(self) -> dict[str, Any]:
        cols = {k: {"dtype": v.dtype.str, "shape": list(v.shape),
                    "data": base64.b64encode(np.ascontiguousarray(v).tobytes()).decode()}
                for k, v in self.columns.items()}
        return {"columns": cols, "metadata": self.metadata, "parts": [p._record() for p in self.parts]}

    @classmethod
    def from_text(cls, text: str) -> Trace:
        """Read a trace written by :meth:`to_text` (the same arrays, bit for bit).

        Parameters
        ----------
        text : str
            The text.

        Returns
        -------
        Trace
            The trace.
        """
        return cls._from_record(json.loads(text))

    @classmethod
    def _from_record(cls, r: Mapping[str, Any]) -> Trace:
        cols = {k: np.frombuffer(base64.b64decode(c["data"]), dtype=np.dtype(c["dtype"])).reshape(c["shape"]).copy()
                for k, c in r["columns"].items()}
        return cls(cols, dict(r["metadata"]), tuple(cls._from_record(p) for p in r["parts"]))


def plain(v: Any) -> Any:
    """Return a value as JSON-ready data (complex numbers as ``[re, im]``; arrays as nested lists).

    Parameters
    ----------
    v : object
        A number, string, array, mapping or sequence of them.

    Returns
    -------
    object
        The same value as JSON-ready data.
    """
    if isinstance(v, Mapping):
        return {str(k): plain(x) for k, x in v.items()}
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, list | tuple):
        return [plain(x) for x in v]
    if isinstance(v, complex | np.complexfloating):
        return [float(v.real), float(v.imag)]
    if isinstance(v, np.generic):
        return v.item()
    return v
