"""Signed distances between the hand's geoms, measured by MuJoCo's collision detection.

:func:`collision_pairs` lists the geom pairs MuJoCo's broad phase would test (contype /
conaffinity, no pair within one welded body, no parent-child pair unless one is welded to the
world,
explicit ``<exclude>``), and :func:`pair_distances` measures each with ``mj_geomDistance``:
negative values are penetration depths [m].
"""

from __future__ import annotations

import copy
from typing import NamedTuple

import mujoco
import numpy as np


class GeomPair(NamedTuple):
    geom1: int
    geom2: int


def collision_pairs(model: mujoco.MjModel) -> list[GeomPair]:
    """Geom pairs that MuJoCo's collision detection considers, in index order."""
    g1, g2 = np.triu_indices(model.ngeom, k=1)
    contype, conaffinity = model.geom_contype, model.geom_conaffinity
    keep = ((contype[g1] & conaffinity[g2]) | (contype[g2] & conaffinity[g1])) != 0
    b1, b2 = model.geom_bodyid[g1], model.geom_bodyid[g2]
    keep &= b1 != b2
    signature = (np.minimum(b1, b2).astype(np.int64) << 16) | np.maximum(b1, b2)
    excluded = {
        (min(a, b) << 16) | max(a, b)
        for a, b in zip(
            model.exclude_signature >> 16, model.exclude_signature & 0xFFFF, strict=True
        )
    }
    keep &= ~np.isin(signature, list(excluded))
    weld = model.body_weldid
    w1, w2 = weld[b1], weld[b2]
    keep &= w1 != w2
    if not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_FILTERPARENT:
        # MuJoCo skips parent-child pairs only when neither body is welded to the world.
        p1, p2 = weld[model.body_parentid[w1]], weld[model.body_parentid[w2]]
        keep &= ~((w1 != 0) & (w2 != 0) & ((w2 == p1) | (w1 == p2)))
    return [GeomPair(int(a), int(b)) for a, b in zip(g1[keep], g2[keep], strict=True)]


def pair_distances(
    model: mujoco.MjModel, data: mujoco.MjData, pairs: list[GeomPair], distmax: float
) -> np.ndarray:
    """Signed distance of each pair, capped at ``distmax`` [m] (needs ``mj_forward`` first)."""
    fromto = np.zeros(6)
    return np.array(
        [mujoco.mj_geomDistance(model, data, g1, g2, distmax, fromto) for g1, g2 in pairs]
    )


class DistanceProbe:
    """The smallest signed distance over all collision pairs, at MuJoCo's own speed.

    ``mj_collision`` on a private copy of the model whose collision geoms carry a margin of
    ``distmax``: every pair closer than that yields contacts whose ``dist`` is the pair's
    signed distance, the same value :func:`pair_distances` gets from ``mj_geomDistance``
    pair by pair from Python (a test holds them equal), without the Python loop. The shared
    model is not touched. With a convex mesh in a pair (the palm's prisms) the two agree to
    ``opt.ccd_tolerance`` within a few millimetres and to 1 % on a penetration's depth; keep
    ``distmax`` to a clearance, not a search radius.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        distmax: float,
        between: tuple[list[int], list[int]] | None = None,
    ):
        """``between``: two disjoint lists of colliding geoms; only pairs with one geom in
        each are measured (default: every pair MuJoCo considers)."""
        self.distmax = distmax
        self.model = copy.deepcopy(model)
        colliding = (self.model.geom_contype != 0) | (self.model.geom_conaffinity != 0)
        if between is not None:
            # Bits that make a geom of one list collide with the other list only.
            self.model.geom_contype[:] = 0
            self.model.geom_conaffinity[:] = 0
            for geoms, contype, conaffinity in ((between[0], 1, 2), (between[1], 2, 1)):
                self.model.geom_contype[geoms] = contype
                self.model.geom_conaffinity[geoms] = conaffinity
        self.model.geom_margin[colliding] = distmax
        self.model.geom_gap[:] = 0.0
        self.data = mujoco.MjData(self.model)

    def measure(self, qpos: np.ndarray) -> tuple[float, int, int]:
        """(smallest distance capped at ``distmax`` [m], geom1, geom2) at ``qpos``; the geoms
        are -1 when no pair is within ``distmax``."""
        self.data.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_collision(self.model, self.data)
        n = self.data.ncon
        if n == 0:
            return self.distmax, -1, -1
        dist = self.data.contact.dist[:n]
        k = int(np.argmin(dist))
        if dist[k] >= self.distmax:
            return self.distmax, -1, -1
        geom = self.data.contact.geom[k]
        return float(dist[k]), int(min(geom)), int(max(geom))
