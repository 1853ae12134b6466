"""The power grasps solved on any hand from its own geometry: where the object sits, and the
preshape and closing pose of its fingers and thumb.

One planner serves mjhand's own hands (:func:`resolve_power`, the scene's actuator targets)
and the described ones (:mod:`mjhand.grasp.described`): :func:`plan_grasp` reads a compiled
hand under mjhand's names (joints, bodies, sites; the hand frame is body ``palm``) at its
``home`` pose. A scenario says which grasp it is (``[power] grasp``, :data:`GRASPS`); the
rest is measured on the hand, in its hand frame: the fingers' MCPs and tips and the palmar
surfaces of the palm and of the fingers. The object's size is its collision geom's.

- ``wrap`` (the can, a cylinder, its axis across the palm; the tennis ball, a sphere): the
  object at one of :data:`WRAP_PLACES` beyond the MCPs' mean and below the palm (lower while
  the open thumb is in its way), centred on the MCPs across the palm; the fingers open,
  then closed to their upper limits (the object stops them); the thumb's pulp on the
  object's near, palmar side (within :data:`~mjhand.grasp.goals.SECTOR_DEG` of the direction
  toward the wrist and the palm's front), opposite the fingers (a can: between the index's
  and the little finger's MCP along its axis).
- ``flat`` (the phone's reading hold: a box): its back :data:`GAP` from the straight
  fingers' palmar surfaces, between their MCPs and tips, its near edge clear of the palm's
  front; the fingers straight; the thumb's pulp on the screen,
  :data:`~mjhand.grasp.goals.INSET` inside its edges and opposite the middle of the fingers
  (between the middle's and the ring's MCP).

The thumb's pose is solved on a grid of its joints (:data:`GRID_DEG`, then :data:`FINE_DEG`
about the best), a follower set by its coupling: the close pose puts the pulp :data:`PRESS`
inside the object's surface, its surface normal within :data:`PAD_CONE_DEG` of facing the
object, the thumb clear of the rest of the hand; the preshape puts it :data:`CLEAR` outside,
the thumb's capsules clear of the object and of the hand, nearest the close pose in joint
space (within half :data:`CLEAR`; facing the object if the thumb can, else in any
orientation: a short thumb stands beside a large can as a post). The closing command then
goes on past the close pose, along the way from the preshape, by the error at which the
thumb's position actuators reach their force limit (:func:`press_angle`): the object stops
the thumb and it presses with its full force, whatever the hand's size. A pose the thumb
cannot take (the close within :data:`REACH_TOL`) is a grasp the hand cannot make:
:class:`~mjhand.grasp.errors.PinchError`, a failed grasp with its reason
(:func:`mjhand.grasp.check.check_grasp`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import mujoco
import numpy as np

from mjhand.grasp.errors import PinchError
from mjhand.grasp.extent import HandExtent, hand_extent, hand_frame_of
from mjhand.grasp.goals import object_surface
from mjhand.grasp.objects import object_xml
from mjhand.grasp.scenario import GRASPS, Scenario, load_scenario, scenario_names
from mjhand.model import HandModel
from mjhand.model.compiled import joint_couplings
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, FINGER_JOINTS, FINGERS, PULP
from mjhand.units import mm_from_m, rad_from_deg

GAP = 0.002
"""Between the object and the palm (a wrap) or the straight fingers (a flat hold) [m]."""
CLEAR = 0.012
"""The thumb's pulp outside the object's surface in the preshape [m]."""
PRESS = 0.015
"""The thumb's pulp target inside the object's surface in the close pose [m]; the command
goes on past it by :func:`press_angle`."""
PAD_CONE_DEG = 50.0
"""The pulp's surface normal within this of facing the object."""
REACH_TOL = 0.004
"""The pulp within this of its goal [m], else the thumb cannot make the grasp."""
GRID_DEG = 7.5
"""The step of the coarse grid over the thumb's joints [deg]."""
FINE_DEG = 2.5
"""The step of the fine grid about the coarse grid's best [deg]."""
LINK_CLEARANCE = 0.002
"""The thumb's capsules this clear of the object in the preshape [m]."""
PRESHAPE_TOL = CLEAR
"""The preshape's pulp within this of its goal [m] (:data:`CLEAR` off the object): the
nearest pose clear of the object all along the approach."""
WRAP_PLACES = tuple(
    (offset, gap) for gap in (0.0, 0.3, 0.6) for offset in (0.5, 0.75, 1.0, 1.25, 1.5)
)
"""Where a wrapped object may sit, in its radii: its centre ``offset`` beyond the MCPs' mean,
and ``gap`` more below the palm than :data:`GAP`. The first puts the proximal phalanges over
it, just clear of the palm (the child hand holds the can there); longer fingers wrap it
further out and lower, where their closing does not push it away from the palm first.
:func:`mjhand.grasp.check.check_grasp` simulates them in turn and keeps the first the hand
holds."""
LOWER_STEP = 0.001
"""A wrapped object goes this much lower at a time until the open thumb clears it [m]."""
APPROACH_SAMPLES = 13
"""Points of the approach at which the preshape must be clear of the object."""


@dataclass(frozen=True)
class Plan:
    """A grasp made concrete on a hand: the scenario with the object's pose, and the hand's
    preshape and close poses (qpos of the hand's own model; the close pose is the closing
    command, past where the object stops the thumb)."""

    scenario: Scenario
    preshape: np.ndarray
    close: np.ndarray


def _object_shape(name: str) -> tuple[int, np.ndarray]:
    """The object's collision geom: its type and size [m] (one geom at the body's frame)."""
    m = mujoco.MjModel.from_xml_string(object_xml(name))
    (g,) = [g for g in range(m.ngeom) if m.geom_contype[g]]
    return int(m.geom_type[g]), m.geom_size[g].copy()


class _Thumb:
    """The thumb's pulp and its surface normal in the hand frame over a grid of its joints."""

    def __init__(self, model: mujoco.MjModel, q: np.ndarray):
        self.model = model
        self.data = mujoco.MjData(model)
        self.q = q.copy()
        self.couplings = joint_couplings(model)
        followers = {f for f, _, _ in self.couplings}
        # The joints a coupling sets need no axis of the grid.
        joints = [model.joint(j).id for j in CHAIN_JOINTS["thumb"]]
        self.joints = [j for j in joints if model.jnt_qposadr[j] not in followers]
        self.adr = model.jnt_qposadr[self.joints]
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
        step = rad_from_deg(step_deg)
        axes = []
        for i, (lo, hi) in enumerate(ranges):
            if around is None:
                axes.append(np.linspace(lo, hi, max(2, round((hi - lo) / step) + 1)))
            else:
                axes.append(np.clip(around[i] + step * np.arange(-3, 4), lo, hi))
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1)
        return np.unique(grid.reshape(-1, len(axes)), axis=0)


def _solve(thumb: _Thumb, goal, weight=None, accept=None, cone_deg=PAD_CONE_DEG):
    """The grid pose whose pulp is nearest its goal with the pulp facing the object within
    ``cone_deg`` (plus ``weight(angles)``), refined once on the fine grid; (angles, distance
    to goal [m])."""
    cone = math.cos(rad_from_deg(cone_deg))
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


def plan_grasp(model: mujoco.MjModel, home: np.ndarray, scenario: Scenario) -> Plan:
    """The power grasp ``scenario`` (its ``[power]``) made concrete on the hand ``model`` at
    its ``home`` qpos, from its geometry; see the module docstring. Raises
    :class:`~mjhand.grasp.errors.PinchError` when the hand cannot make it."""
    s = scenario
    if s.power not in GRASPS:
        raise PinchError(
            f"scenario {s.name!r} is solved on mjhand's own hands only; on a described hand: "
            f"the power grasps ({', '.join(GRASPS)})"
        )
    wrap = s.power == "wrap"
    extent = hand_extent(model, home)
    kind, size = _object_shape(s.object)
    centre = _object_centre(s, size, extent)
    q_open, q_shut = _finger_poses(model, home, wrap)
    thumb = _Thumb(model, q_open)
    ball = kind == mujoco.mjtGeom.mjGEOM_SPHERE
    goal, inside = object_surface(wrap, ball, size, centre, s.R_hand_object, extent.mcp)
    clear = _Clearance(model, _swept(inside, s.start_offset))
    if wrap:
        _lower_under_thumb(thumb, clear, centre, float(size[0]))
    concrete = replace(s, p_hand_object=centre.copy())
    what = f"the {s.object}'s near side" if wrap else f"the {s.object}'s screen"
    close = _close_pose(thumb, goal, what)
    pre = _preshape(thumb, close, goal, clear, what)
    close = _pressed(thumb, close, pre)
    q_pre = thumb.pose(pre)
    q_close = _couple(thumb.pose(close), q_shut, thumb.adr, thumb.couplings)
    return Plan(concrete, q_pre, q_close)


def _object_centre(s: Scenario, size: np.ndarray, extent: HandExtent) -> np.ndarray:
    """Where the object sits, hand frame [m]: a wrap's at its place (:data:`WRAP_PLACES`)
    beyond the MCPs and below the palm, a flat hold's :data:`GAP` below the fingers."""
    mcp, tip = extent.mcp, extent.tip
    if s.power == "wrap":
        radius = float(size[0])
        offset, gap = WRAP_PLACES[0] if s.wrap_place is None else s.wrap_place
        return np.array(
            [
                mcp[:, 0].mean() + radius * offset,
                mcp[:, 1].mean(),
                min(extent.palm_z) - GAP - radius * (1.0 + gap),
            ]
        )
    thickness = float(size[2])
    # Between the MCPs and the tips, its near edge clear of the palm's front (a phone
    # wider than short fingers are long overhangs the tips instead).
    width = float(np.abs(s.R_hand_object[0, :] * size).max())
    along = max((mcp[:, 0].mean() + tip[:, 0].mean()) / 2, max(extent.palm_x) + GAP + width)
    centre = np.array([along, mcp[:, 1].mean(), min(extent.finger_z)])
    centre[2] -= GAP + thickness
    return centre


def _finger_poses(model: mujoco.MjModel, home: np.ndarray, wrap: bool):
    """The fingers open for the approach; closed to their upper limits (a wrap) or kept
    straight (a flat hold); the fixed joints at home: (open, shut) qpos."""
    q_open, q_shut = home.copy(), home.copy()
    for f in FINGERS:
        for j in FINGER_JOINTS:
            jid = model.joint(f"{f}_{j}").id
            lo, hi = model.jnt_range[jid]
            q_open[model.jnt_qposadr[jid]] = np.clip(0.0, lo, hi)
            q_shut[model.jnt_qposadr[jid]] = hi if wrap else np.clip(0.0, lo, hi)
    return q_open, q_shut


def _swept(inside, start_offset: np.ndarray):
    """``inside`` of the object swept back along the approach (the hand comes from
    ``start_offset``), hand frame: a preshape clear of it is clear all along the approach."""
    sweep = np.linspace(0.0, 1.0, APPROACH_SAMPLES)

    def swept(points):
        return np.min([inside(points + f * start_offset) for f in sweep], axis=0)

    return swept


def _lower_under_thumb(thumb: _Thumb, clear: _Clearance, centre: np.ndarray, radius: float):
    """A wrap's ``centre`` lowered in place until the open thumb clears the object's
    approach: a thumb based below the palm's face lies, open, below it."""
    open_thumb = thumb.pose(thumb.model.jnt_range[thumb.joints][:, 0])
    for _ in range(round(radius / LOWER_STEP)):
        if clear.ok(open_thumb):
            break
        centre[2] -= LOWER_STEP


def _close_pose(thumb: _Thumb, goal, what: str) -> np.ndarray:
    """The thumb's close pose: its pulp :data:`PRESS` into ``what``, the thumb clear of the
    hand; :class:`~mjhand.grasp.errors.PinchError` beyond :data:`REACH_TOL`."""
    free = _Clearance(thumb.model, None)
    close, reach = _solve(thumb, goal(-PRESS), accept=lambda q: free.ok(thumb.pose(q)))
    if reach > REACH_TOL:
        raise PinchError(
            f"the thumb's pulp comes no closer than {mm_from_m(reach):.1f} mm to {what} "
            f"pressed {mm_from_m(PRESS):g} mm in, facing it within {PAD_CONE_DEG:g} deg, "
            f"the thumb clear of the hand (accepted: {mm_from_m(REACH_TOL):g} mm)"
        )
    return close


def _preshape(thumb: _Thumb, close: np.ndarray, goal, clear: _Clearance, what: str):
    """The thumb's preshape: its pulp :data:`CLEAR` off ``what``, clear of the object and the
    hand, nearest ``close`` (facing the object if it can); else ``close`` backed off toward
    the open thumb; :class:`~mjhand.grasp.errors.PinchError` if neither is clear."""
    for cone in (PAD_CONE_DEG, 180.0):
        pre, reach = _solve(
            thumb,
            goal(CLEAR),
            weight=lambda grid: 0.01 * np.linalg.norm(grid - close, axis=1),
            accept=lambda q: clear.ok(thumb.pose(q)),
            cone_deg=cone,
        )
        if reach <= PRESHAPE_TOL:
            break
    if reach > PRESHAPE_TOL:
        # No pose stands off the object where the thumb can close from: back the close pose
        # off toward the open thumb (its joints at their lower limits, the paper's 0 deg pose
        # lying in the web space) until the thumb is clear all along the approach.
        pre = _backed_off(thumb, close, clear)
        if pre is None:
            raise PinchError(
                f"no preshape puts the thumb's pulp {mm_from_m(CLEAR):g} mm off {what} with "
                f"the thumb clear of it and of the hand (nearest {mm_from_m(reach):.1f} mm; "
                f"accepted: {mm_from_m(PRESHAPE_TOL):g} mm), and the open thumb is not clear"
            )
    return pre


def _pressed(thumb: _Thumb, close: np.ndarray, pre: np.ndarray) -> np.ndarray:
    """The closing command: on past ``close``, away from ``pre``, by the thumb's actuators'
    saturating error (:func:`press_angle`), within the joints' limits."""
    way = close - pre
    if np.abs(way).max() > 0:
        model = thumb.model
        lo, hi = model.jnt_range[thumb.joints].T
        close = np.clip(close + press_angle(model, thumb.joints) * way / np.abs(way).max(), lo, hi)
    return close


def _backed_off(thumb: _Thumb, close: np.ndarray, clear: _Clearance) -> np.ndarray | None:
    """The first pose clear of the object and the hand on the way from ``close`` to the open
    thumb (its joints at their lower limits), in :data:`FINE_DEG` steps; ``None`` if none."""
    open_thumb = thumb.model.jnt_range[thumb.joints][:, 0]
    steps = max(1, math.ceil(np.abs(open_thumb - close).max() / rad_from_deg(FINE_DEG)))
    for f in np.linspace(0.0, 1.0, steps + 1)[1:]:
        q = close + f * (open_thumb - close)
        if clear.ok(thumb.pose(q)):
            return q
    return None


def solved_names() -> list[str]:
    """The shipped scenarios that are power grasps (``[power]``): the ones a described hand
    makes."""
    return [n for n in scenario_names() if load_scenario(n).power is not None]


def resolve_power(s: Scenario, hand: HandModel) -> Scenario:
    """The power grasp ``s`` made concrete on mjhand's own ``hand``: the object's centre and
    the seven actuators' preshape and close targets (each its joint's planned angle), its
    ``power`` then ``None`` (solved); ``s`` unchanged when it is not a power grasp."""
    if s.power is None:
        return s
    model = mujoco.MjModel.from_xml_string(hand.hand_xml)
    plan = plan_grasp(model, model.key_qpos[model.key("home").id], s)

    def targets(q: np.ndarray) -> dict[str, float]:
        return {
            a.name: float(q[model.jnt_qposadr[model.joint(a.joint).id]])
            for a in hand.geometry.actuators
        }

    return replace(
        plan.scenario, preshape=targets(plan.preshape), close=targets(plan.close), power=None
    )


def press_angle(model: mujoco.MjModel, joints) -> float:
    """The error [rad] at which the position actuators of ``joints`` reach their force
    limit (the largest of them; 0 for actuators without a limit)."""
    out = 0.0
    for a in range(model.nu):
        if model.actuator_trnid[a, 0] in joints and model.actuator_forcelimited[a]:
            kp = model.actuator_gainprm[a, 0]
            if kp > 0:
                out = max(out, float(model.actuator_forcerange[a, 1]) / kp)
    return out


def _couple(q_thumb: np.ndarray, q_fingers: np.ndarray, adr, couplings) -> np.ndarray:
    q = q_fingers.copy()
    q[adr] = q_thumb[adr]
    for follower, leader, ratio in couplings:
        q[follower] = ratio * q[leader]
    return q


class _Clearance:
    """Whether the thumb, at a pose, is clear of the object (its capsules' axes sampled;
    ``inside`` ``None``: not checked) and of the rest of the hand (MuJoCo's own collision of
    the hand)."""

    def __init__(self, model: mujoco.MjModel, inside):
        self.model = model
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
        if self.inside is None:
            return True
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
