"""The committed gesture renders exist and match fresh ones."""

import imageio.v3 as iio
import pytest

from mjhand.gestures.renders import render_gesture
from tests.conftest import REPO, assert_no_drift
from tests.gestures import gesture_fixtures
from tests.gestures.gesture_fixtures import GESTURE_FILES

# The shared fixtures (gesture_fixtures.py).
library = gesture_fixtures.library
solver = gesture_fixtures.solver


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
    gestures, _ = library
    fresh = render_gesture(solver.model, solver.pose(gestures[name]), gestures[name].camera)
    committed = iio.imread(REPO / "renders" / "gestures" / f"{name}.png")
    assert_no_drift(committed, fresh, "renders/gestures drifted: run `mjhand gesture render --all`")
