"""The page: its sections in order, each one's context read from the summary by its own module
and written by its own template (``report/<section>.html``), under one header and style
(``report/page.html``, ``report/style.css``), read through :mod:`mjhand.templating`.

A section whose data has an unexpected shape renders as a "could not be rendered" note: a
report is always written.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from markupsafe import Markup

from mjhand.report.axes import axes_context
from mjhand.report.gestures import gestures_context
from mjhand.report.grasps import grasps_context
from mjhand.report.hand import hand_context
from mjhand.report.kapandji import kapandji_context
from mjhand.report.opposability import opposability_context
from mjhand.report.overview import summary_context
from mjhand.report.page import Key, Page
from mjhand.report.placement import placement_context
from mjhand.report.search import search_context
from mjhand.templating import html_template

SECTIONS = (
    ("summary", "Summary"),
    ("hand", "The hand"),
    ("placement", "Finger and thumb bases"),
    ("kapandji", "Kapandji test"),
    ("opposability", "Thumb opposability"),
    ("search", "Thumb-base search"),
    ("thumb_axes", "Thumb axes"),
    ("gestures", "Gestures"),
    ("grasps", "Grasps"),
)
"""(id, title) of each section, in page order; each is an ``<h2>`` with that id, written by the
template ``report/<id>.html``."""

_CONTEXTS: dict[str, Callable[[Page], dict[str, Any]]] = {
    "summary": summary_context,
    "hand": hand_context,
    "placement": placement_context,
    "kapandji": kapandji_context,
    "opposability": opposability_context,
    "search": search_context,
    "thumb_axes": axes_context,
    "gestures": gestures_context,
    "grasps": grasps_context,
}


def render_html(data: dict, images: dict[Key, str]) -> str:
    """The page of the summary ``data``; ``images``: summary key -> src of its copy."""
    p = Page(data, images)
    sections = [_section(p, section, title) for section, title in SECTIONS]
    return html_template("report/page.html").render(
        sections=sections,
        hand_name=p.v("hand", "name"),
        version=p.v("mjhand_version"),
        spec=p.v("spec"),
    )


def _section(p: Page, section: str, title: str) -> dict[str, Any]:
    """The section's id, title and body (its template's lines), or the error it raised."""
    out: dict[str, Any] = {"id": section, "title": title, "body": None, "error": None}
    try:
        text = html_template(f"report/{section}.html").render(_CONTEXTS[section](p))
        out["body"] = Markup(text.removesuffix("\n"))
    except Exception as exc:  # a malformed part must not cost the whole report
        out["error"] = (type(exc).__name__, str(exc))
    return out
