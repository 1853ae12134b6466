"""The pinch solved per hand: the object between two pads, wherever the thumb sits."""

import mujoco
import numpy as np
import pytest

from mjhand.errors import MjhandError
from mjhand.grasp.errors import PinchError
from mjhand.grasp.pinch.clearance import MIN_CLEARANCE
from mjhand.grasp.pinch.precision import solve_pinch
from mjhand.grasp.protocol import simulate
from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene
from mjhand.model import build_model
from mjhand.model.kinematics import expand_actuated
from mjhand.names import ACTUATOR_NAMES

BEST_BASE = (15.0, -1.0, -12.0, 55.0)
"""The thumb-base search's best on the child hand (README): not the base the pinch
scenario was first written for."""


SECOND_BASE = (15.0, 1.0, -12.0, 50.0)
"""The search's second best."""


NEAR_BASE = (5.0, 0.0, -5.0, 45.0)
"""A base 7 mm nearer the wrist than the paper's: where the paper's tripod misses."""


@pytest.fixture(scope="module")
def hands(spec):
    return {
        "paper": build_model(spec),
        "best": build_model(spec.with_thumb_base(*BEST_BASE)),
        "second": build_model(spec.with_thumb_base(*SECOND_BASE)),
        "near": build_model(spec.with_thumb_base(*NEAR_BASE)),
    }


@pytest.fixture(scope="module")
def scenes(hands):
    return {
        k: build_scene(h, load_scenario("table_tennis_ball"))
        for k, h in hands.items()
        if k in ("paper", "best")
    }


def _distances(scene) -> dict[str, float]:
    """MuJoCo's distance from the ball to each hand collision geom, the hand at the solved
    pinch and the wrist at the grasp pose [m]."""
    m = scene.model
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    wrist = m.jnt_qposadr[m.joint("hand/wrist/").id]
    d.qpos[wrist : wrist + 3] = scene.p_world_grasp
    u = {**scene.scenario.close, **scene.pinch.targets}
    q = expand_actuated(scene.hand.geometry, [u[a] for a in ACTUATOR_NAMES])[0]
    for name, value in zip(scene.hand.geometry.joint_names, q, strict=True):
        d.qpos[m.jnt_qposadr[m.joint("hand/" + name).id]] = value
    mujoco.mj_kinematics(m, d)
    ball = m.geom("object/collision").id
    return {
        m.geom(g).name: mujoco.mj_geomDistance(m, d, ball, g, 0.05, None)
        for g in scene.chain_of_geom
    }


@pytest.mark.parametrize("base", ["paper", "best"])
def test_the_ball_rests_on_both_pads_clear_of_the_rest(scenes, base):
    """At the solved pinch, MuJoCo's own distances: the ball touches the thumb's distal and
    the index's distal capsules (0 within 10 um), does not overlap the two chains' other
    links, and stands at least MIN_CLEARANCE from every geom of the other fingers and the
    palm, the nearest at the clearance the solver reports. Mutation checked: the thumb
    pad's normal taken as the link's palmar direction (not the end cap's radius through the
    pulp) leaves the ball 4 mm off the thumb."""
    scene = scenes[base]
    dist = _distances(scene)
    pads = {"hand/thumb_distal_collision", "hand/index_distal_collision"}
    for name in pads:
        assert abs(dist[name]) < 1e-5, (name, dist[name])
    own = [v for k, v in dist.items() if k.startswith(("hand/thumb_", "hand/index_"))]
    assert min(own) > -1e-5
    others = min(v for k, v in dist.items() if not k.startswith(("hand/thumb_", "hand/index_")))
    assert others >= MIN_CLEARANCE - 1e-6
    assert others == pytest.approx(scene.pinch.clearance, abs=1e-6)
    assert scene.pinch.opposition_deg > 120.0


def test_the_pinch_follows_the_thumb_base(hands, scenes):
    """The pinch solved for the paper's base, replayed at the search's second-best base,
    drops the ball when the fixture lets go (the thumb misses it: how a pose written for one
    base failed ``mjhand design`` at another); solved for that base, it holds on the thumb
    and the index. Mutation checked: ``resolve_pinch`` keeping its first answer for every
    hand fails it."""
    paper, best = scenes["paper"].pinch, scenes["best"].pinch
    gap = max(abs(np.degrees(paper.targets[a] - best.targets[a])) for a in paper.targets)
    assert gap > 5.0
    wrong = simulate(build_scene(hands["second"], scenes["paper"].scenario))
    assert not wrong.passed and "the thumb does not touch the object" in wrong.failure
    right = simulate(build_scene(hands["second"], load_scenario("table_tennis_ball")))
    assert right.passed, right.failure
    assert right.per_chain_force_n["thumb"] > 0.05 and right.per_chain_force_n["index"] > 0.05


def test_no_pinch_for_an_object_wider_than_the_span(hands):
    """A 150 mm ball cannot be pinched between the thumb and the index pads: one line."""
    with pytest.raises(PinchError, match=r"no pose brings the pads 150\.0 mm apart") as info:
        solve_pinch(hands["paper"].geometry, ("thumb_pulp", "index_tip_target"), 0.150, {})
    assert isinstance(info.value, MjhandError) and "\n" not in str(info.value)


# --------------------------------------------------------------------------------------
# The tripod: a pen on the thumb's pulp and the index's and middle's fingertip pads.

PEN_PADS = {
    "hand/thumb_distal_collision",
    "hand/index_distal_collision",
    "hand/middle_distal_collision",
}


@pytest.fixture(scope="module")
def pens(hands):
    return {k: build_scene(hands[k], load_scenario("pen")) for k in ("paper", "best", "near")}


@pytest.mark.parametrize("base", ["paper", "best"])
def test_the_pen_rests_on_the_three_pads_clear_of_the_rest(pens, base):
    """At the solved tripod, MuJoCo's own distances from the pen's cylinder: tangent to the
    thumb's, the index's and the middle's distal capsules (0 within 10 um), not into the
    three chains' other links, at least MIN_CLEARANCE from the other fingers and the palm,
    the nearest at the clearance the solver reports (which takes the pen as the capsule
    round it: within its radius' rim). The axis is the pen's z, and the thumb's point lies
    between the two fingertips. Mutation checked: the axis left through the pad points
    (``_tangent_line`` returning the line it is given) leaves the pen 33 um into the
    middle's capsule at the paper's base."""
    scene = pens[base]
    dist = _distances(scene)
    for name in PEN_PADS:
        assert abs(dist[name]) < 1e-5, (name, dist[name])
    chains = ("hand/thumb_", "hand/index_", "hand/middle_")
    assert min(v for k, v in dist.items() if k.startswith(chains)) > -1e-5
    others = min(v for k, v in dist.items() if not k.startswith(chains))
    assert others >= MIN_CLEARANCE
    assert others == pytest.approx(scene.pinch.clearance, abs=1e-4)
    pinch = scene.pinch
    assert pinch.opposition_deg > 150.0
    np.testing.assert_allclose(scene.scenario.R_hand_object[:, 2], pinch.axis, atol=1e-12)
    # Between the fingertips: the index's tip on the +y side of the centre, the middle's on -y.
    assert pinch.axis[1] < -0.9


def test_the_tripod_follows_the_thumb_base(hands, pens):
    """The tripod solved for the paper's base, replayed at a base 7 mm nearer the wrist (its
    targets, the pen's pose), drops the pen when the fixture lets go: the thumb does not
    reach it (how the authored tripod failed at the search's best base); solved for that
    base, it holds on the thumb's pad, the index and the middle. Mutation checked:
    ``resolve_pinch`` keeping its first answer for every hand fails it."""
    paper, near = pens["paper"].pinch, pens["near"].pinch
    gap = max(abs(np.degrees(paper.targets[a] - near.targets[a])) for a in paper.targets)
    assert gap > 5.0
    wrong = simulate(build_scene(hands["near"], pens["paper"].scenario))
    assert not wrong.passed and "the thumb does not touch the object" in wrong.failure
    right = simulate(pens["near"])
    assert right.passed, right.failure
    for chain in ("thumb", "index", "middle"):
        assert right.per_chain_force_n[chain] > 0.05, (chain, right.per_chain_force_n)
    assert {c["thumb_contact_side"] for c in right.thumb_contacts} == {"palmar"}
