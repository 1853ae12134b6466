"""The report's values as text: the one formatter, HTML escaping and its inverse.

None of these reads the summary (:class:`mjhand.report.page.Page` does); the markup around the
values is in the templates (``report/*.html``, :mod:`mjhand.templating`).
"""

from __future__ import annotations

import html
import math
import re
from typing import Any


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


def esc(text: str) -> str:
    """``text`` escaped for HTML, quotes included (safe in an attribute)."""
    return html.escape(text, quote=True)


def plain_text(markup: str) -> str:
    """The text of ``markup``: its tags dropped, its entities decoded."""
    return html.unescape(re.sub(r"<[^>]+>", "", markup))
