"""Where the thumb's pulp goes on an object's surface, for the power grasps
(:mod:`mjhand.grasp.power`): each function takes the pulp positions (N, 3) of a grid of thumb
poses, hand frame [m], and gives each its nearest goal point on the object's near side and
the direction into the object there; :func:`object_surface` picks the object's, and how deep
a point is inside it.
"""

from __future__ import annotations

import math

import numpy as np

from mjhand.names import FINGERS
from mjhand.units import rad_from_deg

SECTOR_DEG = 45.0
"""The can's near side: within this of the direction toward the wrist and the palm's front."""
INSET = 0.010
"""The thumb's pulp at least this far inside the phone's edges and the can's ends [m]."""


def cylinder_goal(pulp, c, axis, u, radius, span):
    """The nearest goal point of each pulp on the can's near sector (radius ``radius`` from
    the axis, ``span`` its (lo, hi) along the axis), and the direction into the can there."""
    w = np.cross(axis, u)
    rel = pulp - c
    t = np.clip(rel @ axis, *span)
    phi = np.arctan2(rel @ w, rel @ u)
    phi = np.clip(phi, -rad_from_deg(SECTOR_DEG), rad_from_deg(SECTOR_DEG))
    radial = np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * w
    return c + t[:, None] * axis + radius * radial, -radial


def sphere_goal(pulp, c, u, radius):
    """The nearest goal point of each pulp on the ball's near cap (within :data:`SECTOR_DEG`
    of ``u`` from its centre), and the direction into the ball there."""
    rel = pulp - c
    d = rel / np.maximum(np.linalg.norm(rel, axis=1), 1e-12)[:, None]
    across = d - np.outer(d @ u, u)
    norm = np.linalg.norm(across, axis=1)
    e = np.where(norm[:, None] > 1e-12, across / np.maximum(norm, 1e-12)[:, None], 0.0)
    phi = np.minimum(np.arccos(np.clip(d @ u, -1.0, 1.0)), rad_from_deg(SECTOR_DEG))
    radial = np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * e
    return c + radius * radial, -radial


def plane_goal(pulp, c, n, ex, ey, ax, ay, offset):
    """The nearest goal point of each pulp on a face of a box (the phone's screen): ``offset``
    along its normal ``n`` from the centre ``c``, within ``ax`` and ``ay`` (each (lo, hi)) along
    ``ex`` and ``ey``; and the direction into the box there."""
    rel = pulp - c
    a = np.clip(rel @ ex, *ax)
    b = np.clip(rel @ ey, *ay)
    goal = c + offset * n + a[:, None] * ex + b[:, None] * ey
    return goal, np.broadcast_to(-n, goal.shape)


def narrowed(points: np.ndarray, direction: np.ndarray, limits: tuple[float, float]):
    """``limits`` along ``direction`` narrowed to the span of ``points`` (the MCPs, from the
    object's centre) where they overlap it."""
    along = points @ direction
    lo, hi = max(limits[0], along.min()), min(limits[1], along.max())
    return (lo, hi) if lo < hi else limits


def object_surface(wrap: bool, ball: bool, size, centre, R_ho, mcp):
    """The object's surface, hand frame: ``goal(offset)``, the pulp's goal ``offset`` [m]
    outside it (a function of the pulps, as the goals above), and ``inside(points)``, how far
    each point is inside it [m] (negative: outside). A wrap's ball or can (a cylinder, its
    pulp :data:`INSET` inside its ends and between the MCPs along its axis) or a flat hold's
    box (its screen's goal :data:`INSET` inside its edges, between the middle's and the
    ring's MCP), of collision ``size`` at ``centre``, turned by ``R_ho``. Both read
    ``centre`` when called: lowered in place, the surface goes with it."""
    radius, half = float(size[0]), 0.0 if ball else float(size[1])
    if wrap and ball:
        u = np.array([-1.0, 0.0, -1.0]) / math.sqrt(2.0)

        def goal(offset):
            return lambda p: sphere_goal(p, centre, u, radius + offset)

        def inside(points):
            return np.linalg.norm(points - centre, axis=1) - radius
    elif wrap:
        axis = R_ho[:, 2]
        u = np.array([-1.0, 0.0, -1.0])
        u = u - (u @ axis) * axis
        u /= np.linalg.norm(u)
        span = narrowed(mcp - centre, axis, (INSET - half, half - INSET))

        def goal(offset):
            return lambda p: cylinder_goal(p, centre, axis, u, radius + offset, span)

        def inside(points):
            rel = points - centre
            along = rel @ axis
            radial = np.linalg.norm(rel - np.outer(along, axis), axis=1)
            return np.maximum(radial - radius, np.abs(along) - half)
    else:
        normal, thickness = R_ho[:, 2], float(size[2])
        half_x, half_y = float(size[0]) - INSET, float(size[1]) - INSET
        # The pad opposite the middle of the fingers' support: between the middle's and the
        # ring's lines (on the index's side a long hand's pad tilts the phone about it).
        middle = np.array([FINGERS.index("middle"), FINGERS.index("ring")])
        ax = narrowed(mcp[middle] - centre, R_ho[:, 0], (-half_x, half_x))
        ay = (-half_y, half_y)

        def goal(offset):
            return lambda p: plane_goal(
                p, centre, normal, R_ho[:, 0], R_ho[:, 1], ax, ay, thickness + offset
            )

        def inside(points):
            rel = (points - centre) @ R_ho
            return np.max(np.abs(rel) - size, axis=1)

    return goal, inside
