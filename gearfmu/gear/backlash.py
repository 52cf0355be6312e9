"""Backlash from the drawing's tolerances: both gears' tooth-thickness allowances and the centre-distance allowance.

The relations are the geometric ones of ISO 21771 and ISO/TR 10064-2 for spur gears, as open texts give them
(e.g. ISO/TR 10064-2:1996 §5 as summarised in KHK's *Gear technical reference*, "backlash"; the DIN 3967 tables
of allowances are not openly available, so the allowances are the user's): a thinner tooth (normal tooth-thickness
allowance A_sn < 0) opens the normal backlash by −A_sn cos α_n, a larger centre distance (allowance A_a > 0)
by 2 A_a sin α_w. The normal backlash j_bn lies on the line of action (it is the model's 2b); the circumferential
backlash on the working pitch circle is j_t = j_bn / cos α_w. The smallest backlash pairs the thickest teeth with
the shortest centre distance, the largest the thinnest with the longest.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..stiffness import GearPair

__all__ = ["Backlash", "backlash_range"]


@dataclass(frozen=True)
class Backlash:
    """A backlash range (m).

    Attributes
    ----------
    normal : (float, float, float)
        Normal backlash j_bn on the line of action: min, nominal (the middle of every allowance), max.
    circumferential : (float, float, float)
        Circumferential backlash j_t on the working pitch circle, likewise.
    """

    normal: tuple[float, float, float]
    circumferential: tuple[float, float, float]

    @property
    def nominal(self) -> float:
        """The nominal normal backlash (m): the model's 2b."""
        return self.normal[1]


def _allowance_pair(name: str, pair: tuple[float, float]) -> tuple[float, float]:
    upper, lower = (float(v) for v in pair)
    if not (np.isfinite(upper) and np.isfinite(lower)):
        raise ValueError(f"{name} = {pair!r} is invalid: both allowances must be finite")
    if upper < lower:
        raise ValueError(f"{name} = ({upper:g}, {lower:g}) m is invalid: give (upper, lower) with upper >= lower")
    return upper, lower


def backlash_range(pair: GearPair, pinion: tuple[float, float], wheel: tuple[float, float],
                   centre: tuple[float, float] = (0.0, 0.0)) -> Backlash:
    """Return the backlash range of ``pair`` from its allowances (module docstring).

    Parameters
    ----------
    pair : GearPair
        The geometry (pressure angle, profile shift: the working pressure angle).
    pinion, wheel : (float, float)
        Upper and lower normal tooth-thickness allowances A_sne, A_sni of each gear (m; negative: thinner
        than the zero-backlash tooth).
    centre : (float, float)
        Upper and lower centre-distance allowances (m), about the zero-backlash working centre distance.

    Returns
    -------
    Backlash
        Normal and circumferential backlash, min / nominal / max.

    Raises
    ------
    ValueError
        An allowance pair that is not finite or not (upper, lower); a range whose smallest backlash is negative
        (the gears would interfere), naming it.
    """
    p_hi, p_lo = _allowance_pair("pinion thickness allowance", pinion)
    w_hi, w_lo = _allowance_pair("wheel thickness allowance", wheel)
    a_hi, a_lo = _allowance_pair("centre distance allowance", centre)
    aw = pair.working_pressure_angle

    def j_bn(a_sn1: float, a_sn2: float, a_a: float) -> float:
        return float(-(a_sn1 + a_sn2) * np.cos(pair.alpha) + 2 * a_a * np.sin(aw))

    normal = (j_bn(p_hi, w_hi, a_lo), j_bn((p_hi + p_lo) / 2, (w_hi + w_lo) / 2, (a_hi + a_lo) / 2),
              j_bn(p_lo, w_lo, a_hi))
    if normal[0] < 0:
        raise ValueError(f"the allowances give a smallest normal backlash of {normal[0] * 1e6:.1f} um < 0: the "
                         "thickest teeth at the shortest centre distance would interfere; make the tooth-thickness "
                         "allowances more negative or the centre-distance allowance larger")
    circ = tuple(j / float(np.cos(aw)) for j in normal)
    return Backlash(normal, circ)  # type: ignore[arg-type]
