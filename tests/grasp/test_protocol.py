"""One run of the grasp protocol: negative controls, and the same inputs give the same JSON."""

import copy
import json
from dataclasses import replace

import mujoco
import pytest

from mjhand.grasp import quality
from mjhand.grasp.power import resolve_power
from mjhand.grasp.protocol import simulate
from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


def test_a_thumb_left_flat_is_seen(hand):
    """The thumb report is not a constant: with the thumb left flat beside the palm (its
    targets 0 on the approach and the close), the can gets no force from it and the
    fingers alone push it away."""
    s = resolve_power(load_scenario("can"), hand)
    thumb = ("thumb_abd", "thumb_flex", "thumb_curl")
    preshape = {a: (0.0 if a in thumb else v) for a, v in s.preshape.items()}
    close = {a: (0.0 if a in thumb else v) for a, v in s.close.items()}
    r = simulate(build_scene(hand, replace(s, preshape=preshape, close=close)))
    assert not r.passed, "the fingers alone push the can away"
    assert r.per_chain_force_n["thumb"] < 0.15 * max(r.normal_force_n, 1e-9)
    assert not any(
        c["thumb_contact_side"] == "palmar" and c["normal_force_n"] > 0.5 for c in r.thumb_contacts
    )


@pytest.mark.parametrize("name", ["can", "phone"])
def test_slips_with_five_percent_of_the_force(hand, name):
    r = simulate(build_scene(hand, load_scenario(name)), force_scale=0.05)
    assert not r.passed and r.failure
    assert r.max_slip_mm >= 5.0 or r.max_slip_deg >= 5.0 or "touched" in r.failure


def test_same_inputs_same_json(can_scene):
    a = simulate(can_scene).as_dict()
    b = simulate(can_scene).as_dict()
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


def test_the_ball_touched_by_the_index_alone(hand):
    """Negative control: the tennis ball with the thumb left flat and only the index closing
    fails, the failure naming the thumb, and the index's contacts alone have no force
    closure (epsilon and volume 0). The index presses the ball onto the palm: those soft
    contacts have a closure several times smaller than the whole grasp's (epsilon 0.051
    against 0.39 on the child hand) and the ball turns out of them in the hold. Mutation
    checked: ``chain_failure`` skipping the required chains leaves a failure that names
    only the slip."""
    s = resolve_power(load_scenario("tennis_ball"), hand)
    close = {a: (s.close["index"] if a == "index" else 0.0) for a in s.close}
    preshape = {a: 0.0 for a in s.preshape}
    scene = build_scene(hand, replace(s, preshape=preshape, close=close))
    lift: list[mujoco.MjData] = []

    def at_lift(data, phase):
        if phase == "lift" and not lift:
            lift.append(copy.copy(data))

    r = simulate(scene, on_frame=at_lift, fps=50.0, with_quality=True)
    assert not r.passed and "the thumb does not touch the object" in r.failure
    assert r.per_chain_contacts["index"] >= 1 and r.per_chain_contacts["palm"] >= 1
    whole = simulate(build_scene(hand, s), with_quality=True)
    assert whole.passed and 0 < r.quality.epsilon_l1 < whole.quality.epsilon_l1 / 4
    index = [g for g, chain in scene.chain_of_geom.items() if chain == "index"]
    alone = quality.from_mujoco(scene.model, lift[0], scene.object_body, touching=index)
    assert alone.contacts >= 1, "the index touches the ball"
    assert alone.epsilon_l1 == 0 and alone.volume == 0


def test_a_grasp_held_by_a_forbidden_chain_fails(hand):
    """The pinch held all the same, but with the index forbidden (as a palm is in a precision
    grasp) the check fails, naming it, and still says it held. Mutation checked: ``passed``
    taken from the protocol alone (``held``) passes it."""
    s = load_scenario("table_tennis_ball")
    r = simulate(build_scene(hand, replace(s, required=("thumb",), forbidden=("index",))))
    assert r.held and not r.passed
    assert r.failure.startswith("the index touches the object")
