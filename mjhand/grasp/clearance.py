"""How far an object at a pinch stands from the hand.

The object is a sphere or a pen; the pen is taken as the capsule round it. Its distance is
measured to the links of the chains that hold it (each pad's own link left out: the object
rests on that one), and to the rest of the hand: the other fingers at their targets and the
palm's boxes. The pinch solvers keep the object :data:`MIN_CLEARANCE` from the rest, and
out of the holding chains' other links.
"""

from __future__ import annotations

import numpy as np

from mjhand.grasp.pads import columns
from mjhand.model.geometry import Chain, HandGeometry
from mjhand.model.kinematics import link_frames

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
    other chains at ``q_rest``, the palm's boxes). With ``half`` (N, 3), a cylinder's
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
        mine = np.array([v[3] for v in links])
        own, rest = d[mine].min(axis=0), d[~mine].min(axis=0)
    if half is None:
        for box in geometry.palm_boxes:
            outside = np.maximum(np.abs(centres - box.center) - box.half, 0.0)
            rest = np.minimum(rest, np.linalg.norm(outside, axis=1))
    else:
        rest = np.minimum(rest, _segment_to_boxes(centres - half, centres + half, geometry))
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


def _segment_to_boxes(p: np.ndarray, q: np.ndarray, geometry: HandGeometry) -> np.ndarray:
    """Distances (N,) from the segments p-q to the nearest palm box (0 inside) [m]. Along a
    segment the squared distance to a box is piecewise quadratic, its pieces split where
    the point crosses a face's plane: the least is at an end, or at a piece's vertex
    within the piece."""
    centre = np.array([box.center for box in geometry.palm_boxes])[None]  # (1, B, 3)
    half = np.array([box.half for box in geometry.palm_boxes])[None]
    p0, d = p[:, None, :] - centre, (q - p)[:, None, :]  # the segment, from each box's centre
    safe = np.where(np.abs(d) > 1e-15, d, 1e-15)
    cuts = np.clip(np.concatenate([(-half - p0) / safe, (half - p0) / safe], axis=2), 0.0, 1.0)
    edges = np.concatenate([np.zeros_like(cuts[..., :1]), np.sort(cuts, axis=2)], axis=2)
    edges = np.concatenate([edges, np.ones_like(edges[..., :1])], axis=2)  # (N, B, 8)

    def square(t: np.ndarray) -> np.ndarray:  # t (N, B, K) -> squared distances
        x = p0[:, :, None, :] + t[..., None] * d[:, :, None, :]
        return (np.maximum(np.abs(x) - half[:, :, None, :], 0.0) ** 2).sum(axis=3)

    lo, hi = edges[..., :-1], edges[..., 1:]
    x = p0[:, :, None, :] + ((lo + hi) / 2.0)[..., None] * d[:, :, None, :]
    outside = np.abs(x) > half[:, :, None, :]  # the faces a piece lies beyond
    face = np.sign(x) * half[:, :, None, :]
    dd = np.where(outside, d[:, :, None, :] ** 2, 0.0).sum(axis=3)
    dp = np.where(outside, (p0[:, :, None, :] - face) * d[:, :, None, :], 0.0).sum(axis=3)
    vertex = np.clip(-dp / np.maximum(dd, 1e-30), lo, hi)
    least = np.minimum(square(vertex).min(axis=2), square(edges).min(axis=2))
    return np.sqrt(least).min(axis=1)
