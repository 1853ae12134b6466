"""``mjhand compare``: the side-by-side table states each hand's figures."""

import pytest

from mjhand.hand.compare import HandFigures, markdown
from mjhand.metrics.opposability import thumb_opposability
from mjhand.model.geometry import hand_geometry


@pytest.fixture(scope="module")
def analytic_toi(spec):
    return thumb_opposability(hand_geometry(spec))


def test_compare_table_states_each_hands_figures(default_kapandji, analytic_toi):
    """The Markdown table has one column per hand and the figures of the JSON."""
    by_spec = default_kapandji
    toi = analytic_toi.as_dict()
    sizes = {"length_mm": 127.5, "breadth_mm": 63.2}
    a = HandFigures("a", by_spec.as_dict(), toi, sizes, {"kapandji": 1.0, "toi": 2.0})
    b = HandFigures("b", by_spec.as_dict(), {**toi, "toi": 0.5}, sizes, {"kapandji": 1, "toi": 2})
    table = markdown([a, b])
    assert table.splitlines()[0] == "| | a | b |"
    assert f"| 16-target Kapandji test | {by_spec.reached}/16 | {by_spec.reached}/16 |" in table
    assert f"| TOI | {toi['toi']:.4f} | 0.5000 |" in table
    assert "| hand length [mm] | 127.5 | 127.5 |" in table
    assert a.as_dict()["targets"]["index_mcp"]["reached"] == by_spec.targets[0].reached
