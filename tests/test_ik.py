"""The contact IK: tendon-aware mink configuration, couplings, verification."""

import mink
import mujoco
import numpy as np
import pytest

from mjhand.errors import ModelError
from mjhand.metrics.ik import ContactIK, CouplingTask, joint_couplings, verify_contact
from mjhand.model.kinematics import sample_configurations

from conftest import assert_jacobian_matches_finite_differences


def _efc_equality(model, q):
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
    return data.efc_J.reshape(data.nefc, model.nv)[rows], data.efc_pos[rows]


def test_coupling_rows_are_the_models_equality_rows(hand, scene_model):
    """The IK's coupling rows equal the equality rows mj_forward builds (joint equalities
    and the thumb's tendon), row for row up to sign, in Jacobian and error, and match
    finite differences.

    Mutation checked: ``CouplingTask`` writing ``+ratio`` on the leader fails this test.
    """
    model = scene_model
    task = CouplingTask(model, joint_couplings(model))
    rng = np.random.default_rng(0)
    lo, hi = model.jnt_range.T
    for q in rng.uniform(lo, hi, size=(10, model.nq)):
        config = mink.Configuration(model, q)
        jacobian, error = task.compute_jacobian(config), task.compute_error(config)
        expected_jacobian, expected_error = _efc_equality(model, q)
        assert len(jacobian) == len(expected_jacobian) == model.neq
        for row, e in zip(expected_jacobian, expected_error, strict=True):
            # The same constraint may be written with either sign.
            matches = [
                k
                for k in range(len(jacobian))
                for sign in (1.0, -1.0)
                if np.allclose(sign * jacobian[k], row, atol=1e-12)
                and np.isclose(sign * error[k], e, atol=1e-12)
            ]
            assert len(matches) == 1, (row, e)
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
