"""Coupling ratios other than 1:1, end to end: a hand whose PIP follows its MCP at 0.8, its
DIP at 0.6 and whose thumb IP follows the thumb MCP at 1.2. Every ratio below is written
here as a number, not read back from the code under test: a swapped joint1/joint2, a
dropped ratio or a wrong sign anywhere fails one of these tests."""

import dataclasses
import json

import mink
import mujoco
import numpy as np
import pytest

from mjhand.build import step_check
from mjhand.metrics.ik import ContactIK
from mjhand.metrics.ik_tasks import CouplingTask
from mjhand.metrics.kapandji import run_kapandji
from mjhand.model.compiled import joint_couplings
from mjhand.model.kinematics import sample_configurations, site_positions
from mjhand.model.mjcf import build_model
from mjhand.names import FINGERS
from mjhand.spec import Range, parse_spec, spec_toml

PIP, DIP, IP = 0.8, 0.6, 1.2


@pytest.fixture(scope="module")
def coupled(spec):
    """The default hand with PIP 0.8, DIP 0.6 and thumb IP 1.2 (the IP's range widened to
    [0, 108] deg so that 1.2 x 90 fits), read back through the spec parser. Its less curled
    fist leaves the thumb no home pose at the paper's base (12, 2, -5) mm, 45 deg, so the
    thumb sits 7 mm further toward the wrist, at (5, 2, -5) mm, where it has one."""
    fingers = tuple(
        dataclasses.replace(f, coupling=f.coupling._replace(pip=PIP, dip=DIP)) for f in spec.fingers
    )
    thumb = dataclasses.replace(
        spec.thumb,
        coupling_ip=IP,
        range_deg=spec.thumb.range_deg._replace(ip=Range(0.0, 108.0)),
    )
    thumb = dataclasses.replace(thumb, base_mm=(5.0, 2.0, -5.0))
    text = spec_toml(dataclasses.replace(spec, name="coupled_hand", fingers=fingers, thumb=thumb))
    hand = build_model(parse_spec(text, source="coupled.toml"))
    return hand, hand.compile(scene=True)


def _qadr(model, joint: str) -> int:
    return int(model.jnt_qposadr[model.joint(joint).id])


def _dof(model, joint: str) -> int:
    return int(model.jnt_dofadr[model.joint(joint).id])


def test_the_mjcf_holds_each_ratio_on_the_right_joints(coupled):
    """Joint equalities: joint1 the follower, joint2 the MCP, polycoef (0, ratio, 0, 0, 0);
    the thumb tendon: coef 1.2 on thumb_mcp and -1 on thumb_ip, held at zero length.

    Mutations checked: ``polycoef=[0.0, 1.0, ...]`` (ratio dropped) and joint1/joint2
    swapped in ``mjhand.model.mjcf``, and ``coef=-coupling.ratio`` on the tendon's leader: each
    fails this test.
    """
    _, m = coupled
    equalities = {m.equality(i).name: i for i in range(m.neq)}
    for finger in FINGERS:
        for joint, ratio in (("pip", PIP), ("dip", DIP)):
            i = equalities[f"{finger}_{joint}_coupling"]
            assert m.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT
            assert m.joint(m.eq_obj1id[i]).name == f"{finger}_{joint}"
            assert m.joint(m.eq_obj2id[i]).name == f"{finger}_mcp"
            np.testing.assert_allclose(m.eq_data[i, :5], [0.0, ratio, 0.0, 0.0, 0.0])
    i = equalities["thumb_ip_coupling"]
    assert m.eq_type[i] == mujoco.mjtEq.mjEQ_TENDON
    tendon = m.eq_obj1id[i]
    adr, num = m.tendon_adr[tendon], m.tendon_num[tendon]
    coefs = {
        m.joint(j).name: float(c)
        for j, c in zip(m.wrap_objid[adr : adr + num], m.wrap_prm[adr : adr + num], strict=True)
    }
    assert coefs == {"thumb_mcp": pytest.approx(IP), "thumb_ip": pytest.approx(-1.0)}
    np.testing.assert_allclose(m.eq_data[i, :5], 0.0)


def test_fk_and_the_models_constraints_agree_on_the_ratios(coupled):
    """Configurations from the actuated DoFs (``expand_actuated``) put each follower at its
    ratio; MuJoCo sees them as satisfying every equality (zero residual) and puts every site
    where the numpy FK does.

    Mutation checked: ``expand_actuated`` writing ``-coupling.ratio`` (wrong sign), or the
    MJCF's ratio dropped (see above), fail the residual.
    """
    hand, m = coupled
    geometry = hand.geometry
    q = sample_configurations(geometry, 50, np.random.default_rng(4))
    for finger in FINGERS:
        mcp = q[:, _qadr(m, f"{finger}_mcp")]
        np.testing.assert_allclose(q[:, _qadr(m, f"{finger}_pip")], PIP * mcp)
        np.testing.assert_allclose(q[:, _qadr(m, f"{finger}_dip")], DIP * mcp)
    np.testing.assert_allclose(q[:, _qadr(m, "thumb_ip")], IP * q[:, _qadr(m, "thumb_mcp")])
    fk = site_positions(geometry, q, frame="world")
    data = mujoco.MjData(m)
    for k in range(len(q)):
        data.qpos[:] = q[k]
        mujoco.mj_forward(m, data)
        rows = data.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        assert rows.sum() == 9 and np.abs(data.efc_pos[rows]).max() < 1e-12
        for name, positions in fk.items():
            np.testing.assert_allclose(data.site(name).xpos, positions[k], atol=1e-6)


def test_the_simulated_hand_moves_its_followers_at_their_ratios(coupled):
    """Driven by its 7 actuators (the step check's 2 s of Halton controls), every follower
    stays within the step check's tolerance of ratio x leader; and driving one finger to
    60 deg puts its PIP near 48 and its DIP near 36 deg.

    Mutation checked: the MJCF's polycoef ratio dropped to 1.0 fails both (PIP at 60 deg).
    """
    hand, m = coupled
    check = step_check(hand, m)
    assert check.passed, check
    data = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, data, m.key("home").id)
    data.ctrl[m.actuator("middle").id] = np.radians(60.0)
    for _ in range(500):
        mujoco.mj_step(m, data)
    angles = [np.degrees(data.qpos[_qadr(m, f"middle_{j}")]) for j in ("mcp", "pip", "dip")]
    np.testing.assert_allclose(angles, [60.0, 48.0, 36.0], atol=1.5)


def test_the_ik_couples_with_each_ratio_and_its_jacobian(coupled):
    """``joint_couplings`` lists (follower, leader, ratio) for all nine; ``couple`` applies them;
    the IK's coupling rows are (+1 follower, -ratio leader): -0.8 and -0.6 on the finger
    MCPs, -1.2 on thumb_mcp for the tendon.

    Mutation checked: ``joint_couplings`` reading the tendon's ratio from the follower's coef
    (``key=lambda jc: jc[1] > 0``) fails this test.
    """
    _, m = coupled
    expected = {
        (_qadr(m, f"{f}_{j}"), _qadr(m, f"{f}_mcp"), r)
        for f in FINGERS
        for j, r in (("pip", PIP), ("dip", DIP))
    } | {(_qadr(m, "thumb_ip"), _qadr(m, "thumb_mcp"), IP)}
    got = {(int(f), int(ld), round(float(r), 12)) for f, ld, r in joint_couplings(m)}
    assert got == expected
    ik = ContactIK(m)
    q = m.key("home").qpos.copy()
    q[_qadr(m, "ring_mcp")] = np.radians(50.0)
    q[_qadr(m, "thumb_mcp")] = np.radians(40.0)
    coupled_q = ik.couple(q)
    assert np.degrees(coupled_q[_qadr(m, "ring_pip")]) == pytest.approx(40.0)
    assert np.degrees(coupled_q[_qadr(m, "ring_dip")]) == pytest.approx(30.0)
    assert np.degrees(coupled_q[_qadr(m, "thumb_ip")]) == pytest.approx(48.0)
    task = CouplingTask(m, joint_couplings(m))
    jacobian = task.compute_jacobian(mink.Configuration(m, coupled_q))
    assert jacobian.shape == (9, m.nv)
    rows = {}
    for row in jacobian:
        nonzero = {k: row[k] for k in np.flatnonzero(np.abs(row) > 1e-12)}
        rows[frozenset(nonzero)] = nonzero
    for finger in FINGERS:
        for joint, ratio in (("pip", PIP), ("dip", DIP)):
            follower, leader = _dof(m, f"{finger}_{joint}"), _dof(m, f"{finger}_mcp")
            row = rows[frozenset((follower, leader))]
            assert row[follower] == pytest.approx(1.0) and row[leader] == pytest.approx(-ratio)
    row = rows[frozenset((_dof(m, "thumb_mcp"), _dof(m, "thumb_ip")))]
    assert row[_dof(m, "thumb_ip")] == pytest.approx(1.0)
    assert row[_dof(m, "thumb_mcp")] == pytest.approx(-IP)


def test_a_kapandji_replay_on_the_coupled_hand(coupled):
    """Two Kapandji targets on the coupled hand: the solved poses hold each ratio, and the
    JSON's leader angles, with the followers set here at 0.8, 0.6 and 1.2, give the same
    error and distance in a fresh MjData.

    Mutation checked: ``ContactIK.couple`` writing ``-ratio * q[leader]`` fails this test.
    """
    _, m = coupled
    result = run_kapandji(m, targets=["index_tip", "middle_pip"], clinical=False)
    ik = ContactIK(m)
    for row, target in zip(result.as_dict()["targets"], result.targets, strict=True):
        row = json.loads(json.dumps(row))
        finger = row["finger"]
        mcp = target.q[_qadr(m, f"{finger}_mcp")]
        assert target.q[_qadr(m, f"{finger}_pip")] == pytest.approx(PIP * mcp, abs=1e-9)
        assert target.q[_qadr(m, f"{finger}_dip")] == pytest.approx(DIP * mcp, abs=1e-9)
        thumb_mcp = target.q[_qadr(m, "thumb_mcp")]
        assert target.q[_qadr(m, "thumb_ip")] == pytest.approx(IP * thumb_mcp, abs=1e-9)
        q = m.key("home").qpos.copy()
        for joint, value in zip(("cmc_abd", "cmc_flex", "mcp"), row["q_thumb_deg"], strict=True):
            q[_qadr(m, f"thumb_{joint}")] = np.radians(value)
        q[_qadr(m, "thumb_ip")] = IP * q[_qadr(m, "thumb_mcp")]
        leader = np.radians(row["q_finger_deg"])
        q[_qadr(m, f"{finger}_mcp")] = leader
        q[_qadr(m, f"{finger}_pip")] = PIP * leader
        q[_qadr(m, f"{finger}_dip")] = DIP * leader
        check = ik.check(q, "thumb_pulp", f"{finger}_{row['position']}_target")
        assert check.coupling_error < 1e-6
        assert check.error * 1e3 == pytest.approx(target.error_mm, abs=0.01)
        assert check.min_distance * 1e3 == pytest.approx(target.min_distance_mm, abs=0.01)
    assert any(t.q_finger_deg > 10.0 for t in result.targets), "no finger flexed: vacuous"
