"""The spec's frozen dataclasses: a hand, its fingers, thumb, palm, materials, actuators and
joint dynamics, in the paper's units ([mm], [deg], [kg/m^3], [g], [N m])."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

from mjhand.errors import SpecError
from mjhand.names import FINGERS

# Sanity bounds: they catch unit slips (metres typed as millimetres) and typos, not designs.
MAX_LENGTH_MM = 1000.0
"""The largest length or coordinate a spec accepts [mm]."""


@dataclass(frozen=True)
class ThumbBase:
    """Where the thumb stands on the palm: its CMC joint in the hand frame [mm] and its
    rotation about the hand z axis [deg]. A spec keeps it as ``thumb.base_mm`` and
    ``thumb.theta_z_deg`` (:attr:`ThumbSpec.base`); a search candidate, the Kapandji result
    and the design summary carry it as this, written as :meth:`as_dict`."""

    x_mm: float
    y_mm: float
    z_mm: float
    theta_deg: float

    def __iter__(self):
        """x, y, z, theta: ``spec.with_thumb_base(*base)``."""
        return iter((self.x_mm, self.y_mm, self.z_mm, self.theta_deg))

    def as_dict(self) -> dict[str, float]:
        """``x_mm``, ``y_mm``, ``z_mm``, ``theta_deg``, as floats (the JSON's keys)."""
        return {
            "x_mm": float(self.x_mm),
            "y_mm": float(self.y_mm),
            "z_mm": float(self.z_mm),
            "theta_deg": float(self.theta_deg),
        }


class Range(NamedTuple):
    """A closed joint range in [deg]."""

    lo: float
    hi: float


class FingerLinks(NamedTuple):
    proximal: float
    middle: float
    distal: float


class FingerRanges(NamedTuple):
    mcp: Range
    pip: Range
    dip: Range


class FingerCoupling(NamedTuple):
    """Transmission ratios: q_pip = pip * q_mcp, q_dip = dip * q_mcp."""

    pip: float
    dip: float


class ThumbLinks(NamedTuple):
    metacarpal: float
    proximal: float
    distal: float


class ThumbRanges(NamedTuple):
    cmc_abd: Range
    cmc_flex: Range
    mcp: Range
    ip: Range


class ThumbAxes(NamedTuple):
    """Unit joint axes in the thumb base frame at the zero pose."""

    cmc_abd: tuple[float, float, float]
    cmc_flex: tuple[float, float, float]
    mcp: tuple[float, float, float]
    ip: tuple[float, float, float]


@dataclass(frozen=True)
class FingerSpec:
    """One finger: 3 parallel hinges (MCP, PIP, DIP) coupled to the MCP.

    Attributes:
        name: one of ``index, middle, ring, little``.
        base_mm: MCP joint position in the hand frame [mm].
        orientation_deg: rotation of the finger base about the hand z axis [deg].
        length_mm: link lengths joint to joint; the distal one joint to fingertip [mm].
        width_mm: link widths, the diameters of their collision capsules [mm].
        range_deg: joint ranges [deg].
        coupling: PIP and DIP transmission ratios to the MCP.
    """

    name: str
    base_mm: tuple[float, float, float]
    orientation_deg: float
    length_mm: FingerLinks
    width_mm: FingerLinks
    range_deg: FingerRanges
    coupling: FingerCoupling


@dataclass(frozen=True)
class ThumbSpec:
    """The thumb: 4 joints, 3 DoFs (CMC abduction and flexion, MCP with the IP coupled).

    Attributes:
        base_mm: CMC joint position in the hand frame [mm].
        theta_z_deg: rotation of the thumb base about the hand z axis [deg].
        length_mm: metacarpal, proximal and distal lengths (distal: joint to tip) [mm].
        width_mm: link widths [mm].
        range_deg: joint ranges [deg].
        coupling_ip: IP transmission ratio to the MCP (through a tendon).
        axis: joint axes in the thumb base frame at the zero pose (unit vectors).
        pulp_deg: where the thumb's contact point (its pulp) sits on the distal end cap:
            the angle from the cap's palmar side toward the tip [deg] (0: the middle of the
            pad's side, 90: the very tip).
        cmc_order: which CMC hinge is nearer the wrist, one of
            :data:`~mjhand.names.CMC_ORDERS` (``abd_flex``: the abduction hinge carries the
            flexion hinge, as in the paper's figure; ``flex_abd``: the other way).
    """

    base_mm: tuple[float, float, float]
    theta_z_deg: float
    length_mm: ThumbLinks
    width_mm: ThumbLinks
    range_deg: ThumbRanges
    coupling_ip: float
    axis: ThumbAxes
    pulp_deg: float
    cmc_order: str = "abd_flex"

    @property
    def base(self) -> ThumbBase:
        """``base_mm`` and ``theta_z_deg`` as one value."""
        x, y, z = (float(v) for v in self.base_mm)
        return ThumbBase(x, y, z, float(self.theta_z_deg))


@dataclass(frozen=True)
class PalmSpec:
    """Palm shape.

    Attributes:
        clearance_mm: gap between the palmar face and the plane where the fully flexed
            fingertips land, or the lowest MCP's palmar surface where that is higher [mm].
        dorsal_mm: height of the dorsal face above the finger base plane z = 0 [mm].
        web_clearance_mm: how far the palm keeps from the extended thumb's proximal and
            distal links, the first web space (:mod:`mjhand.model.palm`) [mm].
    """

    clearance_mm: float
    dorsal_mm: float
    web_clearance_mm: float = 1.5


@dataclass(frozen=True)
class MaterialSpec:
    """Densities [kg/m^3] and lumped masses [g]."""

    link_density_kg_m3: float
    palm_density_kg_m3: float
    electronics_mass_g: float


@dataclass(frozen=True)
class ActuatorSpec:
    """Motors: one per DoF, carried in the palm.

    Attributes:
        mass_g: mass of one motor [g].
        force_limit_nm: torque limit per actuator [N m], keyed by actuator name.
        kp_nm_per_rad: position servo stiffness [N m / rad].
    """

    mass_g: float
    force_limit_nm: Mapping[str, float]
    kp_nm_per_rad: float


@dataclass(frozen=True)
class JointSpec:
    """Joint dynamics shared by all 16 hinges."""

    armature_kg_m2: float
    damping_nms_per_rad: float


@dataclass(frozen=True)
class HandSpec:
    """A whole hand. ``source`` says where it was read from (a path or the built-in name),
    ``builtin`` which shipped spec, when :func:`~mjhand.spec.builtin_spec` read it."""

    name: str
    description: str
    fingers: tuple[FingerSpec, ...]
    thumb: ThumbSpec
    palm: PalmSpec
    materials: MaterialSpec
    actuators: ActuatorSpec
    joints: JointSpec
    source: str
    builtin: str | None = dataclasses.field(default=None, compare=False)
    """The name of the shipped spec it was read from, else None. Where it came from, not what
    it is: two specs of the same text and ``source`` are equal whichever way they were read."""

    def finger(self, name: str) -> FingerSpec:
        """The finger called ``name``."""
        for finger in self.fingers:
            if finger.name == name:
                return finger
        raise SpecError(f"finger {name!r} does not exist; accepted: {', '.join(FINGERS)}")

    def with_thumb_base(
        self, x_mm: float, y_mm: float, z_mm: float, theta_z_deg: float
    ) -> HandSpec:
        """The same hand with another thumb base [mm] and orientation [deg]."""
        values = {"x": x_mm, "y": y_mm, "z": z_mm, "theta_z": theta_z_deg}
        for key, value in values.items():
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise SpecError(f"thumb base {key} = {value!r}: expected a finite number")
        if abs(theta_z_deg) > 180.0:
            raise SpecError(f"thumb base theta_z = {theta_z_deg!r}: accepted -180..180 deg")
        for key in ("x", "y", "z"):
            if abs(values[key]) > MAX_LENGTH_MM:
                raise SpecError(
                    f"thumb base {key} = {values[key]!r}: accepted -{MAX_LENGTH_MM:g}.."
                    f"{MAX_LENGTH_MM:g} mm"
                )
        thumb = dataclasses.replace(
            self.thumb, base_mm=(float(x_mm), float(y_mm), float(z_mm)), theta_z_deg=theta_z_deg
        )
        return dataclasses.replace(self, thumb=thumb)
