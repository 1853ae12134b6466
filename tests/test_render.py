"""Off-screen EGL rendering."""

import mujoco
import numpy as np
import pytest

from mjhand.errors import RenderError
from mjhand.model.kinematics import expand_actuated
from mjhand.render import Renderer, render_configuration, write_png


def test_render_is_sized_not_blank_and_follows_the_pose(hand, scene_model, tmp_path):
    home = scene_model.key("home").qpos.copy()
    u = np.array([a.range[1] for a in hand.geometry.actuators])
    u[4:] = scene_model.key("home").ctrl[4:]
    fist = expand_actuated(hand.geometry, u)[0]
    a = render_configuration(scene_model, home, "front", 320, 240)
    b = render_configuration(scene_model, fist, "front", 320, 240)
    assert a.shape == (240, 320, 3) and a.dtype == np.uint8
    # Not blank: many distinct colours, bright hand pixels, not one flat colour.
    assert a.std() > 20 and len(np.unique(a.reshape(-1, 3), axis=0)) > 500
    assert (a.min(axis=2) > 180).mean() > 0.05, "the white hand should cover >5 % of the image"
    assert np.abs(a.astype(int) - b.astype(int)).mean() > 2.0
    path = write_png(a, tmp_path / "home.png")
    import imageio.v3 as iio

    np.testing.assert_array_equal(iio.imread(path), a)


def test_every_camera_sees_the_hand(scene_model):
    """Each camera shows the hand, and the hand does not touch the image's border.

    Mutation checked: the cameras placed at half their distance (``_cameras`` in
    mjhand.model.mjcf, ``distance * scale * 0.5``) fail this test: the front view's top row is
    then 30 % hand, which the old check (top row under 50 %) let pass.
    """
    data = mujoco.MjData(scene_model)
    mujoco.mj_resetDataKeyframe(scene_model, data, scene_model.key("home").id)
    mujoco.mj_forward(scene_model, data)
    with Renderer(scene_model, 160, 120) as renderer:
        for i in range(scene_model.ncam):
            image = renderer.render(data, scene_model.camera(i).name)
            hand_pixels = (image.min(axis=2) > 150).mean()
            assert hand_pixels > 0.05, scene_model.camera(i).name
            # Not clipped: no border shows the hand (measured: 0 % on every border, except
            # the close-up palm view, whose bottom row cuts the wrist end of the palm, 40 %).
            name = scene_model.camera(i).name
            borders = {"top": image[0], "bottom": image[-1], "left": image[:, 0]}
            borders["right"] = image[:, -1]
            for side, pixels in borders.items():
                hand_share = (pixels.min(axis=1) > 150).mean()
                limit = 0.5 if (name, side) == ("palm", "bottom") else 0.05
                assert hand_share < limit, (name, side, hand_share)


def test_unknown_camera_is_a_clear_error(scene_model):
    with Renderer(scene_model, 64, 48) as renderer, pytest.raises(RenderError, match="available"):
        renderer.camera_id("nope")


def test_rendering_is_deterministic(scene_model):
    q = scene_model.key("home").qpos
    a = render_configuration(scene_model, q, "side", 160, 120)
    b = render_configuration(scene_model, q, "side", 160, 120)
    np.testing.assert_array_equal(a, b)
