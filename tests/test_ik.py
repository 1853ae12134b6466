"""The contact IK: tendon-aware mink configuration, couplings, verification."""

import mink
import mujoco
import numpy as np
import pytest

from mjhand.errors import ModelError
from mjhand.ik import ContactIK, TendonConfiguration, verify_contact
from mjhand.kinematics import sample_configurations

from conftest import assert_jacobian_matches_finite_differences


def _efc_equality(model, q):
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return data.efc_J.reshape(data.nefc, model.nv)[rows], data.efc_pos[rows]


def test_tendon_configuration_fixes_the_coupling_jacobian(hand, scene_model):
    """With mj_tendon in update, mink's coupling rows equal mj_forward's and finite differences."""
    model = scene_model
    task = mink.EqualityConstraintTask(model, cost=1.0)
    rng = np.random.default_rng(0)
    lo, hi = model.jnt_range.T
    for q in rng.uniform(lo, hi, size=(10, model.nq)):
        config = TendonConfiguration(model, q)
        jacobian, error = task.compute_jacobian(config), task.compute_error(config)
        expected_jacobian, expected_error = _efc_equality(model, q)
        np.testing.assert_allclose(jacobian, expected_jacobian, atol=1e-12)
        np.testing.assert_allclose(error, expected_error, atol=1e-12)
        # The thumb tendon row is (+ratio, -1) on (thumb_mcp, thumb_ip).
        row = jacobian[-1]
        assert row[model.joint("thumb_mcp").dofadr[0]] == pytest.approx(1.0)
        assert row[model.joint("thumb_ip").dofadr[0]] == pytest.approx(-1.0)
        assert_jacobian_matches_finite_differences(model, task, q)


def test_couple_and_verify(hand, scene_model):
    ik = ContactIK(scene_model)
    q = sample_configurations(hand.geometry, 5, np.random.default_rng(2))
    for row in q:
        np.testing.assert_allclose(ik.couple(row), row)
        check = verify_contact(scene_model, row, "thumb_pulp", "index_tip_target", ik.pairs)
        assert check.within_limits and check.coupling_error < 1e-9
    broken = q[0].copy()
    broken[scene_model.joint("index_pip").qposadr[0]] += 0.1
    assert ik.check(broken, "thumb_pulp", "index_tip_target").coupling_error == pytest.approx(0.1)


def test_verdict_checks_every_pair_of_the_hand(scene_model):
    """The verdict's pairs are all MuJoCo considers: thumb, finger against finger, palm."""
    ik = ContactIK(scene_model)
    names = {
        tuple(sorted((scene_model.geom(p.geom1).name, scene_model.geom(p.geom2).name)))
        for p in ik.pairs
    }
    assert ("index_distal_collision", "thumb_distal_collision") in names
    assert ("palm_little_collision", "thumb_distal_collision") in names
    assert ("index_distal_collision", "middle_distal_collision") in names
    assert ("palm_index_collision", "index_proximal_collision") not in names  # the hinge


def test_model_without_sites_is_refused():
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    with pytest.raises(ModelError, match="no site named 'thumb_pulp'"):
        ContactIK(model)
