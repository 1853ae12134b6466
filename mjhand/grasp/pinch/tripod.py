"""A tripod solved for the hand at hand: a pen on the thumb's pad and two fingertips.

A tripod (Feix: precision, pad opposition, the "tripod"; ``pads`` =
:data:`~mjhand.grasp.pinch.pads.TRIPOD`) holds a pen on three pads: :func:`solve_tripod` finds,
the way :func:`mjhand.grasp.pinch.precision.solve_pinch` finds a two-pad pinch (grids over the three
chains, then the refinement, :func:`mjhand.grasp.pinch.refine.refine`), the pose where the
thumb's pad presses the pen between the index's and the middle's, and the pen's axis,
centre and orientation there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjhand.grasp.errors import PinchError
from mjhand.grasp.pinch.clearance import MIN_CLEARANCE, hand_clearance
from mjhand.grasp.pinch.pads import (
    GAP_TOLERANCE,
    TRIPOD,
    Pinch,
    angles,
    chain_of,
    columns,
    expand,
    pad_centres,
    pad_grids,
    rest_pose,
)
from mjhand.grasp.pinch.refine import EXACT, Pose, most_opposed, refine
from mjhand.model.geometry import Chain, HandGeometry
from mjhand.model.kinematics import link_frames
from mjhand.units import mm_from_m

BETWEEN = (0.25, 0.75)
"""A tripod: where the thumb's point may lie along the fingers' line, as a fraction of the
way from the index's to the middle's: the middle half, so that each finger carries a share
of the thumb's press."""
TANGENT_STEPS = 6
"""Newton steps that make a tripod's axis tangent to the three pad capsules (from some
0.03 mm off, to 1e-12 m)."""
TRIPOD_FTOL = 1e-6
"""The tripod's refinement stops when the opposition gains less than this of 180 deg a step
(0.0002 deg): each of its evaluations solves the tangency, and 1e-10 (the sphere's) costs
several times the steps for nothing the grasp feels."""


def solve_tripod(
    geometry: HandGeometry,
    pads: tuple[str, ...],
    diameter: float,
    length: float,
    others: dict[str, float],
) -> Pinch:
    """A tripod: a pen (a cylinder ``diameter`` by ``length`` [m]) on the three pads.

    Each pad's candidate axis point lies one pen radius out along its normal (as a sphere's
    centre, :func:`~mjhand.grasp.pinch.pads.pad_centres`). The pen's axis is the line through the
    index's and the middle's points; the thumb's point must lie on it, in the middle half
    between them (:data:`BETWEEN`): the thumb presses the pen between the two fingers. Among
    those poses, the one where the thumb's pad faces the fingers' most nearly, the pen (its
    whole length) :data:`~mjhand.grasp.pinch.clearance.MIN_CLEARANCE` from the other fingers and
    the palm, not into the three chains' other links. The axis through the pad points passes
    a little inside a pad's capsule wherever it is not square to the pad's normal (by
    R (1 - cos a), R the pen's and the capsule's radii, a a few degrees: some 0.03 mm); the
    pen's axis is that line moved the least that makes it tangent to the three distal
    capsules (``_tangent_line``), so the pen rests on the three pads, within
    :data:`~mjhand.grasp.pinch.refine.EXACT`, beside the pad sites. Its centre is the point of that
    axis nearest the thumb's.

    Raises:
        PinchError: ``pads`` are not :data:`~mjhand.grasp.pinch.pads.TRIPOD`, or no pose makes the
            tripod.
    """
    if tuple(pads) != TRIPOD:
        raise PinchError(f"tripod pads {list(pads)!r}: accepted: {', '.join(TRIPOD)}")
    radius = diameter / 2.0
    chains = [chain_of(geometry, pad) for pad in pads]
    u0, q_rest = rest_pose(geometry, others)
    pen = _Pen(geometry, chains, pads, radius, length / 2.0, q_rest)
    grids, points, normals = pad_grids(geometry, chains, pads, radius)
    t, i, m, centre, axis = _thumb_between(points, diameter)
    starts = _clear_starts(pen, grids, normals, t, i, m, centre, axis)

    def from_start(x0: np.ndarray):
        return pen.evaluator(expand(geometry, u0, pads, x0))

    pose, x = refine(
        geometry, chains, pads, u0, q_rest, starts, from_start, "tripod", ftol=TRIPOD_FTOL
    )
    press = pose.press / np.linalg.norm(pose.press)
    return Pinch(
        targets=x,
        centre=pose.centre,
        clearance=float(pose.clearance),
        opposition_deg=float(pose.opposition),
        axis=pose.axis,
        R_hand_object=np.column_stack([press, np.cross(pose.axis, press), pose.axis]),
    )


def _thumb_between(points, diameter: float):
    """The grid poses whose thumb point lies on the line of the index's and the middle's
    points (within :data:`~mjhand.grasp.pinch.pads.GAP_TOLERANCE`), :data:`BETWEEN` them: the
    thumb's pose ``t``, the index's ``i`` and the middle's ``m`` (one entry a candidate), the
    pen's centre and axis there."""
    thumb, index, middle = points
    # Every (index, middle) pair k and thumb pose t: where the thumb's point falls along the
    # fingers' line (s, as a fraction of the way from the index) and how far off it.
    i, m = (g.ravel() for g in np.indices((len(index), len(middle))))
    span = middle[m] - index[i]
    width = np.linalg.norm(span, axis=1)
    axis = span / width[:, None]
    along = thumb @ axis.T - np.einsum("kj,kj->k", index[i], axis)[None]
    square = (thumb**2).sum(1)[:, None] - 2.0 * thumb @ index[i].T + (index[i] ** 2).sum(1)
    off = np.sqrt(np.maximum(square - along**2, 0.0))
    s = along / width[None]
    t, k = np.nonzero((off < GAP_TOLERANCE) & (s >= BETWEEN[0]) & (s <= BETWEEN[1]))
    if not len(t):
        raise PinchError(
            f"tripod: no pose puts the thumb's pad between the index's and the middle's on a "
            f"{mm_from_m(diameter):.1f} mm pen (closest {mm_from_m(off.min()):.1f} mm off "
            "their line)"
        )
    centre = index[i[k]] + along[t, k, None] * axis[k]
    return t, i[k], m[k], centre, axis[k]


def _clear_starts(pen: _Pen, grids, normals, t, i, m, centre, axis) -> list:
    """The refinement's starts: of the candidates (:func:`_thumb_between`), those whose pen
    is clear of the rest of the hand and of the chains' other links, the most opposed
    first (:func:`~mjhand.grasp.pinch.refine.most_opposed`)."""
    qs = [grids[0][t], grids[1][i], grids[2][m]]
    own, clear = hand_clearance(
        pen.geometry, pen.chains, qs, pen.q_rest, centre, pen.radius, pen.half * axis
    )
    angle = np.minimum(angles(normals[0][t], normals[1][i]), angles(normals[0][t], normals[2][m]))
    ok = (clear > MIN_CLEARANCE) & (own > 0.0)
    if not ok.any():
        raise PinchError(
            f"tripod: no pose puts the pen on the three pads clear of the rest of the hand "
            f"(most clearance {mm_from_m(clear.max()):.1f} mm)"
        )
    return [(grids[0][t[j]], grids[1][i[j]], grids[2][m[j]]) for j in most_opposed(ok, angle)]


@dataclass(frozen=True)
class _Pen:
    """A pen (``radius``, ``half`` its length [m]) on the pads of ``chains``, the hand's other
    joints at ``q_rest``: what the refinement evaluates at each pose."""

    geometry: HandGeometry
    chains: list[Chain]
    pads: tuple[str, ...]
    radius: float
    half: float
    q_rest: np.ndarray

    def points(self, q: np.ndarray):
        """The pads' axis points (one pen radius out) and their normals at the joints ``q``."""
        ends = [
            pad_centres(ch, p, q[None, columns(self.geometry, ch)], self.radius)
            for ch, p in zip(self.chains, self.pads, strict=True)
        ]
        return [e[0][0] for e in ends], [e[1] for e in ends]

    def evaluator(self, x0: np.ndarray):
        """The evaluation of a pose (:class:`~mjhand.grasp.pinch.refine.Pose`) for the refinement
        started at the joints ``x0``: the pen's axis tangent to the three distal capsules."""
        geometry, chains, radius, half = self.geometry, self.chains, self.radius, self.half
        capsules = [(ch, len(ch.links) - 1, ch.links[-1].radius + radius) for ch in chains]
        # The thumb's offset from the fingers' line, on two directions square to the
        # start's line (the offset itself is square to the line: two numbers, not three).
        start = self.points(x0)[0]
        basis = _square_to(start[2] - start[1])

        def evaluate(q: np.ndarray) -> Pose:
            (pt, pi, pm), (nt, ni, nm) = self.points(q)
            d = (pm - pi) / np.linalg.norm(pm - pi)
            rel = pt - pi
            s = float(rel @ d) / float(np.linalg.norm(pm - pi))
            offset = rel - (rel @ d) * d
            p, d = _tangent_line(pt, d, [_capsule(ch, q, geometry, k, r) for ch, k, r in capsules])
            c = p + ((pt - p) @ d) * d
            qs = [q[None, columns(geometry, ch)] for ch in chains]
            own, clearance = hand_clearance(
                geometry, chains, qs, self.q_rest, c[None], radius, (half * d)[None]
            )
            return Pose(
                miss=basis @ offset,
                opposition=min(angles(nt, ni)[0], angles(nt, nm)[0]),
                clearance=clearance[0],
                own=own[0],
                centre=c,
                between=np.array([s - BETWEEN[0], BETWEEN[1] - s]),
                axis=d,
                press=nt[0] - (nt[0] @ d) * d,
            )

        return evaluate


def _square_to(d: np.ndarray) -> np.ndarray:
    """Two unit rows (2, 3) square to ``d`` and to each other."""
    d = d / np.linalg.norm(d)
    e1 = np.cross(d, np.eye(3)[int(np.argmin(np.abs(d)))])
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(d, e1)])


def _capsule(chain: Chain, q: np.ndarray, geometry: HandGeometry, k: int, reach: float):
    """Link ``k``'s capsule axis (its two ends, hand frame) at the joints ``q`` (16,), and
    ``reach`` (how far a tangent pen's axis runs from it) [m]."""
    rot, pos = link_frames(chain, q[None, columns(geometry, chain)])[k]
    return pos[0], pos[0] + rot[0, :, 0] * chain.links[k].capsule_end, reach


def _line_to_segments(p: np.ndarray, d: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances (K, C) between the lines through ``p`` (K, 3) along the unit ``d`` (K, 3)
    and the segments ``a``-``b`` (C, 3 each)."""

    def square(v: np.ndarray) -> np.ndarray:  # v (K, C, 3): its part square to each line
        return v - np.einsum("kcj,kj->kc", v, d)[..., None] * d[:, None, :]

    w0 = square(a[None] - p[:, None, :])
    w1 = square(np.broadcast_to(b - a, w0.shape))
    t = np.clip(
        -np.einsum("kcj,kcj->kc", w0, w1) / np.maximum(np.einsum("kcj,kcj->kc", w1, w1), 1e-18),
        0.0,
        1.0,
    )
    return np.linalg.norm(w0 + t[..., None] * w1, axis=2)


def _tangent_line(p: np.ndarray, d: np.ndarray, capsules) -> tuple[np.ndarray, np.ndarray]:
    """The line nearest the one through ``p`` along ``d`` that runs each capsule's reach from
    its axis (tangent to the pen's cylinder there): :data:`TANGENT_STEPS` least-norm Newton
    steps on its four degrees of freedom (the point and the direction moved square to
    ``d``). Returns (its point nearest ``p``, its direction); the point NaN when they do not
    meet it within :data:`~mjhand.grasp.pinch.refine.EXACT`."""
    basis = _square_to(d)
    a, b, reach = (np.array(v) for v in zip(*capsules, strict=True))

    def line(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:  # z (K, 4)
        u = d + z[:, 2:] @ basis
        return p + z[:, :2] @ basis, u / np.linalg.norm(u, axis=1, keepdims=True)

    def residual(z: np.ndarray) -> np.ndarray:  # (K, capsules)
        return _line_to_segments(*line(z), a, b) - reach

    step = 1e-7
    z = np.zeros(4)
    for _ in range(TANGENT_STEPS):
        f = residual(np.vstack([z, z + step * np.eye(4)]))
        z = z - np.linalg.pinv(((f[1:] - f[0]) / step).T) @ f[0]
    o, u = (v[0] for v in line(z[None]))
    if np.abs(residual(z[None])).max() > EXACT:
        return np.full(3, np.nan), u
    return o + ((p - o) @ u) * u, u
