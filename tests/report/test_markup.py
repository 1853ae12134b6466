"""The one formatter of the report's values (mjhand.report.markup.fmt)."""

import pytest

from mjhand.report.markup import fmt


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (None, "n/a"),
        (True, "yes"),
        (False, "no"),
        (7, "7"),
        (45.0, "45"),
        (59.3, "59.3"),
        (-7.27, "-7.27"),
        (0.228162, "0.2282"),
        (21792.0, "21792"),
        (9999.7, "10000"),
        (-0.0, "0"),
        (0.0004, "4.00e-04"),
        (float("inf"), "inf"),
        ("ok", "ok"),
    ],
)
def test_fmt(value, text):
    assert fmt(value) == text
