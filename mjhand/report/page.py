"""Reading the summary and marking up its values: :class:`Page`, which every section uses.

Numbers: every value on the page is read from the summary as written to ``summary.json`` (it is
serialised, then parsed back, so the page and the file cannot disagree), formatted by
:func:`mjhand.report.markup.fmt`, and wrapped in an element that names its place, the dotted
path into ``summary.json`` with list indices as numbers::

    <span class="num" data-key="grasps.0.max_slip_mm">1.234</span>

Strings and booleans from the summary are marked the same way (class ``val`` and ``flag``); a
dict key shown as a label carries the path of its entry instead: ``<span class="name"
data-name="toi.per_finger_mm3.index">index</span>``. The page's own words contain no digits
(but for the message of a section that could not be rendered), so a test can check that
nothing on the page is a number the summary does not hold.

Missing parts: a stage that did not run is ``None`` (or absent) in the summary, one that failed
is ``{"error": "<message>"}``; either renders as a note in its section (:meth:`Page.stage`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from mjhand.report.markup import esc, fmt, note, plain_text, table

Key = tuple[str | int, ...]
"""A place in the summary: dict keys and list indices, outermost first."""

MISSING = object()
"""What :meth:`Page.get` returns for a key the summary does not hold."""

BASE_KEYS = ("x_mm", "y_mm", "z_mm", "theta_deg")
"""The entries of a thumb base in the summary: its position [mm] and its angle about z."""

Column = tuple[str, "str | Callable[[Page, Key], str]"]
"""A column of :meth:`Page.record_table`: its header, and the dotted path of the value it shows
within each record (marked by :meth:`Page.v`) or a function of (page, the record's key)."""


def is_number(value: Any) -> bool:
    """Whether a summary value is a number (an int or a float, not a bool)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def close(a: Any, b: Any, tolerance: float) -> bool | None:
    """Whether ``a`` is within ``tolerance`` of ``b``; ``None`` unless both are numbers."""
    return abs(a - b) <= tolerance if is_number(a) and is_number(b) else None


class Page:
    """Reads the summary and marks up its values; knows where each image was copied."""

    def __init__(self, data: dict, images: dict[Key, str]):
        self.data = data
        self.images = images

    def get(self, *key: str | int) -> Any:
        """The value at ``key``, or ``MISSING``."""
        node: Any = self.data
        for part in key:
            if isinstance(node, dict) and isinstance(part, str) and part in node:
                node = node[part]
            elif isinstance(node, list) and isinstance(part, int) and 0 <= part < len(node):
                node = node[part]
            else:
                return MISSING
        return node

    def items(self, *key: str | int) -> list[tuple[str, Any]]:
        """The (key, value) entries of the dict at ``key``; none when it is not a dict."""
        node = self.get(*key)
        return list(node.items()) if isinstance(node, dict) else []

    def length(self, *key: str | int) -> int:
        """The length of the list at ``key``; 0 when it is not a list."""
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
        if value is MISSING:
            return '<span class="missing">n/a</span>'
        if isinstance(value, bool):
            css = f"flag {'yes' if value else 'no'}"
        elif isinstance(value, int | float):
            css = "num"
        else:
            css = "val"
        path = self._path(key)
        marker = "" if path is None else f' data-key="{esc(path)}"'
        return f'<{tag} class="{css}"{marker}>{esc(fmt(value))}</{tag}>'

    def name(self, *key: str | int, tag: str = "span") -> str:
        """The last part of ``key`` (a dict key of the summary) as a label, marked."""
        path = self._path(key)
        marker = "" if path is None else f' data-name="{esc(path)}"'
        return f'<{tag} class="name"{marker}>{esc(str(key[-1]))}</{tag}>'

    def cell(self, *key: str | int) -> str:
        """Any value: scalars marked, lists comma-separated, dicts as ``key: value`` lines."""
        value = self.get(*key)
        if isinstance(value, list):
            return ", ".join(self.cell(*key, i) for i in range(len(value))) or "none"
        if isinstance(value, dict):
            lines = [f"{self.name(*key, k)}: {self.cell(*key, k)}" for k in value]
            return "<br>".join(lines) or "none"
        return self.v(*key)

    def entries(self, *key: str | int) -> list[list[str]]:
        """A table row [label, value] per entry of the dict at ``key``, both marked."""
        return [[self.name(*key, k), self.v(*key, k)] for k, _ in self.items(*key)]

    def thumb_base(self, *key: str | int) -> str:
        """The thumb base at ``key`` (entries :data:`BASE_KEYS`) as a position and an angle."""
        x, y, z, theta = (self.v(*key, k) for k in BASE_KEYS)
        return f"({x}, {y}, {z}) mm, θ<sub>z</sub> {theta} deg"

    def record_table(self, key: Key, columns: Sequence[Column]) -> str:
        """A table with a row per record (a dict) of the list at ``key``, a cell per column."""
        rows = []
        for i in range(self.length(*key)):
            record = (*key, i)
            rows.append([self._record_cell(record, field) for _, field in columns])
        return table([header for header, _ in columns], rows)

    def _record_cell(self, record: Key, field: str | Callable[[Page, Key], str]) -> str:
        if isinstance(field, str):
            return self.v(*record, *field.split("."))
        return field(self, record)

    def figure(self, caption: str, *key: str | int) -> str:
        """The image the summary names at ``key``, linked, or a note when it has no file."""
        src = self.images.get(tuple(key))
        if src is None:
            where = self.v(*key, tag="code")
            return f'<p class="note missing">image not available: {where}</p>'
        return (
            f'<figure><a href="{esc(src)}"><img src="{esc(src)}" alt="{esc(plain_text(caption))}">'
            f"</a><figcaption>{caption}</figcaption></figure>"
        )

    def gallery(self, *key: str | int) -> str:
        """A row of figures, one per entry of the dict of images at ``key``, captioned by it."""
        figures = [self.figure(self.name(*key, n), *key, n) for n, _ in self.items(*key)]
        return f'<div class="figures">{"".join(figures)}</div>'

    def stage(self, key: str, what: str) -> str | None:
        """A note when the stage ``key`` did not run or failed, else ``None``."""
        value = self.get(key)
        if value is MISSING or value is None:
            return note("notrun", f"Not run: {what} was skipped in this run.")
        if isinstance(value, dict) and "error" in value:
            return note("failed", f"Failed: {what} raised {self.v(key, 'error')}.")
        return None

    def list_stage(self, key: str, what: str) -> str | None:
        """As :meth:`stage`, for a stage whose result is a list: a note too when it is empty."""
        if (stage_note := self.stage(key, what)) is not None:
            return stage_note
        if not isinstance(self.get(key), list) or not self.get(key):
            return note("notrun", f"Not run: no {key} were checked.")
        return None
