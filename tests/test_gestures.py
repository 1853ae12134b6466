"""Every gesture file is reachable, kinematically and through the actuators; bad files fail."""

import imageio.v3 as iio
import numpy as np
import pytest

from mjhand.cli import main
from mjhand.gestures import (
    Gesture,
    GestureError,
    GestureSolver,
    gesture_dir,
    load_gesture,
    load_library,
    play_sequence,
    write_video,
)

from conftest import REPO, run_cli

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
        'touch = [["thumb_tip", "index_tip_target"]]',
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
    from mjhand.gestures import render_gesture

    gestures, _ = library
    fresh = render_gesture(solver.model, solver.pose(gestures[name]), gestures[name].camera)
    committed = iio.imread(REPO / "renders" / "gestures" / f"{name}.png")
    assert committed.shape == fresh.shape
    assert np.abs(committed.astype(int) - fresh.astype(int)).mean() < 1.0, (
        "renders/gestures drifted: run `mjhand gesture render --all`"
    )
