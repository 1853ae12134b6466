"""The grasp protocol on a described hand, through its own position actuators
(:mod:`mjhand.grasp.described`): the child hand's description (no extra needed), Adroit
(skipped without the ``robots`` extra), and the one-line refusal of a hand without them."""

import pytest

from mjhand.grasp import GraspError, check_grasp
from mjhand.grasp.described import position_actuators
from mjhand.hand import PreparedHand, prepared


def test_a_described_hand_runs_the_protocol_through_its_actuators():
    """The child hand as a described hand: the phone placed and pressed from its geometry,
    through its seven position actuators (the coupled joints follow), held by the thumb and
    the index as the scenario requires."""
    result = check_grasp(prepared("child_hand"), "phone", torque_margin=False)
    assert result.held and result.passed, result.failure
    assert result.per_chain_contacts["thumb"] >= 1 and result.per_chain_contacts["index"] >= 1
    assert result.duration_s > 9.0


def test_adroit_runs_the_can_through_the_protocol(adroit):
    """Adroit's 24 position actuators close it on the can: held through lift, hold and
    shake, with contacts per chain and a force closure (the little finger misses the can)."""
    result = check_grasp(adroit, "can", torque_margin=False)
    assert result.held, result.failure
    assert result.quality is not None and result.quality.force_closure
    assert result.per_chain_contacts["index"] >= 1 and result.per_chain_contacts["thumb"] >= 1


def test_a_hand_without_position_actuators_is_refused_in_one_line():
    """Its actuators removed, a hand is refused before any scene is built: one line naming
    the joint and what it has instead."""
    hand = prepared("child_hand")
    spec = hand.spec.copy()
    for actuator in list(spec.actuators):
        spec.delete(actuator)
    bare = PreparedHand(hand.description, spec.compile(), hand.renamed, spec)
    with pytest.raises(GraspError) as caught:
        position_actuators(bare)
    message = str(caught.value)
    assert "\n" not in message
    assert "joint 'index_mcp' has no position actuator (its actuators: none)" in message
    with pytest.raises(GraspError):
        check_grasp(bare, "can", torque_margin=False)
