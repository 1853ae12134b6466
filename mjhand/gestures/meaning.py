"""What a gesture means to a person facing the hand, measured from its pose.

A person facing the palm sees the hand projected on the palm plane (the ``palm`` body's x-y
plane: x toward the fingers, y toward the thumb, z the dorsal normal). The *outline* is the
union of the projections of the palm's collision geoms and the four fingers' links, at the
pose. From it (design-method 5a, "A gesture means what a person facing the hand sees"):

- a finger is **extended** when its MCP-to-tip line stays within :data:`EXTENDED_DEG` of its
  straight direction, **curled** when it turns back past :data:`CURLED_DEG` (the tip folded
  toward the wrist);
- the thumb is **out** when its tip, projected on the palm plane, lies outside the outline
  by more than a finger's width (the index proximal link's diameter) and its distal link is
  within :data:`PLANE_DEG` of the palm plane (a person sees it beside the hand, not pointing
  at them);
- **folded** when the thumb's rounded end overlaps the outline: the centre of its end cap
  (the tip, one distal radius back along the distal link), projected, lies inside it (a
  long thumb folded across a narrow palm rests its cap on the ulnar edge);
- **up** (thumbs-up) when its tip lies beyond the hand's radial edge (the outline's largest y)
  and its distal link points within :data:`RADIAL_DEG` of the radial direction y.

Every measure is in the palm frame, from MuJoCo's kinematics at the pose, so it holds for any
hand mjhand builds or describes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from mjhand.names import FINGER_LINKS, FINGERS
from mjhand.units import deg_from_rad, mm_from_m

THUMB_MEANINGS = ("out", "folded", "up")
FINGER_MEANINGS = {"extended": "extended", "flexed": "curled"}
"""A finger state of a gesture file and the meaning a person reads in it (a finger in
``contact`` or at a given angle is not judged)."""

EXTENDED_DEG = 30.0
"""A finger reads extended while its MCP-to-tip line is within this of straight [deg]."""
CURLED_DEG = 120.0
"""A finger reads curled once its MCP-to-tip line has turned this far back [deg]: past
perpendicular to the palm, the tip folded toward the wrist."""
PLANE_DEG = 30.0
"""A thumb out lies beside the hand: its distal link within this of the palm plane [deg]."""
RADIAL_DEG = 50.0
"""A thumbs-up points radially: its distal link within this of the hand's y axis [deg]. A
thumb base turned theta from the fingers lays the extended thumb theta from them, 45 deg on
the paper's base: the thumb is up when it points nearer the radial side than the fingers'
direction, with 5 deg to spare for its counter-flexion."""


@dataclass(frozen=True)
class Shape:
    """A convex outline in the palm plane: the hull of ``points`` (K, 2), grown by ``radius``."""

    name: str
    points: np.ndarray
    radius: float

    @cached_property
    def hull(self) -> np.ndarray:
        return _hull(self.points)

    def distance(self, p: np.ndarray) -> float:
        """From the 2-D point ``p`` to the shape, 0 inside [m]."""
        return max(_to_hull(self.hull, p) - self.radius, 0.0)


class Outline:
    """The union of ``shapes``: the distance to it of a point, at numpy speed."""

    def __init__(self, shapes: list[Shape]):
        hulls = [s.hull for s in shapes]
        count = max(len(h) for h in hulls)
        a = np.array([np.vstack([h, np.repeat(h[-1:], count - len(h), 0)]) for h in hulls])
        b = np.array(
            [np.vstack([np.roll(h, -1, 0), np.repeat(h[-1:], count - len(h), 0)]) for h in hulls]
        )
        self.a, self.d = a, b - a  # (S, E, 2) edge starts and vectors, padded by repetition
        self.polygon = np.array([len(h) > 2 for h in hulls])
        self.radius = np.array([s.radius for s in shapes])
        self.radial_edge = max(float(s.points[:, 1].max()) + s.radius for s in shapes)
        """The hand's radial edge: the outline's largest y [m]."""

    def distance(self, p: np.ndarray) -> float:
        """From the 2-D point ``p`` to the outline, 0 inside [m]."""
        rel = p - self.a
        dd = np.maximum((self.d * self.d).sum(-1), 1e-30)
        t = np.clip((rel * self.d).sum(-1) / dd, 0.0, 1.0)
        edge = np.linalg.norm(rel - t[..., None] * self.d, axis=-1).min(axis=1)
        cross = self.d[..., 0] * rel[..., 1] - self.d[..., 1] * rel[..., 0]
        inside = self.polygon & (cross >= 0.0).all(axis=1)
        return float(np.maximum(np.where(inside, 0.0, edge) - self.radius, 0.0).min())


class MeaningProbe:
    """Measures what a pose of one compiled hand means (the module's docstring)."""

    def __init__(self, model: mujoco.MjModel, palm_geoms: list[int]):
        self.model = model
        self.palm = model.body("palm").id
        self.palm_geoms = palm_geoms
        finger_bodies = {model.body(f"{f}_{link}").id for f in FINGERS for link in FINGER_LINKS}
        self.finger_geoms = [
            g
            for g in range(model.ngeom)
            if model.geom_bodyid[g] in finger_bodies and model.geom_contype[g]
        ]
        proximal = model.body("index_proximal").id
        widths = [
            2 * model.geom_size[g, 0] for g in self.finger_geoms if model.geom_bodyid[g] == proximal
        ]
        self.finger_width = float(max(widths))
        """A finger's width [m]: the index proximal link's diameter."""
        self.ip = model.joint("thumb_ip").id
        distal = model.body("thumb_distal").id
        caps = [
            float(model.geom_size[g, 0])
            for g in range(model.ngeom)
            if model.geom_bodyid[g] == distal
            and model.geom_contype[g]
            and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
        ]
        self.distal_radius = max(caps, default=0.0)
        """The thumb's distal capsule radius [m] (0 for a thumb without one)."""
        zero = mujoco.MjData(model)
        mujoco.mj_kinematics(model, zero)
        rot, origin = zero.xmat[self.palm].reshape(3, 3), zero.xpos[self.palm]
        self.palm_shapes = [
            self._shape(zero, g, lambda p, rot=rot, origin=origin: (p - origin) @ rot)
            for g in palm_geoms
        ]
        """The palm's outline in its own frame: it moves with the palm (no joint between)."""
        self.straight = {
            f: (zero.site(f"{f}_tip").xpos - zero.xanchor[model.joint(f"{f}_mcp").id]) @ rot
            for f in FINGERS
        }
        """Per finger, its MCP-to-tip direction with every joint at 0, in the palm frame."""
        self.finger_qpos = np.array(
            [
                model.jnt_qposadr[j]
                for j in range(model.njnt)
                if model.body(model.jnt_bodyid[j]).id in finger_bodies
            ],
            dtype=int,
        )
        self._outline: tuple[bytes, Outline] | None = None

    def measure(self, data: mujoco.MjData) -> dict:
        """The measures of the pose in ``data`` (after ``mj_kinematics``), lengths in [mm],
        angles in [deg]."""
        m = self.model
        rot, origin = data.xmat[self.palm].reshape(3, 3), data.xpos[self.palm]

        def local(p: np.ndarray) -> np.ndarray:
            return (p - origin) @ rot

        outline = self._outline_at(data, local)
        tip = local(data.site("thumb_tip").xpos)
        ip = local(data.xanchor[self.ip])
        distal = (tip - ip) / np.linalg.norm(tip - ip)
        outside = outline.distance(tip[:2])
        cap = tip - distal * self.distal_radius
        edge = outline.radial_edge
        fingers = {
            f: round(_angle(local(data.site(f"{f}_tip").xpos) - mcp, self.straight[f]), 1)
            for f in FINGERS
            for mcp in (local(data.xanchor[m.joint(f"{f}_mcp").id]),)
        }
        return {
            "thumb_outside_mm": round(mm_from_m(outside), 2),
            "thumb_cap_outside_mm": round(mm_from_m(outline.distance(cap[:2])), 2),
            "thumb_distal_to_plane_deg": round(deg_from_rad(math.asin(abs(distal[2]))), 1),
            "thumb_beyond_radial_edge_mm": round(mm_from_m(tip[1] - edge), 2),
            "thumb_distal_from_radial_deg": round(_angle(distal, np.array([0.0, 1.0, 0.0])), 1),
            "finger_width_mm": round(mm_from_m(self.finger_width), 2),
            "finger_bend_deg": fingers,
        }

    def _outline_at(self, data: mujoco.MjData, local) -> Outline:
        """The outline of the palm and the fingers at ``data``'s finger pose (kept while the
        fingers stay put: a search over the thumb measures many poses on one outline)."""
        key = data.qpos[self.finger_qpos].tobytes()
        if self._outline is None or self._outline[0] != key:
            fingers = [self._shape(data, g, local) for g in self.finger_geoms]
            self._outline = (key, Outline([*self.palm_shapes, *fingers]))
        return self._outline[1]

    def _shape(self, data: mujoco.MjData, g: int, local) -> Shape:
        m = self.model
        kind, size = m.geom_type[g], m.geom_size[g]
        pos, rot = data.geom_xpos[g], data.geom_xmat[g].reshape(3, 3)
        name = m.geom(g).name
        if kind == mujoco.mjtGeom.mjGEOM_CAPSULE or kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
            ends = np.array([pos - rot[:, 2] * size[1], pos + rot[:, 2] * size[1]])
            return Shape(name, np.array([local(e)[:2] for e in ends]), float(size[0]))
        if kind == mujoco.mjtGeom.mjGEOM_SPHERE:
            return Shape(name, local(pos)[None, :2], float(size[0]))
        if kind == mujoco.mjtGeom.mjGEOM_MESH:
            adr, n = m.mesh_vertadr[m.geom_dataid[g]], m.mesh_vertnum[m.geom_dataid[g]]
            corners = m.mesh_vert[adr : adr + n] @ rot.T + pos
        else:  # a box, or the bounding box of an ellipsoid
            signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
            corners = (signs * size) @ rot.T + pos
        return Shape(name, np.array([local(c)[:2] for c in corners]), 0.0)


def thumb_verdict(meaning: str, measures: dict) -> str | None:
    """Why the measured thumb does not mean ``meaning``, or None when it does."""
    width = measures["finger_width_mm"]
    outside = measures["thumb_outside_mm"]
    if meaning == "out":
        if outside <= width:
            return (
                f"thumb out: its tip is {outside:.1f} mm outside the outline of the palm and "
                f"fingers (needs > {width:g}, a finger's width)"
            )
        plane = measures["thumb_distal_to_plane_deg"]
        if plane > PLANE_DEG:
            return (
                f"thumb out: its distal link is {plane:.0f} deg from the palm plane (needs <= "
                f"{PLANE_DEG:g}: a person facing the palm sees it point at them)"
            )
    elif meaning == "folded":
        cap = measures["thumb_cap_outside_mm"]
        if cap > 0.0:
            return (
                f"thumb folded: the centre of its end cap is {cap:.1f} mm outside the outline "
                "of the palm and fingers (needs inside)"
            )
    elif meaning == "up":
        beyond = measures["thumb_beyond_radial_edge_mm"]
        if beyond <= 0.0:
            return f"thumb up: its tip is {-beyond:.1f} mm short of the hand's radial edge"
        radial = measures["thumb_distal_from_radial_deg"]
        if radial > RADIAL_DEG:
            return (
                f"thumb up: its distal link points {radial:.0f} deg from the radial "
                f"direction (needs <= {RADIAL_DEG:g})"
            )
    return None


def finger_verdict(finger: str, meaning: str, bend_deg: float) -> str | None:
    """Why ``finger`` bent ``bend_deg`` does not read as ``meaning``, or None."""
    if meaning == "extended" and bend_deg > EXTENDED_DEG:
        return f"{finger} extended: bent {bend_deg:.0f} deg (needs <= {EXTENDED_DEG:g})"
    if meaning == "curled" and bend_deg < CURLED_DEG:
        return f"{finger} curled: bent {bend_deg:.0f} deg (needs >= {CURLED_DEG:g})"
    return None


def _angle(a: np.ndarray, b: np.ndarray) -> float:
    c = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
    return deg_from_rad(math.acos(max(-1.0, min(1.0, c))))


def _hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D ``points``, counter-clockwise (Andrew's monotone chain); one or
    two points for a degenerate set."""
    pts = sorted({(round(float(x), 12), round(float(y), 12)) for x, y in points})
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _to_hull(hull: np.ndarray, p: np.ndarray) -> float:
    """Distance from ``p`` to the convex polygon ``hull`` (0 inside) [m]."""
    if len(hull) == 1:
        return float(np.linalg.norm(p - hull[0]))
    a, b = hull, np.roll(hull, -1, axis=0)
    if len(hull) > 2:
        d = b - a
        inside = (d[:, 0] * (p[1] - a[:, 1]) - d[:, 1] * (p[0] - a[:, 0]) >= 0.0).all()
        if inside:
            return 0.0
    d = b - a
    t = np.clip(((p - a) * d).sum(axis=1) / np.maximum((d * d).sum(axis=1), 1e-30), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t[:, None] * d), axis=1).min())
