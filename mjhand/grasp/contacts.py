"""What the hand's contacts on the object say: the force per chain, the side of the thumb.

:func:`hand_forces` sums the normal force the object takes from each chain (the four
fingers, the thumb, the palm, :data:`~mjhand.grasp.scenario.CHAINS`) and lists the thumb's
contacts with the side of its link that presses (:func:`contact_side`): ``palmar`` is a
thumb that opposes the fingers with its pad or the palmar surface of its phalanges.
:func:`chain_failure` holds the chains touching the object to the scenario's
``[contacts]``; :func:`touches_support` says whether the object rests on the table or the
floor.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from mjhand.grasp.scenario import CHAINS, Scenario
from mjhand.grasp.scene import Scene
from mjhand.units import rad_from_deg

TOUCH_FORCE = 0.05
"""A chain touches the object when it presses on it with more than this [N] (for the
scenario's ``[contacts]``): a graze of a few mN carries nothing; the lightest object, the
2.7 g table-tennis ball, weighs 0.026 N."""

SIDE_CONE_DEG = 60.0
"""Half-angle of the palmar and dorsal sectors of a link, seen along its axis."""
END_CONE_DEG = 15.0
"""A contact normal this close to the link's own axis presses on the end of the link."""
THUMB_SIDES = ("palmar", "dorsal", "lateral")
"""The values of a thumb contact's ``thumb_contact_side``."""


def contact_side(normal: np.ndarray, R_world_link: np.ndarray, palmar: np.ndarray) -> str:
    """Which side of a link an object presses on: ``palmar``, ``dorsal`` or ``lateral``.

    ``normal`` is the outward normal of the link's surface at the contact (from the link into
    the object, world frame); ``R_world_link`` the link body's orientation, whose x axis runs
    along the link; ``palmar`` the link's palmar direction in its body frame
    (:attr:`mjhand.model.geometry.Link.palmar`, the side its last joint flexes it toward).

    The rule, seen along the link's axis: the normal's component across the link is compared
    with the palmar direction. Within :data:`SIDE_CONE_DEG` of it the contact is ``palmar``,
    within that angle of its opposite ``dorsal``, in between ``lateral`` (the flanks). A
    normal within :data:`END_CONE_DEG` of the link's axis presses on the very end of the
    link, which faces neither way: ``lateral`` too. So the pulp, on the distal end cap but
    turned toward the palmar side, is ``palmar``; the nail side is ``dorsal``.
    """
    n = R_world_link.T @ np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    across = n - n[0] * np.array([1.0, 0.0, 0.0])
    if np.linalg.norm(across) < math.sin(rad_from_deg(END_CONE_DEG)):
        return "lateral"
    cos = float(across @ palmar) / float(np.linalg.norm(across) * np.linalg.norm(palmar))
    limit = math.cos(rad_from_deg(SIDE_CONE_DEG))
    if cos >= limit:
        return "palmar"
    if cos <= -limit:
        return "dorsal"
    return "lateral"


def hand_forces(
    data: mujoco.MjData, scene: Scene
) -> tuple[dict[str, int], dict[str, float], list[dict[str, Any]]]:
    """Hand-object contacts and normal force [N] per chain, and the thumb's contacts."""
    force = np.zeros(6)
    per_chain = dict.fromkeys(CHAINS, 0.0)
    count = dict.fromkeys(CHAINS, 0)
    thumb = []
    for i in range(data.ncon):
        contact = data.contact[i]
        g1, g2 = int(contact.geom1), int(contact.geom2)
        # MuJoCo's contact normal points from geom1 to geom2: make it point from the hand
        # geom into the object.
        normal = np.array(contact.frame[:3])
        if g1 in scene.object_geoms:
            g1, g2 = g2, g1
            normal = -normal
        if g2 not in scene.object_geoms or g1 not in scene.chain_of_geom:
            continue
        mujoco.mj_contactForce(scene.model, data, i, force)
        per_chain[scene.chain_of_geom[g1]] += float(force[0])
        count[scene.chain_of_geom[g1]] += 1
        if g1 in scene.thumb_link_of_geom:
            body, link, palmar = scene.thumb_link_of_geom[g1]
            R_world_link = data.xmat[body].reshape(3, 3)
            if scene.link_frames is not None:
                R_world_link = R_world_link @ scene.link_frames[g1]
            side = contact_side(normal, R_world_link, palmar)
            thumb.append(
                {"link": link, "thumb_contact_side": side, "normal_force_n": float(force[0])}
            )
    return count, per_chain, thumb


def chain_failure(s: Scenario, per_chain: dict[str, float]) -> str | None:
    """Why the chains touching the object are not the scenario's ``[contacts]``, or ``None``.

    A chain touches when it presses with more than :data:`TOUCH_FORCE`."""
    for chain in s.required:
        if per_chain[chain] <= TOUCH_FORCE:
            return (
                f"the {chain} does not touch the object ({per_chain[chain]:.2f} N); "
                f"required: {', '.join(s.required)}"
            )
    for chain in s.forbidden:
        if per_chain[chain] > TOUCH_FORCE:
            return (
                f"the {chain} touches the object ({per_chain[chain]:.2f} N); "
                f"forbidden in this grasp: {', '.join(s.forbidden)}"
            )
    return None


def touches_support(data: mujoco.MjData, scene: Scene) -> bool:
    for i in range(data.ncon):
        g1, g2 = int(data.contact[i].geom1), int(data.contact[i].geom2)
        if (g1 in scene.object_geoms and g2 in scene.support_geoms) or (
            g2 in scene.object_geoms and g1 in scene.support_geoms
        ):
            return True
    return False
