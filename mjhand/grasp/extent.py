"""The hand measured in its own frame (body ``palm``), for the power grasps
(:mod:`mjhand.grasp.power`) and the described hands (:mod:`mjhand.grasp.described`): the
frame itself, the chain each body belongs to, the points bounding a geom, and the fingers'
MCPs, tips and palmar surfaces at the hand's home pose (:func:`hand_extent`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mjhand.names import CHAIN_BODIES, FINGERS


def hand_frame_of(data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """The hand frame (body ``palm``) in the world: its origin [m] and rotation."""
    return data.body("palm").xpos.copy(), data.body("palm").xmat.reshape(3, 3).copy()


def _corners(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> np.ndarray:
    """Points bounding geom ``g``, world frame: a mesh's vertices (its bounding box is in
    its inertial frame, turned from the hand's, and overhangs the shape), else the corners
    of its bounding box."""
    if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = model.geom_dataid[g]
        start, count = model.mesh_vertadr[mesh], model.mesh_vertnum[mesh]
        local = model.mesh_vert[start : start + count]
    else:
        centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        local = centre + (np.array(list(np.ndindex(2, 2, 2))) * 2 - 1) * half
    return data.geom_xpos[g] + local @ data.geom_xmat[g].reshape(3, 3).T


def chain_of_body(model: mujoco.MjModel) -> dict[int, str]:
    """Each chain link's body id and the chain it belongs to."""
    out = {}
    for chain, bodies in CHAIN_BODIES.items():
        for b in bodies:
            out[model.body(b).id] = chain
    return out


@dataclass(frozen=True)
class HandExtent:
    """The hand at home, hand frame [m]: the fingers' MCPs and tips (one row a finger, in
    the order of :data:`~mjhand.names.FINGERS`), and the lowest point of each of the palm's
    and the fingers' collision geoms and the foremost of each of the palm's."""

    mcp: np.ndarray
    tip: np.ndarray
    palm_z: list
    palm_x: list
    finger_z: list


def hand_extent(model: mujoco.MjModel, home: np.ndarray) -> HandExtent:
    """The hand ``model``'s MCPs, tips and palmar surfaces at its ``home`` qpos."""
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_forward(model, data)
    origin, R = hand_frame_of(data)

    def local(p):
        return (np.asarray(p) - origin) @ R

    mcp = np.array([local(data.xanchor[model.joint(f"{f}_mcp").id]) for f in FINGERS])
    tip = np.array([local(data.site(f"{f}_tip").xpos) for f in FINGERS])
    chain_of = chain_of_body(model)
    palm_z, palm_x, finger_z = [], [], []
    for g in range(model.ngeom):
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        if model.geom_bodyid[g] == 0:
            continue
        chain = chain_of.get(int(model.geom_bodyid[g]), "palm")
        corners = local(_corners(model, data, g))
        z = corners[:, 2].min()
        if chain == "palm":
            palm_z.append(z)
            palm_x.append(corners[:, 0].max())
        elif chain in FINGERS:
            finger_z.append(z)
    return HandExtent(mcp, tip, palm_z, palm_x, finger_z)
