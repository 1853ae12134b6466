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
3. A verified base stops at its first unreached target, tried hardest first (by the
   screen's bound); a base that passes runs all 16 either way.

Each candidate's status says how far it went: ``rejected`` (by the screen), ``pass`` and
``fail`` (verified), ``not_needed`` (screened in, but verifying it cannot change the best
base or the top ranking), and, when a budget of verifications was set and spent,
``unverified`` (it could have changed the answer: the result says it is incomplete).
``exact=True`` turns every shortcut off.
"""

from __future__ import annotations

import csv
import hashlib
import json
import math
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from scipy import ndimage

from mjhand import data as shipped
from mjhand.config import Reader, read_text
from mjhand.errors import MjhandError, ModelError
from mjhand.io import atomic_path
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.opposability import Opposability
from mjhand.metrics.targets import chain_target
from mjhand.model import build_model, move_thumb_base, thumb_probe
from mjhand.model.contacts import DistanceProbe
from mjhand.model.geometry import HandGeometry, hand_geometry
from mjhand.model.kinematics import chain_grid, grid_points, link_frames
from mjhand.names import CREASE_JOINTS, FINGERS, POSITIONS, TARGETS
from mjhand.paper import CHILD_LENGTH_MM
from mjhand.placement import hand_length_mm
from mjhand.progress import Silent
from mjhand.runner import Done, Runner, local_cores
from mjhand.search.journal import Journal
from mjhand.spec import HandSpec
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

DEFAULT_SPACE = shipped.path("spaces", "default")
AXES = ("x_mm", "y_mm", "z_mm", "theta_deg")
MAX_CANDIDATES = 2_000_000
STATUSES = ("rejected", "fail", "pass", "not_needed", "unverified")
CSV_COLUMNS = (
    "x_mm",
    "y_mm",
    "z_mm",
    "theta_deg",
    "status",
    "reached",
    "passed",
    "toi",
    "rsd_percent",
    "kept",
    "checked",
    "screen_mm",
    "note",
)


class SpaceError(MjhandError):
    """A search space file is malformed."""


# -- the search space ----------------------------------------------------------------------


@dataclass(frozen=True)
class Interval:
    min: float
    max: float
    step: float

    def values(self) -> np.ndarray:
        count = math.floor((self.max - self.min) / self.step + 1e-9) + 1
        return np.round(self.min + self.step * np.arange(count), 9)


@dataclass(frozen=True)
class SearchSpace:
    x_mm: Interval
    y_mm: Interval
    z_mm: Interval
    theta_deg: Interval
    rsd_threshold_percent: float = 20.0

    def candidates(self) -> np.ndarray:
        """Every base (N, 4): x, y, z [mm], theta [deg]; x varies slowest."""
        axes = [getattr(self, a).values() for a in AXES]
        return np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 4)

    @property
    def size(self) -> int:
        return math.prod(len(getattr(self, a).values()) for a in AXES)

    def scaled(self, factor: float) -> SearchSpace:
        """The lengths (bounds and steps) times ``factor``; theta kept."""

        def scale(i: Interval) -> Interval:
            return Interval(i.min * factor, i.max * factor, i.step * factor)

        return replace(self, x_mm=scale(self.x_mm), y_mm=scale(self.y_mm), z_mm=scale(self.z_mm))

    def as_dict(self) -> dict:
        out: dict[str, Any] = {a: asdict(getattr(self, a)) for a in AXES}
        out["rsd_threshold_percent"] = self.rsd_threshold_percent
        return out


class _SpaceReader(Reader):
    what = "space"
    error = SpaceError

    def interval(self, value: Any, path: str, bound: float, unit: str) -> Interval:
        table = self.table(value, path, ("min", "max", "step"))
        lo = self.number(table["min"], f"{path}.min", -bound, bound, unit=unit)
        hi = self.number(table["max"], f"{path}.max", -bound, bound, unit=unit)
        step = self.number(table["step"], f"{path}.step", 0.0, bound, lo_open=True, unit=unit)
        if lo > hi:
            raise self.fail(path, f" = {value!r}: min > max, no point; accepted: min <= max")
        return Interval(lo, hi, step)

    def space(self, data: dict) -> SearchSpace:
        self.table(data, "", AXES, ("rsd_threshold_percent",))
        lengths = {a: self.interval(data[a], a, 500.0, "mm") for a in AXES[:3]}
        theta = self.interval(data["theta_deg"], "theta_deg", 180.0, "deg")
        threshold = self.number(
            data.get("rsd_threshold_percent", 20.0),
            "rsd_threshold_percent",
            0.0,
            1000.0,
            lo_open=True,
            unit="%",
        )
        space = SearchSpace(**lengths, theta_deg=theta, rsd_threshold_percent=threshold)
        if space.size > MAX_CANDIDATES:
            raise self.fail(
                "", f"{space.size} candidates: too many; accepted: at most {MAX_CANDIDATES}"
            )
        return space


def parse_space(text: str, source: str = "<string>") -> SearchSpace:
    reader = _SpaceReader(source)
    return reader.space(reader.loads(text))


def load_space(path: str | Path) -> SearchSpace:
    return parse_space(read_text(path, "space", SpaceError), source=str(path))


def default_space(spec: HandSpec) -> SearchSpace:
    """The default space, scaled by the ratio of ``spec``'s hand length to the child hand's."""
    space = load_space(DEFAULT_SPACE)
    factor = hand_length_mm(spec) / CHILD_LENGTH_MM
    return space if abs(factor - 1.0) < 1e-9 else space.scaled(factor)


# -- the screen ----------------------------------------------------------------------------


def _levers(chain, link_index: int, local: np.ndarray) -> list[float]:
    """Per joint of ``chain``: an upper bound on its distance to a point of link ``link_index``.

    A joint sits at its link's origin; links are consecutive along x, so the point is at most
    the lengths between plus its distance from its own link's origin away [m]. ``local`` is
    the point in its link's frame, (3,) or (N, 3) for a point that moves on the link.
    """
    out = []
    radius = float(np.linalg.norm(np.atleast_2d(local), axis=-1).max())
    for k, link in enumerate(chain.links):
        reach = sum(chain.links[m].length for m in range(k, link_index)) + radius
        out.extend([reach if k <= link_index else 0.0] * len(link.joints))
    return out


def _step_bound(geometry: HandGeometry, chain, levers: list[float], steps: np.ndarray) -> float:
    """How far the point can be from the nearest grid sample [m].

    The nearest sample differs by at most half a step on each actuated DoF; moving one DoF at
    a time, each joint it drives (the follower at its ratio) swings the point along an arc
    no longer than lever * angle.
    """
    names = [j.name for j in chain.joints]
    ratio = {c.follower: (c.leader, c.ratio) for c in geometry.couplings if c.follower in names}
    total = 0.0
    for j, name in enumerate(names):
        leader, r = ratio.get(name, (name, 1.0))
        total += abs(r) * levers[j] * steps[names.index(leader)] / 2
    return total


def _grid_steps(chain, samples: np.ndarray) -> np.ndarray:
    return np.array(
        [(j.range[1] - j.range[0]) / (n - 1) for j, n in zip(chain.joints, samples, strict=True)]
    )


@dataclass
class ReachScreen:
    """Lower bounds on each target's pulp-to-target error, for any thumb base.

    Build with :meth:`of`; :meth:`bounds` then takes bases in bulk.
    """

    field: np.ndarray
    """Distance from each voxel centre to the nearest sampled pulp position [m]."""
    origin: np.ndarray
    voxel: float
    targets: np.ndarray
    """(16, S, 3) target positions over the finger's flexion, hand frame [m]."""
    slack: np.ndarray
    """(16,) what the sampling and the field can miss, per target [m]."""

    @classmethod
    def of(
        cls,
        geometry: HandGeometry,
        *,
        thumb_step_deg: float = 1.0,
        finger_step_deg: float = 1.0,
        voxel_mm: float = 0.5,
    ) -> ReachScreen:
        thumb = geometry.chain("thumb")
        in_base = thumb.in_base_frame()
        pulp_link, pulp = thumb.site("thumb_pulp")
        cloud, samples = grid_points(
            geometry, in_base, rad_from_deg(thumb_step_deg), pulp_link, pulp
        )
        thumb_slack = _step_bound(
            geometry, thumb, _levers(thumb, pulp_link, pulp), _grid_steps(thumb, samples)
        )
        voxel = m_from_mm(voxel_mm)
        index = np.floor(cloud / voxel).astype(np.int64)
        origin = index.min(axis=0) - 2
        empty = np.ones(index.max(axis=0) - origin + 3, dtype=bool)
        local = index - origin
        empty[local[:, 0], local[:, 1], local[:, 2]] = False
        distance = ndimage.distance_transform_edt(empty).astype(np.float32) * voxel
        targets, slack = [], []
        for finger in FINGERS:
            chain = geometry.chain(finger)
            qf, fsamples = chain_grid(geometry, chain, rad_from_deg(finger_step_deg))
            frames = link_frames(chain, qf)
            for position in POSITIONS:
                k, local = chain_target(chain, position)
                rot, pos = frames[k]
                points = local(qf)
                targets.append(pos + np.einsum("nij,nj->ni", rot, points))
                levers = _levers(chain, k, points)
                if position in CREASE_JOINTS:
                    # A crease also slides on its link as its joint turns: add its speed.
                    fine = np.linspace(*chain.joints[k].range, 1001)
                    speed = np.linalg.norm(np.diff(local(np.repeat(fine[:, None], 3, 1)), axis=0))
                    levers[k] += float(speed.max() / (fine[1] - fine[0]))
                finger_slack = _step_bound(geometry, chain, levers, _grid_steps(chain, fsamples))
                # Voxel centres stand for both points: each may be half a diagonal away.
                slack.append(thumb_slack + finger_slack + math.sqrt(3.0) * voxel)
        return cls(
            distance, origin.astype(np.float64) * voxel, voxel, np.array(targets), np.array(slack)
        )

    def bounds(self, bases: np.ndarray, chunk: int = 512) -> np.ndarray:
        """(N, 16) lower bounds on the error [mm] for bases (N, 4): x, y, z [mm], theta [deg].

        In each base's frame a target is R(theta)^T (p - t): the rotated targets are shared
        by the bases of one theta, and a base only shifts them by R(theta)^T t. Voxel
        coordinates in float32 (a voxel's 1e-7 relative error is far inside the slack).
        Chunks of bases run in threads, one a core (numpy releases the GIL in them); each
        writes its own rows, so the result does not depend on the threads.
        """
        out = np.empty((len(bases), len(self.targets)))
        shape = np.array(self.field.shape)
        top = (shape - 1).astype(np.float32)
        parts = []
        for theta in np.unique(bases[:, 3]):
            rows = np.flatnonzero(bases[:, 3] == theta)
            c, s = math.cos(rad_from_deg(theta)), math.sin(rad_from_deg(theta))
            rt = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # R(theta)^T
            # Voxel coordinates, continuous: a voxel's index is the floor.
            targets = ((self.targets @ rt.T - self.origin) / self.voxel).astype(np.float32)
            shifts = (m_from_mm(bases[rows, :3]) @ rt.T / self.voxel).astype(np.float32)
            for start in range(0, len(rows), chunk):
                parts.append((targets, shifts[start : start + chunk], rows[start : start + chunk]))

        def bound(part: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
            targets, shift, rows = part
            p = targets[None] - shift[:, None, None, :]
            # Outside the field's box of voxel centres: the distance to the box adds.
            clipped = np.clip(p, 0.5, top + 0.5)
            outside = np.linalg.norm(p - clipped, axis=-1) * self.voxel
            index = np.minimum(clipped.astype(np.int32), shape - 1)
            inside = self.field[index[..., 0], index[..., 1], index[..., 2]] - outside
            distance = np.maximum(outside, inside).min(axis=-1)  # over the flexion samples
            out[rows] = mm_from_m(distance - self.slack)

        with ThreadPoolExecutor(local_cores()) as threads:
            list(threads.map(bound, parts))
        return out


# -- the search ----------------------------------------------------------------------------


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

    @property
    def base(self) -> tuple[float, float, float, float]:
        return (self.x_mm, self.y_mm, self.z_mm, self.theta_deg)

    def record(self, verification: dict) -> None:
        """Take a Kapandji verification's figures (see :func:`verify_task`)."""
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
    tol_mm: float
    eps_mm: float
    seed: int
    top_count: int
    rows: list[Row]
    seconds: float
    method: str = "grid"

    @property
    def ranking(self) -> list[Row]:
        """Kept candidates by descending TOI (ties: space order), as far as established."""
        kept = [r for r in self.rows if r.kept]
        return sorted(kept, key=lambda r: -r.toi)[: self.top_count]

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
            "tol_mm": self.tol_mm,
            "eps_mm": self.eps_mm,
            "seed": self.seed,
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
        }


def run_search(
    spec: HandSpec,
    space: SearchSpace,
    *,
    exact: bool = False,
    tol_mm: float = 1.0,
    eps_mm: float = 0.5,
    seed: int = 0,
    top: int = 10,
    targets: tuple[str, ...] = TARGETS,
    opposability: Opposability | None = None,
    progress: Callable[[str, int], Any] | None = None,
    budget: int | None = None,
    runner: Runner | None = None,
    journal: str | Path | None = None,
) -> SearchResult:
    """Search ``space`` for the best thumb base of ``spec``.

    Args:
        spec: the hand; its own thumb base is ignored.
        space: the candidate bases and the sigma_r threshold.
        exact: run the whole Kapandji test on every candidate (the reference).
        tol_mm, eps_mm, seed: the Kapandji test's settings.
        top: how many of the best kept candidates to rank (the fast path verifies until it
            has them).
        targets: the Kapandji targets a base must reach (default: all 16).
        opposability: a prepared TOI measurer (default: the defaults of
            :mod:`mjhand.opposability`).
        progress: ``progress(stage, total)`` returns a context manager with ``advance()``
            (e.g. :class:`mjhand.progress.Progress`).
        budget: at most this many Kapandji tests on the fast path (bases without a home
            pose do not count); the bases left that could change the answer are marked
            ``unverified``.
        runner: where the verifications run (default: this process).
        journal: an SQLite file that keeps each verification as it is known; a search run
            again with the same journal reads them back (see :mod:`mjhand.journal`).
    """
    began = time.perf_counter()
    for name in targets:
        if name not in TARGETS:
            raise MjhandError(f"target {name!r} does not exist; accepted: {', '.join(TARGETS)}")
    identity = {
        "spec": hashlib.sha256(repr(spec).encode()).hexdigest(),
        "space": space.as_dict(),
        "exact": exact,
        "tol_mm": tol_mm,
        "eps_mm": eps_mm,
        "seed": seed,
        "top": top,
        "targets": list(targets),
        "budget": budget,
    }
    store = Journal(journal, identity) if journal is not None else None
    geometry = hand_geometry(spec)
    measure = opposability or Opposability(geometry)
    bases = space.candidates()
    columns = [TARGETS.index(t) for t in targets]
    bounds = ReachScreen.of(geometry).bounds(bases)[:, columns]
    rows = [
        Row(*map(float, b), screen_mm=round(float(bound.max()), 4))
        for b, bound in zip(bases, bounds, strict=True)
    ]
    threshold = space.rsd_threshold_percent
    progress = progress or Silent
    runner = runner or Runner(1)

    def verified(ks: list[int], stop: bool) -> Iterator[tuple[int, dict]]:
        """Each candidate's verification, in order: from the journal, else computed."""
        known = store.results if store is not None else {}
        tasks = (
            Done((k, known[k]))
            if k in known
            else VerifyTask(
                k,
                spec,
                rows[k].base,
                tol_mm,
                eps_mm,
                seed,
                tuple(targets),
                tuple(targets[j] for j in np.argsort(-bounds[k], kind="stable")) if stop else None,
            )
            for k in ks
        )
        for k, result in runner.imap(verify_task, tasks):
            if store is not None and k not in known:
                store.put(k, result)
            rows[k].record(result)
            yield k, result

    def opposes(ks: list[int], measured: list | None = None) -> None:
        measured = measure.measure_many(bases[ks]) if measured is None else measured
        for k, o in zip(ks, measured, strict=True):
            row = rows[k]
            row.toi, row.rsd_percent, row.volumes_mm3 = o.toi, o.rsd_percent, o.volumes_mm3

    try:
        if exact:
            with progress("search (exact)", len(rows)) as bar:
                for k, _ in verified(list(range(len(rows))), stop=False):
                    if rows[k].passed:
                        opposes([k])
                        rows[k].kept = rows[k].rsd_percent < threshold
                    bar.advance()
        else:
            screened = [k for k, row in enumerate(rows) if row.screen_mm <= tol_mm]
            for row in rows:
                if row.screen_mm > tol_mm:
                    row.status, row.passed = "rejected", False
            with (
                progress("opposability", len(screened)) as bar,
                ThreadPoolExecutor(local_cores()) as threads,
            ):
                # Chunks in threads, one a core (numpy releases the GIL), written in order.
                parts = [screened[i : i + 1024] for i in range(0, len(screened), 1024)]
                measured = threads.map(lambda ks: measure.measure_many(bases[ks]), parts)
                for part, results in zip(parts, measured, strict=True):
                    opposes(part, results)
                    bar.advance(len(part))
            order = sorted(
                (k for k in screened if rows[k].rsd_percent < threshold),
                key=lambda k: -rows[k].toi,
            )
            # The budget counts Kapandji tests: a base found to have no home pose costs a
            # fraction of one and does not spend it.
            found, spent, done = 0, 0, 0
            with progress("kapandji", len(order)) as bar:
                stream = verified(order, stop=True)
                for k, result in stream:
                    bar.advance()
                    done += 1
                    spent += result["checked"] > 0
                    if rows[k].passed:
                        rows[k].kept = True
                        found += 1
                    if found >= top or (budget is not None and spent >= budget):
                        break
                stream.close()
            if found < top:
                for k in order[done:]:
                    rows[k].status = "unverified"
    finally:
        if store is not None:
            store.close()
    return SearchResult(
        spec_name=spec.name,
        space=space,
        exact=exact,
        tol_mm=tol_mm,
        eps_mm=eps_mm,
        seed=seed,
        top_count=top,
        rows=rows,
        seconds=time.perf_counter() - began,
    )


@dataclass(frozen=True)
class VerifyTask:
    """One candidate's Kapandji verification, as a task a worker process can run."""

    k: int
    spec: HandSpec
    base: tuple[float, float, float, float]
    tol_mm: float
    eps_mm: float
    seed: int
    targets: tuple[str, ...]
    order: tuple[str, ...] | None
    """Hardest first, stopping at the first failure; None: all targets, in their order."""


_WORKER_MODELS: dict[str, tuple[mujoco.MjModel, DistanceProbe]] = {}
"""Per process: one compiled scene per hand (by spec), whose thumb each check moves."""


def _model_on(spec: HandSpec, base: tuple[float, float, float, float]) -> mujoco.MjModel:
    """The compiled scene of ``spec`` with its thumb on ``base``: compiled once per process
    and hand, then moved (:func:`~mjhand.model.move_thumb_base`), not recompiled."""
    key = hashlib.sha256(repr(spec.with_thumb_base(0.0, 0.0, 0.0, 0.0)).encode()).hexdigest()
    if key not in _WORKER_MODELS:
        model = build_model(spec, home=False).compile(scene=True)
        _WORKER_MODELS.clear()
        _WORKER_MODELS[key] = (model, thumb_probe(hand_geometry(spec), model))
    model, probe = _WORKER_MODELS[key]
    move_thumb_base(model, hand_geometry(spec.with_thumb_base(*base)), probe)
    return model


def verify_task(check: VerifyTask) -> tuple[int, dict]:
    try:
        model = _model_on(check.spec, check.base)
    except ModelError:
        # No home pose: the thumb on this base collides with the hand at rest; the test
        # cannot start, so the base fails it.
        return check.k, {"checked": 0, "reached": 0, "passed": False, "note": "no home pose"}
    result = run_kapandji(
        model,
        tol_mm=check.tol_mm,
        eps_mm=check.eps_mm,
        seed=check.seed,
        targets=list(check.targets),
        clinical=False,
        order=None if check.order is None else list(check.order),
        stop_on_failure=check.order is not None,
    )
    reached = result.reached
    return check.k, {
        "checked": len(result.targets),
        "reached": reached,
        "passed": reached == len(check.targets),
    }


# -- outputs -------------------------------------------------------------------------------


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def write_search(result: SearchResult, out_dir: str | Path) -> list[Path]:
    """Write ``candidates.csv``, ``best.json`` and the plots into ``out_dir``, atomically."""
    out_dir = Path(out_dir)
    with atomic_path(out_dir / "candidates.csv") as tmp:
        with tmp.open("w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f)
            writer.writerow(CSV_COLUMNS)
            for row in result.rows:
                writer.writerow([_cell(getattr(row, c)) for c in CSV_COLUMNS])
    with atomic_path(out_dir / "best.json") as tmp:
        tmp.write_text(json.dumps(result.as_dict(), indent=2) + "\n", encoding="utf-8")
    from mjhand.search.plots import write_plots

    return [out_dir / "candidates.csv", out_dir / "best.json", *write_plots(result, out_dir)]


def top_table(result: SearchResult) -> str:
    """The ranking a person reads, with the counts per status."""
    counts = result.counts()
    lines = [
        f"{len(result.rows)} candidates ({'exact' if result.exact else 'fast'}, "
        f"{result.seconds:.1f} s): "
        + ", ".join(f"{n} {s.replace('_', ' ')}" for s, n in counts.items()),
    ]
    best = result.best
    threshold = result.space.rsd_threshold_percent
    if not result.complete:
        lines.append(
            f"incomplete: the budget of verifications ran out; {counts['unverified']} bases "
            "that could change the answer were not verified"
        )
    if best is None:
        verified = "verified " if not result.complete else ""
        lines.append(f"no {verified}base passes the Kapandji test with sigma_r < {threshold:g} %")
        return "\n".join(lines)
    lines.append(
        f"best base: ({best.x_mm:g}, {best.y_mm:g}, {best.z_mm:g}) mm, {best.theta_deg:g} deg: "
        f"TOI {best.toi:.4f}, sigma_r {best.rsd_percent:.1f} %"
    )
    header = ("rank", "x mm", "y mm", "z mm", "theta", "TOI", "sigma_r %")
    lines.append(" ".join(f"{h:>9s}" for h in header))
    for k, r in enumerate(result.ranking, 1):
        cells = (str(k), *(f"{v:g}" for v in r.base), f"{r.toi:.4f}", f"{r.rsd_percent:.1f}")
        lines.append(" ".join(f"{c:>9s}" for c in cells))
    return "\n".join(lines)
