"""The thumb-base search by an optimiser instead of the grid (the paper's "future work").

Differential evolution (scipy's) over the continuous box of the search space: x, y, z and
theta between each interval's min and max. Chosen over CMA-ES because the box is its native
search domain (CMA-ES needs a boundary handler), it is population based and global on a
landscape that is flat where bases fail and multimodal where they pass, it is exactly
reproducible from a seed, and it is already a dependency.

The Kapandji test and the balance are constraints, handled as ranked penalties so that the
population is led from "cannot reach" to "reaches but unbalanced" to feasible:

    rejected by the screen        3 + (largest error bound - tol) / 100 mm
    sigma_r >= threshold          2 + (sigma_r - threshold) / 100 %
    Kapandji test failed          1 + (targets not reached) / (targets checked + 1)
    feasible                      -TOI

Every base evaluated (each once: repeats are read back) becomes a row of the same
``candidates.csv`` the grid writes, in evaluation order; the best is the feasible row with
the highest TOI.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import differential_evolution

from mjhand.errors import MjhandError, check_name
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.metrics.opposability import Opposability
from mjhand.model.geometry import hand_geometry
from mjhand.names import TARGETS
from mjhand.progress import Silent
from mjhand.runner import Runner
from mjhand.search.results import Row, SearchResult
from mjhand.search.screen import ReachScreen
from mjhand.search.space import AXES, SearchSpace
from mjhand.search.task import VerifyTask, hardest_first, verify_task
from mjhand.spec import HandSpec, ThumbBase


def run_optimiser(
    spec: HandSpec,
    space: SearchSpace,
    *,
    settings: KapandjiSettings | None = None,
    top: int = 10,
    targets: tuple[str, ...] = TARGETS,
    generations: int = 30,
    population: int = 10,
    opposability: Opposability | None = None,
    runner: Runner | None = None,
    progress=None,
    stop_at_toi: float | None = None,
) -> SearchResult:
    """Differential evolution over ``space``'s box; ``population`` per dimension (4).

    Deterministic for a seed: the population is evaluated one generation at a time, in
    order, whatever runs the Kapandji tests. ``stop_at_toi`` ends the search after the
    generation in which a feasible base reaches that TOI.
    """
    began = time.perf_counter()
    for name in targets:
        check_name("target", name, TARGETS)
    if generations < 1 or population < 2:
        raise MjhandError(
            f"generations {generations}, population {population}: accepted: >= 1 and >= 2"
        )
    settings = settings or KapandjiSettings()
    geometry = hand_geometry(spec)
    evaluate = _Evaluation(
        spec,
        space,
        settings,
        targets,
        ReachScreen.of(geometry),
        opposability or Opposability(geometry),
        runner or Runner(1),
    )
    bounds = [(getattr(space, a).min, getattr(space, a).max) for a in AXES]
    total = generations * population * len(AXES) + population * len(AXES)
    with (progress or Silent)("optimiser (DE)", total) as bar:
        evaluate.evolve(bounds, generations, population, stop_at_toi, bar)
    return SearchResult.of(
        spec,
        space,
        evaluate.rows,
        began,
        exact=False,
        settings=settings,
        top=top,
        method="de",
    )


class _Evaluation:
    """The objective: each base's ranked penalty, every base evaluated once, as a row."""

    def __init__(
        self,
        spec: HandSpec,
        space: SearchSpace,
        settings: KapandjiSettings,
        targets: tuple[str, ...],
        screen: ReachScreen,
        measure: Opposability,
        runner: Runner,
    ):
        self.spec, self.settings = spec, settings
        self.targets, self.screen, self.measure, self.runner = targets, screen, measure, runner
        self.threshold = space.rsd_threshold_percent
        self.columns = [TARGETS.index(t) for t in targets]
        self.rows: list[Row] = []
        self.penalty: dict[ThumbBase, float] = {}

    def evolve(
        self, bounds: list, generations: int, population: int, stop_at_toi: float | None, bar
    ) -> None:
        """Differential evolution over ``bounds``, one generation evaluated at a time."""
        differential_evolution(
            lambda xs: self(xs, bar),
            bounds,
            seed=self.settings.seed,
            maxiter=generations,
            popsize=population,
            tol=0.0,
            atol=0.0,
            polish=False,
            init="sobol",
            updating="deferred",
            vectorized=True,
            callback=lambda *_: (
                stop_at_toi is not None
                and any(r.kept and r.measured_toi >= stop_at_toi for r in self.rows)
            ),
        )

    def __call__(self, xs: np.ndarray, bar) -> np.ndarray:
        """The penalties of the population ``xs`` (one column per base)."""
        bases = [ThumbBase(*(round(float(v), 6) for v in x)) for x in xs.T]
        fresh = list(dict.fromkeys(b for b in bases if b not in self.penalty))
        if fresh:
            new, hardest = self.screened(fresh)
            self.verify(new, hardest)
            bar.advance(len(fresh))
        return np.array([self.penalty[b] for b in bases])

    def screened(self, fresh: list[ThumbBase]) -> tuple[list[Row], dict[ThumbBase, tuple]]:
        """Rows for bases not seen before, screened and measured; penalised when rejected
        or unbalanced. Returns the rows and each base's targets, hardest first."""
        bound = self.screen.bounds(np.array([tuple(b) for b in fresh]))[:, self.columns]
        new, hardest = [], {}
        for b, lb in zip(fresh, bound, strict=True):
            row = Row.at(b, screen_mm=round(float(lb.max()), 4))
            self.rows.append(row)
            new.append(row)
            hardest[b] = hardest_first(self.targets, lb)
            if row.screen_mm > self.settings.tol_mm:
                row.status, row.passed = "rejected", False
                self.penalty[b] = 3.0 + (row.screen_mm - self.settings.tol_mm) / 100.0
                continue
            o = self.measure.measure(*b)
            row.toi, row.rsd_percent, row.volumes_mm3 = o.toi, o.rsd_percent, o.volumes_mm3
            if row.rsd_percent >= self.threshold:
                self.penalty[b] = 2.0 + min(row.rsd_percent - self.threshold, 1e3) / 100.0
        return new, hardest

    def verify(self, new: list[Row], hardest: dict[ThumbBase, tuple]) -> None:
        """The Kapandji test on the new rows not yet penalised: -TOI when passed."""
        checks = [
            VerifyTask(
                k,
                self.spec,
                row.base,
                self.settings,
                tuple(self.targets),
                hardest[row.base],
            )
            for k, row in enumerate(new)
            if row.base not in self.penalty
        ]
        for k, result in self.runner.imap(verify_task, checks):
            row = new[k]
            row.record(result)
            row.kept = row.passed
            missed = row.checked - row.reached
            self.penalty[row.base] = -row.toi if row.passed else 1.0 + missed / (row.checked + 1)


def evaluations_to_reach(result: SearchResult, toi: float, within: float = 0.01) -> int | None:
    """How many evaluations the optimiser took to first hold a feasible base with a TOI
    within ``within`` (relative) of ``toi``; None if it never did."""
    for n, row in enumerate(result.rows, 1):
        if row.kept and row.measured_toi >= (1.0 - within) * toi:
            return n
    return None
