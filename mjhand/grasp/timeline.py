"""The protocol's timeline: its phases and their times, and the wrist's path through them.

Lengths [m], times [s]. The phases (:func:`phases`): approach, close (the ramp and the
squeeze), a settle after a fixture is released, lift, hold, and a shake along each world
axis in turn. :func:`wrist_target` is where the mocap wrist is at each moment.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from mjhand.grasp.scenario import Scenario
from mjhand.trajectory import min_jerk_many

LIFT_HEIGHT = 0.100
LIFT_TIME = 1.0
HOLD_TIME = 2.0
SHAKE_AMPLITUDE = 0.020
SHAKE_FREQUENCY = 2.0
SHAKE_TIME = 2.0
SHAKE_AXES = ("x", "y", "z")
SETTLE_TIME = 0.3
"""After a fixture is released, before the lift."""


@dataclass(frozen=True)
class Phase:
    """One phase of the protocol: its name, its start and its end [s]."""

    name: str
    start: float
    end: float


def phases(s: Scenario) -> list[Phase]:
    """The protocol's phases and their times [s]."""
    durations = [
        ("approach", s.approach_time),
        ("close", s.close_time + s.squeeze_time),
    ]
    if s.support == "fixture":
        durations.append(("settle", SETTLE_TIME))
    durations += [("lift", LIFT_TIME), ("hold", HOLD_TIME)]
    durations += [(f"shake_{axis}", SHAKE_TIME) for axis in SHAKE_AXES]
    out, t = [], 0.0
    for name, duration in durations:
        out.append(Phase(name, t, t + duration))
        t += duration
    return out


def wrist_target(s: Scenario, timeline: dict[str, Phase], t: np.ndarray) -> np.ndarray:
    """Mocap wrist position at the times ``t`` [s], relative to the grasp pose, world frame
    [m], one row per time."""
    t = np.asarray(t, dtype=float)
    offset = np.zeros((len(t), 3))
    lift = timeline["lift"]
    offset[:, 2] = LIFT_HEIGHT * min_jerk_many((t - lift.start) / LIFT_TIME)
    for k, axis in enumerate(SHAKE_AXES):
        shake = timeline[f"shake_{axis}"]
        inside = (shake.start <= t) & (t < shake.end)
        offset[inside, k] += SHAKE_AMPLITUDE * np.sin(
            2 * math.pi * SHAKE_FREQUENCY * (t[inside] - shake.start)
        )
    approach = timeline["approach"]
    before = t < approach.end
    start = s.R_world_hand @ s.start_offset
    x = (t[before] - approach.start) / max(approach.end, 1e-9)
    offset[before] = np.outer(1.0 - min_jerk_many(x), start)
    return offset
