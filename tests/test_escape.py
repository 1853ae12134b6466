"""Names and descriptions from shared files are text, not markup: escaped in the model card
and compare.md (Markdown, :func:`mjhand.escape.markdown_text`) and in the report (HTML)."""

import copy
import dataclasses

from mjhand.escape import markdown_text
from tests.report.pages import base_summary, summary  # noqa: F401

HOSTILE = '<script>alert("x")</script> *bold* [link](http://evil) `code` | cell _em_'


def test_markdown_text_is_literal():
    text = markdown_text(HOSTILE + "\n# heading")
    assert "<" not in text and ">" not in text and "\n" not in text
    for mark in ("*", "[", "]", "`", "|", "_"):
        assert all(text[i - 1] == "\\" for i, c in enumerate(text) if c == mark), mark
    assert markdown_text("child_hand") == "child_hand"
    assert markdown_text("- item") == "\\- item" and markdown_text("1. item") == "\\1. item"
    assert markdown_text("# title") == "\\# title"
    assert (
        markdown_text("Cerruti et al. (ICRA 2015), 12 # 3") == "Cerruti et al. (ICRA 2015), 12 # 3"
    )


def test_the_model_card_escapes_the_specs_name_and_description(spec):
    """Mutation checked: the card without markdown_text carries the script tag."""
    from mjhand.build import model_card, summarize
    from mjhand.model import build_model

    hostile = dataclasses.replace(spec, name="h<b>and*", description=HOSTILE)
    hand = build_model(hostile)
    card = model_card(hand, hand.compile(), summarize(hand))
    assert "<script>" not in card and "<b>" not in card
    assert "&lt;script&gt;" in card and "\\*bold\\*" in card and "\\[link\\]" in card
    assert card.startswith("# h&lt;b&gt;and\\*\n")


def test_compare_md_escapes_the_hands_name(default_kapandji):
    from mjhand.hand.compare import HandFigures, markdown

    toi = {"toi": 0.2, "rsd_percent": 10.0, "thumb_length_mm": 70.0}
    toi["per_finger_mm3"] = {f: 1.0 for f in ("index", "middle", "ring", "little")}
    sizes = {"length_mm": 1.0, "breadth_mm": 1.0}
    seconds = {"kapandji": 1.0, "toi": 1.0}
    figures = HandFigures(
        "<img src=x onerror=alert(1)>|x", default_kapandji.as_dict(), toi, sizes, seconds
    )
    head = markdown([figures]).splitlines()[0]
    assert head == "| | &lt;img src=x onerror=alert(1)&gt;\\|x |"


def test_the_report_escapes_every_name(summary, tmp_path):  # noqa: F811
    """The spec's, the hand's, a gesture's and a scenario's name, and an error's text."""
    from mjhand import report

    hostile = copy.deepcopy(summary)
    hostile["spec"] = HOSTILE
    hostile["hand"]["name"] = HOSTILE
    hostile["gestures"][0]["name"] = HOSTILE
    hostile["grasps"][0]["object"] = HOSTILE
    hostile["grasps"][1]["failure"] = HOSTILE
    page = report.write_report(hostile, tmp_path).read_text()
    assert "<script>" not in page
    assert page.count("&lt;script&gt;") >= 5


def test_the_engine_escapes_what_the_page_does_not_mark(summary, tmp_path, monkeypatch):  # noqa: F811
    """A column named by a summary key the page has no words for, and the message of a section
    that could not be rendered, reach the template as text: the engine escapes them, as
    html.escape does (``&quot;``, not markupsafe's ``&#34;``). Mutation checked:
    ``autoescape=False`` for mjhand.templating's HTML environment fails here."""
    import html

    from mjhand import report
    from mjhand.report import document

    hostile = copy.deepcopy(summary)
    hostile["search"]["top"][0][HOSTILE] = 1

    def broken(_page):
        raise ValueError(HOSTILE)

    monkeypatch.setitem(document._CONTEXTS, "gestures", broken)
    page = report.write_report(hostile, tmp_path).read_text()
    assert "<script>" not in page and "&#34;" not in page
    assert f"<th>{html.escape(HOSTILE)}</th>" in page
    assert f"could not be rendered: ValueError: {html.escape(HOSTILE)}</p>" in page
