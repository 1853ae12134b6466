"""Analytic forward kinematics against MuJoCo, the configuration sampler, and the joint-space
grid of a chain."""

import mujoco
import numpy as np

from mjhand.model.kinematics import (
    chain_grid,
    expand_actuated,
    grid_points,
    link_frames,
    sample_configurations,
    site_positions,
)

N_CONFIGS = 200


FK_TOL = 1e-6  # [m]


def test_sampler_stays_inside_limits_and_couplings(hand):
    geometry = hand.geometry
    q = sample_configurations(geometry, 2000, np.random.default_rng(0))
    lo = np.array([j.range[0] for j in geometry.joints])
    hi = np.array([j.range[1] for j in geometry.joints])
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    index = {n: i for i, n in enumerate(geometry.joint_names)}
    for c in geometry.couplings:
        np.testing.assert_allclose(q[:, index[c.follower]], c.ratio * q[:, index[c.leader]])
    for a in geometry.actuators:
        column = q[:, index[a.joint]]
        span = a.range[1] - a.range[0]
        assert column.min() < a.range[0] + 0.02 * span and column.max() > a.range[1] - 0.02 * span


def test_sampler_is_deterministic(hand):
    a = sample_configurations(hand.geometry, 10, np.random.default_rng(7))
    b = sample_configurations(hand.geometry, 10, np.random.default_rng(7))
    np.testing.assert_array_equal(a, b)


def test_fk_matches_mujoco(hand, scene_model):
    geometry = hand.geometry
    q = sample_configurations(geometry, N_CONFIGS, np.random.default_rng(1))
    fk = site_positions(geometry, q, frame="world")
    data = mujoco.MjData(scene_model)
    worst = 0.0
    for k in range(N_CONFIGS):
        data.qpos[:] = q[k]
        mujoco.mj_kinematics(scene_model, data)
        for name, positions in fk.items():
            worst = max(worst, float(np.abs(data.site(name).xpos - positions[k]).max()))
    assert worst <= FK_TOL, f"worst FK error {worst:.2e} m"


def test_fk_in_hand_frame_of_a_single_configuration(hand):
    geometry = hand.geometry
    q = np.zeros(len(geometry.joint_names))
    tips = site_positions(geometry, q, sites=("middle_tip",))
    finger = geometry.spec.finger("middle")
    np.testing.assert_allclose(
        tips["middle_tip"],
        np.array([finger.base_mm[0] + sum(finger.length_mm), finger.base_mm[1], finger.base_mm[2]])
        * 1e-3,
    )


def test_expand_actuated_applies_couplings(hand):
    geometry = hand.geometry
    u = np.radians([[10, 20, 30, 40, 50, 60, 70]])
    q = expand_actuated(geometry, u)[0]
    names = geometry.joint_names
    assert np.isclose(q[names.index("ring_dip")], np.radians(30))
    assert np.isclose(q[names.index("thumb_ip")], np.radians(70))
    assert np.isclose(q[names.index("thumb_cmc_flex")], np.radians(60))


def test_fk_fixture_sites_exist(hand):
    q = np.zeros(len(hand.geometry.joint_names))
    assert set(site_positions(hand.geometry, q)) == set(hand.geometry.site_names)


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


def test_the_cmc_order_turns_the_flexion_hinge_first_and_the_fk_follows_it(spec):
    # Axes with a home pose in either order (a thumb-axes candidate).
    from mjhand.model import build_model
    from mjhand.search.axis_space import AxisCandidate

    axes = ((-93.0, -80.0), (96.0, -6.0), (-50.0, 1.0), 60.0)
    tips = {}
    for order in ("abd_flex", "flex_abd"):
        hand = build_model(AxisCandidate(*axes, order).apply(spec))
        model = hand.compile(scene=True)
        thumb = [model.joint(j).name for j in range(model.njnt) if "thumb" in model.joint(j).name]
        first, second = ("cmc_abd", "cmc_flex")[:: 1 if order == "abd_flex" else -1]
        assert thumb == [f"thumb_{first}", f"thumb_{second}", "thumb_mcp", "thumb_ip"]
        assert [j.name for j in hand.geometry.chains[-1].joints] == thumb
        q = sample_configurations(hand.geometry, 50, np.random.default_rng(2))
        fk = site_positions(hand.geometry, q, frame="world")["thumb_tip"]
        data = mujoco.MjData(model)
        for k in range(len(q)):
            data.qpos[:] = q[k]
            mujoco.mj_kinematics(model, data)
            np.testing.assert_allclose(data.site("thumb_tip").xpos, fk[k], atol=FK_TOL)
        data.qpos[:] = 0.0
        data.qpos[model.joint("thumb_cmc_abd").qposadr[0]] = 1.0
        data.qpos[model.joint("thumb_cmc_flex").qposadr[0]] = 1.0
        mujoco.mj_kinematics(model, data)
        tips[order] = data.site("thumb_tip").xpos.copy()
    # The same two angles put the tip elsewhere: the order is a design variable.
    assert np.linalg.norm(tips["abd_flex"] - tips["flex_abd"]) > 5e-3
