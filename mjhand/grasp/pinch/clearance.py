"""How far an object at a pinch stands from the hand.

The object is a sphere or a pen; the pen is taken as the capsule round it. Its distance is
measured to the links of the chains that hold it (each pad's own link left out: the object
rests on that one), and to the rest of the hand: the other fingers at their targets and the
palm (its prisms). The pinch solvers keep the object :data:`MIN_CLEARANCE` from the rest, and
out of the holding chains' other links.
"""

from __future__ import annotations

import numpy as np

from mjhand.grasp.pinch.pads import columns
from mjhand.model.geometry import Chain, HandGeometry
from mjhand.model.kinematics import link_frames
from mjhand.model.palm import point_distances, segment_distances

MIN_CLEARANCE = 0.001
"""The object stands at least this far from every part of the hand but the two pads [m]."""


def hand_clearance(
    geometry: HandGeometry,
    chains: list[Chain],
    qs: list[np.ndarray],
    q_rest: np.ndarray,
    centres: np.ndarray,
    radius: float,
    half: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Distances (N,) from a sphere at each of ``centres`` to the hand [m]: to the pads'
    chains at ``qs`` (N rows each) but their pad links, and to the rest of the hand (the
    other chains at ``q_rest``, the palm). With ``half`` (N, 3), a cylinder's
    half-axis: from the cylinder (as the capsule round it: its flat ends' rims lie inside)
    instead."""
    n = len(centres)
    own, rest = np.full(n, np.inf), np.full(n, np.inf)
    moving = {c.name: q for c, q in zip(chains, qs, strict=True)}
    links = []  # (ends a, b (N, 3), radius, on a pad's chain)
    for chain in geometry.chains:
        if chain.name in moving:
            frames, kept = link_frames(chain, moving[chain.name])[:-1], chain.links[:-1]
        else:
            frames, kept = link_frames(chain, q_rest[None, columns(geometry, chain)]), chain.links
        for link, (rot, pos) in zip(kept, frames, strict=True):
            a = np.broadcast_to(pos, (n, 3))
            b = a + np.broadcast_to(rot[:, :, 0] * link.capsule_end, (n, 3))
            links.append((a, b, link.radius, chain.name in moving))
    if half is None:
        for a, b, r, mine in links:
            d = _to_segment(centres, a, b) - r
            if mine:
                own = np.minimum(own, d)
            else:
                rest = np.minimum(rest, d)
    else:
        # All links at once: rows (link, object).
        a, b = (np.concatenate([v[k] for v in links]) for k in (0, 1))
        d = _segments(
            np.tile(centres - half, (len(links), 1)), np.tile(centres + half, (len(links), 1)), a, b
        )
        d = d.reshape(len(links), n) - np.array([v[2] for v in links])[:, None]
        on_pad = np.array([v[3] for v in links])
        own, rest = d[on_pad].min(axis=0), d[~on_pad].min(axis=0)
    if half is None:
        rest = np.minimum(rest, point_distances(geometry.palm, centres))
    else:
        rest = np.minimum(rest, segment_distances(geometry.palm, centres - half, centres + half))
    return own - radius, rest - radius


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(
        np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18),
        0.0,
        1.0,
    )
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)


def _segments(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Distances (N,) between the segments p1-q1 and p2-q2, row by row (none of zero
    length) [m] (Ericson, Real-Time Collision Detection, 5.1.9)."""
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, e = np.einsum("ij,ij->i", d1, d1), np.einsum("ij,ij->i", d2, d2)
    b, c = np.einsum("ij,ij->i", d1, d2), np.einsum("ij,ij->i", d1, r)
    f = np.einsum("ij,ij->i", d2, r)
    denom = a * e - b * b
    s = np.where(denom > 1e-18, np.clip((b * f - c * e) / np.maximum(denom, 1e-18), 0.0, 1.0), 0.0)
    t = (b * s + f) / e
    s = np.where(
        t < 0.0, np.clip(-c / a, 0.0, 1.0), np.where(t > 1.0, np.clip((b - c) / a, 0.0, 1.0), s)
    )
    t = np.clip(t, 0.0, 1.0)
    return np.linalg.norm(p1 + d1 * s[:, None] - p2 - d2 * t[:, None], axis=1)
