"""Writing the report (mjhand.report.publish): replaced whole, never half written."""

import json
from pathlib import Path

import pytest

from mjhand import report
from mjhand.report import publish

# The fixtures base_summary and summary, found by pytest here (hence F401, and F811 where a
# test takes one).
from tests.report.pages import base_summary, check_page, summary  # noqa: F401


def _leftovers(out: Path) -> list[str]:
    return sorted(p.name for p in out.iterdir() if p.name.startswith("."))


def test_writing_again_replaces_the_report_and_leaves_no_temporary_files(summary, tmp_path):  # noqa: F811
    report.write_report(summary, tmp_path)
    stale = tmp_path / "report" / "images" / "stale.png"
    stale.write_bytes(b"old")
    summary["hand"]["name"] = "second_hand"
    index = report.write_report(summary, tmp_path)
    assert not stale.exists()
    assert 'data-key="hand.name">second_hand<' in index.read_text()
    assert json.loads((tmp_path / "summary.json").read_text())["hand"]["name"] == "second_hand"
    assert _leftovers(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["renders", "report", "summary.json"]
    check_page(index)


def test_an_interrupted_write_keeps_the_old_report(summary, tmp_path, monkeypatch):  # noqa: F811
    index = report.write_report(summary, tmp_path)
    before = index.read_text()
    saved = (tmp_path / "summary.json").read_text()

    def interrupted(*_):
        raise KeyboardInterrupt

    monkeypatch.setattr(publish, "render_html", interrupted)
    summary["hand"]["name"] = "never_written"
    with pytest.raises(KeyboardInterrupt):
        report.write_report(summary, tmp_path)
    assert index.read_text() == before
    assert (tmp_path / "summary.json").read_text() == saved
    assert _leftovers(tmp_path) == []
