"""The library entry points of the grasp checks: a scenario, or several, on a hand.

:func:`check_grasp` runs one scenario by name: its scene, one run of the protocol (with the
image and the video asked for), then, unless told not to, the torque margin
(:mod:`mjhand.grasp.margins`). :func:`run_grasps` checks several on the hand of a spec.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from mjhand.grasp.described import build_described_scene, position_actuators
from mjhand.grasp.errors import GraspError, PinchError
from mjhand.grasp.margins import min_common_scale, min_torques
from mjhand.grasp.power import WRAP_PLACES, solved_names
from mjhand.grasp.protocol import simulate
from mjhand.grasp.result import GraspResult, write_result
from mjhand.grasp.scenario import CHAINS, Scenario, load_scenario, scenario_names
from mjhand.grasp.scene import Scene, build_scene
from mjhand.hand import PreparedHand
from mjhand.model import HandModel, build_model
from mjhand.names import ACTUATOR_NAMES
from mjhand.spec import HandSpec
from mjhand.units import mm_from_m


def _check_inputs(
    scenarios: Sequence[str | Path | Scenario], force_scale: float, friction: float | None
) -> list[Scenario]:
    """The scenarios, each read (a name or a file, :func:`~mjhand.grasp.scenario.load_scenario`)
    before any is run; a bad one, a bad force scale or friction is a :class:`GraspError`."""
    loaded = [s if isinstance(s, Scenario) else load_scenario(s) for s in scenarios]
    if isinstance(force_scale, bool) or not isinstance(force_scale, int | float):
        raise GraspError(f"force scale {force_scale!r}: accepted: a finite number > 0")
    if not (math.isfinite(force_scale) and force_scale > 0):
        raise GraspError(f"force scale {force_scale!r}: accepted: a finite number > 0")
    if friction is not None and (
        isinstance(friction, bool)
        or not isinstance(friction, int | float)
        or not (math.isfinite(friction) and 0 < friction <= 10)
    ):
        raise GraspError(f"friction {friction!r}: accepted: a finite number > 0 and <= 10")
    return loaded


def check_grasp(
    spec: HandSpec | HandModel | PreparedHand,
    scenario: str | Path | Scenario,
    force_scale: float = 1.0,
    friction: float | None = None,
    video: Path | None = None,
    torque_margin: bool = True,
    with_object: bool = True,
    image: Path | None = None,
) -> GraspResult:
    """Run one scenario (a shipped name, a scenario file or a :class:`Scenario`); see
    :func:`run_grasps`. ``with_object=False`` is a negative control.
    A described hand (:class:`~mjhand.hand.PreparedHand`) runs through its own position
    actuators (:mod:`mjhand.grasp.described`), without the torque bisections; one without
    them is a :class:`GraspError`.
    ``image``: also write the still of :func:`~mjhand.grasp.renders.held_image` there (PNG),
    from the same run."""
    (scenario,) = _check_inputs([scenario], force_scale, friction)
    described = isinstance(spec, PreparedHand)
    if isinstance(spec, PreparedHand):
        position_actuators(spec)  # a hand without them: one line, before any scenario
    hand = spec if isinstance(spec, HandModel | PreparedHand) else build_model(spec)
    # A wrap may sit at several places in the hand (power.WRAP_PLACES), tried in turn: the
    # first with a pose runs with its pictures; after it, each is simulated alone and the
    # first the hand holds (or the last) runs again with them. A hand that holds at the first
    # place (the child hand) runs once.
    places = WRAP_PLACES if scenario.power == "wrap" and with_object else (None,)
    scene = result = error = None
    for k, place in enumerate(places):
        trial = scenario if place is None else replace(scenario, wrap_place=place)
        try:
            if isinstance(hand, PreparedHand):
                candidate = build_described_scene(hand, trial, friction, with_object)
            else:
                candidate = build_scene(hand, trial, friction, with_object)
        except PinchError as exc:
            error = exc
            continue
        last = k == len(places) - 1
        if result is not None and not last and not simulate(candidate, force_scale).passed:
            continue
        scene, result = candidate, _run(candidate, force_scale, image, video)
        if result.passed:
            break
    if scene is None or result is None:
        # No place gave a scene: each raised the PinchError kept last.
        assert error is not None
        return _without_pose(scenario, error)
    fields: dict[str, Any] = {
        "design_goal": scenario.design_goal,
        "pinch": None if scene.pinch is None else scene.pinch.as_dict(),
        "placement": _placement(scene, scenario.power),
    }
    # The torque bisections know mjhand's seven actuators only: not run on a described hand.
    if torque_margin and with_object and not described:
        fields.update(_torque_margin(scene, result, force_scale))
    return replace(result, **fields)


def _run(scene: Scene, force_scale: float, image: Path | None, video: Path | None) -> GraspResult:
    """The check's run on ``scene``, with its quality; through the renderers only when a
    picture is asked for (:func:`~mjhand.grasp.renders.run_rendered`, the same run)."""
    if image is None and video is None:
        return simulate(scene, force_scale, with_quality=True)
    from mjhand.grasp.renders import run_rendered

    return run_rendered(scene, force_scale, image, video)


def _placement(scene: Scene, power: str | None) -> dict | None:
    """Where the power grasp ``power`` (the scenario's; ``None``: not one) was solved on this
    hand (:attr:`GraspResult.placement`)."""
    if power is None:
        return None
    solved = scene.scenario
    placement: dict[str, Any] = {
        "object_pos_mm": [round(v, 2) for v in mm_from_m(solved.p_hand_object)]
    }
    if power == "wrap":
        offset, gap = solved.wrap_place or WRAP_PLACES[0]
        placement.update(wrap_offset_radii=offset, wrap_gap_radii=gap)
    return placement


def _torque_margin(scene: Scene, result: GraspResult, force_scale: float) -> dict:
    """The torque bisections' fields of the result (:mod:`mjhand.grasp.margins`): none but
    ``bisection_simulations`` when the grasp fails at full force."""
    # The full-force run is the bisection's upper end and gives its static estimate: the
    # check's own run when it was at full force.
    full = result if force_scale == 1.0 else simulate(scene, 1.0)
    if not full.passed:
        return {"bisection_simulations": {"min_force_scale": 0}}
    scale, estimate, common_runs, common = min_common_scale(scene, full)
    torques, runs = min_torques(scene, scale, full, common)
    return {
        "min_force_scale": round(scale, 4),
        "static_force_scale": round(estimate, 4),
        "min_torque_nm": {a: float(t) for a, t in zip(ACTUATOR_NAMES, torques, strict=True)},
        "bisection_simulations": {
            "min_force_scale": common_runs,
            **dict(zip(ACTUATOR_NAMES, runs, strict=True)),
        },
    }


def _without_pose(scenario: Scenario, exc: PinchError) -> GraspResult:
    """The result of a scenario that has no grasp pose on this hand: failed, not simulated
    (``duration_s`` 0)."""
    return GraspResult(
        object=scenario.name,
        design_goal=scenario.design_goal,
        passed=False,
        max_slip_mm=0.0,
        max_slip_deg=0.0,
        final_slip_mm=0.0,
        contacts=0,
        normal_force_n=0.0,
        per_chain_force_n=dict.fromkeys(CHAINS, 0.0),
        per_chain_contacts=dict.fromkeys(CHAINS, 0),
        warnings={},
        failure=f"no grasp pose on this hand: {exc}",
    )


def run_grasps(
    spec: HandSpec | PreparedHand,
    names: Sequence[str | Path | Scenario] | None = None,
    force_scale: float = 1.0,
    friction: float | None = None,
    video: Path | None = None,
    torque_margin: bool = True,
    out_dir: Path | None = None,
    images: Path | None = None,
) -> list[GraspResult]:
    """Check the grasp scenarios ``names`` (all by default) on the hand ``spec``.

    Args:
        spec: the hand; a described one (:class:`~mjhand.hand.PreparedHand`) runs through its
            own actuators, without the torque bisections (by default the power grasps,
            :func:`~mjhand.grasp.power.solved_names`).
        names: shipped scenario names (``can``, ``phone``) or scenario files (TOML, named by
            their stem), each at most once; ``None`` or empty for all. Every one is read
            before the first runs.
        force_scale: multiplies every actuator's force limit (the spec's
            ``actuators.force_limit_nm``).
        friction: if given, the sliding friction of every hand and object geom.
        video: an MP4 of the check; with several scenarios, ``<stem>_<name>.mp4`` beside it.
        torque_margin: also find the smallest force scale that passes (a bisection from a
            static estimate, a few more checks) and the per-actuator torques it means [N m],
            to :data:`~mjhand.grasp.result.FORCE_SCALE_RESOLUTION` of the force limits.
        out_dir: write each scenario's result there as soon as it is checked,
            ``<name>.json`` (:meth:`GraspResult.as_dict`), and its still, ``<name>.png``
            (the object held, from the same run), each atomically.
        images: the stills' folder instead of ``out_dir`` (or without it).

    Raises:
        GraspError: unknown scenario, a bad scenario file, one given twice, force scale not
            finite and > 0, friction not > 0.
    """
    described = isinstance(spec, PreparedHand)
    if not names:
        names = solved_names() if described else scenario_names()
    scenarios = _check_inputs(names, force_scale, friction)
    seen = [s.name for s in scenarios]
    for name in seen:
        if seen.count(name) > 1:
            raise GraspError(f"grasp scenario {name!r}: given twice; accepted: each once")
    hand = spec if isinstance(spec, PreparedHand) else build_model(spec)
    images = out_dir if images is None else images
    results = []
    for scenario in scenarios:
        name = scenario.name
        path = None
        if video is not None:
            video = Path(video)
            path = video if len(scenarios) == 1 else video.with_name(f"{video.stem}_{name}.mp4")
        image = None if images is None else Path(images) / f"{name}.png"
        result = check_grasp(
            hand, scenario, force_scale, friction, path, torque_margin, image=image
        )
        if out_dir is not None:
            write_result(result, Path(out_dir) / f"{name}.json")
        results.append(result)
    return results
