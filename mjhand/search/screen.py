"""The reach screen: a lower bound on each Kapandji target's error, for any thumb base.

The thumb's reachable pulp positions do not depend on its base: they are sampled once in
the thumb base frame and stored as a distance field; each base moves them rigidly. For each
target, the smallest distance between the pulp set and the target over the finger's
flexion, minus bounds on what the sampling and the field can miss (the joint steps times the
lever arms, the voxel diagonal), is a lower bound on the error any IK solution can have. The
search (:mod:`mjhand.search.grid`) rejects a base only when that bound exceeds the
tolerance for some target.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mjhand.metrics.targets import chain_target
from mjhand.model.geometry import HandGeometry
from mjhand.model.kinematics import chain_grid, grid_points, link_frames
from mjhand.names import CREASE_JOINTS, FINGERS, POSITIONS
from mjhand.runner import local_cores
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg


def _levers(chain, link_index: int, local: np.ndarray) -> list[float]:
    """Per joint of ``chain``: an upper bound on its distance to a point of link ``link_index``.

    A joint sits at its link's origin; links are consecutive along x, so the point is at most
    the lengths between plus its distance from its own link's origin away [m]. ``local`` is
    the point in its link's frame, (3,) or (N, 3) for a point that moves on the link.
    """
    out = []
    radius = float(np.linalg.norm(np.atleast_2d(local), axis=-1).max())
    for k, link in enumerate(chain.links):
        reach = sum(chain.links[m].length for m in range(k, link_index)) + radius
        out.extend([reach if k <= link_index else 0.0] * len(link.joints))
    return out


def _step_bound(geometry: HandGeometry, chain, levers: list[float], steps: np.ndarray) -> float:
    """How far the point can be from the nearest grid sample [m].

    The nearest sample differs by at most half a step on each actuated DoF; moving one DoF at
    a time, each joint it drives (the follower at its ratio) swings the point along an arc
    no longer than lever * angle.
    """
    names = [j.name for j in chain.joints]
    ratio = {c.follower: (c.leader, c.ratio) for c in geometry.couplings if c.follower in names}
    total = 0.0
    for j, name in enumerate(names):
        leader, r = ratio.get(name, (name, 1.0))
        total += abs(r) * levers[j] * steps[names.index(leader)] / 2
    return total


def _grid_steps(chain, samples: np.ndarray) -> np.ndarray:
    return np.array(
        [(j.range[1] - j.range[0]) / (n - 1) for j, n in zip(chain.joints, samples, strict=True)]
    )


@dataclass
class ReachScreen:
    """Lower bounds on each target's pulp-to-target error, for any thumb base.

    Build with :meth:`of`; :meth:`bounds` then takes bases in bulk.
    """

    field: np.ndarray
    """Distance from each voxel centre to the nearest sampled pulp position [m]."""
    origin: np.ndarray
    voxel: float
    targets: np.ndarray
    """(16, S, 3) target positions over the finger's flexion, hand frame [m]."""
    slack: np.ndarray
    """(16,) what the sampling and the field can miss, per target [m]."""

    @classmethod
    def of(
        cls,
        geometry: HandGeometry,
        *,
        thumb_step_deg: float = 1.0,
        finger_step_deg: float = 1.0,
        voxel_mm: float = 0.5,
    ) -> ReachScreen:
        thumb = geometry.chain("thumb")
        in_base = thumb.in_base_frame()
        pulp_link, pulp = thumb.site("thumb_pulp")
        cloud, samples = grid_points(
            geometry, in_base, rad_from_deg(thumb_step_deg), pulp_link, pulp
        )
        thumb_slack = _step_bound(
            geometry, thumb, _levers(thumb, pulp_link, pulp), _grid_steps(thumb, samples)
        )
        voxel = m_from_mm(voxel_mm)
        index = np.floor(cloud / voxel).astype(np.int64)
        origin = index.min(axis=0) - 2
        empty = np.ones(index.max(axis=0) - origin + 3, dtype=bool)
        local = index - origin
        empty[local[:, 0], local[:, 1], local[:, 2]] = False
        distance = ndimage.distance_transform_edt(empty).astype(np.float32) * voxel
        targets, slack = [], []
        for finger in FINGERS:
            chain = geometry.chain(finger)
            qf, fsamples = chain_grid(geometry, chain, rad_from_deg(finger_step_deg))
            frames = link_frames(chain, qf)
            for position in POSITIONS:
                k, local = chain_target(chain, position)
                rot, pos = frames[k]
                points = local(qf)
                targets.append(pos + np.einsum("nij,nj->ni", rot, points))
                levers = _levers(chain, k, points)
                if position in CREASE_JOINTS:
                    # A crease also slides on its link as its joint turns: add its speed.
                    fine = np.linspace(*chain.joints[k].range, 1001)
                    speed = np.linalg.norm(np.diff(local(np.repeat(fine[:, None], 3, 1)), axis=0))
                    levers[k] += float(speed.max() / (fine[1] - fine[0]))
                finger_slack = _step_bound(geometry, chain, levers, _grid_steps(chain, fsamples))
                # Voxel centres stand for both points: each may be half a diagonal away.
                slack.append(thumb_slack + finger_slack + math.sqrt(3.0) * voxel)
        return cls(
            distance, origin.astype(np.float64) * voxel, voxel, np.array(targets), np.array(slack)
        )

    def bounds(self, bases: np.ndarray, chunk: int = 512, progress=None) -> np.ndarray:
        """(N, 16) lower bounds on the error [mm] for bases (N, 4): x, y, z [mm], theta [deg].

        In each base's frame a target is R(theta)^T (p - t): the rotated targets are shared
        by the bases of one theta, and a base only shifts them by R(theta)^T t. Voxel
        coordinates in float32 (a voxel's 1e-7 relative error is far inside the slack).
        Chunks of bases run in threads, one a core (numpy releases the GIL in them); each
        writes its own rows, so the result does not depend on the threads. ``progress``: a
        :class:`mjhand.progress.Progress` factory, advanced by bases.
        """
        from mjhand.progress import Silent

        out = np.empty((len(bases), len(self.targets)))
        shape = np.array(self.field.shape)
        top = (shape - 1).astype(np.float32)
        parts = []
        for theta in np.unique(bases[:, 3]):
            rows = np.flatnonzero(bases[:, 3] == theta)
            c, s = math.cos(rad_from_deg(theta)), math.sin(rad_from_deg(theta))
            rt = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # R(theta)^T
            # Voxel coordinates, continuous: a voxel's index is the floor.
            targets = ((self.targets @ rt.T - self.origin) / self.voxel).astype(np.float32)
            shifts = (m_from_mm(bases[rows, :3]) @ rt.T / self.voxel).astype(np.float32)
            for start in range(0, len(rows), chunk):
                parts.append((targets, shifts[start : start + chunk], rows[start : start + chunk]))

        def bound(part: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
            targets, shift, rows = part
            p = targets[None] - shift[:, None, None, :]
            # Outside the field's box of voxel centres: the distance to the box adds.
            clipped = np.clip(p, 0.5, top + 0.5)
            outside = np.linalg.norm(p - clipped, axis=-1) * self.voxel
            index = np.minimum(clipped.astype(np.int32), shape - 1)
            inside = self.field[index[..., 0], index[..., 1], index[..., 2]] - outside
            distance = np.maximum(outside, inside).min(axis=-1)  # over the flexion samples
            out[rows] = mm_from_m(distance - self.slack)

        with (
            (progress or Silent)("screen", len(bases)) as bar,
            ThreadPoolExecutor(local_cores()) as threads,
        ):
            for part, _ in zip(parts, threads.map(bound, parts), strict=True):
                bar.advance(len(part[2]))
        return out
