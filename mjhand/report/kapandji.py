"""The section "Kapandji test": each target, the clinical score, and the contact sheet
(template ``report/kapandji.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.page import Page

_TARGET_FIELDS = {
    "finger": "finger",
    "position": "position",
    "reached": "reached",
    "error_mm": "error_mm",
    "min_distance_mm": "min_distance_mm",
    "paper_passed": "paper_criterion.passed",
    "finger_deg": "q_finger_deg",
    "iterations": "iterations",
}
"""A target's entries in its row: context name -> dotted path within the target."""


def kapandji_context(p: Page) -> dict[str, Any]:
    """The context of the "Kapandji test" section."""
    if (stage := p.stage("kapandji")) is not None:
        return {"stage": stage}
    from mjhand.metrics.kapandji import CLINICAL_POSITIONS

    k = ("kapandji",)
    targets = []
    for i in range(p.length(*k, "targets")):
        target = (*k, "targets", i)
        row: dict[str, Any] = p.values(target, _TARGET_FIELDS)
        row["closest_pair"] = p.cell(*target, "closest_pair")
        row["thumb_deg"] = [
            p.v(*target, "q_thumb_deg", j) for j in range(p.length(*target, "q_thumb_deg"))
        ]
        targets.append(row)
    sites = {number: site for number, site, _ in CLINICAL_POSITIONS}
    clinical = []
    for i in range(p.length(*k, "clinical_positions")):
        c = (*k, "clinical_positions", i)
        row = p.values(c, {"position": "position", "reached": "reached", "error_mm": "error_mm"})
        clinical.append({**row, "site": sites.get(p.get(*c, "position"), "")})
    return {
        "stage": None,
        **p.values(
            k,
            {
                "reached": "reached",
                "passed": "passed",
                "tol_mm": "tol_mm",
                "eps_mm": "eps_mm",
                "seed": "seed",
                "paper_reached": "paper_criterion_reached",
                "score": "kapandji_score",
            },
        ),
        "thumb_base": p.thumb_base(*k, "thumb_base")
        if isinstance(p.get(*k, "thumb_base"), dict)
        else None,
        "targets": targets,
        "clinical": clinical,
        "sheet": p.figure("images", "kapandji_sheet"),
    }
