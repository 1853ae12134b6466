"""Reading the summary and marking up its values: :class:`Page`, which every section's context
uses; the markup around the values is in the section's template (:mod:`mjhand.report.document`).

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
is ``{"error": "<message>"}``; either renders as a note in its section (:meth:`Page.stage`,
the macro ``stage`` of ``report/macros.html``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from markupsafe import Markup

from mjhand.report.markup import esc, fmt, plain_text

Key = tuple[str | int, ...]
"""A place in the summary: dict keys and list indices, outermost first."""

MISSING = object()
"""What :meth:`Page.get` returns for a key the summary does not hold."""

BASE_KEYS = ("x_mm", "y_mm", "z_mm", "theta_deg")
"""The entries of a thumb base in the summary: its position [mm] and its angle about z."""

Cell = Markup | list["Cell"] | dict[Markup, "Cell"]
"""Any value of the summary as :meth:`Page.cell` marks it: a marked scalar, or a list or dict
(keyed by marked names) of cells; the macro ``cell`` writes it."""


def is_number(value: Any) -> bool:
    """Whether a summary value is a number (an int or a float, not a bool)."""
    return isinstance(value, int | float) and not isinstance(value, bool)


def close(a: Any, b: Any, tolerance: float) -> bool | None:
    """Whether ``a`` is within ``tolerance`` of ``b``; ``None`` unless both are numbers."""
    return abs(a - b) <= tolerance if is_number(a) and is_number(b) else None


@dataclass(frozen=True)
class StageNote:
    """Why a stage's section shows a note instead of its figures (the macro ``stage``).

    ``kind``: ``notrun`` (skipped), ``failed`` (``error``: its marked message) or ``empty``
    (a list stage that checked nothing; ``key``: the stage's summary key).
    """

    kind: str
    key: str
    error: Markup | None = None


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

    def v(self, *key: str | int, tag: str = "span") -> Markup:
        """The value at ``key``, formatted and marked with its path."""
        value = self.get(*key)
        if value is MISSING:
            return Markup('<span class="missing">n/a</span>')
        if isinstance(value, bool):
            css = f"flag {'yes' if value else 'no'}"
        elif isinstance(value, int | float):
            css = "num"
        else:
            css = "val"
        path = self._path(key)
        marker = "" if path is None else f' data-key="{esc(path)}"'
        return Markup(f'<{tag} class="{css}"{marker}>{esc(fmt(value))}</{tag}>')

    def name(self, *key: str | int, tag: str = "span") -> Markup:
        """The last part of ``key`` (a dict key of the summary) as a label, marked."""
        path = self._path(key)
        marker = "" if path is None else f' data-name="{esc(path)}"'
        return Markup(f'<{tag} class="name"{marker}>{esc(str(key[-1]))}</{tag}>')

    def values(self, key: Key, paths: Mapping[str, str]) -> dict[str, Markup]:
        """Context name -> the value at ``key`` + its dotted path in ``paths``, marked."""
        return {name: self.v(*key, *path.split(".")) for name, path in paths.items()}

    def cell(self, *key: str | int) -> Cell:
        """Any value: scalars marked, lists and dicts (by their marked keys) of cells."""
        value = self.get(*key)
        if isinstance(value, list):
            return [self.cell(*key, i) for i in range(len(value))]
        if isinstance(value, dict):
            return {self.name(*key, k): self.cell(*key, k) for k in value}
        return self.v(*key)

    def entries(self, *key: str | int) -> list[list[Markup]]:
        """A table row [label, value] per entry of the dict at ``key``, both marked."""
        return [[self.name(*key, k), self.v(*key, k)] for k, _ in self.items(*key)]

    def thumb_base(self, *key: str | int) -> tuple[Markup, ...]:
        """The thumb base at ``key`` (entries :data:`BASE_KEYS`), marked (macro ``thumb_base``)."""
        return tuple(self.v(*key, k) for k in BASE_KEYS)

    def figure(self, *key: str | int) -> dict[str, Any]:
        """The image the summary names at ``key`` (macro ``figure``): ``src``, the copy's
        path, ``None`` when it has no file; ``where``, the summary's path, marked."""
        return {"src": self.images.get(tuple(key)), "where": self.v(*key, tag="code")}

    def named_figure(self, *key: str | int) -> dict[str, Any]:
        """As :meth:`figure`, captioned by the marked name of its entry."""
        caption = self.name(*key)
        return {**self.figure(*key), "caption": caption, "alt": plain_text(caption)}

    def gallery(self, *key: str | int) -> list[dict[str, Any]]:
        """A figure per entry of the dict of images at ``key``, captioned by it."""
        return [self.named_figure(*key, n) for n, _ in self.items(*key)]

    def stage(self, key: str) -> StageNote | None:
        """Why the stage ``key`` shows a note: it did not run or it failed; else ``None``."""
        value = self.get(key)
        if value is MISSING or value is None:
            return StageNote("notrun", key)
        if isinstance(value, dict) and "error" in value:
            return StageNote("failed", key, self.v(key, "error"))
        return None

    def list_stage(self, key: str) -> StageNote | None:
        """As :meth:`stage`, for a stage whose result is a list: a note too when it is empty."""
        if (stage_note := self.stage(key)) is not None:
            return stage_note
        if not isinstance(self.get(key), list) or not self.get(key):
            return StageNote("empty", key)
        return None
