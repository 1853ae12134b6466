"""The section "Gestures": the gallery, and each gesture's kinematic and dynamic checks."""

from __future__ import annotations

from mjhand.report.markup import table, verdict
from mjhand.report.page import Page


def gestures_section(p: Page) -> str:
    """The "Gestures" section."""
    if (stage_note := p.list_stage("gestures", "the gesture checks")) is not None:
        return stage_note
    out = [p.figure("gallery: each gesture from its camera", "images", "gesture_gallery")]
    rows = []
    for i in range(p.length("gestures")):
        g = ("gestures", i)
        if isinstance(p.get(*g, "error"), str):
            rows.append(
                [
                    p.v(*g, "name"),
                    verdict(False),
                    f'<span class="fail">failed: {p.v(*g, "error")}</span>',
                ]
                + [""] * 8
            )
            continue
        failures = p.length(*g, "failures")
        joints = p.cell(*g, "joints_deg")
        rows.append(
            [
                f"{p.v(*g, 'name')}<details><summary>joints [deg]</summary>{joints}</details>",
                p.v(*g, "reachable"),
                p.v(*g, "kinematic", "min_distance_mm"),
                p.cell(*g, "kinematic", "closest_pair"),
                p.cell(*g, "kinematic", "palm_distance_mm"),
                p.cell(*g, "kinematic", "touch_mm"),
                _meaning(p, g),
                p.v(*g, "dynamic", "settle_s"),
                p.v(*g, "dynamic", "max_error_deg"),
                p.v(*g, "dynamic", "warnings"),
                "<br>".join(p.v(*g, "failures", j) for j in range(failures)) or "none",
            ]
        )
    out.append(
        table(
            [
                "gesture",
                "reachable",
                "min geom distance [mm]",
                "closest geom pair",
                "site to palm [mm]",
                "touch gap [mm]",
                "as seen facing the palm",
                "settles in [s]",
                "hold error [deg]",
                "MuJoCo warnings",
                "failures",
            ],
            rows,
            "gestures",
        )
    )
    out.append(
        "<p>Reachable: joints in range, couplings exact, no geom pair penetrating deeper than "
        "accepted and every check of the gesture true (kinematic), and the actuators alone "
        "bring the hand there from home and hold it (dynamic). Settles in: n/a when it never "
        "settles. As seen facing the palm: the thumb's declared meaning (out: its tip clear of "
        "the outline of the palm and fingers by more than a finger's width, its distal link "
        "near the palm plane; folded: the tip inside the outline; up: beyond the hand's radial "
        "edge, pointing radially) and the measures it is judged by "
        "(<code>mjhand.gestures.meaning</code>).</p>"
    )
    return "\n".join(out)


def _meaning(p: Page, g: tuple) -> str:
    """The thumb's declared meaning and the measures that judge it, one per line."""
    m = ("kinematic", "meaning")
    judged = isinstance(p.get(*g, *m, "thumb"), str)
    return "<br>".join(
        [
            f"thumb {p.v(*g, *m, 'thumb') if judged else '(not judged)'}",
            f"tip outside the outline: {p.v(*g, *m, 'thumb_outside_mm')} mm",
            f"end cap's centre outside it: {p.v(*g, *m, 'thumb_cap_outside_mm')} mm",
            f"distal link to the palm plane: {p.v(*g, *m, 'thumb_distal_to_plane_deg')} deg",
            f"beyond the radial edge: {p.v(*g, *m, 'thumb_beyond_radial_edge_mm')} mm",
        ]
    )
