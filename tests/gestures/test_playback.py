"""Every sequence played through the actuators reaches and holds each of its gestures; its
video has the stated length."""

import imageio.v3 as iio
import pytest

from mjhand.gestures.playback import play_sequence
from mjhand.render import write_video
from tests.gestures import gesture_fixtures

# The shared fixtures (gesture_fixtures.py).
library = gesture_fixtures.library
solver = gesture_fixtures.solver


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
