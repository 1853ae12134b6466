"""The hand's size measures placement works in: length and breadth of a spec, the reference
finger they are measured from, and the rounding every derived figure gets."""

from __future__ import annotations

from mjhand.spec import HandSpec

REFERENCE_FINGER = "middle"
"""The finger whose inclination stays at its spec value (0 deg): the centre of the layout."""


SAME_MM = 0.05
"""Sizes within this of the child hand's [mm] are the child hand (they print the same)."""

_ROUND_DIGITS = 3
"""Derived lengths and positions are rounded to 1e-3 mm before anything uses them, so that
the spec written is exactly the one the collision scan measured."""


def hand_length_mm(spec: HandSpec) -> float:
    """Wrist (x = 0) to the extended middle fingertip [mm]: middle base x + its links."""
    middle = spec.finger(REFERENCE_FINGER)
    return middle.base_mm[0] + sum(middle.length_mm)


def hand_breadth_mm(spec: HandSpec) -> float:
    """Across the MCP joints [mm]: the y span of the finger bases' proximal capsules.

    The capsule ends at the bases are spheres, so this does not depend on the orientations.
    """
    highs = [f.base_mm[1] + f.width_mm.proximal / 2.0 for f in spec.fingers]
    lows = [f.base_mm[1] - f.width_mm.proximal / 2.0 for f in spec.fingers]
    return max(highs) - min(lows)


def round_mm(value_mm: float) -> float:
    """``value_mm`` rounded to ``_ROUND_DIGITS`` (3) decimals (and -0.0 made 0.0) [mm]."""
    return round(float(value_mm), _ROUND_DIGITS) + 0.0
