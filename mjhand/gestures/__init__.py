"""The scripted gesture library: pointing, thumb-up, OK, counting, read from the TOML files
of ``gestures/`` (:mod:`~mjhand.gestures.library`), solved to poses by contact IK and checked
reachable and collision-free (:mod:`~mjhand.gestures.solver`), played through the actuators
(:mod:`~mjhand.gestures.playback`) and rendered (:mod:`~mjhand.gestures.renders`)."""

from mjhand.errors import GestureError
from mjhand.gestures.library import (
    Gesture,
    Sequence,
    SequenceStep,
    gesture_dir,
    load_gesture,
    load_library,
    load_sequence,
    map_library,
)
from mjhand.gestures.playback import play_sequence
from mjhand.gestures.renders import render_gesture, write_gesture_renders
from mjhand.gestures.solver import GestureCheck, GestureSolver, gesture_keyframes

__all__ = [
    "Gesture",
    "GestureCheck",
    "GestureError",
    "GestureSolver",
    "Sequence",
    "SequenceStep",
    "gesture_dir",
    "gesture_keyframes",
    "load_gesture",
    "load_library",
    "load_sequence",
    "map_library",
    "play_sequence",
    "render_gesture",
    "write_gesture_renders",
]
