"""MJCF generator: a :class:`~mjhand.spec.HandSpec` to a MuJoCo hand model.

The model is built with ``dm_control.mjcf`` from :func:`mjhand.model.geometry.hand_geometry`, in
metres and radians (``<compiler angle="radian"/>``), laid out like a MuJoCo Menagerie model:
one top-level default class, visual geoms in group 2 without contacts, primitive collision
geoms in group 3, sites in hidden group 4, a collision-free ``home`` keyframe (found by
:mod:`mjhand.model.home`), named cameras, and a ``scene.xml`` that includes the hand and adds
a floor, a light and a skybox.

Names are stable: joints ``<finger>_<mcp|pip|dip>`` and ``thumb_<cmc_abd|cmc_flex|mcp|ip>``,
actuators ``index, middle, ring, little, thumb_abd, thumb_flex, thumb_curl``, sites
``<finger>_<mcp|pip|dip|tip>_target``, ``<finger>_tip``, ``thumb_pulp``, ``thumb_tip``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from dm_control import mjcf

from mjhand.model.geometry import MOUNT_POS, MOUNT_ROT, Chain, HandGeometry, hand_geometry
from mjhand.model.home import home_configuration
from mjhand.model.kinematics import expand_actuated, sample_configurations, site_positions
from mjhand.model.palm import PalmPiece
from mjhand.model.scene import MODEL_BACKDROP, add_backdrop
from mjhand.spec import HandSpec
from mjhand.units import deg_from_rad, rad_from_deg

TIMESTEP = 0.002
"""Simulation timestep [s]."""

HAND_FILE = "hand.xml"
SCENE_FILE = "scene.xml"

CAMERAS = ("front", "palm", "side", "back", "perspective", "radial_up")
"""Named cameras, fixed to the palm so that they follow the hand."""

CONTACT_SITES = {
    "thumb": ("thumb_pulp",),
    **{f: (f"{f}_tip_target",) for f in ("index", "middle", "ring", "little")},
}
"""Per chain, the site its pad visual is centred on."""

_PRECISION = 10
_SITE_SIZE = 0.0015
_MATERIALS = {
    "shell": (0.92, 0.92, 0.9, 1.0),
    "palm": (0.85, 0.86, 0.88, 1.0),
    "joint": (0.25, 0.27, 0.3, 1.0),
    "pad": (0.12, 0.12, 0.13, 1.0),
}
_COLLISION_RGBA = (0.55, 0.25, 0.75, 0.4)


@dataclass(frozen=True)
class HandModel:
    """A generated hand: its geometry, its MJCF (the robot only) and its scene."""

    geometry: HandGeometry
    hand_xml: str
    scene_xml: str

    def compile(self, scene: bool = True) -> mujoco.MjModel:
        """Compile the scene (or the hand alone) into an ``MjModel``."""
        assets = {HAND_FILE: self.hand_xml.encode()}
        xml = self.scene_xml if scene else self.hand_xml
        return mujoco.MjModel.from_xml_string(xml, assets)


def build_model(spec: HandSpec) -> HandModel:
    """Generate the MJCF hand and scene of ``spec``.

    Raises :class:`~mjhand.errors.HomePoseError` when the hand has no home pose.
    """
    geometry = hand_geometry(spec)
    root = model_root(geometry)
    hand_xml = xml_text(root)
    # The home pose is found on the compiled model: it must be free of contacts there.
    home = home_configuration(geometry, mujoco.MjModel.from_xml_string(hand_xml))
    root.keyframe.add(
        "key",
        name="home",
        qpos=expand_actuated(geometry, home)[0],
        ctrl=home,
    )
    hand_xml = xml_text(root)
    return HandModel(geometry, hand_xml, scene_xml(spec.name))


def xml_text(root: mjcf.RootElement) -> str:
    return root.to_xml_string(precision=_PRECISION) + "\n"


def model_root(geometry: HandGeometry) -> mjcf.RootElement:
    """The MJCF of ``geometry`` without its home keyframe: options, default classes,
    materials, the palm and its chains, their couplings and actuators."""
    root = _options_root(geometry.spec)
    range_classes = _add_defaults(root, geometry)
    for name, rgba in _MATERIALS.items():
        root.asset.add("material", name=name, rgba=list(rgba), specular=0.3, shininess=0.4)
    palm = _add_palm(root, geometry)
    for chain in geometry.chains:
        _add_chain(palm, chain, range_classes)
        # Each chain's first link turns about a hinge at the palm's edge and overlaps it
        # there. MuJoCo does not filter that parent-child pair while the palm is welded to the
        # world, so it is excluded explicitly; no other pair is.
        root.contact.add(
            "exclude", name=f"palm_{chain.links[0].body}", body1="palm", body2=chain.links[0].body
        )
    _add_couplings(root, geometry)
    joint_classes = {j.name: range_classes[j.range] for j in geometry.joints}
    for actuator in geometry.actuators:
        root.actuator.add(
            "position",
            name=actuator.name,
            dclass=joint_classes[actuator.joint],
            joint=actuator.joint,
            forcerange=[-actuator.force_limit, actuator.force_limit],
        )
    return root


def _options_root(spec: HandSpec) -> mjcf.RootElement:
    """An empty model named after ``spec``: radians, autolimits and the solver options."""
    root = mjcf.RootElement(model=spec.name)
    root.compiler.angle = "radian"
    root.compiler.autolimits = True
    root.option.timestep = TIMESTEP
    root.option.integrator = "implicitfast"
    root.option.cone = "elliptic"
    root.option.impratio = 10
    return root


def _add_defaults(root: mjcf.RootElement, geometry: HandGeometry) -> dict[tuple[float, float], str]:
    """The default classes: the hand's, visual, collision, palm_collision, lumped_mass, and
    one per joint range; returns joint range -> its class."""
    spec = geometry.spec
    top = root.default.add("default", dclass=spec.name)
    top.joint.type = "hinge"
    top.joint.armature = spec.joints.armature_kg_m2
    top.joint.damping = spec.joints.damping_nms_per_rad
    top.geom.density = spec.materials.link_density_kg_m3
    top.site.group = 4
    top.site.size = [_SITE_SIZE]
    top.site.rgba = [1.0, 0.3, 0.1, 1.0]
    top.position.kp = spec.actuators.kp_nm_per_rad
    top.equality.solref = [0.004, 1.0]
    visual = top.add("default", dclass="visual")
    visual.geom.group = 2
    visual.geom.contype = 0
    visual.geom.conaffinity = 0
    visual.geom.density = 0
    collision = top.add("default", dclass="collision")
    collision.geom.group = 3
    collision.geom.type = "capsule"
    collision.geom.condim = 3
    collision.geom.friction = [1.0, 0.005, 0.0001]
    collision.geom.rgba = list(_COLLISION_RGBA)
    palm_collision = collision.add("default", dclass="palm_collision")
    palm_collision.geom.type = "box"
    palm_collision.geom.density = spec.materials.palm_density_kg_m3
    lumped = top.add("default", dclass="lumped_mass")
    lumped.geom.type = "box"
    lumped.geom.group = 5
    lumped.geom.contype = 0
    lumped.geom.conaffinity = 0
    lumped.geom.rgba = [0.2, 0.2, 0.8, 0.5]
    # Menagerie habit: a joint class sets the range and its actuator class the ctrlrange.
    range_classes: dict[tuple[float, float], str] = {}
    for joint in geometry.joints:
        if joint.range not in range_classes:
            lo, hi = deg_from_rad(joint.range)
            name = f"range_{lo:g}_{hi:g}"
            cls = top.add("default", dclass=name)
            cls.joint.range = list(joint.range)
            cls.position.ctrlrange = list(joint.range)
            range_classes[joint.range] = name
    return range_classes


def _add_palm(root: mjcf.RootElement, geometry: HandGeometry) -> mjcf.Element:
    """The palm body: its pieces, the wrist, lumped masses, sites and cameras."""
    spec = geometry.spec
    palm = root.worldbody.add(
        "body",
        name="palm",
        childclass=spec.name,
        pos=MOUNT_POS,
        xyaxes=np.concatenate([MOUNT_ROT[:, 0], MOUNT_ROT[:, 1]]),
    )
    for piece in geometry.palm:
        _add_palm_piece(root, palm, piece)
    lo = np.min([p.lo for p in geometry.palm], axis=0)
    hi = np.max([p.hi for p in geometry.palm], axis=0)
    wrist_radius = (hi[2] - lo[2]) / 2.0 * 1.6
    palm.add(
        "geom",
        name="wrist_visual",
        dclass="visual",
        type="cylinder",
        material="joint",
        pos=[-0.01, (lo[1] + hi[1]) / 2.0, 0.0],
        size=[wrist_radius, 0.01],
        zaxis=[1.0, 0.0, 0.0],
    )
    for lumped_mass in geometry.lumped_masses:
        palm.add(
            "geom",
            name=lumped_mass.name,
            dclass="lumped_mass",
            pos=lumped_mass.center,
            size=lumped_mass.half,
            mass=lumped_mass.mass,
        )
    for site in geometry.palm_sites:
        palm.add("site", name=site.name, pos=_clean(site.pos))
    for camera in _cameras(geometry):
        palm.add("camera", **camera)
    return palm


def _add_couplings(root: mjcf.RootElement, geometry: HandGeometry) -> None:
    """Each coupling: a joint equality, or a fixed tendon held at zero length."""
    spec = geometry.spec
    for coupling in geometry.couplings:
        if coupling.kind == "joint":
            root.equality.add(
                "joint",
                name=f"{coupling.follower}_coupling",
                dclass=spec.name,
                joint1=coupling.follower,
                joint2=coupling.leader,
                polycoef=[0.0, coupling.ratio, 0.0, 0.0, 0.0],
            )
        else:
            tendon = root.tendon.add(
                "fixed", name=f"{coupling.follower}_coupling", dclass=spec.name
            )
            tendon.add("joint", joint=coupling.leader, coef=coupling.ratio)
            tendon.add("joint", joint=coupling.follower, coef=-1.0)
            # Tendon length ratio * q_leader - q_follower held at its zero-pose value, 0.
            root.equality.add(
                "tendon",
                name=f"{coupling.follower}_coupling",
                dclass=spec.name,
                tendon1=tendon,
                polycoef=[0.0, 0.0, 0.0, 0.0, 0.0],
            )


def _add_palm_piece(root: mjcf.RootElement, palm: mjcf.Element, piece: PalmPiece) -> None:
    """A palm piece's collision and visual geoms: a box while it is a rectangle, else the
    convex mesh of its prism (MuJoCo takes the mass and inertia from the same volume)."""
    if piece.is_box:
        shape = {"type": "box", "pos": piece.center, "size": piece.half}
    else:
        mesh = root.asset.add("mesh", name=piece.name, vertex=_clean(piece.vertices).flatten())
        shape = {"type": "mesh", "mesh": mesh}
    palm.add("geom", name=f"{piece.name}_collision", dclass="palm_collision", **shape)
    palm.add("geom", name=f"{piece.name}_visual", dclass="visual", material="palm", **shape)


def _add_chain(palm: mjcf.Element, chain: Chain, range_classes: dict) -> None:
    parent = palm
    for k, link in enumerate(chain.links):
        body = parent.add("body", name=link.body, pos=_clean(link.pos))
        if not np.allclose(link.rot, np.eye(3)):
            body.xyaxes = _clean(np.concatenate([link.rot[:, 0], link.rot[:, 1]]))
        for joint in link.joints:
            body.add("joint", name=joint.name, dclass=range_classes[joint.range], axis=joint.axis)
        fromto = [0.0, 0.0, 0.0, link.capsule_end, 0.0, 0.0]
        body.add(
            "geom",
            name=f"{link.body}_collision",
            dclass="collision",
            fromto=fromto,
            size=[link.radius],
        )
        last = k == len(chain.links) - 1
        body.add(
            "geom",
            name=f"{link.body}_visual",
            dclass="visual",
            type="capsule",
            fromto=fromto,
            size=[link.radius * 0.98],
            material="shell",
        )
        # The joint's axle, drawn across the link at its origin.
        axle = link.joints[-1].axis * link.radius * 1.02
        body.add(
            "geom",
            name=f"{link.body}_axle_visual",
            dclass="visual",
            type="cylinder",
            fromto=_clean(np.concatenate([-axle, axle])),
            size=[link.radius * 0.45],
            material="joint",
        )
        if last:
            # The pad is centred on the chain's contact point: the pulp on the thumb, the
            # middle of the fingertip pad on a finger.
            contact = next(
                site.pos for site in link.sites if site.name in CONTACT_SITES[chain.name]
            )
            pad_dir = contact - np.array([link.capsule_end, 0.0, 0.0])
            pad_dir /= np.linalg.norm(pad_dir)
            pad_center = np.array([link.capsule_end, 0.0, 0.0]) + pad_dir * link.radius * 0.35
            body.add(
                "geom",
                name=f"{link.body}_pad_visual",
                dclass="visual",
                type="ellipsoid",
                pos=pad_center,
                size=[link.radius * 0.75, link.radius * 0.75, link.radius * 0.72],
                zaxis=pad_dir,
                material="pad",
            )
        for site in link.sites:
            body.add("site", name=site.name, pos=site.pos)
        parent = body


def _extent(geometry: HandGeometry) -> tuple[np.ndarray, np.ndarray]:
    """Bounding box of everything the hand can reach, in the hand frame [m].

    The sites at the zero pose and at 256 seeded random configurations, and the palm:
    a camera framing it never clips a pose.
    """
    q = np.vstack(
        [
            np.zeros(len(geometry.joint_names)),
            sample_configurations(geometry, 256, np.random.default_rng(0)),
        ]
    )
    sites = np.concatenate(list(site_positions(geometry, q).values()))
    points = np.vstack([sites, *(p.vertices for p in geometry.palm)])
    return points.min(axis=0), points.max(axis=0)


def _look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray) -> dict:
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return {"pos": _clean(eye), "xyaxes": _clean(np.concatenate([x, y]))}


def _cameras(geometry: HandGeometry) -> list[dict]:
    """Cameras framing the whole hand, in the palm frame; image up is toward the fingers."""
    lo, hi = _extent(geometry)
    center = (lo + hi) / 2.0
    size = float(np.max(hi - lo))
    fovy = 45.0
    distance = 0.55 * size / np.tan(rad_from_deg(fovy / 2.0)) + 0.02
    up = np.array([1.0, 0.0, 0.0])
    views = {
        # A person facing the robot: the palm faces them.
        "front": np.array([0.0, 0.0, -1.0]),
        # Up into the palm, from the wrist side below: where the thumb meets the fingers.
        "palm": np.array([-0.55, 0.25, -1.0]),
        # The thumb (radial) side.
        "side": np.array([0.0, 1.0, -0.05]),
        "back": np.array([0.0, 0.0, 1.0]),
        "perspective": np.array([-0.3, 1.0, -0.6]),
        # Facing the palm, turned so the radial side is up and the fingers horizontal: how
        # a person shows a thumbs-up.
        "radial_up": np.array([0.0, 0.0, -1.0]),
    }
    cameras = []
    for name in CAMERAS:
        direction = views[name] / np.linalg.norm(views[name])
        scale = 0.7 if name == "palm" else 1.0
        view_up = np.array([0.0, 1.0, 0.0]) if name == "radial_up" else up
        camera = _look_at(center + direction * distance * scale, center, view_up)
        cameras.append({"name": name, "fovy": fovy, **camera})
    return cameras


def scene_xml(
    model_name: str,
    hand_file: str = HAND_FILE,
    keyframes: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
) -> str:
    """A Menagerie-style scene that includes ``hand_file`` and adds floor, light, skybox, and
    ``keyframes`` (name -> qpos, ctrl: the gestures, so a viewer shows each from the model
    alone)."""
    root = mjcf.RootElement(model=f"{model_name} scene")
    root.statistic.center = MOUNT_POS + MOUNT_ROT @ np.array([0.06, 0.0, 0.0])
    root.statistic.extent = 0.3
    root.visual.rgba.haze = [0.15, 0.25, 0.35, 1.0]
    view = getattr(root.visual, "global")  # a Python keyword, so not root.visual.global
    view.azimuth, view.elevation = -90, -15
    view.offwidth, view.offheight = 1920, 1080
    add_backdrop(root, MODEL_BACKDROP)
    for name, (qpos, ctrl) in (keyframes or {}).items():
        root.keyframe.add("key", name=name, qpos=_clean(qpos), ctrl=_clean(ctrl))
    # mjcf cannot write an <include>; it goes first, where the hand's elements belong. The
    # root default class mjcf always writes would repeat the included hand's: it goes.
    text = xml_text(root).replace(' class="/"', "")
    text = text.replace("  <default>\n    <default/>\n  </default>\n", "")
    head, rest = text.split("\n", 1)
    return f'{head}\n  <include file="{hand_file}"/>\n{rest}'


def _clean(values: np.ndarray) -> np.ndarray:
    """Round away float noise (and negative zeros) so the MJCF reads cleanly."""
    return np.round(np.asarray(values, dtype=float), 12) + 0.0
