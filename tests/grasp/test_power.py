"""The power grasps solved on each hand from its geometry (:mod:`mjhand.grasp.power`): the
same can on two hand sizes, each held with the thumb's palmar side on it, its pose and the
closing pose following the hand."""

import numpy as np
import pytest

from mjhand.grasp import check_grasp
from mjhand.grasp.power import GAP, resolve_power
from mjhand.grasp.scenario import load_scenario
from mjhand.model import build_model
from mjhand.placement import place_fingers


@pytest.fixture(scope="module")
def narrow():
    """A 140 x 52 mm hand placed from its size (a longer, narrower hand than the child's)."""
    return build_model(place_fingers(140.0, 52.0).spec)


def test_the_can_is_solved_on_each_hand_and_held(hand, narrow):
    """The can on the child hand and on the 140 x 52 mm hand: held through lift, hold and
    shake by the four fingers and the thumb's palmar side; its centre sits where each
    hand's geometry puts it (beyond the MCPs, just clear of the palm), so it moves with the
    hand, and the thumb's closing command differs."""
    scenario = load_scenario("can")
    assert scenario.p_hand_object is None and scenario.close == {}
    solved = {}
    for name, h in (("child", hand), ("narrow", narrow)):
        result = check_grasp(h, "can", torque_margin=False)
        assert result.passed, f"{name}: {result.failure}"
        sides = {c["thumb_contact_side"] for c in result.as_dict()["thumb_contacts"]}
        assert sides == {"palmar"}, (name, sides)
        solved[name] = resolve_power(scenario, h)
        centre = solved[name].p_hand_object
        mcp_x = np.mean([f.base_mm[0] for f in h.geometry.spec.fingers]) / 1000.0
        assert centre[0] > mcp_x, (name, centre)
        # Just clear of this hand's palm: its top GAP below the palmar face (lower only when
        # the open thumb is in the way).
        top = centre[2] + 0.033
        assert top <= h.geometry.palm_face - GAP + 1e-6, (name, top, h.geometry.palm_face)
    child, other = solved["child"], solved["narrow"]
    # The narrow hand's longer palm puts the can further out.
    assert other.p_hand_object[0] - child.p_hand_object[0] > 0.005
    assert abs(other.close["thumb_abd"] - child.close["thumb_abd"]) > np.radians(5)
