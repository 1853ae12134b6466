"""The page: its sections in order, each rendered by its own module, under one header and
style.

A section whose data has an unexpected shape renders as a "could not be rendered" note: a
report is always written.
"""

from __future__ import annotations

from collections.abc import Callable

from mjhand.report.axes import axes_section
from mjhand.report.gestures import gestures_section
from mjhand.report.grasps import grasps_section
from mjhand.report.hand import hand_section
from mjhand.report.kapandji import kapandji_section
from mjhand.report.markup import esc, note
from mjhand.report.opposability import opposability_section
from mjhand.report.overview import summary_section
from mjhand.report.page import Key, Page
from mjhand.report.placement import placement_section
from mjhand.report.search import search_section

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
"""(id, title) of each section, in page order; each is an ``<h2>`` with that id."""

_RENDERERS: dict[str, Callable[[Page], str]] = {
    "summary": summary_section,
    "hand": hand_section,
    "placement": placement_section,
    "kapandji": kapandji_section,
    "opposability": opposability_section,
    "search": search_section,
    "thumb_axes": axes_section,
    "gestures": gestures_section,
    "grasps": grasps_section,
}

_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; color: #222; margin: 0 auto; max-width: 1180px;
       padding: 0 1.2em 3em; }
h1 { margin-bottom: 0.2em; } h2 { border-bottom: 2px solid #ccc; margin-top: 2em; }
nav a { margin-right: 1em; }
table { border-collapse: collapse; margin: 0.6em 0 1em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
td .num { font-variant-numeric: tabular-nums; }
.flag.yes, .verdict.yes { color: #0a6b2a; font-weight: 600; }
.flag.no, .verdict.no, .fail { color: #b00020; font-weight: 600; }
table.checks td:last-child { text-align: center; }
.note { padding: 0.5em 0.8em; border-left: 4px solid #999; background: #f6f6f6; }
.note.notrun { border-color: #888; }
.note.failed, .note.error { border-color: #b00020; background: #fdecee; }
.note.info { border-color: #3367d6; background: #eef3fd; }
.figures { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0.5em 0; } figcaption { font-size: 0.9em; color: #555; }
img { max-width: 100%; border: 1px solid #ddd; }
.figures img { max-width: 360px; }
.grasp { display: flex; flex-wrap: wrap; gap: 1.5em; align-items: flex-start; }
.grasp img { max-width: 420px; }
svg.chart text { font: 12px system-ui, sans-serif; fill: #222; }
details summary { cursor: pointer; color: #555; font-size: 0.85em; }
table.gestures td { font-size: 0.9em; overflow-wrap: anywhere; }
table.gestures td:first-child { overflow-wrap: normal; white-space: nowrap; }
table.gestures { display: block; overflow-x: auto; }
table.gestures td:nth-child(7) { min-width: 14em; }
footer { margin-top: 3em; color: #666; font-size: 0.85em; }
"""


def render_html(data: dict, images: dict[Key, str]) -> str:
    """The page of the summary ``data``; ``images``: summary key -> src of its copy."""
    p = Page(data, images)
    sections = []
    for section, title in SECTIONS:
        try:
            body = _RENDERERS[section](p)
        except Exception as exc:  # a malformed part must not cost the whole report
            body = note(
                "error",
                f"This section could not be rendered: {esc(type(exc).__name__)}: {esc(str(exc))}",
            )
        sections.append(f'<section>\n<h2 id="{section}">{title}</h2>\n{body}\n</section>')
    nav = " ".join(f'<a href="#{section}">{title}</a>' for section, title in SECTIONS)
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>mjhand design report</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        f"<header><h1>Design report: {p.v('hand', 'name')}</h1>\n<nav>{nav}</nav></header>\n"
        + "\n".join(sections)
        + f"\n<footer>Written by mjhand {p.v('mjhand_version')} from the spec "
        f"{p.v('spec')}.</footer>\n</body>\n</html>\n"
    )
