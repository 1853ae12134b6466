"""Geom pairs and their distances, against MuJoCo's own collision detection."""

import mujoco
import numpy as np
import pytest

from mjhand.model.contacts import DistanceProbe, collision_pairs, pair_distances
from mjhand.model.kinematics import sample_configurations


def test_collision_pairs_match_mujoco(hand, scene_model):
    """Our pair list agrees with MuJoCo's own collision detection at random poses.

    With a 5 mm margin on every geom MuJoCo reports no pair outside the list; with no
    margin it reports every listed pair that ``mj_geomDistance`` finds penetrating.
    """
    m = scene_model
    pairs = collision_pairs(m)
    listed = {tuple(p) for p in pairs}
    penetrating_seen = 0
    margins = m.geom_margin.copy()
    try:
        d = mujoco.MjData(m)
        for q in sample_configurations(hand.geometry, 30, np.random.default_rng(3)):
            d.qpos[:] = q
            m.geom_margin[:] = 0.005
            mujoco.mj_forward(m, d)
            reported = {tuple(sorted(int(g) for g in c.geom)) for c in d.contact[: d.ncon]}
            assert reported <= listed, reported - listed
            m.geom_margin[:] = 0.0
            mujoco.mj_forward(m, d)
            reported = {tuple(sorted(int(g) for g in c.geom)) for c in d.contact[: d.ncon]}
            distances = pair_distances(m, d, pairs, 0.01)
            penetrating = {tuple(p) for p, x in zip(pairs, distances, strict=True) if x < -1e-5}
            assert penetrating <= reported, penetrating - reported
            penetrating_seen += len(penetrating)
    finally:
        m.geom_margin[:] = margins
    assert penetrating_seen > 0, "the random poses never collided: the check checked nothing"


def test_distance_probe_equals_pair_distances(scene_model):
    """mj_collision on the margin copy gives mj_geomDistance's smallest value and pair, and
    a ``between`` probe sees only its two lists.

    Mutation checked: not setting the copy's margins (only touching pairs seen) fails.
    Where a palm prism (a convex mesh) is in the pair, the two calls' convex solvers agree
    to MuJoCo's tolerance (``opt.ccd_tolerance``, 1e-6 m) out of contact, and to 1 % on a
    penetration's depth (the two solvers estimate it differently), not to the last bit; so
    within a 3 mm reach (farther, a mesh pair's inflated margin is not exact).
    """
    m = scene_model
    pairs = collision_pairs(m)
    probe = DistanceProbe(m, 0.003)
    thumb = {m.body(b).id for b in ("thumb_metacarpal", "thumb_proximal", "thumb_distal")}
    geoms = sorted({g for p in pairs for g in p if m.geom_bodyid[g] != 0})
    a = [g for g in geoms if m.geom_bodyid[g] in thumb]
    b = [g for g in geoms if m.geom_bodyid[g] not in thumb]
    between = DistanceProbe(m, 0.003, between=(a, b))
    cross = [p for p in pairs if (p.geom1 in a and p.geom2 in b) or (p.geom1 in b and p.geom2 in a)]
    data = mujoco.MjData(m)
    lo, hi = m.jnt_range.T
    near = 0
    for q in np.random.default_rng(3).uniform(lo, hi, size=(150, m.nq)):
        data.qpos[:] = q
        mujoco.mj_kinematics(m, data)
        expected = pair_distances(m, data, pairs, 0.003)
        value, g1, g2 = probe.measure(q)
        tol = m.opt.ccd_tolerance if expected.min() > 0.0 else 0.003 * -expected.min()
        assert value == pytest.approx(expected.min(), abs=tol)
        if value < 0.003:
            near += 1
            assert abs(pair_distances(m, data, [(g1, g2)], 0.003)[0] - value) < tol
        assert between.measure(q)[0] == pytest.approx(
            pair_distances(m, data, cross, 0.003).min(), abs=tol
        )
    assert near > 100, "the poses must come close for the test to mean anything"
