"""Where the thumb's pulp goes on an object's surface, for the power grasps
(:mod:`mjhand.grasp.power`): each function takes the pulp positions (N, 3) of a grid of thumb
poses, hand frame [m], and gives each its nearest goal point on the object's near side and
the direction into the object there.
"""

from __future__ import annotations

import numpy as np

from mjhand.units import rad_from_deg

SECTOR_DEG = 45.0
"""The can's near side: within this of the direction toward the wrist and the palm's front."""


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
