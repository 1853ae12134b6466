"""A precision pinch solved for the hand at hand: where two pads face each other an object apart.

A pad-to-pad pinch (Feix: precision, pad opposition) depends on where the thumb sits. A pose
written for one thumb base misses the object at another: the thumb passes beside the ball.
So a pinch scenario states the two pads (``[pinch]`` in ``mjhand/data/grasps/<name>.toml``)
and the object's width between them, and :func:`solve_pinch` finds, on the hand it is given:

- the targets of the actuators that move the two pads (the thumb's three, the finger's one),
  where a sphere of that width touches both pads: its centre lies one radius out along
  each pad's surface normal (each pad site sits on its link's capsule, so the sphere is
  tangent to the capsule there), the two centres within
  :data:`~mjhand.grasp.pinch.pads.GAP_TOLERANCE`;
- among those poses, the one whose pads face each other most nearly (the pinch that needs
  the least friction), with the object :data:`~mjhand.grasp.pinch.clearance.MIN_CLEARANCE` or
  more from the other fingers at their given targets and the palm, and not into the pads'
  own other links;
- the object's centre, in the hand frame.

The grid is :data:`~mjhand.grasp.pinch.pads.STEP_DEG` on every DoF of the two chains (vectorised
forward kinematics, :mod:`mjhand.model.kinematics`); the best grid pose is then refined to
the exact pinch by least squares on the same actuators (:func:`mjhand.grasp.pinch.refine.refine`).
Everything is read from the hand's geometry, so a thumb base moved by the search gets its
own pinch.

A tripod (Feix: precision, pad opposition, the "tripod"; ``pads`` =
:data:`~mjhand.grasp.pinch.pads.TRIPOD`) holds a pen on three pads:
:func:`mjhand.grasp.pinch.tripod.solve_tripod` finds the same way (grids over the three chains,
then the refinement) the pose where the thumb's pad presses the pen between the index's
and the middle's, and the pen's axis, centre and orientation there. :func:`solve_pinch`
hands it a scenario's three pads.
"""

from __future__ import annotations

import numpy as np

from mjhand.grasp.errors import PinchError
from mjhand.grasp.pinch.clearance import MIN_CLEARANCE, hand_clearance
from mjhand.grasp.pinch.pads import (
    GAP_TOLERANCE,
    Pinch,
    angles,
    chain_of,
    columns,
    pad_centres,
    pad_grids,
    rest_pose,
)
from mjhand.grasp.pinch.refine import Pose, most_opposed, refine
from mjhand.grasp.pinch.tripod import solve_tripod
from mjhand.model.geometry import HandGeometry
from mjhand.units import mm_from_m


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
        pads: two pad sites (:data:`~mjhand.grasp.pinch.pads.PADS`) on different chains (a
            sphere), or the three :data:`~mjhand.grasp.pinch.pads.TRIPOD` pads (a cylinder:
            :func:`~mjhand.grasp.pinch.tripod.solve_tripod`).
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
    chains = [chain_of(geometry, pad) for pad in pads]
    u0, q_rest = rest_pose(geometry, others)
    grids, centres, normals = pad_grids(geometry, chains, pads, radius)
    d = np.linalg.norm(centres[0][:, None, :] - centres[1][None, :, :], axis=-1)
    i, j = np.nonzero(d < GAP_TOLERANCE)
    mid = (centres[0][i] + centres[1][j]) / 2.0
    own, clear = hand_clearance(geometry, chains, [grids[0][i], grids[1][j]], q_rest, mid, radius)
    angle = angles(normals[0][i], normals[1][j])
    ok = (clear > MIN_CLEARANCE) & (own > 0.0)
    if not ok.any():
        raise PinchError(
            f"pinch {pads[0]}-{pads[1]}: no pose brings the pads {mm_from_m(gap):.1f} mm apart "
            f"clear of the rest of the hand (closest {mm_from_m(d.min()):.1f} mm from it; "
            f"most clearance {mm_from_m(clear.max(initial=-np.inf)):.1f} mm)"
        )

    def evaluate(q: np.ndarray) -> Pose:
        ends = [
            pad_centres(ch, p, q[None, columns(geometry, ch)], radius)
            for ch, p in zip(chains, pads, strict=True)
        ]
        centre = (ends[0][0] + ends[1][0]) / 2.0
        qs = [q[None, columns(geometry, ch)] for ch in chains]
        own, clearance = hand_clearance(geometry, chains, qs, q_rest, centre, radius)
        return Pose(
            miss=(ends[0][0] - ends[1][0])[0],
            opposition=angles(ends[0][1], ends[1][1])[0],
            clearance=clearance[0],
            own=own[0],
            centre=centre[0],
        )

    # Refined from the grid poses, most opposed first: the pads as nearly face to face as
    # the exact pinch and the clearance allow.
    starts = [(grids[0][i[k]], grids[1][j[k]]) for k in most_opposed(ok, angle)]
    what = f"pinch {pads[0]}-{pads[1]}"
    pose, x = refine(geometry, chains, pads, u0, q_rest, starts, lambda x0: evaluate, what)
    return Pinch(
        targets=x,
        centre=pose.centre,
        clearance=float(pose.clearance),
        opposition_deg=float(pose.opposition),
    )
