"""The thumb-axis search (issue 27): which joint axes and pulp give the thumb the most.

The paper fixes the thumb's joint axes and searches its base (:mod:`mjhand.search.grid`);
here the base, the lengths, the widths, the 0..90 deg ranges and the coupling stay the
spec's, and the design variables are:

- each thumb axis (``cmc_abd``, ``cmc_flex``, and ``mcp``, which the IP shares) as two
  angles in the thumb base frame: its azimuth about z from x, and its elevation from the
  x-y plane [deg] (axis = (cos el cos az, cos el sin az, sin el); the sign matters, a joint
  turns 0..90 deg by the right-hand rule);
- the pulp angle ``pulp_deg`` (where the contact point sits on the distal end cap).

The joint order (cmc_abd before cmc_flex) is not a variable yet.

Candidates are seeded random draws in an :class:`AxisSpace` around the spec's own axes
(each angle within ``spread_deg`` of the spec's, the pulp in ``pulp_deg``); candidate 0 is
the spec's own axes, so the result says where they sit. Each draw takes its own stream
``default_rng([seed, k])``, so the first N candidates are the same for any larger N.

Every candidate is scored by the real test (:func:`axis_task`): the hand is built with the
axes, and the contact IK with MuJoCo's collision verdict (:func:`mjhand.metrics.kapandji.
run_kapandji`) runs the 16 targets and the clinical positions 1-10; the TOI is measured with
:class:`~mjhand.metrics.opposability.Opposability` at the spec's base. No proxy screens
candidates out. The lateral pinch is reported beside them: clinical position 1 reached and
the pad facing the index middle phalanx's radial side within :data:`PINCH_CONE_DEG`.

The result keeps the Pareto front (:mod:`mjhand.search.pareto`) of (16-target count,
clinical score, TOI), all maximised, not one weighted sum. Each candidate's score is kept in
the search journal (:mod:`mjhand.search.journal`) the moment it is known, so a run killed
and started again resumes, and a run with more candidates extends the same journal.
"""

from __future__ import annotations

import csv
import dataclasses
import hashlib
import json
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from mjhand.errors import HomePoseError, MjhandError
from mjhand.io import atomic_path
from mjhand.progress import Silent
from mjhand.runner import Done, Runner
from mjhand.search.journal import Journal
from mjhand.search.pareto import dominators, pareto_front
from mjhand.spec import HandSpec
from mjhand.spec.types import ThumbAxes

AXES = ("cmc_abd", "cmc_flex", "mcp")
"""The searched axes; the IP shares the MCP's."""

PINCH_CONE_DEG = 45.0
"""The lateral pinch holds when the pad's normal is within this of facing the index middle
phalanx's radial side (the opposite of its outward normal) [deg] [choice]."""

OBJECTIVES = ("reached", "clinical", "toi")
"""What the front maximises: the 16-target count, the clinical score 0-10, the TOI."""

MIN_OFF_X = 0.1
"""A flexion axis needs sin(angle to x) >= this (the spec reader's rule, about 6 deg)."""


def axis_of(azimuth_deg: float, elevation_deg: float) -> tuple[float, float, float]:
    """The unit axis at ``azimuth_deg`` about z from x and ``elevation_deg`` from x-y."""
    az, el = math.radians(azimuth_deg), math.radians(elevation_deg)
    return (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))


def angles_of(axis: tuple[float, float, float]) -> tuple[float, float]:
    """(azimuth, elevation) [deg] of a non-zero axis: the inverse of :func:`axis_of`."""
    x, y, z = (float(v) for v in axis)
    norm = math.sqrt(x * x + y * y + z * z)
    return math.degrees(math.atan2(y, x)), math.degrees(math.asin(max(-1.0, min(1.0, z / norm))))


class AxisCandidate(NamedTuple):
    """One set of thumb axes and a pulp: (azimuth, elevation) [deg] per axis of :data:`AXES`."""

    cmc_abd: tuple[float, float]
    cmc_flex: tuple[float, float]
    mcp: tuple[float, float]
    pulp_deg: float

    def axes(self) -> ThumbAxes:
        """The spec's axes (the IP's is the MCP's), unit vectors in the thumb base frame."""
        mcp = axis_of(*self.mcp)
        return ThumbAxes(axis_of(*self.cmc_abd), axis_of(*self.cmc_flex), mcp, mcp)

    def apply(self, spec: HandSpec) -> HandSpec:
        """``spec`` with these axes and this pulp."""
        thumb = dataclasses.replace(spec.thumb, axis=self.axes(), pulp_deg=self.pulp_deg)
        return dataclasses.replace(spec, thumb=thumb)

    def as_dict(self) -> dict:
        """Angles and the unit axes, rounded for a reader."""
        out: dict[str, Any] = {}
        for name, axis in zip(AXES, self.axes(), strict=False):
            az, el = getattr(self, name)
            out[name] = {
                "azimuth_deg": round(az, 4),
                "elevation_deg": round(el, 4),
                "axis": [round(v, 4) for v in axis],
            }
        out["pulp_deg"] = round(self.pulp_deg, 4)
        return out


def spec_candidate(spec: HandSpec) -> AxisCandidate:
    """The spec's own axes and pulp as a candidate (its IP axis is taken to be its MCP's)."""
    axis = spec.thumb.axis
    return AxisCandidate(
        angles_of(axis.cmc_abd), angles_of(axis.cmc_flex), angles_of(axis.mcp), spec.thumb.pulp_deg
    )


@dataclass(frozen=True)
class AxisSpace:
    """Where candidates are drawn: each angle uniform within ``spread_deg`` of the spec's
    (elevations clipped to -90..90), the pulp uniform in ``pulp_deg`` [deg]."""

    spread_deg: float = 30.0
    pulp_deg: tuple[float, float] = (30.0, 90.0)

    def __post_init__(self):
        if not (isinstance(self.spread_deg, int | float) and 0.0 < self.spread_deg <= 180.0):
            raise MjhandError(f"spread {self.spread_deg!r} deg: accepted: more than 0, up to 180")
        lo, hi = self.pulp_deg
        if not (0.0 <= lo <= hi <= 90.0):
            raise MjhandError(
                f"pulp range {lo:g} {hi:g} deg: accepted: LO <= HI, both within 0..90 deg"
            )

    def as_dict(self) -> dict:
        return {"spread_deg": self.spread_deg, "pulp_deg": list(self.pulp_deg)}

    def candidates(self, spec: HandSpec, n: int, seed: int) -> list[AxisCandidate]:
        """``n`` candidates: the spec's own first, then seeded draws (``default_rng([seed,
        k])`` for candidate k). A flexion axis drawn within about 6 deg of the thumb's long
        axis (which the spec reader refuses) is drawn again from the same stream."""
        if not (isinstance(n, int) and n >= 1):
            raise MjhandError(f"candidates {n!r}: accepted: a whole number, 1 or more")
        own = spec_candidate(spec)
        out = [own]
        for k in range(1, n):
            rng = np.random.default_rng([seed, k])
            angles = []
            for name in AXES:
                az0, el0 = getattr(own, name)
                while True:
                    az = az0 + rng.uniform(-self.spread_deg, self.spread_deg)
                    el = float(
                        np.clip(el0 + rng.uniform(-self.spread_deg, self.spread_deg), -90, 90)
                    )
                    az = (az + 180.0) % 360.0 - 180.0
                    if name == "cmc_abd" or math.hypot(*axis_of(az, el)[1:]) >= MIN_OFF_X:
                        break
                angles.append((round(float(az), 6), round(el, 6)))
            pulp = round(float(rng.uniform(*self.pulp_deg)), 6)
            out.append(AxisCandidate(*angles, pulp))
        return out


@dataclass(frozen=True)
class AxisTask:
    """One candidate's scoring, as a task a worker process can run."""

    k: int
    spec: HandSpec
    """The hand with the candidate's axes and pulp applied."""
    tol_mm: float
    eps_mm: float
    seed: int


def axis_task(task: AxisTask) -> tuple[int, dict]:
    """Score ``task``'s hand by the real test: its ``k`` and ``reached`` (of the 16 targets),
    ``clinical`` (the score 0-10), ``positions`` (the clinical positions reached), ``toi``,
    ``rsd_percent``, the lateral pinch (``pinch_deg``: the pad's angle from facing the
    index middle phalanx's radial side at position 1's pose; ``pinch``: position 1 reached
    within :data:`PINCH_CONE_DEG`), ``seconds`` (``toi_seconds`` of them the TOI's); ``note``
    when the test cannot start."""
    from mjhand.metrics.kapandji import run_kapandji
    from mjhand.metrics.opposability import Opposability
    from mjhand.model import build_model
    from mjhand.model.geometry import hand_geometry

    began = time.perf_counter()
    spec = task.spec
    try:
        model = build_model(spec).compile(scene=True)
    except HomePoseError as exc:
        if exc.fingers is not None:
            raise
        return task.k, {"note": "no home pose", "seconds": round(time.perf_counter() - began, 3)}
    result = run_kapandji(model, tol_mm=task.tol_mm, eps_mm=task.eps_mm, seed=task.seed)
    measured = time.perf_counter()
    base = np.array([[*spec.thumb.base_mm, spec.thumb.theta_z_deg]])
    toi = Opposability(hand_geometry(spec)).measure_many(base)[0]
    toi_seconds = time.perf_counter() - measured
    first = dict(result.clinical)[1]
    facing = _pinch_deg(model, spec, first.q)
    return task.k, {
        "reached": result.reached,
        "clinical": result.kapandji_score,
        "positions": [p for p, r in result.clinical if r.reached],
        "toi": round(float(toi.toi), 6),
        "rsd_percent": round(float(toi.rsd_percent), 4),
        "pinch_deg": round(facing, 2),
        "pinch": bool(first.reached and facing <= PINCH_CONE_DEG),
        "position1_mm": round(first.error_mm, 3),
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
    cap = distal.xpos + distal.xmat.reshape(3, 3) @ np.array([(length - width / 2) * 1e-3, 0, 0])
    pad = data.site("thumb_pulp").xpos - cap
    radial = data.body("index_middle").xmat.reshape(3, 3)[:, 1]  # +y: the thumb side
    cosine = float(-radial @ pad / np.linalg.norm(pad))
    return math.degrees(math.acos(max(-1.0, min(1.0, cosine))))


@dataclass(frozen=True)
class AxisResult:
    """The scored candidates, the front and where the spec's own axes (candidate 0) sit."""

    spec_name: str
    space: AxisSpace
    candidates: tuple[AxisCandidate, ...]
    scores: tuple[dict, ...]
    front: tuple[int, ...]
    """Indices of the non-dominated candidates (those the test could start on)."""
    seed: int
    tol_mm: float
    eps_mm: float
    seconds: float
    computed: int
    """Candidates scored by this run (the others were read back from the journal)."""

    def objectives(self, k: int) -> tuple[float, ...]:
        """Candidate ``k``'s (16-target count, clinical score, TOI)."""
        return tuple(float(self.scores[k][o]) for o in OBJECTIVES)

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
            "seed": self.seed,
            "tol_mm": self.tol_mm,
            "eps_mm": self.eps_mm,
            "seconds": round(self.seconds, 2),
            "computed": self.computed,
            "objectives": list(OBJECTIVES),
            "pinch_cone_deg": PINCH_CONE_DEG,
            "reference": self.reference,
            "front": [{"k": k, **self.row(k)} for k in self.front],
        }


def run_axes(
    spec: HandSpec,
    candidates: int,
    *,
    space: AxisSpace | None = None,
    seed: int = 0,
    tol_mm: float = 1.0,
    eps_mm: float = 0.5,
    runner: Runner | None = None,
    journal: str | Path | None = None,
    progress: Callable[[str, int], Any] | None = None,
) -> AxisResult:
    """Score ``candidates`` sets of thumb axes of ``spec`` (its own first) and keep the front.

    Args:
        spec: the hand; its base, lengths, widths, ranges and coupling stay.
        candidates: how many sets, the spec's own included.
        space: where the others are drawn (default :class:`AxisSpace`).
        seed: draws the candidates and seeds the Kapandji test's random IK starts.
        tol_mm, eps_mm: the Kapandji test's tolerance and accepted overlap [mm].
        runner: where the candidates are scored (default: this process).
        journal: an SQLite file keeping each score as it is known; the same search run
            again reads them back (:mod:`mjhand.search.journal`).
        progress: ``progress(stage, total)``, a context manager with ``advance()``.
    """
    began = time.perf_counter()
    space = space or AxisSpace()
    drawn = space.candidates(spec, candidates, seed)
    identity = {
        "search": "thumb-axes",
        "spec": hashlib.sha256(repr(spec).encode()).hexdigest(),
        "space": space.as_dict(),
        "seed": seed,
        "tol_mm": tol_mm,
        "eps_mm": eps_mm,
    }
    store = Journal(journal, identity) if journal is not None else None
    known: dict[int, dict] = store.results if store is not None else {}
    runner = runner or Runner(1)
    scores: list[dict] = [{} for _ in drawn]
    computed = 0
    tasks = (
        Done((k, known[k]))
        if k in known
        else AxisTask(k, spec if k == 0 else c.apply(spec), tol_mm, eps_mm, seed)
        for k, c in enumerate(drawn)
    )
    try:
        with (progress or Silent)("thumb axes", len(drawn)) as bar:
            for k, score in runner.imap(axis_task, tasks):
                if k not in known:
                    computed += 1
                    if store is not None:
                        store.put(k, score)
                scores[k] = score
                bar.advance()
    finally:
        if store is not None:
            store.close()
    started = [k for k, s in enumerate(scores) if "note" not in s]
    table = [[float(scores[k][o]) for o in OBJECTIVES] for k in started]
    front = tuple(started[j] for j in pareto_front(table))
    return AxisResult(
        spec.name,
        space,
        tuple(drawn),
        tuple(scores),
        front,
        seed,
        tol_mm,
        eps_mm,
        time.perf_counter() - began,
        computed,
    )


CSV_COLUMNS = (
    "k",
    "on_front",
    "reached",
    "clinical",
    "toi",
    "rsd_percent",
    "pinch",
    "pinch_deg",
    "position1_mm",
    "positions",
    "cmc_abd_az",
    "cmc_abd_el",
    "cmc_flex_az",
    "cmc_flex_el",
    "mcp_az",
    "mcp_el",
    "pulp_deg",
    "seconds",
    "toi_seconds",
    "note",
)


def _cells(result: AxisResult, k: int) -> list[str]:
    score, c = result.scores[k], result.candidates[k]
    values = {
        "k": k,
        "on_front": k in result.front,
        **score,
        "positions": " ".join(map(str, score.get("positions", []))),
        "pulp_deg": c.pulp_deg,
    }
    for name in AXES:
        values[f"{name}_az"], values[f"{name}_el"] = getattr(c, name)
    out = []
    for column in CSV_COLUMNS:
        value = values.get(column)
        if isinstance(value, bool):
            out.append("true" if value else "false")
        elif isinstance(value, float):
            out.append(f"{value:.6g}")
        else:
            out.append("" if value is None else str(value))
    return out


def write_axes(result: AxisResult, out_dir: str | Path) -> list[Path]:
    """``candidates.csv`` (every candidate), ``front.csv``, ``front.json`` and ``front.png``
    into ``out_dir``, each written atomically."""
    from mjhand.search.plots import write_front

    out_dir = Path(out_dir)
    paths = []
    for name, ks in (("candidates.csv", range(len(result.scores))), ("front.csv", result.front)):
        with atomic_path(out_dir / name) as tmp:
            with tmp.open("w", newline="", encoding="utf-8") as f:
                writer = csv.writer(f)
                writer.writerow(CSV_COLUMNS)
                writer.writerows(_cells(result, k) for k in ks)
        paths.append(out_dir / name)
    with atomic_path(out_dir / "front.json") as tmp:
        tmp.write_text(json.dumps(result.as_dict(), indent=2) + "\n", encoding="utf-8")
    paths.append(out_dir / "front.json")
    paths.append(write_front(result, out_dir / "front.png"))
    return paths


def front_table(result: AxisResult) -> str:
    """The front a person reads, best 16-target count first, and where the spec's axes sit."""
    lines = [
        f"{len(result.scores)} candidates ({result.computed} scored now, "
        f"{result.seconds:.1f} s); the front: {len(result.front)}",
        f"{'k':>5s} {'16':>3s} {'clin':>4s} {'TOI':>7s} {'pinch deg':>9s}  axes az/el deg, pulp",
    ]
    for k in sorted(result.front, key=lambda k: tuple(-v for v in result.objectives(k))):
        lines.append(_line(result, k))
    ref = result.reference
    if "note" in ref:
        lines.append(f"the spec's axes (k 0): {ref['note']}")
    else:
        where = "on the front" if ref["on_front"] else "dominated"
        lines.append(f"the spec's axes (k 0), {where}:")
        lines.append(_line(result, 0))
        if ref.get("dominated_by"):
            lines.append("dominated by, e.g.:")
            lines.extend(_line(result, d["k"]) for d in ref["dominated_by"][:3])
    return "\n".join(lines)


def _line(result: AxisResult, k: int) -> str:
    s, c = result.scores[k], result.candidates[k]
    axes = " ".join(f"{a:.0f}/{e:.0f}" for a, e in (c.cmc_abd, c.cmc_flex, c.mcp))
    return (
        f"{k:5d} {s['reached']:3d} {s['clinical']:4d} {s['toi']:7.4f} {s['pinch_deg']:9.1f}  "
        f"{axes}, {c.pulp_deg:.0f}"
    )
