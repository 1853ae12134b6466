"""The pads a pinch presses with, and what a solved pinch is.

Shared by the two-pad pinch (:mod:`mjhand.grasp.pinch.precision`) and the tripod
(:mod:`mjhand.grasp.pinch.tripod`). A pad is a site on the distal link of its chain (:data:`PADS`).
An object of a given radius rests on it with its centre (for a pen, its axis) one radius out
along the pad's outward normal (:func:`pad_centres`). The solvers take these points over a
:data:`STEP_DEG` grid of the chain's DoFs, by vectorised forward kinematics
(:mod:`mjhand.model.kinematics`). :class:`Pinch` is the answer;
:class:`~mjhand.grasp.errors.PinchError` says there is none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mjhand.grasp.errors import PinchError
from mjhand.model.geometry import Chain, HandGeometry
from mjhand.model.kinematics import chain_grid, expand_actuated, link_frames, times
from mjhand.names import ACTUATOR_NAMES
from mjhand.units import deg_from_rad, mm_from_m, rad_from_deg

STEP_DEG = 5.0
"""Grid step over the pads' DoFs [deg]: the thumb's pulp moves 2-4 mm a step."""
GAP_TOLERANCE = 0.006
"""Grid poses whose two sphere centres lie this close are candidates [m] (about one grid
step of the pulp); the refinement closes the rest."""

PADS = ("thumb_pulp", "index_tip_target", "middle_tip_target")
"""The pad sites a pinch may name: the thumb's pulp and the fingertip pads."""
TRIPOD = PADS
"""A tripod's pads, in this order: the thumb's pulp presses a pen against the index's and
the middle's fingertip pads."""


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


def pinch_actuators(geometry: HandGeometry, pads: tuple[str, ...]) -> tuple[str, ...]:
    """The actuators that move the chains of ``pads``, in actuator order."""
    chains = {chain_of(geometry, pad).name for pad in pads}
    joints = {j.name for c in geometry.chains if c.name in chains for j in c.joints}
    return tuple(a.name for a in geometry.actuators if a.joint in joints)


def rest_pose(geometry: HandGeometry, others: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """The actuated targets (7,) with the pads' at 0, and the joints (16,) they give [rad]."""
    u0 = np.array([others.get(a, 0.0) for a in ACTUATOR_NAMES])
    return u0, expand_actuated(geometry, u0)[0]


def expand(geometry: HandGeometry, u0: np.ndarray, pads, x: np.ndarray) -> np.ndarray:
    """The joints (16,) with the pads' actuators at ``x`` and the others at ``u0``."""
    index = {a: k for k, a in enumerate(ACTUATOR_NAMES)}
    u = u0.copy()
    u[[index[a] for a in pinch_actuators(geometry, tuple(pads))]] = x
    return expand_actuated(geometry, u)[0]


def pad_grids(geometry: HandGeometry, chains: list[Chain], pads, radius: float):
    """Per pad, its chain's :data:`STEP_DEG` grid, the axis points (or sphere centres) and
    the pad normals there (:func:`pad_centres`)."""
    grids, centres, normals = [], [], []
    for chain, pad in zip(chains, pads, strict=True):
        q, _ = chain_grid(geometry, chain, rad_from_deg(STEP_DEG))
        c, n = pad_centres(chain, pad, q, radius)
        grids.append(q)
        centres.append(c)
        normals.append(n)
    return grids, centres, normals


def angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angles between unit vectors, row by row [deg]."""
    return deg_from_rad(np.arccos(np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)))


def chain_of(geometry: HandGeometry, pad: str) -> Chain:
    """The chain whose distal link carries the pad site ``pad`` (one of :data:`PADS`)."""
    if pad not in PADS:
        raise PinchError(f"pinch pad {pad!r}: accepted: {', '.join(PADS)}")
    return geometry.chain(pad.split("_")[0])


def columns(geometry: HandGeometry, chain: Chain) -> list[int]:
    """The columns of ``chain``'s joints in the hand's joint vector (16,)."""
    return [geometry.joint_names.index(j.name) for j in chain.joints]


def pad_centres(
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
