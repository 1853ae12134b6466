"""The contact IK: couplings applied, verification, refused models."""

import mujoco
import numpy as np
import pytest

from mjhand.errors import ModelError
from mjhand.metrics.ik import ContactIK, verify_contact
from mjhand.model.kinematics import sample_configurations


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
