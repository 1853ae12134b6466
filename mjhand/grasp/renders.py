"""Images and videos of a grasp check: the object held, and the check seen from the side.

:func:`held_image` is the object held at the end of the hold (the ``closeup`` camera on the
wrist); :func:`write_grasp_renders` writes it (PNG) and the check's video (MP4, the
``overview`` camera) per scenario; :func:`run_rendered` is the one run both come from.
"""

from __future__ import annotations

import contextlib
import copy
from collections.abc import Sequence
from pathlib import Path

import mujoco
import numpy as np

from mjhand.grasp.errors import GraspError, PinchError
from mjhand.grasp.protocol import VIDEO_FPS, simulate
from mjhand.grasp.result import GraspResult
from mjhand.grasp.scenario import load_scenario, scenario_names
from mjhand.grasp.scene import Scene, build_scene
from mjhand.model import build_model
from mjhand.spec import HandSpec

VIDEO_SIZE = (480, 360)
"""A grasp video's width and height [px] (the ``overview`` camera)."""
IMAGE_SIZE = (640, 480)
"""The held image's width and height [px] (the ``closeup`` camera)."""


def run_rendered(
    scene: Scene, force_scale: float, image: Path | None, video: Path | None
) -> GraspResult:
    """One run of the check, with its quality, writing the ``image`` (PNG) and the ``video``
    (MP4) asked for, both from that run."""
    from mjhand.render import write_png

    if video is not None and Path(video).suffix.lower() != ".mp4":
        raise GraspError(f"video {video}: accepted: a file name ending in .mp4")
    result, still = _rendered(scene, force_scale, "closeup" if image else None, IMAGE_SIZE, video)
    if image is not None:
        assert still is not None  # rendered from the closeup camera, asked for with image
        write_png(still, Path(image))
    return result


def _rendered(
    scene: Scene,
    force_scale: float,
    camera: str | None,
    size: tuple[int, int],
    video: Path | None,
) -> tuple[GraspResult, np.ndarray | None]:
    """Simulate the check once (with its quality); render from ``camera`` (if any) the object
    held at the end of the hold, or the last moment seen before a failure that comes first
    (5 a second, or the video's frames), and write the ``video`` (if any): ``overview``,
    :data:`VIDEO_SIZE`, :data:`VIDEO_FPS`. Returns the result and the still."""
    from mjhand.render import Renderer, video_writer

    held: list[np.ndarray] = []
    latest: list[mujoco.MjData] = []
    with contextlib.ExitStack() as stack:
        closeup = None if camera is None else stack.enter_context(Renderer(scene.model, *size))
        writer = None
        if video is not None:
            overview = stack.enter_context(Renderer(scene.model, *VIDEO_SIZE, video=True))
            writer = stack.enter_context(video_writer(video, VIDEO_FPS))

        def frame(data: mujoco.MjData, phase: str) -> None:
            if writer is not None:
                writer.append_data(overview.render(data, "overview"))
            if closeup is not None and not held:
                latest[:] = [copy.copy(data)]  # rendered only if the check fails

        def hold(data: mujoco.MjData) -> None:
            if closeup is not None:
                held.append(closeup.render(data, camera))

        result = simulate(
            scene,
            force_scale,
            on_frame=frame if writer is not None or closeup is not None else None,
            fps=VIDEO_FPS if writer is not None else 5.0,
            with_quality=True,
            on_hold=hold,
        )
        if closeup is None:
            return result, None
        if held:
            return result, held[0]
        if not latest:
            raise GraspError(f"grasp {scene.scenario.name}: the check failed at once")
        return result, closeup.render(latest[0], camera)


def held_image(scene: Scene, camera: str = "closeup", size=IMAGE_SIZE) -> np.ndarray:
    """The object held at the end of the hold phase, seen from ``camera``; when the check
    fails before then (the object slipped), the last moment seen before it failed."""
    still = _rendered(scene, 1.0, camera, size, None)[1]
    assert still is not None  # a camera is given, so there is a still
    return still


def write_grasp_renders(
    spec: HandSpec,
    out_dir: Path,
    names: Sequence[str | Path] | None = None,
    videos: bool = True,
) -> list[Path]:
    """Write ``<name>.png`` (held, end of the hold) and ``<name>.mp4`` (unless not
    ``videos``) per scenario: all, or ``names`` (shipped names or scenario files, every one
    read before the first is drawn); a scenario with no grasp pose on this hand (a pinch it
    cannot make) has none."""

    out_dir = Path(out_dir)
    scenarios = [load_scenario(name) for name in names or scenario_names()]
    hand = build_model(spec)
    written = []
    for scenario in scenarios:
        name = scenario.name
        try:
            scene = build_scene(hand, scenario)
        except PinchError:
            continue  # no grasp pose on this hand: nothing to show
        video = out_dir / f"{name}.mp4" if videos else None
        run_rendered(scene, 1.0, out_dir / f"{name}.png", video)
        written += [out_dir / f"{name}.png", *([video] if video else [])]
    return written
