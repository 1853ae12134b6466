"""What finger placement accepts: bad sizes raise one line."""

import pytest

from mjhand.errors import MjhandError
from mjhand.placement.place import place_fingers


@pytest.mark.parametrize(
    ("length", "breadth", "field"),
    [
        (5.0, 50.0, "length_mm"),
        (5000.0, 50.0, "length_mm"),
        (0.0, 50.0, "length_mm"),
        (-120.0, 60.0, "length_mm"),
        (float("nan"), 60.0, "length_mm"),
        (float("inf"), 60.0, "length_mm"),
        ("120", 60.0, "length_mm"),
        (True, 60.0, "length_mm"),
        (127.5, 0.0, "breadth_mm"),
        (127.5, -3.0, "breadth_mm"),
        (127.5, 5000.0, "breadth_mm"),
        (127.5, float("nan"), "breadth_mm"),
        (200.0, 25.0, "breadth_mm / length_mm"),
        (100.0, 60.0, "breadth_mm / length_mm"),
    ],
)
def test_bad_sizes_raise_one_line(length, breadth, field):
    with pytest.raises(MjhandError) as info:
        place_fingers(length, breadth)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"place: {field} = ")
    assert "accepted: " in message
