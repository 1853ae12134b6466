"""The refinement shared by the pinch solvers: from the best grid poses to the exact pinch.

The solvers' grids (:func:`mjhand.grasp.pinch.pads.pad_grids`) come within a grid step of a
pinch. :func:`refine` closes the rest by least squares (SLSQP) on the pads' actuators, from
the :data:`STARTS` most opposed grid poses (:func:`most_opposed`) in turn. It keeps the
clearances, makes the opposition as large as they allow, and stops at the first start that
reaches the pinch within :data:`EXACT`. :class:`Pose` is what it sees of a pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from mjhand.grasp.errors import PinchError
from mjhand.grasp.pinch.clearance import MIN_CLEARANCE
from mjhand.grasp.pinch.pads import columns, expand, pinch_actuators
from mjhand.names import ACTUATOR_NAMES
from mjhand.units import mm_from_m

EXACT = 1e-5
"""The refined pinch: the two centres within this [m] (a tripod: the thumb's point off the
fingers' line, the axis off tangent to each pad capsule)."""
STARTS = 8
"""Grid poses the refinement starts from, most opposed first, until one converges."""


@dataclass(frozen=True)
class Pose:
    """The object on the pads at one pose of the hand, as the refinement sees it."""

    miss: np.ndarray
    """What keeps the pads from the pinch: zero at it [m]."""
    opposition: float
    clearance: float
    own: float
    centre: np.ndarray
    between: np.ndarray | None = None
    """A tripod: the thumb's point's margins inside
    :data:`mjhand.grasp.pinch.tripod.BETWEEN` (>= 0 inside)."""
    axis: np.ndarray | None = None
    press: np.ndarray | None = None


def refine(geometry, chains, pads, u0, q_rest, starts, evaluator, what, ftol=1e-10):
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
            q_best[columns(geometry, chain)] = q
        x0 = np.array([q_best[column[a.joint]] for a in actuators])
        evaluate = evaluator(x0)
        seen: dict[bytes, Pose] = {}  # SLSQP asks for the objective and each constraint apart

        def state(x: np.ndarray, evaluate=evaluate, seen=seen) -> Pose:
            key = x.tobytes()
            if key not in seen:
                if len(seen) > 64:
                    seen.clear()
                seen[key] = evaluate(expand(geometry, u0, pads, x))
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


def most_opposed(ok: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """The :data:`STARTS` grid poses among ``ok`` with the largest ``angle``, in that order,
    ties in grid order."""
    candidates = np.flatnonzero(ok)
    return candidates[np.argsort(-angle[candidates], kind="stable")][:STARTS]
