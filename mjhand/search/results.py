"""What a search found: one :class:`Row` per candidate base, and the :class:`SearchResult`.

A row's status says how far its base went (``STATUSES``); the result ranks the kept rows and
is what the writers (:mod:`mjhand.search.write`) put in ``candidates.csv`` and ``best.json``.
The grid (:mod:`mjhand.search.grid`) and the optimiser (:mod:`mjhand.search.optimiser`) both
return it.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.search.space import SearchSpace
from mjhand.spec import HandSpec, ThumbBase

STATUSES = ("rejected", "fail", "pass", "not_needed", "unverified")


@dataclass
class Row:
    x_mm: float
    y_mm: float
    z_mm: float
    theta_deg: float
    status: str = "not_needed"
    reached: int | None = None
    """Targets reached among those checked (None: the test did not run)."""
    passed: bool | None = None
    toi: float | None = None
    rsd_percent: float | None = None
    kept: bool = False
    checked: int = 0
    """Kapandji targets run."""
    screen_mm: float = 0.0
    """The screen's largest lower bound on a target's error [mm]."""
    note: str = ""
    """Why a verified base failed before any target, e.g. ``no home pose``."""
    volumes_mm3: dict = field(default_factory=dict, repr=False)

    @classmethod
    def at(cls, base: ThumbBase, screen_mm: float) -> Row:
        """The row of candidate ``base``, screened to ``screen_mm``, not yet measured."""
        return cls(base.x_mm, base.y_mm, base.z_mm, base.theta_deg, screen_mm=screen_mm)

    @property
    def base(self) -> ThumbBase:
        """The candidate's thumb base (the row's first four columns)."""
        return ThumbBase(self.x_mm, self.y_mm, self.z_mm, self.theta_deg)

    @property
    def measured_toi(self) -> float:
        """The TOI of a row whose opposability was measured (every kept row's was)."""
        assert self.toi is not None, f"{self.base}: TOI not measured"
        return self.toi

    @property
    def measured_rsd_percent(self) -> float:
        """The sigma_r of a row whose opposability was measured (set with its TOI)."""
        assert self.rsd_percent is not None, f"{self.base}: sigma_r not measured"
        return self.rsd_percent

    def record(self, verification: dict) -> None:
        """Take a Kapandji verification's figures (see :func:`mjhand.search.task.verify_task`)."""
        self.checked = verification["checked"]
        self.reached = verification["reached"]
        self.passed = verification["passed"]
        self.note = verification.get("note", "")
        self.status = "pass" if self.passed else "fail"

    def summary(self) -> dict:
        return {
            "x_mm": self.x_mm,
            "y_mm": self.y_mm,
            "z_mm": self.z_mm,
            "theta_deg": self.theta_deg,
            "status": self.status,
            "reached": self.reached,
            "toi": None if self.toi is None else round(self.toi, 6),
            "rsd_percent": None if self.rsd_percent is None else round(self.rsd_percent, 4),
            "kept": self.kept,
        }


@dataclass
class SearchResult:
    spec_name: str
    space: SearchSpace
    exact: bool
    settings: KapandjiSettings
    top_count: int
    rows: list[Row]
    seconds: float
    method: str = "grid"
    stopped: str = ""
    """Why the fast path stopped before it had its ``top`` bases (the budget, or patience
    with failing bases), or empty."""
    failures: list[dict] = field(default_factory=list)
    """Each target that was a verified base's first failure: ``target``, ``bases`` (how
    often), ``min_error_mm``, ``closest_pairs`` (``pair``, ``bases``), most often first."""

    @classmethod
    def of(
        cls,
        spec: HandSpec,
        space: SearchSpace,
        rows: list[Row],
        began: float,
        *,
        exact: bool,
        settings: KapandjiSettings,
        top: int,
        method: str = "grid",
        stopped: str = "",
        failures: list[dict] | None = None,
    ) -> SearchResult:
        """The result of a search of ``space`` for ``spec`` that began at ``began`` (a
        :func:`time.perf_counter` reading) and ends now, ranking its ``top`` best rows."""
        return cls(
            spec_name=spec.name,
            space=space,
            exact=exact,
            settings=settings,
            top_count=top,
            rows=rows,
            seconds=time.perf_counter() - began,
            method=method,
            stopped=stopped,
            failures=failures or [],
        )

    @property
    def ranking(self) -> list[Row]:
        """Kept candidates by descending TOI (ties: space order), as far as established."""
        kept = [r for r in self.rows if r.kept]
        return sorted(kept, key=lambda r: -r.measured_toi)[: self.top_count]

    @property
    def complete(self) -> bool:
        """Whether the best base and the ranking are established (no budget ran out)."""
        return not any(r.status == "unverified" for r in self.rows)

    @property
    def best(self) -> Row | None:
        ranking = self.ranking
        return ranking[0] if ranking else None

    def counts(self) -> dict[str, int]:
        return {s: sum(r.status == s for r in self.rows) for s in STATUSES}

    def as_dict(self) -> dict:
        best = self.best
        return {
            "spec": self.spec_name,
            "method": self.method,
            "space": self.space.as_dict(),
            "exact": self.exact,
            "tol_mm": self.settings.tol_mm,
            "eps_mm": self.settings.eps_mm,
            "seed": self.settings.seed,
            "rsd_threshold_percent": self.space.rsd_threshold_percent,
            "candidates": len(self.rows),
            "complete": self.complete,
            "statuses": self.counts(),
            "best": None
            if best is None
            else {
                **best.summary(),
                "volumes_mm3": best.volumes_mm3,
                "per_finger_mm3": {
                    f: round(sum(v.values()), 3) for f, v in best.volumes_mm3.items()
                },
            },
            "top": [r.summary() for r in self.ranking],
            "stopped": self.stopped,
            "failing_targets": self.failures,
            "advice": self.advice(),
        }

    def advice(self) -> list[str]:
        """What to change when the search established no base, or stopped short; empty
        when its answer is complete."""
        if self.best is not None and self.complete:
            return []
        counts = self.counts()
        out = []
        if self.best is None and self.failures:
            worst = self.failures[0]
            pair = worst["closest_pairs"][0]["pair"] if worst["closest_pairs"] else []
            against = f" ({' against '.join(pair)})" if pair else ""
            out.append(
                f"{worst['target']} failed first on {worst['bases']} of the "
                f"{counts['fail']} bases that failed{against}: change the space (--space) "
                f"toward bases where the thumb clears it, or the hand's proportions"
            )
        if counts["unverified"]:
            out.append(
                f"{counts['unverified']} bases left unverified ({self.stopped or 'stopped'}): "
                f"a larger --budget (or --patience) verifies more of them, best TOI first"
            )
        if self.best is None and not counts["fail"] and not counts["pass"]:
            out.append(
                "no base was verified: the screen rejected them all or none had a home "
                "pose; the space (--space) does not hold this hand's thumb"
            )
        return out
