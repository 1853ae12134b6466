"""Real-time factor of one grasp check, on one core, against a contact-free baseline.

The check: the full can scenario at the stated force limits (approach, close, lift, hold,
shake: 10.6 s simulated). The baseline: the same scene and protocol with the object left
out, so the hand moves through the same trajectory with no hand-object contacts (the
check only reports the missing object at the end; the fingers close on nothing).
Best of several runs, in one process.

    python benchmarks/grasp.py
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")

from mjhand.grasp import build_scene, load_scenario, simulate
from mjhand.model import build_model
from mjhand.spec import default_spec

REPEATS = 3


def _best(scene) -> tuple[float, float]:
    """(wall time [s], simulated time [s]) of the fastest of REPEATS runs."""
    best = None
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = simulate(scene)
        wall = time.perf_counter() - start
        if best is None or wall < best[0]:
            best = (wall, result.duration_s)
    return best


def main() -> None:
    hand = build_model(default_spec())
    scenario = load_scenario("can")
    check = build_scene(hand, scenario)
    empty = build_scene(hand, scenario, with_object=False)
    wall, sim = _best(check)
    wall0, sim0 = _best(empty)
    rtf, rtf0 = sim / wall, sim0 / wall0
    print(f"can check: {sim:.2f} s simulated in {wall:.2f} s wall: {rtf:.1f}x real time")
    print(f"no object: {sim0:.2f} s simulated in {wall0:.2f} s wall: {rtf0:.1f}x real time")
    print(f"contacts cost: the check runs {rtf0 / rtf:.2f}x slower per simulated second")


if __name__ == "__main__":
    main()
