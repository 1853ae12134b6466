"""The repertoire's hook (mug), tripod (marker pen) and lateral pinch (card) on the default hand.

One check per scenario, without the torque bisections (about 1 to 2 s each). The mug and the
pen hold with the chains they name; the card's lateral pinch cannot be made on this hand,
and the tests pin down why: the thumb's pad never faces the radial side of the index.
"""

import mujoco
import numpy as np
import pytest

from mjhand.grasp.check import check_grasp
from mjhand.grasp.contacts import TOUCH_FORCE
from mjhand.grasp.protocol import MAX_SLIP, MAX_SLIP_DEG
from mjhand.grasp.scenario import load_scenario
from mjhand.model.geometry import pulp_direction
from mjhand.model.kinematics import expand_actuated, link_frames

GRID_DEG = 3.0
"""The reach grid of the card's comment: the thumb's joints (cmc_abd, cmc_flex, mcp; the ip
coupled) and the index flexion, each over its range (0..90 deg on the default hand)."""


@pytest.fixture(scope="module")
def results(hand):
    return {name: check_grasp(hand, name, torque_margin=False) for name in ("mug", "pen", "card")}


def _touches(result, chain):
    return result.per_chain_force_n[chain] > TOUCH_FORCE


def test_mug_hook_holds_on_the_three_fingers_through_the_handle(results):
    r = results["mug"]
    s = load_scenario("mug")
    assert s.required == ("index", "middle", "ring")
    assert s.forbidden == ("thumb", "palm")
    assert r.passed, r.failure
    assert r.held
    assert r.max_slip_mm < MAX_SLIP * 1000 and r.max_slip_deg < MAX_SLIP_DEG
    for chain in s.required:
        assert _touches(r, chain), (chain, r.per_chain_force_n)
    # Thumb free, nothing on the palm.
    assert r.per_chain_force_n["thumb"] == 0.0 and r.thumb_contacts == []
    assert not _touches(r, "palm")
    assert r.quality is not None and r.quality.epsilon_l1 > 0


def test_pen_tripod_holds_on_the_thumb_pad_and_two_fingertips(results):
    r = results["pen"]
    s = load_scenario("pen")
    assert s.required == ("thumb", "index", "middle")
    assert r.passed, r.failure
    assert r.held
    assert r.max_slip_mm < MAX_SLIP * 1000 and r.max_slip_deg < MAX_SLIP_DEG
    for chain in ("thumb", "index", "middle"):
        assert _touches(r, chain), (chain, r.per_chain_force_n)
    for chain in ("ring", "little", "palm"):
        assert not _touches(r, chain), (chain, r.per_chain_force_n)
    # The thumb presses with its pad, not its tip's end or its back.
    assert r.thumb_contacts and {c["thumb_contact_side"] for c in r.thumb_contacts} == {"palmar"}
    assert r.quality is not None and r.quality.epsilon_l1 > 0


def test_card_lateral_pinch_is_not_held_and_the_thumb_never_touches_with_its_pad(results):
    r = results["card"]
    s = load_scenario("card")
    assert s.required == ("thumb", "index")
    assert not r.held and not r.passed
    assert r.failure.startswith("slip ") and "(settle)" in r.failure
    assert r.max_slip_mm > 10.0
    # The thumb reaches the card only with the side of its distal phalanx.
    assert r.thumb_contacts
    assert all(c["thumb_contact_side"] != "palmar" for c in r.thumb_contacts)


def _pulp_against_index_middle(geometry, step_deg=GRID_DEG):
    """Thumb pulp and its normal over the thumb's joint grid, against the index middle
    phalanx over the index's flexion grid: per (thumb pose, index flexion), the angle between
    the pad's normal and the direction into the phalanx's radial face [deg], the pulp's gap
    to that face [mm] where it lies on it, and its distance to the face's middle (the
    Kapandji position 1 site) [mm]."""
    thumb, index = geometry.chain("thumb"), geometry.chain("index")

    def steps(joint):
        lo, hi = np.degrees(joint.range)
        return np.radians(np.arange(lo, hi + 1e-9, step_deg))

    grid = np.stack(np.meshgrid(*map(steps, thumb.joints[:3]), indexing="ij"), axis=-1)
    grid = grid.reshape(-1, 3)
    a = steps(index.joints[0])
    q = np.column_stack([grid, grid[:, 2] * geometry.spec.thumb.coupling_ip])
    rot, pos = link_frames(thumb, q)[2]
    pulp = pos + rot @ thumb.site("thumb_pulp")[1]
    normal = rot @ pulp_direction(thumb.links[2].palmar, geometry.spec.thumb.pulp_deg)
    ratios = {c.follower: c.ratio for c in geometry.couplings}
    flex = np.column_stack([a, a * ratios["index_pip"], a * ratios["index_dip"]])
    R, P = link_frames(index, flex)[1]
    middle = index.links[1]
    along, radial = R[:, :, 0], R[:, :, 1]
    rel = pulp[:, None, :] - P[None]
    s = np.einsum("nmk,mk->nm", rel, along)
    v = rel - np.clip(s, 0.0, middle.length)[..., None] * along[None]
    dist = np.linalg.norm(v, axis=2)
    on_face = (
        (np.einsum("nmk,mk->nm", v, radial) >= np.cos(np.radians(45.0)) * dist)
        & (s >= 0.0)
        & (s <= middle.length)
    )
    gap_mm = (dist - middle.radius) * 1000.0
    facing_deg = np.degrees(np.arccos(np.clip(-(normal @ radial.T), -1.0, 1.0)))
    site = P + along * middle.length / 2 + radial * middle.radius
    to_site_mm = np.linalg.norm(pulp[:, None, :] - site[None], axis=2) * 1000.0
    return grid, a, on_face & (np.abs(gap_mm) <= 1.0), facing_deg, to_site_mm


def test_the_thumb_pad_cannot_face_the_radial_side_of_the_index_middle_phalanx(hand):
    """The numbers of the card scenario's comment (3 deg grids, collisions ignored)."""
    _, _, touching, facing, to_site = _pulp_against_index_middle(hand.geometry)
    # The pulp does reach the radial face, but only with the pad turned away from it.
    assert touching.sum() == 289
    assert facing[touching].min() == pytest.approx(109.7, abs=0.1)
    assert facing[touching].max() == pytest.approx(124.7, abs=0.1)
    # Turned to face it within 45 deg, the pulp stays far from it.
    assert to_site[facing <= 45.0].min() == pytest.approx(39.4, abs=0.1)


def test_where_the_pulp_touches_the_radial_face_the_thumb_overlaps_the_hand(hand):
    """MuJoCo, the hand alone: each pulp-on-the-face pose of the grid is inside the hand."""
    geometry = hand.geometry
    grid, a, touching, _, _ = _pulp_against_index_middle(geometry)
    model = hand.compile(scene=False)
    data = mujoco.MjData(model)
    thumb = {model.body(b).id for b in ("thumb_metacarpal", "thumb_proximal", "thumb_distal")}
    adr = [model.jnt_qposadr[model.joint(n).id] for n in geometry.joint_names]
    overlaps = []
    for i, j in zip(*np.nonzero(touching), strict=True):
        u = np.array([a[j], 0.0, 0.0, 0.0, *grid[i]])
        data.qpos[:] = model.qpos0
        data.qpos[adr] = expand_actuated(geometry, u)[0]
        mujoco.mj_forward(model, data)
        deepest = 0.0
        for c in data.contact[: data.ncon]:
            if (model.geom_bodyid[c.geom1] in thumb) != (model.geom_bodyid[c.geom2] in thumb):
                deepest = min(deepest, c.dist)
        overlaps.append(-deepest * 1000.0)
    assert min(overlaps) == pytest.approx(2.4, abs=0.05)
