"""``gear=`` on every analysis: a gear file's parameters where an analysis takes ``params=``.

:func:`accepts_gear` wraps an analysis so that it also takes ``gear=`` (a :class:`~gearfmu.gear.file.Gear`). Its
``params`` may then hold operating quantities (``speed``, ``torque``, ``dT``, ``backlash``, ``error``: SI numbers
or quantities with units) beside SpurGearMesh parameters, and a swept or continued parameter may be an operating
quantity with its values in SI (``sweep("speed", np.linspace(5, 300, 60), gear=g)``: rad/s). The analysis itself
runs unchanged on the dimensionless model; the gear only translates.
"""

from __future__ import annotations

import functools
import inspect
from collections.abc import Callable, Mapping, Sequence
from typing import Any, TypeVar

import numpy as np

from .file import QUANTITIES, Gear

__all__ = ["GEAR_DOC", "accepts_gear", "gear_params"]

F = TypeVar("F", bound=Callable[..., Any])

#: The docstring entry of ``gear=``.
GEAR_DOC = """gear : Gear, optional
    A gear file's gear (:func:`gearfmu.load_gear`): the parameters are its own at its operating point, updated
    by ``params``, which may then hold operating quantities (speed, torque, dT, backlash, error) with units;
    a swept or continued parameter may be one of them, its values in SI (rad/s, N m, K, m)."""


def gear_params(gear: Gear, params: Mapping[str, Any] | None, swept: Sequence[str] = ()) -> dict[str, float]:
    """Return the model parameters of ``gear`` updated by ``params``, without the swept parameters.

    Parameters
    ----------
    gear : Gear
        The gear.
    params : mapping, optional
        Operating quantities and model parameters (:meth:`Gear.resolve`).
    swept : sequence of str
        Model parameters an axis sets (left out: the axis gives them).

    Returns
    -------
    dict
        Parameter name → value.
    """
    out = gear.resolve(params or {})
    for name in swept:
        out.pop(name, None)
    return out


def _parameters_section(lines: list[str]) -> tuple[int, int, str] | None:
    """Return where a numpydoc Parameters section starts and ends (before trailing blanks), and its indent."""
    heads = [i for i in range(len(lines) - 1) if lines[i].strip() and set(lines[i + 1].strip()) == {"-"}]
    start = next((i for i in heads if lines[i].strip() == "Parameters"), None)
    if start is None:
        return None
    indent = lines[start][: len(lines[start]) - len(lines[start].lstrip())]
    end = next((i for i in heads if i > start), len(lines))
    while end > start and not lines[end - 1].strip():
        end -= 1
    return start, end, indent


def _doc_with_gear(doc: str | None) -> str | None:
    """Return the docstring with the ``gear`` entry at the end of its Parameters section (before ``**options``)."""
    if not doc or "gear : Gear" in doc:
        return doc
    lines = doc.split("\n")
    where = _parameters_section(lines)
    if where is None:
        return doc
    start, end, indent = where
    at = next((i for i in range(start + 2, end) if lines[i].startswith(indent + "**")), end)
    entry = [indent + line if line else line for line in GEAR_DOC.split("\n")]
    return "\n".join(lines[:at] + entry + lines[at:])


def accepts_gear(*axes: tuple[str, ...]) -> Callable[[F], F]:
    """Return a decorator that gives an analysis the keyword ``gear=`` (module docstring).

    Parameters
    ----------
    *axes : tuple of str
        The analysis's swept or continued parameters: (name argument, value arguments ...), e.g. ``("param",
        "values")`` for sweep, ``("param", "start", "stop")`` for continuation. Where the name is an operating
        quantity and a gear is given, the values (SI) are mapped to the model parameter (eq. 26).

    Returns
    -------
    callable
        The decorator.
    """

    def decorate(func: F) -> F:
        sig = inspect.signature(func)
        names = list(sig.parameters)

        @functools.wraps(func)
        def wrapper(*args: Any, gear: Gear | None = None, **kwargs: Any) -> Any:
            if gear is None:
                return func(*args, **kwargs)
            bound = sig.bind_partial(*args, **kwargs)
            given = bound.arguments
            swept = []
            for name_arg, *value_args in axes:
                name = given.get(name_arg)
                if isinstance(name, str) and name in QUANTITIES:
                    for v in value_args:
                        if v in given:
                            param, mapped = gear.axis(name, np.atleast_1d(np.asarray(given[v], dtype=float)))
                            given[v] = (float(mapped[0]) if np.ndim(given[v]) == 0 else mapped)
                    given[name_arg] = param = gear.axis(name, np.array([1.0]))[0]
                    swept.append(param)
                elif isinstance(name, str):
                    swept.append(name)
            given["params"] = gear_params(gear, given.get("params"), swept)
            return func(*bound.args, **bound.kwargs)

        parameters = list(sig.parameters.values())
        extra = inspect.Parameter("gear", inspect.Parameter.KEYWORD_ONLY, default=None, annotation="Gear | None")
        at = next((i for i, p in enumerate(parameters) if p.kind is inspect.Parameter.VAR_KEYWORD), len(parameters))
        wrapper.__signature__ = sig.replace(parameters=[*parameters[:at], extra, *parameters[at:]])  # type: ignore[attr-defined]
        wrapper.__doc__ = _doc_with_gear(func.__doc__)
        assert "params" in names, f"{func.__name__} takes no params"
        return wrapper  # type: ignore[return-value]

    return decorate
