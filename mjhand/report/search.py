"""The section "Thumb-base search": its settings, the space, the candidates per status, the best
base, the top candidates and the maps (template ``report/search.html``, which holds the words
for each setting, status and column)."""

from __future__ import annotations

from typing import Any

from markupsafe import Markup

from mjhand.report.page import Key, Page

_FACTS = (
    "candidates",
    "exact",
    "tol_mm",
    "eps_mm",
    "rsd_threshold_percent",
    "seed",
    "seconds",
    "stopped",
)
"""The settings the template names in words, in order; any other scalar shows its own key."""


def _scalar(value: Any) -> bool:
    return not isinstance(value, dict | list)


def _rows(p: Page, key: Key, count: int) -> dict[str, Any]:
    """The rows ``key + (i,)`` (dicts) for ``i < count``, columns in order of appearance."""
    columns: list[str] = []
    for i in range(count):
        columns += [c for c, _ in p.items(*key, i) if c not in columns]
    return {
        "columns": columns,
        "rows": [[p.cell(*key, i, c) for c in columns] for i in range(count)],
    }


def _failing(p: Page, s: Key) -> list[dict[str, Any]]:
    """Each target that failed: its entries, and its closest pairs with their counts."""
    out = []
    for i in range(p.length(*s, "failing_targets")):
        t = (*s, "failing_targets", i)
        row: dict[str, Any] = p.values(
            t, {"target": "target", "bases": "bases", "min_error_mm": "min_error_mm"}
        )
        row["pairs"] = [
            (
                [p.v(*t, "closest_pairs", j, "pair", n) for n in range(2)],
                p.v(*t, "closest_pairs", j, "bases"),
            )
            for j in range(p.length(*t, "closest_pairs"))
        ]
        out.append(row)
    return out


def _best(p: Page, s: Key) -> dict[str, Any] | None:
    """The best base's scalar entries (a table) and the others (each folded); ``None``."""
    best = p.get(*s, "best")
    if not isinstance(best, dict):
        return None
    columns = [c for c, v in best.items() if _scalar(v)]
    return {
        "columns": columns,
        "row": [p.v(*s, "best", c) for c in columns],
        "folded": [
            (p.name(*s, "best", c), p.cell(*s, "best", c))
            for c, v in best.items()
            if not _scalar(v)
        ],
    }


def search_context(p: Page) -> dict[str, Any]:
    """The context of the "Thumb-base search" section."""
    if (stage := p.stage("search")) is not None:
        return {
            "stage": stage,
            "source": p.v("placement", "source"),
            "placed": p.thumb_base("placement", "thumb_base"),
        }
    s = ("search",)
    facts = dict(p.items(*s))
    rows: list[tuple[str, Markup | None, Markup]] = [
        (k, None, p.v(*s, k)) for k in _FACTS if facts.get(k, "") != ""
    ]
    rows += [
        (k, p.name(*s, k), p.v(*s, k)) for k, v in facts.items() if k not in _FACTS and _scalar(v)
    ]
    return {
        "stage": None,
        "facts": rows,
        "space": [
            (p.name(*s, "space", a), p.cell(*s, "space", a)) for a, _ in p.items(*s, "space")
        ],
        "statuses": [
            (k, p.name(*s, "statuses", k), p.v(*s, "statuses", k))
            for k, _ in p.items(*s, "statuses")
        ],
        "advice": [p.v(*s, "advice", i) for i in range(p.length(*s, "advice"))],
        "failing": _failing(p, s),
        "best": _best(p, s),
        "top": _rows(p, (*s, "top"), p.length(*s, "top")),
        "maps": p.gallery("images", "search"),
    }
