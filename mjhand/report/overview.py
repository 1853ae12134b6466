"""The report's first section, "Summary": the checks, the chosen thumb base, the stages that
did not run or failed, and the time of each stage."""

from __future__ import annotations

from mjhand.report.folder import SUMMARY_FILE
from mjhand.report.markup import esc, note, table
from mjhand.report.page import MISSING, Page

_STAGES = ("hand", "placement", "search", "kapandji", "toi", "gestures", "grasps")
"""The summary's parts that a stage fills, each ``None`` when not run or ``{"error"}``."""


def summary_section(p: Page) -> str:
    """The "Summary" section."""
    out = [
        f"<p>Hand {p.v('hand', 'name')} from the spec {p.v('spec')}. Machine-readable: "
        f'<a href="../{SUMMARY_FILE}">{SUMMARY_FILE}</a>.</p>'
    ]
    checks = p.entries("checks")
    if checks:
        out.append(table(["check", "passed"], checks, "checks"))
    else:
        out.append(note("notrun", "No checks were recorded."))
    best = p.get("search", "best")
    if isinstance(best, dict):
        out.append(
            f"<p><b>Chosen thumb base</b> (by the search): {p.thumb_base('search', 'best')}; "
            f"TOI {p.v('search', 'best', 'toi')}, σ<sub>r</sub> "
            f"{p.v('search', 'best', 'rsd_percent')} %.</p>"
        )
    else:
        search = p.get("search")
        if isinstance(search, dict) and "error" in search:
            why = "the search failed"
        elif isinstance(search, dict):
            why = "the search found none"
        else:
            why = "no search ran"
        out.append(
            f"<p><b>Thumb base</b> ({why}; source: {p.v('placement', 'source')}): "
            f"{p.thumb_base('placement', 'thumb_base')}.</p>"
        )
    missing = {"not run": [], "failed": []}
    for key in _STAGES:
        value = p.get(key)
        label = p.name(key) if value is not MISSING else esc(key)
        if value is MISSING or value is None or value == []:
            missing["not run"].append(label)
        elif isinstance(value, dict) and "error" in value:
            missing["failed"].append(label)
    for kind, labels in missing.items():
        if labels:
            css = "failed" if kind == "failed" else "notrun"
            out.append(note(css, f"Stages {kind}: {', '.join(labels)}."))
    seconds = p.items("seconds")
    if seconds:
        rows = []
        for stage, _ in seconds:
            beside = ", ".join(p.v("beside", stage, i) for i in range(p.length("beside", stage)))
            ran = f"beside {beside}" if beside else ""
            rows.append([p.name("seconds", stage), p.v("seconds", stage), ran])
        if p.get("wall_seconds") is not MISSING:
            rows.append(["in all (wall clock)", p.v("wall_seconds"), ""])
        out.append(table(["stage", "time [s]", "ran"], rows))
    return "\n".join(out)
