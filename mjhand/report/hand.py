"""The section "The hand": its renders, and its length, mass and degrees of freedom beside the
paper's; the height of each fingertip fully flexed."""

from __future__ import annotations

from mjhand.report.markup import note, table, verdict
from mjhand.report.page import Page, close, is_number

LENGTH_TOLERANCE = 0.1
"""The hand's length meets the paper's when within this fraction of it."""


def hand_section(p: Page) -> str:
    """The "The hand" section."""
    if (stage_note := p.stage("hand", "building the model")) is not None:
        return stage_note
    out = []
    if p.items("images", "cameras"):
        out.append(p.gallery("images", "cameras"))
    else:
        out.append(note("notrun", "No renders."))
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
    dofs_ok = hand.get("dofs") == paper.get("dofs") if "dofs" in paper else None
    rows = [
        [
            "length, wrist to extended middle tip [mm]",
            p.v("hand", "length_mm"),
            f"≈ {p.v('paper', 'length_mm')}",
            verdict(length_ok),
        ],
        [
            "mass [g]",
            p.v("hand", "mass_g"),
            f"&lt; {p.v('paper', 'mass_g_max')}",
            verdict(mass_ok),
        ],
        [
            "degrees of freedom (actuated)",
            p.v("hand", "dofs"),
            f"= {p.v('paper', 'dofs')}",
            verdict(dofs_ok),
        ],
        ["hinge joints", p.v("hand", "joints"), "", ""],
        ["position actuators", p.v("hand", "actuators"), "", ""],
        ["breadth across the finger bases [mm]", p.v("hand", "breadth_mm"), "", ""],
    ]
    out.append(table(["figure", "this hand", "paper", "meets the paper"], rows))
    out.append(
        "<p>The length meets the paper's when within a tenth of it (a child's hand of five "
        "to six years is about as long).</p>"
    )
    tips = p.entries("hand", "flexed_tip_z_mm")
    if tips:
        out.append("<h3>Fully flexed fingertips</h3>")
        out.append(
            "<p>Height of each fingertip with its finger fully flexed, hand z (z is the dorsal "
            "palm normal; fingers flex toward −z).</p>"
        )
        out.append(table(["finger", "tip z [mm]"], tips))
    return "\n".join(out)
