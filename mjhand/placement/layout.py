"""Where the four finger bases go (design-method section 4): x, y on an arch about the middle
MCP spanning the hand's breadth (:func:`base_layout`), and z so that the fully flexed
fingertips land on one plane (:func:`z_rule`)."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from mjhand.errors import PlacementError
from mjhand.names import FINGERS
from mjhand.placement.measures import REFERENCE_FINGER, round_mm
from mjhand.spec import FingerSpec
from mjhand.units import rad_from_deg

DEFAULT_SPREAD_DEG = 24.1
"""Default inter-finger angle [deg]: the value, on a 0.1 deg grid, for which
:func:`base_layout` of the child hand comes closest to the paper's bases (least RMS x-y
distance over index, ring and little: 1.62 mm, the three 2.61, 0.80 and 0.67 mm; a test
holds it to that minimum)."""


# --------------------------------------------------------------------------------------
# Base x, y


def base_layout(
    middle_x_mm: float,
    widths_mm: Mapping[str, float],
    breadth_mm: float,
    spread_deg: float,
) -> tuple[dict[str, tuple[float, float]], float]:
    """Finger base (x, y) [mm] on the arch, and the gap [mm] that makes it ``breadth_mm`` wide.

    The middle MCP at (``middle_x_mm``, 0). Finger k steps away from the middle (index +1,
    ring -1, little -2) sits on the circle centred at its inner neighbour's base whose radius
    is the two proximal half widths plus the gap; the chord from the neighbour leans toward
    the wrist by ``(|k| - 1/2) * spread_deg`` from the y axis (the middle is the arch's
    apex). The breadth, the y span of the proximal capsules at the bases, is linear in the
    gap, which is solved exactly.

    Args:
        middle_x_mm: x of the middle MCP [mm].
        widths_mm: proximal link width per finger [mm].
        breadth_mm: hand breadth to span [mm].
        spread_deg: inter-finger angle [deg].
    """
    centre = FINGERS.index(REFERENCE_FINGER)

    def layout(gap: float) -> dict[str, tuple[float, float]]:
        points = {REFERENCE_FINGER: (middle_x_mm, 0.0)}
        for side in (-1, 1):  # -1: toward the index (+y), +1: toward the little (-y)
            k = centre + side
            while 0 <= k < len(FINGERS):
                name, inner = FINGERS[k], FINGERS[k - side]
                steps = abs(k - centre)
                radius = (widths_mm[name] + widths_mm[inner]) / 2.0 + gap
                lean = rad_from_deg((steps - 0.5) * spread_deg)
                x0, y0 = points[inner]
                points[name] = (x0 - radius * math.sin(lean), y0 - side * radius * math.cos(lean))
                k += side
        return points

    def span(points: dict[str, tuple[float, float]]) -> float:
        highs = [points[n][1] + widths_mm[n] / 2.0 for n in FINGERS]
        lows = [points[n][1] - widths_mm[n] / 2.0 for n in FINGERS]
        return max(highs) - min(lows)

    span0, span1 = span(layout(0.0)), span(layout(1.0))
    if span1 - span0 <= 1e-9:
        raise PlacementError(
            f"place: spread_deg = {spread_deg!r}: the bases no longer spread across the hand; "
            "accepted: 0 .. 60 deg"
        )
    gap = (breadth_mm - span0) / (span1 - span0)
    if gap <= 0.0:
        raise PlacementError(
            f"place: breadth_mm = {breadth_mm!r}: too narrow for finger widths "
            f"{', '.join(f'{n} {widths_mm[n]:g}' for n in FINGERS)} mm; accepted: "
            f"> {span0:.1f} mm"
        )
    return {n: (round_mm(x), round_mm(y)) for n, (x, y) in layout(gap).items()}, gap


# --------------------------------------------------------------------------------------
# Base z


def flexed_tip_drop_mm(finger: FingerSpec) -> float:
    """How far below its base the fingertip lands at full flexion [mm] (in the finger plane).

    With all three joints at 90 deg (couplings 1:1) this is ``L_prox - L_dist``, the paper's
    rule; other ranges and couplings are handled by the same planar chain.
    """
    q = rad_from_deg(finger.range_deg.mcp.hi)
    angles = np.cumsum([q, finger.coupling.pip * q, finger.coupling.dip * q])
    return float(np.dot(finger.length_mm, np.sin(angles)))


def z_rule(fingers: Mapping[str, FingerSpec]) -> tuple[dict[str, float], float]:
    """Base z per finger [mm] putting every flexed fingertip on one plane, and that plane.

    ``z_base,i = z_plane + drop_i`` (``drop_i = L_prox,i - L_dist,i`` for the paper's
    joints), with the middle finger's base at z = 0.
    """
    drops = {name: flexed_tip_drop_mm(f) for name, f in fingers.items()}
    plane = -drops[REFERENCE_FINGER]
    return {name: round_mm(plane + drop) for name, drop in drops.items()}, plane
