"""Link lengths and widths: the Buchholz fractions, the child table, override tables."""

import pytest

from mjhand.errors import MjhandError
from mjhand.placement.links import finger_links
from mjhand.placement.place import place_fingers
from mjhand.spec import default_spec

CHILD_LENGTH = 127.5
CHILD_BREADTH = 63.2


def test_link_overrides_win(tmp_path):
    links = finger_links(150.0, 70.0, {"index": {"length_mm": {"distal": 20.0}}})
    lengths, widths, source = links["index"]
    assert widths.proximal == pytest.approx(15.0 * 70.0 / CHILD_BREADTH, abs=1e-3)
    assert lengths.distal == 20.0 and lengths.middle == pytest.approx(0.143 * 150.0)
    assert "override" in source and "Buchholz fractions" in source
    assert links["middle"][2] == "child table scaled + Buchholz fractions"
    path = tmp_path / "links.toml"
    path.write_text("[little]\nwidth_mm = { proximal = 12.5 }\n")
    child_links = finger_links(CHILD_LENGTH, CHILD_BREADTH, path)
    assert child_links["little"][1].proximal == 12.5
    assert child_links["little"][0] == default_spec().finger("little").length_mm


@pytest.mark.parametrize(
    ("links", "match"),
    [
        ({"thumb": {}}, r"^links <table>: thumb: unknown key; accepted: index, middle"),
        (
            {"index": {"length_mm": {"distal": -1}}},
            r"^links <table>: index\.length_mm\.distal = -1\.0: out of range",
        ),
        ({"index": {"length": {}}}, r"^links <table>: index\.length: unknown key"),
        (
            {"ring": {"length_mm": {"distal": 5.0}}},
            r"^links <table>: ring\.length_mm\.distal = 5\.0: shorter than",
        ),
        ("/nonexistent/links.toml", r"^links /nonexistent/links\.toml: no such file$"),
    ],
)
def test_bad_link_overrides_raise_one_line(links, match):
    with pytest.raises(MjhandError, match=match) as info:
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, links=links)
    assert "\n" not in str(info.value)
