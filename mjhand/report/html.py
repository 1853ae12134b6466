"""The design report: one self-contained HTML page of everything ``mjhand design`` found.

Why: the stages print their tables and write their renders in many places; a designer deciding
on a hand wants one page that sets the figures beside the paper's targets and says what passed.
The page is plain HTML with inline CSS (no JavaScript, no network), so it opens offline in any
browser and the folder can be archived or mailed as it is.

:func:`write_report` writes, into ``out_dir``:

- ``summary.json``: the summary dict (its schema is in the docstring of :func:`write_report`);
- ``report/index.html`` and ``report/images/``, a copy of every image the summary names, linked
  relatively.

Numbers: every value on the page is read from the summary as written to ``summary.json`` (it is
serialised, then parsed back, so the page and the file cannot disagree), formatted by
:func:`fmt`, and wrapped in an element that names its place, the dotted path into
``summary.json`` with list indices as numbers::

    <span class="num" data-key="grasps.0.max_slip_mm">1.234</span>

Strings and booleans from the summary are marked the same way (class ``val`` and ``flag``); a
dict key shown as a label carries the path of its entry instead: ``<span class="name"
data-name="toi.per_finger_mm3.index">index</span>``. The page's own words contain no digits
(but for the message of a section that could not be rendered), so a test can check that
nothing on the page is a number the summary does not hold.

Missing parts: a stage that did not run is ``None`` (or absent) in the summary, one that failed
is ``{"error": "<message>"}``; either renders as a note in its section. A section whose data
has an unexpected shape renders as a "could not be rendered" note: a report is always written.

Atomic: ``summary.json`` is written through :func:`mjhand.io.atomic_path`; the report folder is
built in a temporary sibling folder and renamed into place at the end, so an interrupted run
leaves the previous report (or none), never half of one.
"""

from __future__ import annotations

import html
import json
import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from mjhand.io import atomic_path, output_errors, umask

SUMMARY_FILE = "summary.json"
REPORT_DIR = "report"
INDEX_FILE = "index.html"
IMAGES_DIR = "images"

SECTIONS = (
    ("summary", "Summary"),
    ("hand", "The hand"),
    ("placement", "Finger and thumb bases"),
    ("kapandji", "Kapandji test"),
    ("opposability", "Thumb opposability"),
    ("search", "Thumb-base search"),
    ("gestures", "Gestures"),
    ("grasps", "Grasps"),
)
"""(id, title) of each section, in page order; each is an ``<h2>`` with that id."""

LENGTH_TOLERANCE = 0.1
"""The hand's length meets the paper's when within this fraction of it."""
SAME_TOLERANCE = 0.05
"""A base coordinate [mm] or angle [deg] equals the paper's when this close to it."""

Key = tuple[str | int, ...]


def fmt(value: Any) -> str:
    """The one formatter of every value on the page.

    Integers as they are, floats to 4 significant digits (without trailing zeros; whole numbers
    from 10,000 up to the unit, magnitudes below 0.001 in scientific notation), booleans as
    ``yes`` / ``no``, ``None`` as ``n/a``, strings unchanged.
    """
    if value is None:
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        if value == 0:
            return "0"
        if abs(value) < 1e-3:
            return f"{value:.2e}"
        text = f"{value:.4g}"
        return f"{value:.0f}" if "e" in text else text
    return str(value)


def write_report(summary: dict, out_dir: str | Path) -> Path:
    """Write ``out_dir/summary.json`` and ``out_dir/report/``; return the path of index.html.

    The summary (JSON-serialisable; numpy scalars and arrays and paths are converted):

    - ``mjhand_version``, ``spec``: strings;
    - ``hand``: name, dofs, joints, actuators, mass_g, length_mm, breadth_mm,
      flexed_tip_z_mm (finger -> z);
    - ``paper``: length_mm, mass_g_max, dofs, toi, finger_bases (finger -> base_mm,
      orientation_deg), thumb_base (x_mm, y_mm, z_mm, theta_deg);
    - ``placement``: fingers (as the paper's finger_bases), thumb_base, source;
    - ``search``: ``None`` or candidates, statuses (status -> count), exact, tol_mm, eps_mm,
      rsd_threshold_percent, best (``None`` or x_mm, y_mm, z_mm, theta_deg, toi, rsd_percent,
      reached), top (rows like best, best first), seconds;
    - ``kapandji``: :meth:`mjhand.metrics.kapandji.KapandjiResult.as_dict`;
    - ``toi``: :meth:`mjhand.metrics.opposability.OpposabilityResult.as_dict`;
    - ``gestures``: a list of :meth:`mjhand.gestures.GestureCheck.as_dict`;
    - ``grasps``: a list of :meth:`mjhand.grasp.GraspResult.as_dict`;
    - ``checks``: check name -> passed;
    - ``images``: paths relative to ``out_dir``: cameras (camera -> path), kapandji_sheet,
      search (plot name -> path), gesture_gallery, grasps (object -> path);
    - ``seconds``: stage -> wall-clock time [s].

    A stage that did not run is ``None`` or absent; one that failed is ``{"error": message}``.
    An image path that names no file renders as a note.

    Args:
        summary: the figures of one design run, as above.
        out_dir: the run's output folder; image paths are relative to it.
    """
    out_dir = Path(out_dir)
    text = json.dumps(summary, indent=2, default=_json_default) + "\n"
    data = json.loads(text)
    final = out_dir / REPORT_DIR
    with output_errors(final):
        out_dir.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=out_dir, prefix=f".{REPORT_DIR}."))
        try:
            images = _copy_images(data, out_dir, staging / IMAGES_DIR)
            (staging / INDEX_FILE).write_text(_render_html(data, images), encoding="utf-8")
            # mkdtemp makes the folder private; give it the permissions a plain mkdir would.
            os.chmod(staging, 0o777 & ~umask())
            with atomic_path(out_dir / SUMMARY_FILE) as tmp:
                tmp.write_text(text, encoding="utf-8")
            _replace_dir(staging, final)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    return final / INDEX_FILE


# -- files --------------------------------------------------------------------------------


def _json_default(value: Any) -> Any:
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "tolist"):  # numpy scalars and arrays
        return value.tolist()
    raise TypeError(f"summary value {value!r} of type {type(value).__name__}: not JSON")


def _replace_dir(new: Path, final: Path) -> None:
    """Rename the folder ``new`` onto ``final``, replacing an old one only at the end."""
    if not final.exists() and not final.is_symlink():
        os.replace(new, final)
        return
    old = Path(tempfile.mkdtemp(dir=final.parent, prefix=f".{final.name}.old."))
    old.rmdir()
    os.replace(final, old)
    try:
        os.replace(new, final)
    except BaseException:
        os.replace(old, final)
        raise
    if old.is_dir() and not old.is_symlink():
        shutil.rmtree(old, ignore_errors=True)
    else:
        old.unlink(missing_ok=True)


def _image_paths(node: Any, key: Key) -> list[tuple[Key, str]]:
    """(summary key, path) of every string under ``images``."""
    if isinstance(node, str):
        return [(key, node)]
    if isinstance(node, dict):
        return [kp for k, v in node.items() for kp in _image_paths(v, (*key, k))]
    if isinstance(node, list):
        return [kp for i, v in enumerate(node) for kp in _image_paths(v, (*key, i))]
    return []


def _copy_images(data: dict, out_dir: Path, images_dir: Path) -> dict[Key, str]:
    """Copy each image that exists into ``images_dir``; summary key -> src relative to the page."""
    images_dir.mkdir()
    sources: dict[Key, str] = {}
    taken: set[str] = set()
    for key, path in _image_paths(data.get("images"), ("images",)):
        source = out_dir / path
        if not source.is_file():
            continue
        stem = "-".join(re.sub(r"[^A-Za-z0-9_.-]+", "_", str(k)) for k in key[1:]) or "image"
        name, n = f"{stem}{source.suffix.lower()}", 1
        while name in taken:
            n += 1
            name = f"{stem}-{n}{source.suffix.lower()}"
        taken.add(name)
        shutil.copyfile(source, images_dir / name)
        sources[key] = f"{IMAGES_DIR}/{name}"
    return sources


# -- the page -----------------------------------------------------------------------------


_MISSING = object()


def _esc(text: str) -> str:
    return html.escape(text, quote=True)


class _Page:
    """Reads the summary and marks up its values; knows where each image was copied."""

    def __init__(self, data: dict, images: dict[Key, str]):
        self.data = data
        self.images = images

    def get(self, *key: str | int) -> Any:
        """The value at ``key``, or ``_MISSING``."""
        node: Any = self.data
        for part in key:
            if isinstance(node, dict) and isinstance(part, str) and part in node:
                node = node[part]
            elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
                node = node[part]
            else:
                return _MISSING
        return node

    def items(self, *key: str | int) -> list[tuple[str, Any]]:
        node = self.get(*key)
        return list(node.items()) if isinstance(node, dict) else []

    def length(self, *key: str | int) -> int:
        node = self.get(*key)
        return len(node) if isinstance(node, list) else 0

    @staticmethod
    def _path(key: Key) -> str | None:
        """The dotted path of ``key``; ``None`` when a part contains a dot (no marker then)."""
        parts = [str(k) for k in key]
        return None if any("." in p for p in parts) else ".".join(parts)

    def v(self, *key: str | int, tag: str = "span") -> str:
        """The value at ``key``, formatted and marked with its path."""
        value = self.get(*key)
        if value is _MISSING:
            return '<span class="missing">n/a</span>'
        if isinstance(value, bool):
            css = f"flag {'yes' if value else 'no'}"
        elif isinstance(value, int | float):
            css = "num"
        else:
            css = "val"
        path = self._path(key)
        marker = "" if path is None else f' data-key="{_esc(path)}"'
        return f'<{tag} class="{css}"{marker}>{_esc(fmt(value))}</{tag}>'

    def name(self, *key: str | int, tag: str = "span") -> str:
        """The last part of ``key`` (a dict key of the summary) as a label, marked."""
        path = self._path(key)
        marker = "" if path is None else f' data-name="{_esc(path)}"'
        return f'<{tag} class="name"{marker}>{_esc(str(key[-1]))}</{tag}>'

    def cell(self, *key: str | int) -> str:
        """Any value: scalars marked, lists comma-separated, dicts as ``key: value`` lines."""
        value = self.get(*key)
        if isinstance(value, list):
            return ", ".join(self.cell(*key, i) for i in range(len(value))) or "none"
        if isinstance(value, dict):
            lines = [f"{self.name(*key, k)}: {self.cell(*key, k)}" for k in value]
            return "<br>".join(lines) or "none"
        return self.v(*key)

    def figure(self, caption: str, *key: str | int) -> str:
        src = self.images.get(tuple(key))
        if src is None:
            where = self.v(*key, tag="code")
            return f'<p class="note missing">image not available: {where}</p>'
        return (
            f'<figure><a href="{_esc(src)}"><img src="{_esc(src)}" alt="{_esc(_text(caption))}">'
            f"</a><figcaption>{caption}</figcaption></figure>"
        )

    def stage(self, key: str, what: str) -> str | None:
        """A note when the stage ``key`` did not run or failed, else ``None``."""
        value = self.get(key)
        if value is _MISSING or value is None:
            return _note("notrun", f"Not run: {what} was skipped in this run.")
        if isinstance(value, dict) and "error" in value:
            return _note("failed", f"Failed: {what} raised {self.v(key, 'error')}.")
        return None


def _text(markup: str) -> str:
    return html.unescape(re.sub(r"<[^>]+>", "", markup))


def _note(kind: str, body: str) -> str:
    return f'<p class="note {kind}">{body}</p>'


def _table(header: list[str], rows: list[list[str]], css: str = "") -> str:
    head = "".join(f"<th>{h}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    cls = f' class="{css}"' if css else ""
    return f"<table{cls}><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _verdict(ok: bool | None) -> str:
    if ok is None:
        return '<span class="verdict">n/a</span>'
    return f'<span class="verdict {"yes" if ok else "no"}">{"yes" if ok else "no"}</span>'


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _close(a: Any, b: Any, tolerance: float) -> bool | None:
    return abs(a - b) <= tolerance if _number(a) and _number(b) else None


# -- sections -----------------------------------------------------------------------------


_STAGES = ("hand", "placement", "search", "kapandji", "toi", "gestures", "grasps")
"""The summary's parts that a stage fills, each ``None`` when not run or ``{"error"}``."""


def _summary(p: _Page) -> str:
    out = [
        f"<p>Hand {p.v('hand', 'name')} from the spec {p.v('spec')}. Machine-readable: "
        f'<a href="../{SUMMARY_FILE}">{SUMMARY_FILE}</a>.</p>'
    ]
    checks = p.items("checks")
    if checks:
        rows = [[p.name("checks", k), p.v("checks", k)] for k, _ in checks]
        out.append(_table(["check", "passed"], rows, "checks"))
    else:
        out.append(_note("notrun", "No checks were recorded."))
    best = p.get("search", "best")
    if isinstance(best, dict):
        out.append(
            f"<p><b>Chosen thumb base</b> (by the search): {_thumb_base(p, 'search', 'best')}; "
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
            f"{_thumb_base(p, 'placement', 'thumb_base')}.</p>"
        )
    missing = {"not run": [], "failed": []}
    for key in _STAGES:
        value = p.get(key)
        label = p.name(key) if value is not _MISSING else _esc(key)
        if value is _MISSING or value is None or value == []:
            missing["not run"].append(label)
        elif isinstance(value, dict) and "error" in value:
            missing["failed"].append(label)
    for kind, labels in missing.items():
        if labels:
            css = "failed" if kind == "failed" else "notrun"
            out.append(_note(css, f"Stages {kind}: {', '.join(labels)}."))
    seconds = p.items("seconds")
    if seconds:
        rows = [[p.name("seconds", k), p.v("seconds", k)] for k, _ in seconds]
        out.append(_table(["stage", "time [s]"], rows))
    return "\n".join(out)


def _thumb_base(p: _Page, *key: str) -> str:
    x, y, z, theta = (p.v(*key, k) for k in ("x_mm", "y_mm", "z_mm", "theta_deg"))
    return f"({x}, {y}, {z}) mm, θ<sub>z</sub> {theta} deg"


def _hand(p: _Page) -> str:
    if (note := p.stage("hand", "building the model")) is not None:
        return note
    out = []
    cameras = p.items("images", "cameras")
    if cameras:
        figures = [
            p.figure(p.name("images", "cameras", c), "images", "cameras", c) for c, _ in cameras
        ]
        out.append(f'<div class="figures">{"".join(figures)}</div>')
    else:
        out.append(_note("notrun", "No renders."))
    hand, paper = p.get("hand"), p.get("paper")
    paper = paper if isinstance(paper, dict) else {}
    length_ok = _close(
        hand.get("length_mm"),
        paper.get("length_mm"),
        LENGTH_TOLERANCE * paper["length_mm"] if _number(paper.get("length_mm")) else 0.0,
    )
    mass_ok = (
        hand["mass_g"] < paper["mass_g_max"]
        if _number(hand.get("mass_g")) and _number(paper.get("mass_g_max"))
        else None
    )
    dofs_ok = hand.get("dofs") == paper.get("dofs") if "dofs" in paper else None
    rows = [
        [
            "length, wrist to extended middle tip [mm]",
            p.v("hand", "length_mm"),
            f"≈ {p.v('paper', 'length_mm')}",
            _verdict(length_ok),
        ],
        [
            "mass [g]",
            p.v("hand", "mass_g"),
            f"&lt; {p.v('paper', 'mass_g_max')}",
            _verdict(mass_ok),
        ],
        [
            "degrees of freedom (actuated)",
            p.v("hand", "dofs"),
            f"= {p.v('paper', 'dofs')}",
            _verdict(dofs_ok),
        ],
        ["hinge joints", p.v("hand", "joints"), "", ""],
        ["position actuators", p.v("hand", "actuators"), "", ""],
        ["breadth across the finger bases [mm]", p.v("hand", "breadth_mm"), "", ""],
    ]
    out.append(_table(["figure", "this hand", "paper", "meets the paper"], rows))
    out.append(
        "<p>The length meets the paper's when within a tenth of it (a child's hand of five "
        "to six years is about as long).</p>"
    )
    tips = p.items("hand", "flexed_tip_z_mm")
    if tips:
        rows = [
            [p.name("hand", "flexed_tip_z_mm", f), p.v("hand", "flexed_tip_z_mm", f)]
            for f, _ in tips
        ]
        out.append("<h3>Fully flexed fingertips</h3>")
        out.append(
            "<p>Height of each fingertip with its finger fully flexed, hand z (z is the dorsal "
            "palm normal; fingers flex toward −z).</p>"
        )
        out.append(_table(["finger", "tip z [mm]"], rows))
    return "\n".join(out)


def _placement(p: _Page) -> str:
    if (note := p.stage("placement", "placing the bases")) is not None:
        return note
    out = [f"<p>Source of the bases: {p.v('placement', 'source')}.</p>"]
    rows = []
    for finger, ours in p.items("placement", "fingers"):
        theirs = p.get("paper", "finger_bases", finger)
        theirs = theirs if isinstance(theirs, dict) else {}
        same = [
            _close(a, b, SAME_TOLERANCE)
            for a, b in zip(
                [*ours.get("base_mm", []), ours.get("orientation_deg")],
                [*theirs.get("base_mm", []), theirs.get("orientation_deg")],
                strict=False,
            )
        ]
        rows.append(
            [
                p.name("placement", "fingers", finger),
                p.cell("placement", "fingers", finger, "base_mm"),
                p.cell("paper", "finger_bases", finger, "base_mm"),
                p.v("placement", "fingers", finger, "orientation_deg"),
                p.v("paper", "finger_bases", finger, "orientation_deg"),
                _verdict(None if len(same) < 4 or None in same else all(same)),
            ]
        )
    out.append("<h3>Finger bases (MCP joints)</h3>")
    out.append(
        _table(
            [
                "finger",
                "base (x, y, z) [mm]",
                "paper (x, y, z) [mm]",
                "orientation [deg]",
                "paper [deg]",
                "same as the paper",
            ],
            rows,
        )
    )
    keys = ("x_mm", "y_mm", "z_mm", "theta_deg")
    same = [
        _close(p.get("placement", "thumb_base", k), p.get("paper", "thumb_base", k), SAME_TOLERANCE)
        for k in keys
    ]
    row = [
        "thumb",
        ", ".join(p.v("placement", "thumb_base", k) for k in keys[:3]),
        ", ".join(p.v("paper", "thumb_base", k) for k in keys[:3]),
        p.v("placement", "thumb_base", "theta_deg"),
        p.v("paper", "thumb_base", "theta_deg"),
        _verdict(None if None in same else all(same)),
    ]
    out.append("<h3>Thumb base (CMC joint)</h3>")
    out.append(
        _table(
            [
                "",
                "base (x, y, z) [mm]",
                "paper (x, y, z) [mm]",
                "θ<sub>z</sub> [deg]",
                "paper [deg]",
                "same as the paper",
            ],
            [row],
        )
    )
    out.append(
        "<p>Hand frame: x from the wrist toward the fingers, y toward the thumb, z the dorsal "
        "palm normal; orientations are rotations about z.</p>"
    )
    return "\n".join(out)


def _kapandji(p: _Page) -> str:
    if (note := p.stage("kapandji", "the Kapandji test")) is not None:
        return note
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
        out.append(f"<p>Thumb base tested: {_thumb_base(p, *k, 'thumb_base')}.</p>")
    rows = []
    for i in range(p.length(*k, "targets")):
        t = (*k, "targets", i)
        rows.append(
            [
                p.v(*t, "finger"),
                p.v(*t, "position"),
                p.v(*t, "reached"),
                p.v(*t, "error_mm"),
                p.v(*t, "min_distance_mm"),
                p.v(*t, "paper_criterion", "passed"),
                p.cell(*t, "closest_pair"),
                " / ".join(p.v(*t, "q_thumb_deg", j) for j in range(p.length(*t, "q_thumb_deg"))),
                p.v(*t, "q_finger_deg"),
                p.v(*t, "iterations"),
            ]
        )
    out.append(
        _table(
            [
                "finger",
                "target",
                "reached",
                "error [mm]",
                "min distance [mm]",
                "paper criterion",
                "closest geom pair",
                "thumb abd / flex / mcp [deg]",
                "finger MCP [deg]",
                "IK iterations",
            ],
            rows,
        )
    )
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
                    f"<code>{_esc(site)}</code>",
                    p.v(*c, "reached"),
                    p.v(*c, "error_mm"),
                ]
            )
        out.append(_table(["position", "site", "reached", "error [mm]"], rows))
    else:
        out.append(
            _note("notrun", "Clinical score not run (only a subset of the targets was tested).")
        )
    out.append(p.figure("contact sheet: one render per target", "images", "kapandji_sheet"))
    return "\n".join(out)


_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02")


def _toi_chart(p: _Page) -> str:
    """Inline SVG: per finger, a bar of v_i stacked by end-effector (v_ij)."""
    fingers = [f for f, _ in p.items("toi", "per_finger_mm3")]
    if not fingers:
        return _note("notrun", "No per-finger volumes.")
    positions = [q for q, _ in p.items("toi", "volumes_mm3", fingers[0])]
    totals = [p.get("toi", "per_finger_mm3", f) for f in fingers]
    largest = max((t for t in totals if _number(t)), default=0.0) or 1.0
    left, bar_w, row_h, top = 70, 440, 30, 34
    width, height = left + bar_w + 130, top + row_h * len(fingers) + 8
    parts = [
        f'<svg class="chart" xmlns="http://www.w3.org/2000/svg" width="{width}" '
        f'height="{height}" viewBox="0 0 {width} {height}" role="img" '
        'aria-label="shared volume per finger">'
    ]
    x = left
    for j, q in enumerate(positions):
        colour = _COLOURS[j % len(_COLOURS)]
        parts.append(f'<rect x="{x}" y="8" width="12" height="12" fill="{colour}"/>')
        parts.append(
            f'<text x="{x + 16}" y="18">{p.name("toi", "volumes_mm3", fingers[0], q, tag="tspan")}'
            "</text>"
        )
        x += 80
    for i, finger in enumerate(fingers):
        y = top + i * row_h
        parts.append(
            f'<text x="{left - 8}" y="{y + 17}" text-anchor="end">'
            f"{p.name('toi', 'per_finger_mm3', finger, tag='tspan')}</text>"
        )
        x = float(left)
        for j, q in enumerate(positions):
            value = p.get("toi", "volumes_mm3", finger, q)
            w = bar_w * value / largest if _number(value) and value > 0 else 0.0
            parts.append(
                f'<rect x="{x:.1f}" y="{y + 4}" width="{w:.1f}" height="18" '
                f'fill="{_COLOURS[j % len(_COLOURS)]}"/>'
            )
            x += w
        parts.append(
            f'<text x="{x + 6:.1f}" y="{y + 17}">'
            f"{p.v('toi', 'per_finger_mm3', finger, tag='tspan')} mm³</text>"
        )
    parts.append(
        f'<line x1="{left}" y1="{top - 2}" x2="{left}" y2="{height - 4}" stroke="#444"/></svg>'
    )
    return "".join(parts)


def _opposability(p: _Page) -> str:
    if (note := p.stage("toi", "the opposability index")) is not None:
        return note
    threshold = p.get("search", "rsd_threshold_percent")
    rows = [
        ["TOI", p.v("toi", "toi"), p.v("paper", "toi")],
        [
            "σ<sub>r</sub>, balance of the four fingers [%]",
            p.v("toi", "rsd_percent"),
            ""
            if threshold is _MISSING
            else f"search keeps &lt; {p.v('search', 'rsd_threshold_percent')}",
        ],
        ["d<sub>t</sub>, thumb length [mm]", p.v("toi", "thumb_length_mm"), ""],
        ["grid cell [mm]", p.v("toi", "cell_mm"), ""],
        ["samples per thumb DoF", p.v("toi", "thumb_samples"), ""],
        ["samples along each finger", p.v("toi", "finger_samples"), ""],
    ]
    balance = p.get("checks", "balance")
    out = [_table(["figure", "this hand", "paper"], rows)]
    if balance is not _MISSING:
        out.append(f"<p>Balance check passed: {p.v('checks', 'balance')}.</p>")
    out.append(
        _note(
            "info",
            "The paper's TOI is set beside ours for scale only: the paper does not publish its "
            "point clouds, and its d<sub>t</sub> may be measured otherwise. Here d<sub>t</sub> "
            "is the sum of the three thumb link lengths and each cloud is the full ball inside "
            "the structure at the end-effector (see <code>mjhand/opposability.py</code>).",
        )
    )
    out.append("<h3>Per finger</h3>")
    out.append(
        "<p>Each bar is v<sub>i</sub>, the volume finger i's end-effectors share with the "
        "thumb tip, stacked by end-effector; finger i adds v<sub>i</sub> / d<sub>t</sub>³ to "
        "the TOI, so the bars are to scale with each finger's part of the TOI.</p>"
    )
    out.append(_toi_chart(p))
    volumes = p.items("toi", "volumes_mm3")
    if volumes:
        positions = [q for q, _ in volumes[0][1].items()]
        header = ["finger"] + [
            f"{p.name('toi', 'volumes_mm3', volumes[0][0], q)} [mm³]" for q in positions
        ]
        rows = [
            [p.name("toi", "volumes_mm3", f)]
            + [p.v("toi", "volumes_mm3", f, q) for q in positions]
            + [p.v("toi", "per_finger_mm3", f)]
            for f, _ in volumes
        ]
        out.append(_table([*header, "v<sub>i</sub> [mm³]"], rows))
    return "\n".join(out)


_SEARCH_FACTS = {
    "candidates": "candidates",
    "exact": "exact (the whole Kapandji test on every candidate)",
    "tol_mm": "Kapandji tolerance [mm]",
    "eps_mm": "accepted penetration [mm]",
    "rsd_threshold_percent": "σ<sub>r</sub> threshold [%]",
    "seed": "seed",
    "seconds": "time [s]",
}
_STATUS_MEANING = {
    "rejected": "rejected by the screen: cannot pass",
    "fail": "verified: fails the Kapandji test",
    "pass": "verified: passes the Kapandji test",
    "not_needed": "screened in; verifying it cannot change the best or the ranking",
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


def _rows_table(p: _Page, key: Key, count: int) -> str:
    """The rows ``key + (i,)`` (dicts) for ``i < count``, columns in order of appearance."""
    columns: list[str] = []
    for i in range(count):
        columns += [c for c, _ in p.items(*key, i) if c not in columns]
    header = [_SEARCH_COLUMNS.get(c, _esc(c)) for c in columns]
    rows = [[p.cell(*key, i, c) for c in columns] for i in range(count)]
    return _table(header, rows)


def _search(p: _Page) -> str:
    if (note := p.stage("search", "the thumb-base search")) is not None:
        return note + (
            f"<p>The thumb base is the placement's ({p.v('placement', 'source')}): "
            f"{_thumb_base(p, 'placement', 'thumb_base')}.</p>"
        )
    s = ("search",)
    facts = dict(p.items(*s))
    rows = [[label, p.v(*s, k)] for k, label in _SEARCH_FACTS.items() if k in facts]
    rows += [
        [p.name(*s, k), p.v(*s, k)]
        for k, v in facts.items()
        if k not in _SEARCH_FACTS and _scalar(v)
    ]
    out = [_table(["figure", "value"], rows)]
    space = p.items(*s, "space")
    if space:
        out.append("<h3>Search space</h3>")
        out.append(
            _table(
                ["axis", "range"],
                [[p.name(*s, "space", a), p.cell(*s, "space", a)] for a, _ in space],
            )
        )
    statuses = p.items(*s, "statuses")
    if statuses:
        out.append("<h3>Candidates per status</h3>")
        out.append(
            _table(
                ["status", "candidates", "meaning"],
                [
                    [p.name(*s, "statuses", k), p.v(*s, "statuses", k), _STATUS_MEANING.get(k, "")]
                    for k, _ in statuses
                ],
            )
        )
    out.append("<h3>Best base</h3>")
    best = p.get(*s, "best")
    if isinstance(best, dict):
        columns = [c for c, v in best.items() if _scalar(v)]
        out.append(
            _table(
                [_SEARCH_COLUMNS.get(c, _esc(c)) for c in columns],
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
        out.append(_note("failed", "No candidate was kept: the search chose no base."))
    top = p.length(*s, "top")
    if top:
        out.append("<h3>Top candidates (best first)</h3>")
        out.append(_rows_table(p, (*s, "top"), top))
    plots = p.items("images", "search")
    if plots:
        out.append("<h3>Maps</h3>")
        figures = [p.figure(p.name("images", "search", n), "images", "search", n) for n, _ in plots]
        out.append(f'<div class="figures">{"".join(figures)}</div>')
    return "\n".join(out)


def _list_stage(p: _Page, key: str, what: str) -> str | None:
    if (note := p.stage(key, what)) is not None:
        return note
    if not isinstance(p.get(key), list) or not p.get(key):
        return _note("notrun", f"Not run: no {key} were checked.")
    return None


def _gestures(p: _Page) -> str:
    if (note := _list_stage(p, "gestures", "the gesture checks")) is not None:
        return note
    out = [p.figure("gallery: each gesture from its camera", "images", "gesture_gallery")]
    rows = []
    for i in range(p.length("gestures")):
        g = ("gestures", i)
        if isinstance(p.get(*g, "error"), str):
            rows.append(
                [
                    p.v(*g, "name"),
                    _verdict(False),
                    f'<span class="fail">failed: {p.v(*g, "error")}</span>',
                ]
                + [""] * 7
            )
            continue
        failures = p.length(*g, "failures")
        joints = p.cell(*g, "joints_deg")
        rows.append(
            [
                f"{p.v(*g, 'name')}<details><summary>joints [deg]</summary>{joints}</details>",
                p.v(*g, "reachable"),
                p.v(*g, "kinematic", "min_distance_mm"),
                p.cell(*g, "kinematic", "closest_pair"),
                p.cell(*g, "kinematic", "palm_distance_mm"),
                p.cell(*g, "kinematic", "touch_mm"),
                p.v(*g, "dynamic", "settle_s"),
                p.v(*g, "dynamic", "max_error_deg"),
                p.v(*g, "dynamic", "warnings"),
                "<br>".join(p.v(*g, "failures", j) for j in range(failures)) or "none",
            ]
        )
    out.append(
        _table(
            [
                "gesture",
                "reachable",
                "min geom distance [mm]",
                "closest geom pair",
                "site to palm [mm]",
                "touch gap [mm]",
                "settles in [s]",
                "hold error [deg]",
                "MuJoCo warnings",
                "failures",
            ],
            rows,
            "gestures",
        )
    )
    out.append(
        "<p>Reachable: joints in range, couplings exact, no geom pair penetrating deeper than "
        "accepted and every check of the gesture true (kinematic), and the actuators alone "
        "bring the hand there from home and hold it (dynamic). Settles in: n/a when it never "
        "settles.</p>"
    )
    return "\n".join(out)


def _grasp_failure(p: _Page, g: Key) -> str:
    if isinstance(p.get(*g, "error"), str):
        return f'<span class="fail">failed: {p.v(*g, "error")}</span>'
    if p.get(*g, "failure") is None:
        return "none"
    return p.v(*g, "failure")


def _grasps(p: _Page) -> str:
    if (note := _list_stage(p, "grasps", "the grasp checks")) is not None:
        return note
    rows = []
    for i in range(p.length("grasps")):
        g = ("grasps", i)
        rows.append(
            [
                p.v(*g, "object"),
                p.v(*g, "design_goal"),
                p.v(*g, "passed"),
                p.v(*g, "held"),
                p.v(*g, "max_slip_mm"),
                p.v(*g, "max_slip_deg"),
                p.v(*g, "final_slip_mm"),
                p.v(*g, "contacts"),
                p.v(*g, "normal_force_n"),
                p.v(*g, "quality", "epsilon_l1"),
                p.v(*g, "quality", "epsilon_linf"),
                p.v(*g, "quality", "volume"),
                p.v(*g, "min_force_scale"),
                _grasp_failure(p, g),
            ]
        )
    out = [
        _table(
            [
                "object",
                "design goal",
                "passed",
                "held",
                "max slip [mm]",
                "max turn [deg]",
                "final slip [mm]",
                "contacts",
                "normal force [N]",
                "epsilon, sum norm",
                "epsilon, max norm",
                "wrench space volume",
                "min force scale",
                "failure",
            ],
            rows,
        ),
        "<p>Design goal: a grasp the hand is designed for; the grasps check passes when every "
        "design goal passes, and the other scenarios, the repertoire, are reported held or not. "
        "Slip: the object's motion in the palm frame from the moment the hand carries it; "
        "contacts and force at the end of the hold. Passed: held (lift, hold and shake) by the "
        "chains the scenario names. Epsilon (Ferrari-Canny, the normal forces bounded in sum "
        "or each; the max norm is not computed beyond three contacts) and the wrench space "
        "volume, of the hand's contacts at the start of the lift, per newton of normal force: "
        "zero without force closure. Min force scale: the smallest common scale "
        "on the actuators' force limits at which the grasp still holds (n/a: not measured, or "
        "the grasp fails at full force).</p>",
    ]
    for i in range(p.length("grasps")):
        g = ("grasps", i)
        obj = p.get(*g, "object")
        out.append(f'<h3 id="grasp-{i}">{p.v(*g, "object")}</h3>')
        if isinstance(p.get(*g, "error"), str):
            out.append(_note("failed", f"Failed: {p.v(*g, 'error')}"))
            continue
        if p.get(*g, "passed") is False:
            out.append(_note("failed", f"Grasp failed: {p.cell(*g, 'failure')}"))
        parts = []
        if isinstance(obj, str) and p.get("images", "grasps", obj) is not _MISSING:
            parts.append(p.figure(p.name("images", "grasps", obj), "images", "grasps", obj))
        forces = p.items(*g, "per_finger_force_n")
        if forces:
            parts.append(
                _table(
                    ["chain", "contacts", "normal force [N]"],
                    [
                        [
                            p.name(*g, "per_finger_force_n", c),
                            p.v(*g, "contacts_per_chain", c),
                            p.v(*g, "per_finger_force_n", c),
                        ]
                        for c, _ in forces
                    ],
                )
            )
        torques = p.items(*g, "min_torque_nm")
        if torques:
            parts.append(
                _table(
                    ["actuator", "minimal torque [N m]"],
                    [
                        [p.name(*g, "min_torque_nm", a), p.v(*g, "min_torque_nm", a)]
                        for a, _ in torques
                    ],
                )
            )
        else:
            parts.append(
                _note(
                    "notrun",
                    "Minimal torques not available: not measured, or the grasp fails at the "
                    "full force limits.",
                )
            )
        warnings = p.items(*g, "warnings")
        if warnings:
            parts.append(
                _table(
                    ["MuJoCo warning", "count"],
                    [[p.name(*g, "warnings", w), p.v(*g, "warnings", w)] for w, _ in warnings],
                )
            )
        out.append(f'<div class="grasp">{"".join(parts)}</div>')
    return "\n".join(out)


_RENDERERS: dict[str, Callable[[_Page], str]] = {
    "summary": _summary,
    "hand": _hand,
    "placement": _placement,
    "kapandji": _kapandji,
    "opposability": _opposability,
    "search": _search,
    "gestures": _gestures,
    "grasps": _grasps,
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
table.gestures td { font-size: 0.9em; }
footer { margin-top: 3em; color: #666; font-size: 0.85em; }
"""


def _render_html(data: dict, images: dict[Key, str]) -> str:
    p = _Page(data, images)
    sections = []
    for section, title in SECTIONS:
        try:
            body = _RENDERERS[section](p)
        except Exception as exc:  # a malformed part must not cost the whole report
            body = _note(
                "error",
                f"This section could not be rendered: {_esc(type(exc).__name__)}: {_esc(str(exc))}",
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
