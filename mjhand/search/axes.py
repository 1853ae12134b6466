"""The thumb-axis search: which joint axes and pulp give the thumb the most.

The paper fixes the thumb's joint axes and searches its base (:mod:`mjhand.search.grid`);
here the base, the lengths, the widths, the 0..90 deg ranges and the coupling stay the
spec's, and the design variables are:

- each thumb axis (``cmc_abd``, ``cmc_flex``, and ``mcp``, which the IP shares) as two
  angles in the thumb base frame: its azimuth about z from x, and its elevation from the
  x-y plane [deg] (axis = (cos el cos az, cos el sin az, sin el); the sign matters, a joint
  turns 0..90 deg by the right-hand rule);
- the pulp angle ``pulp_deg`` (where the contact point sits on the distal end cap);
- the joint order of the two CMC hinges (``cmc_order``, :data:`~mjhand.names.CMC_ORDERS`).

Candidates are seeded random draws in an :class:`AxisSpace` around the spec's own axes
(each angle within ``spread_deg`` of the spec's, the pulp in ``pulp_deg``, the order one of
``orders``); candidate 0 is the spec's own axes, so the result says where they sit. Each
draw takes its own stream ``default_rng([seed, k])``, so the first N candidates are the
same for any larger N. Later ``rounds`` search locally: each draws as many candidates again
around the front so far (its members in turn, each keeping its joint order), within half the
previous round's spread (streams ``default_rng([seed, round, j])``).

Every candidate is scored by the real tests (:func:`axis_task`), no proxy screening any out:
the hand is built with the axes;

- the contact IK with MuJoCo's collision verdict (:func:`mjhand.metrics.kapandji.run_kapandji`)
  runs the 16 targets and the clinical positions 1-10;
- the lateral pinch: the card scenario (:mod:`mjhand.grasp`, contact physics) held, with the
  pad facing the index middle phalanx's radial side within :data:`PINCH_CONE_DEG` at
  clinical position 1's pose;
- the gesture library (:mod:`mjhand.gestures`): how many of its gestures pass their whole
  check (their meaning read by a person facing the hand, reached by the actuators);
- the TOI, with :class:`~mjhand.metrics.opposability.Opposability` at the spec's base.

The result keeps the Pareto front (:mod:`mjhand.search.pareto`) of :data:`OBJECTIVES`, all
maximised, not one weighted sum. Each candidate's score is kept in the search journal
(:mod:`mjhand.search.journal`) the moment it is known, so a run killed and started again
resumes; a one-round run with more candidates, or a run of several rounds with more rounds
(the same candidates a round), extends the same journal.
"""

from __future__ import annotations

import hashlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mjhand.errors import HomePoseError, MjhandError
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.progress import Silent
from mjhand.runner import Done, Runner
from mjhand.search.axis_space import AxisCandidate, AxisSpace
from mjhand.search.journal import Journal
from mjhand.search.pareto import dominators, pareto_front
from mjhand.spec import HandSpec
from mjhand.units import deg_from_rad, m_from_mm

PINCH_CONE_DEG = 45.0
"""The pad faces the index middle phalanx's radial side when its normal is within this of
the side's inward normal [deg] [choice]."""

OBJECTIVES = ("reached", "clinical", "pinch", "gestures", "toi")
"""What the front maximises: the 16-target count, the clinical score 0-10, the lateral pinch
(1 when the card is held with the pad facing the index, else 0), the gestures that pass, the
TOI."""


@dataclass(frozen=True)
class AxisTask:
    """One candidate's scoring, as a task a worker process can run."""

    k: int
    spec: HandSpec
    """The hand with the candidate's axes and pulp applied."""
    settings: KapandjiSettings


def axis_task(task: AxisTask) -> tuple[int, dict]:
    """Score ``task``'s hand by the real tests: its ``k`` and

    - ``reached`` (of the 16 targets), ``clinical`` (the score 0-10), ``positions`` (the
      clinical positions reached), ``position1_mm`` (the pulp's distance from position 1);
    - ``pinch`` (the objective), ``card`` (the card scenario held), ``card_failure``,
      ``pinch_deg`` (the pad's angle from facing the index middle phalanx's radial side at
      position 1's pose), ``pad_faces`` (within :data:`PINCH_CONE_DEG`);
    - ``gestures`` (how many pass), ``gestures_failed`` (their names);
    - ``toi``, ``rsd_percent``;
    - ``seconds`` (``toi_seconds`` of them the TOI's);

    or a ``note`` when the hand has no home pose and no test can start."""
    from mjhand.gestures import GestureSolver, load_library
    from mjhand.grasp import check_grasp
    from mjhand.metrics.kapandji import run_kapandji
    from mjhand.metrics.opposability import Opposability
    from mjhand.model import build_model
    from mjhand.model.geometry import hand_geometry

    began = time.perf_counter()
    spec = task.spec
    try:
        hand = build_model(spec)
    except HomePoseError as exc:
        if exc.fingers is not None:
            raise
        return task.k, {"note": "no home pose", "seconds": round(time.perf_counter() - began, 3)}
    model = hand.compile(scene=True)
    result = run_kapandji(model, settings=task.settings)
    first = dict(result.clinical)[1]
    facing = _pinch_deg(model, spec, first.q)
    card = check_grasp(hand, "card", torque_margin=False)
    solver = GestureSolver(model, tol_mm=task.settings.tol_mm, eps_mm=task.settings.eps_mm)
    gestures, _ = load_library(solver.model)
    failed = [name for name, g in gestures.items() if not solver.check(g).reachable]
    measured = time.perf_counter()
    base = np.array([[*spec.thumb.base_mm, spec.thumb.theta_z_deg]])
    toi = Opposability(hand_geometry(spec)).measure_many(base)[0]
    toi_seconds = time.perf_counter() - measured
    pad_faces = bool(first.reached and facing <= PINCH_CONE_DEG)
    return task.k, {
        "reached": result.reached,
        "clinical": result.kapandji_score,
        "positions": [p for p, r in result.clinical if r.reached],
        "position1_mm": round(first.error_mm, 3),
        "pinch": int(card.passed and pad_faces),
        "card": bool(card.passed),
        "card_failure": card.failure or "",
        "pinch_deg": round(facing, 2),
        "pad_faces": pad_faces,
        "gestures": len(gestures) - len(failed),
        "gestures_failed": failed,
        "toi": round(float(toi.toi), 6),
        "rsd_percent": round(float(toi.rsd_percent), 4),
        "seconds": round(time.perf_counter() - began, 3),
        "toi_seconds": round(toi_seconds, 3),
    }


def _pinch_deg(model, spec: HandSpec, q: np.ndarray) -> float:
    """The angle [deg] between the pad's outward normal (from the distal end cap's centre
    to the pulp) and the inward normal of the index middle phalanx's radial side, at ``q``."""
    import mujoco

    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    distal = data.body("thumb_distal")
    length, width = spec.thumb.length_mm.distal, spec.thumb.width_mm.distal
    cap = distal.xpos + distal.xmat.reshape(3, 3) @ m_from_mm(np.array([length - width / 2, 0, 0]))
    pad = data.site("thumb_pulp").xpos - cap
    radial = data.body("index_middle").xmat.reshape(3, 3)[:, 1]  # +y: the thumb side
    cosine = float(-radial @ pad / np.linalg.norm(pad))
    return float(deg_from_rad(math.acos(max(-1.0, min(1.0, cosine)))))


@dataclass(frozen=True)
class AxisResult:
    """The scored candidates, the front and where the spec's own axes (candidate 0) sit."""

    spec_name: str
    space: AxisSpace
    candidates: tuple[AxisCandidate, ...]
    scores: tuple[dict, ...]
    front: tuple[int, ...]
    """Indices of the non-dominated candidates (those the test could start on)."""
    settings: KapandjiSettings
    """The Kapandji test's; its seed drew the candidates too."""
    seconds: float
    computed: int
    """Candidates scored by this run (the others were read back from the journal)."""
    rounds: int = 1

    def objectives(self, k: int) -> tuple[float, ...]:
        """Candidate ``k``'s scores on :data:`OBJECTIVES`."""
        return tuple(float(self.scores[k][o]) for o in OBJECTIVES)

    @property
    def chosen(self) -> int | None:
        """The front's candidate best in :data:`OBJECTIVES`' order: the most of the 16
        targets, then the highest clinical score, then the lateral pinch, then the most
        gestures, then the TOI (the lowest index among equals); ``None`` without a front.
        The design goal is all 16, clinical 10, the pinch and every gesture (:attr:`goal`);
        where no candidate has it all this keeps the 16 targets first, as the issue asks."""
        if not self.front:
            return None
        return max(self.front, key=lambda k: (self.objectives(k), -k))

    def goal(self, k: int) -> dict:
        """Which of the design goals candidate ``k`` meets: all 16 targets, clinical 10, the
        lateral pinch, every gesture (``gestures_of``: how many there are)."""
        s = self.scores[k]
        every = s["gestures"] + len(s.get("gestures_failed", []))
        return {
            "targets": s["reached"] == 16,
            "clinical": s["clinical"] == 10,
            "pinch": s["pinch"] == 1,
            "gestures": s["gestures"] == every,
            "gestures_of": every,
        }

    @property
    def reference(self) -> dict:
        """Candidate 0, the spec's own axes: its scores, whether it is on the front, and
        the candidates that dominate it (best first, at most 5)."""
        score = self.scores[0]
        out = {"k": 0, **score, "on_front": 0 in self.front}
        if "note" not in score:
            started = [k for k, s in enumerate(self.scores) if "note" not in s]
            table = [self.objectives(k) for k in started]
            over = [started[j] for j in dominators(table, started.index(0))]
            over.sort(key=lambda k: tuple(-v for v in self.objectives(k)))
            out["dominated_by"] = [{"k": k, **self.row(k)} for k in over[:5]]
        return out

    def row(self, k: int) -> dict:
        """Candidate ``k``: its scores and its axes."""
        return {**self.scores[k], **self.candidates[k].as_dict()}

    def as_dict(self) -> dict:
        return {
            "spec": self.spec_name,
            "space": self.space.as_dict(),
            "candidates": len(self.candidates),
            "rounds": self.rounds,
            "seed": self.settings.seed,
            "tol_mm": self.settings.tol_mm,
            "eps_mm": self.settings.eps_mm,
            "seconds": round(self.seconds, 2),
            "computed": self.computed,
            "objectives": list(OBJECTIVES),
            "pinch_cone_deg": PINCH_CONE_DEG,
            "reference": self.reference,
            "chosen": None
            if self.chosen is None
            else {"k": self.chosen, **self.row(self.chosen), "goal": self.goal(self.chosen)},
            "front": [{"k": k, **self.row(k)} for k in self.front],
        }


def run_axes(
    spec: HandSpec,
    candidates: int,
    *,
    space: AxisSpace | None = None,
    rounds: int = 1,
    settings: KapandjiSettings | None = None,
    runner: Runner | None = None,
    journal: str | Path | None = None,
    progress: Callable[[str, int], Any] | None = None,
) -> AxisResult:
    """Score ``candidates`` sets of thumb axes of ``spec`` (its own first) per round and keep
    the front.

    Args:
        spec: the hand; its base, lengths, widths, ranges and coupling stay.
        candidates: how many sets a round scores, the spec's own included in the first.
        space: where the first round draws (default :class:`AxisSpace`).
        rounds: 1, or more for local rounds around the front (see the module's text).
        settings: the Kapandji test's tolerance, overlap and seed (default
            :class:`~mjhand.metrics.kapandji_results.KapandjiSettings`); the seed also draws
            the candidates.
        runner: where the candidates are scored (default: this process).
        journal: an SQLite file keeping each score as it is known; the same search run
            again reads them back (:mod:`mjhand.search.journal`).
        progress: ``progress(stage, total)``, a context manager with ``advance()``.
    """
    if not (isinstance(rounds, int) and rounds >= 1):
        raise MjhandError(f"rounds {rounds!r}: accepted: a whole number, 1 or more")
    began = time.perf_counter()
    space = space or AxisSpace()
    settings = settings or KapandjiSettings()
    store = None
    if journal is not None:
        store = Journal(journal, _identity(spec, space, settings, candidates, rounds))
    scoring = _Scoring(spec, settings, runner or Runner(1), store)
    try:
        with (progress or Silent)("thumb axes", candidates * rounds) as bar:
            for r in range(rounds):
                batch = (
                    space.candidates(spec, candidates, settings.seed)
                    if r == 0
                    else _local_round(
                        space, scoring.drawn, scoring.scores, candidates, settings.seed, r
                    )
                )
                scoring.score(batch, bar)
    finally:
        if store is not None:
            store.close()
    return AxisResult(
        spec.name,
        space,
        tuple(scoring.drawn),
        tuple(scoring.scores),
        _front(scoring.scores),
        settings,
        time.perf_counter() - began,
        scoring.computed,
        rounds,
    )


def _identity(
    spec: HandSpec, space: AxisSpace, settings: KapandjiSettings, candidates: int, rounds: int
) -> dict:
    """What the journal records the search to be: another search is never mixed in."""
    identity = {
        "search": "thumb-axes",
        "spec": hashlib.sha256(repr(spec).encode()).hexdigest(),
        "space": space.as_dict(),
        "seed": settings.seed,
        "tol_mm": settings.tol_mm,
        "eps_mm": settings.eps_mm,
    }
    if rounds > 1:  # a local round depends on the rounds before it and their size only
        identity["local_rounds"] = {"candidates": candidates}
    return identity


class _Scoring:
    """The candidates drawn so far and their scores: each read back from the journal, or
    scored on the runner and kept in the journal the moment it is known."""

    def __init__(self, spec: HandSpec, settings: KapandjiSettings, runner: Runner, store):
        self.spec, self.settings, self.runner, self.store = spec, settings, runner, store
        self.known: dict[int, dict] = store.results if store is not None else {}
        self.drawn: list[AxisCandidate] = []
        self.scores: list[dict] = []
        self.computed = 0

    def score(self, batch: list[AxisCandidate], bar) -> None:
        first = len(self.drawn)
        self.drawn += batch
        self.scores += [{} for _ in batch]
        tasks = (
            Done((k, self.known[k]))
            if k in self.known
            else AxisTask(k, self.spec if k == 0 else self.drawn[k].apply(self.spec), self.settings)
            for k in range(first, len(self.drawn))
        )
        for k, score in self.runner.imap(axis_task, tasks):
            if k not in self.known:
                self.computed += 1
                if self.store is not None:
                    self.store.put(k, score)
            self.scores[k] = score
            bar.advance()


def _front(scores: list[dict]) -> tuple[int, ...]:
    """The indices of the non-dominated candidates among those with a home pose."""
    started = [k for k, s in enumerate(scores) if "note" not in s]
    table = [[float(scores[k][o]) for o in OBJECTIVES] for k in started]
    return tuple(started[j] for j in pareto_front(table))


def _local_round(
    space: AxisSpace,
    drawn: list[AxisCandidate],
    scores: list[dict],
    n: int,
    seed: int,
    r: int,
) -> list[AxisCandidate]:
    """Round ``r``'s ``n`` candidates: around the front so far (its members in turn, in the
    order of their indices), within ``space.spread_deg / 2**r``, each in its centre's
    CMC order; candidate j from ``default_rng([seed, r, j])``."""
    front = _front(scores)
    if not front:  # no candidate with a home pose yet: around the spec's own
        front = (0,)
    spread = space.spread_deg / 2**r
    out = []
    for j in range(n):
        centre = drawn[front[j % len(front)]]
        rng = np.random.default_rng([seed, r, j])
        out.append(space.around(centre, rng, spread, centre.cmc_order))
    return out
