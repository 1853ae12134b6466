"""A precision pinch solved for the hand at hand: where two pads face each other an object apart.

A pad-to-pad pinch (Feix: precision, pad opposition) depends on where the thumb sits. A pose
written for one thumb base misses the object at another: the thumb passes beside the ball.
So a pinch scenario states the two pads (``[pinch]`` in ``mjhand/grasps/<name>.toml``) and
the object's width between them, and :func:`solve_pinch` finds, on the hand it is given:

- the targets of the actuators that move the two pads (the thumb's three, the finger's one),
  where a sphere of that width touches both pads: its centre lies one radius out along
  each pad's surface normal (each pad site sits on its link's capsule, so the sphere is
  tangent to the capsule there), the two centres within :data:`GAP_TOLERANCE`;
- among those poses, the one whose pads face each other most nearly (the pinch that needs
  the least friction), with the object :data:`MIN_CLEARANCE` or more from the other fingers
  at their given targets and the palm, and not into the pads' own other links;
- the object's centre, in the hand frame.

The grid is :data:`STEP_DEG` on every DoF of the two chains (vectorised forward kinematics,
:mod:`mjhand.kinematics`); the best grid pose is then refined to the exact pinch by least
squares on the same actuators. Everything is read from the hand's geometry, so a thumb base
moved by the search gets its own pinch.

A tripod (Feix: precision, pad opposition, the "tripod"; ``pads`` = :data:`TRIPOD`) holds a
pen on three pads: :func:`solve_tripod` finds the same way (grids over the three chains,
then the refinement) the pose where the thumb's pad presses the pen between the index's
and the middle's, and the pen's axis, centre and orientation there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from mjhand.errors import MjhandError
from mjhand.model.geometry import Chain, HandGeometry
from mjhand.model.kinematics import chain_grid, expand_actuated, link_frames, times
from mjhand.names import ACTUATOR_NAMES
from mjhand.units import deg_from_rad, mm_from_m, rad_from_deg

STEP_DEG = 5.0
"""Grid step over the pads' DoFs [deg]: the thumb's pulp moves 2-4 mm a step."""
GAP_TOLERANCE = 0.006
"""Grid poses whose two sphere centres lie this close are candidates [m] (about one grid
step of the pulp); the refinement closes the rest."""
MIN_CLEARANCE = 0.001
"""The object stands at least this far from every part of the hand but the two pads [m]."""
EXACT = 1e-5
"""The refined pinch: the two centres within this [m] (a tripod: the thumb's point off the
fingers' line, the axis off tangent to each pad capsule)."""
STARTS = 8
"""Grid poses the refinement starts from, most opposed first, until one converges."""

PADS = ("thumb_pulp", "index_tip_target", "middle_tip_target")
"""The pad sites a pinch may name: the thumb's pulp and the fingertip pads."""
TRIPOD = PADS
"""A tripod's pads, in this order: the thumb's pulp presses a pen against the index's and
the middle's fingertip pads."""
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


@dataclass(frozen=True)
class Pinch:
    """A pinch on one hand.

    Attributes:
        targets: the pads' actuators -> target [rad] (the others keep the scenario's).
        centre: the object's centre in the hand frame [m].
        clearance: the object's distance to the nearest part of the hand outside the pads'
            chains (the other fingers, the palm) [m]; the pads' own other links may
            touch the object but not overlap it.
        opposition_deg: the angle between the two pad normals (180: face to face); for a
            tripod, between the thumb's and the nearer finger's (the less opposed pair).
        axis: a tripod's pen axis (unit, hand frame, from the index's pad toward the
            middle's); ``None`` for a sphere.
        R_hand_object: a tripod's pen orientation in the hand frame: z along ``axis``, x the
            thumb's press on the pen (its pad normal, square to the axis); ``None`` for a
            sphere (the scenario's ``[object_pose]`` axes hold).
    """

    targets: dict[str, float]
    centre: np.ndarray
    clearance: float
    opposition_deg: float
    axis: np.ndarray | None = None
    R_hand_object: np.ndarray | None = None

    def as_dict(self) -> dict:
        out = {
            "targets_deg": {a: round(float(deg_from_rad(v)), 2) for a, v in self.targets.items()},
            "centre_mm": [round(float(v), 2) for v in mm_from_m(self.centre)],
            "clearance_mm": round(float(mm_from_m(self.clearance)), 2),
            "opposition_deg": round(self.opposition_deg, 1),
        }
        if self.axis is not None:
            out["axis"] = [round(float(v), 4) for v in self.axis]
        return out


class PinchError(MjhandError):
    """No pose of the hand makes the pinch."""


def pinch_actuators(geometry: HandGeometry, pads: tuple[str, ...]) -> tuple[str, ...]:
    """The actuators that move the chains of ``pads``, in actuator order."""
    chains = {_chain_of(geometry, pad).name for pad in pads}
    joints = {j.name for c in geometry.chains if c.name in chains for j in c.joints}
    return tuple(a.name for a in geometry.actuators if a.joint in joints)


def solve_pinch(
    geometry: HandGeometry,
    pads: tuple[str, ...],
    gap: float,
    others: dict[str, float],
    length: float = 0.0,
) -> Pinch:
    """The pinch of an object ``gap`` wide [m] between the ``pads``.

    Args:
        geometry: the hand.
        pads: two pad sites (:data:`PADS`) on different chains (a sphere), or the three
            :data:`TRIPOD` pads (a cylinder: :func:`solve_tripod`).
        gap: the object's width between the pads [m] (a ball's or a pen's diameter).
        others: the targets [rad] of the actuators that do not move the pads: where the rest
            of the hand stands during the pinch.
        length: a tripod's pen length [m].

    Raises:
        PinchError: no pose brings the pads an object apart clear of the rest of the hand.
    """
    if len(pads) == 3:
        return solve_tripod(geometry, pads, gap, length, others)
    radius = gap / 2.0
    chains = [_chain_of(geometry, pad) for pad in pads]
    u0, q_rest = _rest(geometry, others)
    grids, centres, normals = _pad_grids(geometry, chains, pads, radius)
    d = np.linalg.norm(centres[0][:, None, :] - centres[1][None, :, :], axis=-1)
    i, j = np.nonzero(d < GAP_TOLERANCE)
    mid = (centres[0][i] + centres[1][j]) / 2.0
    own, clear = _clearance(geometry, chains, [grids[0][i], grids[1][j]], q_rest, mid, radius)
    angle = _angle(normals[0][i], normals[1][j])
    ok = (clear > MIN_CLEARANCE) & (own > 0.0)
    if not ok.any():
        raise PinchError(
            f"pinch {pads[0]}-{pads[1]}: no pose brings the pads {mm_from_m(gap):.1f} mm apart "
            f"clear of the rest of the hand (closest {mm_from_m(d.min()):.1f} mm from it; "
            f"most clearance {mm_from_m(clear.max(initial=-np.inf)):.1f} mm)"
        )

    def evaluate(q: np.ndarray) -> _Pose:
        ends = [
            _pad_centres(ch, p, q[None, _columns(geometry, ch)], radius)
            for ch, p in zip(chains, pads, strict=True)
        ]
        centre = (ends[0][0] + ends[1][0]) / 2.0
        qs = [q[None, _columns(geometry, ch)] for ch in chains]
        own, clearance = _clearance(geometry, chains, qs, q_rest, centre, radius)
        return _Pose(
            miss=(ends[0][0] - ends[1][0])[0],
            opposition=_angle(ends[0][1], ends[1][1])[0],
            clearance=clearance[0],
            own=own[0],
            centre=centre[0],
        )

    # Refined from the grid poses, most opposed first: the pads as nearly face to face as
    # the exact pinch and the clearance allow.
    pose, x = _refine(
        geometry,
        chains,
        pads,
        u0,
        q_rest,
        [(grids[0][i[k]], grids[1][j[k]]) for k in _most_opposed(ok, angle)],
        lambda x0: evaluate,
        f"pinch {pads[0]}-{pads[1]}",
    )
    return Pinch(
        targets=x,
        centre=pose.centre,
        clearance=float(pose.clearance),
        opposition_deg=float(pose.opposition),
    )


def solve_tripod(
    geometry: HandGeometry,
    pads: tuple[str, ...],
    diameter: float,
    length: float,
    others: dict[str, float],
) -> Pinch:
    """A tripod: a pen (a cylinder ``diameter`` by ``length`` [m]) on the three pads.

    Each pad's candidate axis point lies one pen radius out along its normal (as a sphere's
    centre, :func:`_pad_centres`). The pen's axis is the line through the index's and the
    middle's points; the thumb's point must lie on it, in the middle half between them
    (:data:`BETWEEN`): the thumb presses the pen between the two fingers. Among those poses,
    the one where the thumb's pad faces the fingers' most nearly, the pen (its whole
    length) :data:`MIN_CLEARANCE` from the other fingers and the palm, not into the three
    chains' other links. The axis through the pad points passes a little inside a pad's
    capsule wherever it is not square to the pad's normal (by R (1 - cos a), R the pen's
    and the capsule's radii, a a few degrees: some 0.03 mm); the pen's axis is that line
    moved the least that makes it tangent to the three distal capsules
    (:func:`_tangent_line`), so the pen rests on the three pads, within :data:`EXACT`,
    beside the pad sites. Its centre is the point of that axis nearest the thumb's.

    Raises:
        PinchError: ``pads`` are not :data:`TRIPOD`, or no pose makes the tripod.
    """
    if tuple(pads) != TRIPOD:
        raise PinchError(f"tripod pads {list(pads)!r}: accepted: {', '.join(TRIPOD)}")
    radius, half = diameter / 2.0, length / 2.0
    chains = [_chain_of(geometry, pad) for pad in pads]
    u0, q_rest = _rest(geometry, others)
    grids, points, normals = _pad_grids(geometry, chains, pads, radius)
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
    qs = [grids[0][t], grids[1][i[k]], grids[2][m[k]]]
    own, clear = _clearance(geometry, chains, qs, q_rest, centre, radius, half * axis[k])
    angle = np.minimum(
        _angle(normals[0][t], normals[1][i[k]]), _angle(normals[0][t], normals[2][m[k]])
    )
    ok = (clear > MIN_CLEARANCE) & (own > 0.0)
    if not ok.any():
        raise PinchError(
            f"tripod: no pose puts the pen on the three pads clear of the rest of the hand "
            f"(most clearance {mm_from_m(clear.max()):.1f} mm)"
        )
    capsules = [(ch, len(ch.links) - 1, ch.links[-1].radius + radius) for ch in chains]

    def evaluator(x0: np.ndarray):
        # The thumb's offset from the fingers' line, on two directions square to the
        # start's line (the offset itself is square to the line: two numbers, not three).
        start = evaluate_points(x0)[0]
        basis = _square_to(start[2] - start[1])

        def evaluate(q: np.ndarray) -> _Pose:
            (pt, pi, pm), (nt, ni, nm) = evaluate_points(q)
            d = (pm - pi) / np.linalg.norm(pm - pi)
            rel = pt - pi
            s = float(rel @ d) / float(np.linalg.norm(pm - pi))
            offset = rel - (rel @ d) * d
            p, d = _tangent_line(pt, d, [_capsule(ch, q, geometry, k, r) for ch, k, r in capsules])
            c = p + ((pt - p) @ d) * d
            qs = [q[None, _columns(geometry, ch)] for ch in chains]
            own, clearance = _clearance(
                geometry, chains, qs, q_rest, c[None], radius, (half * d)[None]
            )
            return _Pose(
                miss=basis @ offset,
                opposition=min(_angle(nt, ni)[0], _angle(nt, nm)[0]),
                clearance=clearance[0],
                own=own[0],
                centre=c,
                between=np.array([s - BETWEEN[0], BETWEEN[1] - s]),
                axis=d,
                press=nt[0] - (nt[0] @ d) * d,
            )

        return evaluate

    def evaluate_points(q: np.ndarray):
        ends = [
            _pad_centres(ch, p, q[None, _columns(geometry, ch)], radius)
            for ch, p in zip(chains, pads, strict=True)
        ]
        return [e[0][0] for e in ends], [e[1] for e in ends]

    pose, x = _refine(
        geometry,
        chains,
        pads,
        u0,
        q_rest,
        [(grids[0][t[j]], grids[1][i[k[j]]], grids[2][m[k[j]]]) for j in _most_opposed(ok, angle)],
        lambda x0: evaluator(_expand(geometry, u0, pads, x0)),
        "tripod",
        ftol=TRIPOD_FTOL,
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


@dataclass(frozen=True)
class _Pose:
    """The object on the pads at one pose of the hand, as the refinement sees it."""

    miss: np.ndarray
    """What keeps the pads from the pinch: zero at it [m]."""
    opposition: float
    clearance: float
    own: float
    centre: np.ndarray
    between: np.ndarray | None = None
    """A tripod: the thumb's point's margins inside :data:`BETWEEN` (>= 0 inside)."""
    axis: np.ndarray | None = None
    press: np.ndarray | None = None


def _rest(geometry: HandGeometry, others: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """The actuated targets (7,) with the pads' at 0, and the joints (16,) they give [rad]."""
    u0 = np.array([others.get(a, 0.0) for a in ACTUATOR_NAMES])
    return u0, expand_actuated(geometry, u0)[0]


def _expand(geometry: HandGeometry, u0: np.ndarray, pads, x: np.ndarray) -> np.ndarray:
    """The joints (16,) with the pads' actuators at ``x`` and the others at ``u0``."""
    index = {a: k for k, a in enumerate(ACTUATOR_NAMES)}
    u = u0.copy()
    u[[index[a] for a in pinch_actuators(geometry, tuple(pads))]] = x
    return expand_actuated(geometry, u)[0]


def _pad_grids(geometry: HandGeometry, chains: list[Chain], pads, radius: float):
    """Per pad, its chain's :data:`STEP_DEG` grid, the axis points (or sphere centres) and
    the pad normals there (:func:`_pad_centres`)."""
    grids, centres, normals = [], [], []
    for chain, pad in zip(chains, pads, strict=True):
        q, _ = chain_grid(geometry, chain, rad_from_deg(STEP_DEG))
        c, n = _pad_centres(chain, pad, q, radius)
        grids.append(q)
        centres.append(c)
        normals.append(n)
    return grids, centres, normals


def _refine(geometry, chains, pads, u0, q_rest, starts, evaluator, what, ftol=1e-10):
    """Least squares on the pads' actuators from each start (per chain, its grid joints),
    in order, until one reaches the pinch: the pose's ``miss`` zero within :data:`EXACT`,
    the clearances kept, the opposition as large as they allow. ``evaluator(x0)`` gives
    the function of the joints (16,) the refinement from ``x0`` evaluates; ``ftol``,
    SLSQP's tolerance on the objective (the opposition / 180 deg).

    Returns:
        the pose reached and the pads' actuators -> target [rad].

    Raises:
        PinchError: no start reaches it (``what`` names the pinch: its closest miss).
    """
    names = pinch_actuators(geometry, tuple(pads))
    index = {a: k for k, a in enumerate(ACTUATOR_NAMES)}
    actuators = [geometry.actuators[index[a]] for a in names]
    column = {name: k for k, name in enumerate(geometry.joint_names)}
    starts = list(starts)
    closest = (np.inf, 0.0)
    for start in starts:
        q_best = q_rest.copy()
        for chain, q in zip(chains, start, strict=True):
            q_best[_columns(geometry, chain)] = q
        x0 = np.array([q_best[column[a.joint]] for a in actuators])
        evaluate = evaluator(x0)
        seen: dict[bytes, _Pose] = {}  # SLSQP asks for the objective and each constraint apart

        def state(x: np.ndarray, evaluate=evaluate, seen=seen) -> _Pose:
            key = x.tobytes()
            if key not in seen:
                if len(seen) > 64:
                    seen.clear()
                seen[key] = evaluate(_expand(geometry, u0, pads, x))
            return seen[key]

        constraints = [
            {"type": "eq", "fun": lambda x: state(x).miss / EXACT},
            {"type": "ineq", "fun": lambda x: (state(x).clearance - MIN_CLEARANCE) / EXACT},
            {"type": "ineq", "fun": lambda x: state(x).own / EXACT},
        ]
        if state(x0).between is not None:
            constraints.append({"type": "ineq", "fun": lambda x: state(x).between / EXACT})
        fit = minimize(
            lambda x: -state(x).opposition / 180.0,
            x0,
            method="SLSQP",
            bounds=[a.range for a in actuators],
            constraints=constraints,
            options={"maxiter": 200, "ftol": ftol},
        )
        pose = state(fit.x)
        miss = float(np.linalg.norm(pose.miss))
        inside = pose.between is None or bool((pose.between >= -EXACT).all())
        if (
            miss <= EXACT
            and pose.clearance >= MIN_CLEARANCE - EXACT
            and pose.own >= -EXACT
            and inside
            and bool(np.isfinite(pose.centre).all())
        ):
            return pose, {a: float(v) for a, v in zip(names, fit.x, strict=True)}
        closest = min(closest, (miss, pose.clearance))
    noun = what.split()[0]
    raise PinchError(
        f"{what}: from {len(starts)} starts the refinement came {mm_from_m(closest[0]):.3f} "
        f"mm short of the {noun} at best ({mm_from_m(closest[1]):.2f} mm clear of the hand)"
    )


def _most_opposed(ok: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """The :data:`STARTS` grid poses among ``ok`` with the largest ``angle``, in that order,
    ties in grid order."""
    candidates = np.flatnonzero(ok)
    return candidates[np.argsort(-angle[candidates], kind="stable")][:STARTS]


def _angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles between unit vectors, row by row [deg]."""
    return np.degrees(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))


def _chain_of(geometry: HandGeometry, pad: str) -> Chain:
    if pad not in PADS:
        raise PinchError(f"pinch pad {pad!r}: accepted: {', '.join(PADS)}")
    return geometry.chain(pad.split("_")[0])


def _columns(geometry: HandGeometry, chain: Chain) -> list[int]:
    return [geometry.joint_names.index(j.name) for j in chain.joints]


def _pad_centres(
    chain: Chain, pad: str, q: np.ndarray, radius: float
) -> tuple[np.ndarray, np.ndarray]:
    """Centres (N, 3) of a sphere of ``radius`` resting on the pad, and the pad's outward
    normals (N, 3), hand frame, for the chain's configurations ``q``."""
    k, local = chain.site(pad)
    link = chain.links[k]
    if pad == "thumb_pulp":
        # The pulp sits on the distal end cap: its normal is the cap's radius through it.
        cap = np.array([link.capsule_end, 0.0, 0.0])
        normal = (local - cap) / np.linalg.norm(local - cap)
    else:
        normal = link.palmar
    rot, pos = link_frames(chain, q)[k]
    n = times(rot, normal)
    return pos + times(rot, local) + radius * n, n


def _clearance(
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
            frames, kept = link_frames(chain, q_rest[None, _columns(geometry, chain)]), chain.links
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


def _square_to(d: np.ndarray) -> np.ndarray:
    """Two unit rows (2, 3) square to ``d`` and to each other."""
    d = d / np.linalg.norm(d)
    e1 = np.cross(d, np.eye(3)[int(np.argmin(np.abs(d)))])
    e1 /= np.linalg.norm(e1)
    return np.stack([e1, np.cross(d, e1)])


def _capsule(chain: Chain, q: np.ndarray, geometry: HandGeometry, k: int, reach: float):
    """Link ``k``'s capsule axis (its two ends, hand frame) at the joints ``q`` (16,), and
    ``reach`` (how far a tangent pen's axis runs from it) [m]."""
    rot, pos = link_frames(chain, q[None, _columns(geometry, chain)])[k]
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
    meet it within :data:`EXACT`."""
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
