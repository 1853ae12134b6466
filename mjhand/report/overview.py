"""The report's first section, "Summary": the checks, the chosen thumb base, the stages that
did not run or failed, and the time of each stage (template ``report/summary.html``)."""

from __future__ import annotations

from typing import Any

from mjhand.report.folder import SUMMARY_FILE
from mjhand.report.page import MISSING, Page

_STAGES = ("hand", "placement", "search", "kapandji", "toi", "gestures", "grasps")
"""The summary's parts that a stage fills, each ``None`` when not run or ``{"error"}``."""


def summary_context(p: Page) -> dict[str, Any]:
    """The context of the "Summary" section."""
    search = p.get("search")
    if isinstance(p.get("search", "best"), dict):
        why = None
    elif isinstance(search, dict) and "error" in search:
        why = "failed"
    elif isinstance(search, dict):
        why = "none found"
    else:
        why = "not run"
    stages: dict[str, list] = {"not run": [], "failed": []}
    for key in _STAGES:
        value = p.get(key)
        label = p.name(key) if value is not MISSING else key
        if value is MISSING or value is None or value == []:
            stages["not run"].append(label)
        elif isinstance(value, dict) and "error" in value:
            stages["failed"].append(label)
    seconds = [
        (
            p.name("seconds", stage),
            p.v("seconds", stage),
            [p.v("beside", stage, i) for i in range(p.length("beside", stage))],
        )
        for stage, _ in p.items("seconds")
    ]
    return {
        "hand_name": p.v("hand", "name"),
        "spec": p.v("spec"),
        "summary_file": SUMMARY_FILE,
        "checks": p.entries("checks"),
        "why": why,
        "best": p.thumb_base("search", "best"),
        "best_toi": p.v("search", "best", "toi"),
        "best_rsd": p.v("search", "best", "rsd_percent"),
        "source": p.v("placement", "source"),
        "placed": p.thumb_base("placement", "thumb_base"),
        "stages": stages,
        "seconds": seconds,
        "wall": None if p.get("wall_seconds") is MISSING else p.v("wall_seconds"),
    }
