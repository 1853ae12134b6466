"""Every gesture file is reachable, kinematically and through the actuators; bad files fail."""

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.gestures.library import (
    Gesture,
    GestureError,
    GestureSolver,
    gesture_dir,
    load_gesture,
    load_library,
    play_sequence,
)
from mjhand.render import write_video

from conftest import REPO, assert_no_drift, run_cli

GESTURE_FILES = sorted((REPO / "gestures").glob("*.toml"))
REQUIRED = (
    {"pointing", "thumb_up", "ok"}
    | {f"count_eu_{i}" for i in range(1, 6)}
    | {f"count_cn_{i}" for i in range(1, 11)}
)


@pytest.fixture(scope="module")
def solver(scene_model):
    return GestureSolver(scene_model)


@pytest.fixture(scope="module")
def library(scene_model):
    return load_library(scene_model)


def test_library_is_complete(library):
    gestures, sequences = library
    assert REQUIRED <= set(gestures)
    assert {"count_eu", "count_cn", "greeting"} <= set(sequences)
    assert gesture_dir() == REPO / "gestures"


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


@pytest.mark.parametrize("name", ["count_eu", "count_cn", "greeting"])
def test_every_sequence_reaches_and_holds_each_gesture(solver, library, name):
    """The actuators alone get through every transition: no step is blocked by a collision."""
    gestures, sequences = library
    sequence = sequences[name]
    poses = {s.gesture: solver.pose(gestures[s.gesture]) for s in sequence.steps}
    _, figures = play_sequence(solver, sequence, poses)
    errors = figures["end_of_hold_error_deg"]
    assert len(errors) == len(sequence.steps)
    blocked = {
        f"{k}:{s.gesture}": e
        for k, (s, e) in enumerate(zip(sequence.steps, errors, strict=True))
        if e >= 3.0
    }
    assert not blocked, f"{name}: steps not reached (deg): {blocked}"
    assert figures["warnings"] == 0


def test_sequence_video_has_the_stated_length(solver, library, tmp_path):
    gestures, sequences = library
    sequence = sequences["count_eu"]
    poses = {s.gesture: solver.pose(gestures[s.gesture]) for s in sequence.steps}
    frames, figures = play_sequence(solver, sequence, poses, render=True, size=(160, 120))
    assert len(frames) == round(sequence.duration_s * sequence.fps)
    assert figures["warnings"] == 0
    assert max(figures["end_of_hold_error_deg"]) < 3.0
    path = write_video(frames, tmp_path / "count.mp4", sequence.fps)
    meta = iio.immeta(path, plugin="FFMPEG")
    assert meta["fps"] == sequence.fps
    assert meta["duration"] == pytest.approx(sequence.duration_s, abs=1.5 / sequence.fps)


BAD = {
    "unknown finger": (
        'index = "contact"',
        'thumbling = "extended"\nindex = "contact"',
        "fingers.thumbling: unknown key",
    ),
    "bad state": ('middle = "extended"', 'middle = "curled"', "fingers.middle = 'curled'"),
    "angle out of range": (
        'middle = "extended"',
        "middle = 120.0",
        "fingers.middle = 120.0: outside the joint range; accepted: 0..90",
    ),
    "unknown site": ('"middle_tip"', '"middle_knuckle"', "= 'middle_knuckle': no such site"),
    "contact that cannot touch": (
        'touch = [["thumb_pulp", "index_tip_target"]]',
        'touch = [["index_tip", "index_mcp_target"]]',
        "both sites are on the index, which cannot touch itself",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_gesture_file(scene_model, tmp_path, case):
    old, new, expected = BAD[case]
    text = (REPO / "gestures" / "ok.toml").read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(GestureError) as info:
        load_gesture(path, scene_model)
    assert expected in str(info.value) and "\n" not in str(info.value)
    assert str(path) in str(info.value)


def test_cli_bad_gesture_file_exits_2(tmp_path, capsys):
    text = (REPO / "gestures" / "ok.toml").read_text().replace('ring = "extended"', "ring = 95.0")
    (tmp_path / "bad.toml").write_text(text)
    status, err = run_cli(["gesture", "--library", str(tmp_path), "check", "--all"], capsys)
    assert status == 2 and err.count("\n") == 1
    assert "bad.toml: fingers.ring = 95.0: outside the joint range; accepted: 0..90 deg" in err


def test_duplicate_gesture_names(scene_model, tmp_path):
    for name in ("a", "b"):
        (tmp_path / f"{name}.toml").write_text((REPO / "gestures" / "ok.toml").read_text())
    with pytest.raises(GestureError, match="already defined in"):
        load_library(scene_model, tmp_path)


def test_cli_bad_gesture_name(capsys):
    assert main(["gesture", "check", "wink"]) == 2
    err = capsys.readouterr().err
    assert "gesture 'wink' does not exist" in err and err.count("\n") == 1


def test_cli_check_json(capsys):
    assert main(["gesture", "check", "pointing", "--json"]) == 0
    import json

    (result,) = json.loads(capsys.readouterr().out)
    assert set(result) == {"name", "reachable", "joints_deg", "kinematic", "dynamic", "failures"}
    assert len(result["joints_deg"]) == 16
    assert set(result["dynamic"]) >= {"max_error_deg", "settle_s"}


def test_committed_renders_exist():
    renders = REPO / "renders" / "gestures"
    for path in GESTURE_FILES:
        assert (renders / f"{path.stem}.png").is_file(), path.stem
    assert (renders / "gallery.png").is_file()
    for name in ("count_eu", "count_cn", "greeting"):
        assert (renders / f"{name}.mp4").is_file() and (renders / f"{name}.gif").is_file()
    image = iio.imread(renders / "pointing.png")
    assert image.std() > 20


@pytest.mark.parametrize("name", ["pointing", "ok"])
def test_committed_gesture_render_matches_a_fresh_one(solver, library, name):
    from mjhand.gestures.library import render_gesture

    gestures, _ = library
    fresh = render_gesture(solver.model, solver.pose(gestures[name]), gestures[name].camera)
    committed = iio.imread(REPO / "renders" / "gestures" / f"{name}.png")
    assert_no_drift(committed, fresh, "renders/gestures drifted: run `mjhand gesture render --all`")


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
    """A thumb whose file angles collide on this hand (here the thumb folded into the palm
    with cmc_flex 0) is moved to the nearest pose on a 10 deg grid that passes every check
    with 1 mm to spare. Mutation checked: returning the file's pose fails the clearance."""
    import dataclasses

    gesture = library[0]["count_eu_5"]
    bad = dataclasses.replace(gesture, thumb_deg={"cmc_abd": 0.0, "cmc_flex": 0.0, "mcp": 0.0})
    q = solver.pose(bad)
    check = solver.check(bad, q)
    assert check.kinematic["min_distance_mm"] >= 1.0
    assert not [f for f in check.failures if not f.startswith("dynamic")]
    thumb = [np.degrees(q[solver.model.joint(f"thumb_{d}").qposadr[0]]) for d in bad.thumb_deg]
    assert thumb != [0.0, 0.0, 0.0]
    assert all(abs(v / 10.0 - round(v / 10.0)) < 1e-6 for v in thumb)
