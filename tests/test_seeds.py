"""Seeds of the contact IK, distances at MuJoCo's speed, and a thumb moved in a compiled model."""

import mujoco
import numpy as np
import pytest

from mjhand.errors import ModelError
from mjhand.metrics.ik import ContactIK, joint_couplings, verify_contact
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.seeds import ChainGrid, SeedTable
from mjhand.model.contacts import DistanceProbe, collision_pairs, pair_distances
from mjhand.model.geometry import hand_geometry
from mjhand.model.kinematics import chain_grid, grid_points, link_frames
from mjhand.model.mjcf import build_model, move_thumb_base, thumb_probe
from mjhand.names import CHAIN_JOINTS


def _ids(model, chain):
    return [model.joint(j).id for j in CHAIN_JOINTS[chain]]


def test_chain_grid_positions_are_mujocos(scene_model):
    """The seeds' forward kinematics, read from the MjModel, equals mj_kinematics.

    Mutation checked: turning the hinge about ``-axis`` fails this test.
    """
    m = scene_model
    grid = ChainGrid.of(m, _ids(m, "thumb"), joint_couplings(m), np.radians(15.0))
    data = mujoco.MjData(m)
    pulp = m.site("thumb_pulp")
    points = grid.points(int(pulp.bodyid[0]), pulp.pos)
    palm = m.body("palm").id
    for k in np.random.default_rng(0).choice(len(grid.q), 40, replace=False):
        data.qpos[:] = m.key("home").qpos
        data.qpos[[m.jnt_qposadr[j] for j in grid.joints]] = grid.q[k]
        mujoco.mj_kinematics(m, data)
        local = data.xmat[palm].reshape(3, 3).T @ (data.site("thumb_pulp").xpos - data.xpos[palm])
        np.testing.assert_allclose(points[k], local, atol=1e-12)
    # The coupled IP follows the MCP in every sample.
    adr = [int(m.jnt_qposadr[j]) for j in grid.joints]
    (f, ld, ratio), *_ = [c for c in joint_couplings(m) if c[0] in adr]
    np.testing.assert_allclose(grid.q[:, adr.index(f)], ratio * grid.q[:, adr.index(ld)])


def test_candidates_are_the_nearest_samples(scene_model):
    """Candidates come nearest first, and each one's distance is its pose's in MuJoCo.

    Mutation checked: sorting the candidates by thumb sample instead of distance fails.
    """
    m = scene_model
    ik = ContactIK(m)
    table = SeedTable(m, _ids(m, "thumb"), ik.couplings)
    data = mujoco.MjData(m)
    data.qpos[:] = m.key("home").qpos
    mujoco.mj_kinematics(m, data)
    target = ik.target("middle_pip_target")
    out = table.candidates(m.site("thumb_pulp").id, target, _ids(m, "middle"), data)
    distances = [d for _, _, d in out]
    assert distances == sorted(distances) and distances[0] < 2e-3
    for q_thumb, q_finger, distance in out[:10]:
        q = m.key("home").qpos.copy()
        q[[m.jnt_qposadr[j] for j in _ids(m, "thumb")]] = q_thumb
        for adr, value in q_finger:
            q[adr] = value
        check = ik.check(q, "thumb_pulp", "middle_pip_target")
        assert check.error == pytest.approx(distance, abs=1e-9)


def test_distance_probe_equals_pair_distances(scene_model):
    """mj_collision on the margin copy gives mj_geomDistance's smallest value and pair, and
    a ``between`` probe sees only its two lists.

    Mutation checked: not setting the copy's margins (only touching pairs seen) fails.
    """
    m = scene_model
    pairs = collision_pairs(m)
    probe = DistanceProbe(m, 0.01)
    thumb = {m.body(b).id for b in ("thumb_metacarpal", "thumb_proximal", "thumb_distal")}
    geoms = sorted({g for p in pairs for g in p if m.geom_bodyid[g] != 0})
    a = [g for g in geoms if m.geom_bodyid[g] in thumb]
    b = [g for g in geoms if m.geom_bodyid[g] not in thumb]
    between = DistanceProbe(m, 0.01, between=(a, b))
    cross = [p for p in pairs if (p.geom1 in a and p.geom2 in b) or (p.geom1 in b and p.geom2 in a)]
    data = mujoco.MjData(m)
    lo, hi = m.jnt_range.T
    near = 0
    for q in np.random.default_rng(3).uniform(lo, hi, size=(150, m.nq)):
        data.qpos[:] = q
        mujoco.mj_kinematics(m, data)
        expected = pair_distances(m, data, pairs, 0.01)
        value, g1, g2 = probe.measure(q)
        assert value == pytest.approx(expected.min(), abs=1e-12)
        if value < 0.01:
            near += 1
            assert abs(pair_distances(m, data, [(g1, g2)], 0.01)[0] - value) < 1e-12
        assert between.measure(q)[0] == pytest.approx(
            pair_distances(m, data, cross, 0.01).min(), abs=1e-12
        )
    assert near > 100, "the poses must come close for the test to mean anything"


def test_grid_points_equal_the_full_forward_kinematics(hand):
    """The product FK of the screen equals link_frames over the whole grid.

    Mutation checked: combining the two parts in the wrong order (``abi`` as ``bai``) fails.
    """
    geometry = hand.geometry
    thumb = geometry.chain("thumb").in_base_frame()
    link, pulp = thumb.site("thumb_pulp")
    points, samples = grid_points(geometry, thumb, np.radians(7.0), link, pulp)
    q, expected_samples = chain_grid(geometry, thumb, np.radians(7.0))
    rot, pos = link_frames(thumb, q)[link]
    np.testing.assert_allclose(points, pos + rot @ pulp, atol=1e-15)
    np.testing.assert_array_equal(samples, expected_samples)


@pytest.mark.parametrize(
    "base",
    [(15.0, -1.0, -12.0, 55.0), (10.0, 9.0, -7.0, 40.0), (17.0, 12.0, -11.0, 50.0)],
)
def test_a_moved_thumb_is_a_fresh_build(spec, base):
    """move_thumb_base on a compiled model gives the base and home pose build_model compiles
    (or the same 'no home pose'), and the same Kapandji verdicts on four targets.

    Mutation checked: not writing the body's quaternion (the position only) fails.
    """
    model = build_model(spec, home=False).compile(scene=True)
    geometry = hand_geometry(spec.with_thumb_base(*base))
    try:
        fresh = build_model(spec.with_thumb_base(*base)).compile(scene=True)
    except ModelError:
        with pytest.raises(ModelError, match="no home pose"):
            move_thumb_base(model, geometry, thumb_probe(geometry, model))
        return
    move_thumb_base(model, geometry, thumb_probe(geometry, model))
    body = fresh.body("thumb_metacarpal").id
    np.testing.assert_allclose(model.body_pos[body], fresh.body_pos[body], atol=1e-12)
    np.testing.assert_allclose(model.body_quat[body], fresh.body_quat[body], atol=1e-9)
    np.testing.assert_allclose(model.key("home").qpos, fresh.key("home").qpos, atol=1e-9)
    targets = ["index_tip", "middle_pip", "ring_dip", "little_mcp"]
    moved = run_kapandji(model, targets=targets, clinical=False)
    built = run_kapandji(fresh, targets=targets, clinical=False)
    assert [t.reached for t in moved.targets] == [t.reached for t in built.targets]
    for a, b in zip(moved.targets, built.targets, strict=True):
        assert a.error_mm == pytest.approx(b.error_mm, abs=0.02)


def test_the_seeded_solver_keeps_the_unseeded_verdicts(spec):
    """On a base that reaches some targets and misses others, every target the unseeded
    solver reaches the seeded one reaches, and what it reaches passes a fresh replay.

    Mutation checked: dropping the fallback to the given and random starts (seeds only)
    fails this test (a target with no clear seed is left without an answer).
    """
    model = build_model(spec.with_thumb_base(5.0, 7.0, 0.0, 50.0)).compile(scene=True)
    targets = ["index_tip", "index_pip", "middle_mcp", "ring_mcp", "little_tip"]
    seeded = run_kapandji(model, targets=targets, clinical=False)
    unseeded = run_kapandji(model, targets=targets, clinical=False, seeded=False)
    assert any(t.reached for t in unseeded.targets) and not all(
        t.reached for t in unseeded.targets
    ), "the base must split the targets for the test to mean anything"
    for a, b in zip(seeded.targets, unseeded.targets, strict=True):
        assert a.reached or not b.reached, a.site
        if a.reached:
            check = verify_contact(model, a.q, "thumb_pulp", a.site)
            assert check.reached(1e-3, 0.5e-3)
