"""The contact IK's tasks: the coupling rows are the model's own equality rows."""

import mink
import mujoco
import numpy as np

from mjhand.metrics.ik_tasks import CouplingTask
from mjhand.model.compiled import joint_couplings
from tests.conftest import assert_jacobian_matches_finite_differences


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
