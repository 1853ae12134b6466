"""Off-screen rendering through EGL, written by imageio: stills to PNG, videos to MP4 or GIF.

``MUJOCO_GL`` must be chosen before ``mujoco`` is first imported; ``import mjhand`` does it
(``egl`` unless the user already set a value). On machines without a GPU, EGL renders on the
CPU through Mesa.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator, Sequence
from collections.abc import Set as AbstractSet
from pathlib import Path

import imageio.v3 as iio
import mujoco
import numpy as np

from mjhand.errors import RenderError
from mjhand.io import atomic_path
from mjhand.units import deg_from_rad

_MARKER_RGBA = np.array([0.95, 0.1, 0.1, 1.0], dtype=np.float32)


VIDEO_SHADOW_SIZE = 1024
"""Shadow map of video frames [px] (stills: the model's, 4096)."""
VIDEO_SAMPLES = 0
"""Multisampling of video frames (stills: the model's, 4x). On the CPU (Mesa) a 4096 shadow
map and 4x multisampling make a 480 x 360 frame cost about 0.4 s, against 0.1 s without:
a grasp video of 320 frames took minutes."""
VIDEO_SLICES = (12, 6)
"""Slices and stacks of the capsules, spheres and cylinders in video frames (stills: the
model's, 28 and 16). On the CPU the frame's cost is mostly these primitives' triangles,
drawn twice (the shadow map, then the view), not its pixels: a grasp frame costs 0.13 s at
480 x 360 with 28 x 16 and 0.05 s with 12 x 6 (0.14 s at 320 x 240 with 28 x 16)."""


class Renderer:
    """Renders named cameras of one model; reuse it for many frames (the GL context is kept).

    Args:
        model: the compiled model; its off-screen buffer is enlarged if needed.
        width, height: image size [px].
        video: frames for a video: a smaller shadow map, no multisampling and coarser
            primitives (:data:`VIDEO_SHADOW_SIZE`, :data:`VIDEO_SAMPLES`,
            :data:`VIDEO_SLICES`); the model keeps its own.
    """

    def __init__(
        self, model: mujoco.MjModel, width: int = 640, height: int = 480, video: bool = False
    ):
        if width < 1 or height < 1 or width > 8192 or height > 8192:
            raise RenderError(f"image size {width}x{height}: accepted 1..8192 px per side")
        model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
        model.vis.global_.offheight = max(model.vis.global_.offheight, height)
        self.model = model
        quality = model.vis.quality
        kept = (quality.shadowsize, quality.offsamples, quality.numslices, quality.numstacks)
        if video:
            quality.shadowsize, quality.offsamples = VIDEO_SHADOW_SIZE, VIDEO_SAMPLES
            quality.numslices, quality.numstacks = VIDEO_SLICES
        try:
            # The GL context reads the quality settings once, here.
            self._renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as exc:  # GL back ends fail in many ways; all mean the same here.
            backend = os.environ.get("MUJOCO_GL", "(unset)")
            raise RenderError(
                f"off-screen rendering failed with MUJOCO_GL={backend}: {exc}; "
                "install EGL (Debian: libegl1 libgl1-mesa-dri) or set MUJOCO_GL=osmesa"
            ) from None
        finally:
            quality.shadowsize, quality.offsamples, quality.numslices, quality.numstacks = kept

    def camera_id(self, name: str) -> int:
        camera = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_CAMERA, name)
        if camera < 0:
            names = [self.model.camera(i).name for i in range(self.model.ncam)]
            raise RenderError(f"camera {name!r} does not exist; available: {', '.join(names)}")
        return camera

    def render(
        self,
        data: mujoco.MjData,
        camera: str | mujoco.MjvCamera,
        markers: Sequence[tuple[np.ndarray, float]] = (),
        see_through: AbstractSet[int] = frozenset(),
    ) -> np.ndarray:
        """An RGB image (height, width, 3) of ``data`` seen from ``camera``.

        ``camera`` is a named camera of the model or a free ``MjvCamera``; ``markers`` are
        (world position [m], radius [m]) of red spheres drawn on top, e.g. a target point;
        the geoms of the bodies ``see_through`` (ids) are drawn translucent.
        """
        chosen = self.camera_id(camera) if isinstance(camera, str) else camera
        self._renderer.update_scene(data, camera=chosen)
        scene = self._renderer.scene
        for k in range(scene.ngeom):
            geom = scene.geoms[k]
            if (
                geom.objtype == mujoco.mjtObj.mjOBJ_GEOM
                and self.model.geom_bodyid[geom.objid] in see_through
            ):
                geom.rgba[3] = min(geom.rgba[3], 0.35)
        for pos, radius in markers:
            if scene.ngeom >= scene.maxgeom:
                break
            mujoco.mjv_initGeom(
                scene.geoms[scene.ngeom],
                mujoco.mjtGeom.mjGEOM_SPHERE,
                np.array([radius, 0.0, 0.0]),
                np.asarray(pos, dtype=float),
                np.eye(3).ravel(),
                _MARKER_RGBA,
            )
            scene.ngeom += 1
        return self._renderer.render().copy()

    def close(self) -> None:
        self._renderer.close()

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def render_configuration(
    model: mujoco.MjModel,
    qpos: np.ndarray,
    camera: str,
    width: int = 640,
    height: int = 480,
) -> np.ndarray:
    """Render ``model`` at joint configuration ``qpos`` [rad] from ``camera``."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    with Renderer(model, width, height) as renderer:
        return renderer.render(data, camera)


def look_at(target: np.ndarray, direction: np.ndarray, distance: float) -> mujoco.MjvCamera:
    """A free camera ``distance`` [m] from ``target`` (world), in the unit ``direction``."""
    camera = mujoco.MjvCamera()
    camera.type = mujoco.mjtCamera.mjCAMERA_FREE
    camera.lookat[:] = target
    camera.distance = distance
    forward = -np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    camera.elevation = deg_from_rad(np.arcsin(np.clip(forward[2], -1.0, 1.0)))
    camera.azimuth = deg_from_rad(np.arctan2(forward[1], forward[0]))
    return camera


def contact_sheet(
    images: list[np.ndarray], labels: list[str], columns: int, background: int = 255
) -> np.ndarray:
    """Tile equally sized images in a grid, each with its label written above it."""
    from PIL import Image, ImageDraw

    height, width = images[0].shape[:2]
    band = 22
    rows = -(-len(images) // columns)
    sheet = Image.new("RGB", (columns * width, rows * (height + band)), (background,) * 3)
    draw = ImageDraw.Draw(sheet)
    for k, (image, label) in enumerate(zip(images, labels, strict=True)):
        x, y = (k % columns) * width, (k // columns) * (height + band)
        sheet.paste(Image.fromarray(image), (x, y + band))
        draw.text((x + 6, y + 5), label, fill=(0, 0, 0))
    return np.asarray(sheet)


def write_png(image: np.ndarray, path: str | Path) -> Path:
    """Write ``image`` to ``path`` atomically (a temporary file, then a rename)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        iio.imwrite(tmp, image, extension=".png")
    return path


def write_video(frames: list[np.ndarray], path: str | Path, fps: int) -> Path:
    """Write frames as MP4 (H.264) or GIF, by the file's suffix, atomically."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise RenderError(f"video {path}: accepted: a file name ending in .mp4 or .gif")
    with atomic_path(path) as tmp:
        if suffix == ".mp4":
            iio.imwrite(
                tmp,
                np.stack(frames),
                extension=".mp4",
                fps=fps,
                codec="libx264",
                macro_block_size=8,
            )
        else:
            iio.imwrite(tmp, np.stack(frames), extension=".gif", duration=1000 / fps, loop=0)
    return path


@contextlib.contextmanager
def video_writer(path: str | Path, fps: int) -> Iterator:
    """An MP4 (H.264, yuv420p) written frame by frame (``writer.append_data(frame)``), for
    videos too long to hold in memory; the file appears, whole, when the block ends."""
    import imageio.v2 as imageio

    with atomic_path(Path(path)) as tmp:
        writer = imageio.get_writer(
            tmp,
            format="FFMPEG",
            fps=fps,
            codec="libx264",
            quality=5,
            macro_block_size=8,
            pixelformat="yuv420p",
            ffmpeg_log_level="error",
        )
        try:
            yield writer
        finally:
            writer.close()
