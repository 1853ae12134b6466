"""``mjhand design``: the whole design method on one hand, and a report to read.

Stages, each timed and each printed as one line (a bar on the long ones):

1. **placement** - the spec as given, or fingers placed from a hand length and breadth
   (:mod:`mjhand.placement`);
2. **search** - the thumb-base search (:mod:`mjhand.search`) over the default space scaled to
   the hand, or the one given; its journal in ``DIR/search`` makes a second run reuse every
   verification the first one finished. The chosen base is the search's best; when no base
   is established (none passed, or the budget of verifications ran out) the spec's own base
   is kept and the report says so;
3. **thumb_axes** - with ``axes_candidates``, the thumb-axis search (:mod:`mjhand.search.axes`)
   at the chosen base (``DIR/thumb_axes``, resumable like the search); by default not run;
4. **model** - the model folder with the chosen base (``DIR/model``), a render per named
   camera, and the Menagerie step test;
5. **kapandji** - the 16-target test and its renders (``DIR/kapandji``);
6. **opposability** - TOI and sigma_r;
7. **gestures** - every gesture checked, rendered, and the sequences played
   (``DIR/gestures``);
8. **grasps** - every grasp scenario and its image (``DIR/grasps``); the scenarios the hand
   is designed for (``design_goal``: the can and the phone) also their smallest torques and
   a video (``videos=False`` skips it). The check passes when those pass; the rest of the
   repertoire is reported, held or not. The checks run on the workers from the end of the
   search on, beside stages 4-7 (which run in this process); the stage's time is the wait
   for them after stage 7;
9. **report** - ``DIR/summary.json`` and ``DIR/report/index.html`` (:mod:`mjhand.report`),
   written atomically at the very end: an interrupted run leaves the previous report or
   none, never half of one.
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco

import mjhand
from mjhand.build import build_model_dir, step_check
from mjhand.errors import MjhandError
from mjhand.io import atomic_path
from mjhand.metrics.kapandji_results import KapandjiSettings
from mjhand.model import CAMERAS, build_model
from mjhand.paper import PAPER
from mjhand.progress import Progress, Ticker
from mjhand.search import SearchSpace, default_space, run_search, write_search
from mjhand.search.write import failure_lines
from mjhand.spec import HandSpec, default_spec, spec_text
from mjhand.units import g_from_kg, mm_from_m

DEFAULT_BUDGET = 60
"""Kapandji verifications the search may spend (the fast path, highest TOI first)."""

DEFAULT_PATIENCE = 12
"""Kapandji verifications in a row that may fail, none passing, before the search stops:
the bases are tried best TOI first, so when the best dozen that have a home pose all fail
the space or the hand is what needs changing (the child hand's first test passes)."""

STAGES = (
    "placement",
    "search",
    "thumb_axes",
    "model",
    "kapandji",
    "opposability",
    "gestures",
    "grasps",
    "report",
)


@dataclass
class DesignOptions:
    space: SearchSpace | None = None
    """The thumb-base search space (default: mjhand's, measured on the hand)."""
    budget: int | None = DEFAULT_BUDGET
    patience: int | None = DEFAULT_PATIENCE
    workers: int | None = None
    kapandji: KapandjiSettings = field(default_factory=KapandjiSettings)
    """The Kapandji test's tolerance, overlap and seed, for every stage that runs it."""
    videos: bool = True
    """Render the videos of the grasps the hand is designed for (``design_goal``) and the
    gesture sequences' MP4 and GIF (frames render on the CPU: a grasp's video costs about as
    much as eight of its simulations); without, the images only. ``mjhand grasp --renders``
    writes every scenario's video."""
    axes_candidates: int = 0
    """Thumb-axis sets the ``thumb_axes`` stage scores at the chosen base (0: not run; each
    costs about 8 s of a core: the card's simulation and the 19 gesture checks included)."""
    torque_margins: bool = True
    """Bisect the force limits of each grasp the hand is designed for (``design_goal``: the
    motor requirement) for the smallest torques that hold, most of the grasp stage's time;
    the rest of the repertoire, and everything without, is checked at the stated limits
    (``mjhand grasp --all`` bisects every scenario)."""
    log: Callable[[str], Any] = print
    progress: Callable = Progress
    ticker: Callable = Ticker
    """``ticker(label)``: a context manager that reports a stage without a count."""
    seconds: dict[str, float] = field(default_factory=dict)
    beside: dict[str, list[str]] = field(default_factory=dict)
    """Stage -> the stages it ran beside (its time overlaps theirs)."""
    began: float = 0.0
    """When the run began (:func:`time.perf_counter`)."""


def run_design(
    out_dir: str | Path,
    spec: HandSpec | None = None,
    *,
    length_mm: float | None = None,
    breadth_mm: float | None = None,
    options: DesignOptions | None = None,
) -> dict:
    """Run every stage into ``out_dir``; return the summary (also ``summary.json``).

    Give a ``spec``, or a hand ``length_mm`` and ``breadth_mm`` to place the fingers of, or
    neither for the built-in child hand.
    """
    from mjhand.runner import Runner

    options = options or DesignOptions()
    options.began = time.perf_counter()
    out = Path(out_dir)
    if spec is not None and (length_mm is not None or breadth_mm is not None):
        raise MjhandError("design: give a spec or a length and breadth, not both")
    if (length_mm is None) != (breadth_mm is None):
        raise MjhandError("design: --length and --breadth go together; give both")
    summary: dict[str, Any] = {"mjhand_version": mjhand.__version__, "paper": PAPER, "images": {}}
    stage = _Stages(options)

    with stage("placement"):
        # Both or neither given (checked above).
        if length_mm is not None and breadth_mm is not None:
            from mjhand.placement import place_fingers, placement_table

            placement = place_fingers(length_mm, breadth_mm)
            spec, source = placement.spec, "placed from length/breadth"
            options.log(placement_table(placement))
        else:
            spec, source = spec or default_spec(), "spec"
    summary["spec"] = spec.name

    space = options.space or default_space(spec)
    with Runner(options.workers) as runner:
        return _stages(out, spec, source, space, summary, stage, options, runner)


def _stages(out, spec, source, space, summary, stage, options, runner) -> dict:
    """Stages 2 to 9 on the placed or given ``spec``; the summary, the report written."""
    with stage("search", f"{space.size} bases"):
        spec, chosen = _search_stage(out, spec, space, summary, options, runner)
    with stage("thumb_axes", _axes_detail(options)):
        if options.axes_candidates:
            summary["thumb_axes"] = _thumb_axes(spec, out / "thumb_axes", options, runner)
            summary["images"]["thumb_axes"] = "thumb_axes/front.png"
    # The grasp checks need only the chosen base: they start now on the workers, which
    # the next stages (in this process) leave idle, and are collected in their own stage.
    grasp_tasks = _grasp_tasks(spec, out / "grasps", options)
    grasps_began = time.time()
    pending_grasps = runner.start(_grasp, grasp_tasks)
    summary["placement"] = {
        "fingers": {
            f.name: {"base_mm": list(f.base_mm), "orientation_deg": f.orientation_deg}
            for f in spec.fingers
        },
        "thumb_base": spec.thumb.base.as_dict(),
        "thumb_base_from": chosen,
        "source": source,
    }
    with stage("model", ticks=True):
        hand, model, steps = _model_stage(out, spec, summary)
    with stage("kapandji", ticks=True):
        kapandji = _kapandji_stage(out, model, spec.thumb.base, summary, options)
    with stage("opposability"):
        from mjhand.metrics.opposability import thumb_opposability

        toi = thumb_opposability(hand.geometry)
        summary["toi"] = toi.as_dict()
        options.log(f"  TOI {toi.toi:.4f}, sigma_r {toi.rsd_percent:.1f} %")
    with stage("gestures", ticks=True):
        checks = _gestures_stage(out, hand, summary, options)
    with stage("grasps", ticks=True):
        finished = [task.result() for task in pending_grasps]
        grasps = _grasps_summary([g for g, _ in finished], summary, options)
    # The grasps ran on the workers from the end of the search on: their time is from then
    # to the last one's end, beside the stages this process ran meanwhile.
    if runner.workers > 1:
        last = max((t for _, t in finished), default=grasps_began)
        options.seconds["grasps"] = round(max(last - grasps_began, 0.0), 1)
        options.beside["grasps"] = [
            n for n in ("model", "kapandji", "opposability", "gestures") if n in options.seconds
        ]
    summary["checks"] = {
        "model": steps.passed,
        "kapandji": kapandji.passed,
        "balance": toi.rsd_percent < space.rsd_threshold_percent,
        "gestures": all(c.reachable for c in checks),
        "grasps": all(g.passed for g in grasps if g.design_goal),
    }
    with stage("report"):
        index = _write_report(out, spec, summary, options)
    summary["seconds"] = dict(options.seconds)
    summary["wall_seconds"] = round(time.perf_counter() - options.began, 1)
    summary["report"] = str(index)
    return summary


def _search_stage(out, spec, space, summary, options, runner) -> tuple[HandSpec, str]:
    """The thumb-base search, resumable from its journal: the spec with the chosen base,
    and where that base came from."""
    from mjhand.search.journal import FILE as JOURNAL

    began = time.perf_counter()
    found = run_search(
        spec,
        space,
        settings=options.kapandji,
        budget=options.budget,
        patience=options.patience,
        runner=runner,
        journal=out / "search" / JOURNAL,
        progress=options.progress,
    )
    write_search(found, out / "search")
    search = found.as_dict()
    search["seconds"] = round(time.perf_counter() - began, 1)
    summary["search"] = search
    summary["images"]["search"] = {
        name: f"search/{name}.png" for name in ("toi_xy", "status", "rsd_vs_toi")
    }
    if found.best is not None:
        spec = spec.with_thumb_base(*found.best.base)
        chosen = "the search's best base"
    else:
        chosen = "the spec's base (the search established none)"
    options.log(
        f"  {sum(found.counts()[s] for s in ('pass', 'fail'))} verified, "
        f"best: {'none' if found.best is None else tuple(found.best.base)}; using {chosen}"
    )
    if found.stopped:
        options.log(f"  stopped: {found.stopped}")
    for line in failure_lines(found) if found.best is None else []:
        options.log(line)
    if found.best is not None and not found.complete:
        options.log(f"  to change: {found.advice()[-1]}")
    return spec, chosen


def _model_stage(out, spec, summary):
    """The model folder, its figures, the Menagerie step test and a render per camera:
    the hand, its compiled scene and the step test."""
    hand = build_model(spec)
    _, figures = build_model_dir(spec, out / "model", hand)
    model = hand.compile(scene=True)
    summary["hand"] = {
        "name": figures.name,
        "dofs": figures.dofs,
        "joints": figures.joints,
        "actuators": figures.actuators,
        "mass_g": round(g_from_kg(figures.mass_kg), 1),
        "length_mm": round(figures.length_mm, 1),
        "breadth_mm": round(figures.breadth_mm, 1),
        "flexed_tip_z_mm": {
            name: round(float(mm_from_m(z)), 2) for name, z in hand.geometry.flexed_tops.items()
        },
    }
    steps = step_check(hand, model)
    summary["model_check"] = steps.as_dict()
    summary["images"]["cameras"] = _camera_renders(model, out / "model" / "cameras")
    return hand, model, steps


def _kapandji_stage(out, model, base, summary, options):
    """The 16-target test on the compiled model (built on ``base``) and its renders."""
    from mjhand.metrics.kapandji import render_kapandji, run_kapandji

    kapandji = run_kapandji(
        model,
        settings=options.kapandji,
        thumb_base=base,
    )
    render_kapandji(model, kapandji, out / "kapandji")
    summary["kapandji"] = kapandji.as_dict()
    summary["images"]["kapandji_sheet"] = "kapandji/contact_sheet.png"
    options.log(f"  reached {kapandji.reached}/16, clinical score {kapandji.kapandji_score}")
    return kapandji


def _gestures_stage(out, hand, summary, options) -> list:
    """Every gesture checked and rendered, the sequences played: the checks."""
    from mjhand.gestures import GestureSolver, load_library, write_gesture_renders

    # The scene (floor, light, skybox) as `mjhand gesture` uses: the renders show it.
    solver = GestureSolver(hand.compile(scene=True))
    gestures, sequences = load_library(solver.model)
    checks = []
    with options.progress("  checks", len(gestures)) as bar:
        for g in gestures.values():
            checks.append(solver.check(g))
            bar.advance()
    write_gesture_renders(solver, gestures, sequences if options.videos else {}, out / "gestures")
    summary["gestures"] = [c.as_dict() for c in checks]
    summary["images"]["gesture_gallery"] = "gestures/gallery.png"
    options.log(f"  {sum(c.reachable for c in checks)}/{len(checks)} reachable")
    return checks


def _grasps_summary(grasps: list, summary: dict, options: DesignOptions) -> list:
    """The finished grasp checks into the summary and the log."""
    summary["grasps"] = [g.as_dict() for g in grasps]
    summary["images"]["grasps"] = {
        g.object: f"grasps/{g.object}.png" for g in grasps if g.duration_s > 0
    }
    for line in grasp_lines(grasps):
        options.log(line)
    return grasps


def _write_report(out: Path, spec: HandSpec, summary: dict, options: DesignOptions) -> Path:
    """``spec.toml`` and the report, each written atomically; the report's index."""
    from mjhand.report import write_report

    with atomic_path(out / "spec.toml") as tmp:
        tmp.write_text(spec_text(spec), encoding="utf-8")
    summary["seconds"] = dict(options.seconds)
    summary["beside"] = dict(options.beside)
    summary["wall_seconds"] = round(time.perf_counter() - options.began, 1)
    return write_report(json.loads(json.dumps(summary)), out)


def _axes_detail(options: DesignOptions) -> str:
    if options.axes_candidates:
        return f"{options.axes_candidates} candidates"
    return "not asked: --thumb-axes N runs it"


def _thumb_axes(spec: HandSpec, out_dir: Path, options: DesignOptions, runner) -> dict:
    """The thumb-axis search at ``spec``'s base into ``out_dir``; its front for the summary."""
    from mjhand.search.axes import run_axes
    from mjhand.search.axes_files import write_axes
    from mjhand.search.journal import FILE as JOURNAL

    result = run_axes(
        spec,
        options.axes_candidates,
        settings=options.kapandji,
        runner=runner,
        journal=out_dir / JOURNAL,
        progress=options.progress,
    )
    write_axes(result, out_dir)
    ref = result.reference
    where = ref.get("note") or ("on the front" if ref["on_front"] else "dominated")
    options.log(f"  front: {len(result.front)} of {len(result.scores)}; the spec's axes: {where}")
    return result.as_dict()


def grasp_lines(grasps) -> list[str]:
    """The grasp stage's verdict: the design goals decide the check; the rest of the
    repertoire is reported beside it, held or not, and does not."""
    goals = [g for g in grasps if g.design_goal]
    others = [g for g in grasps if not g.design_goal]

    def verdicts(gs) -> str:
        return ", ".join(f"{g.object} {'held' if g.passed else 'NOT held'}" for g in gs)

    ok = all(g.passed for g in goals)
    lines = [
        f"  design goals (decide the grasps check: {'pass' if ok else 'FAIL'}): "
        f"{verdicts(goals) or 'none'}"
    ]
    if others:
        lines.append(
            f"  the rest of the repertoire (reported, not part of the check): {verdicts(others)}"
        )
    return lines


def _grasp_tasks(spec: HandSpec, out_dir: Path, options: DesignOptions) -> list[tuple]:
    """One task per scenario: a design goal's check bisects its torques (dozens of
    simulations) and renders a video; every check's own run renders its image. The goals
    first: the longest tasks."""
    from mjhand.grasp import load_scenario, scenario_names

    goal = {name: load_scenario(name).design_goal for name in scenario_names()}
    return [
        (
            spec,
            name,
            out_dir,
            options.torque_margins and goal[name],
            options.videos and goal[name],
        )
        for name in sorted(goal, key=lambda name: not goal[name])
    ]


def _grasp(task: tuple[HandSpec, str, Path, bool, bool]):
    from mjhand.grasp import check_grasp

    spec, name, out_dir, torque_margins, videos = task
    # The check's own run renders the image and the video; its end time (wall clock, shared
    # by the processes) gives the stage its true time.
    result = check_grasp(
        spec,
        name,
        torque_margin=torque_margins,
        image=out_dir / f"{name}.png",
        video=out_dir / f"{name}.mp4" if videos else None,
    )
    return result, time.time()


def summary_lines(summary: dict) -> list[str]:
    """The closing summary a person reads on the terminal."""
    base = summary["placement"]["thumb_base"]
    lines = [
        f"thumb base ({base['x_mm']:g}, {base['y_mm']:g}, {base['z_mm']:g}) mm, "
        f"{base['theta_deg']:g} deg: {summary['placement']['thumb_base_from']}"
    ]
    for name, ok in summary["checks"].items():
        lines.append(f"  {name:12s} {'pass' if ok else 'FAIL'}")
    search = summary.get("search") or {}
    for advice in search.get("advice", []) if isinstance(search, dict) else []:
        lines.append(f"  search: {advice}")
    total = summary.get("wall_seconds", sum(summary["seconds"].values()))
    lines.append(f"report: {summary['report']} ({total:.0f} s in all)")
    return lines


def _camera_renders(model: mujoco.MjModel, out_dir: Path) -> dict[str, str]:
    from mjhand.render import Renderer, write_png

    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    paths = {}
    with Renderer(model, 480, 360) as renderer:
        for camera in CAMERAS:
            write_png(renderer.render(data, camera), out_dir / f"{camera}.png")
            paths[camera] = f"model/cameras/{camera}.png"
    return paths


class _Stages:
    """``with stages("name", "detail"):`` prints ``[k/9] name ...`` and times the stage."""

    def __init__(self, options: DesignOptions):
        self.options = options

    def __call__(self, name: str, detail: str = "", ticks: bool = False):
        return _Stage(self.options, name, detail, ticks)


class _Stage:
    def __init__(self, options: DesignOptions, name: str, detail: str, ticks: bool):
        self.options, self.name, self.detail = options, name, detail
        self.ticker = options.ticker(name) if ticks else None

    def __enter__(self):
        number = STAGES.index(self.name) + 1
        extra = f" ({self.detail})" if self.detail else ""
        self.options.log(f"[{number}/{len(STAGES)}] {self.name}{extra}")
        self.began = time.perf_counter()
        if self.ticker is not None:
            self.ticker.__enter__()
        return self

    def __exit__(self, *exc) -> None:
        if self.ticker is not None:
            self.ticker.__exit__(*exc)
        self.options.seconds[self.name] = round(time.perf_counter() - self.began, 1)
