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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from mjhand.errors import MjhandError
from mjhand.geometry import Chain, HandGeometry
from mjhand.kinematics import chain_grid, expand_actuated, link_frames, times
from mjhand.spec import ACTUATOR_NAMES
from mjhand.units import deg_from_rad, mm_from_m, rad_from_deg

STEP_DEG = 5.0
"""Grid step over the pads' DoFs [deg]: the thumb's pulp moves 2-4 mm a step."""
GAP_TOLERANCE = 0.006
"""Grid poses whose two sphere centres lie this close are candidates [m] (about one grid
step of the pulp); the refinement closes the rest."""
MIN_CLEARANCE = 0.001
"""The object stands at least this far from every part of the hand but the two pads [m]."""
EXACT = 1e-5
"""The refined pinch: the two centres within this [m]."""
STARTS = 8
"""Grid poses the refinement starts from, most opposed first, until one converges."""

PADS = ("thumb_pulp", "index_tip_target", "middle_tip_target")
"""The pad sites a pinch may name: the thumb's pulp and the fingertip pads."""


@dataclass(frozen=True)
class Pinch:
    """A pinch on one hand.

    Attributes:
        targets: the pads' actuators -> target [rad] (the others keep the scenario's).
        centre: the object's centre in the hand frame [m].
        clearance: the object's distance to the nearest part of the hand outside the pads'
            two chains (the other fingers, the palm) [m]; the pads' own other links may
            touch the object but not overlap it.
        opposition_deg: the angle between the two pad normals (180: face to face).
    """

    targets: dict[str, float]
    centre: np.ndarray
    clearance: float
    opposition_deg: float

    def as_dict(self) -> dict:
        return {
            "targets_deg": {a: round(float(deg_from_rad(v)), 2) for a, v in self.targets.items()},
            "centre_mm": [round(float(v), 2) for v in mm_from_m(self.centre)],
            "clearance_mm": round(float(mm_from_m(self.clearance)), 2),
            "opposition_deg": round(self.opposition_deg, 1),
        }


class PinchError(MjhandError):
    """No pose of the hand makes the pinch."""


def pinch_actuators(geometry: HandGeometry, pads: tuple[str, str]) -> tuple[str, ...]:
    """The actuators that move the chains of ``pads``, in actuator order."""
    chains = {_chain_of(geometry, pad).name for pad in pads}
    joints = {j.name for c in geometry.chains if c.name in chains for j in c.joints}
    return tuple(a.name for a in geometry.actuators if a.joint in joints)


def solve_pinch(
    geometry: HandGeometry,
    pads: tuple[str, str],
    gap: float,
    others: dict[str, float],
) -> Pinch:
    """The pinch of an object ``gap`` wide [m] between the two ``pads``.

    Args:
        geometry: the hand.
        pads: two pad sites (:data:`PADS`) on different chains.
        gap: the object's width between the pads [m] (a ball's diameter).
        others: the targets [rad] of the actuators that do not move the pads: where the rest
            of the hand stands during the pinch.

    Raises:
        PinchError: no pose brings the two pads an object apart clear of the rest of the hand.
    """
    radius = gap / 2.0
    chains = [_chain_of(geometry, pad) for pad in pads]
    names = pinch_actuators(geometry, pads)
    u0 = np.array([others.get(a, 0.0) for a in ACTUATOR_NAMES])
    q_rest = expand_actuated(geometry, u0)[0]

    # Each pad's candidate sphere centre over its chain's grid.
    grids, centres, normals = [], [], []
    for chain, pad in zip(chains, pads, strict=True):
        q, _ = chain_grid(geometry, chain, rad_from_deg(STEP_DEG))
        c, n = _pad_centres(chain, pad, q, radius)
        grids.append(q)
        centres.append(c)
        normals.append(n)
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
    # Refined on the actuators from the grid poses, most opposed first: the pads as nearly
    # face to face as the exact pinch and the clearance allow. The first start that
    # converges gives the pinch.
    index = {a: k for k, a in enumerate(ACTUATOR_NAMES)}
    actuators = [geometry.actuators[index[a]] for a in names]
    column = {name: k for k, name in enumerate(geometry.joint_names)}

    seen: dict[bytes, tuple] = {}  # SLSQP asks for the objective and each constraint apart

    def state(x: np.ndarray):
        key = x.tobytes()
        if key not in seen:
            seen.clear()
            seen[key] = _state(x)
        return seen[key]

    def _state(x: np.ndarray):
        u = u0.copy()
        u[[index[a] for a in names]] = x
        q = expand_actuated(geometry, u)[0]
        ends = [
            _pad_centres(ch, p, q[None, _columns(geometry, ch)], radius)
            for ch, p in zip(chains, pads, strict=True)
        ]
        centre = (ends[0][0] + ends[1][0]) / 2.0
        qs = [q[None, _columns(geometry, ch)] for ch in chains]
        own, clearance = _clearance(geometry, chains, qs, q_rest, centre, radius)
        return ends, centre[0], clearance[0], own[0]

    closest = (np.inf, 0.0)
    for best in np.flatnonzero(ok)[np.argsort(-angle[ok], kind="stable")][:STARTS]:
        q_best = q_rest.copy()
        for chain, q in zip(chains, (grids[0][i[best]], grids[1][j[best]]), strict=True):
            q_best[_columns(geometry, chain)] = q
        fit = minimize(
            lambda x: -_angle(*(e[1] for e in state(x)[0]))[0] / 180.0,
            np.array([q_best[column[a.joint]] for a in actuators]),
            method="SLSQP",
            bounds=[a.range for a in actuators],
            constraints=[
                {"type": "eq", "fun": lambda x: (state(x)[0][0][0] - state(x)[0][1][0])[0] / EXACT},
                {"type": "ineq", "fun": lambda x: (state(x)[2] - MIN_CLEARANCE) / EXACT},
                {"type": "ineq", "fun": lambda x: state(x)[3] / EXACT},
            ],
            options={"maxiter": 200, "ftol": 1e-10},
        )
        ends, centre, clearance, own = state(fit.x)
        miss = float(np.linalg.norm(ends[0][0] - ends[1][0]))
        if miss <= EXACT and clearance >= MIN_CLEARANCE - EXACT and own >= -EXACT:
            return Pinch(
                targets={a: float(v) for a, v in zip(names, fit.x, strict=True)},
                centre=centre,
                clearance=float(clearance),
                opposition_deg=float(_angle(ends[0][1], ends[1][1])[0]),
            )
        closest = min(closest, (miss, clearance))
    raise PinchError(
        f"pinch {pads[0]}-{pads[1]}: from {min(STARTS, int(ok.sum()))} starts the refinement "
        f"came {mm_from_m(closest[0]):.3f} mm short of the pinch at best "
        f"({mm_from_m(closest[1]):.2f} mm clear of the hand)"
    )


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
) -> tuple[np.ndarray, np.ndarray]:
    """Distances (N,) from a sphere at each of ``centres`` to the hand [m]: to the pads'
    chains at ``qs`` (N rows each) but their pad links, and to the rest of the hand (the
    other chains at ``q_rest``, the palm's boxes)."""
    n = len(centres)
    own, rest = np.full(n, np.inf), np.full(n, np.inf)
    moving = {c.name: q for c, q in zip(chains, qs, strict=True)}
    for chain in geometry.chains:
        if chain.name in moving:
            frames = link_frames(chain, moving[chain.name])[:-1]
            links = chain.links[:-1]
        else:
            frames, links = link_frames(chain, q_rest[None, _columns(geometry, chain)]), chain.links
        for link, (rot, pos) in zip(links, frames, strict=True):
            a = np.broadcast_to(pos, (n, 3))
            b = a + np.broadcast_to(rot[:, :, 0] * link.capsule_end, (n, 3))
            d = _to_segment(centres, a, b) - link.radius
            if chain.name in moving:
                own = np.minimum(own, d)
            else:
                rest = np.minimum(rest, d)
    for box in geometry.palm_boxes:
        outside = np.maximum(np.abs(centres - box.center) - box.half, 0.0)
        rest = np.minimum(rest, np.linalg.norm(outside, axis=1))
    return own - radius, rest - radius


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(
        np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18),
        0.0,
        1.0,
    )
    return np.linalg.norm(p - (a + t[:, None] * ab), axis=1)
