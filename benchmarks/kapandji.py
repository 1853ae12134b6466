"""Kapandji test speed, and the seeded solver's verdicts against the unseeded one.

Run: python benchmarks/kapandji.py [speed|reference ...] [--repeats N] [--bases N]
(default: both).

- speed: the 16-target test on the default hand, seeds 0..N-1 (default 5), with the seeded
  contact IK and with the unseeded one (the given and random starts only, the solver
  before seeding) in this process: median and p95 ms per target, iterations, seconds per
  16-target test, and the ratio. Also the independent MuJoCo verification alone.
- reference: the paper's base and N bases (default 200) drawn with a fixed seed from the
  default space, both solvers on all 16 targets of each base that has a home pose (2
  worker processes). Every target the unseeded solver reaches must be reached by the
  seeded one; every target only the seeded one reaches is replayed in a fresh MjData.
"""

from __future__ import annotations

import argparse
import statistics
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.errors import ModelError
from mjhand.metrics.ik import ContactIK, verify_contact
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.model import build_model
from mjhand.search import default_space
from mjhand.spec import default_spec

REFERENCE_SEED = 20261216


def speed(repeats: int) -> None:
    model = build_model(default_spec()).compile()
    rows = {}
    for seeded in (False, True):
        tests, targets, iterations, reached = [], [], [], []
        for seed in range(repeats):
            began = time.perf_counter()
            result = run_kapandji(
                model, settings=KapandjiSettings(seed=seed), clinical=False, seeded=seeded
            )
            tests.append(time.perf_counter() - began)
            targets += [t.seconds for t in result.targets]
            iterations += [t.iterations for t in result.targets]
            reached.append(result.reached)
        rows[seeded] = (tests, targets, iterations, reached)
    ik = ContactIK(model)
    q = result.targets[0].q
    began = time.perf_counter()
    for _ in range(200):
        ik.check(q, "thumb_pulp", "index_tip_target")
    verify = (time.perf_counter() - began) / 200
    print(f"default hand, 16-target test, seeds 0..{repeats - 1}")
    print(f"{'':28s} {'unseeded':>10s} {'seeded':>10s} {'ratio':>7s}")

    def line(label, f, unit, scale=1.0):
        a, b = f(rows[False]) * scale, f(rows[True]) * scale
        print(f"{label:28s} {a:10.1f} {b:10.1f} {a / b:6.1f}x  {unit}")

    line("median per target", lambda r: statistics.median(r[1]), "ms", 1e3)
    line("p95 per target", lambda r: statistics.quantiles(r[1], n=20)[-1], "ms", 1e3)
    line("median per 16-target test", lambda r: statistics.median(r[0]), "ms", 1e3)
    line("median iterations per target", lambda r: statistics.median(r[2]), "")
    line("mean iterations per target", lambda r: statistics.mean(r[2]), "")
    print(f"reached (unseeded): {rows[False][3]}; (seeded): {rows[True][3]}")
    print(f"verification alone: {verify * 1e3:.2f} ms per check")


def _compare(base: tuple[float, float, float, float]) -> dict:
    try:
        model = build_model(default_spec().with_thumb_base(*base)).compile()
    except ModelError:
        return {"base": base, "home": False}
    out = {"base": base, "home": True}
    for seeded in (False, True):
        began = time.perf_counter()
        result = run_kapandji(model, clinical=False, seeded=seeded)
        out["seconds", seeded] = time.perf_counter() - began
        out[seeded] = {t.site: t for t in result.targets}
    lost = [s for s, t in out[False].items() if t.reached and not out[True][s].reached]
    gained = [s for s, t in out[True].items() if t.reached and not out[False][s].reached]
    replayed = []
    for site in gained:
        t = out[True][site]
        # A fresh MjData, every collision pair of the model: nothing of the IK's state.
        check = verify_contact(model, t.q, "thumb_pulp", site)
        replayed.append(check.reached(1e-3, 0.5e-3))
    out["lost"], out["gained"], out["replayed"] = lost, gained, replayed
    out["reached"] = {s: sum(t.reached for t in out[s].values()) for s in (False, True)}
    del out[False], out[True]
    return out


def reference(bases: int) -> None:
    spec = default_spec()
    candidates = default_space(spec).candidates()
    rng = np.random.default_rng(REFERENCE_SEED)
    drawn = candidates[rng.choice(len(candidates), size=bases, replace=False)]
    paper = (*spec.thumb.base_mm, spec.thumb.theta_z_deg)
    todo = [paper] + [tuple(map(float, b)) for b in drawn]
    began = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        results = list(pool.map(_compare, todo))
    with_home = [r for r in results if r["home"]]
    lost = sum(len(r["lost"]) for r in with_home)
    gained = sum(len(r["gained"]) for r in with_home)
    replayed = sum(sum(r["replayed"]) for r in with_home)
    t_un = sum(r["seconds", False] for r in with_home)
    t_se = sum(r["seconds", True] for r in with_home)
    print(f"reference set: the paper's base and {bases} bases (seed {REFERENCE_SEED})")
    print(f"bases with a home pose: {len(with_home)} of {len(results)}")
    print(
        f"targets: {16 * len(with_home)}; reached unseeded "
        f"{sum(r['reached'][False] for r in with_home)}, seeded "
        f"{sum(r['reached'][True] for r in with_home)}"
    )
    print(f"reached by the unseeded solver, lost by the seeded one: {lost}")
    print(f"reached only by the seeded one: {gained}, of which pass the replay: {replayed}")
    print(f"paper's base: {results[0].get('reached')}")
    print(
        f"solver time over these bases: unseeded {t_un:.1f} s, seeded {t_se:.1f} s "
        f"({t_un / max(t_se, 1e-9):.1f}x); wall {time.perf_counter() - began:.0f} s"
    )
    for r in with_home:
        if r["lost"]:
            print(f"  LOST at base {r['base']}: {', '.join(r['lost'])}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("parts", nargs="*", default=["speed", "reference"])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--bases", type=int, default=200)
    args = parser.parse_args()
    if "speed" in args.parts:
        speed(args.repeats)
    if "reference" in args.parts:
        reference(args.bases)


if __name__ == "__main__":
    main()
