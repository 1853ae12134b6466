"""The committed grasp renders are what this code draws."""

import imageio.v3 as iio
import pytest

from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene

from conftest import REPO, assert_no_drift

NEW = ["table_tennis_ball", "tennis_ball"]
"""The repertoire beyond the can and the phone (their verdicts without the bisections)."""


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


def test_committed_grasp_render_matches_a_fresh_one(can_scene):
    """renders/grasps/can.png is what this code draws (the thumb on the can, end of hold)."""
    from mjhand.grasp.renders import held_image

    committed = iio.imread(REPO / "renders" / "grasps" / "can.png")
    assert_no_drift(
        committed, held_image(can_scene), "renders/grasps drifted: mjhand grasp --renders"
    )


@pytest.mark.parametrize("name", NEW)
def test_committed_repertoire_renders_match_fresh_ones(hand, name):
    """renders/grasps/<name>.png is what this code draws (end of the hold): the same guard
    as the can's (a changed scene, pose or camera drifts)."""
    from mjhand.grasp.renders import held_image

    committed = iio.imread(REPO / "renders" / "grasps" / f"{name}.png")
    scene = build_scene(hand, load_scenario(name))
    assert_no_drift(committed, held_image(scene), "renders/grasps drifted: mjhand grasp --renders")
