"""What finger placement returns: the placed hand (:class:`Placement`) and each finger as
placed (:class:`FingerPlacement`), with their figures as JSON-ready values."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from mjhand.errors import PlacementError
from mjhand.names import FINGERS
from mjhand.paper import PAPER_BASES
from mjhand.placement.inclination import InclinationScan
from mjhand.spec import FingerLinks, HandSpec


@dataclass(frozen=True)
class FingerPlacement:
    """One finger as placed.

    Attributes:
        name: the finger.
        base_mm: MCP position in the hand frame [mm].
        z_rule_mm: the z rule's value (equal to ``base_mm[2]``) [mm].
        length_mm, width_mm: its links [mm].
        links_source: where the lengths came from (``child table``, ``Buchholz fractions``,
            ``override``, or a mix).
        scan: the inclination scan, None for the reference (middle) finger.
    """

    name: str
    base_mm: tuple[float, float, float]
    z_rule_mm: float
    inclination_deg: float
    length_mm: FingerLinks
    width_mm: FingerLinks
    links_source: str
    scan: InclinationScan | None


@dataclass(frozen=True)
class Placement:
    """The placed hand and the figures found.

    Attributes:
        spec: the placed hand; its ``source`` names the placement, not a file, so write it
            with :func:`~mjhand.placement.text.write_placement` (which returns the spec read
            back from the file).
        text: the spec as TOML, with comments recording how it was derived.
        length_mm, breadth_mm: the sizes asked for [mm].
        child: True when the sizes are the child hand's (design-method section 3).
        spread_deg: the inter-finger angle [deg].
        gap_mm: the solved gap between neighbouring proximal links at their bases [mm].
        tip_plane_mm: z of the plane the fully flexed fingertips land on [mm].
        inclination_step_deg, flexion_step_deg, clearance_mm: the scan's settings.
        fingers: per finger, in ``index, middle, ring, little`` order.
    """

    spec: HandSpec
    text: str
    length_mm: float
    breadth_mm: float
    child: bool
    spread_deg: float
    gap_mm: float
    tip_plane_mm: float
    inclination_step_deg: float
    flexion_step_deg: float
    clearance_mm: float
    fingers: tuple[FingerPlacement, ...]

    def finger(self, name: str) -> FingerPlacement:
        """The finger called ``name``."""
        for finger in self.fingers:
            if finger.name == name:
                return finger
        raise PlacementError(f"finger {name!r} does not exist; accepted: {', '.join(FINGERS)}")

    def as_dict(self) -> dict[str, Any]:
        """The figures as plain JSON-ready values (for ``--json``)."""
        return {
            "name": self.spec.name,
            "length_mm": self.length_mm,
            "breadth_mm": self.breadth_mm,
            "child": self.child,
            "spread_deg": self.spread_deg,
            "gap_mm": self.gap_mm,
            "tip_plane_mm": self.tip_plane_mm,
            "inclination_step_deg": self.inclination_step_deg,
            "flexion_step_deg": self.flexion_step_deg,
            "clearance_mm": self.clearance_mm,
            "fingers": [
                {
                    "name": f.name,
                    "base_mm": list(f.base_mm),
                    "z_rule_mm": f.z_rule_mm,
                    "inclination_deg": f.inclination_deg,
                    "length_mm": list(f.length_mm),
                    "width_mm": list(f.width_mm),
                    "links_source": f.links_source,
                    "scan": None if f.scan is None else dataclasses.asdict(f.scan),
                    "paper": (
                        {
                            "base_mm": list(PAPER_BASES[f.name][0]),
                            "inclination_deg": PAPER_BASES[f.name][1],
                        }
                        if self.child
                        else None
                    ),
                }
                for f in self.fingers
            ],
        }
