"""The section "Finger and thumb bases": each base of the hand beside the paper's table
(template ``report/placement.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import BASE_KEYS, Page, close

SAME_TOLERANCE = 0.05
"""A base coordinate [mm] or angle [deg] equals the paper's when this close to it."""


def placement_context(p: Page) -> dict[str, Any]:
    """The context of the "Finger and thumb bases" section."""
    if (stage := p.stage("placement")) is not None:
        return {"stage": stage}
    fingers = []
    for finger, ours in p.items("placement", "fingers"):
        theirs = p.get("paper", "finger_bases", finger)
        theirs = theirs if isinstance(theirs, dict) else {}
        same = [
            close(a, b, SAME_TOLERANCE)
            for a, b in zip(
                [*ours.get("base_mm", []), ours.get("orientation_deg")],
                [*theirs.get("base_mm", []), theirs.get("orientation_deg")],
                strict=False,
            )
        ]
        fingers.append(
            {
                "name": p.name("placement", "fingers", finger),
                "base": p.cell("placement", "fingers", finger, "base_mm"),
                "paper_base": p.cell("paper", "finger_bases", finger, "base_mm"),
                "angle": p.v("placement", "fingers", finger, "orientation_deg"),
                "paper_angle": p.v("paper", "finger_bases", finger, "orientation_deg"),
                "same": None if len(same) < 4 or None in same else all(same),
            }
        )
    same = [
        close(p.get("placement", "thumb_base", k), p.get("paper", "thumb_base", k), SAME_TOLERANCE)
        for k in BASE_KEYS
    ]
    return {
        "stage": None,
        "source": p.v("placement", "source"),
        "fingers": fingers,
        "thumb": p.thumb_base("placement", "thumb_base"),
        "paper_thumb": p.thumb_base("paper", "thumb_base"),
        "thumb_same": None if None in same else all(same),
    }
