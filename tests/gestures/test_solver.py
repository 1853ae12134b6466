"""Every gesture file is reachable, kinematically and through the actuators; the counting
gestures mean what they say, read from the simulated hand, not from their files; and
``gesture check`` exits 1 on an unreachable gesture."""

import json

import mujoco
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.gestures.library import Gesture, gesture_dir, load_gesture, load_library
from mjhand.gestures.meaning import thumb_verdict
from mjhand.gestures.solver import GestureSolver
from mjhand.names import FINGERS
from tests.conftest import REPO
from tests.gestures import gesture_fixtures
from tests.gestures.gesture_fixtures import GESTURE_FILES

# The shared fixtures (gesture_fixtures.py).
library = gesture_fixtures.library
solver = gesture_fixtures.solver


@pytest.mark.parametrize("path", GESTURE_FILES, ids=[p.stem for p in GESTURE_FILES])
def test_gesture_is_reachable(solver, scene_model, path):
    gesture = load_gesture(path, scene_model)
    result = solver.check(gesture)
    figures = (
        f"{gesture.name}: min distance {result.kinematic['min_distance_mm']} mm, "
        f"settles in {result.dynamic['settle_s']} s, hold error "
        f"{result.dynamic['max_error_deg']} deg"
    )
    assert result.reachable, f"{figures}; failures: {result.failures}"


def test_an_impossible_gesture_is_not_reachable_and_says_why(solver, library):
    gestures, _ = library
    ok = gestures["ok"]
    q = solver.pose(ok)
    bent = q.copy()
    bent[solver._qadr("index_mcp")] = np.radians(120)
    result = solver.check(ok, bent)
    assert not result.reachable
    assert any(f.startswith("joint limits: index_mcp = 120.0 deg") for f in result.failures)
    # A thumb contact on the back of the index: the pulp cannot get there.
    back = Gesture(
        name="back_touch",
        description="",
        fingers={
            "index": "contact",
            "middle": "extended",
            "ring": "extended",
            "little": "extended",
        },
        thumb_deg=None,
        thumb_contact="index_nail",
        touch=(("thumb_pulp", "index_nail"),),
    )
    result = solver.check(back)
    assert not result.reachable
    assert any(
        f.startswith("touch: thumb_pulp") or f.startswith("collision") for f in result.failures
    )


def _forward(model, q):
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    return data


def test_ok_closes_the_ring_pulp_on_the_index_pad(solver, library):
    ok = library[0]["ok"]
    assert ok.thumb_site == "thumb_pulp" and ok.thumb_contact == "index_tip_target"
    assert ("thumb_pulp", "index_tip_target") in ok.touch
    q = solver.pose(ok)
    data = _forward(solver.model, q)
    gap_mm = np.linalg.norm(data.site("thumb_pulp").xpos - data.site("index_tip_target").xpos) * 1e3
    assert gap_mm <= 1.0
    result = solver.check(ok, q)
    assert result.reachable, result.failures
    assert result.kinematic["touch_mm"]["thumb_pulp/index_tip_target"] == pytest.approx(
        gap_mm, abs=1e-3
    )


def _palm_frame(data, point):
    """``point`` in the palm frame [mm]: x toward the fingers, z the dorsal normal."""
    palm = data.body("palm")
    return palm.xmat.reshape(3, 3).T @ (point - palm.xpos) * 1e3


def test_fist_thumb_closes_over_the_curled_fingers(solver, library):
    """In the fist the thumb lies on the outside of the middle phalanges, not under them."""
    model = solver.model
    fist = library[0]["count_cn_10"]
    data = _forward(model, solver.pose(fist))
    fromto = np.zeros(6)
    gaps, outer = [], []
    for finger in ("index", "middle", "ring", "little"):
        phalanx = model.geom(f"{finger}_middle_collision")
        gaps.append(
            min(
                mujoco.mj_geomDistance(
                    model, data, phalanx.id, model.geom(f"thumb_{link}_collision").id, 0.05, fromto
                )
                for link in ("proximal", "distal")
            )
            * 1e3
        )
        # The palmar (outer) surface of the curled finger's middle phalanx.
        outer.append(_palm_frame(data, data.geom_xpos[phalanx.id])[2] - phalanx.size[0] * 1e3)
    assert -0.5 <= min(gaps) <= 2.0, gaps
    assert _palm_frame(data, data.site("thumb_pulp").xpos)[2] < min(outer)


def test_folded_thumb_lies_across_the_palm_pad_toward_it(solver, library):
    model = solver.model
    four = library[0]["count_cn_4"]
    result = solver.check(four)
    assert result.reachable, result.failures
    assert result.kinematic["palm_distance_mm"]["thumb_pulp"] <= 8.0
    data = _forward(model, solver.pose(four))
    pad = data.geom("thumb_distal_pad_visual").xmat.reshape(3, 3)[:, 2]
    dorsal = data.body("palm").xmat.reshape(3, 3)[:, 2]
    assert pad @ dorsal > 0.7
    # Across the palm: the pulp is on the ulnar half, below the little finger.
    assert _palm_frame(data, data.site("thumb_pulp").xpos)[1] < -20.0


def test_cli_check_json(capsys):
    assert main(["gesture", "check", "pointing", "--json"]) == 0
    (result,) = json.loads(capsys.readouterr().out)
    assert set(result) == {"name", "reachable", "joints_deg", "kinematic", "dynamic", "failures"}
    assert len(result["joints_deg"]) == 16
    assert set(result["dynamic"]) >= {"max_error_deg", "settle_s"}


def test_file_thumb_angles_are_kept_where_they_are_clear(solver, library):
    """On the hand the library was written for, every fixed thumb is the file's, exactly."""
    for gesture in library[0].values():
        if gesture.thumb_deg is None:
            continue
        q = solver.pose(gesture)
        for dof, value in gesture.thumb_deg.items():
            used = np.degrees(q[solver.model.joint(f"thumb_{dof}").qposadr[0]])
            assert used == pytest.approx(value, abs=1e-9), (gesture.name, dof)


def test_a_colliding_thumb_moves_to_the_nearest_clear_pose(solver, library):
    """A thumb whose file angles collide on this hand (here the pointing gesture's thumb
    swung across the palm, cmc_flex 0) is moved to the nearest pose on a 10 deg grid that
    passes every check, its meaning (folded) included, with 1 mm to spare. Mutation checked:
    returning the file's pose fails the clearance."""
    import dataclasses

    gesture = library[0]["pointing"]
    bad = dataclasses.replace(gesture, thumb_deg={"cmc_abd": 50.0, "cmc_flex": 0.0, "mcp": 0.0})
    q = solver.pose(bad)
    check = solver.check(bad, q)
    assert check.kinematic["min_distance_mm"] >= 1.0
    assert not [f for f in check.failures if not f.startswith("dynamic")]
    thumb = [np.degrees(q[solver.model.joint(f"thumb_{d}").qposadr[0]]) for d in bad.thumb_deg]
    assert thumb != [50.0, 0.0, 0.0]
    assert all(abs(v / 10.0 - round(v / 10.0)) < 1e-6 for v in thumb)


# What each count shows, written from the human gestures (with the README's deviations for
# a 7-DoF hand: no hooked index, so 9 bends it; no crossing, so 10 is the fist): each
# finger extended (E), flexed (F) or bent (B), and where the thumb is: "out" (beside the
# hand, as a person facing the palm sees it), "over" (closed on the curled fingers), "palm"
# (folded across the palm) or "touch" (its pulp on a fingertip pad).
MEANINGS = {
    "count_eu_1": ("FFFF", "out"),
    "count_eu_2": ("EFFF", "out"),
    "count_eu_3": ("EEFF", "out"),
    "count_eu_4": ("EEEF", "out"),
    "count_eu_5": ("EEEE", "out"),
    "count_cn_1": ("EFFF", "over"),
    "count_cn_2": ("EEFF", "over"),
    "count_cn_3": ("BEEE", "touch"),
    "count_cn_4": ("EEEE", "palm"),
    "count_cn_5": ("EEEE", "out"),
    "count_cn_6": ("FFFE", "out"),
    "count_cn_7": ("BBFF", "touch"),
    "count_cn_8": ("EFFF", "out"),
    "count_cn_9": ("BFFF", "over"),
    "count_cn_10": ("FFFF", "over"),
}


def _collision_geoms(model, prefix: str) -> list[int]:
    return [
        g
        for g in range(model.ngeom)
        if model.geom(g).name.startswith(prefix) and model.geom(g).name.endswith("_collision")
    ]


def _shown(solver: GestureSolver, gesture) -> tuple[str, str]:
    """(finger states, thumb place) of the hand driven from home to the gesture by its
    actuators for 1 s under gravity. Finger: its MCP under 5 deg is E, over 55 deg F (a
    curled finger may curl less to make room for the extended thumb), else B. Thumb: pulp
    within 1 mm of a fingertip pad is "touch"; its tip outside the outline of the palm and
    fingers by more than a finger's width, the distal link within 30 deg of the palm plane,
    "out" (mjhand.gestures.meaning); its distal link within 5 mm of the palm "palm", within
    5 mm of a finger "over"."""
    m = solver.model
    data = mujoco.MjData(m)
    data.qpos[:] = solver.home
    data.ctrl[:] = solver.actuator_targets(solver.pose(gesture))
    for _ in range(round(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, data)
    states = ""
    for finger in FINGERS:
        angle = np.degrees(data.qpos[m.joint(f"{finger}_mcp").qposadr[0]])
        states += "E" if angle < 5.0 else "F" if angle > 55.0 else "B"
    thumb = _collision_geoms(m, "thumb_distal")

    def gap(others: list[int]) -> float:
        return 1e3 * min(
            mujoco.mj_geomDistance(m, data, a, b, 0.05, None) for a in thumb for b in others
        )

    pulp = data.site("thumb_pulp").xpos
    pad = min(np.linalg.norm(pulp - data.site(f"{f}_tip_target").xpos) for f in FINGERS) * 1e3
    palm = gap(_collision_geoms(m, "palm"))
    fingers = gap([g for f in FINGERS for g in _collision_geoms(m, f)])
    seen = solver.meaning.measure(data)
    if pad <= 1.0:
        place = "touch"
    elif thumb_verdict("out", seen) is None:
        place = "out"
    elif palm <= 5.0:
        place = "palm"
    elif fingers <= 5.0:
        place = "over"
    else:
        place = f"unclear (palm {palm:.1f} mm, fingers {fingers:.1f} mm, pad {pad:.1f} mm)"
    return states, place


@pytest.mark.parametrize("name", sorted(MEANINGS))
def test_each_count_shows_its_meaning(solver, scene_model, name):
    """Mutations checked (on copies of the files, loaded as a library): count_eu_3 with its
    middle finger ``flexed``, and count_cn_4 with the thumb of count_cn_5 (out instead of
    across the palm), each fail this test."""
    gestures, _ = load_library(scene_model)
    assert _shown(solver, gestures[name]) == MEANINGS[name]


def test_the_counting_library_is_the_one_described():
    names = {p.stem for p in gesture_dir().glob("count_*.toml")}
    assert names == set(MEANINGS)


UNREACHABLE = """
name = "fist_pointing"
description = "A fist that claims its index is out: its check cannot hold."

[fingers]
index = "flexed"
middle = "flexed"
ring = "flexed"
little = "flexed"

[thumb]
cmc_abd = 90.0
cmc_flex = 90.0
mcp = 40.0

[checks]
far_from_palm = ["index_tip"]
near_palm = []
touch = []
"""


def test_gesture_check_exits_1_on_an_unreachable_gesture(tmp_path, capsys):
    """A library with a reachable gesture (count_cn_10, copied) and one whose check fails:
    ``check`` of the reachable one exits 0, ``check --all`` exits 1 and names the failure.

    Mutation checked: ``_gesture_check`` returning ``EXIT_OK`` unconditionally fails it.
    """
    (tmp_path / "count_cn_10.toml").write_text((gesture_dir() / "count_cn_10.toml").read_text())
    (tmp_path / "fist_pointing.toml").write_text(UNREACHABLE)
    base = ["gesture", "--library", str(tmp_path), "check"]
    assert main([*base, "count_cn_10"]) == 0
    capsys.readouterr()
    assert main([*base, "--all"]) == 1
    assert "far_from_palm: index_tip" in capsys.readouterr().out


def test_the_model_folder_carries_every_gesture_as_a_keyframe(solver, library):
    """``models/child_hand/scene.xml`` holds, after ``home``, one keyframe per gesture (the
    Menagerie convention: a viewer shows each from the model alone): its qpos the solved
    pose, its ctrl the actuator targets that hold it."""
    model = mujoco.MjModel.from_xml_path(str(REPO / "models" / "child_hand" / "scene.xml"))
    gestures = library[0]
    assert [model.key(i).name for i in range(model.nkey)] == ["home", *gestures]
    for name, gesture in gestures.items():
        q = solver.pose(gesture)
        np.testing.assert_allclose(model.key(name).qpos, q, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(
            model.key(name).ctrl, solver.actuator_targets(q), atol=1e-9, err_msg=name
        )
