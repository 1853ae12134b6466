"""The grasp plan of a described hand: where the can or the phone sits, and the preshape
and closing pose of its fingers and thumb, from the hand's own geometry.

:func:`plan_grasp` measures the hand at home (:mod:`mjhand.grasp.described`'s docstring says
what, for each object); :func:`position_actuators` finds the actuators that drive it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from mjhand.grasp.objects import object_xml
from mjhand.grasp.pads import PinchError
from mjhand.grasp.scenario import GraspError, Scenario
from mjhand.hand import PreparedHand
from mjhand.metrics.ik import joint_couplings
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, FINGER_JOINTS, FINGERS, PULP
from mjhand.units import mm_from_m

SOLVED = ("can", "phone")
"""The scenarios whose grasp :func:`plan_grasp` solves on a described hand."""
GAP = 0.002
"""Between the object and the palm (the can) or the straight fingers (the phone) [m]."""
CLEAR = 0.012
"""The thumb's pulp outside the object's surface in the preshape [m]."""
PRESS = 0.015
"""The thumb's pulp target inside the object's surface in the close pose [m]: the error the
position actuators press with once the object stops the thumb."""
INSET = 0.010
"""The thumb's pulp at least this far inside the phone's edges and the can's ends [m]."""
SECTOR_DEG = 45.0
"""The can's near side: within this of the direction toward the wrist and the palm's front."""
PAD_CONE_DEG = 50.0
"""The pulp's surface normal within this of facing the object."""
REACH_TOL = 0.004
"""The pulp within this of its goal [m], else the thumb cannot make the grasp."""
GRID_DEG = 7.5
FINE_DEG = 2.5
LINK_CLEARANCE = 0.002
"""The thumb's capsules this clear of the object in the preshape [m]."""
PREFIX = "hand/"
"""The prefix the described hand's names take in the grasp arena."""


@dataclass(frozen=True)
class Plan:
    """A grasp made concrete on a described hand: the scenario with the object's pose, and
    the hand's preshape and close poses (qpos of the hand's own model)."""

    scenario: Scenario
    preshape: np.ndarray
    close: np.ndarray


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


def hand_frame_of(data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """The hand frame (body ``palm``) in the world: its origin [m] and rotation."""
    return data.body("palm").xpos.copy(), data.body("palm").xmat.reshape(3, 3).copy()


def _corners(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> np.ndarray:
    """The corners of geom ``g``'s bounding box, world frame (8, 3)."""
    centre, half = model.geom_aabb[g, :3], model.geom_aabb[g, 3:]
    signs = np.array(list(np.ndindex(2, 2, 2))) * 2 - 1
    return data.geom_xpos[g] + (centre + signs * half) @ data.geom_xmat[g].reshape(3, 3).T


def chain_of_body(model: mujoco.MjModel) -> dict[int, str]:
    """Each chain link's body id and the chain it belongs to."""
    out = {}
    for chain, bodies in CHAIN_BODIES.items():
        for b in bodies:
            out[model.body(b).id] = chain
    return out


def _object_shape(name: str) -> tuple[int, np.ndarray]:
    """The object's collision geom: its type and size [m] (one geom at the body's frame)."""
    m = mujoco.MjModel.from_xml_string(object_xml(name))
    (g,) = [g for g in range(m.ngeom) if m.geom_contype[g]]
    return int(m.geom_type[g]), m.geom_size[g].copy()


class _Thumb:
    """The thumb's pulp and its surface normal in the hand frame over a grid of its joints."""

    def __init__(self, hand: PreparedHand, q: np.ndarray):
        self.model = model = hand.model
        self.data = mujoco.MjData(model)
        self.q = q.copy()
        self.joints = [model.joint(j).id for j in CHAIN_JOINTS["thumb"]]
        self.adr = model.jnt_qposadr[self.joints]
        self.couplings = joint_couplings(model)
        site = model.site(PULP)
        self.site, self.body = site.id, int(model.site_bodyid[site.id])
        # The pulp's outward normal, in the distal body: from the nearest point of the
        # distal capsule's axis (or the body's origin) to the pulp.
        point = model.site_pos[site.id]
        axis_point = np.zeros(3)
        for g in range(model.ngeom):
            if model.geom_bodyid[g] == self.body and model.geom_contype[g]:
                if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE:
                    rot = np.zeros(9)
                    mujoco.mju_quat2Mat(rot, model.geom_quat[g])
                    a = rot.reshape(3, 3)[:, 2]
                    c, h = model.geom_pos[g], model.geom_size[g, 1]
                    axis_point = c + np.clip((point - c) @ a, -h, h) * a
                else:
                    axis_point = model.geom_pos[g]
        n = point - axis_point
        self.normal = n / np.linalg.norm(n)

    def pose(self, angles: np.ndarray) -> np.ndarray:
        q = self.q.copy()
        q[self.adr] = angles
        for follower, leader, ratio in self.couplings:
            q[follower] = ratio * q[leader]
        return q

    def measure(self, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pulp positions and normals, hand frame, for each row of joint angles."""
        m, d = self.model, self.data
        pulp, normal = np.empty((len(grid), 3)), np.empty((len(grid), 3))
        for k, angles in enumerate(grid):
            d.qpos[:] = self.pose(angles)
            mujoco.mj_kinematics(m, d)
            origin, R = hand_frame_of(d)
            pulp[k] = (d.site_xpos[self.site] - origin) @ R
            normal[k] = (d.xmat[self.body].reshape(3, 3) @ self.normal) @ R
        return pulp, normal

    def grid(self, step_deg: float, around: np.ndarray | None = None) -> np.ndarray:
        ranges = self.model.jnt_range[self.joints]
        step = math.radians(step_deg)
        axes = []
        for i, (lo, hi) in enumerate(ranges):
            if around is None:
                axes.append(np.linspace(lo, hi, max(2, round((hi - lo) / step) + 1)))
            else:
                axes.append(np.clip(around[i] + step * np.arange(-3, 4), lo, hi))
        return np.unique(np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 4), axis=0)


def _goal_cylinder(pulp, c, axis, u, radius, half):
    """The nearest goal point of each pulp on the can's near sector (radius ``radius`` from
    the axis), and the direction into the can there."""
    w = np.cross(axis, u)
    rel = pulp - c
    t = np.clip(rel @ axis, -half, half)
    phi = np.arctan2(rel @ w, rel @ u)
    phi = np.clip(phi, -math.radians(SECTOR_DEG), math.radians(SECTOR_DEG))
    radial = np.cos(phi)[:, None] * u + np.sin(phi)[:, None] * w
    return c + t[:, None] * axis + radius * radial, -radial


def _goal_plane(pulp, c, n, ex, ey, ax, ay, offset):
    rel = pulp - c
    a = np.clip(rel @ ex, -ax, ax)
    b = np.clip(rel @ ey, -ay, ay)
    goal = c + offset * n + a[:, None] * ex + b[:, None] * ey
    return goal, np.broadcast_to(-n, goal.shape)


def _solve(thumb: _Thumb, goal, weight=None, accept=None) -> tuple[np.ndarray, float]:
    """The grid pose whose pulp is nearest its goal with the pulp facing the object (plus
    ``weight(angles)``), refined once on the fine grid; (angles, distance to goal [m])."""
    cone = math.cos(math.radians(PAD_CONE_DEG))
    best = None
    for step, around in ((GRID_DEG, None), (FINE_DEG, "best")):
        grid = thumb.grid(step, None if around is None else best)
        pulp, normal = thumb.measure(grid)
        target, inward = goal(pulp)
        distance = np.linalg.norm(pulp - target, axis=1)
        cost = distance + (0.0 if weight is None else weight(grid))
        cost[np.sum(normal * inward, axis=1) < cone] = np.inf
        order = np.argsort(cost, kind="stable")
        chosen = None
        for k in order[:400]:
            if not np.isfinite(cost[k]):
                break
            if accept is None or accept(grid[k]):
                chosen = k
                break
        if chosen is None:
            return (best, math.inf) if best is not None else (grid[0], math.inf)
        best, found = grid[chosen], float(distance[chosen])
    return best, found


def plan_grasp(hand: PreparedHand, scenario: Scenario) -> Plan:
    """The scenario (``can`` or ``phone``) made concrete on ``hand`` from its geometry;
    see the module docstring. Raises :class:`~mjhand.grasp.pads.PinchError` when the hand
    cannot make it."""
    s = scenario
    if s.name not in SOLVED:
        raise PinchError(
            f"scenario {s.name!r} is solved on mjhand's own hands only; on a described hand: "
            f"{', '.join(SOLVED)}"
        )
    model = hand.model
    home = hand.home()
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_forward(model, data)
    origin, R = hand_frame_of(data)

    def local(p):
        return (np.asarray(p) - origin) @ R

    mcp = np.array([local(data.xanchor[model.joint(f"{f}_mcp").id]) for f in FINGERS])
    tip = np.array([local(data.site(f"{f}_tip").xpos) for f in FINGERS])
    chain_of = chain_of_body(model)
    palm_z, finger_z = [], []
    for g in range(model.ngeom):
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        if model.geom_bodyid[g] == 0:
            continue
        chain = chain_of.get(int(model.geom_bodyid[g]), "palm")
        z = local(_corners(model, data, g))[:, 2].min()
        if chain == "palm":
            palm_z.append(z)
        elif chain in FINGERS:
            finger_z.append(z)
    _, size = _object_shape(s.object)
    R_ho = s.R_hand_object
    if s.name == "can":
        radius, half = float(size[0]), float(size[1])
        centre = np.array(
            [mcp[:, 0].mean() + radius / 2, mcp[:, 1].mean(), min(palm_z) - GAP - radius]
        )
    else:
        thickness = float(size[2])
        centre = np.array(
            [(mcp[:, 0].mean() + tip[:, 0].mean()) / 2, mcp[:, 1].mean(), min(finger_z)]
        )
        centre[2] -= GAP + thickness
    concrete = replace(s, p_hand_object=centre)

    # The fingers: open for the approach; closed to their upper limits (the can) or kept
    # straight (the phone); the fixed joints at home.
    q_open, q_shut = home.copy(), home.copy()
    for f in FINGERS:
        for j in FINGER_JOINTS:
            jid = model.joint(f"{f}_{j}").id
            lo, hi = model.jnt_range[jid]
            q_open[model.jnt_qposadr[jid]] = np.clip(0.0, lo, hi)
            q_shut[model.jnt_qposadr[jid]] = hi if s.name == "can" else np.clip(0.0, lo, hi)

    thumb = _Thumb(hand, q_open)
    if s.name == "can":
        axis = R_ho[:, 2]
        u = np.array([-1.0, 0.0, -1.0])
        u = u - (u @ axis) * axis
        u /= np.linalg.norm(u)
        length = half - INSET

        def goal(offset):
            return lambda p: _goal_cylinder(p, centre, axis, u, radius + offset, length)

        def inside(points):
            rel = points - centre
            along = rel @ axis
            radial = np.linalg.norm(rel - np.outer(along, axis), axis=1)
            return np.maximum(radial - radius, np.abs(along) - half)
    else:
        normal = R_ho[:, 2]
        ax, ay = float(size[0]) - INSET, float(size[1]) - INSET

        def goal(offset):
            return lambda p: _goal_plane(
                p, centre, normal, R_ho[:, 0], R_ho[:, 1], ax, ay, thickness + offset
            )

        def inside(points):
            rel = (points - centre) @ R_ho
            return np.max(np.abs(rel) - size, axis=1)

    close, reach = _solve(thumb, goal(-PRESS))
    what = "the can's near side" if s.name == "can" else "the phone's screen"
    if reach > REACH_TOL:
        raise PinchError(
            f"the thumb's pulp comes no closer than {mm_from_m(reach):.1f} mm to {what} "
            f"pressed {mm_from_m(PRESS):g} mm in, facing it within {PAD_CONE_DEG:g} deg "
            f"(accepted: {mm_from_m(REACH_TOL):g} mm)"
        )
    clear = _Clearance(hand, q_open, inside)
    pre, reach = _solve(
        thumb,
        goal(CLEAR),
        weight=lambda grid: 0.01 * np.linalg.norm(grid - close, axis=1),
        accept=lambda angles: clear.ok(thumb.pose(angles)),
    )
    if reach > CLEAR / 2:
        raise PinchError(
            f"no preshape puts the thumb's pulp {mm_from_m(CLEAR):g} mm off {what} with the "
            f"thumb clear of it and of the hand (nearest {mm_from_m(reach):.1f} mm; "
            f"accepted: {mm_from_m(CLEAR / 2):g} mm)"
        )
    q_pre = thumb.pose(pre)
    q_close = _couple(thumb.pose(close), q_shut, thumb.adr, thumb.couplings)
    return Plan(concrete, q_pre, q_close)


def _couple(q_thumb: np.ndarray, q_fingers: np.ndarray, adr, couplings) -> np.ndarray:
    q = q_fingers.copy()
    q[adr] = q_thumb[adr]
    for follower, leader, ratio in couplings:
        q[follower] = ratio * q[leader]
    return q


class _Clearance:
    """Whether the thumb, at a pose, is clear of the object (its capsules' axes sampled) and
    of the rest of the hand (MuJoCo's own collision of the hand)."""

    def __init__(self, hand: PreparedHand, q: np.ndarray, inside):
        self.model = model = hand.model
        self.data = mujoco.MjData(model)
        self.inside = inside
        thumb = {model.body(b).id for b in CHAIN_BODIES["thumb"]}
        self.geoms = [
            g
            for g in range(model.ngeom)
            if model.geom_bodyid[g] in thumb
            and (model.geom_contype[g] or model.geom_conaffinity[g])
        ]

    def ok(self, q: np.ndarray) -> bool:
        m, d = self.model, self.data
        d.qpos[:] = q
        mujoco.mj_forward(m, d)
        for i in range(d.ncon):
            c = d.contact[i]
            if (c.geom1 in self.geoms or c.geom2 in self.geoms) and c.dist < -0.001:
                return False
        origin, R = hand_frame_of(d)
        for g in self.geoms:
            points = _axis_points(m, d, g)
            r = m.geom_size[g, 0]
            if np.min(self.inside((points - origin) @ R)) < r + LINK_CLEARANCE:
                return False
        return True


def _axis_points(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> np.ndarray:
    x = data.geom_xmat[g].reshape(3, 3)[:, 2]
    half = model.geom_size[g, 1] if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE else 0.0
    return data.geom_xpos[g] + np.outer(np.linspace(-half, half, 7), x)
