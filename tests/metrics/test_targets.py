"""Kapandji targets: the crease of a flexed joint, and its Jacobian in the contact IK."""

import mujoco
import numpy as np
import pytest

from mjhand.metrics.ik_tasks import ContactTask
from mjhand.metrics.targets import crease_offset, crease_point, target_point
from tests.conftest import assert_jacobian_matches_finite_differences

R = 7e-3


def _segment_distance(p, a, b):
    """Distance from point p to the segment a-b (all 2-D)."""
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def _capsule_gaps(q, r_p, r_d, point):
    """Signed gap of a crease point (distal frame, x and palmar) to both capsules [m].

    The proximal capsule runs 30 mm back from the joint along the proximal link, whose
    direction in the distal frame is (cos q, -sin q); the distal one 20 mm forward along x.
    """
    back = -0.03 * np.array([np.cos(q), -np.sin(q)])
    proximal = _segment_distance(point, back, np.zeros(2)) - r_p
    distal = _segment_distance(point, np.zeros(2), np.array([0.02, 0.0])) - r_d
    return proximal, distal


@pytest.mark.parametrize("q_deg", [5.0, 20.0, 45.0, 70.0, 90.0])
def test_equal_radii_crease_is_on_the_bisector(q_deg):
    """r / cos(q/2) from the joint axis, half-way between the two links' palmar sides."""
    q = np.radians(q_deg)
    along, palmar = crease_offset(np.array(q), R, R)
    assert np.hypot(along, palmar) == pytest.approx(R / np.cos(q / 2), rel=1e-12)
    # The bisector is turned q/2 back from the distal link's palmar side.
    assert np.arctan2(along, palmar) == pytest.approx(q / 2, rel=1e-12)


@pytest.mark.parametrize(("r_p", "r_d"), [(7.5e-3, 7e-3), (7e-3, 6.5e-3), (6e-3, 7e-3)])
@pytest.mark.parametrize("q_deg", [0.0, 3.0, 10.0, 30.0, 60.0, 90.0])
def test_crease_lies_on_both_surfaces(r_p, r_d, q_deg):
    """Unequal radii, small and large flexion: the point touches both capsules, enters none.

    Mutation checked: dropping the end-cap branch (always the offset lines' intersection)
    puts the point far outside both capsules at small flexion and fails here.
    """
    q = np.radians(q_deg)
    point = crease_offset(np.array(q), r_p, r_d)
    gaps = _capsule_gaps(q, r_p, r_d, point)
    assert min(gaps) == pytest.approx(0.0, abs=1e-9)
    assert max(gaps) == pytest.approx(0.0, abs=1e-9)


def test_crease_is_continuous_in_q():
    """No jump where the point passes from the end cap to the cylinder."""
    q = np.radians(np.linspace(0.0, 90.0, 9001))
    points = crease_point(q, 7.5e-3, 7e-3, np.array([0.0, 0.0, -1.0]))
    steps = np.linalg.norm(np.diff(points, axis=0), axis=1)
    assert steps.max() < 1e-5


def test_crease_target_moves_with_its_joint(scene_model):
    """The model's crease target for index_pip is the crease of that joint at any flexion."""
    model = scene_model
    data = mujoco.MjData(model)
    target = target_point(model, "index_pip_target")
    for q_deg in (0.0, 40.0, 90.0):
        data.qpos[:] = 0.0
        data.qpos[model.joint("index_pip").qposadr[0]] = np.radians(q_deg)
        mujoco.mj_forward(model, data)
        body = model.body("index_middle").id
        local = data.xmat[body].reshape(3, 3).T @ (target.position(model, data) - data.xpos[body])
        expected = crease_offset(np.radians(q_deg), 7.5e-3, 7e-3)
        np.testing.assert_allclose(local, [expected[0], 0.0, -expected[1]], atol=1e-12)


@pytest.mark.parametrize("target", ["middle_dip_target", "ring_pip_target", "index_tip_target"])
def test_contact_task_jacobian_matches_finite_differences(scene_model, target):
    """The moving crease's own motion is in the Jacobian.

    Mutation checked: leaving out the crease derivative term of TargetPoint.jacobian makes
    the PIP/DIP columns differ by up to ~7 mm/rad and fails here.
    """
    model = scene_model
    task = ContactTask(model, "thumb_pulp", target_point(model, target))
    rng = np.random.default_rng(3)
    lo, hi = model.jnt_range.T
    for q in rng.uniform(lo, hi, size=(5, model.nq)):
        assert_jacobian_matches_finite_differences(model, task, q)


def test_numpy_targets_equal_the_model_targets(hand, scene_model):
    """The search screen's targets (numpy FK) are where the IK's targets (MuJoCo) are."""
    from mjhand.metrics.targets import target_positions
    from mjhand.model.geometry import MOUNT_POS, MOUNT_ROT
    from mjhand.model.kinematics import sample_configurations

    names = tuple(f"{f}_{p}" for f in ("index", "little") for p in ("mcp", "pip", "dip", "tip"))
    q = sample_configurations(hand.geometry, 20, np.random.default_rng(5))
    numpy_targets = target_positions(hand.geometry, q, names)
    data = mujoco.MjData(scene_model)
    for n, row in enumerate(q):
        data.qpos[:] = row
        mujoco.mj_forward(scene_model, data)
        for name in names:
            world = target_point(scene_model, f"{name}_target").position(scene_model, data)
            hand_frame = MOUNT_ROT.T @ (world - MOUNT_POS)
            np.testing.assert_allclose(numpy_targets[name][n], hand_frame, atol=1e-9)
