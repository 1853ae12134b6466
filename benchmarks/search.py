"""Thumb-base search speed: fast against exact, workers, the full default space, the optimiser.

Run: python benchmarks/search.py [exact|medium|workers|full|sample|optimiser ...] (default: all).

- exact: one small space through the exact path and the fast path in this process (the
  exact path is the baseline): wall times, candidates per second, the ratio, and whether
  the answers agree. Once with the 16-target test, once with the fingertip pads at 2 mm
  (a test some bases pass, so that the fast path has a best to stop at).
- medium: the same on 576 bases of the default space, on the pads test.
- workers: the exact path's verifications on 1 and on 2 local worker processes.
- full: the default space (40,131 bases) on the fast path, 16 targets, 2 worker processes:
  wall time per stage, statuses, the best base.
- sample: 300 bases spread over the default space, exact against fast on 2 workers (same
  best, top 10 and statuses?), then the full space on the fast path against the exact
  path scaled by the sample's per-base rate.
- grain: the TOI on a 190 x 85 mm hand's space, its steps scaled as they are (1.49 mm: the
  baseline) and rounded up to half-cells of the TOI grid (2 mm): seconds per base on 280
  bases of each, and the ratio.
- optimiser: the evaluations differential evolution needs to reach a TOI within 1 % of the
  grid's best (median over 5 seeds), against the grid's candidate count, on the pads test.
"""

from __future__ import annotations

import statistics
import sys
import time
from typing import ClassVar

import mjhand  # noqa: F401  (GL back end before mujoco)
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.runner import Runner
from mjhand.search import default_space, parse_space, run_search
from mjhand.search.optimiser import evaluations_to_reach, run_optimiser
from mjhand.spec import default_spec

SMALL_16 = """
x_mm = { min = 4.0, max = 20.0, step = 8.0 }
y_mm = { min = -6.0, max = 14.0, step = 10.0 }
z_mm = { min = -12.0, max = 0.0, step = 6.0 }
theta_deg = { min = 45.0, max = 45.0, step = 5.0 }
"""
SMALL_PADS = """
x_mm = { min = -40.0, max = 16.0, step = 14.0 }
y_mm = { min = -2.0, max = 6.0, step = 4.0 }
z_mm = { min = -8.0, max = -2.0, step = 3.0 }
theta_deg = { min = 30.0, max = 60.0, step = 15.0 }
"""
MEDIUM = """
x_mm = { min = 0.0, max = 20.0, step = 4.0 }
y_mm = { min = -6.0, max = 14.0, step = 4.0 }
z_mm = { min = -12.0, max = 0.0, step = 4.0 }
theta_deg = { min = 30.0, max = 60.0, step = 10.0 }
"""
PADS = {"targets": ("index_tip", "middle_tip"), "settings": KapandjiSettings(2.0, 2.0)}


def _timed(fn):
    began = time.perf_counter()
    result = fn()
    return result, time.perf_counter() - began


def exact_against_fast(spec) -> None:
    for label, text, settings in (("16 targets", SMALL_16, {}), ("pads", SMALL_PADS, PADS)):
        space = parse_space(text)
        exact, t_exact = _timed(lambda: run_search(spec, space, exact=True, **settings))  # noqa: B023
        fast, t_fast = _timed(lambda: run_search(spec, space, **settings))  # noqa: B023
        n = space.size
        same = [r.base for r in exact.ranking] == [r.base for r in fast.ranking]
        print(
            f"[{label}] {n} candidates: exact {t_exact:.1f} s ({n / t_exact:.2f}/s), "
            f"fast {t_fast:.1f} s ({n / t_fast:.2f}/s): fast is {t_exact / t_fast:.1f}x; "
            f"same answer: {same}; fast statuses {fast.counts()}"
        )


def medium(spec) -> None:
    """The pads test on a 576-base slice of the default space, exact against fast."""
    space = parse_space(MEDIUM)
    exact, t_exact = _timed(lambda: run_search(spec, space, exact=True, **PADS))
    fast, t_fast = _timed(lambda: run_search(spec, space, **PADS))
    same = [r.base for r in exact.ranking] == [r.base for r in fast.ranking]
    n = space.size
    print(
        f"[pads, medium] {n} candidates: exact {t_exact:.1f} s ({n / t_exact:.2f}/s), "
        f"fast {t_fast:.1f} s ({n / t_fast:.2f}/s): fast is {t_exact / t_fast:.1f}x; "
        f"same answer: {same}; fast statuses {fast.counts()}"
    )


def workers(spec) -> None:
    """The exact path (every base verified: enough work to see the cores, not only the
    start-up of the worker processes, which is included)."""
    space = parse_space(SMALL_16)
    times = {}
    for n in (1, 2):
        with Runner(n) as runner:
            result, times[n] = _timed(lambda: run_search(spec, space, exact=True, runner=runner))
    print(
        f"[workers] exact path, {space.size} candidates, {result.counts()['fail']} verified: "
        f"1 worker {times[1]:.1f} s, 2 workers {times[2]:.1f} s: "
        f"speed-up {times[1] / times[2]:.2f}x"
    )


class _Stages:
    """A progress hook that records each stage's wall time."""

    times: ClassVar[dict[str, float]] = {}

    def __init__(self, stage: str, total: int):
        self.stage = stage

    def __enter__(self):
        self.began = time.perf_counter()
        return self

    def __exit__(self, *_):
        _Stages.times[self.stage] = time.perf_counter() - self.began

    def advance(self, n: int = 1) -> None:
        pass


def full(spec) -> tuple[float, object]:
    """The default space (40,131 bases), fast path, 16 targets, 2 worker processes."""
    space = default_space(spec)
    _Stages.times = {}
    with Runner(2) as runner:
        result, seconds = _timed(lambda: run_search(spec, space, runner=runner, progress=_Stages))
    stages = dict(_Stages.times)
    screen = seconds - sum(stages.values())
    notes = {}
    for row in result.rows:
        if row.status in ("pass", "fail"):
            key = f"{row.status}{' (' + row.note + ')' if row.note else ''}"
            notes[key] = notes.get(key, 0) + 1
    print(
        f"[full] {space.size} candidates, fast path, 2 workers: {seconds:.1f} s wall "
        f"(screen {screen:.1f} s, TOI {stages.get('opposability', 0):.1f} s, Kapandji "
        f"{stages.get('kapandji', 0):.1f} s); statuses {result.counts()}; verified {notes}"
    )
    print(f"[full] best {result.best.base}, TOI {result.best.toi:.4f}")
    return seconds, result


SAMPLE = """
x_mm = { min = 0.0, max = 20.0, step = 5.0 }
y_mm = { min = -6.0, max = 14.0, step = 5.0 }
z_mm = { min = -12.0, max = 0.0, step = 6.0 }
theta_deg = { min = 30.0, max = 60.0, step = 10.0 }
"""
"""300 bases spread over the default space: every fifth x and y, z at its floor, middle
and top, theta every 10 deg."""


def sample(spec) -> None:
    """Exact against fast on the 300-base sample (same answers?), and the fast path on the
    whole space against the exact one scaled from the sample's per-base rate."""
    space = parse_space(SAMPLE)
    with Runner(2) as runner:
        exact, t_exact = _timed(lambda: run_search(spec, space, exact=True, runner=runner))
        fast, t_fast = _timed(lambda: run_search(spec, space, runner=runner))
    same_top = [r.base for r in exact.ranking] == [r.base for r in fast.ranking]
    same_best = (exact.best and exact.best.base) == (fast.best and fast.best.base)
    # Statuses: every base the fast path verified has the exact path's verdict; every base
    # it rejected fails the exact path.
    disagree = [
        f.base
        for e, f in zip(exact.rows, fast.rows, strict=True)
        if (f.status in ("pass", "fail") and f.status != e.status)
        or (f.status == "rejected" and e.status != "fail")
    ]
    print(
        f"[sample] {space.size} bases, 2 workers: exact {t_exact:.1f} s, fast {t_fast:.1f} s "
        f"({t_exact / t_fast:.1f}x); same best: {same_best}, same top {fast.top_count}: "
        f"{same_top}; statuses that disagree: {len(disagree)} {disagree[:5]}"
    )
    print(f"[sample] exact statuses {exact.counts()}; fast statuses {fast.counts()}")
    whole = default_space(spec)
    t_full, _ = full(spec)
    scaled = t_exact / space.size * whole.size
    print(
        f"[sample] the exact path on the whole space, at the sample's rate: {scaled / 3600:.1f} h;"
        f" the fast path {t_full:.1f} s: {scaled / t_full:.0f}x"
    )


def optimiser(spec, seeds: int = 5) -> None:
    space = default_space(spec)
    grid, t_grid = _timed(lambda: run_search(spec, space, **PADS))
    target = grid.best.toi
    print(f"[optimiser] grid: best TOI {target:.4f} in {t_grid:.0f} s", flush=True)
    needed, times = [], []
    for seed in range(seeds):
        began = time.perf_counter()
        result = run_optimiser(
            spec,
            space,
            settings=KapandjiSettings(2.0, 2.0, seed),
            targets=PADS["targets"],
            generations=40,
            stop_at_toi=0.99 * target,
        )
        seconds = time.perf_counter() - began
        needed.append(evaluations_to_reach(result, target))
        times.append(seconds)
        print(
            f"[optimiser] seed {seed}: {len(result.rows)} evaluations, {seconds:.0f} s, "
            f"within 1 % after {needed[-1]}",
            flush=True,
        )
    reached = [n for n in needed if n is not None]
    median = statistics.median(reached) if len(reached) == len(needed) else None
    print(
        f"[optimiser] grid (pads test): best TOI {target:.4f} at {grid.best.base}, "
        f"{space.size} candidates, fast path {t_grid:.1f} s"
    )
    print(
        f"[optimiser] DE evaluations to reach within 1 %: {needed} (seeds 0-{seeds - 1}); "
        f"median {median}; grid/DE = {space.size / median:.0f}x"
        if median
        else f"[optimiser] DE did not reach within 1 % for every seed: {needed}"
    )
    print(f"[optimiser] DE wall time per run: median {statistics.median(times):.1f} s")


def grain(spec) -> None:
    """The TOI's cost per base on an adult hand's space: steps as scaled, then in half-cells."""
    from dataclasses import replace

    from mjhand.metrics.opposability import Opposability
    from mjhand.model.geometry import hand_geometry
    from mjhand.paper import CHILD_LENGTH_MM
    from mjhand.placement import hand_length_mm, place_fingers
    from mjhand.search.space import Interval

    adult = place_fingers(190.0, 85.0).spec
    measure = Opposability(hand_geometry(adult))
    factor = hand_length_mm(adult) / CHILD_LENGTH_MM
    derived = default_space(adult)

    def stepped(step: float):
        def axis(i: Interval) -> Interval:
            return Interval(i.min, i.max, step)

        d = derived
        return replace(d, x_mm=axis(d.x_mm), y_mm=axis(d.y_mm), z_mm=axis(d.z_mm))

    rates = {}
    for name, space in (("as scaled", stepped(factor)), ("half-cells", derived)):
        bases = space.candidates()
        picked = bases[:: max(1, len(bases) // 280)][:280]
        began = time.perf_counter()
        measure.measure_many(picked)
        rates[name] = (time.perf_counter() - began) / len(picked)
        print(
            f"[grain] steps {name} ({space.x_mm.step:.2f} mm): {space.size} bases, "
            f"{rates[name] * 1e3:.1f} ms a base; the whole space {rates[name] * space.size:.0f} s"
        )
    print(f"[grain] per base: {rates['as scaled'] / rates['half-cells']:.1f}x faster in half-cells")


def main(parts: list[str]) -> None:
    spec = default_spec()
    table = {
        "exact": exact_against_fast,
        "medium": medium,
        "workers": workers,
        "full": full,
        "sample": sample,
        "optimiser": optimiser,
        "grain": grain,
    }
    for part in parts or list(table):
        table[part](spec)


if __name__ == "__main__":
    main(sys.argv[1:])
