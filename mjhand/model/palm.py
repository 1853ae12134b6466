"""The palm's shape: convex prisms per finger metacarpal, with a first web space.

The palm is the hand's frame between the wrist (x = 0) and the finger bases. Each finger's
metacarpal column is a box from the wrist to one proximal radius behind its MCP (so the MCP
target on the palmar surface stays exposed), spanning in y to halfway to its neighbours and
in z from the palmar face to the dorsal face.

**The first web space** (:func:`web_space`). The paper's zero pose lays the thumb flat beside
the palm, turned theta from the fingers (design-method 5a, "Extension"); the palm leaves
room for it, and for the thumb to swing there:

- the **notch**: every point within ``w = r + clearance`` of the extended thumb's proximal
  and distal links (r their largest radius), or beyond them, is cut away. In the palm plane
  that is a quadrant in the thumb's own frame, u along the extended thumb and v across it
  toward the radial side: ``u >= u_MCP - w`` and ``v >= -w``; through the whole thickness
  of the palm, since the extended thumb lies inside its z slab;
- the **relief**: where the thumb's links pass as the thumb swings into the notch about its
  CMC flexion alone (its oblique axis carries them across the neighbouring columns), a
  larger quadrant about the same axes in which the palmar face rises above their path.

What is left of each column is convex prisms (a polygon in the palm plane between two
faces): outside the relief, full thickness (named for the column, and ``_thenar`` for the
part behind the thumb's MCP); between the relief and the notch, the raised pieces
(``_web0``, ``_web1``). A column the web space misses stays one box. The metacarpal is the
thumb's root link, hinged inside the palm like the human thenar eminence; its contacts with
the palm are excluded, so it does not shape the cut.

One shape, used everywhere the palm counts: the MJCF's collision and visual geoms (a box
where a piece is still a rectangle, else a convex mesh), the mass and inertia (MuJoCo's,
from the same volume), the palm sites, the camera framing, the model card and the numpy
distances of :mod:`mjhand.grasp.pinch.clearance` (:func:`point_distances`,
:func:`segment_distances`). Lengths in [m].
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from mjhand.spec import HandSpec

if TYPE_CHECKING:
    from mjhand.model.geometry import Chain
from mjhand.units import m_from_mm, rad_from_deg

_MIN_AREA = 1e-6
"""A piece smaller than this in the palm plane (1 mm^2) is dropped [m^2]."""


@dataclass(frozen=True)
class PalmPiece:
    """A right convex prism: a convex polygon in the palm plane between two z faces."""

    name: str
    finger: str
    """The finger whose metacarpal column it is part of."""
    outline: np.ndarray
    """(K, 2) vertices in the palm frame's x-y plane, counter-clockwise [m]."""
    bottom: float
    """z of the palmar face [m]."""
    top: float
    """z of the dorsal face [m]."""

    @cached_property
    def is_box(self) -> bool:
        """Still an axis-aligned rectangle (the web space did not cut it)."""
        if len(self.outline) != 4:
            return False
        lo, hi = self.outline.min(axis=0), self.outline.max(axis=0)
        corners = np.isclose(self.outline, lo, atol=1e-12) | np.isclose(
            self.outline, hi, atol=1e-12
        )
        return bool(corners.all())

    @property
    def lo(self) -> np.ndarray:
        return np.array([*self.outline.min(axis=0), self.bottom])

    @property
    def hi(self) -> np.ndarray:
        return np.array([*self.outline.max(axis=0), self.top])

    @property
    def center(self) -> np.ndarray:
        """The centre of its bounding box [m] (a box geom's position)."""
        return (self.lo + self.hi) / 2.0

    @property
    def half(self) -> np.ndarray:
        """Half sizes of its bounding box [m] (a box geom's size)."""
        return (self.hi - self.lo) / 2.0

    @cached_property
    def vertices(self) -> np.ndarray:
        """(2K, 3) the prism's corners [m]: the outline at the bottom, then at the top."""
        k = len(self.outline)
        low = np.column_stack([self.outline, np.full(k, self.bottom)])
        high = np.column_stack([self.outline, np.full(k, self.top)])
        return np.vstack([low, high])

    @property
    def area(self) -> float:
        """Its area in the palm plane [m^2]."""
        return _area(self.outline)

    @property
    def volume(self) -> float:
        """[m^3]"""
        return self.area * (self.top - self.bottom)


@dataclass(frozen=True)
class Quadrant:
    """``u >= -behind`` and ``v >= -ulnar`` about ``origin``, in the palm plane."""

    origin: np.ndarray
    """(2,) the extended thumb's MCP in the palm plane [m]."""
    u: np.ndarray
    """(2,) unit, along the extended thumb."""
    behind: float
    """How far behind the MCP it starts, along -u [m]."""
    ulnar: float
    """How far to the fingers' side of the extended thumb's axis it reaches, along -v [m]."""

    @property
    def v(self) -> np.ndarray:
        """(2,) unit, across the thumb toward its radial side (u turned +90 deg)."""
        return np.array([-self.u[1], self.u[0]])

    def contains(self, points: np.ndarray) -> np.ndarray:
        """(N,) whether the palm-plane points (N, 2) lie in the quadrant."""
        d = np.atleast_2d(points) - self.origin
        return (d @ self.u >= -self.behind) & (d @ self.v >= -self.ulnar)

    def halfplanes(self) -> tuple[tuple[np.ndarray, float], tuple[np.ndarray, float]]:
        """Its two faces as ``(normal, offset)``, ``normal . p <= offset`` outside it:
        the fingers' side (``v <= -ulnar``), then behind (``u <= -behind``)."""
        return (
            (self.v, float(self.v @ self.origin - self.ulnar)),
            (self.u, float(self.u @ self.origin - self.behind)),
        )


@dataclass(frozen=True)
class WebSpace:
    """The first web space: a notch through the palm where the extended thumb lies, and a
    shallower relief of the palmar face around it where the thumb swings into it."""

    notch: Quadrant
    relief: Quadrant
    """Contains the notch; between the two the palmar face rises to ``relief_bottom``."""
    relief_bottom: float
    """z of the relieved palmar face [m]."""


SWEEP_STEPS = 91
"""CMC flexion samples of the swing into extension (1 deg apart over 0..90 deg)."""
AXIS_POINTS = 32
"""Points along each link's capsule axis that stand for its spheres."""


def web_space(
    spec: HandSpec, thumb: Chain, columns: list[np.ndarray], bottom: float, top: float
) -> WebSpace:
    """The first web space of ``spec``: room for its thumb to lie extended beside the palm
    and to swing there, about its CMC flexion alone, from in front of the palm.

    The notch: the extended thumb's proximal and distal links (the paper's 0 deg pose) with
    their radius plus ``palm.web_clearance_mm`` (``w``). The relief: the same links, taken as
    spheres along their axes, followed while CMC flexion runs over its range (the other
    joints at 0); wherever a sphere reaches the palm outside the notch, the palmar face
    there rises above it. Only spheres over a metacarpal column count.
    """
    from mjhand.model.kinematics import link_frames  # kinematics imports the geometry

    theta = rad_from_deg(spec.thumb.theta_z_deg)
    u = np.array([np.cos(theta), np.sin(theta)])
    v = np.array([-u[1], u[0]])
    names = [j.name for j in thumb.joints]
    lo, hi = thumb.joints[names.index("thumb_cmc_flex")].range
    q = np.zeros((SWEEP_STEPS, len(names)))
    q[:, names.index("thumb_cmc_flex")] = np.linspace(lo, hi, SWEEP_STEPS)
    frames = link_frames(thumb, q)
    origin = frames[1][1][0, :2]  # the proximal link's origin, the MCP, at the zero pose
    clearance = m_from_mm(spec.palm.web_clearance_mm)
    w_notch = max(link.radius for link in thumb.links[1:]) + clearance
    notch = Quadrant(origin, u, w_notch, w_notch)
    behind = ulnar = w_notch
    relief_bottom = bottom
    for link, (rot, pos) in zip(thumb.links[1:], frames[1:], strict=True):
        w = link.radius + clearance
        along = np.linspace(0.0, link.capsule_end, AXIS_POINTS)
        points = (pos[:, None, :] + rot[:, None, :, 0] * along[None, :, None]).reshape(-1, 3)
        d = points[:, :2] - origin
        du, dv = d @ u + notch.behind, d @ v + notch.ulnar  # > 0: inside the notch
        # In-plane distance from each sphere's centre to the palm left outside the notch.
        rho = np.where((du > 0) & (dv > 0), np.minimum(du, dv), 0.0)
        reach = points[:, 2] + np.sqrt(np.maximum(w**2 - rho**2, 0.0))  # its highest z there
        over = np.min([_to_polygon(c, points[:, :2]) for c in columns], axis=0) <= w
        touches = over & (rho < w) & (reach > bottom) & (points[:, 2] - w < top)
        if not touches.any():
            continue
        relief_bottom = max(relief_bottom, float(reach[touches].max()))
        behind = max(behind, w - float((d[touches] @ u).min()))
        ulnar = max(ulnar, w - float((d[touches] @ v).min()))
    return WebSpace(notch, Quadrant(origin, u, behind, ulnar), min(relief_bottom, top))


def palm_pieces(spec: HandSpec, thumb: Chain, bottom: float, top: float) -> tuple[PalmPiece, ...]:
    """The palm of ``spec`` between the palmar face ``bottom`` and the dorsal ``top`` [m]:
    the metacarpal columns with the first web space of ``thumb`` (its chain) cut away (the
    module's docstring)."""
    ys = [m_from_mm(f.base_mm[1]) for f in spec.fingers]
    radii = [m_from_mm(f.width_mm.proximal) / 2.0 for f in spec.fingers]
    columns = []
    for i, finger in enumerate(spec.fingers):
        y_hi = ys[i] + radii[i] if i == 0 else (ys[i] + ys[i - 1]) / 2.0
        y_lo = ys[i] - radii[i] if i == len(ys) - 1 else (ys[i] + ys[i + 1]) / 2.0
        x_hi = m_from_mm(finger.base_mm[0]) - radii[i]
        columns.append(np.array([[0.0, y_lo], [x_hi, y_lo], [x_hi, y_hi], [0.0, y_hi]]))
    web = web_space(spec, thumb, columns, bottom, top)
    pieces = []
    for finger, column in zip(spec.fingers, columns, strict=True):
        name = f"palm_{finger.name}"
        full = _outside(column, web.relief)
        relieved = [p for part in _inside(column, web.relief) for p in _outside(part, web.notch)]
        if not relieved and not _inside(column, web.notch):
            pieces.append(PalmPiece(name, finger.name, column, bottom, top))
            continue
        # The full-thickness piece that reaches the finger's MCP keeps the column's name;
        # the other lies behind the thumb's MCP, where the thenar eminence is.
        full.sort(key=lambda p: -p[:, 0].max())
        for k, outline in enumerate(full):
            label = name if k == 0 else f"{name}_thenar"
            pieces.append(PalmPiece(label, finger.name, outline, bottom, top))
        if web.relief_bottom < top - 1e-4:
            for k, outline in enumerate(relieved):
                pieces.append(
                    PalmPiece(f"{name}_web{k}", finger.name, outline, web.relief_bottom, top)
                )
    return tuple(pieces)


def _outside(polygon: np.ndarray, quadrant: Quadrant) -> list[np.ndarray]:
    """``polygon`` less ``quadrant``, as up to two convex polygons: the fingers' side of the
    quadrant, then what lies behind it."""
    (nv, ov), (nu, ou) = quadrant.halfplanes()
    side = _clip(polygon, nv, ov)
    back = _clip(_clip(polygon, -nv, -ov), nu, ou)
    return [p for p in (side, back) if len(p) >= 3 and _area(p) > _MIN_AREA]


def _inside(polygon: np.ndarray, quadrant: Quadrant) -> list[np.ndarray]:
    """``polygon`` within ``quadrant`` (one convex polygon, or none)."""
    (nv, ov), (nu, ou) = quadrant.halfplanes()
    part = _clip(_clip(polygon, -nv, -ov), -nu, -ou)
    return [part] if len(part) >= 3 and _area(part) > _MIN_AREA else []


def _to_polygon(polygon: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N,) distances from 2-D ``points`` to the convex ``polygon`` (counter-clockwise), 0
    inside [m]."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    d = b - a
    rel = points[:, None, :] - a[None]
    inside = (d[None, :, 0] * rel[..., 1] - d[None, :, 1] * rel[..., 0] >= 0.0).all(axis=1)
    t = np.clip((rel * d[None]).sum(-1) / (d * d).sum(-1)[None], 0.0, 1.0)
    edge = np.linalg.norm(rel - t[..., None] * d[None], axis=-1).min(axis=1)
    return np.where(inside, 0.0, edge)


def column_fronts(pieces: tuple[PalmPiece, ...]) -> dict[str, float]:
    """Per finger, the front (largest x) of its metacarpal column [m]."""
    fronts: dict[str, float] = {}
    for piece in pieces:
        fronts[piece.finger] = max(fronts.get(piece.finger, -np.inf), float(piece.hi[0]))
    return fronts


def _clip(polygon: np.ndarray, normal: np.ndarray, offset: float) -> np.ndarray:
    """The convex ``polygon`` (K, 2) cut to the half-plane ``normal . p <= offset``
    (Sutherland-Hodgman against one edge); vertices closer than 1 um merge."""
    if len(polygon) == 0:
        return polygon
    out: list[np.ndarray] = []
    side = polygon @ normal - offset
    for k in range(len(polygon)):
        a, b = polygon[k], polygon[(k + 1) % len(polygon)]
        sa, sb = side[k], side[(k + 1) % len(polygon)]
        if sa <= 0.0:
            out.append(a)
        if (sa < 0.0 < sb) or (sb < 0.0 < sa):
            out.append(a + (b - a) * (sa / (sa - sb)))
    merged: list[np.ndarray] = []
    for p in out:
        if not merged or np.linalg.norm(p - merged[-1]) > 1e-6:
            merged.append(p)
    if len(merged) > 1 and np.linalg.norm(merged[0] - merged[-1]) <= 1e-6:
        merged.pop()
    return np.array(merged).reshape(-1, 2)


def _area(polygon: np.ndarray) -> float:
    """The area of a counter-clockwise polygon (K, 2) (the shoelace formula) [m^2]."""
    x, y = polygon.T
    return float(0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum())


# -- distances ---------------------------------------------------------------------------


def _edges(pieces: tuple[PalmPiece, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per piece, its edges padded to the largest count by repeating the last one:
    starts (B, E, 2), ends (B, E, 2) and outward unit normals (B, E, 2)."""
    count = max(len(p.outline) for p in pieces)
    starts, ends = [], []
    for piece in pieces:
        a = piece.outline
        b = np.roll(a, -1, axis=0)
        pad = count - len(a)
        starts.append(np.vstack([a, np.repeat(a[-1:], pad, axis=0)]))
        ends.append(np.vstack([b, np.repeat(b[-1:], pad, axis=0)]))
    a, b = np.array(starts), np.array(ends)
    d = b - a
    normals = np.stack([d[..., 1], -d[..., 0]], axis=-1)  # counter-clockwise: outward
    normals /= np.linalg.norm(normals, axis=-1, keepdims=True)
    return a, b, normals


def point_distances(pieces: tuple[PalmPiece, ...], points: np.ndarray) -> np.ndarray:
    """(N,) distances from ``points`` (N, 3) to the nearest piece, 0 inside [m].

    A prism is a polygon times an interval, so the squared distance to it is the squared
    distance in the palm plane to the polygon plus the squared distance in z to the
    interval.
    """
    points = np.atleast_2d(points)
    a, b, normals = _edges(pieces)
    xy = points[:, None, None, :2]  # (N, 1, 1, 2)
    d = b - a  # (B, E, 2)
    t = np.clip(
        np.einsum("nbek,bek->nbe", xy - a, d) / np.maximum(np.einsum("bek,bek->be", d, d), 1e-30),
        0.0,
        1.0,
    )
    to_edge = np.linalg.norm(xy - (a + t[..., None] * d), axis=-1).min(axis=2)  # (N, B)
    inside = (np.einsum("nbek,bek->nbe", xy - a, normals) <= 0.0).all(axis=2)
    planar = np.where(inside, 0.0, to_edge)
    lo = np.array([p.bottom for p in pieces])
    hi = np.array([p.top for p in pieces])
    z = points[:, 2:3]
    vertical = np.maximum(np.maximum(lo - z, z - hi), 0.0)
    return np.sqrt(planar**2 + vertical**2).min(axis=1)


def segment_distances(
    pieces: tuple[PalmPiece, ...], p: np.ndarray, q: np.ndarray, iterations: int = 60
) -> np.ndarray:
    """(N,) distances from the segments p-q (N, 3) to the nearest piece, 0 inside [m].

    The distance from a point moving along a segment to a convex set is a convex function
    of the point's place on the segment, so a golden-section search finds its least value;
    60 iterations narrow the place to 1e-12 of the segment's length.
    """
    p, q = np.atleast_2d(p), np.atleast_2d(q)
    best = np.full(len(p), np.inf)
    ratio = (np.sqrt(5.0) - 1.0) / 2.0
    for piece in pieces:
        one = (piece,)

        def f(t: np.ndarray, one=one) -> np.ndarray:
            return point_distances(one, p + t[:, None] * (q - p))

        a, b = np.zeros(len(p)), np.ones(len(p))
        c, d = b - ratio * (b - a), a + ratio * (b - a)
        fc, fd = f(c), f(d)
        for _ in range(iterations):
            left = fc <= fd  # the least lies in [a, d]
            a, b = np.where(left, a, c), np.where(left, d, b)
            new = np.where(left, b - ratio * (b - a), a + ratio * (b - a))
            fn = f(new)
            c, d = np.where(left, new, d), np.where(left, c, new)
            fc, fd = np.where(left, fn, fd), np.where(left, fc, fn)
        ends = np.minimum(f(np.zeros(len(p))), f(np.ones(len(p))))
        best = np.minimum(best, np.minimum(np.minimum(fc, fd), ends))
    return best
