"""The hand's geometry in SI units, derived once from a :class:`~mjhand.spec.HandSpec`.

Both the MJCF generator (:mod:`mjhand.model.mjcf`) and the analytic kinematics
(:mod:`mjhand.model.kinematics`) read this description, so the model and the numpy forward
kinematics cannot disagree about where a joint or a site is. Lengths in [m], angles in [rad].

Each finger is a chain of three bodies (proximal, middle, distal) whose hinge sits at the
body origin; each link points along its body's x axis. The thumb's metacarpal body carries
two hinges (CMC abduction, then CMC flexion), its proximal and distal one each.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal

import numpy as np

from mjhand.model.palm import PalmPiece, column_fronts, palm_pieces
from mjhand.names import ACTUATOR_NAMES, FINGER_JOINTS, FINGER_LINKS, THUMB_JOINTS, THUMB_LINKS
from mjhand.spec import FingerSpec, HandSpec
from mjhand.units import kg_from_g, m_from_mm, rad_from_deg

# The hand frame in the world: the wrist 0.1 m above the floor, the fingers pointing up
# (hand x -> world z), the thumb side toward world x and the palm facing world -y, where a
# person facing the robot stands.
MOUNT_POS = np.array([0.0, 0.0, 0.1])
MOUNT_ROT = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])

FINGER_AXIS = np.array([0.0, 1.0, 0.0])
"""Finger hinge axis in the finger frame: positive angles flex toward the palmar side -z."""


@dataclass(frozen=True)
class Joint:
    name: str
    axis: np.ndarray
    """Unit axis in the body frame."""
    range: tuple[float, float]
    """[rad]"""


@dataclass(frozen=True)
class Site:
    name: str
    pos: np.ndarray
    """Position in the body frame [m]."""


@dataclass(frozen=True)
class Link:
    """One rigid link: a body whose joints sit at its origin and whose axis is its x axis."""

    body: str
    pos: np.ndarray
    """Body origin in the parent body frame [m]."""
    rot: np.ndarray
    """Body orientation in the parent body frame (3x3)."""
    joints: tuple[Joint, ...]
    length: float
    """Joint to next joint, or joint to tip for the last link [m]."""
    radius: float
    """Collision capsule radius: half the link width [m]."""
    capsule_end: float
    """The capsule axis runs from the origin to this point on x [m]."""
    palmar: np.ndarray
    """Unit vector in the body frame toward the flexion (palmar) side."""
    sites: tuple[Site, ...]


@dataclass(frozen=True)
class Chain:
    name: str
    """``index``, ``middle``, ``ring``, ``little`` or ``thumb``."""
    links: tuple[Link, ...]
    """From the base to the tip; the first link's parent is the palm."""

    @property
    def joints(self) -> tuple[Joint, ...]:
        return tuple(joint for link in self.links for joint in link.joints)

    def in_base_frame(self) -> Chain:
        """The same chain with its base at the origin, unturned: positions in its base frame."""
        base = replace(self.links[0], pos=np.zeros(3), rot=np.eye(3))
        return replace(self, links=(base, *self.links[1:]))

    def site(self, name: str) -> tuple[int, np.ndarray]:
        """(index of the link that carries site ``name``, its position in that link [m])."""
        for k, link in enumerate(self.links):
            for s in link.sites:
                if s.name == name:
                    return k, s.pos
        raise KeyError(name)


@dataclass(frozen=True)
class Coupling:
    """``follower = ratio * leader``, held by a joint equality or by a tendon equality."""

    follower: str
    leader: str
    ratio: float
    kind: Literal["joint", "tendon"]


@dataclass(frozen=True)
class Actuator:
    name: str
    joint: str
    range: tuple[float, float]
    """Control range = the joint's range [rad]."""
    force_limit: float
    """[N m]"""
    kp: float
    """[N m / rad]"""


@dataclass(frozen=True)
class LumpedMass:
    """A mass carried inside the palm (motors, electronics), as a box of that mass."""

    name: str
    center: np.ndarray
    half: np.ndarray
    mass: float
    """[kg]"""


@dataclass(frozen=True)
class HandGeometry:
    spec: HandSpec
    chains: tuple[Chain, ...]
    couplings: tuple[Coupling, ...]
    actuators: tuple[Actuator, ...]
    palm: tuple[PalmPiece, ...]
    """The palm's convex prisms, with the first web space cut (:mod:`mjhand.model.palm`)."""
    lumped_masses: tuple[LumpedMass, ...]
    flexed_tops: dict[str, float]
    """Per finger, the highest z of its middle and distal links fully flexed [m]."""
    fingertip_plane: float
    """z of the plane where the fully flexed fingertips land (highest of the four) [m]."""
    palm_face: float
    """z of the palm's palmar face [m]: the clearance above the fingertip plane (curled
    fingers clear the palm) or above the lowest MCP's palmar surface (every MCP target stands
    out of the palm), whichever is higher."""
    palm_sites: tuple[Site, ...]
    """``palm_center`` (middle of the palmar face) and ``palm_crease_target`` (the distal
    palmar crease, Kapandji position 10: on the palmar face between the ring and little
    columns, one little-finger width behind the little MCP)."""

    @cached_property
    def joints(self) -> tuple[Joint, ...]:
        """All 16 hinges in qpos order."""
        return tuple(joint for chain in self.chains for joint in chain.joints)

    @cached_property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(joint.name for joint in self.joints)

    @cached_property
    def site_names(self) -> tuple[str, ...]:
        return tuple(
            site.name for chain in self.chains for link in chain.links for site in link.sites
        )

    def chain(self, name: str) -> Chain:
        for chain in self.chains:
            if chain.name == name:
                return chain
        raise KeyError(name)


def rot_z(angle: float) -> np.ndarray:
    """Rotation about z by ``angle`` [rad]."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def hand_geometry(spec: HandSpec) -> HandGeometry:
    """Derive the SI geometry of ``spec``."""
    chains = (*(_finger_chain(f) for f in spec.fingers), _thumb_chain(spec))
    couplings = []
    for finger in spec.fingers:
        for joint, ratio in zip(FINGER_JOINTS[1:], finger.coupling, strict=True):
            couplings.append(
                Coupling(f"{finger.name}_{joint}", f"{finger.name}_mcp", ratio, "joint")
            )
    couplings.append(Coupling("thumb_ip", "thumb_mcp", spec.thumb.coupling_ip, "tendon"))

    joint_ranges = {j.name: j.range for c in chains for j in c.joints}
    actuated = [f"{f.name}_mcp" for f in spec.fingers] + ["thumb_cmc_abd", "thumb_cmc_flex"]
    actuated.append("thumb_mcp")
    actuators = tuple(
        Actuator(
            name=name,
            joint=joint,
            range=joint_ranges[joint],
            force_limit=spec.actuators.force_limit_nm[name],
            kp=spec.actuators.kp_nm_per_rad,
        )
        for name, joint in zip(ACTUATOR_NAMES, actuated, strict=True)
    )

    tops = {f.name: _flexed_top(f) for f in spec.fingers}
    plane = max(tops.values())
    clearance = m_from_mm(spec.palm.clearance_mm)
    bottom = max(plane, _lowest_mcp_surface(spec)) + clearance
    top = m_from_mm(spec.palm.dorsal_mm)
    pieces = palm_pieces(spec, chains[-1], bottom, top)
    return HandGeometry(
        spec=spec,
        chains=chains,
        couplings=tuple(couplings),
        actuators=actuators,
        palm=pieces,
        lumped_masses=_lumped_masses(spec, pieces, bottom, top),
        flexed_tops=tops,
        fingertip_plane=plane,
        palm_face=bottom,
        palm_sites=_palm_sites(spec, pieces, bottom),
    )


def _finger_chain(finger: FingerSpec) -> Chain:
    lengths = m_from_mm(np.array(finger.length_mm))
    radii = m_from_mm(np.array(finger.width_mm)) / 2.0
    palmar = _palmar(FINGER_AXIS)
    joints = []
    for k, joint in enumerate(FINGER_JOINTS):
        ranges = tuple(rad_from_deg(np.array(finger.range_deg[k])))
        joints.append((Joint(f"{finger.name}_{joint}", FINGER_AXIS.copy(), ranges),))
    # The MCP target: the palmar surface over the MCP axis. The PIP and DIP targets are the
    # joints' creases, which move with the flexion: mjhand.metrics.targets computes them.
    sites: list[list[Site]] = [[Site(f"{finger.name}_mcp_target", palmar * radii[0])], [], []]
    pad = np.array([lengths[2] - radii[2], 0.0, 0.0])
    sites[2].append(Site(f"{finger.name}_tip_target", pad + palmar * radii[2]))
    sites[2].append(Site(f"{finger.name}_tip", np.array([lengths[2], 0.0, 0.0])))
    # The nail: the dorsal side of the fingertip, opposite the pad (a place the thumb's pad
    # cannot reach without passing through the finger).
    sites[2].append(Site(f"{finger.name}_nail", pad - palmar * radii[2]))
    if finger.name == "index":
        # Kapandji positions 1 and 2: the radial (thumb) side, +y, of the middle and distal
        # phalanges, halfway along each.
        lateral = np.array([0.0, 1.0, 0.0])
        sites[1].append(
            Site("index_middle_lateral_target", lengths[1] / 2 * _X + lateral * radii[1])
        )
        sites[2].append(Site("index_distal_lateral_target", pad / 2 + lateral * radii[2]))
    return _serial_chain(
        finger.name,
        finger.base_mm,
        finger.orientation_deg,
        FINGER_LINKS,
        lengths,
        radii,
        joints,
        sites,
    )


def _thumb_chain(spec: HandSpec) -> Chain:
    thumb = spec.thumb
    lengths = m_from_mm(np.array(thumb.length_mm))
    radii = m_from_mm(np.array(thumb.width_mm)) / 2.0
    joint = {
        name: Joint(f"thumb_{name}", np.array(axis), tuple(rad_from_deg(np.array(limits))))
        for name, axis, limits in zip(THUMB_JOINTS, thumb.axis, thumb.range_deg, strict=True)
    }
    cmc = (joint["cmc_abd"], joint["cmc_flex"])
    joints = [cmc if thumb.cmc_order == "abd_flex" else cmc[::-1], (joint["mcp"],), (joint["ip"],)]
    palmar = _palmar(joint["ip"].axis)
    cap = np.array([lengths[2] - radii[2], 0.0, 0.0])
    sites = [
        [],
        [],
        [
            Site("thumb_pulp", cap + radii[2] * pulp_direction(palmar, thumb.pulp_deg)),
            Site("thumb_tip", lengths[2] * _X),
        ],
    ]
    return _serial_chain(
        "thumb", thumb.base_mm, thumb.theta_z_deg, THUMB_LINKS, lengths, radii, joints, sites
    )


_X = np.array([1.0, 0.0, 0.0])


def pulp_direction(palmar: np.ndarray, pulp_deg: float) -> np.ndarray:
    """From the distal end cap's centre toward the pulp: ``pulp_deg`` from ``palmar`` to x."""
    angle = rad_from_deg(pulp_deg)
    return math.cos(angle) * palmar + math.sin(angle) * _X


def _palmar(flexion_axis: np.ndarray) -> np.ndarray:
    """The side a link flexes toward: perpendicular to the link (x) and its flexion axis."""
    palmar = np.cross(flexion_axis, _X)
    return palmar / np.linalg.norm(palmar)


def _serial_chain(
    name: str,
    base_mm: tuple[float, float, float],
    theta_z_deg: float,
    link_names: tuple[str, ...],
    lengths: np.ndarray,
    radii: np.ndarray,
    joints: Sequence[tuple[Joint, ...]],
    sites: list[list[Site]],
) -> Chain:
    """Links along x, each hinged at its origin; the base turned about the hand z axis.

    The last link's capsule stops one radius short so its surface ends at the tip.
    """
    links = []
    for k, link in enumerate(link_names):
        last = k == len(link_names) - 1
        links.append(
            Link(
                body=f"{name}_{link}",
                pos=m_from_mm(np.array(base_mm)) if k == 0 else lengths[k - 1] * _X,
                rot=rot_z(rad_from_deg(theta_z_deg)) if k == 0 else np.eye(3),
                joints=joints[k],
                length=float(lengths[k]),
                radius=float(radii[k]),
                capsule_end=float(lengths[k] - radii[k] if last else lengths[k]),
                palmar=_palmar(joints[k][-1].axis),
                sites=tuple(sites[k]),
            )
        )
    return Chain(name, tuple(links))


def _lowest_mcp_surface(spec: HandSpec) -> float:
    """z of the lowest palmar surface of a finger's MCP (its base minus the proximal
    radius) [m]: the palmar face stays above it, so every MCP target stands out of the palm,
    even one behind its neighbour's column front (a little finger set back and low)."""
    return min(m_from_mm(f.base_mm[2] - f.width_mm.proximal / 2.0) for f in spec.fingers)


def _flexed_top(finger: FingerSpec) -> float:
    """Highest z of the middle and distal capsules of ``finger`` fully flexed [m].

    The finger is planar in its own x-z plane: that is where its tip lands on the palm.
    """
    lengths = m_from_mm(np.array(finger.length_mm))
    radii = m_from_mm(np.array(finger.width_mm)) / 2.0
    q_mcp = rad_from_deg(finger.range_deg.mcp.hi)
    angles = np.cumsum([q_mcp, finger.coupling.pip * q_mcp, finger.coupling.dip * q_mcp])
    z = m_from_mm(finger.base_mm[2])
    ends = [z]
    for length, angle in zip((lengths[0], lengths[1], lengths[2] - radii[2]), angles, strict=True):
        z = z - length * math.sin(angle)
        ends.append(z)
    # ends: MCP, PIP, DIP, distal capsule end. Middle capsule PIP..DIP, distal DIP..end.
    return max(max(ends[1], ends[2]) + radii[1], max(ends[2], ends[3]) + radii[2])


def _palm_sites(spec: HandSpec, pieces: tuple[PalmPiece, ...], face: float) -> tuple[Site, ...]:
    lo = np.min([p.lo for p in pieces], axis=0)
    hi = np.max([p.hi for p in pieces], axis=0)
    center = np.array([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, face])
    ring, little = spec.finger("ring"), spec.finger("little")
    crease = np.array(
        [
            m_from_mm(little.base_mm[0] - little.width_mm.proximal),
            m_from_mm((ring.base_mm[1] + little.base_mm[1]) / 2.0),
            face,
        ]
    )
    return (Site("palm_center", center), Site("palm_crease_target", crease))


# Pololu micro metal gearmotor body: 10 x 12 x 26 mm (plus shaft), lying along x.
_MOTOR_SIZE_MM = np.array([26.0, 10.0, 12.0])


def _lumped_masses(
    spec: HandSpec, pieces: tuple[PalmPiece, ...], bottom: float, top: float
) -> tuple[LumpedMass, ...]:
    """Motors in two rows across the palm, the electronics board above them.

    Four finger motors side by side behind the finger bases, the three thumb motors in a
    row nearer the wrist; each row is a box with the row's total mass.
    """
    motor = m_from_mm(_MOTOR_SIZE_MM)
    mass = kg_from_g(spec.actuators.mass_g)
    x_front = min(column_fronts(pieces).values())
    y_mid = (max(p.hi[1] for p in pieces) + min(p.lo[1] for p in pieces)) / 2
    z_mid = (bottom + top) / 2.0
    rows = (("motors_fingers", 4, x_front - motor[0] / 2.0), ("motors_thumb", 3, motor[0] / 2.0))
    masses = [
        LumpedMass(
            name,
            np.array([x, y_mid, z_mid]),
            np.array([motor[0], count * motor[1], motor[2]]) / 2.0,
            count * mass,
        )
        for name, count, x in rows
    ]
    masses.append(
        LumpedMass(
            "electronics",
            np.array([x_front / 2.0, y_mid, top - m_from_mm(2.0)]),
            np.array([x_front / 2.0 * 0.8, m_from_mm(20.0), m_from_mm(1.0)]),
            kg_from_g(spec.materials.electronics_mass_g),
        )
    )
    return tuple(masses)
