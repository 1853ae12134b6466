"""The gesture renders: each gesture's still, the gallery, and each sequence's videos."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

from mjhand.gestures.library import GESTURE_CAMERA, Gesture, Sequence, counting_order
from mjhand.gestures.playback import play_sequence
from mjhand.gestures.solver import GestureSolver
from mjhand.render import contact_sheet, render_configuration, write_png, write_video


def render_gesture(
    model: mujoco.MjModel,
    q: np.ndarray,
    camera: str = GESTURE_CAMERA,
    size: tuple[int, int] = (480, 360),
) -> np.ndarray:
    """The gesture at pose ``q`` seen by a person facing the robot."""
    return render_configuration(model, q, camera, *size)


def write_gesture_renders(
    solver: GestureSolver,
    gestures: dict[str, Gesture],
    sequences: dict[str, Sequence],
    out_dir: Path,
) -> list[Path]:
    """Every gesture's PNG, a gallery, and each sequence as MP4 and GIF, into ``out_dir``."""
    out_dir = Path(out_dir)
    poses = {name: solver.pose(g) for name, g in gestures.items()}
    paths, images = [], []
    for name in gestures:
        image = render_gesture(solver.model, poses[name], gestures[name].camera)
        images.append(image)
        paths.append(write_png(image, out_dir / f"{name}.png"))
    order = counting_order(gestures)
    small = {name: img[::2, ::2] for name, img in zip(gestures, images, strict=True)}
    labels = [gestures[n].label or n for n in order]
    sheet = contact_sheet([small[n] for n in order], labels, columns=5)
    paths.append(write_png(sheet, out_dir / "gallery.png"))
    for name, sequence in sequences.items():
        frames, _ = play_sequence(solver, sequence, poses, render=True, size=(320, 240))
        paths.append(write_video(frames, out_dir / f"{name}.mp4", sequence.fps))
        paths.append(write_video(frames[::2], out_dir / f"{name}.gif", sequence.fps // 2))
    return paths
