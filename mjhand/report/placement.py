"""The section "Finger and thumb bases": each base of the hand beside the paper's table."""

from __future__ import annotations

from mjhand.report.markup import table, verdict
from mjhand.report.page import BASE_KEYS, Page, close

SAME_TOLERANCE = 0.05
"""A base coordinate [mm] or angle [deg] equals the paper's when this close to it."""


def placement_section(p: Page) -> str:
    """The "Finger and thumb bases" section."""
    if (stage_note := p.stage("placement", "placing the bases")) is not None:
        return stage_note
    out = [f"<p>Source of the bases: {p.v('placement', 'source')}.</p>"]
    rows = []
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
        rows.append(
            [
                p.name("placement", "fingers", finger),
                p.cell("placement", "fingers", finger, "base_mm"),
                p.cell("paper", "finger_bases", finger, "base_mm"),
                p.v("placement", "fingers", finger, "orientation_deg"),
                p.v("paper", "finger_bases", finger, "orientation_deg"),
                verdict(None if len(same) < 4 or None in same else all(same)),
            ]
        )
    out.append("<h3>Finger bases (MCP joints)</h3>")
    out.append(
        table(
            [
                "finger",
                "base (x, y, z) [mm]",
                "paper (x, y, z) [mm]",
                "orientation [deg]",
                "paper [deg]",
                "same as the paper",
            ],
            rows,
        )
    )
    same = [
        close(p.get("placement", "thumb_base", k), p.get("paper", "thumb_base", k), SAME_TOLERANCE)
        for k in BASE_KEYS
    ]
    row = [
        "thumb",
        ", ".join(p.v("placement", "thumb_base", k) for k in BASE_KEYS[:3]),
        ", ".join(p.v("paper", "thumb_base", k) for k in BASE_KEYS[:3]),
        p.v("placement", "thumb_base", "theta_deg"),
        p.v("paper", "thumb_base", "theta_deg"),
        verdict(None if None in same else all(same)),
    ]
    out.append("<h3>Thumb base (CMC joint)</h3>")
    out.append(
        table(
            [
                "",
                "base (x, y, z) [mm]",
                "paper (x, y, z) [mm]",
                "θ<sub>z</sub> [deg]",
                "paper [deg]",
                "same as the paper",
            ],
            [row],
        )
    )
    out.append(
        "<p>Hand frame: x from the wrist toward the fingers, y toward the thumb, z the dorsal "
        "palm normal; orientations are rotations about z.</p>"
    )
    return "\n".join(out)
