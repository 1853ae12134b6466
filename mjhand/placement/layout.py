"""Finger placement: the paper's "numerical tool" for the four fingers of another hand size.

Given a hand length (wrist to middle fingertip) and breadth (across the MCP joints) in [mm],
:func:`place_fingers` derives what design-method sections 3 and 4 describe:

1. **Link lengths and widths.** Middle and distal phalanges from the hand length with the
   Buchholz et al. (1992) fractions, proximal phalanges from the child table scaled by the
   length ratio; widths: the child hand's scaled by the breadth ratio. At the child hand's
   length the section 3 table is used as is. An override table wins over both
   (:func:`finger_links`).
2. **Base x, y.** The middle finger's MCP at ``x = length - middle finger length`` (so the
   hand is exactly ``length`` long; with fraction-derived links this is proportional to the
   length), ``y = 0``. Each other base lies on the circle centred at its inner neighbour's
   MCP (the index's and the ring's: the middle MCP's), at a radius equal to the two
   proximal half-widths plus a gap; the chord to each next neighbour turns toward the wrist
   by the inter-finger angle ``spread_deg``, the middle finger being the apex, so that with
   equal spacings all bases lie on one arch whose neighbouring bases are ``spread_deg``
   apart seen from its centre. The gap is solved so that the bases span exactly the
   breadth (:func:`base_layout`).
3. **Base z.** Fully flexed, every fingertip lands on one plane (``z_base,i = z_plane +
   L_prox,i - L_dist,i`` for 90 deg joints coupled 1:1, the middle finger at 0;
   :func:`z_rule`).
4. **Inclination** about the hand z axis. The middle finger is the reference and stays at
   its spec orientation (0 deg, as in the paper). Walking outward from the middle, each
   finger's inclination is raised from 0 in ``inclination_step_deg`` steps, fanning it away
   from its inner neighbour, while all four fingers flex together from the bottom to the
   top of their range (sampled every ``flexion_step_deg``); MuJoCo measures the signed
   distance between the finger's collision capsules and its inner neighbour's
   (``mj_geomDistance`` on the pairs its collision filter keeps). The last collision-free
   angle is kept (:func:`scan_inclinations`). A finger that already touches its neighbour
   at 0 deg (the little finger, once the ring has fanned out) is walked on until it clears,
   then until it collides again.

Measured for the child hand (0.1 deg steps, flexion every 0.25 deg): index +12.9, ring
-12.3, little -25.1 deg (clear from -8.2), against the paper's +7.03, -5.1, -7.27. The signs
are the paper's (fanning outward; turned inward the extended fingers meet within a few
degrees), the angles are larger: mjhand's capsules first touch when fully flexed, middle
phalanx against middle phalanx. On the paper's own bases the same scan gives +14.1, -11.2
and -23.2 (clear from -6.7). Note that the paper's bases lie at 17.0, -17.05 and -34.0 deg
seen from the wrist (x = y = 0), which suggests its "circle" was swept about the wrist; this
module follows design-method.md (a circle about the middle MCP).

The result is a :class:`Placement`: a :class:`~mjhand.spec.HandSpec` that the rest of
mjhand reads (thumb, palm, materials, actuators, joint ranges and couplings taken from a
base spec), its TOML text, and the figures found; :func:`placement_table` prints them beside
the paper's table for the child hand and :func:`write_placement` writes the spec.
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mjhand.config import read_text
from mjhand.errors import MjhandError, ModelError
from mjhand.io import atomic_path
from mjhand.model import build_model, model_root, xml_text
from mjhand.model.contacts import GeomPair, collision_pairs, pair_distances
from mjhand.model.geometry import hand_geometry
from mjhand.names import FINGER_JOINTS, FINGER_LINKS, FINGERS, THUMB_LINKS
from mjhand.paper import BUCHHOLZ_FRACTIONS, PAPER_BASES
from mjhand.spec import (
    FingerLinks,
    FingerSpec,
    HandSpec,
    SpecReader,
    ThumbLinks,
    ThumbSpec,
    default_spec,
    load_spec,
    parse_spec,
    spec_toml,
)
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

# --------------------------------------------------------------------------------------
# What the method accepts and the paper's numbers

LENGTH_RANGE_MM = (70.0, 400.0)
"""Accepted hand lengths, wrist to middle fingertip [mm]: a toddler's hand to twice an
adult's. They catch unit slips (5 mm, 5 m), not designs. Below about 66 mm the links get too
close for the 1 mm clearance :func:`mjhand.model.build_model` asks of its home pose."""

BREADTH_RANGE_MM = (25.0, 200.0)
"""Accepted hand breadths across the MCP joints [mm]."""

RATIO_RANGE = (0.3, 0.5)
"""Accepted breadth / length ratios. Human hands are about 0.40 to 0.50; the paper's child
hand is 63.2 / 127.5 = 0.496. Wider hands put the scaled link widths so close along each
finger that :func:`mjhand.model.build_model` finds no home pose 1 mm clear of contact."""

REFERENCE_FINGER = "middle"
"""The finger whose inclination stays at its spec value (0 deg): the centre of the layout."""


DEFAULT_SPREAD_DEG = 24.1
"""Default inter-finger angle [deg]: the value, on a 0.1 deg grid, for which
:func:`base_layout` of the child hand comes closest to the paper's bases (least RMS x-y
distance over index, ring and little: 1.62 mm, the three 2.61, 0.80 and 0.67 mm; a test
holds it to that minimum)."""

_SAME_MM = 0.05
"""Sizes within this of the child hand's [mm] are the child hand (they print the same)."""

_ROUND_DIGITS = 3
"""Derived lengths and positions are rounded to 1e-3 mm before anything uses them, so that
the spec written is exactly the one the collision scan measured."""

_DISTMAX = 0.05
"""Distances are measured up to this [m]; farther pairs read as this far."""


class PlacementError(MjhandError):
    """Bad input to finger placement, or a hand the method cannot place."""


# --------------------------------------------------------------------------------------
# Results


@dataclass(frozen=True)
class InclinationScan:
    """What the small-step scan found for one finger.

    Attributes:
        finger: the finger turned.
        neighbour: its inner neighbour, the finger it was checked against.
        sign: +1 when outward (away from the neighbour) is a positive rotation about z.
        inclination_deg: the kept angle, the last collision-free one [deg].
        clear_from_deg: the first collision-free angle walking out from 0 (0 unless the
            finger already touches its neighbour at 0 deg) [deg].
        first_collision_deg: the first colliding angle after ``clear_from_deg``, or None
            when none was found up to the scan's limit [deg].
        collision_flexion_deg: the MCP flexion at which that collision appears [deg].
        collision_geoms: the two geoms that collide there.
        min_distance_mm: the smallest signed distance to the neighbour over the flexion at
            the kept angle [mm].
        evaluations: inclinations whose flexion sweep was actually run.
    """

    finger: str
    neighbour: str
    sign: int
    inclination_deg: float
    clear_from_deg: float
    first_collision_deg: float | None
    collision_flexion_deg: float | None
    collision_geoms: tuple[str, str] | None
    min_distance_mm: float
    evaluations: int


@dataclass(frozen=True)
class FingerPlacement:
    """One finger as placed.

    Attributes:
        name: the finger.
        base_mm: MCP position in the hand frame [mm].
        z_rule_mm: the z rule's value (equal to ``base_mm[2]``) [mm].
        length_mm, width_mm: its links [mm].
        links_source: where the lengths came from (``child table``, ``Buchholz fractions``,
            ``override``, or a mix).
        scan: the inclination scan, None for the reference (middle) finger.
    """

    name: str
    base_mm: tuple[float, float, float]
    z_rule_mm: float
    inclination_deg: float
    length_mm: FingerLinks
    width_mm: FingerLinks
    links_source: str
    scan: InclinationScan | None


@dataclass(frozen=True)
class Placement:
    """The placed hand and the figures found.

    Attributes:
        spec: the placed hand; its ``source`` names the placement, not a file, so write it
            with :func:`write_placement` (which returns the spec read back from the file).
        text: the spec as TOML, with comments recording how it was derived.
        length_mm, breadth_mm: the sizes asked for [mm].
        child: True when the sizes are the child hand's (design-method section 3).
        spread_deg: the inter-finger angle [deg].
        gap_mm: the solved gap between neighbouring proximal links at their bases [mm].
        tip_plane_mm: z of the plane the fully flexed fingertips land on [mm].
        inclination_step_deg, flexion_step_deg, clearance_mm: the scan's settings.
        fingers: per finger, in ``index, middle, ring, little`` order.
    """

    spec: HandSpec
    text: str
    length_mm: float
    breadth_mm: float
    child: bool
    spread_deg: float
    gap_mm: float
    tip_plane_mm: float
    inclination_step_deg: float
    flexion_step_deg: float
    clearance_mm: float
    fingers: tuple[FingerPlacement, ...]

    def finger(self, name: str) -> FingerPlacement:
        """The finger called ``name``."""
        for finger in self.fingers:
            if finger.name == name:
                return finger
        raise PlacementError(f"finger {name!r} does not exist; accepted: {', '.join(FINGERS)}")

    def as_dict(self) -> dict[str, Any]:
        """The figures as plain JSON-ready values (for ``--json``)."""
        return {
            "name": self.spec.name,
            "length_mm": self.length_mm,
            "breadth_mm": self.breadth_mm,
            "child": self.child,
            "spread_deg": self.spread_deg,
            "gap_mm": self.gap_mm,
            "tip_plane_mm": self.tip_plane_mm,
            "inclination_step_deg": self.inclination_step_deg,
            "flexion_step_deg": self.flexion_step_deg,
            "clearance_mm": self.clearance_mm,
            "fingers": [
                {
                    "name": f.name,
                    "base_mm": list(f.base_mm),
                    "z_rule_mm": f.z_rule_mm,
                    "inclination_deg": f.inclination_deg,
                    "length_mm": list(f.length_mm),
                    "width_mm": list(f.width_mm),
                    "links_source": f.links_source,
                    "scan": None if f.scan is None else dataclasses.asdict(f.scan),
                    "paper": (
                        {
                            "base_mm": list(PAPER_BASES[f.name][0]),
                            "inclination_deg": PAPER_BASES[f.name][1],
                        }
                        if self.child
                        else None
                    ),
                }
                for f in self.fingers
            ],
        }


# --------------------------------------------------------------------------------------
# Sizes


def hand_length_mm(spec: HandSpec) -> float:
    """Wrist (x = 0) to the extended middle fingertip [mm]: middle base x + its links."""
    middle = spec.finger(REFERENCE_FINGER)
    return middle.base_mm[0] + sum(middle.length_mm)


def hand_breadth_mm(spec: HandSpec) -> float:
    """Across the MCP joints [mm]: the y span of the finger bases' proximal capsules.

    The capsule ends at the bases are spheres, so this does not depend on the orientations.
    """
    highs = [f.base_mm[1] + f.width_mm.proximal / 2.0 for f in spec.fingers]
    lows = [f.base_mm[1] - f.width_mm.proximal / 2.0 for f in spec.fingers]
    return max(highs) - min(lows)


def _check_number(name: str, value: Any, lo: float, hi: float, unit: str, note: str = "") -> float:
    accepted = f"{lo:g} .. {hi:g} {unit}{note}"
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise PlacementError(f"place: {name} = {value!r}: expected a number; accepted: {accepted}")
    value = float(value)
    if not (math.isfinite(value) and lo <= value <= hi):
        raise PlacementError(f"place: {name} = {value!r}: out of range; accepted: {accepted}")
    return value


def check_sizes(length_mm: Any, breadth_mm: Any) -> tuple[float, float]:
    """Validate a hand length and breadth [mm]; a bad one raises a one-line PlacementError."""
    length = _check_number(
        "length_mm", length_mm, *LENGTH_RANGE_MM, "mm", " (wrist to middle fingertip)"
    )
    breadth = _check_number(
        "breadth_mm", breadth_mm, *BREADTH_RANGE_MM, "mm", " (across the MCP joints)"
    )
    ratio = breadth / length
    lo, hi = RATIO_RANGE
    if not lo <= ratio <= hi:
        raise PlacementError(
            f"place: breadth_mm / length_mm = {breadth:g} / {length:g} = {ratio:.3f}: out of "
            f"range; accepted: {lo:g} .. {hi:g} (breadth {lo * length:.1f} .. "
            f"{hi * length:.1f} mm for this length)"
        )
    return length, breadth


def _round(value_mm: float) -> float:
    return round(float(value_mm), _ROUND_DIGITS) + 0.0


# --------------------------------------------------------------------------------------
# 1. Link lengths and widths


class _LinksReader(SpecReader):
    """Validates an override table, naming the field as ``links SRC: index.length_mm...``."""

    what = "links"
    error = PlacementError


def _read_overrides(links: Mapping | str | Path | None) -> dict[str, dict[str, dict[str, float]]]:
    """``{finger: {"length_mm": {link: mm}, "width_mm": {link: mm}}}``, every level partial."""
    if links is None:
        return {}
    if isinstance(links, str | Path):
        reader = _LinksReader(str(links))
        data = reader.loads(read_text(links, "links", PlacementError))
    else:
        data = links
        reader = _LinksReader("<table>")
    if not isinstance(data, Mapping):
        raise PlacementError(
            f"links {reader.source}: {data!r}: expected a table of fingers ({', '.join(FINGERS)})"
        )
    data = dict(data)
    reader.table(data, "", (), FINGERS)
    result: dict[str, dict[str, dict[str, float]]] = {}
    for finger, table in data.items():
        kinds = reader.table(
            dict(table) if isinstance(table, Mapping) else table,
            finger,
            (),
            ("length_mm", "width_mm"),
        )
        result[finger] = {}
        for kind, values in kinds.items():
            path = f"{finger}.{kind}"
            values = reader.table(
                dict(values) if isinstance(values, Mapping) else values, path, (), FINGER_LINKS
            )
            result[finger][kind] = {
                link: reader.number(v, f"{path}.{link}", 0.0, 1000.0, lo_open=True, unit="mm")
                for link, v in values.items()
            }
    return result


def finger_links(
    length_mm: float,
    breadth_mm: float,
    links: Mapping | str | Path | None = None,
    *,
    child: HandSpec | None = None,
) -> dict[str, tuple[FingerLinks, FingerLinks, str]]:
    """Per finger: link lengths, link widths [mm] and where the lengths came from.

    Lengths: the child hand's table (design-method section 3) when ``length_mm`` is the
    child hand's, else the Buchholz fractions of :data:`mjhand.paper.BUCHHOLZ_FRACTIONS`
    (proximal: the child table scaled by the length ratio). Widths: the child hand's scaled
    by the breadth ratio [choice: one scale factor for every width keeps the paper's width
    steps; the paper's own linear bounds are not published], which is the child table itself at the
    child's breadth. ``links`` (a mapping or a TOML file, ``{finger: {length_mm: {link: mm},
    width_mm: {link: mm}}}``, every level optional) wins over both.

    Args:
        length_mm: hand length [mm].
        breadth_mm: hand breadth [mm].
        links: an override table.
        child: the reference child hand (default: the built-in spec).
    """
    child = default_spec() if child is None else child
    overrides = _read_overrides(links)
    child_length = hand_length_mm(child)
    is_child_length = abs(length_mm - child_length) <= _SAME_MM
    length_ratio = length_mm / child_length
    width_ratio = breadth_mm / hand_breadth_mm(child)
    result = {}
    reader = _LinksReader("<table>" if not isinstance(links, str | Path) else str(links))
    for name in FINGERS:
        reference = child.finger(name)
        if is_child_length:
            lengths = list(reference.length_mm)
            sources = ["child table"] * 3
        else:
            middle, distal = BUCHHOLZ_FRACTIONS[name]
            lengths = [
                reference.length_mm.proximal * length_ratio,
                middle * length_mm,
                distal * length_mm,
            ]
            sources = ["child table scaled", "Buchholz fractions", "Buchholz fractions"]
        widths = [w * width_ratio for w in reference.width_mm]
        override = overrides.get(name, {})
        for k, link in enumerate(FINGER_LINKS):
            if link in override.get("length_mm", {}):
                lengths[k] = override["length_mm"][link]
                sources[k] = "override"
            if link in override.get("width_mm", {}):
                widths[k] = override["width_mm"][link]
        lengths = [_round(v) for v in lengths]
        widths = [_round(v) for v in widths]
        reader.tip_fits(lengths[2], widths[2], f"{name}.length_mm.distal")
        unique = list(dict.fromkeys(sources))
        result[name] = (FingerLinks(*lengths), FingerLinks(*widths), " + ".join(unique))
    return result


# --------------------------------------------------------------------------------------
# 2. Base x, y


def base_layout(
    middle_x_mm: float,
    widths_mm: Mapping[str, float],
    breadth_mm: float,
    spread_deg: float,
) -> tuple[dict[str, tuple[float, float]], float]:
    """Finger base (x, y) [mm] on the arch, and the gap [mm] that makes it ``breadth_mm`` wide.

    The middle MCP at (``middle_x_mm``, 0). Finger k steps away from the middle (index +1,
    ring -1, little -2) sits on the circle centred at its inner neighbour's base whose radius
    is the two proximal half widths plus the gap; the chord from the neighbour leans toward
    the wrist by ``(|k| - 1/2) * spread_deg`` from the y axis (the middle is the arch's
    apex). The breadth, the y span of the proximal capsules at the bases, is linear in the
    gap, which is solved exactly.

    Args:
        middle_x_mm: x of the middle MCP [mm].
        widths_mm: proximal link width per finger [mm].
        breadth_mm: hand breadth to span [mm].
        spread_deg: inter-finger angle [deg].
    """
    centre = FINGERS.index(REFERENCE_FINGER)

    def layout(gap: float) -> dict[str, tuple[float, float]]:
        points = {REFERENCE_FINGER: (middle_x_mm, 0.0)}
        for side in (-1, 1):  # -1: toward the index (+y), +1: toward the little (-y)
            k = centre + side
            while 0 <= k < len(FINGERS):
                name, inner = FINGERS[k], FINGERS[k - side]
                steps = abs(k - centre)
                radius = (widths_mm[name] + widths_mm[inner]) / 2.0 + gap
                lean = rad_from_deg((steps - 0.5) * spread_deg)
                x0, y0 = points[inner]
                points[name] = (x0 - radius * math.sin(lean), y0 - side * radius * math.cos(lean))
                k += side
        return points

    def span(points: dict[str, tuple[float, float]]) -> float:
        highs = [points[n][1] + widths_mm[n] / 2.0 for n in FINGERS]
        lows = [points[n][1] - widths_mm[n] / 2.0 for n in FINGERS]
        return max(highs) - min(lows)

    span0, span1 = span(layout(0.0)), span(layout(1.0))
    if span1 - span0 <= 1e-9:
        raise PlacementError(
            f"place: spread_deg = {spread_deg!r}: the bases no longer spread across the hand; "
            "accepted: 0 .. 60 deg"
        )
    gap = (breadth_mm - span0) / (span1 - span0)
    if gap <= 0.0:
        raise PlacementError(
            f"place: breadth_mm = {breadth_mm!r}: too narrow for finger widths "
            f"{', '.join(f'{n} {widths_mm[n]:g}' for n in FINGERS)} mm; accepted: "
            f"> {span0:.1f} mm"
        )
    return {n: (_round(x), _round(y)) for n, (x, y) in layout(gap).items()}, gap


# --------------------------------------------------------------------------------------
# 3. Base z


def flexed_tip_drop_mm(finger: FingerSpec) -> float:
    """How far below its base the fingertip lands at full flexion [mm] (in the finger plane).

    With all three joints at 90 deg (couplings 1:1) this is ``L_prox - L_dist``, the paper's
    rule; other ranges and couplings are handled by the same planar chain.
    """
    q = rad_from_deg(finger.range_deg.mcp.hi)
    angles = np.cumsum([q, finger.coupling.pip * q, finger.coupling.dip * q])
    return float(np.dot(finger.length_mm, np.sin(angles)))


def z_rule(fingers: Mapping[str, FingerSpec]) -> tuple[dict[str, float], float]:
    """Base z per finger [mm] putting every flexed fingertip on one plane, and that plane.

    ``z_base,i = z_plane + drop_i`` (``drop_i = L_prox,i - L_dist,i`` for the paper's
    joints), with the middle finger's base at z = 0.
    """
    drops = {name: flexed_tip_drop_mm(f) for name, f in fingers.items()}
    plane = -drops[REFERENCE_FINGER]
    return {name: _round(plane + drop) for name, drop in drops.items()}, plane


# --------------------------------------------------------------------------------------
# 4. Inclination


def _search_model(spec: HandSpec) -> mujoco.MjModel:
    """The hand of ``spec`` compiled from the MJCF generator, without the home keyframe.

    The keyframe search of :func:`mjhand.model.build_model` asks for 1 mm between every pair
    at the extended pose, which a hand with parallel fingers (the scan's start) need not
    have; the scan sets its own poses and only reads finger-vs-finger distances.
    """
    # The same generator build_model uses (dm_control.mjcf), minus the keyframe.
    root = model_root(hand_geometry(spec))
    return mujoco.MjModel.from_xml_string(xml_text(root))


class _Scanner:
    """Finger-vs-neighbour distances while all fingers flex together, for given inclinations.

    Inclinations are set on the compiled model (``body_quat`` of each finger's proximal
    body, relative to the palm), not by regenerating the MJCF; a test holds this equal to a
    model built with the orientation.
    """

    def __init__(self, model: mujoco.MjModel, spec: HandSpec, flexion_step_deg: float):
        self.model = model
        self.data = mujoco.MjData(model)
        self.spec = spec
        self.bodies = {
            f.name: {model.body(f"{f.name}_{link}").id for link in FINGER_LINKS}
            for f in spec.fingers
        }
        self.base_body = {f.name: model.body(f"{f.name}_proximal").id for f in spec.fingers}
        self.pairs = collision_pairs(model)
        spans = [f.range_deg.mcp.hi - f.range_deg.mcp.lo for f in spec.fingers]
        n = max(2, math.ceil(max(spans) / flexion_step_deg - 1e-9) + 1)
        self.t = np.linspace(0.0, 1.0, n)
        addresses, columns = [], []
        for finger in spec.fingers:
            lo, hi = rad_from_deg(np.array(finger.range_deg.mcp))
            mcp = lo + self.t * (hi - lo)
            ratios = (1.0, finger.coupling.pip, finger.coupling.dip)
            for joint, ratio in zip(FINGER_JOINTS, ratios, strict=True):
                addresses.append(model.joint(f"{finger.name}_{joint}").qposadr[0])
                columns.append(ratio * mcp)
        self.qpos_addresses = np.array(addresses)
        self.qpos_values = np.array(columns).T  # (n, 12)
        self.mcp_deg = {
            f.name: f.range_deg.mcp.lo + self.t * (f.range_deg.mcp.hi - f.range_deg.mcp.lo)
            for f in spec.fingers
        }

    def finger_pairs(self, finger: str, neighbour: str) -> list[GeomPair]:
        own, other = self.bodies[finger], self.bodies[neighbour]
        body = self.model.geom_bodyid
        return [
            p
            for p in self.pairs
            if (body[p.geom1] in own and body[p.geom2] in other)
            or (body[p.geom2] in own and body[p.geom1] in other)
        ]

    def set_inclination(self, finger: str, angle_deg: float) -> None:
        half = rad_from_deg(angle_deg) / 2.0
        self.model.body_quat[self.base_body[finger]] = [math.cos(half), 0.0, 0.0, math.sin(half)]

    def sweep(
        self, pairs: list[GeomPair], threshold: float, first: int = 0
    ) -> tuple[float, int, int]:
        """Smallest signed distance [m] over the flexion, its sample and pair.

        Stops at the first sample closer than ``threshold`` [m] (a collision), trying the
        sample ``first`` before the others.
        """
        order = [first, *(k for k in range(len(self.t)) if k != first)]
        best, best_k, best_pair = math.inf, 0, 0
        for k in order:
            self.data.qpos[self.qpos_addresses] = self.qpos_values[k]
            mujoco.mj_kinematics(self.model, self.data)
            distances = pair_distances(self.model, self.data, pairs, _DISTMAX)
            j = int(np.argmin(distances))
            if distances[j] < best:
                best, best_k, best_pair = float(distances[j]), k, j
            if best < threshold:
                break
        return best, best_k, best_pair


def _reach_m(finger: FingerSpec) -> float:
    """An upper bound on any point of the finger's capsules from its base [m]."""
    return m_from_mm(sum(finger.length_mm) + max(finger.width_mm) / 2.0)


def scan_inclinations(
    spec: HandSpec,
    *,
    inclination_step_deg: float = 0.1,
    flexion_step_deg: float = 0.25,
    clearance_mm: float = 0.0,
    max_inclination_deg: float = 45.0,
    model: mujoco.MjModel | None = None,
    skip_certain: bool = True,
) -> dict[str, InclinationScan]:
    """Find each finger's inclination on the bases of ``spec`` (design-method section 4).

    The reference (middle) finger keeps its spec orientation; the others start at 0 deg.
    Walking outward from the middle (index; then ring, then little), each finger is turned
    away from its inner neighbour in ``inclination_step_deg`` steps, ``k * step`` for
    k = 0, 1, 2, ..., while all fingers flex together over their ranges (every
    ``flexion_step_deg`` of MCP flexion). A step collides when the signed distance between
    any of the finger's collision capsules and the neighbour's is below ``clearance_mm``
    (0: MuJoCo would report a contact). If the finger already collides at 0 deg, the walk
    first continues until it is clear. The last collision-free angle before the first
    collision is kept; the finger is then fixed there before its outer neighbour is scanned.

    Steps that cannot collide are skipped without changing the answer: turning a finger by
    ``d`` moves none of its points by more than ``reach * d`` [rad], so after a sweep with
    smallest distance ``D`` the next ``floor((D - clearance) / (reach * step))`` steps are
    certain to stay clear (the answer is the plain small-step scan's; a test checks it).

    Args:
        spec: the hand; its finger bases, links, ranges and couplings are used.
        inclination_step_deg: the scan step [deg].
        flexion_step_deg: flexion sampling step [deg].
        clearance_mm: smallest accepted distance between neighbouring fingers [mm].
        max_inclination_deg: the scan stops here [deg].
        model: the compiled hand of ``spec`` (built when not given); it is modified.
        skip_certain: skip the steps certain to stay clear (False sweeps every step).

    Returns:
        finger name -> scan, for every finger but the reference.
    """
    model = _search_model(spec) if model is None else model
    scanner = _Scanner(model, spec, flexion_step_deg)
    threshold = m_from_mm(clearance_mm)
    step = inclination_step_deg
    n_max = math.floor(max_inclination_deg / step + 1e-9)
    geom_name = [model.geom(i).name for i in range(model.ngeom)]
    centre = FINGERS.index(REFERENCE_FINGER)
    order = []
    for distance in range(1, len(FINGERS)):
        for k in (centre - distance, centre + distance):
            if 0 <= k < len(FINGERS):
                order.append((FINGERS[k], FINGERS[k + (1 if k < centre else -1)]))
    for name in FINGERS:
        if name != REFERENCE_FINGER:
            scanner.set_inclination(name, 0.0)
    middle_y = spec.finger(REFERENCE_FINGER).base_mm[1]
    results = {}
    for name, neighbour in order:
        finger = spec.finger(name)
        sign = 1 if finger.base_mm[1] > middle_y else -1
        pairs = scanner.finger_pairs(name, neighbour)
        if not pairs:
            raise PlacementError(f"place: {name} and {neighbour} have no collision pairs to test")
        per_step = _reach_m(finger) * rad_from_deg(step)

        def angle(k: int, sign: int = sign) -> float:
            return round(sign * k * step, 9) + 0.0

        k, first_sample = 0, 0
        clear_from = kept = collision = None
        evaluations = 0
        while k <= n_max:
            scanner.set_inclination(name, angle(k))
            distance, sample, pair = scanner.sweep(pairs, threshold, first_sample)
            evaluations += 1
            first_sample = sample
            if distance < threshold:
                if clear_from is not None:
                    collision = (k, sample, pairs[pair])
                    break
                k += 1
                continue
            if clear_from is None:
                clear_from = k
            # The next `safe` steps are certain to stay clear: keep the last of them.
            safe = math.floor((distance - threshold) / per_step * (1.0 - 1e-9))
            safe = safe if skip_certain else 0
            kept = min(k + max(safe, 0), n_max)
            k = kept + 1
        if clear_from is None:
            raise PlacementError(
                f"place: the {name} finger touches the {neighbour} finger at every inclination "
                f"0 .. {angle(n_max):g} deg; accepted: hands whose fingers can clear "
                "(a larger breadth or narrower links)"
            )
        scanner.set_inclination(name, angle(kept))
        kept_distance, _, _ = scanner.sweep(pairs, -math.inf)
        if collision is None:
            first, flexion, geoms = None, None, None
        else:
            c_k, c_sample, c_pair = collision
            first = angle(c_k)
            flexion = float(scanner.mcp_deg[name][c_sample])
            geoms = (geom_name[c_pair.geom1], geom_name[c_pair.geom2])
        results[name] = InclinationScan(
            finger=name,
            neighbour=neighbour,
            sign=sign,
            inclination_deg=angle(kept),
            clear_from_deg=angle(clear_from),
            first_collision_deg=first,
            collision_flexion_deg=flexion,
            collision_geoms=geoms,
            min_distance_mm=float(mm_from_m(kept_distance)),
            evaluations=evaluations,
        )
    return results


def neighbour_distance_mm(
    model: mujoco.MjModel,
    spec: HandSpec,
    finger: str,
    neighbour: str,
    inclination_deg: float | None = None,
    flexion_step_deg: float = 0.25,
) -> float:
    """Smallest signed distance [mm] between two fingers' capsules while all fingers flex.

    ``inclination_deg`` (when given) is set on ``finger`` first (on ``model``, which is
    modified); the other fingers keep the model's orientations.
    """
    scanner = _Scanner(model, spec, flexion_step_deg)
    if inclination_deg is not None:
        scanner.set_inclination(finger, inclination_deg)
    distance, _, _ = scanner.sweep(scanner.finger_pairs(finger, neighbour), -math.inf)
    return float(mm_from_m(distance))


# --------------------------------------------------------------------------------------
# The whole placement


def place_fingers(
    length_mm: float,
    breadth_mm: float,
    *,
    links: Mapping | str | Path | None = None,
    base: HandSpec | None = None,
    spread_deg: float = DEFAULT_SPREAD_DEG,
    inclination_step_deg: float = 0.1,
    flexion_step_deg: float = 0.25,
    clearance_mm: float = 0.0,
    max_inclination_deg: float = 45.0,
    thumb: str = "scaled",
    name: str | None = None,
) -> Placement:
    """Place the four fingers of a hand ``length_mm`` long and ``breadth_mm`` broad.

    Args:
        length_mm: wrist to middle fingertip [mm], accepted :data:`LENGTH_RANGE_MM`.
        breadth_mm: across the MCP joints [mm], accepted :data:`BREADTH_RANGE_MM`, and
            ``breadth / length`` within :data:`RATIO_RANGE`.
        links: override table of link lengths and widths (see :func:`finger_links`).
        base: spec the thumb, palm, materials, actuators, joint dynamics and the fingers'
            ranges and couplings are taken from (default: the built-in child hand).
        thumb: ``scaled`` (default): the base spec's thumb scaled to this hand, its link
            lengths and base x by ``length / base length``, its widths and base y, z by
            ``breadth / base breadth`` (orientation, axes, ranges kept), a starting point
            for the thumb search of design-method section 5; the child hand's thumb is then
            the paper's. ``base``: the base spec's thumb as it is (a child's thumb on a
            large hand may not even leave the fingers a collision-free home pose).
        spread_deg: inter-finger angle of the base arch [deg].
        inclination_step_deg: inclination scan step [deg].
        flexion_step_deg: flexion sampling step of the scan [deg].
        clearance_mm: smallest accepted distance between neighbouring fingers [mm].
        max_inclination_deg: the scan's upper limit [deg].
        name: the spec's name (default ``hand_<length>x<breadth>mm``).

    Returns:
        The placed hand and its figures; the spec compiles with :func:`build_model` and is
        checked again on that model.
    """
    length, breadth = check_sizes(length_mm, breadth_mm)
    spread = _check_number("spread_deg", spread_deg, 0.0, 60.0, "deg")
    step = _check_number("inclination_step_deg", inclination_step_deg, 1e-3, 5.0, "deg")
    flexion_step = _check_number("flexion_step_deg", flexion_step_deg, 1e-2, 10.0, "deg")
    clearance = _check_number("clearance_mm", clearance_mm, 0.0, 10.0, "mm")
    max_incl = _check_number("max_inclination_deg", max_inclination_deg, step, 90.0, "deg")
    if thumb not in ("scaled", "base"):
        raise PlacementError(f"place: thumb = {thumb!r}: accepted: scaled, base")
    child = default_spec()
    base = child if base is None else base
    if name is None:
        name = f"hand_{length:g}x{breadth:g}mm".replace(".", "p")
    if not (isinstance(name, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name)):
        raise PlacementError(
            f"place: name = {name!r}: accepted: a letter, then letters, digits or _"
        )
    is_child = (
        abs(length - hand_length_mm(child)) <= _SAME_MM
        and abs(breadth - hand_breadth_mm(child)) <= _SAME_MM
    )

    derived = finger_links(length, breadth, links, child=child)
    middle_length = sum(derived[REFERENCE_FINGER][0])
    middle_x = length - middle_length
    if middle_x <= 0.0:
        raise PlacementError(
            f"place: length_mm = {length:g}: shorter than the middle finger "
            f"({middle_length:g} mm); accepted: > {middle_length:g} mm with these links"
        )
    widths = {n: derived[n][1].proximal for n in FINGERS}
    xy, gap = base_layout(middle_x, widths, breadth, spread)

    fingers = {}
    for finger_name in FINGERS:
        lengths, link_widths, _ = derived[finger_name]
        template = base.finger(finger_name)
        fingers[finger_name] = dataclasses.replace(
            template,
            base_mm=(*xy[finger_name], 0.0),
            orientation_deg=0.0,
            length_mm=lengths,
            width_mm=link_widths,
        )
    z, plane = z_rule(fingers)
    fingers = {
        n: dataclasses.replace(f, base_mm=(f.base_mm[0], f.base_mm[1], z[n]))
        for n, f in fingers.items()
    }
    unscanned = dataclasses.replace(
        base,
        name=name,
        thumb=_scaled_thumb(base, length, breadth) if thumb == "scaled" else base.thumb,
        fingers=tuple(fingers[n] for n in FINGERS),
        source="<placement>",
    )
    scans = scan_inclinations(
        unscanned,
        inclination_step_deg=step,
        flexion_step_deg=flexion_step,
        clearance_mm=clearance,
        max_inclination_deg=max_incl,
    )
    placed = dataclasses.replace(
        unscanned,
        fingers=tuple(
            dataclasses.replace(f, orientation_deg=scans[n].inclination_deg) if n in scans else f
            for n, f in fingers.items()
        ),
    )

    finger_results = tuple(
        FingerPlacement(
            name=n,
            base_mm=placed.finger(n).base_mm,
            z_rule_mm=z[n],
            inclination_deg=placed.finger(n).orientation_deg,
            length_mm=derived[n][0],
            width_mm=derived[n][1],
            links_source=derived[n][2],
            scan=scans.get(n),
        )
        for n in FINGERS
    )
    description = (
        f"Fingers placed by mjhand.placement for a hand {length:g} mm long and {breadth:g} mm "
        f"broad; thumb ({thumb}), palm and materials from {base.name}"
    )
    text = spec_toml(
        dataclasses.replace(placed, description=description),
        _provenance(
            length,
            breadth,
            is_child,
            spread,
            gap,
            plane,
            step,
            flexion_step,
            clearance,
            finger_results,
            base,
            thumb,
        ),
    )
    source = f"<placement {length:g} x {breadth:g} mm>"
    spec = parse_spec(text, source=source)
    verify_task(spec, scans, flexion_step, clearance)
    return Placement(
        spec=spec,
        text=text,
        length_mm=length,
        breadth_mm=breadth,
        child=is_child,
        spread_deg=spread,
        gap_mm=gap,
        tip_plane_mm=plane,
        inclination_step_deg=step,
        flexion_step_deg=flexion_step,
        clearance_mm=clearance,
        fingers=finger_results,
    )


def _scaled_thumb(base: HandSpec, length_mm: float, breadth_mm: float) -> ThumbSpec:
    """The thumb of ``base`` scaled to a hand ``length_mm`` x ``breadth_mm``."""
    along = length_mm / hand_length_mm(base)
    across = breadth_mm / hand_breadth_mm(base)
    t = base.thumb
    x, y, z = t.base_mm
    return dataclasses.replace(
        t,
        base_mm=(_round(x * along), _round(y * across), _round(z * across)),
        length_mm=ThumbLinks(*(_round(v * along) for v in t.length_mm)),
        width_mm=ThumbLinks(*(_round(v * across) for v in t.width_mm)),
    )


def verify_task(
    spec: HandSpec, scans: dict[str, InclinationScan], flexion_step: float, clearance: float
) -> None:
    """The placed spec builds with build_model, and its kept angles are clear there too."""
    try:
        model = build_model(spec).compile(scene=True)
    except ModelError:  # the home keyframe search found no contact-free pose
        raise PlacementError(f"place: {_build_failure(spec)}") from None
    for scan in scans.values():
        distance = neighbour_distance_mm(
            model, spec, scan.finger, scan.neighbour, flexion_step_deg=flexion_step
        )
        if distance < clearance:
            raise RuntimeError(
                f"placement check: {scan.finger} is {distance:.4f} mm from {scan.neighbour} "
                f"in the built model at {scan.inclination_deg} deg"
            )


_HOME_MARGIN_MM = 1.0
"""The clearance :func:`mjhand.model.build_model` asks of its home pose [mm]."""


def _build_failure(spec: HandSpec) -> str:
    """Why build_model found no home pose: the closest pair without the thumb, extended."""
    model = _search_model(spec)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    thumb = {model.body(f"thumb_{link}").id for link in THUMB_LINKS}
    pairs = [
        p
        for p in collision_pairs(model)
        if model.geom_bodyid[p.geom1] not in thumb and model.geom_bodyid[p.geom2] not in thumb
    ]
    distances = pair_distances(model, data, pairs, _DISTMAX)
    j = int(np.argmin(distances))
    closest = float(mm_from_m(distances[j]))
    if closest < _HOME_MARGIN_MM:
        names = f"{model.geom(pairs[j].geom1).name} and {model.geom(pairs[j].geom2).name}"
        return (
            f"the placed hand {spec.name} does not build: {names} are {closest:.3f} mm apart "
            f"with the fingers extended, mjhand.model needs {_HOME_MARGIN_MM:g} mm for its "
            "home pose; accepted: a narrower hand (or override the widths)"
        )
    return (
        f"the placed hand {spec.name} does not build: its thumb finds no home pose "
        f"{_HOME_MARGIN_MM:g} mm clear of the fingers; accepted: a base spec (or thumb "
        "'scaled') whose thumb clears them"
    )


def write_placement(placement: Placement, path: str | Path) -> HandSpec:
    """Write the placed spec's TOML to ``path`` atomically; the spec read back from it."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(placement.text, encoding="utf-8")
    return load_spec(path)


# --------------------------------------------------------------------------------------
# Text for people


def placement_table(p: Placement) -> str:
    """What placement found, per finger, beside the paper's table for the child hand."""
    lines = [
        f"Finger placement for a hand {p.length_mm:g} mm long and {p.breadth_mm:g} mm broad"
        + (" (the child hand of design-method section 3)" if p.child else ""),
        f"  links: {_sources(p)}; widths: child widths x {p.breadth_mm / _child_breadth():.3f}"
        " (breadth ratio)",
        f"  bases x, y: arch from the middle MCP, spread {p.spread_deg:g} deg between "
        f"neighbours, gap {p.gap_mm:.2f} mm between neighbouring proximal links",
        f"  bases z: z_i = z_plane + L_prox,i - L_dist,i, z_plane = {p.tip_plane_mm:.2f} mm "
        "(middle at 0)",
        f"  inclination: MuJoCo scan in {p.inclination_step_deg:g} deg steps against the "
        f"inner neighbour, all fingers flexing together every {p.flexion_step_deg:g} deg; "
        f"collision = signed distance < {p.clearance_mm:g} mm",
        "",
    ]
    header = ["finger", "base found (x, y, z) mm", "incl. found", "clear from", "1st collision"]
    header += ["at flexion", "vs"]
    if p.child:
        header += ["paper base (x, y, z) mm", "paper incl.", "dxy mm", "dz mm"]
    rows = [header]
    for f in p.fingers:
        s = f.scan
        row = [
            f.name,
            _xyz(f.base_mm),
            f"{f.inclination_deg:+.2f}" if s else "0 (ref.)",
            f"{s.clear_from_deg:+.1f}" if s else "",
            ("none" if s.first_collision_deg is None else f"{s.first_collision_deg:+.1f}")
            if s
            else "",
            (f"{s.collision_flexion_deg:.2f} deg" if s.collision_flexion_deg is not None else "")
            if s
            else "",
            s.neighbour if s else "",
        ]
        if p.child:
            paper_base, paper_incl = PAPER_BASES[f.name]
            dxy = math.hypot(f.base_mm[0] - paper_base[0], f.base_mm[1] - paper_base[1])
            row += [
                _xyz(paper_base),
                f"{paper_incl:+.2f}",
                f"{dxy:.2f}",
                f"{f.base_mm[2] - paper_base[2]:+.2f}",
            ]
        rows.append(row)
    widths = [max(len(r[c]) for r in rows) for c in range(len(header))]
    for r in rows:
        lines.append("  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip())
    if p.child:
        lines += [
            "",
            "  dz: the z rule itself differs from the paper's table for the little finger "
            "(rule -5.8 mm, table -6.8 mm).",
        ]
    return "\n".join(lines) + "\n"


def _child_breadth() -> float:
    return hand_breadth_mm(default_spec())


def _sources(p: Placement) -> str:
    sources = list(dict.fromkeys(f.links_source for f in p.fingers))
    return "; ".join(sources)


def _xyz(values) -> str:
    return "(" + ", ".join(f"{v:.1f}" for v in values) + ")"


def _provenance(
    length,
    breadth,
    is_child,
    spread,
    gap,
    plane,
    step,
    flexion_step,
    clearance,
    fingers,
    base,
    thumb,
) -> list[str]:
    lines = [
        f"Generated by mjhand.placement for a hand {length:g} mm long (wrist to middle "
        f"fingertip) and {breadth:g} mm broad (across the MCPs)"
        + (": the child hand of design-method section 3." if is_child else "."),
        "Link lengths: " + "; ".join(f"{f.name} {f.links_source}" for f in fingers) + ".",
        f"Widths: the child hand's scaled by the breadth ratio {breadth / _child_breadth():.4f}.",
        f"Bases x, y: arch from the middle MCP, spread {spread:g} deg, gap {gap:.3f} mm.",
        f"Bases z: every fully flexed fingertip on the plane z = {plane:.3f} mm.",
        f"Orientations: MuJoCo collision scan in {step:g} deg steps (flexion every "
        f"{flexion_step:g} deg, clearance {clearance:g} mm), the last collision-free angle:",
    ]
    for f in fingers:
        if f.scan is None:
            lines.append(f"  {f.name}: reference, {f.inclination_deg:g} deg")
        else:
            first = f.scan.first_collision_deg
            lines.append(
                f"  {f.name}: {f.inclination_deg:g} deg (vs {f.scan.neighbour}; first collision "
                + ("none found" if first is None else f"at {first:g} deg")
                + ")"
            )
    lines.append(
        f"Thumb ({thumb}), palm, materials, actuators, joints: from {base.name} ({base.source})."
    )
    return lines
