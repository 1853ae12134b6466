"""Text from files people share (a spec's, a hand's or a gesture's name and description),
made safe inside the Markdown mjhand writes: the model card (the filter ``text`` of its
template, :mod:`mjhand.templating`) and ``compare.md``. The HTML report is escaped by its
template engine and :func:`mjhand.report.markup.esc`.
"""

from __future__ import annotations

import html
import re

_PUNCTUATION = re.compile(r"([\\`*\[\]|~])")
_UNDERSCORE = re.compile(r"(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])")
_BLOCK_START = re.compile(r"^([-+=#]|\d+[.)])")


def markdown_text(text: str) -> str:
    """``text`` as literal Markdown on one line: HTML (``<``, ``>``, ``&``) as entities;
    emphasis, links and images (their brackets), code, strikethrough, table cells and a
    block's start (a heading, a list) escaped. What Markdown reads as text stays as it is,
    so that ordinary text reads the same: parentheses, ``#`` inside a line, and an
    underscore inside a word (``child_hand``)."""
    text = " ".join(str(text).split())
    text = html.escape(text, quote=False)
    text = _PUNCTUATION.sub(r"\\\1", text)
    text = _UNDERSCORE.sub(r"\\_", text)
    return _BLOCK_START.sub(r"\\\1", text)
