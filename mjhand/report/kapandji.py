"""The section "Kapandji test": each target, the clinical score, and the contact sheet."""

from __future__ import annotations

from mjhand.report.markup import esc, note, table
from mjhand.report.page import Column, Key, Page


def _thumb_angles(p: Page, target: Key) -> str:
    return " / ".join(
        p.v(*target, "q_thumb_deg", j) for j in range(p.length(*target, "q_thumb_deg"))
    )


_TARGET_COLUMNS: tuple[Column, ...] = (
    ("finger", "finger"),
    ("target", "position"),
    ("reached", "reached"),
    ("error [mm]", "error_mm"),
    ("min distance [mm]", "min_distance_mm"),
    ("paper criterion", "paper_criterion.passed"),
    ("closest geom pair", lambda p, target: p.cell(*target, "closest_pair")),
    ("thumb abd / flex / mcp [deg]", _thumb_angles),
    ("finger MCP [deg]", "q_finger_deg"),
    ("IK iterations", "iterations"),
)
"""The targets' table: (header, the entry of a target it shows)."""


def kapandji_section(p: Page) -> str:
    """The "Kapandji test" section."""
    if (stage_note := p.stage("kapandji", "the Kapandji test")) is not None:
        return stage_note
    from mjhand.metrics.kapandji import CLINICAL_POSITIONS

    k = ("kapandji",)
    out = [
        f"<p>Targets reached: {p.v(*k, 'reached')}; passed: {p.v(*k, 'passed')} (a target "
        f"counts when the thumb pulp is within {p.v(*k, 'tol_mm')} mm of it and no geom pair "
        f"of the hand penetrates deeper than {p.v(*k, 'eps_mm')} mm; seed {p.v(*k, 'seed')}). "
        f"By the paper's own criterion (the thumb-tip sphere against the finger's sphere at "
        f"the target): {p.v(*k, 'paper_criterion_reached')}.</p>"
    ]
    if isinstance(p.get(*k, "thumb_base"), dict):
        out.append(f"<p>Thumb base tested: {p.thumb_base(*k, 'thumb_base')}.</p>")
    out.append(p.record_table((*k, "targets"), _TARGET_COLUMNS))
    sites = {number: site for number, site, _ in CLINICAL_POSITIONS}
    clinical = p.length(*k, "clinical_positions")
    if clinical:
        out.append("<h3>Clinical Kapandji score</h3>")
        out.append(
            f"<p>Score {p.v(*k, 'kapandji_score')}: the highest position k such that positions "
            "one to k are all reached.</p>"
        )
        rows = []
        for i in range(clinical):
            c = (*k, "clinical_positions", i)
            site = sites.get(p.get(*c, "position"), "")
            rows.append(
                [
                    p.v(*c, "position"),
                    f"<code>{esc(site)}</code>",
                    p.v(*c, "reached"),
                    p.v(*c, "error_mm"),
                ]
            )
        out.append(table(["position", "site", "reached", "error [mm]"], rows))
    else:
        out.append(
            note("notrun", "Clinical score not run (only a subset of the targets was tested).")
        )
    out.append(p.figure("contact sheet: one render per target", "images", "kapandji_sheet"))
    return "\n".join(out)
