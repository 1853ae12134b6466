"""The ``home`` pose: clear of every contact, at home and with the fist closed."""

import mujoco
import pytest

from mjhand.errors import HomePoseError
from mjhand.model.contacts import collision_pairs, pair_distances
from mjhand.model.mjcf import build_model
from mjhand.names import FINGERS


def test_home_has_no_contacts(scene_model, home_data):
    assert home_data.ncon == 0, [
        (scene_model.geom(c.geom1).name, scene_model.geom(c.geom2).name) for c in home_data.contact
    ]
    m = scene_model
    for i in range(m.njnt):
        lo, hi = m.jnt_range[i]
        assert lo - 1e-9 <= home_data.qpos[m.jnt_qposadr[i]] <= hi + 1e-9


def test_home_pose_keeps_1_mm_clear_at_home_and_with_the_fist_closed(hand, scene_model):
    """The ``home`` key: every geom pair of the hand at least 1 mm apart (MuJoCo's
    mj_geomDistance), and every pair with the thumb still 1 mm apart when the four fingers
    close fully from there (so they can close without touching the thumb).

    Mutation checked: ``HOME_CLEARANCE_MM = 0.0`` in mjhand.model.home picks a home pose nearer
    the index that is under 1 mm from the fist and fails this test.
    """
    m = scene_model
    data = mujoco.MjData(m)
    pairs = collision_pairs(m)
    thumb = {m.body(n).id for n in ("thumb_metacarpal", "thumb_proximal", "thumb_distal")}
    with_thumb = [p for p in pairs if {m.geom_bodyid[p.geom1], m.geom_bodyid[p.geom2]} & thumb]
    home = m.key("home").qpos.copy()
    data.qpos[:] = home
    mujoco.mj_forward(m, data)
    assert pair_distances(m, data, pairs, 0.01).min() >= 1e-3 - 1e-9
    fist = home.copy()
    for finger in FINGERS:
        for joint in ("mcp", "pip", "dip"):
            j = m.joint(f"{finger}_{joint}")
            fist[j.qposadr[0]] = j.range[1]
    data.qpos[:] = fist
    mujoco.mj_forward(m, data)
    assert pair_distances(m, data, with_thumb, 0.01).min() >= 1e-3 - 1e-9


def test_fingers_touching_at_rest_are_named_not_the_thumb_base(spec, crowded_spec):
    """The index's base moved onto the middle's: no home pose whatever the thumb does, and
    the error names the fingers' pair (it blamed the thumb base). Mutation checked: the old
    ``order = []`` when the fingers are not clear gives the thumb-base message."""
    with pytest.raises(HomePoseError) as info:
        build_model(crowded_spec)
    message = str(info.value)
    assert "whatever the thumb base" in message and "thumb base (" not in message
    assert info.value.fingers == (
        "index_proximal_collision",
        "middle_proximal_collision",
        pytest.approx(-0.834, abs=5e-4),
    )
    with pytest.raises(HomePoseError, match=r"thumb base \(20, 8, -12\) mm") as info:
        build_model(spec.with_thumb_base(20, 8, -12, 40))
    assert info.value.fingers is None
