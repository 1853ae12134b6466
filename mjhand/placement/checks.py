"""What finger placement accepts: the hand sizes and settings it checks, and the one-line
:class:`PlacementError` it raises otherwise."""

from __future__ import annotations

import math
from typing import Any

from mjhand.errors import PlacementError
from mjhand.sizes import BREADTH_RANGE_MM, LENGTH_RANGE_MM, RATIO_RANGE


def check_number(name: str, value: Any, lo: float, hi: float, unit: str, note: str = "") -> float:
    """``value`` as a float, if it is a finite number in ``lo .. hi`` (else a PlacementError).

    ``name``, ``unit`` and ``note`` word the message: ``place: name = value: ...; accepted:
    lo .. hi unit note``.
    """
    accepted = f"{lo:g} .. {hi:g} {unit}{note}"
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PlacementError(f"place: {name} = {value!r}: expected a number; accepted: {accepted}")
    value = float(value)
    if not (math.isfinite(value) and lo <= value <= hi):
        raise PlacementError(f"place: {name} = {value!r}: out of range; accepted: {accepted}")
    return value


def check_sizes(length_mm: Any, breadth_mm: Any) -> tuple[float, float]:
    """Validate a hand length and breadth [mm]; a bad one raises a one-line PlacementError."""
    length = check_number(
        "length_mm", length_mm, *LENGTH_RANGE_MM, "mm", " (wrist to middle fingertip)"
    )
    breadth = check_number(
        "breadth_mm", breadth_mm, *BREADTH_RANGE_MM, "mm", " (across the MCP joints)"
    )
    ratio = breadth / length
    lo, hi = RATIO_RANGE
    if not lo <= ratio <= hi:
        raise PlacementError(
            f"place: breadth_mm / length_mm = {breadth:g} / {length:g} = {ratio:.3f}: out of "
            f"range; accepted: {lo:g} .. {hi:g} (breadth {lo * length:.1f} .. "
            f"{hi * length:.1f} mm for this length)"
        )
    return length, breadth
