"""The committed grasp renders are what this code draws."""

import imageio.v3 as iio
import pytest

from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene
from tests.conftest import REPO, assert_no_drift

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


def test_a_check_without_pictures_runs_no_render_code(hand, monkeypatch, tmp_path):
    """A check asked for no image and no video simulates directly: neither
    ``run_rendered`` nor a renderer is touched, and its result is the one a check with a
    picture gives (the same run). Mutation checked: ``check_grasp`` going through
    ``run_rendered`` whatever is asked (as it did) fails here."""
    import mjhand.grasp.renders as renders
    import mjhand.render
    from mjhand.grasp.check import check_grasp

    pictured = check_grasp(hand, "phone", torque_margin=False, image=tmp_path / "phone.png")
    assert (tmp_path / "phone.png").is_file()

    def trap(*args, **kwargs):
        raise AssertionError("a check with no picture went through the render code")

    monkeypatch.setattr(renders, "run_rendered", trap)
    monkeypatch.setattr(mjhand.render, "Renderer", trap)
    plain = check_grasp(hand, "phone", torque_margin=False)
    assert plain.passed, plain.failure
    assert plain.as_dict() == pictured.as_dict()
