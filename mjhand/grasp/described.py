"""The can and the phone on a described hand: a grasp solved from the hand's own geometry.

A described hand (:class:`~mjhand.hand.PreparedHand`, any MuJoCo hand under mjhand's names)
has its own actuators, not mjhand's seven. :func:`build_described_scene` puts its compiled
model in the grasp arena (:func:`~mjhand.grasp.scene.compose_arena`: the same backdrop,
object, support, mocap wrist and cameras), and the protocol
(:func:`~mjhand.grasp.protocol.simulate`) runs on it unchanged. The hand is driven through
its own position actuators (:func:`position_actuators`: one on each joint it moves; a hand
without them, MyoHand's muscles, is refused in one line), its fixed joints held at their
values, its couplings (:func:`mjhand.metrics.ik.joint_couplings`) applied to the targets.

Nothing is typed for one hand (:func:`plan_grasp`). Measured on the hand at home, in its
hand frame (body ``palm``): the fingers' MCPs and tips and the palmar surfaces of the palm
and of the fingers. The object's size is its collision geom's.

- ``can`` (a power wrap, the can's axis across the palm): the can just clear of the palm
  (:data:`GAP`), its centre half a radius beyond the MCPs' mean (the fingers' proximal
  phalanges over it, as on the child hand), centred on the MCPs across the palm; the
  fingers open, then closed to their upper limits (the can stops them); the thumb's pulp on
  the can's near, palmar side (within :data:`SECTOR_DEG` of the direction toward the wrist
  and the palm's front).
- ``phone`` (the reading hold): its back :data:`GAP` from the straight fingers' palmar
  surfaces, centred on the fingers between their MCPs and tips; the fingers straight; the
  thumb's pulp on the screen, :data:`INSET` inside its edges.

The thumb's pose is solved on a grid of its mapped joints (:data:`GRID_DEG`, then
:data:`FINE_DEG` about the best): the close pose puts the pulp :data:`PRESS` inside the
object's surface (the position actuators press toward it; the object stops them), its
surface normal within :data:`PAD_CONE_DEG` of facing the object; the preshape puts it
:data:`CLEAR` outside, the thumb's capsules clear of the object and of the hand, nearest
the close pose in joint space (within half :data:`CLEAR`). A pose the thumb cannot take
(the close within :data:`REACH_TOL`) is a grasp the hand cannot make:
:class:`~mjhand.grasp.pads.PinchError`, a failed grasp with its reason
(:func:`mjhand.grasp.check.check_grasp`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.grasp.described_plan import (
    PREFIX,
    Plan,
    chain_of_body,
    hand_frame_of,
    plan_grasp,
    position_actuators,
)
from mjhand.grasp.scenario import GraspError, Scenario
from mjhand.grasp.scene import (
    HAND_SOLREF,
    MOCAP_WELD_SOLREF,
    PAD_FRICTION,
    Scene,
    assemble_scene,
    compose_arena,
)
from mjhand.hand import PreparedHand
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, PULP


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
    plan = plan_grasp(hand, scenario)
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
