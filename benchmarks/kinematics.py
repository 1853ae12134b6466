"""Forward kinematics speed: the vectorised numpy FK against MuJoCo's mj_kinematics loop.

Run: python benchmarks/kinematics.py [N]. Prints configurations per second of both and
their ratio; the thumb-base search relies on the numpy path for its screen.
"""

from __future__ import annotations

import sys
import time

import mujoco
import numpy as np

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.model import build_model
from mjhand.model.kinematics import sample_configurations, site_positions
from mjhand.spec import default_spec


def _best_of(fn, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main(n: int = 20000) -> None:
    hand = build_model(default_spec())
    model = hand.compile(scene=False)
    data = mujoco.MjData(model)
    q = sample_configurations(hand.geometry, n, np.random.default_rng(0))

    def mujoco_loop():
        out = np.empty((n, model.nsite, 3))
        for k in range(n):
            data.qpos[:] = q[k]
            mujoco.mj_kinematics(model, data)
            out[k] = data.site_xpos
        return out

    t_mujoco = _best_of(mujoco_loop, repeats=3)
    t_numpy = _best_of(lambda: site_positions(hand.geometry, q, frame="world"))
    print(f"configurations: {n}, sites: {len(hand.geometry.site_names)}")
    print(f"mujoco mj_kinematics loop: {t_mujoco * 1e3:8.1f} ms  {n / t_mujoco:12.0f} config/s")
    print(f"numpy site_positions:      {t_numpy * 1e3:8.1f} ms  {n / t_numpy:12.0f} config/s")
    print(f"speed-up numpy / mujoco:   {t_mujoco / t_numpy:8.1f}x")
    t_pulp = _best_of(lambda: site_positions(hand.geometry, q, sites=("thumb_pulp",)))
    print(
        f"numpy, thumb_pulp only:    {t_pulp * 1e3:8.1f} ms  {n / t_pulp:12.0f} config/s"
        f"  ({t_mujoco / t_pulp:.1f}x the mujoco loop)"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20000)
