"""The section "Thumb-base search": its settings, the space, the candidates per status, the best
base, the top candidates and the maps."""

from __future__ import annotations

from typing import Any

from mjhand.report.markup import esc, note, table
from mjhand.report.page import Key, Page

_SEARCH_FACTS = {
    "candidates": "candidates",
    "exact": "exact (the whole Kapandji test on every candidate)",
    "tol_mm": "Kapandji tolerance [mm]",
    "eps_mm": "accepted penetration [mm]",
    "rsd_threshold_percent": "σ<sub>r</sub> threshold [%]",
    "seed": "seed",
    "seconds": "time [s]",
    "stopped": "stopped before the top bases were found",
}
_STATUS_MEANING = {
    "rejected": "rejected by the screen: cannot pass",
    "fail": "verified: fails the Kapandji test",
    "pass": "verified: passes the Kapandji test",
    "not_needed": "screened in; verifying it cannot change the best or the ranking",
    "unverified": "screened in, not verified: the search stopped first (see why above); "
    "it could change the best or the ranking",
}
_SEARCH_COLUMNS = {
    "x_mm": "x [mm]",
    "y_mm": "y [mm]",
    "z_mm": "z [mm]",
    "theta_deg": "θ<sub>z</sub> [deg]",
    "status": "status",
    "reached": "Kapandji targets reached",
    "toi": "TOI",
    "rsd_percent": "σ<sub>r</sub> [%]",
    "kept": "kept",
}


def _scalar(value: Any) -> bool:
    return not isinstance(value, dict | list)


def _rows_table(p: Page, key: Key, count: int) -> str:
    """The rows ``key + (i,)`` (dicts) for ``i < count``, columns in order of appearance."""
    columns: list[str] = []
    for i in range(count):
        columns += [c for c, _ in p.items(*key, i) if c not in columns]
    header = [_SEARCH_COLUMNS.get(c, esc(c)) for c in columns]
    rows = [[p.cell(*key, i, c) for c in columns] for i in range(count)]
    return table(header, rows)


def search_section(p: Page) -> str:
    """The "Thumb-base search" section."""
    if (stage_note := p.stage("search", "the thumb-base search")) is not None:
        return stage_note + (
            f"<p>The thumb base is the placement's ({p.v('placement', 'source')}): "
            f"{p.thumb_base('placement', 'thumb_base')}.</p>"
        )
    s = ("search",)
    facts = dict(p.items(*s))
    rows = [[label, p.v(*s, k)] for k, label in _SEARCH_FACTS.items() if facts.get(k, "") != ""]
    rows += [
        [p.name(*s, k), p.v(*s, k)]
        for k, v in facts.items()
        if k not in _SEARCH_FACTS and _scalar(v)
    ]
    out = [table(["figure", "value"], rows)]
    space = p.items(*s, "space")
    if space:
        out.append("<h3>Search space</h3>")
        out.append(
            table(
                ["axis", "range"],
                [[p.name(*s, "space", a), p.cell(*s, "space", a)] for a, _ in space],
            )
        )
    statuses = p.items(*s, "statuses")
    if statuses:
        out.append("<h3>Candidates per status</h3>")
        out.append(
            table(
                ["status", "candidates", "meaning"],
                [
                    [p.name(*s, "statuses", k), p.v(*s, "statuses", k), _STATUS_MEANING.get(k, "")]
                    for k, _ in statuses
                ],
            )
        )
    if p.length(*s, "advice"):
        out.append("<h3>What to change</h3>")
        out.append(
            "<ul>"
            + "".join(f"<li>{p.v(*s, 'advice', i)}</li>" for i in range(p.length(*s, "advice")))
            + "</ul>"
        )
    failing = p.length(*s, "failing_targets")
    if failing:
        out.append("<h3>Targets that failed (first failure of each verified base)</h3>")
        out.append(
            table(
                ["target", "bases", "smallest error [mm]", "closest pairs (bases)"],
                [
                    [
                        p.v(*s, "failing_targets", i, "target"),
                        p.v(*s, "failing_targets", i, "bases"),
                        p.v(*s, "failing_targets", i, "min_error_mm"),
                        "; ".join(
                            " / ".join(
                                p.v(*s, "failing_targets", i, "closest_pairs", j, "pair", n)
                                for n in range(2)
                            )
                            + f" ({p.v(*s, 'failing_targets', i, 'closest_pairs', j, 'bases')})"
                            for j in range(p.length(*s, "failing_targets", i, "closest_pairs"))
                        ),
                    ]
                    for i in range(failing)
                ],
            )
        )
    out.append("<h3>Best base</h3>")
    best = p.get(*s, "best")
    if isinstance(best, dict):
        columns = [c for c, v in best.items() if _scalar(v)]
        out.append(
            table(
                [_SEARCH_COLUMNS.get(c, esc(c)) for c in columns],
                [[p.v(*s, "best", c) for c in columns]],
            )
        )
        for c, v in best.items():
            if not _scalar(v):
                out.append(
                    f"<details><summary>{p.name(*s, 'best', c)}</summary>"
                    f"{p.cell(*s, 'best', c)}</details>"
                )
    else:
        out.append(note("failed", "No candidate was kept: the search chose no base."))
    top = p.length(*s, "top")
    if top:
        out.append("<h3>Top candidates (best first)</h3>")
        out.append(_rows_table(p, (*s, "top"), top))
    if p.items("images", "search"):
        out.append("<h3>Maps</h3>")
        out.append(p.gallery("images", "search"))
    return "\n".join(out)
