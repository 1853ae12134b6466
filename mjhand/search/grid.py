"""The thumb-base search (design-method.md section 5c), fast and exact at once.

Every thumb base (x, y, z, theta_z) of a search space is a candidate. The reference, the
*exact* path, runs each candidate through the whole Kapandji test (mink contact IK and
MuJoCo verification of all 16 targets) and measures TOI and sigma_r for those that pass;
the kept candidates have sigma_r below the threshold and the best is the kept one with the
highest TOI (ties: the first in space order).

The *fast* path gives the same answer with three shortcuts, none of which can change it:

1. A screen rejects bases that cannot pass. The thumb's reachable pulp positions do not
   depend on its base: they are sampled once in the thumb base frame and stored as a
   distance field; each base moves them rigidly. For each target, the smallest distance
   between the pulp set and the target over the finger's flexion, minus bounds on what the
   sampling and the field can miss (the joint steps times the lever arms, the voxel
   diagonal), is a lower bound on the error any IK solution can have. A base is rejected
   only when that bound exceeds the tolerance for some target.
2. TOI does not need the Kapandji test, so it is measured for every screened-in base, and
   the test runs in descending TOI order among those under the sigma_r threshold, only
   until ``top`` bases pass. Each target draws its random IK starts from its own stream, so
   a base verified here gets exactly the verdict the exact path gives it.
3. A verified base stops at its first unreached target, tried hardest first: the targets
   that failed most often on the bases verified before it, then by the screen's bound (a
   failed target costs every IK start; each target keeps its own random stream, so the
   order changes the cost, never the verdict); a base that passes runs all 16 either way.

Two limits end the fast path before it has its ``top`` bases, each a stated reason in the
result (:attr:`SearchResult.stopped`): the ``budget`` of Kapandji tests, and ``patience``:
that many tests in a row failed while none has passed (the bases are tried best TOI first;
when the best of them all fail, the space or the hand needs changing, not more tests).
Either way the bases left are ``unverified`` and the result says which targets failed, how
often, how close, and against what (:attr:`SearchResult.failures`).

Each candidate's status says how far it went: ``rejected`` (by the screen), ``pass`` and
``fail`` (verified), ``not_needed`` (screened in, but verifying it cannot change the best
base or the top ranking), and, when a budget of verifications was set and spent,
``unverified`` (it could have changed the answer: the result says it is incomplete).
``exact=True`` turns every shortcut off.
"""

from __future__ import annotations

import hashlib
import time
from collections.abc import Callable, Generator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mjhand.errors import check_name
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.metrics.opposability import Opposability
from mjhand.model.geometry import hand_geometry
from mjhand.names import TARGETS
from mjhand.progress import Silent
from mjhand.runner import Done, Runner, local_cores
from mjhand.search.journal import Journal
from mjhand.search.results import Row, SearchResult
from mjhand.search.screen import ReachScreen
from mjhand.search.space import SearchSpace
from mjhand.search.task import VerifyTask, hardest_first, verify_task
from mjhand.spec import HandSpec, ThumbBase


def run_search(
    spec: HandSpec,
    space: SearchSpace,
    *,
    exact: bool = False,
    settings: KapandjiSettings | None = None,
    top: int = 10,
    targets: tuple[str, ...] = TARGETS,
    opposability: Opposability | None = None,
    progress: Callable[[str, int], Any] | None = None,
    budget: int | None = None,
    patience: int | None = None,
    runner: Runner | None = None,
    journal: str | Path | None = None,
) -> SearchResult:
    """Search ``space`` for the best thumb base of ``spec``.

    Args:
        spec: the hand; its own thumb base is ignored.
        space: the candidate bases and the sigma_r threshold.
        exact: run the whole Kapandji test on every candidate (the reference).
        settings: the Kapandji test's tolerance, overlap and seed (default: its own).
        top: how many of the best kept candidates to rank (the fast path verifies until it
            has them).
        targets: the Kapandji targets a base must reach (default: all 16).
        opposability: a prepared TOI measurer (default: the defaults of
            :mod:`mjhand.metrics.opposability`).
        progress: ``progress(stage, total)`` returns a context manager with ``advance()``
            (e.g. :class:`mjhand.progress.Progress`).
        budget: at most this many Kapandji tests on the fast path (bases without a home
            pose do not count); the bases left that could change the answer are marked
            ``unverified``.
        patience: on the fast path, stop when this many Kapandji tests in a row have failed
            and none has passed (None: never); the bases left are ``unverified``.
        runner: where the verifications run (default: this process).
        journal: an SQLite file that keeps each verification as it is known; a search run
            again with the same journal reads them back (see :mod:`mjhand.search.journal`).
    """
    began = time.perf_counter()
    for name in targets:
        check_name("target", name, TARGETS)
    settings = settings or KapandjiSettings()
    search = _Search(spec, space, exact, settings, top, targets, budget, patience)
    store = Journal(journal, search.identity()) if journal is not None else None
    search.prepare(opposability, progress or Silent, runner or Runner(1), store)
    try:
        if exact:
            search.run_exact()
        else:
            search.run_fast()
    finally:
        if store is not None:
            store.close()
    return search.result(began)


@dataclass
class _Search:
    """One search: its settings, its candidates' rows and what is known of them so far."""

    spec: HandSpec
    space: SearchSpace
    exact: bool
    settings: KapandjiSettings
    top: int
    targets: tuple[str, ...]
    budget: int | None
    patience: int | None

    def identity(self) -> dict:
        """What a journal must have been written by to be read back."""
        return {
            "spec": hashlib.sha256(repr(self.spec).encode()).hexdigest(),
            "space": self.space.as_dict(),
            "exact": self.exact,
            "tol_mm": self.settings.tol_mm,
            "eps_mm": self.settings.eps_mm,
            "seed": self.settings.seed,
            "top": self.top,
            "targets": list(self.targets),
            "budget": self.budget,
        }

    def prepare(
        self,
        opposability: Opposability | None,
        progress: Callable[[str, int], Any],
        runner: Runner,
        store: Journal | None,
    ) -> None:
        """Screen every candidate: its row with the screen's bound, the rest still unknown."""
        geometry = hand_geometry(self.spec)
        self.measure = opposability or Opposability(geometry)
        self.bases = self.space.candidates()
        self.progress = progress
        columns = [TARGETS.index(t) for t in self.targets]
        self.bounds = ReachScreen.of(geometry).bounds(self.bases, progress=progress)[:, columns]
        self.rows = [
            Row.at(ThumbBase(*map(float, b)), screen_mm=round(float(bound.max()), 4))
            for b, bound in zip(self.bases, self.bounds, strict=True)
        ]
        self.threshold = self.space.rsd_threshold_percent
        self.runner = runner
        self.store = store
        # target -> how often it was a verified base's first unreached target, and those misses.
        self.failures: dict[str, int] = {}
        self.misses: dict[str, list[dict]] = {}
        self.stopped = ""
        # Each verification known so far: the journal's (``put`` adds to it), or this run's.
        self.known: dict[int, dict] = store.results if store is not None else {}
        self.counted: set[int] = set()
        # The fast path's tallies: the budget counts Kapandji tests (a base found to have no
        # home pose costs a fraction of one and does not spend it).
        self.spent, self.failed_run, self.passes = 0, 0, 0
        self.probed: set[int] = set()

    def verified(self, ks: list[int], stop: bool) -> Generator[tuple[int, dict], None, None]:
        """Each candidate's verification, in order: from the journal, else computed."""
        tasks = (
            Done((k, self.known[k]))
            if k in self.known
            else VerifyTask(
                k,
                self.spec,
                self.rows[k].base,
                self.settings,
                tuple(self.targets),
                hardest_first(self.targets, self.bounds[k], self.failures) if stop else None,
            )
            for k in ks
        )
        for k, result in self.runner.imap(verify_task, tasks):
            if k not in self.known:
                if self.store is not None:
                    self.store.put(k, result)
                self.known[k] = result
            self.rows[k].record(result)
            if k in self.counted:
                yield k, result
                continue
            self.counted.add(k)
            if (miss := result.get("failed")) is not None:
                self.failures[miss["target"]] = self.failures.get(miss["target"], 0) + 1
                self.misses.setdefault(miss["target"], []).append(miss)
            yield k, result

    def opposes(self, ks: list[int], measured: list | None = None) -> None:
        """Record the TOI, sigma_r and volumes of candidates ``ks`` (measured if not given)."""
        measured = self.measure.measure_many(self.bases[ks]) if measured is None else measured
        for k, o in zip(ks, measured, strict=True):
            row = self.rows[k]
            row.toi, row.rsd_percent, row.volumes_mm3 = o.toi, o.rsd_percent, o.volumes_mm3

    def run_exact(self) -> None:
        """The reference: the whole Kapandji test on every candidate, TOI on those passing."""
        with self.progress("search (exact)", len(self.rows)) as bar:
            for k, _ in self.verified(list(range(len(self.rows))), stop=False):
                if self.rows[k].passed:
                    self.opposes([k])
                    self.rows[k].kept = self.rows[k].measured_rsd_percent < self.threshold
                bar.advance()

    def run_fast(self) -> None:
        """Screen, measure TOI, verify in TOI order until ``top`` pass or a limit stops it."""
        rows = self.rows
        screened = [k for k, row in enumerate(rows) if row.screen_mm <= self.settings.tol_mm]
        for row in rows:
            if row.screen_mm > self.settings.tol_mm:
                row.status, row.passed = "rejected", False
        self.measure_and_probe(screened)
        measured = [k for k in screened if rows[k].toi is not None]
        order = sorted(
            (k for k in measured if rows[k].measured_rsd_percent < self.threshold),
            key=lambda k: -rows[k].measured_toi,
        )
        found, done = 0, 0
        if self.stopped:
            # Stopped while measuring: the unmeasured bases could change the answer too.
            order = [k for k in order if k not in self.probed] + [
                k for k in screened if rows[k].toi is None
            ]
        else:
            found, done = self.verify_in_order(order)
        if done >= len(order):
            self.stopped = ""
        if found < self.top:
            for k in order[done:]:
                rows[k].status = "unverified"

    def tally(self, k: int, result: dict) -> None:
        """Count a fast-path Kapandji test; say why the search stops if a limit is reached."""
        self.spent += result["checked"] > 0
        self.passes += bool(self.rows[k].passed)
        self.failed_run += result["checked"] > 0 and not self.rows[k].passed
        if self.budget is not None and self.spent >= self.budget:
            self.stopped = f"the budget of {self.budget} Kapandji tests is spent"
        elif self.patience is not None and self.passes == 0 and self.failed_run >= self.patience:
            self.stopped = (
                f"{self.failed_run} Kapandji tests in a row failed, none passed "
                f"(patience {self.patience})"
            )

    def measure_and_probe(self, screened: list[int]) -> None:
        """TOI of the screened-in bases, probing the best of each chunk under a patience."""
        # TOI in chunks spread over the whole space (every n-th base), in threads, one a
        # core (numpy releases the GIL). With a patience, the best bases of each chunk
        # measured are verified on the way: when they all fail, the search stops before
        # it has measured the rest; once one passes, it verifies in TOI order as always.
        rows = self.rows
        probing = self.patience is not None
        n = max(1, -(-len(screened) // 1024))
        parts = [screened[i::n] for i in range(n)]
        with (
            self.progress("opposability", len(screened)) as bar,
            ThreadPoolExecutor(local_cores()) as threads,
        ):
            futures = [threads.submit(self.measure.measure_many, self.bases[ks]) for ks in parts]
            try:
                for part, future in zip(parts, futures, strict=True):
                    self.opposes(part, future.result())
                    bar.advance(len(part))
                    if not probing:
                        continue
                    best = sorted(
                        # The journal's bases too (served from it): a rerun probes them.
                        (k for k in part if rows[k].measured_rsd_percent < self.threshold),
                        key=lambda k: -rows[k].measured_toi,
                    )[:PROBES]
                    for k, result in self.verified(best, stop=True):
                        self.probed.add(k)
                        self.tally(k, result)
                        probing = probing and not rows[k].passed
                        if self.stopped:
                            break
                    if self.stopped:
                        bar.stop(f"{self.stopped}, while measuring")
                        for f in futures:
                            f.cancel()
                        break
            except BaseException:
                # Interrupted (a signal, an error): the chunks not started yet are
                # dropped, so leaving the pool waits for the running ones only.
                for f in futures:
                    f.cancel()
                raise

    def verify_in_order(self, order: list[int]) -> tuple[int, int]:
        """Verify ``order`` until ``top`` pass or a limit stops it: (passed, verified)."""
        found, done = 0, 0
        with self.progress("kapandji", len(order)) as bar:
            stream = self.verified(order, stop=True)
            for k, result in stream:
                bar.advance()
                done += 1
                if k not in self.probed:
                    self.tally(k, result)
                if self.rows[k].passed:
                    self.rows[k].kept = True
                    found += 1
                if found >= self.top:
                    self.stopped = ""
                    if done < len(order):
                        bar.stop(f"{self.top} bases passed: the best and the ranking are known")
                    break
                if self.stopped:
                    if done < len(order):
                        bar.stop(self.stopped)
                    break
            stream.close()
        return found, done

    def result(self, began: float) -> SearchResult:
        """The search's result, timed from ``began``."""
        return SearchResult.of(
            self.spec,
            self.space,
            self.rows,
            began,
            exact=self.exact,
            settings=self.settings,
            top=self.top,
            stopped=self.stopped,
            failures=_failures(self.failures, self.misses),
        )


PROBES = 3
"""With a patience, the best bases of each chunk of TOI measurements verified on the way."""


def _failures(counts: dict[str, int], misses: dict[str, list[dict]]) -> list[dict]:
    """Each target that was a verified base's first failure, most often first: how often,
    its smallest error, and the geom pairs closest at the failed poses, most often first."""
    out = []
    for target in sorted(counts, key=lambda t: -counts[t]):
        pairs: dict[tuple[str, ...], int] = {}
        for miss in misses[target]:
            pair = tuple(miss["closest_pair"])
            pairs[pair] = pairs.get(pair, 0) + 1
        out.append(
            {
                "target": target,
                "bases": counts[target],
                "min_error_mm": min(m["error_mm"] for m in misses[target]),
                "closest_pairs": [
                    {"pair": list(p), "bases": n}
                    for p, n in sorted(pairs.items(), key=lambda item: -item[1])[:3]
                ],
            }
        )
    return out
