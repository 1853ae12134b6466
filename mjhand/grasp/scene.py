"""The grasp scene: the hand, the object, its support, the mocap wrist and the cameras.

:func:`build_scene` composes the hand and the object with ``dm_control.mjcf``: the hand is
attached to a free body welded to a mocap body (the robot's wrist), the object gets a free
joint, and a pedestal under the object (``support = "table"``) or a weld to the world that
is released once the hand has closed (``support = "fixture"``) holds it at first. A
scenario with a ``[pinch]`` is first made concrete on the hand (:func:`resolve_pinch`), one
with a ``[power]`` grasp too (:func:`mjhand.grasp.power.resolve_power`).
:class:`Scene` is the compiled model and the ids the protocol needs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import mujoco
import numpy as np
from dm_control import mjcf

from mjhand.grasp.hook import resolve_hook
from mjhand.grasp.objects import object_extent, object_xml
from mjhand.grasp.pinch.pads import Pinch
from mjhand.grasp.pinch.precision import solve_pinch
from mjhand.grasp.power import resolve_power
from mjhand.grasp.scenario import Scenario
from mjhand.grasp.timeline import LIFT_HEIGHT
from mjhand.hand import PreparedHand
from mjhand.model import HandModel
from mjhand.model.geometry import HandGeometry
from mjhand.model.kinematics import expand_actuated
from mjhand.model.scene import GRASP_BACKDROP, add_backdrop
from mjhand.names import ACTUATOR_NAMES

# Contact parameters of the hand in the grasp scenes.

PAD_FRICTION = 1.0
"""Sliding friction of the distal links (the fingertip and thumb pads): silicone rubber on
aluminium or glass is about 1. MuJoCo uses the larger friction of two geoms in contact."""
HAND_SOLREF = (0.005, 1.0)
"""Every hand collision geom: a 5 ms, critically damped contact, as stiff as the objects'
(MuJoCo averages the two), 2.5x the timestep; a few tenths of a mm of penetration under
load, about what a rubber pad gives."""
TABLE_FRICTION = 0.4
"""The pedestal a table-supported object stands on (painted wood or laminate)."""
MOCAP_WELD_SOLREF = (0.01, 1.0)
"""The weld from the mocap wrist to the hand's free base: a stiff arm, 10 ms."""
FIXTURE_SOLREF = (0.01, 1.0)

IMPRATIO = 100
"""Friction-to-normal impedance ratio of the grasp scenes. The hand's own 10 lets a held can
creep out of the grasp at about 1.3 mm/s under a constant load (MuJoCo's soft friction, not
physics); at 100 the creep is gone (below 0.1 mm/s) and the step costs little more."""

SUPPORT_HEIGHT = 0.10
"""Height of the object's lowest point at the start: the pedestal's top [m]."""
_PREFIX = "hand/"
_OBJECT_PREFIX = "object/"


@dataclass
class Scene:
    """A compiled grasp scene and the ids the check needs."""

    model: mujoco.MjModel
    scenario: Scenario
    hand: HandModel | PreparedHand
    p_world_grasp: np.ndarray
    """Wrist (hand frame origin) at the grasp [m]."""
    object_body: int
    palm_body: int
    object_geoms: frozenset[int]
    support_geoms: frozenset[int]
    """The pedestal and the floor."""
    chain_of_geom: dict[int, str]
    """Hand collision geom id -> chain name (``index`` .. ``thumb``, ``palm``)."""
    thumb_link_of_geom: dict[int, tuple[int, str, np.ndarray]]
    """Thumb collision geom id -> (body id, link body name, the link's palmar direction in
    its body frame)."""
    fixture: int | None
    """Equality id of the fixture weld, if any."""
    force_limits: np.ndarray
    """The spec's force limits [N m], in actuator order."""
    qpos_start: np.ndarray
    pinch: Pinch | None = None
    """The pinch solved on this hand, for a scenario with ``[pinch]``."""
    targets: tuple[np.ndarray, np.ndarray] | None = None
    """The preshape and close controls of every actuator of ``model`` [rad], for a hand
    whose actuators are not mjhand's seven (a described hand,
    :func:`mjhand.grasp.described.build_described_scene`); ``None``: the scenario's
    ``preshape`` and ``close`` by :data:`~mjhand.names.ACTUATOR_NAMES`."""
    link_frames: dict[int, np.ndarray] | None = None
    """Thumb collision geom id -> the rotation from its link's frame (x along the link) to
    its body's frame, for a hand whose bodies do not run along x (``None``: they do)."""


def resolve_pinch(s: Scenario, geometry: HandGeometry) -> tuple[Scenario, Pinch | None]:
    """The scenario made concrete on the hand ``geometry``: its pinch solved, the object's
    centre (and a tripod's pen orientation) and the pads' actuator targets filled in
    (offsets clipped to the ranges)."""
    if s.pinch is None:
        return s, None
    plan = s.pinch
    pinch = solve_pinch(geometry, plan.pads, plan.gap, s.close, plan.length)
    ranges = {a.name: a.range for a in geometry.actuators}

    def offset(targets: dict[str, float], offsets: dict[str, float]) -> dict[str, float]:
        moved = {a: float(np.clip(v + offsets[a], *ranges[a])) for a, v in pinch.targets.items()}
        return {a: {**targets, **moved}[a] for a in ACTUATOR_NAMES}

    resolved = replace(
        s,
        p_hand_object=pinch.centre,
        R_hand_object=s.R_hand_object if pinch.R_hand_object is None else pinch.R_hand_object,
        preshape=offset(s.preshape, plan.preshape),
        close=offset(s.close, plan.close),
        pinch=None,
    )
    return resolved, pinch


def build_scene(
    hand: HandModel, scenario: Scenario, friction: float | None = None, with_object: bool = True
) -> Scene:
    """Compose hand, object, support, mocap wrist and cameras; compile.

    Args:
        hand: the generated hand.
        scenario: the grasp.
        friction: if given, the sliding friction of every hand and object geom (MuJoCo uses
            the larger of two), overriding :data:`PAD_FRICTION` and the objects' values.
        with_object: ``False`` leaves the object out (a negative control).
    """
    s, pinch = resolve_pinch(resolve_hook(resolve_power(scenario, hand), hand), hand.geometry)

    def attach_hand(arena: mjcf.RootElement, p_world_start: np.ndarray, xyaxes) -> None:
        hand_root = mjcf.from_xml_string(hand.hand_xml, escape_separators=True)
        hand_root.model = _PREFIX[:-1]
        hand_root.option.impratio = IMPRATIO
        palm = hand_root.find("body", "palm")
        palm.pos = [0.0, 0.0, 0.0]
        palm.xyaxes = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        for key in list(hand_root.keyframe.all_children()):
            key.remove()
        for geom in hand_root.find_all("geom"):
            if geom.name and geom.name.endswith("_collision"):
                geom.solref = list(HAND_SOLREF)
                if geom.name.endswith("distal_collision"):
                    geom.friction = [PAD_FRICTION, 0.005, 0.0001]
                if friction is not None:
                    geom.friction = [friction, 0.005, 0.0001]
        wrist = arena.attach(hand_root)
        wrist.pos = p_world_start
        wrist.xyaxes = xyaxes
        wrist.add("freejoint", name="wrist")
        arena.equality.add(
            "weld", name="wrist", body1="wrist_mocap", body2=wrist, solref=list(MOCAP_WELD_SOLREF)
        )

    timestep = hand.compile(scene=False).opt.timestep
    arena, p_world_grasp = compose_arena(s, timestep, friction, with_object, attach_hand)
    model = mujoco.MjModel.from_xml_string(arena.to_xml_string(), arena.get_assets())
    return replace(_scene(model, hand, s, p_world_grasp, with_object), pinch=pinch)


def compose_arena(
    s: Scenario,
    timestep: float,
    friction: float | None,
    with_object: bool,
    attach_hand: Callable[[mjcf.RootElement, np.ndarray, np.ndarray], None],
) -> tuple[mjcf.RootElement, np.ndarray]:
    """The arena of scenario ``s`` (a concrete one: its object pose known): the backdrop,
    the mocap wrist ``wrist_mocap`` at the start pose, the object (``with_object``) on its
    support, the cameras. ``attach_hand(arena, p_world_start, xyaxes)`` puts the hand in
    (its frame at the mocap's pose, welded to it); it may do nothing, the caller attaching
    the hand after compiling the arena some other way. Returns the arena and the wrist
    position at the grasp [m]."""
    arena = mjcf.RootElement(model=f"grasp_{s.name}")
    arena.compiler.angle = "radian"
    arena.compiler.autolimits = True
    arena.option.timestep = timestep
    arena.option.integrator = "implicitfast"
    arena.option.cone = "elliptic"
    arena.option.impratio = IMPRATIO
    add_backdrop(arena, GRASP_BACKDROP)
    arena.visual.map.znear = 0.01
    arena.asset.add("material", name="table", rgba=[0.55, 0.42, 0.3, 1.0])

    # The object's pose at the grasp decides the world placement: its lowest point sits at
    # SUPPORT_HEIGHT, above the world origin.
    obj = mjcf.from_xml_string(object_xml(s.object))
    obj.model = "object"
    R_world_object = s.R_world_hand @ s.R_hand_object
    lo, hi = object_extent(obj, R_world_object)
    p_world_object = np.array([0.0, 0.0, SUPPORT_HEIGHT - lo[2]])
    p_world_grasp = p_world_object - s.R_world_hand @ s.p_hand_object
    p_world_start = p_world_grasp + s.R_world_hand @ s.start_offset

    xyaxes = np.concatenate([s.R_world_hand[:, 0], s.R_world_hand[:, 1]])
    mocap = arena.worldbody.add(
        "body", name="wrist_mocap", mocap=True, pos=p_world_start, xyaxes=xyaxes
    )
    attach_hand(arena, p_world_start, xyaxes)

    if with_object:
        if friction is not None:
            for geom in obj.find_all("geom"):
                geom.friction = [friction, 0.005, 0.0001]
        frame = arena.attach(obj)
        frame.pos = p_world_object
        frame.xyaxes = np.concatenate([R_world_object[:, 0], R_world_object[:, 1]])
        frame.add("freejoint", name="free")
        if s.support == "fixture":
            arena.equality.add(
                "weld",
                name="fixture",
                body1=obj.find("body", "object"),
                solref=list(FIXTURE_SOLREF),
            )
    if s.support == "table":
        margin = 0.01
        half = [(hi[0] - lo[0]) / 2 + margin, (hi[1] - lo[1]) / 2 + margin, SUPPORT_HEIGHT / 2]
        arena.worldbody.add(
            "geom",
            name="table",
            type="box",
            size=half,
            pos=[p_world_object[0] + (hi[0] + lo[0]) / 2, (hi[1] + lo[1]) / 2, SUPPORT_HEIGHT / 2],
            material="table",
            friction=[TABLE_FRICTION, 0.005, 0.0001],
            solref=list(HAND_SOLREF),
        )
    _add_cameras(arena, mocap, s, p_world_object)
    return arena, p_world_grasp


def _add_cameras(
    arena: mjcf.RootElement, mocap: mjcf.Element, s: Scenario, p_world_object: np.ndarray
) -> None:
    """``closeup`` rides on the wrist (the held object stays framed); ``overview`` is fixed
    in the world and frames the lift and the shake."""

    def look(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
        z = eye - target
        z = z / np.linalg.norm(z)
        x = np.cross([0.0, 0.0, 1.0], z)
        if np.linalg.norm(x) < 1e-6:  # looking straight down or up: image x along world x
            x = np.array([1.0, 0.0, 0.0])
        x = x / np.linalg.norm(x)
        return np.concatenate([x, np.cross(z, x)])

    if s.view is not None:
        direction = s.R_world_hand @ s.view
    else:
        # Seen from the side the palm faces, a little above and behind the fingertips.
        palmar = -s.R_world_hand[:, 2]
        side = np.cross(palmar, [0.0, 0.0, 1.0])
        side = side / (np.linalg.norm(side) or 1.0)
        direction = 0.55 * palmar + 0.7 * side + np.array([0.0, 0.0, 0.45])
    direction = direction / np.linalg.norm(direction)
    target = p_world_object
    # The closeup camera in the mocap body's frame, placed as seen at the grasp pose.
    R = s.R_world_hand
    p_grasp = p_world_object - R @ s.p_hand_object
    eye = target + 0.26 * direction
    axes = look(eye, target)
    mocap.add(
        "camera",
        name="closeup",
        pos=R.T @ (eye - p_grasp),
        xyaxes=np.concatenate([R.T @ axes[:3], R.T @ axes[3:]]),
        fovy=45,
    )
    overview_target = target + np.array([0.0, 0.0, LIFT_HEIGHT / 2])
    overview_eye = overview_target + 0.5 * direction
    arena.worldbody.add(
        "camera",
        name="overview",
        pos=overview_eye,
        xyaxes=look(overview_eye, overview_target),
        fovy=45,
    )


def _scene(
    model: mujoco.MjModel, hand: HandModel, s: Scenario, p_world_grasp: np.ndarray, has_object
) -> Scene:
    geometry = hand.geometry
    chain_of_body = {"palm": "palm"}
    link_of_body = {}
    for chain in geometry.chains:
        for link in chain.links:
            chain_of_body[link.body] = chain.name
            link_of_body[link.body] = link
    chain_of_geom = {}
    thumb_link_of_geom = {}
    for g in range(model.ngeom):
        body = model.body(model.geom_bodyid[g]).name
        if body.startswith(_PREFIX) and model.geom_contype[g]:
            name = body[len(_PREFIX) :]
            chain_of_geom[g] = chain_of_body[name]
            if chain_of_geom[g] == "thumb":
                link = link_of_body[name]
                thumb_link_of_geom[g] = (int(model.geom_bodyid[g]), name, link.palmar.copy())
    qpos = model.qpos0.copy()
    q_hand = expand_actuated(geometry, [s.preshape[a] for a in ACTUATOR_NAMES])[0]
    for name, q in zip(geometry.joint_names, q_hand, strict=True):
        qpos[model.jnt_qposadr[model.joint(_PREFIX + name).id]] = q
    limits = np.array([geometry.spec.actuators.force_limit_nm[a] for a in ACTUATOR_NAMES])
    return assemble_scene(
        model, hand, s, p_world_grasp, has_object, chain_of_geom, thumb_link_of_geom, limits, qpos
    )


def assemble_scene(
    model,
    hand,
    s,
    p_world_grasp,
    has_object,
    chain_of_geom,
    thumb_link_of_geom,
    limits,
    qpos,
    **extra,
) -> Scene:
    """The :class:`Scene` of a compiled arena ``model`` (:func:`compose_arena`) with the hand
    in it: the object's, the supports' and the fixture's ids found here, the hand's given."""
    object_body = model.body(f"{_OBJECT_PREFIX}object").id if has_object else -1
    object_geoms = frozenset(
        g for g in range(model.ngeom) if has_object and model.geom_bodyid[g] == object_body
    )
    support = {model.geom("floor").id}
    if s.support == "table":
        support.add(model.geom("table").id)
    fixture = None
    if has_object and s.support == "fixture":
        fixture = model.equality("fixture").id
    return Scene(
        model=model,
        scenario=s,
        hand=hand,
        p_world_grasp=p_world_grasp,
        object_body=object_body,
        palm_body=model.body(f"{_PREFIX}palm").id,
        object_geoms=object_geoms,
        support_geoms=frozenset(support),
        chain_of_geom=chain_of_geom,
        thumb_link_of_geom=thumb_link_of_geom,
        fixture=fixture,
        force_limits=limits,
        qpos_start=qpos,
        **extra,
    )
