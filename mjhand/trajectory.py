"""Time profiles shared by the scripted motions (gesture playback, the grasp protocol)."""

from __future__ import annotations

import numpy as np


def min_jerk(s: float) -> float:
    """The minimum-jerk profile 10 s^3 - 15 s^4 + 6 s^5 at ``s`` in [0, 1] (clipped)."""
    s = min(max(float(s), 0.0), 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def min_jerk_many(x: np.ndarray) -> np.ndarray:
    """:func:`min_jerk` at each ``x``, one at a time: numpy's powers differ from Python's in
    the last bit, and a grasp is chaotic enough to show it (the can's slip peak 1.686 mm
    instead of 1.659)."""
    return np.array([min_jerk(v) for v in np.asarray(x, dtype=float).tolist()])
