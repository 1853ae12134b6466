"""The objects the grasp scenarios hold: MJCF files shipped in ``mjhand/data/objects``.

Each file is one body, ``object``, with its real mass and inertia and its collision geoms
(the ones with a ``contype``). :func:`object_extent` is the bounding box of those geoms,
the box the scene stands the object in.
"""

from __future__ import annotations

import mujoco
import numpy as np
from dm_control import mjcf

from mjhand import data as shipped


def object_names() -> list[str]:
    """Object files shipped in ``mjhand/data/objects``."""
    return shipped.names("objects")


def object_xml(name: str) -> str:
    """The MJCF text of the shipped object ``name``."""
    return shipped.read("objects", name)


def object_extent(obj: mjcf.RootElement, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World-axis bounding box of the object's collision geoms, rotated by ``R`` [m]."""
    model = mujoco.MjModel.from_xml_string(obj.to_xml_string(), obj.get_assets())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    corners: list[np.ndarray] = []
    for g in range(model.ngeom):
        if not model.geom_contype[g]:
            continue
        center, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        R_geom = data.geom_xmat[g].reshape(3, 3)
        for signs in np.ndindex(2, 2, 2):
            local = center + (np.array(signs) * 2 - 1) * half
            corners.append(R @ (data.geom_xpos[g] + R_geom @ local))
    points = np.array(corners)
    return points.min(axis=0), points.max(axis=0)
