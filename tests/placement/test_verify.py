"""The placed hand checked on the built model: a hand that does not build says why."""

import pytest

from mjhand.errors import PlacementError
from mjhand.placement.verify import verify_task


def test_a_placed_hand_that_does_not_build_is_one_line_saying_why(spec, crowded_spec):
    """``verify_task`` turns build_model's HomePoseError into a PlacementError naming the cause:
    fingers too close at rest (the pair and its distance), or a thumb with no home pose.

    Mutation checked: ``except RuntimeError`` around ``build_model`` (as it was) lets the
    ModelError through and fails this test.
    """
    with pytest.raises(PlacementError) as info:
        verify_task(crowded_spec, {}, 5.0, 1.0)
    message = str(info.value)
    assert "\n" not in message and message.startswith("place: the placed hand child_hand")
    assert "index_proximal_collision and middle_proximal_collision are -0.834 mm apart" in message
    # The README's base whose thumb blocks the fist: no home pose.
    with pytest.raises(PlacementError, match="its thumb finds no home pose 1 mm"):
        verify_task(spec.with_thumb_base(20, 8, -12, 40), {}, 5.0, 1.0)
