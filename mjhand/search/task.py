"""One candidate's Kapandji verification, as a task a worker process can run.

The grid (:mod:`mjhand.search.grid`) and the optimiser (:mod:`mjhand.search.optimiser`)
both hand :class:`VerifyTask` objects to a :class:`~mjhand.runner.Runner` that maps
:func:`verify_task` over them; each builds the hand on its base (the palm's first web space
follows the thumb, :mod:`mjhand.model.palm`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mjhand.errors import HomePoseError
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.model import build_model
from mjhand.spec import HandSpec, ThumbBase


@dataclass(frozen=True)
class VerifyTask:
    """One candidate's Kapandji verification, as a task a worker process can run."""

    k: int
    spec: HandSpec
    base: ThumbBase
    settings: KapandjiSettings
    targets: tuple[str, ...]
    order: tuple[str, ...] | None
    """Hardest first, stopping at the first failure; None: all targets, in their order."""


def verify_task(check: VerifyTask) -> tuple[int, dict]:
    """Run ``check``: its ``k`` and the figures a :class:`~mjhand.search.results.Row` records
    (``checked``, ``reached``, ``passed``, and a ``note`` when the test could not start), and
    for a failed test ``failed``: its first unreached target, that target's error [mm] and
    its closest geom pair."""
    try:
        model = build_model(check.spec.with_thumb_base(*check.base)).compile(scene=True)
    except HomePoseError as exc:
        # No home pose: the thumb on this base collides with the hand at rest; the test
        # cannot start, so the base fails it. Fingers that touch at rest, or any other
        # error (a model that does not compile), are no verdict on the base and go up.
        if exc.fingers is not None:
            raise
        return check.k, {"checked": 0, "reached": 0, "passed": False, "note": "no home pose"}
    result = run_kapandji(
        model,
        settings=check.settings,
        targets=list(check.targets),
        clinical=False,
        order=None if check.order is None else list(check.order),
        stop_on_failure=check.order is not None,
    )
    reached = result.reached
    out: dict[str, Any] = {
        "checked": len(result.targets),
        "reached": reached,
        "passed": reached == len(check.targets),
    }
    missed = [t for t in result.targets if not t.reached]
    if missed:
        # What the search says when no base passes: the target, how far, and what is in the way.
        first = missed[0]
        out["failed"] = {
            "target": f"{first.finger}_{first.position}",
            "error_mm": round(first.error_mm, 2),
            "closest_pair": list(first.closest_pair),
        }
    return check.k, out


def hardest_first(
    targets: tuple[str, ...], bound: np.ndarray, failures: dict[str, int] | None = None
) -> tuple[str, ...]:
    """``targets`` ordered by how likely they are to fail: most often failed on the bases
    verified so far (``failures``, target -> count), then by the screen's lower bound on their
    error (``bound``, one per target [mm]), largest first (ties: in their order): a
    :attr:`VerifyTask.order`. A failed target costs every IK start, a reached one usually
    one: a failing base is cheapest when its failing target comes first."""
    failures = failures or {}
    key = [(-failures.get(t, 0), -float(b)) for t, b in zip(targets, bound, strict=True)]
    return tuple(targets[j] for j in sorted(range(len(targets)), key=key.__getitem__))
