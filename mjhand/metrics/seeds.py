"""Start points for the contact IK: the sampled pose nearest a target.

A far start costs the contact IK hundreds of small steps. Here the thumb's reachable set is
sampled once per model on a regular grid of its DoFs (its site positions, by a vectorised
forward kinematics read from the compiled ``MjModel``), and so is each finger's target over
its flexion. For a target, the pairs (thumb sample, finger sample) whose site and target lie
closest are the candidate starts, nearest first: a few millimetres from the answer, on the
grid's resolution. :class:`~mjhand.metrics.ik.ContactIK` checks each candidate with MuJoCo's
collision detection and walks from the first clear one.

Everything here is read from the model (body and joint frames, couplings, sites), so it
works for any hand whose chains are hinge joints; a test holds the positions equal to
``mj_kinematics``.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from scipy.spatial import cKDTree

from mjhand.metrics.targets import TargetPoint
from mjhand.model.kinematics import times, turned
from mjhand.units import rad_from_deg

THUMB_STEP_DEG = 5.0
"""Grid step of the thumb's DoFs [deg]: the nearest sample is a few mm from any pose."""
FINGER_STEP_DEG = 2.0
"""Grid step of the opposed finger's flexion [deg]."""
CANDIDATES = 48
"""How many nearest (thumb, finger) pairs are offered as starts, nearest first."""
NEIGHBOURS = 12
"""Thumb samples looked up per finger sample; the candidates are the nearest pairs among
them."""


@dataclass(frozen=True)
class ChainGrid:
    """A chain's joints sampled on a grid of its leading DoFs, couplings exact.

    ``q`` holds the chain's joint angles (N, joints) [rad], ``frames`` each chain body's
    pose in the frame of the chain's root parent body: rotations (N, 3, 3), origins (N, 3).
    """

    joints: tuple[int, ...]
    """Joint ids, chain order."""
    bodies: tuple[int, ...]
    q: np.ndarray
    frames: dict[int, tuple[np.ndarray, np.ndarray]]

    @classmethod
    def of(
        cls,
        model: mujoco.MjModel,
        joints: list[int],
        couplings: list[tuple[int, int, float]],
        step: float,
    ) -> ChainGrid:
        """Sample the chain of hinge ``joints`` (root first) every ``step`` [rad].

        ``couplings`` are (follower qpos address, leader qpos address, ratio); a joint
        whose follower address is listed follows its leader, the others are gridded.
        """
        adr = [int(model.jnt_qposadr[j]) for j in joints]
        follows = {f: (ld, r) for f, ld, r in couplings if f in adr}
        leaders = [k for k, a in enumerate(adr) if a not in follows]
        axes = []
        for k in leaders:
            lo, hi = model.jnt_range[joints[k]]
            axes.append(np.linspace(lo, hi, int(np.ceil((hi - lo) / step - 1e-9)) + 1))
        mesh = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, len(leaders))
        q = np.zeros((len(mesh), len(joints)))
        q[:, leaders] = mesh
        for k, a in enumerate(adr):
            if a in follows:
                leader, ratio = follows[a]
                q[:, k] = ratio * q[:, adr.index(leader)]
        bodies = chain_path(model, [int(model.jnt_bodyid[j]) for j in joints])
        frames = body_frames(model, bodies, joints, q)
        return cls(tuple(joints), tuple(bodies), q, frames)

    def points(self, body: int, local: np.ndarray) -> np.ndarray:
        """A point fixed on ``body`` (3,), or moving on it (N, 3) [m], for every sample."""
        rot, pos = self.frames[body]
        if local.ndim == 1:
            return pos + rot @ local
        return pos + np.einsum("nij,nj->ni", rot, local)


def chain_path(model: mujoco.MjModel, bodies: list[int]) -> list[int]:
    """Every body from the first of ``bodies`` down to the last, root first: a chain's
    bodies with those between them that carry none of its joints (a described thumb's hub).
    For mjhand's hands, ``bodies`` itself (without repeats)."""
    path = [int(bodies[-1])]
    top = min(int(b) for b in bodies)  # a parent's id is below its children's
    while path[-1] != top and path[-1] > 0:
        path.append(int(model.body_parentid[path[-1]]))
    return path[::-1]


def body_frames(
    model: mujoco.MjModel, bodies: list[int], joints: list[int], q: np.ndarray
) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Each body of a chain (root first) in its root parent's frame, for each row of ``q``
    (the chain's hinge ``joints``' angles, (N, joints) [rad]): rotations (N, 3, 3) and
    origins (N, 3) [m]."""
    n = len(q)
    frames: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    parent_frame = (np.broadcast_to(np.eye(3), (n, 3, 3)), np.zeros((n, 3)))
    for body in bodies:
        prot, ppos = frames.get(int(model.body_parentid[body]), parent_frame)
        local = np.zeros(9)
        mujoco.mju_quat2Mat(local, model.body_quat[body])
        rot = times(prot, local.reshape(3, 3))
        pos = ppos + times(prot, model.body_pos[body])
        # A body's hinges turn in the model's order, whatever the order of ``joints``.
        for k in sorted(range(len(joints)), key=lambda k: joints[k]):
            joint = joints[k]
            if model.jnt_bodyid[joint] != body:
                continue
            # A hinge through ``anchor`` (body frame): x -> anchor + R(a, q) (x - anchor).
            anchor = model.jnt_pos[joint]
            before = times(rot, anchor)
            rot = turned(rot, model.jnt_axis[joint], q[:, k])
            pos = pos + before - times(rot, anchor)
        frames[body] = (rot, pos)
    return frames


class SeedTable:
    """The thumb's sampled site cloud, and candidate starts for any target.

    Args:
        model: the compiled hand.
        thumb: the thumb's joint ids, root first.
        couplings: as :func:`mjhand.model.compiled.joint_couplings`.
    """

    def __init__(self, model: mujoco.MjModel, thumb: list[int], couplings):
        self.model, self.couplings = model, couplings
        self.thumb = ChainGrid.of(model, thumb, couplings, rad_from_deg(THUMB_STEP_DEG))
        self._clouds: dict[int, cKDTree] = {}
        self._fingers: dict[tuple[int, ...], ChainGrid] = {}

    def cloud(self, site: int) -> cKDTree:
        """The thumb site's positions over the thumb grid (thumb root parent's frame)."""
        if site not in self._clouds:
            body = int(self.model.site_bodyid[site])
            self._clouds[site] = cKDTree(self.thumb.points(body, self.model.site_pos[site]))
        return self._clouds[site]

    def candidates(
        self,
        site: int,
        target: TargetPoint,
        finger: list[int] | None,
        data: mujoco.MjData,
    ) -> list[tuple[np.ndarray, list[tuple[int, float]], float]]:
        """Candidate starts for bringing thumb ``site`` onto ``target``, nearest first.

        Args:
            site: the thumb site's id.
            target: the target point (on a finger chain or a fixed body).
            finger: the moving finger's joint ids, root first, or None (target fixed).
            data: the start pose after ``mj_kinematics``; it places the chains' root
                parents (which the chains' joints do not move) and a fixed target.

        Returns:
            (thumb joint angles, [(finger qpos address, angle)], site-to-target distance
            [m]) for up to :data:`CANDIDATES` pairs.
        """
        tree = self.cloud(site)
        if finger is None:
            rot = data.xmat[target.body].reshape(3, 3)
            where = (data.xpos[target.body] + rot @ target.local(self.model, data))[None]
            grid_q = np.zeros((1, 0))
            fadr: list[int] = []
        else:
            key = tuple(finger)
            if key not in self._fingers:
                self._fingers[key] = ChainGrid.of(
                    self.model, finger, self.couplings, rad_from_deg(FINGER_STEP_DEG)
                )
            grid = self._fingers[key]
            if target.offset is not None:
                local = target.offset
            else:
                local = target.crease(grid.q[:, grid.joints.index(target.joint)])
            where = _to_world(self.model, data, grid, grid.points(target.body, local))
            grid_q = grid.q
            fadr = [int(self.model.jnt_qposadr[j]) for j in finger]
        # Into the thumb's root parent frame, where the cloud is.
        parent = int(self.model.body_parentid[self.thumb.bodies[0]])
        where = (where - data.xpos[parent]) @ data.xmat[parent].reshape(3, 3)
        k = min(NEIGHBOURS, tree.n)
        distance, index = tree.query(where, k=k)
        distance, index = distance.reshape(len(where), k), index.reshape(len(where), k)
        best = np.argsort(distance, axis=None, kind="stable")[:CANDIDATES]
        rows, cols = np.divmod(best, k)
        thumb_q = self.thumb.q[index[rows, cols]]
        near = distance[rows, cols].tolist()
        return [
            (thumb_q[i], list(zip(fadr, grid_q[row].tolist(), strict=True)), near[i])
            for i, row in enumerate(rows.tolist())
        ]


def _to_world(model, data, grid: ChainGrid, points: np.ndarray) -> np.ndarray:
    parent = int(model.body_parentid[grid.bodies[0]])
    return points @ data.xmat[parent].reshape(3, 3).T + data.xpos[parent]
