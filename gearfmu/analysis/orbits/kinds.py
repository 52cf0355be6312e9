"""The kinds of bifurcation a boundary curve can be: one registry that the boundaries, the plots and the CLI read.

A :class:`Kind` names the test functions that locate it on an orbit (the keys of a point's test functions: for a
grazing, each condition of :data:`~gearfmu.analysis.orbits.periodic.GRAZING_TESTS`), the colour a curve of each test
is drawn in, the text of its legend, and whether :func:`~gearfmu.analysis.orbits.boundaries.boundary` can follow it
in two parameters (or why not). :func:`register` adds one: it is then a choice of ``gearfmu boundary`` and draws in
the figures with its own colour and legend. What a kind's defining system is (the equation its curve solves) is
still written in :mod:`~gearfmu.analysis.orbits.augmented`; a kind registered without one is refused by
``boundary`` with that reason.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["KINDS", "Kind", "boundary_kinds", "colour_of", "register"]


@dataclass(frozen=True)
class Kind:
    """One kind of codimension-one point.

    Attributes
    ----------
    name : str
        Its name (``"period-doubling"``): a choice of ``gearfmu boundary KIND``.
    label : str
        What a figure's legend calls its curves (the period is added: ``"fold, P1"``).
    colours : dict
        Test function → the colour of a curve of that test (a matplotlib colour).
    followed : bool
        Whether :func:`~gearfmu.analysis.orbits.boundaries.boundary` can follow it in two parameters.
    refusal : str
        Why ``boundary`` refuses it (where ``followed`` is False, or no defining system is written for it).
    """

    name: str
    label: str
    colours: dict[str, str] = field(default_factory=dict)
    followed: bool = True
    refusal: str = ""


#: Every registered kind by name, in the order of the CLI's choices.
KINDS: dict[str, Kind] = {}


def register(kind: Kind) -> Kind:
    """Add a kind (or replace the one of that name).

    Parameters
    ----------
    kind : Kind
        The kind.

    Returns
    -------
    Kind
        The kind registered.

    Raises
    ------
    ValueError
        A test function that another kind already claims.
    """
    for other in KINDS.values():
        shared = set(other.colours) & set(kind.colours)
        if other.name != kind.name and shared:
            raise ValueError(f"kind {kind.name!r}: the test {sorted(shared)[0]!r} belongs to kind {other.name!r}")
    KINDS[kind.name] = kind
    return kind


def boundary_kinds() -> tuple[str, ...]:
    """Return the kinds ``boundary`` takes (those it follows and those it refuses with a reason), in order.

    Returns
    -------
    tuple of str
        Kind names.
    """
    return tuple(k.name for k in KINDS.values() if k.followed or k.refusal)


def colour_of(test: str) -> str:
    """Return the colour of a curve of a test function (black for a test no kind claims).

    Parameters
    ----------
    test : str
        A curve's test (``Curve.test``).

    Returns
    -------
    str
        A matplotlib colour.
    """
    return next((k.colours[test] for k in KINDS.values() if test in k.colours), "k")


_NONSMOOTH = ("nonsmooth-fold: SpurGearMesh's contact force is continuous, so the grazing correction to its map is "
              "O(delta^(3/2)) and a branch is C1 through a grazing; it can turn there only where a multiplier is +1 "
              "as well, a codimension-two point, not a curve. Follow the grazing or fold curve: the point is a "
              "special point of either.")

for _kind in (
    Kind("period-doubling", "period-doubling", {"period-doubling": "C3"}),
    Kind("fold", "fold", {"fold": "C1"}),
    Kind("grazing", "grazing", {"grazing drive": "C9", "grazing free": "C2", "grazing back": "C0",
                                "grazing back free": "C4"}),
    Kind("nonsmooth-fold", "nonsmooth fold", followed=False, refusal=_NONSMOOTH),
    Kind("growth", "unbounded growth", {"growth": "k", "growth subharmonic": "k"}),
    Kind("neimark-sacker", "Neimark-Sacker", {"neimark-sacker": "C6"}),
):
    register(_kind)
