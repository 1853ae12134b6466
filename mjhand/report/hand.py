"""The section "The hand": its renders, and its length, mass and degrees of freedom beside the
paper's; the height of each fingertip fully flexed (template ``report/hand.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import Page, close, is_number

LENGTH_TOLERANCE = 0.1
"""The hand's length meets the paper's when within this fraction of it."""


def hand_context(p: Page) -> dict[str, Any]:
    """The context of the "The hand" section."""
    if (stage := p.stage("hand")) is not None:
        return {"stage": stage}
    cameras = p.gallery("images", "cameras")
    hand, paper = p.get("hand"), p.get("paper")
    paper = paper if isinstance(paper, dict) else {}
    length_ok = close(
        hand.get("length_mm"),
        paper.get("length_mm"),
        LENGTH_TOLERANCE * paper["length_mm"] if is_number(paper.get("length_mm")) else 0.0,
    )
    mass_ok = (
        hand["mass_g"] < paper["mass_g_max"]
        if is_number(hand.get("mass_g")) and is_number(paper.get("mass_g_max"))
        else None
    )
    return {
        "stage": None,
        "cameras": cameras,
        "hand": p.values(
            ("hand",),
            {k: k for k in ("length_mm", "mass_g", "dofs", "joints", "actuators", "breadth_mm")},
        ),
        "paper": p.values(("paper",), {k: k for k in ("length_mm", "mass_g_max", "dofs")}),
        "length_ok": length_ok,
        "mass_ok": mass_ok,
        "dofs_ok": hand.get("dofs") == paper.get("dofs") if "dofs" in paper else None,
        "tips": p.entries("hand", "flexed_tip_z_mm"),
    }
