"""The section "Gestures": the gallery, and each gesture's kinematic and dynamic checks
(template ``report/gestures.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import Key, Page

_MEANING = (
    "thumb_outside_mm",
    "thumb_cap_outside_mm",
    "thumb_distal_to_plane_deg",
    "thumb_beyond_radial_edge_mm",
)
"""The measures that judge the thumb's declared meaning (``kinematic.meaning``)."""


def _gesture(p: Page, g: Key) -> dict[str, Any]:
    """A gesture's row: its checks, or the error it failed with."""
    if isinstance(p.get(*g, "error"), str):
        return {"name": p.v(*g, "name"), "error": p.v(*g, "error")}
    m = (*g, "kinematic", "meaning")
    return {
        "error": None,
        **p.values(
            g,
            {
                "name": "name",
                "reachable": "reachable",
                "min_distance_mm": "kinematic.min_distance_mm",
                "settle_s": "dynamic.settle_s",
                "max_error_deg": "dynamic.max_error_deg",
                "warnings": "dynamic.warnings",
            },
        ),
        "joints": p.cell(*g, "joints_deg"),
        "closest_pair": p.cell(*g, "kinematic", "closest_pair"),
        "palm_distance": p.cell(*g, "kinematic", "palm_distance_mm"),
        "touch": p.cell(*g, "kinematic", "touch_mm"),
        "thumb": p.v(*m, "thumb") if isinstance(p.get(*m, "thumb"), str) else None,
        "meaning": p.values(m, {k: k for k in _MEANING}),
        "failures": [p.v(*g, "failures", j) for j in range(p.length(*g, "failures"))],
    }


def gestures_context(p: Page) -> dict[str, Any]:
    """The context of the "Gestures" section."""
    if (stage := p.list_stage("gestures")) is not None:
        return {"stage": stage}
    return {
        "stage": None,
        "gallery": p.figure("images", "gesture_gallery"),
        "gestures": [_gesture(p, ("gestures", i)) for i in range(p.length("gestures"))],
    }
