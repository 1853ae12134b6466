"""What a pose means to a person facing the palm (mjhand.gestures.meaning): each meaning
holds on the pose that shows it and fails on one that shows something else, and every
gesture of the library means what it declares at the search's best base too."""

import mujoco
import numpy as np
import pytest

from mjhand.gestures.library import load_library
from mjhand.gestures.meaning import PLANE_DEG, RADIAL_DEG, finger_verdict, thumb_verdict
from mjhand.gestures.solver import GestureSolver
from mjhand.model import build_model
from mjhand.names import FINGERS
from tests.gestures import gesture_fixtures

solver = gesture_fixtures.solver

FIST, OPEN = (90.0,) * 4, (0.0,) * 4


def _seen(solver: GestureSolver, thumb: tuple, fingers: tuple) -> dict:
    """The measures of the pose with the thumb's three DoFs and each finger's flexion [deg]."""
    m = solver.model
    q = solver.home.copy()
    for finger, angle in zip(FINGERS, fingers, strict=True):
        for joint in ("mcp", "pip", "dip"):
            q[m.joint(f"{finger}_{joint}").qposadr[0]] = np.radians(angle)
    for dof, angle in zip(("cmc_abd", "cmc_flex", "mcp"), thumb, strict=True):
        q[m.joint(f"thumb_{dof}").qposadr[0]] = np.radians(angle)
    data = mujoco.MjData(m)
    data.qpos[:] = solver.ik.couple(q)
    mujoco.mj_kinematics(m, data)
    return solver.meaning.measure(data)


def test_a_thumb_standing_out_of_the_fist_toward_the_viewer_is_not_out(solver):
    """The old European one (palmar abduction 90 deg, joints straight): the tip lies inside
    the outline, the distal link 73 deg from the palm plane. The extended thumb is out."""
    toward = _seen(solver, (90.0, 90.0, 0.0), FIST)
    assert "outside the outline" in thumb_verdict("out", toward)
    assert toward["thumb_distal_to_plane_deg"] > 60.0
    beside = _seen(solver, (0.0, 0.0, 0.0), (80.0,) * 4)
    assert thumb_verdict("out", beside) is None
    assert beside["thumb_outside_mm"] > beside["finger_width_mm"] + 10.0


def test_out_needs_the_distal_link_near_the_palm_plane():
    """Its tip well outside the outline, a thumb pointing at the viewer is still not out."""
    seen = {"thumb_outside_mm": 25.0, "finger_width_mm": 15.0}
    assert thumb_verdict("out", {**seen, "thumb_distal_to_plane_deg": PLANE_DEG - 0.1}) is None
    why = thumb_verdict("out", {**seen, "thumb_distal_to_plane_deg": PLANE_DEG + 0.1})
    assert "palm plane" in why
    narrow = {**seen, "thumb_outside_mm": 14.9, "thumb_distal_to_plane_deg": 0.0}
    assert "a finger's width" in thumb_verdict("out", narrow)


def test_an_extended_thumb_is_not_folded_and_a_folded_one_is(solver, library):
    assert "needs inside" in thumb_verdict("folded", _seen(solver, (0.0, 0.0, 0.0), OPEN))
    data = mujoco.MjData(solver.model)
    data.qpos[:] = solver.pose(library[0]["pointing"])
    mujoco.mj_kinematics(solver.model, data)
    assert thumb_verdict("folded", solver.meaning.measure(data)) is None


def test_up_needs_the_tip_beyond_the_radial_edge_and_pointing_radially(solver):
    """The folded thumb of a fist is short of the radial edge; lifted 30 deg in front of the
    palm, its tip passes the edge but the link points 65 deg from radial; extended beside the
    fist (45 deg from the fingers on this base) it is up."""
    assert "short of the hand's radial edge" in thumb_verdict(
        "up", _seen(solver, (90.0, 90.0, 40.0), FIST)
    )
    lifted = _seen(solver, (0.0, 30.0, 0.0), OPEN)
    assert lifted["thumb_beyond_radial_edge_mm"] > 0.0
    assert lifted["thumb_distal_from_radial_deg"] > RADIAL_DEG
    assert "radial direction" in thumb_verdict("up", lifted)
    assert thumb_verdict("up", _seen(solver, (0.0, 0.0, 0.0), (80.0,) * 4)) is None


def test_a_finger_reads_extended_or_curled_from_its_bend(solver):
    """An extended finger fails curled, a curled one fails extended (the MCP-to-tip line
    against the finger's straight direction)."""
    straight = _seen(solver, (90.0, 90.0, 40.0), OPEN)["finger_bend_deg"]
    curled = _seen(solver, (90.0, 90.0, 40.0), FIST)["finger_bend_deg"]
    for finger in FINGERS:
        assert finger_verdict(finger, "extended", straight[finger]) is None
        assert "curled" in finger_verdict(finger, "curled", straight[finger])
        assert finger_verdict(finger, "curled", curled[finger]) is None
        assert "extended" in finger_verdict(finger, "extended", curled[finger])


@pytest.fixture(scope="module")
def library(scene_model):
    return load_library(scene_model)


def test_every_gesture_means_what_it_declares_at_the_search_best_base(spec):
    """The thumb-out gestures are solved per base: at the search's best base (a thumb base
    turned 55 deg, 7 mm deeper) each gesture's meaning holds, with the fixed-angle thumbs
    moved where they collide."""
    model = build_model(spec.with_thumb_base(15.0, -1.0, -12.0, 55.0)).compile(scene=True)
    at_best = GestureSolver(model, dynamic=False)
    gestures, _ = load_library(model)
    meanings = {}
    for name, gesture in gestures.items():
        check = at_best.check(gesture)
        meanings[name] = [f for f in check.failures if f.startswith("meaning")]
    assert not any(meanings.values()), meanings


def test_the_gestures_hold_their_meaning_on_a_190_mm_hand():
    """A 190 x 85 mm hand, whose home is the extended thumb in its web space: the thumb-out
    and thumbs-up gestures are solved for it and mean what they say, and the folded ones are
    reached from that home, the thumb leaving the web space lifted. Mutation checked:
    ``leaves_web_space`` returning False leaves the pointing thumb caught on the palm (its
    abduction 82.5 deg short)."""
    from mjhand.placement import place_fingers

    model = build_model(place_fingers(190.0, 85.0).spec).compile(scene=True)
    big = GestureSolver(model)
    gestures, _ = load_library(model)
    assert np.allclose(
        big.home[[model.joint(f"thumb_{d}").qposadr[0] for d in ("cmc_abd", "cmc_flex", "mcp")]],
        0.0,
    )
    for name in ("count_eu_1", "thumb_up", "pointing"):
        check = big.check(gestures[name])
        assert check.reachable, (name, check.failures)
