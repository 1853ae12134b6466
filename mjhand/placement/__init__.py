"""Finger placement (design-method sections 3-4): from a hand's length and breadth to the four
fingers' link lengths (:mod:`.links`), their bases on an arch and the z rule (:mod:`.layout`)
and their inclinations, scanned with MuJoCo collisions (:mod:`.inclination`), checked on the
built model (:mod:`.verify`); :func:`place_fingers` (:mod:`.place`) runs them all and returns
a :class:`Placement` (:mod:`.results`) that :mod:`.text` prints and writes."""

from mjhand.errors import PlacementError
from mjhand.placement.checks import (
    BREADTH_RANGE_MM,
    LENGTH_RANGE_MM,
    RATIO_RANGE,
    check_sizes,
)
from mjhand.placement.inclination import InclinationScan, neighbour_distance_mm, scan_inclinations
from mjhand.placement.layout import DEFAULT_SPREAD_DEG, base_layout, flexed_tip_drop_mm, z_rule
from mjhand.placement.links import finger_links
from mjhand.placement.measures import REFERENCE_FINGER, hand_breadth_mm, hand_length_mm
from mjhand.placement.place import place_fingers
from mjhand.placement.results import FingerPlacement, Placement
from mjhand.placement.text import placement_table, write_placement
from mjhand.placement.verify import verify_task

__all__ = [
    "BREADTH_RANGE_MM",
    "DEFAULT_SPREAD_DEG",
    "LENGTH_RANGE_MM",
    "RATIO_RANGE",
    "REFERENCE_FINGER",
    "FingerPlacement",
    "InclinationScan",
    "Placement",
    "PlacementError",
    "base_layout",
    "check_sizes",
    "finger_links",
    "flexed_tip_drop_mm",
    "hand_breadth_mm",
    "hand_length_mm",
    "neighbour_distance_mm",
    "place_fingers",
    "placement_table",
    "scan_inclinations",
    "verify_task",
    "write_placement",
    "z_rule",
]
