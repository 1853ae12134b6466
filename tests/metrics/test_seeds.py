"""Seeds of the contact IK: the sampled grid is where MuJoCo puts the chain, candidates come
nearest first, and the seeded solver keeps the unseeded one's verdicts."""

import mujoco
import numpy as np
import pytest

from mjhand.metrics.ik import ContactIK, verify_contact
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.seeds import ChainGrid, SeedTable
from mjhand.model.compiled import joint_couplings
from mjhand.model.mjcf import build_model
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
