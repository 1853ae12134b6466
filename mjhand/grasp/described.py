"""The power grasps on a described hand: a grasp solved from the hand's own geometry.

A described hand (:class:`~mjhand.hand.PreparedHand`, any MuJoCo hand under mjhand's names)
has its own actuators, not mjhand's seven. :func:`build_described_scene` puts its compiled
model in the grasp arena (:func:`~mjhand.grasp.scene.compose_arena`: the same backdrop,
object, support, mocap wrist and cameras), and the protocol
(:func:`~mjhand.grasp.protocol.simulate`) runs on it unchanged. The hand is driven through
its own position actuators (:func:`position_actuators`: one on each joint it moves; a hand
without them, MyoHand's muscles, is refused in one line), its fixed joints held at their
values, its couplings (:func:`mjhand.model.compiled.joint_couplings`) applied to the targets.

Nothing is typed for one hand: the power grasps (``[power]`` in the scenario: the can, the
phone) are solved on it from its own geometry by the planner mjhand's own hands use
(:func:`mjhand.grasp.power.plan_grasp`; its docstring says what is measured and how). A grasp
the hand cannot make is a :class:`~mjhand.grasp.errors.PinchError`, a failed grasp with its
reason (:func:`mjhand.grasp.check.check_grasp`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.grasp.errors import GraspError
from mjhand.grasp.extent import chain_of_body, hand_frame_of
from mjhand.grasp.power import Plan, plan_grasp
from mjhand.grasp.scenario import Scenario
from mjhand.grasp.scene import (
    HAND_SOLREF,
    MOCAP_WELD_SOLREF,
    PAD_FRICTION,
    Scene,
    assemble_scene,
    compose_arena,
)
from mjhand.hand import PreparedHand
from mjhand.model.compiled import joint_couplings
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, PULP

PREFIX = "hand/"
"""The prefix the described hand's names take in the grasp arena."""


def _kind(model: mujoco.MjModel, a: int) -> str:
    gain = mujoco.mjtGain(int(model.actuator_gaintype[a])).name[len("mjGAIN_") :].lower()
    trn = mujoco.mjtTrn(int(model.actuator_trntype[a])).name[len("mjTRN_") :].lower()
    return f"{gain} on a {trn}"


def _is_position(model: mujoco.MjModel, a: int) -> bool:
    kp = model.actuator_gainprm[a, 0]
    return (
        model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT
        and model.actuator_gaintype[a] == mujoco.mjtGain.mjGAIN_FIXED
        and model.actuator_biastype[a] == mujoco.mjtBias.mjBIAS_AFFINE
        and kp > 0
        and abs(model.actuator_biasprm[a, 1] + kp) <= 1e-9 * kp
        and model.actuator_biasprm[a, 0] == 0
    )


def position_actuators(hand: PreparedHand) -> dict[int, int]:
    """Joint id -> the position actuator that drives it, for every hinge that has one.

    Raises:
        GraspError: a joint of mjhand's chains has none (one line, naming the joint and what
            the hand's actuators are instead).
    """
    model = hand.model
    driven = {int(model.actuator_trnid[a, 0]): a for a in range(model.nu) if _is_position(model, a)}
    # A joint that follows another by a coupling (an equality) needs no actuator of its own.
    followers = {f for f, _, _ in joint_couplings(model)}
    for chain in CHAIN_JOINTS.values():
        for name in chain:
            j = model.joint(name).id
            if j not in driven and model.jnt_qposadr[j] not in followers:
                kinds: dict[str, int] = {}
                for a in range(model.nu):
                    kinds[_kind(model, a)] = kinds.get(_kind(model, a), 0) + 1
                have = ", ".join(f"{n} {k}" for k, n in kinds.items()) or "none"
                raise GraspError(
                    f"hand {hand.name!r}: joint {name!r} has no position actuator (its "
                    f"actuators: {have}); accepted: a hand with a position actuator on "
                    "each joint of its fingers and thumb"
                )
    return driven


def _quat(R: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return q


def build_described_scene(
    hand: PreparedHand, scenario: Scenario, friction: float | None = None, with_object=True
) -> Scene:
    """The grasp scene of ``scenario`` on the described ``hand``; see the module docstring.

    Raises:
        GraspError: the hand has no position actuator on a joint it moves.
        PinchError: the hand cannot make the grasp (the reason in one line).
    """
    driven = position_actuators(hand)
    if hand.spec is None:
        raise GraspError(f"hand {hand.name!r}: accepted: a hand from mjhand.hand.prepare")
    plan = plan_grasp(hand.model, hand.home(), scenario)
    s = plan.scenario
    model = hand.model

    def add_wrist(arena, p_world_start, xyaxes) -> None:
        wrist = arena.worldbody.add("body", name="wrist", pos=p_world_start, xyaxes=xyaxes)
        wrist.add("freejoint", name="wrist")
        wrist.add("inertial", pos=[0, 0, 0], mass=1e-3, diaginertia=[1e-7] * 3)
        arena.equality.add(
            "weld", name="wrist", body1="wrist_mocap", body2=wrist, solref=list(MOCAP_WELD_SOLREF)
        )

    arena, p_world_grasp = compose_arena(s, model.opt.timestep, friction, with_object, add_wrist)
    world = mujoco.MjSpec.from_string(arena.to_xml_string(), arena.get_assets())
    part = hand.spec.copy()
    for key in list(part.keys):
        part.delete(key)
    # The arena's solver and sizes, not the hand file's (the attach keeps the parent's).
    part.option.iterations = world.option.iterations
    part.option.impratio = world.option.impratio
    part.option.noslip_iterations = world.option.noslip_iterations
    part.njmax = part.nconmax = -1
    for field in ("body", "jnt", "geom", "site", "cam", "tendon", "actuator", "sensor"):
        setattr(part, f"nuser_{field}", -1)
    distal = {b for chain in CHAIN_BODIES.values() for b in chain[-1:]}
    for geom in part.geoms:
        if geom.contype or geom.conaffinity:
            # The contact of mjhand's hands: no margin (a contact that pushes touches).
            geom.solref, geom.margin, geom.gap = list(HAND_SOLREF), 0.0, 0.0
            if geom.parent.name in distal:
                geom.friction = [PAD_FRICTION, 0.005, 0.0001]
            if friction is not None:
                geom.friction = [friction, 0.005, 0.0001]
    # The fixed joints that no actuator drives are held by an equality at their value.
    home = hand.home()
    for name in hand.description.fixed:
        j = model.joint(name).id
        if j not in driven:
            part.add_equality(
                type=mujoco.mjtEq.mjEQ_JOINT,
                name1=name,
                data=[home[model.jnt_qposadr[j]]] + [0.0] * 10,
            )
    # The palm frame at the wrist body's origin: the hand's world placed by the inverse of
    # the palm's pose at home.
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_kinematics(model, data)
    p_palm, R_palm = hand_frame_of(data)
    frame = world.body("wrist").add_frame(pos=-R_palm.T @ p_palm, quat=_quat(R_palm.T))
    for body in list(part.worldbody.bodies):
        frame.attach_body(body, PREFIX, "")
    scene_model = world.compile()
    return _described_scene(scene_model, hand, s, plan, p_world_grasp, with_object)


def _described_scene(
    model: mujoco.MjModel, hand: PreparedHand, s: Scenario, plan: Plan, p_grasp, has_object
) -> Scene:
    own = hand.model
    chain_of = chain_of_body(own)
    chain_of_geom, thumb_link_of_geom, link_frames = {}, {}, {}
    data = mujoco.MjData(own)
    data.qpos[:] = hand.home()
    mujoco.mj_kinematics(own, data)
    for g in range(model.ngeom):
        body = model.body(model.geom_bodyid[g]).name
        if not body.startswith(PREFIX) or not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        b = own.body(body[len(PREFIX) :]).id
        chain = chain_of.get(b, "palm")
        chain_of_geom[g] = chain
        if chain == "thumb":
            link_frames[g] = _link_frame(own, data, b)
            thumb_link_of_geom[g] = (int(model.geom_bodyid[g]), own.body(b).name, np.eye(3)[1])
    qpos = model.qpos0.copy()
    preshape, close = np.zeros(model.nu), np.zeros(model.nu)
    for j in range(own.njnt):
        target = model.joint(PREFIX + own.joint(j).name)
        qpos[target.qposadr[0]] = plan.preshape[own.jnt_qposadr[j]]
    limits = np.zeros(model.nu)
    for a in range(model.nu):
        mine = own.actuator(model.actuator(a).name[len(PREFIX) :]).id
        lo, hi = own.actuator_ctrlrange[mine]
        adr = own.jnt_qposadr[own.actuator_trnid[mine, 0]]
        preshape[a] = np.clip(plan.preshape[adr], lo, hi)
        close[a] = np.clip(plan.close[adr], lo, hi)
        # The most a position actuator commands within its control range.
        limits[a] = own.actuator_gainprm[mine, 0] * (hi - lo)
    model.actuator_forcelimited[:] = 1
    return assemble_scene(
        model,
        hand,
        s,
        p_grasp,
        has_object,
        chain_of_geom,
        thumb_link_of_geom,
        limits,
        qpos,
        targets=(preshape, close),
        link_frames=link_frames,
    )


def _link_frame(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> np.ndarray:
    """The rotation from a thumb link's frame (x along the link, y its palmar side: where
    its joint flexes it) to its body's frame: the link runs from its joint to the next
    link's joint (to the pulp, on the distal link)."""
    names = list(CHAIN_BODIES["thumb"])
    k = names.index(model.body(body).name)
    joint = model.joint(CHAIN_JOINTS["thumb"][k + 1]).id
    start = data.xanchor[joint]
    if k + 1 < len(names):
        end = data.xanchor[model.joint(CHAIN_JOINTS["thumb"][k + 2]).id]
    else:
        end = data.site(PULP).xpos
    R = data.xmat[body].reshape(3, 3)
    x = R.T @ (end - start)
    x /= np.linalg.norm(x)
    lo, hi = model.jnt_range[joint]
    sign = 1.0 if hi >= -lo else -1.0
    y = sign * np.cross(model.jnt_axis[joint], x)
    y = y - (y @ x) * x
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])
