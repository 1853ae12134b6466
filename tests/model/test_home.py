"""The ``home`` pose: clear of every contact, at home and with the fist closed."""

import mujoco

from mjhand.model.contacts import collision_pairs, pair_distances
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
