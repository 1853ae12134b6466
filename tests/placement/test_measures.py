"""Finger placement's size measures: a spec's hand length and breadth."""

import pytest

from mjhand.placement.measures import hand_breadth_mm, hand_length_mm

CHILD_LENGTH = 127.5
CHILD_BREADTH = 63.2


def test_child_sizes_are_the_default_specs(spec):
    assert hand_length_mm(spec) == pytest.approx(CHILD_LENGTH)
    assert hand_breadth_mm(spec) == pytest.approx(CHILD_BREADTH)
