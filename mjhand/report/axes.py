"""The section "Thumb axes": the thumb-axis search's front (:mod:`mjhand.search.axes`), where
the spec's own axes sit against it, and the plot of the front (template
``report/thumb_axes.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import MISSING, Page

_FRONT_FIELDS = {
    "k": "k",
    "reached": "reached",
    "clinical": "clinical",
    "pinch": "pinch",
    "gestures": "gestures",
    "toi": "toi",
    "card": "card",
    "pinch_deg": "pinch_deg",
    "cmc_order": "cmc_order",
    "pulp_deg": "pulp_deg",
}
"""A front row's entries: context name -> entry of the candidate."""

_AXES = ("cmc_abd", "cmc_flex", "mcp")
"""The thumb axes a row shows, each as an azimuth and an elevation."""

_GOALS = ("targets", "clinical", "pinch", "gestures")
"""The goals of the chosen set, in order (the template words each)."""


def _reference(p: Page) -> dict[str, Any]:
    """Where the spec's own axes sit: a note, on the front, or dominated (by whom)."""
    ref = ("thumb_axes", "reference")
    if p.get(*ref, "note") is not MISSING:
        where = "note"
    elif p.get(*ref, "on_front") is True:
        where = "on_front"
    else:
        where = "dominated"
    return {
        "where": where,
        **p.values(
            ref,
            {k: k for k in ("note", "k", "reached", "clinical", "gestures", "toi")},
        ),
        "over": [p.v(*ref, "dominated_by", i, "k") for i in range(p.length(*ref, "dominated_by"))],
    }


def axes_context(p: Page) -> dict[str, Any]:
    """The context of the "Thumb axes" section."""
    if (stage := p.stage("thumb_axes")) is not None:
        return {"stage": stage}
    a = ("thumb_axes",)
    front = []
    for i in range(p.length(*a, "front")):
        record = (*a, "front", i)
        row: dict[str, Any] = p.values(record, _FRONT_FIELDS)
        row["axes"] = [
            (name, p.v(*record, name, "azimuth_deg"), p.v(*record, name, "elevation_deg"))
            for name in _AXES
        ]
        front.append(row)
    chosen = (*a, "chosen")
    return {
        "stage": None,
        **p.values(
            a,
            {
                "candidates": "candidates",
                "rounds": "rounds",
                "spread_deg": "space.spread_deg",
                "seed": "seed",
                "pinch_cone_deg": "pinch_cone_deg",
                "seconds": "seconds",
            },
        ),
        "front": front,
        "reference": _reference(p),
        "chosen": {"k": p.v(*chosen, "k"), "goals": [(g, p.v(*chosen, "goal", g)) for g in _GOALS]}
        if isinstance(p.get(*chosen), dict)
        else None,
        "plot": p.figure("images", "thumb_axes"),
    }
