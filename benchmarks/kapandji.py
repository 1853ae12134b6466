"""Kapandji test speed: time per target and per 16-target test, and mean IK iterations.

Run: python benchmarks/kapandji.py [REPEATS]. The baseline, in the same process, is the
MuJoCo verification alone (a fresh mj_forward and every thumb-vs-hand pair distance), so the
ratio says how much of a target's time is the IK itself.
"""

from __future__ import annotations

import statistics
import sys
import time

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.ik import ContactIK
from mjhand.kapandji import run_kapandji
from mjhand.model import build_model
from mjhand.spec import default_spec


def main(repeats: int = 3) -> None:
    model = build_model(default_spec()).compile()
    tests, targets, iterations, reached = [], [], [], []
    for seed in range(repeats):
        start = time.perf_counter()
        result = run_kapandji(model, seed=seed, clinical=False)
        tests.append(time.perf_counter() - start)
        targets += [t.seconds for t in result.targets]
        iterations += [t.iterations for t in result.targets]
        reached.append(result.reached)
    ik = ContactIK(model)
    q = result.targets[0].q
    start = time.perf_counter()
    for _ in range(200):
        ik.check(q, "thumb_pulp", "index_tip_target")
    verify = (time.perf_counter() - start) / 200
    target = statistics.median(targets)
    print(f"16-target tests (seeds 0..{repeats - 1}), reached: {', '.join(map(str, reached))}")
    print(f"median per 16-target test: {statistics.median(tests):7.2f} s")
    print(f"median per target:         {target * 1e3:7.1f} ms")
    p95 = statistics.quantiles(targets, n=20)[-1]
    print(f"p95 per target:            {p95 * 1e3:7.1f} ms")
    print(f"median IK iterations:      {statistics.median(iterations):7.1f}")
    print(f"mean IK iterations/target: {statistics.mean(iterations):7.1f}")
    print(
        f"verification alone:        {verify * 1e3:7.2f} ms"
        f"  (a target costs {target / verify:.0f}x)"
    )


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
