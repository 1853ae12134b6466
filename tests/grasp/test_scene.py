"""The grasp scene: the hand and the object composed with scoped names, the pads' friction."""

import pytest

from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


def test_scene_is_composed_with_scoped_names_and_pads(can_scene):
    m = can_scene.model
    assert m.body("hand/palm").id > 0 and m.body("object/object").id > 0
    for finger in ("index", "middle", "ring", "little", "thumb"):
        assert m.geom_friction[m.geom(f"hand/{finger}_distal_collision").id, 0] == 1.0
    assert m.nmocap == 1
