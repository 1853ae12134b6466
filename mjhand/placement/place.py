"""Finger placement: the paper's "numerical tool" for the four fingers of another hand size.

Given a hand length (wrist to middle fingertip) and breadth (across the MCP joints) in [mm],
:func:`place_fingers` derives what design-method sections 3 and 4 describe:

1. **Link lengths and widths.** Middle and distal phalanges from the hand length with the
   Buchholz et al. (1992) fractions, proximal phalanges from the child table scaled by the
   length ratio; widths: the child hand's scaled by the breadth ratio. At the child hand's
   length the section 3 table is used as is. An override table wins over both
   (:func:`~mjhand.placement.links.finger_links`).
2. **Base x, y.** The middle finger's MCP at ``x = length - middle finger length`` (so the
   hand is exactly ``length`` long; with fraction-derived links this is proportional to the
   length), ``y = 0``. Each other base lies on the circle centred at its inner neighbour's
   MCP (the index's and the ring's: the middle MCP's), at a radius equal to the two
   proximal half-widths plus a gap; the chord to each next neighbour turns toward the wrist
   by the inter-finger angle ``spread_deg``, the middle finger being the apex, so that with
   equal spacings all bases lie on one arch whose neighbouring bases are ``spread_deg``
   apart seen from its centre. The gap is solved so that the bases span exactly the
   breadth (:func:`~mjhand.placement.layout.base_layout`).
3. **Base z.** Fully flexed, every fingertip lands on one plane (``z_base,i = z_plane +
   L_prox,i - L_dist,i`` for 90 deg joints coupled 1:1, the middle finger at 0;
   :func:`~mjhand.placement.layout.z_rule`).
4. **Inclination** about the hand z axis. The middle finger is the reference and stays at
   its spec orientation (0 deg, as in the paper). Walking outward from the middle, each
   finger's inclination is raised from 0 in ``inclination_step_deg`` steps, fanning it away
   from its inner neighbour, while all four fingers flex together from the bottom to the
   top of their range (sampled every ``flexion_step_deg``); MuJoCo measures the signed
   distance between the finger's collision capsules and its inner neighbour's
   (``mj_geomDistance`` on the pairs its collision filter keeps). The last collision-free
   angle is kept (:func:`~mjhand.placement.inclination.scan_inclinations`). A finger that
   already touches its neighbour at 0 deg (the little finger, once the ring has fanned out)
   is walked on until it clears, then until it collides again.

Measured for the child hand (0.1 deg steps, flexion every 0.25 deg): index +12.9, ring
-12.3, little -25.1 deg (clear from -8.2), against the paper's +7.03, -5.1, -7.27. The signs
are the paper's (fanning outward; turned inward the extended fingers meet within a few
degrees), the angles are larger: mjhand's capsules first touch when fully flexed, middle
phalanx against middle phalanx. On the paper's own bases the same scan gives +14.1, -11.2
and -23.2 (clear from -6.7). Note that the paper's bases lie at 17.0, -17.05 and -34.0 deg
seen from the wrist (x = y = 0), which suggests its "circle" was swept about the wrist; this
module follows design-method.md (a circle about the middle MCP).

The result is a :class:`~mjhand.placement.results.Placement`: a
:class:`~mjhand.spec.HandSpec` that the rest of mjhand reads (thumb, palm, materials,
actuators, joint ranges and couplings taken from a base spec), its TOML text, and the
figures found; :func:`~mjhand.placement.text.placement_table` prints them beside the paper's
table for the child hand and :func:`~mjhand.placement.text.write_placement` writes the spec.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping
from pathlib import Path
from typing import NamedTuple

from mjhand.errors import PlacementError
from mjhand.names import FINGERS
from mjhand.placement.checks import check_number, check_sizes
from mjhand.placement.inclination import scan_inclinations
from mjhand.placement.layout import DEFAULT_SPREAD_DEG, base_layout, z_rule
from mjhand.placement.links import finger_links
from mjhand.placement.measures import (
    REFERENCE_FINGER,
    SAME_MM,
    hand_breadth_mm,
    hand_length_mm,
    round_mm,
)
from mjhand.placement.results import FingerPlacement, Placement
from mjhand.placement.text import provenance_lines
from mjhand.placement.verify import verify_task
from mjhand.spec import (
    ActuatorSpec,
    FingerSpec,
    HandSpec,
    ThumbLinks,
    ThumbSpec,
    default_spec,
    parse_spec,
    spec_toml,
)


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
        length_mm: wrist to middle fingertip [mm], accepted
            :data:`~mjhand.sizes.LENGTH_RANGE_MM`.
        breadth_mm: across the MCP joints [mm], accepted
            :data:`~mjhand.sizes.BREADTH_RANGE_MM`, and ``breadth / length``
            within :data:`~mjhand.sizes.RATIO_RANGE`.
        links: override table of link lengths and widths (see
            :func:`~mjhand.placement.links.finger_links`).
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
        The placed hand and its figures; the spec compiles with
        :func:`mjhand.model.build_model` and is checked again on that model.
    """
    s = _checked(
        length_mm,
        breadth_mm,
        spread_deg,
        inclination_step_deg,
        flexion_step_deg,
        clearance_mm,
        max_inclination_deg,
        thumb,
        name,
    )
    child = default_spec()
    base = child if base is None else base
    derived = finger_links(s.length, s.breadth, links, child=child)
    fingers, gap, z, plane = _laid_out(base, derived, s)
    placed, scans = _inclined(base, fingers, thumb, s)
    figures = _figures(placed, derived, z, scans, s, child, gap, plane)
    return _written(figures, base, thumb, scans, s)


class _Settings(NamedTuple):
    """The checked sizes and scan settings of one placement, and the spec's name."""

    length: float
    breadth: float
    spread: float
    step: float
    flexion_step: float
    clearance: float
    max_incl: float
    name: str


def _checked(
    length_mm: float,
    breadth_mm: float,
    spread_deg: float,
    inclination_step_deg: float,
    flexion_step_deg: float,
    clearance_mm: float,
    max_inclination_deg: float,
    thumb: str,
    name: str | None,
) -> _Settings:
    """:func:`place_fingers`'s arguments checked, the name defaulted; PlacementError if not."""
    length, breadth = check_sizes(length_mm, breadth_mm)
    spread = check_number("spread_deg", spread_deg, 0.0, 60.0, "deg")
    step = check_number("inclination_step_deg", inclination_step_deg, 1e-3, 5.0, "deg")
    flexion_step = check_number("flexion_step_deg", flexion_step_deg, 1e-2, 10.0, "deg")
    clearance = check_number("clearance_mm", clearance_mm, 0.0, 10.0, "mm")
    max_incl = check_number("max_inclination_deg", max_inclination_deg, step, 90.0, "deg")
    if thumb not in ("scaled", "base"):
        raise PlacementError(f"place: thumb = {thumb!r}: accepted: scaled, base")
    if name is None:
        name = f"hand_{length:g}x{breadth:g}mm".replace(".", "p")
    if not (isinstance(name, str) and re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*", name)):
        raise PlacementError(
            f"place: name = {name!r}: accepted: a letter, then letters, digits or _"
        )
    return _Settings(length, breadth, spread, step, flexion_step, clearance, max_incl, name)


def _laid_out(
    base: HandSpec, derived: dict, s: _Settings
) -> tuple[dict[str, FingerSpec], float, dict[str, float], float]:
    """Steps 1 to 3: the fingers of ``base`` with the derived links, on the base arch and at
    the z rule's heights, not yet inclined; and the arch's gap, the heights and tip plane."""
    middle_length = sum(derived[REFERENCE_FINGER][0])
    middle_x = s.length - middle_length
    if middle_x <= 0.0:
        raise PlacementError(
            f"place: length_mm = {s.length:g}: shorter than the middle finger "
            f"({middle_length:g} mm); accepted: > {middle_length:g} mm with these links"
        )
    widths = {n: derived[n][1].proximal for n in FINGERS}
    xy, gap = base_layout(middle_x, widths, s.breadth, s.spread)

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
    return fingers, gap, z, plane


def _inclined(
    base: HandSpec, fingers: dict[str, FingerSpec], thumb: str, s: _Settings
) -> tuple[HandSpec, dict]:
    """Step 4: the hand with these fingers, each inclined as its scan found; and the scans."""
    unscanned = dataclasses.replace(
        base,
        name=s.name,
        thumb=_scaled_thumb(base, s.length, s.breadth) if thumb == "scaled" else base.thumb,
        fingers=tuple(fingers[n] for n in FINGERS),
        actuators=scaled_actuators(base, s.length),
        source="<placement>",
        builtin=None,
    )
    scans = scan_inclinations(
        unscanned,
        inclination_step_deg=s.step,
        flexion_step_deg=s.flexion_step,
        clearance_mm=s.clearance,
        max_inclination_deg=s.max_incl,
    )
    placed = dataclasses.replace(
        unscanned,
        fingers=tuple(
            dataclasses.replace(f, orientation_deg=scans[n].inclination_deg) if n in scans else f
            for n, f in fingers.items()
        ),
    )
    return placed, scans


def _figures(
    placed: HandSpec,
    derived: dict,
    z: dict[str, float],
    scans: dict,
    s: _Settings,
    child: HandSpec,
    gap: float,
    plane: float,
) -> Placement:
    """The figures found, with the placed spec not yet written (its comments record them)."""
    is_child = (
        abs(s.length - hand_length_mm(child)) <= SAME_MM
        and abs(s.breadth - hand_breadth_mm(child)) <= SAME_MM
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
    return Placement(
        spec=placed,
        text="",
        length_mm=s.length,
        breadth_mm=s.breadth,
        child=is_child,
        spread_deg=s.spread,
        gap_mm=gap,
        tip_plane_mm=plane,
        inclination_step_deg=s.step,
        flexion_step_deg=s.flexion_step,
        clearance_mm=s.clearance,
        fingers=finger_results,
    )


def _written(
    figures: Placement, base: HandSpec, thumb: str, scans: dict, s: _Settings
) -> Placement:
    """The placement with its spec written as TOML, read back and checked on its model."""
    description = (
        f"Fingers placed by mjhand.placement for a hand {s.length:g} mm long and "
        f"{s.breadth:g} mm broad; thumb ({thumb}), palm and materials from {base.name}"
    )
    text = spec_toml(
        dataclasses.replace(figures.spec, description=description),
        provenance_lines(figures, base, thumb),
    )
    source = f"<placement {s.length:g} x {s.breadth:g} mm>"
    spec = parse_spec(text, source=source)
    verify_task(spec, scans, s.flexion_step, s.clearance)
    return dataclasses.replace(figures, spec=spec, text=text)


def scaled_actuators(base: HandSpec, length_mm: float) -> ActuatorSpec:
    """The motors of ``base`` for a hand ``length_mm`` long: torque limits and stiffness times
    the ratio of the hand lengths, so the fingertips press as hard as ``base``'s (a link
    1.5 times as long needs 1.5 times the torque for the same force) and the error at which
    a position actuator reaches its limit stays the same."""
    along = length_mm / hand_length_mm(base)
    a = base.actuators
    return dataclasses.replace(
        a,
        force_limit_nm={k: round(v * along, 4) for k, v in a.force_limit_nm.items()},
        kp_nm_per_rad=round(a.kp_nm_per_rad * along, 4),
    )


def _scaled_thumb(base: HandSpec, length_mm: float, breadth_mm: float) -> ThumbSpec:
    """The thumb of ``base`` scaled to a hand ``length_mm`` x ``breadth_mm``."""
    along = length_mm / hand_length_mm(base)
    across = breadth_mm / hand_breadth_mm(base)
    t = base.thumb
    x, y, z = t.base_mm
    return dataclasses.replace(
        t,
        base_mm=(round_mm(x * along), round_mm(y * across), round_mm(z * across)),
        length_mm=ThumbLinks(*(round_mm(v * along) for v in t.length_mm)),
        width_mm=ThumbLinks(*(round_mm(v * across) for v in t.width_mm)),
    )
