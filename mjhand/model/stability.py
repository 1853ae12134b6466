"""Whether a MuJoCo simulation can still be trusted, step by step.

A simulation that diverges (a timestep too long for the model, an impossible constraint)
shows as a NaN or infinite acceleration, or as a MuJoCo warning: on a bad ``qacc`` MuJoCo
resets the data and raises ``mjWARN_BADQACC``. The checks built on simulations (grasps,
gestures) treat that as a failed check with this reason, never as an exception.
"""

from __future__ import annotations

import mujoco
import numpy as np


def unstable_reason(data: mujoco.MjData) -> str | None:
    """Why the simulation in ``data`` is not to be trusted any more, or ``None``."""
    if not np.isfinite(data.qacc).all():
        return "NaN or infinite acceleration (qacc)"
    numbers = data.warning.number  # one array: called every step, this costs a few us
    if numbers.any():
        warned = [mujoco.mjtWarning(i).name for i in np.flatnonzero(numbers)]
        return f"MuJoCo warning {', '.join(warned)}"
    return None
