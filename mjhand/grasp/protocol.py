"""Grasp checks with contact physics: will the hand hold a full soda can and a smartphone?

The paper (design-method section 6) only inspected these grasps in CAD. Here each grasp is a
scenario (``mjhand/grasps/<name>.toml``) with an object (``mjhand/objects/<object>.xml``),
both data. :func:`build_scene` composes the hand and the object with ``dm_control.mjcf``:
the hand is attached to a free body welded to a mocap body (the robot's wrist), the object
gets a free joint, and a pedestal under the object (``support = "table"``) or a weld to the
world that is released once the hand has closed (``support = "fixture"``) holds it at first.

:func:`check_grasp` runs the protocol under gravity, in the world frame:

1. approach: the mocap wrist moves from ``start_offset_mm`` onto the grasp pose, the hand
   in its ``preshape``;
2. close: the actuator targets ramp to the ``close`` command, then are held (``squeeze_s``);
   a fixture is released here;
3. lift 100 mm in 1 s (minimum-jerk), hold 2 s, then shake +-20 mm at 2 Hz for 2 s along
   world x, y and z in turn.

The object's pose in the palm frame is measured at 50 Hz (:data:`CHECK_PERIOD`) from the
moment the hand carries it (the start of the lift on a table, the release of a fixture).
The check passes when that pose never moves by 5 mm or turns by 5 deg, the object never
touches the table or the floor after lift-off, and MuJoCo raises no warning. It stops at
the first failure.

At the end of the hold (or at the failure, if it comes first) the result reports the normal
force the object takes from each chain (the four fingers, the thumb, the palm), the thumb's
share of the total, and for each thumb contact the link and the side of it that presses on
the object (:func:`contact_side`): ``palmar`` is a thumb that opposes the fingers with its
pad or the palmar surface of its phalanges.

:func:`run_grasps` adds the torque margin: the smallest common scale on the actuators' force
limits at which the check still passes, found by bisection from a static estimate
(:func:`static_force_scale`: weight and shake over friction), then each actuator's own
limit bisected down from there in turn (:func:`min_torques`), in [N m], to
:data:`FORCE_SCALE_RESOLUTION` of the limits: the designer's motor requirement, a set that
holds all together.
"""

from __future__ import annotations

import contextlib
import copy
import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from mjhand import data as shipped
from mjhand.errors import MjhandError
from mjhand.grasp import quality
from mjhand.grasp.pinch import PADS, TRIPOD, Pinch, PinchError, solve_pinch
from mjhand.model import HandModel, build_model
from mjhand.model.geometry import HandGeometry
from mjhand.model.kinematics import expand_actuated
from mjhand.model.scene import GRASP_BACKDROP, add_backdrop
from mjhand.model.stability import unstable_reason
from mjhand.names import ACTUATOR_NAMES
from mjhand.spec import HandSpec
from mjhand.trajectory import min_jerk_many
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

# --------------------------------------------------------------------------------------
# The protocol. Lengths [m], times [s].

LIFT_HEIGHT = 0.100
LIFT_TIME = 1.0
HOLD_TIME = 2.0
SHAKE_AMPLITUDE = 0.020
SHAKE_FREQUENCY = 2.0
SHAKE_TIME = 2.0
SHAKE_AXES = ("x", "y", "z")
LIFT_OFF = 0.005
"""The object has left its table once it has risen this much [m]; from then on it must not
touch the table or the floor again."""
SETTLE_TIME = 0.3
"""After a fixture is released, before the lift."""

MAX_SLIP = 0.005
"""[m]"""
MAX_SLIP_DEG = 5.0

# --------------------------------------------------------------------------------------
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
FORCE_SCALE_RESOLUTION = 0.02
"""The torque bisections stop when the bracket on a force scale is no wider than this (a
fraction of the full force limit: 0.01 N m on a 0.5 N m limit). The reported minimum holds;
one resolution step below it may or may not."""

CHECK_PERIOD = 0.02
"""Slip, support contacts and MuJoCo warnings are checked every 20 ms (50 Hz), not every
step; in between, the only Python work of a step is setting its actuator targets and mocap
wrist from precomputed arrays (a few us against the step's 100 us).

The controls stay per step: held for 10 ms chunks, they turn a phone grasp on the edge
(the per-actuator minima the per-step check found) from 4.94 deg of slip to 5.0 to 5.4 deg,
a verdict changed, and sampling them 1 ms late gives 5.08 deg. The trajectory is the one
the per-step check simulated, step for step.

What the 50 Hz slip gives against a per-step one: a sample of the same trajectory, so its
maximum is a lower bound of the per-step maximum, short of it by at most the slip's change
within 10 ms of a sample. The slip follows the 2 Hz shake (25 samples a period: a sampled
sine peak is short by 1 - cos(pi / 25) = 0.8 %) and the object's creep, slow next to
10 ms. Measured on the default hand against the per-step slip of the same run: the can's
peaks (1.659 mm, 1.124 deg) and the phone's 0.785 mm are the same, its 2.157 deg 0.006 deg
short; on the edge (the phone at its per-actuator minima) 4.910 deg against 4.942.
A failure is seen at the first check past it, up to 20 ms late, so a failed run's time,
contacts and forces are those of that check. Warnings are counted by MuJoCo at every step
(``data.warning``) and are all seen at the next check."""

CHAINS = ("index", "middle", "ring", "little", "thumb", "palm")
"""Per-finger force report: the hand's bodies grouped by the chain they belong to."""
TOUCH_FORCE = 0.05
"""A chain touches the object when it presses on it with more than this [N] (for the
scenario's ``[contacts]``): a graze of a few mN carries nothing; the lightest object, the
2.7 g table-tennis ball, weighs 0.026 N."""

SIDE_CONE_DEG = 60.0
"""Half-angle of the palmar and dorsal sectors of a link, seen along its axis."""
END_CONE_DEG = 15.0
"""A contact normal this close to the link's own axis presses on the end of the link."""
THUMB_SIDES = ("palmar", "dorsal", "lateral")
"""The values of a thumb contact's ``thumb_contact_side``."""

VIDEO_SIZE = (480, 360)
VIDEO_FPS = 15
"""Frames per simulated second of a grasp video: 7.5 a period of the 2 Hz shake. Each frame
costs a CPU render (about 0.1 s here, see :data:`mjhand.render.VIDEO_SAMPLES`)."""
IMAGE_SIZE = (640, 480)
_PREFIX = "hand/"
_OBJECT_PREFIX = "object/"


class GraspError(MjhandError):
    """A grasp scenario or a grasp check was asked for with bad values."""


# --------------------------------------------------------------------------------------
# Scenarios


@dataclass(frozen=True)
class Scenario:
    """One grasp, as read from ``mjhand/grasps/<name>.toml`` (SI units here).

    Attributes:
        name: scenario name (the file stem).
        description: one line.
        object: object file stem in ``mjhand/objects``.
        support: ``table`` (a pedestal under the object) or ``fixture`` (a weld to the
            world, released once the hand has closed).
        R_world_hand: hand frame orientation at the grasp (3x3).
        p_hand_object: object origin in the hand frame at the grasp [m].
        R_hand_object: object orientation in the hand frame (3x3); for a tripod
            (``[pinch]`` of three pads), ``None`` until :func:`resolve_pinch`.
        start_offset: hand start position relative to its grasp pose, hand frame [m].
        approach_time: [s]
        preshape: actuator targets during the approach, by actuator name [rad].
        close: actuator targets of the grasp [rad].
        close_time: duration of the ramp from preshape to close [s].
        squeeze_time: time the close command is held before the lift [s].
        view: direction from the object toward the ``closeup`` camera, hand frame (unit);
            ``None``: from the palmar side, behind the fingertips, a little above.
        required: chains (:data:`CHAINS`) that must touch the object, ``[contacts]``.
        forbidden: chains that must not touch it (a precision grasp held by the palm fails).
        design_goal: the hand is designed to make this grasp (``design_goal = true``): the
            grasps check of ``mjhand design`` needs it to pass; the others are the
            repertoire, reported whatever their outcome.
        pinch: a pad-to-pad pinch solved on each hand (``[pinch]``); until
            :func:`resolve_pinch`, ``p_hand_object`` is ``None`` and ``preshape`` and
            ``close`` hold only the actuators that do not move the pads.
    """

    name: str
    description: str
    object: str
    support: str
    R_world_hand: np.ndarray
    p_hand_object: np.ndarray
    R_hand_object: np.ndarray
    start_offset: np.ndarray
    approach_time: float
    preshape: dict[str, float]
    close: dict[str, float]
    close_time: float
    squeeze_time: float
    view: np.ndarray | None = None
    required: tuple[str, ...] = ()
    forbidden: tuple[str, ...] = ()
    pinch: PinchPlan | None = None
    design_goal: bool = False


@dataclass(frozen=True)
class PinchPlan:
    """A scenario's ``[pinch]``: the object between two pads (a sphere), or a pen on the
    three of a tripod (:data:`mjhand.grasp.pinch.TRIPOD`), solved per hand
    (:func:`mjhand.grasp.pinch.solve_pinch`). Offsets [rad] from the solved pinch, per actuator
    that moves a pad: the preshape opens the pinch, the close presses past it."""

    pads: tuple[str, ...]
    gap: float
    """The object's width between the pads [m]: a ball's diameter, a pen's."""
    preshape: dict[str, float]
    close: dict[str, float]
    length: float = 0.0
    """A tripod's pen length [m], its collision cylinder's (the object file's)."""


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


def scenario_names() -> list[str]:
    """Names of the grasp scenarios shipped in ``mjhand/data/grasps``."""
    return shipped.names("grasps")


def load_scenario(name: str) -> Scenario:
    """Read and validate the built-in scenario ``name``."""
    names = scenario_names()
    if name not in names:
        raise GraspError(f"grasp scenario {name!r} does not exist; available: {', '.join(names)}")
    text = shipped.read("grasps", name)
    return parse_scenario(tomllib.loads(text), name)


def parse_scenario(data: dict, name: str) -> Scenario:
    """Validate the parsed TOML ``data`` of scenario ``name``."""
    where = f"grasp {name}"

    def table(value: Any, path: str, keys: tuple[str, ...]) -> dict:
        if not isinstance(value, dict):
            raise GraspError(f"{where}: {path} = {value!r}: expected a table")
        for key in value:
            if key not in keys:
                raise GraspError(f"{where}: {path}.{key}: unknown key; accepted: {', '.join(keys)}")
        for key in keys:
            if key not in value:
                raise GraspError(f"{where}: {path}.{key}: missing; required: {', '.join(keys)}")
        return value

    def number(value: Any, path: str, lo: float, hi: float) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise GraspError(f"{where}: {path} = {value!r}: expected a number")
        if not (math.isfinite(value) and lo <= value <= hi):
            raise GraspError(f"{where}: {path} = {value!r}: out of range; accepted: {lo:g}..{hi:g}")
        return float(value)

    def vector(value: Any, path: str, bound: float, unit: bool = False) -> np.ndarray:
        if not isinstance(value, list) or len(value) != 3:
            raise GraspError(f"{where}: {path} = {value!r}: expected a list of 3 numbers")
        v = np.array([number(x, f"{path}[{i}]", -bound, bound) for i, x in enumerate(value)])
        if unit:
            norm = np.linalg.norm(v)
            if norm < 1e-9:
                raise GraspError(f"{where}: {path} = {value!r}: accepted: a non-zero direction")
            v = v / norm
        return v

    def frame(x: np.ndarray, other: np.ndarray, path: str, other_is_y: bool) -> np.ndarray:
        if abs(float(x @ other)) > 1e-6:
            raise GraspError(f"{where}: {path}: axes not perpendicular; accepted: orthogonal axes")
        if other_is_y:
            return np.column_stack([x, other, np.cross(x, other)])
        return np.column_stack([x, np.cross(other, x), other])

    def targets(
        value: Any, path: str, extra: tuple[str, ...] = (), names: tuple[str, ...] = ACTUATOR_NAMES
    ) -> dict[str, float]:
        t = table(value, path, names + extra)
        return {a: rad_from_deg(number(t[a], f"{path}.{a}", -180.0, 180.0)) for a in names}

    def chains(value: Any, path: str) -> tuple[str, ...]:
        if not isinstance(value, list) or not all(isinstance(c, str) for c in value):
            raise GraspError(f"{where}: {path} = {value!r}: expected a list of chain names")
        for chain in value:
            if chain not in CHAINS:
                raise GraspError(f"{where}: {path}: {chain!r}: accepted: {', '.join(CHAINS)}")
        return tuple(value)

    keys = ("name", "description", "object", "support", "hand", "approach")
    optional = ("view", "contacts", "pinch", "design_goal", "object_pose")
    table(
        {k: v for k, v in data.items() if k not in optional},
        "scenario",
        (*keys, "preshape", "close"),
    )
    view = None
    if "view" in data:
        view = vector(
            table(data["view"], "view", ("direction",))["direction"], "view.direction", 1e3, True
        )
    required: tuple[str, ...] = ()
    forbidden: tuple[str, ...] = ()
    if "contacts" in data:
        contacts = data["contacts"]
        if not isinstance(contacts, dict):
            raise GraspError(f"{where}: contacts = {contacts!r}: expected a table")
        for key in contacts:
            if key not in ("required", "forbidden"):
                raise GraspError(
                    f"{where}: contacts.{key}: unknown key; accepted: required, forbidden"
                )
        required = chains(contacts.get("required", []), "contacts.required")
        forbidden = chains(contacts.get("forbidden", []), "contacts.forbidden")
        if both := set(required) & set(forbidden):
            raise GraspError(
                f"{where}: contacts: {', '.join(sorted(both))} both required and forbidden; "
                "accepted: disjoint lists"
            )
    goal = data.get("design_goal", False)
    if not isinstance(goal, bool):
        raise GraspError(f"{where}: design_goal = {goal!r}: accepted: true, false")
    if data["name"] != name:
        raise GraspError(f"{where}: name = {data['name']!r}: accepted: {name!r} (the file name)")
    objects = object_names()
    if data["object"] not in objects:
        raise GraspError(f"{where}: object = {data['object']!r}: accepted: {', '.join(objects)}")
    if data["support"] not in ("table", "fixture"):
        raise GraspError(f"{where}: support = {data['support']!r}: accepted: table, fixture")
    hand = table(data["hand"], "hand", ("xaxis", "yaxis"))
    plan, moved = None, ()
    if "pinch" in data:
        pinch = table(data["pinch"], "pinch", ("pads", "gap_mm", "preshape_deg", "close_deg"))
        pads = pinch["pads"]
        tripod = pads == list(TRIPOD)
        if not (
            tripod or (isinstance(pads, list) and len(pads) == 2 and all(p in PADS for p in pads))
        ):
            raise GraspError(
                f"{where}: pinch.pads = {pads!r}: accepted: two of {', '.join(PADS)}; or the "
                f"three of a tripod, {', '.join(TRIPOD)}"
            )
        if not tripod and pads[0].split("_")[0] == pads[1].split("_")[0]:
            raise GraspError(f"{where}: pinch.pads = {pads!r}: accepted: pads of two chains")
        gap = m_from_mm(number(pinch["gap_mm"], "pinch.gap_mm", 1.0, 200.0))
        moved = tuple(a for a in ACTUATOR_NAMES if _moves_pad(a, pads))
        plan = PinchPlan(
            pads=tuple(pads),
            gap=gap,
            preshape=targets(pinch["preshape_deg"], "pinch.preshape_deg", names=moved),
            close=targets(pinch["close_deg"], "pinch.close_deg", names=moved),
            length=_pen_length(data["object"], gap, where) if tripod else 0.0,
        )
    rest = tuple(a for a in ACTUATOR_NAMES if a not in moved)
    # A tripod solves the pen's whole pose (its axis along the pads): no [object_pose].
    # A sphere pinch solves the centre: the axes only. Otherwise: the centre and the axes.
    solved = plan is not None and len(plan.pads) == 3
    if solved and "object_pose" in data:
        raise GraspError(
            f"{where}: object_pose: a tripod's pen pose is solved on each hand (its axis "
            "along the pads); accepted: no [object_pose]"
        )
    if not solved and "object_pose" not in data:
        raise GraspError(f"{where}: object_pose: missing; required: the object's pose")
    pose_keys = ("xaxis", "zaxis") if plan else ("pos_mm", "xaxis", "zaxis")
    pose = None if solved else table(data["object_pose"], "object_pose", pose_keys)
    approach = table(data["approach"], "approach", ("start_offset_mm", "duration_s"))
    close = data["close"]
    if not isinstance(close, dict):
        raise GraspError(f"{where}: close = {close!r}: expected a table")
    return Scenario(
        name=name,
        description=str(data["description"]),
        object=data["object"],
        support=data["support"],
        R_world_hand=frame(
            vector(hand["xaxis"], "hand.xaxis", 1e3, True),
            vector(hand["yaxis"], "hand.yaxis", 1e3, True),
            "hand",
            other_is_y=True,
        ),
        p_hand_object=None
        if plan
        else m_from_mm(vector(pose["pos_mm"], "object_pose.pos_mm", 500.0)),
        R_hand_object=None
        if solved
        else frame(
            vector(pose["xaxis"], "object_pose.xaxis", 1e3, True),
            vector(pose["zaxis"], "object_pose.zaxis", 1e3, True),
            "object_pose",
            other_is_y=False,
        ),
        start_offset=m_from_mm(
            vector(approach["start_offset_mm"], "approach.start_offset_mm", 500.0)
        ),
        approach_time=number(approach["duration_s"], "approach.duration_s", 0.0, 10.0),
        preshape=targets(data["preshape"], "preshape", names=rest),
        close=targets(close, "close", ("duration_s", "squeeze_s"), names=rest),
        close_time=number(close["duration_s"], "close.duration_s", 0.01, 10.0),
        squeeze_time=number(close["squeeze_s"], "close.squeeze_s", 0.0, 10.0),
        view=view,
        required=required,
        forbidden=forbidden,
        pinch=plan,
        design_goal=goal,
    )


def _pen_length(name: str, gap: float, where: str) -> float:
    """A tripod's pen length [m]: the object's collision geom, a cylinder ``gap`` wide."""
    model = mujoco.MjModel.from_xml_string(object_xml(name))
    pens = [g for g in range(model.ngeom) if model.geom_contype[g]]
    kind = [model.geom_type[g] for g in pens]
    if kind != [mujoco.mjtGeom.mjGEOM_CYLINDER]:
        raise GraspError(
            f"{where}: pinch.pads: a tripod holds a pen; object {name!r} is not one "
            "(accepted: one collision cylinder)"
        )
    radius, half = model.geom_size[pens[0], :2]
    if abs(2.0 * radius - gap) > 1e-5:
        raise GraspError(
            f"{where}: pinch.gap_mm = {mm_from_m(gap):g}: accepted: {mm_from_m(2.0 * radius):g} "
            f"(the {name}'s diameter)"
        )
    return float(2.0 * half)


def _moves_pad(actuator: str, pads: list[str]) -> bool:
    """Whether ``actuator`` (``index``, ``thumb_flex``, ...) moves the chain of a pad."""
    return actuator.split("_")[0] in {p.split("_")[0] for p in pads}


def object_names() -> list[str]:
    """Object files shipped in ``mjhand/data/objects``."""
    return shipped.names("objects")


def object_xml(name: str) -> str:
    return shipped.read("objects", name)


# --------------------------------------------------------------------------------------
# The scene


@dataclass
class Scene:
    """A compiled grasp scene and the ids the check needs."""

    model: mujoco.MjModel
    scenario: Scenario
    hand: HandModel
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
    s, pinch = resolve_pinch(scenario, hand.geometry)
    arena = mjcf.RootElement(model=f"grasp_{s.name}")
    arena.compiler.angle = "radian"
    arena.compiler.autolimits = True
    arena.option.timestep = hand.compile(scene=False).opt.timestep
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
    lo, hi = _object_extent(obj, R_world_object)
    p_world_object = np.array([0.0, 0.0, SUPPORT_HEIGHT - lo[2]])
    p_world_grasp = p_world_object - s.R_world_hand @ s.p_hand_object
    p_world_start = p_world_grasp + s.R_world_hand @ s.start_offset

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
    xyaxes = np.concatenate([s.R_world_hand[:, 0], s.R_world_hand[:, 1]])
    mocap = arena.worldbody.add(
        "body", name="wrist_mocap", mocap=True, pos=p_world_start, xyaxes=xyaxes
    )
    wrist = arena.attach(hand_root)
    wrist.pos = p_world_start
    wrist.xyaxes = xyaxes
    wrist.add("freejoint", name="wrist")
    arena.equality.add(
        "weld", name="wrist", body1=mocap, body2=wrist, solref=list(MOCAP_WELD_SOLREF)
    )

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

    model = mujoco.MjModel.from_xml_string(arena.to_xml_string(), arena.get_assets())
    return replace(_scene(model, hand, s, p_world_grasp, with_object), pinch=pinch)


def _object_extent(obj: mjcf.RootElement, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World-axis bounding box of the object's collision geoms, rotated by ``R`` [m]."""
    model = mujoco.MjModel.from_xml_string(obj.to_xml_string(), obj.get_assets())
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    corners = []
    for g in range(model.ngeom):
        if not model.geom_contype[g]:
            continue
        center, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
        R_geom = data.geom_xmat[g].reshape(3, 3)
        for signs in np.ndindex(2, 2, 2):
            local = center + (np.array(signs) * 2 - 1) * half
            corners.append(R @ (data.geom_xpos[g] + R_geom @ local))
    corners = np.array(corners)
    return corners.min(axis=0), corners.max(axis=0)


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
    qpos = model.qpos0.copy()
    q_hand = expand_actuated(geometry, [s.preshape[a] for a in ACTUATOR_NAMES])[0]
    for name, q in zip(geometry.joint_names, q_hand, strict=True):
        qpos[model.jnt_qposadr[model.joint(_PREFIX + name).id]] = q
    limits = np.array([geometry.spec.actuators.force_limit_nm[a] for a in ACTUATOR_NAMES])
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
    )


# --------------------------------------------------------------------------------------
# The check


@dataclass(frozen=True)
class Phase:
    name: str
    start: float
    end: float


def phases(s: Scenario) -> list[Phase]:
    """The protocol's phases and their times [s]."""
    durations = [
        ("approach", s.approach_time),
        ("close", s.close_time + s.squeeze_time),
    ]
    if s.support == "fixture":
        durations.append(("settle", SETTLE_TIME))
    durations += [("lift", LIFT_TIME), ("hold", HOLD_TIME)]
    durations += [(f"shake_{axis}", SHAKE_TIME) for axis in SHAKE_AXES]
    out, t = [], 0.0
    for name, duration in durations:
        out.append(Phase(name, t, t + duration))
        t += duration
    return out


def _wrist_target(s: Scenario, timeline: dict[str, Phase], t: np.ndarray) -> np.ndarray:
    """Mocap wrist position at the times ``t`` [s], relative to the grasp pose, world frame
    [m], one row per time."""
    t = np.asarray(t, dtype=float)
    offset = np.zeros((len(t), 3))
    lift = timeline["lift"]
    offset[:, 2] = LIFT_HEIGHT * min_jerk_many((t - lift.start) / LIFT_TIME)
    for k, axis in enumerate(SHAKE_AXES):
        shake = timeline[f"shake_{axis}"]
        inside = (shake.start <= t) & (t < shake.end)
        offset[inside, k] += SHAKE_AMPLITUDE * np.sin(
            2 * math.pi * SHAKE_FREQUENCY * (t[inside] - shake.start)
        )
    approach = timeline["approach"]
    before = t < approach.end
    start = s.R_world_hand @ s.start_offset
    x = (t[before] - approach.start) / max(approach.end, 1e-9)
    offset[before] = np.outer(1.0 - min_jerk_many(x), start)
    return offset


@dataclass
class GraspResult:
    """The outcome of one grasp check. Lengths in [mm], angles [deg], forces [N]."""

    object: str
    passed: bool
    max_slip_mm: float
    max_slip_deg: float
    final_slip_mm: float
    contacts: int
    """Hand-object contacts at the end of the hold (or at the failure, if it came before)."""
    normal_force_n: float
    """Sum of the hand-object normal forces, same moment."""
    per_finger_force_n: dict[str, float]
    """Normal force per chain (:data:`CHAINS`: each finger, the thumb, the palm), same moment."""
    warnings: dict[str, int]
    failure: str | None
    min_force_scale: float | None = None
    min_torque_nm: dict[str, float] | None = None
    force_scale: float = 1.0
    duration_s: float = 0.0
    """Simulated time until the end of the check or the failure."""
    thumb_contacts: list[dict] = field(default_factory=list)
    """Each thumb-object contact, same moment: ``link`` (the thumb body), ``side``
    (``palmar``, ``dorsal`` or ``lateral``, :func:`contact_side`) and ``normal_force_n``."""
    static_force_scale: float | None = None
    """The static lower estimate the common bisection started from
    (:func:`static_force_scale`)."""
    simulations: dict[str, int] = field(default_factory=dict)
    """Simulations each torque bisection ran: ``min_force_scale``, then one per actuator."""
    held: bool = False
    """The lift, hold and shake passed (slip, support, warnings), whichever chains held it;
    ``passed`` also needs the scenario's ``[contacts]``."""
    per_chain_contacts: dict[str, int] = field(default_factory=dict)
    """Hand-object contacts per chain, at the moment of ``per_finger_force_n``."""
    quality: quality.GraspQuality | None = None
    """Epsilon and volume of the hand's contacts (:func:`mjhand.grasp.quality.from_mujoco`, each
    contact's friction as MuJoCo uses it) at the held pose: the start of the lift, after the
    squeeze (and, with a fixture, after its release and the settle: the hand alone holds the
    object), the contacts of the last step; a table still under the object is left out.
    ``None`` when not computed (the bisections' runs)."""
    pinch: dict | None = None
    """For a ``[pinch]`` scenario, the pinch solved on this hand (:meth:`Pinch.as_dict`)."""
    design_goal: bool = False
    """The scenario is one the hand is designed for (:attr:`Scenario.design_goal`)."""
    peak_force_nm: np.ndarray | None = None
    """Each actuator's largest force over every step of the run [N m], actuator order. An
    actuator whose peak stays under its limit was never clamped: the same run with its limit
    lowered to the peak is the same run, step for step (the bisections use it)."""

    @property
    def thumb_force_share(self) -> float:
        """The thumb's part of the total hand-object normal force (0 when there is none)."""
        total = self.normal_force_n
        return self.per_finger_force_n.get("thumb", 0.0) / total if total > 0 else 0.0

    def as_dict(self) -> dict:
        return {
            "object": self.object,
            "passed": self.passed,
            "held": self.held,
            "max_slip_mm": round(self.max_slip_mm, 3),
            "max_slip_deg": round(self.max_slip_deg, 3),
            "final_slip_mm": round(self.final_slip_mm, 3),
            "contacts": self.contacts,
            "normal_force_n": round(self.normal_force_n, 3),
            "per_finger_force_n": {k: round(v, 3) for k, v in self.per_finger_force_n.items()},
            "contacts_per_chain": dict(self.per_chain_contacts),
            "quality": None if self.quality is None else self.quality.as_dict(),
            "pinch": self.pinch,
            "design_goal": self.design_goal,
            "thumb_force_share": round(self.thumb_force_share, 3),
            "thumb_contacts": [
                {
                    "link": c["link"],
                    "thumb_contact_side": c["side"],
                    "normal_force_n": round(c["normal_force_n"], 3),
                }
                for c in self.thumb_contacts
            ],
            "min_force_scale": self.min_force_scale,
            "min_torque_nm": self.min_torque_nm,
            "force_scale_resolution": FORCE_SCALE_RESOLUTION,
            "static_force_scale": self.static_force_scale,
            "bisection_simulations": dict(self.simulations),
            "warnings": dict(self.warnings),
            "failure": self.failure,
        }


def _pose_in_palm(data: mujoco.MjData, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    R_world_palm = data.xmat[scene.palm_body].reshape(3, 3)
    R_world_object = data.xmat[scene.object_body].reshape(3, 3)
    p = R_world_palm.T @ (data.xpos[scene.object_body] - data.xpos[scene.palm_body])
    return p, R_world_palm.T @ R_world_object


def _angle_deg(R: np.ndarray) -> float:
    return math.degrees(math.acos(min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))))


def contact_side(normal: np.ndarray, R_world_link: np.ndarray, palmar: np.ndarray) -> str:
    """Which side of a link an object presses on: ``palmar``, ``dorsal`` or ``lateral``.

    ``normal`` is the outward normal of the link's surface at the contact (from the link into
    the object, world frame); ``R_world_link`` the link body's orientation, whose x axis runs
    along the link; ``palmar`` the link's palmar direction in its body frame
    (:attr:`mjhand.model.geometry.Link.palmar`, the side its last joint flexes it toward).

    The rule, seen along the link's axis: the normal's component across the link is compared
    with the palmar direction. Within :data:`SIDE_CONE_DEG` of it the contact is ``palmar``,
    within that angle of its opposite ``dorsal``, in between ``lateral`` (the flanks). A
    normal within :data:`END_CONE_DEG` of the link's axis presses on the very end of the
    link, which faces neither way: ``lateral`` too. So the pulp, on the distal end cap but
    turned toward the palmar side, is ``palmar``; the nail side is ``dorsal``.
    """
    n = R_world_link.T @ np.asarray(normal, dtype=float)
    n = n / np.linalg.norm(n)
    across = n - n[0] * np.array([1.0, 0.0, 0.0])
    if np.linalg.norm(across) < math.sin(math.radians(END_CONE_DEG)):
        return "lateral"
    cos = float(across @ palmar) / float(np.linalg.norm(across) * np.linalg.norm(palmar))
    limit = math.cos(math.radians(SIDE_CONE_DEG))
    if cos >= limit:
        return "palmar"
    if cos <= -limit:
        return "dorsal"
    return "lateral"


def _hand_forces(
    data: mujoco.MjData, scene: Scene
) -> tuple[dict[str, int], dict[str, float], list[dict[str, Any]]]:
    """Hand-object contacts and normal force [N] per chain, and the thumb's contacts."""
    force = np.zeros(6)
    per_chain = dict.fromkeys(CHAINS, 0.0)
    count = dict.fromkeys(CHAINS, 0)
    thumb = []
    for i in range(data.ncon):
        contact = data.contact[i]
        g1, g2 = int(contact.geom1), int(contact.geom2)
        # MuJoCo's contact normal points from geom1 to geom2: make it point from the hand
        # geom into the object.
        normal = np.array(contact.frame[:3])
        if g1 in scene.object_geoms:
            g1, g2 = g2, g1
            normal = -normal
        if g2 not in scene.object_geoms or g1 not in scene.chain_of_geom:
            continue
        mujoco.mj_contactForce(scene.model, data, i, force)
        per_chain[scene.chain_of_geom[g1]] += float(force[0])
        count[scene.chain_of_geom[g1]] += 1
        if g1 in scene.thumb_link_of_geom:
            body, link, palmar = scene.thumb_link_of_geom[g1]
            side = contact_side(normal, data.xmat[body].reshape(3, 3), palmar)
            thumb.append({"link": link, "side": side, "normal_force_n": float(force[0])})
    return count, per_chain, thumb


def chain_failure(s: Scenario, per_chain: dict[str, float]) -> str | None:
    """Why the chains touching the object are not the scenario's ``[contacts]``, or ``None``.

    A chain touches when it presses with more than :data:`TOUCH_FORCE`."""
    for chain in s.required:
        if per_chain[chain] <= TOUCH_FORCE:
            return (
                f"the {chain} does not touch the object ({per_chain[chain]:.2f} N); "
                f"required: {', '.join(s.required)}"
            )
    for chain in s.forbidden:
        if per_chain[chain] > TOUCH_FORCE:
            return (
                f"the {chain} touches the object ({per_chain[chain]:.2f} N); "
                f"forbidden in this grasp: {', '.join(s.forbidden)}"
            )
    return None


def _touches_support(data: mujoco.MjData, scene: Scene) -> bool:
    for i in range(data.ncon):
        g1, g2 = int(data.contact[i].geom1), int(data.contact[i].geom2)
        if (g1 in scene.object_geoms and g2 in scene.support_geoms) or (
            g2 in scene.object_geoms and g1 in scene.support_geoms
        ):
            return True
    return False


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def _controls(scene: Scene, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Actuator targets [rad] and mocap wrist positions [m] at ``times`` [s], one row each."""
    s = scene.scenario
    preshape = np.array([s.preshape[a] for a in ACTUATOR_NAMES])
    close = np.array([s.close[a] for a in ACTUATOR_NAMES])
    timeline = {p.name: p for p in phases(s)}
    ramp = np.clip((times - timeline["close"].start) / s.close_time, 0.0, 1.0)
    ctrl = preshape + np.outer(ramp, close - preshape)
    return ctrl, scene.p_world_grasp + _wrist_target(s, timeline, times)


def simulate(
    scene: Scene,
    force_scale: float | np.ndarray = 1.0,
    on_frame: Callable[[mujoco.MjData, str], None] | None = None,
    fps: float = VIDEO_FPS,
    with_quality: bool = False,
    on_hold: Callable[[mujoco.MjData], None] | None = None,
) -> GraspResult:
    """Run the protocol once on ``scene``; stop at the first failure of the lift, hold and
    shake. Chains touching the object against the scenario's ``[contacts]``
    (:func:`chain_failure`, at the end of the hold) fail it too, but the protocol runs on,
    so that ``held`` still says whether it held.

    The checks run every :data:`CHECK_PERIOD` (see there for what that means for the slip
    figures), at the start of the carry and at the end of the hold; the controls, computed
    for every step beforehand, are set at every step.

    Args:
        scene: from :func:`build_scene`.
        force_scale: multiplies every actuator's force limit (one scale, or one per actuator).
        on_frame: called with the data and the phase name ``fps`` times per simulated second.
        with_quality: compute :attr:`GraspResult.quality` (up to a second or so: the
            L-infinity hull of three contacts).
        on_hold: called with the data at the end of the hold, if the run gets there.
    """
    s = scene.scenario
    model = scene.model
    model.actuator_forcerange[:] = np.outer(scene.force_limits * force_scale, [-1.0, 1.0])
    data = mujoco.MjData(model)
    data.qpos[:] = scene.qpos_start
    timeline = {p.name: p for p in phases(s)}
    dt = model.opt.timestep
    steps = round(max(p.end for p in timeline.values()) / dt)
    check = max(1, round(CHECK_PERIOD / dt))
    ctrl, wrist = _controls(scene, np.arange(steps) * dt)
    mujoco.mj_forward(model, data)
    carry_phase = "settle" if s.support == "fixture" else "lift"
    carry_start = round(timeline[carry_phase].start / dt)
    lift_start = round(timeline["lift"].start / dt)
    hold_end = round(timeline["hold"].end / dt)
    has_object = scene.object_body >= 0

    reference = None
    z_reference = 0.0
    max_slip = max_deg = slip = 0.0
    lifted_off = False
    failure = None
    contacts, per_chain, thumb = dict.fromkeys(CHAINS, 0), dict.fromkeys(CHAINS, 0.0), []
    wrong_chains = None
    grasp_quality = None
    peak = np.zeros(model.nu)
    next_frame = 0.0
    phase_names = list(timeline)
    phase = phase_names[0]
    step = 0
    while True:
        t = step * dt
        while t >= timeline[phase].end and phase != phase_names[-1]:
            phase = phase_names[phase_names.index(phase) + 1]
        if step == lift_start and with_quality and has_object:
            # The contacts of the last step, with the hand alone (not the table).
            grasp_quality = quality.from_mujoco(
                model, data, scene.object_body, touching=scene.chain_of_geom
            )
        if step == carry_start:
            if scene.fixture is not None:
                data.eq_active[scene.fixture] = 0
            if has_object:
                reference = _pose_in_palm(data, scene)
                z_reference = data.xpos[scene.object_body][2]
        checked = step % check == 0 or step in (carry_start, hold_end, steps)
        if reference is not None and checked:
            p, R = _pose_in_palm(data, scene)
            slip = float(np.linalg.norm(p - reference[0]))
            angle = _angle_deg(reference[1].T @ R)
            max_slip, max_deg = max(max_slip, slip), max(max_deg, angle)
            touching = _touches_support(data, scene)
            rise = data.xpos[scene.object_body][2] - z_reference
            if not lifted_off and (scene.fixture is not None or rise > LIFT_OFF):
                lifted_off = True
            if lifted_off and touching:
                failure = f"the object touched the support or the floor at t = {t:.2f} s ({phase})"
            elif slip >= MAX_SLIP:
                mm, limit = slip * 1000, MAX_SLIP * 1000
                failure = f"slip {mm:.1f} mm >= {limit:g} mm at t = {t:.2f} s ({phase})"
            elif angle >= MAX_SLIP_DEG:
                failure = f"slip {angle:.1f} deg >= {MAX_SLIP_DEG:g} deg at t = {t:.2f} s ({phase})"
        # The cheap test first: unstable_reason lists the warnings in 0.4 ms.
        if (
            checked
            and failure is None
            and (data.warning.number.any() or not np.isfinite(data.qacc).all())
        ):
            failure = f"{unstable_reason(data)} at t = {t:.2f} s ({phase})"
        if has_object and (step == hold_end or (failure is not None and step < hold_end)):
            contacts, per_chain, thumb = _hand_forces(data, scene)
            wrong_chains = chain_failure(s, per_chain)
        if on_hold is not None and step == hold_end:
            on_hold(data)
        if on_frame is not None and t >= next_frame - 1e-9:
            on_frame(data, phase)
            next_frame += 1.0 / fps
        if failure is not None or step == steps:
            break
        # Step to the next check, event or frame, whichever comes first.
        stop = min((step // check + 1) * check, steps)
        for event in (carry_start, hold_end):
            if step < event < stop:
                stop = event
        if on_frame is not None:
            stop = min(stop, max(step + 1, math.ceil((next_frame - 1e-9) / dt)))
        for i in range(step, stop):
            data.ctrl[:] = ctrl[i]
            data.mocap_pos[0] = wrist[i]
            mujoco.mj_step(model, data)
            np.maximum(peak, np.abs(data.actuator_force), out=peak)
        step = stop
    if failure is None and not has_object:
        # The whole protocol still runs (the benchmark's contact-free baseline).
        failure = (
            f"no object in the hand when the lift began (t = {timeline[carry_phase].start:.2f} s)"
        )
    held = failure is None
    if wrong_chains is not None:
        failure = wrong_chains if held else f"{failure}; {wrong_chains}"
    return GraspResult(
        object=s.name,
        passed=failure is None,
        held=held,
        max_slip_mm=max_slip * 1000.0,
        max_slip_deg=max_deg,
        final_slip_mm=slip * 1000.0,
        contacts=sum(contacts.values()),
        per_chain_contacts=contacts,
        quality=grasp_quality,
        normal_force_n=sum(per_chain.values()),
        per_finger_force_n=per_chain,
        warnings=_warnings(data),
        failure=failure,
        force_scale=force_scale,
        duration_s=data.time,
        thumb_contacts=thumb,
        peak_force_nm=peak,
    )


# --------------------------------------------------------------------------------------
# The library entry points


def _check_inputs(names: list[str] | None, force_scale: float, friction: float | None) -> list:
    available = scenario_names()
    if names is None or len(names) == 0:
        names = available
    for name in names:
        if name not in available:
            raise GraspError(
                f"grasp scenario {name!r} does not exist; available: {', '.join(available)}"
            )
    if isinstance(force_scale, bool) or not isinstance(force_scale, int | float):
        raise GraspError(f"force scale {force_scale!r}: accepted: a finite number > 0")
    if not (math.isfinite(force_scale) and force_scale > 0):
        raise GraspError(f"force scale {force_scale!r}: accepted: a finite number > 0")
    if friction is not None and (
        isinstance(friction, bool)
        or not isinstance(friction, int | float)
        or not (math.isfinite(friction) and 0 < friction <= 10)
    ):
        raise GraspError(f"friction {friction!r}: accepted: a finite number > 0 and <= 10")
    return list(names)


def static_force_scale(
    scene: Scene, full: GraspResult, scales: np.ndarray | None = None, k: int | None = None
) -> float:
    """A static lower estimate of the force scale the grasp needs, from a full-force run.

    The grip must carry the object's weight and the protocol's peak acceleration by
    friction: ``mu N >= m (g + a)``, ``a`` the shake's ``A (2 pi f)^2`` (3.2 m/s^2; the
    lift's peak is 0.6 m/s^2), ``mu`` the largest sliding friction of a hand or object geom
    (MuJoCo takes the larger of a pair). A chain pressing with torque ``tau`` over its lever
    arm ``r`` (joint to contact [m]) gives ``N = tau / r``; the full-force run measures
    ``sum tau / r`` per chain at the end of its hold (``per_finger_force_n``; the lever arms
    are where the contacts settled), so at a scale ``s`` a chain presses ``s`` times that.

    Args:
        scene: the grasp.
        full: a passing run at a common scale (normally 1).
        scales: with ``k``, the current per-actuator scales.
        k: an actuator index: the estimate of its own scale with the others kept at
            ``scales`` (a chain at the smallest scale of its actuators); 0 when they carry
            the load without it.

    Returns:
        The force scale, a fraction of the full force limits.
    """
    model = scene.model
    geoms = [*scene.chain_of_geom, *scene.object_geoms]
    mu = float(model.geom_friction[geoms, 0].max())
    acceleration = SHAKE_AMPLITUDE * (2 * math.pi * SHAKE_FREQUENCY) ** 2
    needed = float(model.body_mass[scene.object_body]) * (
        float(np.linalg.norm(model.opt.gravity)) + acceleration
    )
    chain_of = [a if a in CHAINS else "thumb" for a in ACTUATOR_NAMES]
    per_scale = {c: full.per_finger_force_n[c] / full.force_scale for c in CHAINS if c != "palm"}
    if k is None:
        return needed / mu / max(sum(per_scale.values()), 1e-9)
    others = sum(
        per_scale[c] * min(scales[j] for j, cj in enumerate(chain_of) if cj == c)
        for c in per_scale
        if c != chain_of[k]
    )
    own = per_scale[chain_of[k]]
    if own <= 0:
        return 0.0
    return float(np.clip((needed / mu - others) / own, 0.0, scales[k]))


def _smallest_scale(
    holds: Callable[[float], float | None], estimate: float, hi: float
) -> tuple[float, int]:
    """Smallest scale in [0, ``hi``] that passes, to :data:`FORCE_SCALE_RESOLUTION`, given
    that ``hi`` passes; ``estimate``, a lower estimate of it, is tried first. When the
    estimate fails, the bracket grows from it by doubling until a scale passes (the answer
    is usually within twice the estimate); when it passes it is the upper end, 0 the lower.

    ``holds(x)`` simulates at ``x``: ``None`` when the check fails, else the smallest scale
    known to pass with it (``x``, or less when the run never needed ``x``: see
    :func:`_same_run_scale`). Assumes a scale that holds holds at every larger one. The
    smallest scale tried (and reported) is the resolution: [0, resolution] is bracket
    enough, and a motor of no torque at all is no requirement. Returns (scale, simulations).
    """
    grow = estimate > FORCE_SCALE_RESOLUTION  # doubling from the resolution is blind
    estimate = max(estimate, FORCE_SCALE_RESOLUTION)
    lo, runs = 0.0, 0
    if estimate < hi:
        runs += 1
        held = holds(estimate)
        if held is not None:
            hi = held
        else:
            lo = estimate
            while grow and 2 * lo < hi - FORCE_SCALE_RESOLUTION:
                runs += 1
                held = holds(2 * lo)
                if held is not None:
                    hi = held
                    break
                lo = 2 * lo
    while hi - lo > FORCE_SCALE_RESOLUTION + 1e-12:
        mid = (lo + hi) / 2.0
        runs += 1
        held = holds(mid)
        if held is not None:
            hi = held
        else:
            lo = mid
    return hi, runs


def _same_run_scale(scene: Scene, run: GraspResult, scale: float, k: int | None) -> float:
    """The smallest scale, for actuator ``k`` (every actuator together: ``None``), at which
    the passing ``run`` (``scale`` there) would be the same run, step for step.

    A force limit clamps an actuator only where its force reaches it: a limit lowered to the
    run's peak force (:attr:`GraspResult.peak_force_nm`) changes no step. The common scale
    can drop to the largest peak of all, one actuator's to its own; not below the
    resolution.
    """
    used = run.peak_force_nm / scene.force_limits
    peak = float(used.max() if k is None else used[k])
    return min(scale, max(peak, FORCE_SCALE_RESOLUTION))


def _min_common_scale(scene: Scene, full: GraspResult) -> tuple[float, float, int, GraspResult]:
    """The smallest common scale on the force limits at which the check passes, given the
    passing full-force run ``full``: bisected from :func:`static_force_scale` (a few
    simulations) to :data:`FORCE_SCALE_RESOLUTION`.

    Returns:
        (the scale, the static estimate, the simulations the bisection ran, the run at the
        scale found or one the same step for step).
    """
    estimate = min(static_force_scale(scene, full), 1.0)
    hi = _same_run_scale(scene, full, 1.0, None)
    same_as = {hi: full}
    scale, runs = _smallest_scale(_holds(scene, None, None, same_as), estimate, hi)
    return scale, estimate, runs, same_as[scale]


def _holds(
    scene: Scene, scales: np.ndarray | None, k: int | None, same_as: dict[float, GraspResult]
) -> Callable[[float], float | None]:
    """``holds(x)`` for :func:`_smallest_scale`: the check with every force limit at ``x``
    (``k`` ``None``), or actuator ``k``'s at ``x`` and the others at ``scales``. Each passing
    run is kept in ``same_as`` under the scale it stands for (:func:`_same_run_scale`)."""

    def holds(x: float) -> float | None:
        trial: float | np.ndarray = x
        if k is not None:
            trial = scales.copy()
            trial[k] = x
        run = simulate(scene, trial)
        if not run.passed:
            return None
        low = _same_run_scale(scene, run, x, k)
        same_as[low] = run
        return low

    return holds


def min_torques(
    scene: Scene, common_scale: float, full: GraspResult, common: GraspResult | None = None
) -> tuple[np.ndarray, list[int]]:
    """Per-actuator force limits [N m] that still hold, starting from the common minimum.

    Each actuator in turn is bisected down from ``common_scale`` times its limit (or from
    the peak force it used, when lower: the same run), from its own static estimate
    (:func:`static_force_scale` with ``k``), with the ones already lowered kept at their new
    values and the rest at ``common_scale``: the returned set passes the check all together
    (the bisection's upper end always held). ``full`` is the full-force run the estimates
    use; ``common``, the passing run at ``common_scale`` if known (else it is simulated).
    Returns the limits and each bisection's simulations.
    """
    scales = np.full(len(scene.force_limits), common_scale)
    current = common if common is not None else simulate(scene, scales)
    runs = []
    for k in range(len(scales)):
        hi = _same_run_scale(scene, current, scales[k], k)
        same_as = {hi: current}
        estimate = static_force_scale(scene, full, scales, k)
        scales[k], n = _smallest_scale(_holds(scene, scales, k, same_as), estimate, hi)
        current = same_as[scales[k]]
        runs.append(n)
    # Rounded up to 0.1 mN m, so that the reported set is no weaker than the one that held.
    return np.ceil(scales * scene.force_limits * 1e4 - 1e-9) / 1e4, runs


def check_grasp(
    spec: HandSpec | HandModel,
    name: str,
    force_scale: float = 1.0,
    friction: float | None = None,
    video: Path | None = None,
    torque_margin: bool = True,
    with_object: bool = True,
    image: Path | None = None,
) -> GraspResult:
    """Run one scenario; see :func:`run_grasps`. ``with_object=False`` is a negative control.
    ``image``: also write the still of :func:`held_image` there (PNG), from the same run."""
    (name,) = _check_inputs([name], force_scale, friction)
    hand = spec if isinstance(spec, HandModel) else build_model(spec)
    scenario = load_scenario(name)
    try:
        scene = build_scene(hand, scenario, friction, with_object)
    except PinchError as exc:
        return replace(_without_pose(name, exc), design_goal=scenario.design_goal)
    result = _run_rendered(scene, force_scale, image, video)
    result.design_goal = scenario.design_goal
    result.pinch = None if scene.pinch is None else scene.pinch.as_dict()
    if torque_margin and with_object:
        # The full-force run above is the bisection's upper end and gives its static
        # estimate: reuse it.
        full = result if force_scale == 1.0 else simulate(scene, 1.0)
        result.simulations = {"min_force_scale": 0}
        if full.passed:
            scale, estimate, runs, common = _min_common_scale(scene, full)
            result.min_force_scale = round(scale, 4)
            result.static_force_scale = round(estimate, 4)
            result.simulations = {"min_force_scale": runs}
            torques, runs = min_torques(scene, scale, full, common)
            result.min_torque_nm = {
                a: float(t) for a, t in zip(ACTUATOR_NAMES, torques, strict=True)
            }
            result.simulations.update(zip(ACTUATOR_NAMES, runs, strict=True))
    return result


def _without_pose(name: str, exc: PinchError) -> GraspResult:
    """The result of a scenario that has no grasp pose on this hand: failed, not simulated
    (``duration_s`` 0)."""
    return GraspResult(
        object=name,
        passed=False,
        max_slip_mm=0.0,
        max_slip_deg=0.0,
        final_slip_mm=0.0,
        contacts=0,
        normal_force_n=0.0,
        per_finger_force_n=dict.fromkeys(CHAINS, 0.0),
        per_chain_contacts=dict.fromkeys(CHAINS, 0),
        warnings={},
        failure=f"no grasp pose on this hand: {exc}",
    )


def run_grasps(
    spec: HandSpec,
    names: list[str] | None = None,
    force_scale: float = 1.0,
    friction: float | None = None,
    video: Path | None = None,
    torque_margin: bool = True,
) -> list[GraspResult]:
    """Check the grasp scenarios ``names`` (all by default) on the hand ``spec``.

    Args:
        spec: the hand.
        names: scenario names (``can``, ``phone``); ``None`` or empty for all.
        force_scale: multiplies every actuator's force limit (the spec's
            ``actuators.force_limit_nm``).
        friction: if given, the sliding friction of every hand and object geom.
        video: an MP4 of the check; with several scenarios, ``<stem>_<name>.mp4`` beside it.
        torque_margin: also find the smallest force scale that passes (a bisection from a
            static estimate, a few more checks) and the per-actuator torques it means [N m],
            to :data:`FORCE_SCALE_RESOLUTION` of the force limits.

    Raises:
        GraspError: unknown scenario, force scale not finite and > 0, friction not > 0.
    """
    names = _check_inputs(names, force_scale, friction)
    hand = build_model(spec)
    results = []
    for name in names:
        path = None
        if video is not None:
            video = Path(video)
            path = video if len(names) == 1 else video.with_name(f"{video.stem}_{name}.mp4")
        results.append(check_grasp(hand, name, force_scale, friction, path, torque_margin))
    return results


# --------------------------------------------------------------------------------------
# Renders


def _run_rendered(
    scene: Scene, force_scale: float, image: Path | None, video: Path | None
) -> GraspResult:
    """One run of the check, with its quality, writing the ``image`` (PNG) and the ``video``
    (MP4) asked for, both from that run."""
    from mjhand.render import write_png

    if video is not None and Path(video).suffix.lower() != ".mp4":
        raise GraspError(f"video {video}: accepted: a file name ending in .mp4")
    result, still = _rendered(scene, force_scale, "closeup" if image else None, IMAGE_SIZE, video)
    if image is not None:
        write_png(still, Path(image))
    return result


def _rendered(
    scene: Scene,
    force_scale: float,
    camera: str | None,
    size: tuple[int, int],
    video: Path | None,
) -> tuple[GraspResult, np.ndarray | None]:
    """Simulate the check once (with its quality); render from ``camera`` (if any) the object
    held at the end of the hold, or the last moment seen before a failure that comes first
    (5 a second, or the video's frames), and write the ``video`` (if any): ``overview``,
    :data:`VIDEO_SIZE`, :data:`VIDEO_FPS`. Returns the result and the still."""
    from mjhand.render import Renderer, video_writer

    held: list[np.ndarray] = []
    latest: list[mujoco.MjData] = []
    with contextlib.ExitStack() as stack:
        closeup = None if camera is None else stack.enter_context(Renderer(scene.model, *size))
        writer = None
        if video is not None:
            overview = stack.enter_context(Renderer(scene.model, *VIDEO_SIZE, video=True))
            writer = stack.enter_context(video_writer(video, VIDEO_FPS))

        def frame(data: mujoco.MjData, phase: str) -> None:
            if writer is not None:
                writer.append_data(overview.render(data, "overview"))
            if closeup is not None and not held:
                latest[:] = [copy.copy(data)]  # rendered only if the check fails

        def hold(data: mujoco.MjData) -> None:
            if closeup is not None:
                held.append(closeup.render(data, camera))

        result = simulate(
            scene,
            force_scale,
            on_frame=frame if writer is not None or closeup is not None else None,
            fps=VIDEO_FPS if writer is not None else 5.0,
            with_quality=True,
            on_hold=hold,
        )
        if closeup is None:
            return result, None
        if held:
            return result, held[0]
        if not latest:
            raise GraspError(f"grasp {scene.scenario.name}: the check failed at once")
        return result, closeup.render(latest[0], camera)


def held_image(scene: Scene, camera: str = "closeup", size=IMAGE_SIZE) -> np.ndarray:
    """The object held at the end of the hold phase, seen from ``camera``; when the check
    fails before then (the object slipped), the last moment seen before it failed."""
    return _rendered(scene, 1.0, camera, size, None)[1]


def write_grasp_renders(
    spec: HandSpec, out_dir: Path, names: list[str] | None = None, videos: bool = True
) -> list[Path]:
    """Write ``<name>.png`` (held, end of the hold) and ``<name>.mp4`` (unless not
    ``videos``) per scenario (all, or ``names``); a scenario with no grasp pose on this hand
    (a pinch it cannot make) has none."""

    out_dir = Path(out_dir)
    hand = build_model(spec)
    written = []
    for name in names or scenario_names():
        try:
            scene = build_scene(hand, load_scenario(name))
        except PinchError:
            continue  # no grasp pose on this hand: nothing to show
        video = out_dir / f"{name}.mp4" if videos else None
        _run_rendered(scene, 1.0, out_dir / f"{name}.png", video)
        written += [out_dir / f"{name}.png", *([video] if video else [])]
    return written
