"""The ``home`` pose of a hand: the search of the thumb's joint space for the collision-free
pose beside the index that :func:`mjhand.model.mjcf.build_model` writes as the ``home``
keyframe (:func:`home_configuration`).

The extended thumb (every joint at 0, beside the palm in its first web space) is not the
home pose: with the fingers curled the index's distal phalanx meets the thumb's metacarpal
(the child hand: 1.7 mm deep), so from there the fingers could not close.
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.errors import HomePoseError
from mjhand.model.contacts import DistanceProbe, collision_pairs, pair_distances
from mjhand.model.geometry import HandGeometry
from mjhand.model.kinematics import chain_grid, expand_actuated, link_frames
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

HOME_STEP_DEG = 10.0
"""Grid step of the home pose search over the thumb's three DoFs [deg]."""
HOME_CLEARANCE_MM = 1.0
"""The least distance the home pose keeps between the thumb's geoms and the rest of the hand
[mm]."""
_HOME_OFFSET_MM = 5.0
"""How far beside the index's radial surface the home pose aims the pulp [mm]."""


def home_configuration(
    geometry: HandGeometry, model: mujoco.MjModel, probe: DistanceProbe | None = None
) -> np.ndarray:
    """Actuated joint angles of the ``home`` pose [rad], on the compiled hand (or scene).

    Fingers extended (0 deg). The thumb as near as it can be to resting beside the index,
    its pad toward the index's radial side, while at least 1 mm from every other geom both
    at home and with the four fingers fully flexed (so from home every finger can close
    without touching it). Found by a search of the thumb's joint space, whatever its axes:
    on a grid of its three DoFs, configurations are ranked by how far the pulp is from a
    point 5 mm beside the middle of the index's proximal phalanx plus how far the pad turns
    away from that point, and the best one MuJoCo finds clear is kept. A thumb base where no
    configuration clears the fist has no home pose (:class:`~mjhand.errors.HomePoseError`):
    that hand cannot close its fingers whatever its thumb does, and the thumb-base search
    fails the base. Fingers closer than 1 mm to each other when extended leave no home pose
    whatever the thumb base: the error names their closest pair.
    Only the hand's geoms count (a scene's floor does not). ``probe``: a
    :func:`thumb_probe` of this model, kept to save making one.
    """
    data = mujoco.MjData(model)
    thumb = geometry.chain("thumb")
    pairs, in_thumb = _hand_pairs(geometry, model)
    probe = probe or thumb_probe(geometry, model)
    names = [a.name for a in geometry.actuators]
    thumb_dofs = [names.index(n) for n in ("thumb_abd", "thumb_flex", "thumb_curl")]
    fingers = [names.index(f.name) for f in geometry.spec.fingers]
    margin = probe.distmax
    home = np.array([a.range[0] for a in geometry.actuators])
    fist = home.copy()
    fist[fingers] = [geometry.actuators[i].range[1] for i in fingers]
    # The pairs without the thumb do not depend on it: check them once, at home.
    data.qpos[:] = expand_actuated(geometry, home)[0]
    mujoco.mj_kinematics(model, data)
    others = [p for p in pairs if in_thumb[p.geom1] == in_thumb[p.geom2]]
    if others:
        _check_fingers_clear(geometry, model, data, others, margin)
    q_thumb, _ = chain_grid(geometry, thumb, rad_from_deg(HOME_STEP_DEG))
    joints = [j.name for j in thumb.joints]
    leaders = [joints.index(joint) for joint in _actuated_joints(geometry)]
    order = np.argsort(_home_cost(geometry, q_thumb), kind="stable")
    poses = {}
    for name, u in (("fist", fist), ("home", home)):
        batch = np.repeat(u[None], len(order), axis=0)
        batch[:, thumb_dofs] = q_thumb[order][:, leaders]
        poses[name] = (batch, expand_actuated(geometry, batch))
    # The fist rules out most configurations: check it first.
    for k in range(len(order)):
        if all(probe.measure(poses[n][1][k])[0] >= margin for n in ("fist", "home")):
            return poses["home"][0][k].copy()
    base = ", ".join(f"{v:g}" for v in geometry.spec.thumb.base_mm)
    raise HomePoseError(
        f"hand {geometry.spec.name!r}: no home pose with the thumb base ({base}) mm, "
        f"{geometry.spec.thumb.theta_z_deg:g} deg: at every thumb configuration (a "
        f"{HOME_STEP_DEG:g} deg grid) the thumb comes within {HOME_CLEARANCE_MM:g} mm of the "
        "palm or a finger, at rest or with the fingers flexed"
    )


def _check_fingers_clear(geometry, model, data, pairs, margin: float) -> None:
    """Raise :class:`~mjhand.errors.HomePoseError` naming the closest pair of ``pairs`` (the
    pairs without the thumb, at rest in ``data``) when it is within the home clearance."""
    distances = pair_distances(model, data, pairs, margin)
    j = int(np.argmin(distances))
    if distances[j] >= margin:
        return
    a, b = model.geom(pairs[j].geom1).name, model.geom(pairs[j].geom2).name
    mm = float(mm_from_m(distances[j]))
    raise HomePoseError(
        f"hand {geometry.spec.name!r}: no home pose, whatever the thumb base: with the fingers "
        f"extended {a} and {b} are {mm:.3f} mm apart; accepted: at least "
        f"{HOME_CLEARANCE_MM:g} mm (place the fingers farther apart or make them narrower)",
        fingers=(a, b, mm),
    )


def _hand_pairs(geometry: HandGeometry, model: mujoco.MjModel):
    """The collision pairs of the hand's own geoms, and per geom whether it is the thumb's."""
    thumb_bodies = {model.body(link.body).id for link in geometry.chain("thumb").links}
    hand = {g for g in range(model.ngeom) if model.geom_bodyid[g] != 0}
    pairs = [p for p in collision_pairs(model) if p.geom1 in hand and p.geom2 in hand]
    return pairs, [bool(model.geom_bodyid[g] in thumb_bodies) for g in range(model.ngeom)]


def thumb_probe(geometry: HandGeometry, model: mujoco.MjModel) -> DistanceProbe:
    """Distances between the thumb's geoms and the rest of the hand, within the home
    clearance (:data:`HOME_CLEARANCE_MM`)."""
    pairs, in_thumb = _hand_pairs(geometry, model)
    colliding = sorted({g for p in pairs for g in p})
    return DistanceProbe(
        model,
        m_from_mm(HOME_CLEARANCE_MM),
        between=([g for g in colliding if in_thumb[g]], [g for g in colliding if not in_thumb[g]]),
    )


def _actuated_joints(geometry: HandGeometry) -> list[str]:
    """The thumb joints its three actuators drive, in actuator order."""
    by_name = {a.name: a.joint for a in geometry.actuators}
    return [by_name[n] for n in ("thumb_abd", "thumb_flex", "thumb_curl")]


def _home_cost(geometry: HandGeometry, q_thumb: np.ndarray) -> np.ndarray:
    """Per thumb configuration: pulp-to-goal distance [m] plus 10 mm per unit of pad turn."""
    thumb, index = geometry.chain("thumb"), geometry.chain("index")
    k, pulp = thumb.site("thumb_pulp")
    distal = thumb.links[k]
    cap = np.array([distal.capsule_end, 0.0, 0.0])
    rot, pos = link_frames(thumb, q_thumb)[k]
    p_pulp = pos + rot @ pulp
    n_pulp = rot @ ((pulp - cap) / np.linalg.norm(pulp - cap))
    proximal = index.links[0]
    side = np.array([0.0, 1.0, 0.0])  # radial, toward the thumb, in the finger frame
    local = proximal.length / 2 * np.array([1.0, 0.0, 0.0])
    local = local + (proximal.radius + m_from_mm(_HOME_OFFSET_MM)) * side
    goal = proximal.pos + proximal.rot @ local
    to_goal = goal - p_pulp
    distance = np.linalg.norm(to_goal, axis=1)
    facing = np.einsum("ni,ni->n", n_pulp, to_goal) / np.maximum(distance, 1e-9)
    return distance + m_from_mm(10.0) * (1.0 - facing)
