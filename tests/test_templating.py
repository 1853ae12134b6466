"""The templates' engine (mjhand.templating): HTML escaped as html.escape escapes, markup
kept; a name the context lacks is an error; a line ending in a backslash continues."""

import html

import jinja2
import pytest
from markupsafe import Markup

from mjhand import templating

HOSTILE = '<script>alert("x")</script> & it\'s'


def test_html_is_escaped_once_with_the_entities_of_html_escape():
    """Plain text is escaped, quotes as ``&quot;`` and ``&#x27;`` (markupsafe's own ``&#34;``
    and ``&#39;`` would change the page's bytes); markup is kept as it is.

    Mutations checked: ``autoescape=False`` for the HTML environment, and the environment
    without its ``finalize`` (markupsafe's entities), each fail here."""
    table = templating.html_template("report/macros.html").module.table
    out = table([HOSTILE], [[Markup("<b>kept</b>"), HOSTILE]], "c")
    escaped = html.escape(HOSTILE, quote=True)
    assert out == (
        f'<table class="c"><thead><tr><th>{escaped}</th></tr></thead>'
        f"<tbody><tr><td><b>kept</b></td><td>{escaped}</td></tr></tbody></table>"
    )


def test_a_name_the_context_lacks_is_an_error():
    with pytest.raises(jinja2.UndefinedError, match="stage"):
        templating.html_template("report/hand.html").render()


def test_markdown_is_not_escaped_but_through_its_filter():
    env = templating.markdown_template("model_card.md").environment
    out = env.from_string("{{ x }} | {{ x|text }} | {{ y|num('.1f') }} \\\n    end").render(
        x="<a*b*>", y=2.25
    )
    assert out == "<a*b*> | &lt;a\\*b\\*&gt; | 2.2 end"
