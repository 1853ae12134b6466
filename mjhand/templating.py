"""The templates mjhand fills, read through :mod:`mjhand.data` (kind ``templates``): the design
report's page (HTML, ``report/*.html``) and the model card (Markdown, ``model_card.md``).

Why templates: the markup lives in files that read as the page does, and the Python beside them
only reads the figures (:mod:`mjhand.report.page`, :func:`mjhand.build.model_card`).

Both environments fail on a name the context does not hold (``StrictUndefined``), keep a
template's last newline, and drop the newline after a block tag and the indentation before one
(``trim_blocks``, ``lstrip_blocks``). A line that ends in a backslash continues on the next,
whose indentation is dropped: a table written on many lines is one line of output.

- HTML (:func:`html_template`) is escaped by the engine: any value that is not markup already
  (:class:`markupsafe.Markup`, as the report's marked values are) is escaped as
  :func:`html.escape` escapes, quotes included (``&quot;``, ``&#x27;``; markupsafe would write
  ``&#34;``, ``&#39;``), so that a value reads the same whichever way it reaches the page.
- Markdown (:func:`markdown_template`) is not escaped by the engine: text from a file people
  share goes in through the filter ``text`` (:func:`mjhand.escape.markdown_text`); ``num``
  formats a number as a format spec says (``{{ x|num(".1f") }}``).
"""

from __future__ import annotations

import functools
import html
import re
from collections.abc import Callable
from typing import Any

import jinja2
import jinja2.ext
from markupsafe import Markup

from mjhand import data as shipped
from mjhand.escape import markdown_text

_CONTINUED = re.compile(r"\\\n[ \t]*")


class _LineContinuation(jinja2.ext.Extension):
    """A backslash at the end of a template line joins it to the next, indentation dropped."""

    def preprocess(self, source: str, name: str | None, filename: str | None = None) -> str:
        return _CONTINUED.sub("", source)


def _source(name: str) -> tuple[str, str, Callable[[], bool]] | None:
    path = shipped.path("templates", name)
    if not path.is_file():
        return None
    return shipped.read("templates", name), str(path), lambda: True


@jinja2.pass_eval_context
def _escape(eval_ctx: jinja2.nodes.EvalContext, value: Any) -> Any:
    """A value as the page shows it: escaped by :func:`html.escape` unless it is markup."""
    if eval_ctx.autoescape and not hasattr(value, "__html__"):
        return Markup(html.escape(str(value), quote=True))
    return value


def _environment(autoescape: bool, **options: Any) -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.FunctionLoader(_source),
        autoescape=autoescape,
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        extensions=[_LineContinuation],
        **options,
    )


@functools.cache
def _html() -> jinja2.Environment:
    return _environment(True, finalize=_escape)


@functools.cache
def _markdown() -> jinja2.Environment:
    env = _environment(False)
    env.filters["text"] = markdown_text
    env.filters["num"] = format
    return env


def html_template(name: str) -> jinja2.Template:
    """The HTML template ``name`` (``report/page.html``), autoescaped."""
    return _html().get_template(name)


def markdown_template(name: str) -> jinja2.Template:
    """The Markdown template ``name`` (``model_card.md``), not escaped but through ``text``."""
    return _markdown().get_template(name)
