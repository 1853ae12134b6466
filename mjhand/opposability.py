"""Thumb Opposability Index (design-method.md section 5b), after the Gifu Hand III index.

For the thumb fingertip and each end-effector j of each finger i (its MCP, PIP, DIP and
fingertip), the volume each sweeps over its own joint space is marked in a Cartesian grid;
n_ij counts the cells both occupy, v_ij = n_ij dV, and

    TOI = (1 / d_t^3) sum_ij w_ij v_ij,

with d_t the thumb length (the sum of its three link lengths) and w_ij = 1 unless given.

What the clouds are (the paper does not publish its own): each is the full ball inside the
structure at that place, an infinitely dense cloud of points. The thumb's is the ball of the
thumb's half width around the centre of its distal capsule's end cap; a finger's, at a joint,
the ball of the larger half width of the two links meeting there around the joint centre,
and at the tip the ball of the distal half width around the end-cap centre. A ball's swept
volume is computed exactly on the grid as the dilation, by its radius, of the cells its
centre visits; the centre is sampled on a regular grid of the joint space
(``samples`` per actuated DoF, the couplings applied), fine enough that successive centres
are closer than a cell (a test doubles the sampling and bounds the change in TOI).

Balance: v_i = sum_j v_ij per finger, and the relative standard deviation
sigma / v_bar * 100 over the four fingers. (The paper prints sigma^2 / v_bar * 100, which has
units; it is read as a typo for sigma / v_bar.)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from mjhand.geometry import HandGeometry
from mjhand.kinematics import link_frames
from mjhand.units import m_from_mm, mm_from_m

FINGERS = ("index", "middle", "ring", "little")
POSITIONS = ("mcp", "pip", "dip", "tip")

DEFAULT_CELL_MM = 2.0
DEFAULT_THUMB_SAMPLES = 48
"""Per thumb DoF (cmc_abd, cmc_flex, mcp): 48^3 = 110,592 configurations."""
DEFAULT_FINGER_SAMPLES = 181
"""Along a finger's single DoF (0.5 deg steps over 0..90 deg)."""


@dataclass(frozen=True)
class OpposabilityResult:
    toi: float
    rsd_percent: float
    thumb_length_mm: float
    cell_mm: float
    volumes_mm3: dict[str, dict[str, float]]
    """finger -> position -> v_ij [mm^3]."""
    thumb_samples: int
    finger_samples: int

    @property
    def per_finger_mm3(self) -> dict[str, float]:
        return {f: sum(v.values()) for f, v in self.volumes_mm3.items()}

    def as_dict(self) -> dict:
        return {
            "toi": round(self.toi, 6),
            "rsd_percent": round(self.rsd_percent, 4),
            "thumb_length_mm": round(self.thumb_length_mm, 4),
            "cell_mm": self.cell_mm,
            "volumes_mm3": {
                f: {p: round(v, 3) for p, v in vs.items()} for f, vs in self.volumes_mm3.items()
            },
            "per_finger_mm3": {f: round(v, 3) for f, v in self.per_finger_mm3.items()},
            "thumb_samples": self.thumb_samples,
            "finger_samples": self.finger_samples,
        }


def _grid(chain, samples: int) -> np.ndarray:
    """Joint angles (N, joints of chain) on a regular grid of the actuated DoFs [rad]."""
    leaders = [j for j in chain.joints if not j.name.endswith(("_pip", "_dip", "_ip"))]
    axes = [np.linspace(j.range[0], j.range[1], samples) for j in leaders]
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(leaders))
    q = np.zeros((mesh.shape[0], len(chain.joints)))
    names = [j.name for j in chain.joints]
    for k, joint in enumerate(leaders):
        q[:, names.index(joint.name)] = mesh[:, k]
    return q


def _couple(geometry: HandGeometry, chain, q: np.ndarray) -> np.ndarray:
    names = [j.name for j in chain.joints]
    for c in geometry.couplings:
        if c.follower in names:
            q[:, names.index(c.follower)] = c.ratio * q[:, names.index(c.leader)]
    return q


def _ball(radius_cells: float) -> np.ndarray:
    r = int(np.ceil(radius_cells))
    x, y, z = np.mgrid[-r : r + 1, -r : r + 1, -r : r + 1]
    return x * x + y * y + z * z <= radius_cells * radius_cells


def swept_cells(centres: np.ndarray, radius: float, cell: float) -> np.ndarray:
    """Cells (integer coordinates, K x 3) within ``radius`` of any of ``centres`` [m].

    The centres' cells are marked on a dense grid and dilated by a ball of ``radius``:
    a cell counts when its centre lies within the radius of a visited cell's centre.
    """
    index = np.floor(centres / cell).astype(np.int64)
    pad = int(np.ceil(radius / cell)) + 1
    origin = index.min(axis=0) - pad
    shape = index.max(axis=0) - origin + pad + 1
    grid = np.zeros(shape, dtype=bool)
    local = index - origin
    grid[local[:, 0], local[:, 1], local[:, 2]] = True
    grid = ndimage.binary_dilation(grid, structure=_ball(radius / cell))
    return np.argwhere(grid) + origin


def _keys(cells: np.ndarray) -> np.ndarray:
    """One int64 per cell, for set operations (coordinates within +-2^20 cells)."""
    shifted = cells + (1 << 20)
    return (shifted[:, 0] << 42) | (shifted[:, 1] << 21) | shifted[:, 2]


def _centre_points(geometry: HandGeometry, chain_name: str):
    """(link index, point in the link frame [m], radius [m]) per end-effector of a chain."""
    chain = geometry.chain(chain_name)
    links = chain.links
    distal = links[-1]
    tip = (len(links) - 1, np.array([distal.capsule_end, 0.0, 0.0]), distal.radius)
    if chain_name == "thumb":
        return {"tip": tip}
    radius = [links[0].radius, max(links[0].radius, links[1].radius)]
    radius.append(max(links[1].radius, links[2].radius))
    points = {p: (k, np.zeros(3), radius[k]) for k, p in enumerate(POSITIONS[:3])}
    points["tip"] = tip
    return points


def _end_effector_cells(
    geometry: HandGeometry, chain_name: str, samples: int, cell: float
) -> dict[str, np.ndarray]:
    chain = geometry.chain(chain_name)
    q = _couple(geometry, chain, _grid(chain, samples))
    frames = link_frames(chain, q)
    cells = {}
    for name, (k, point, radius) in _centre_points(geometry, chain_name).items():
        rot, pos = frames[k]
        centres = pos + rot @ point
        cells[name] = _keys(swept_cells(centres, radius, cell))
    return cells


def thumb_opposability(
    geometry: HandGeometry,
    *,
    cell_mm: float = DEFAULT_CELL_MM,
    thumb_samples: int = DEFAULT_THUMB_SAMPLES,
    finger_samples: int = DEFAULT_FINGER_SAMPLES,
    weights: dict[str, dict[str, float]] | None = None,
) -> OpposabilityResult:
    """TOI and the balance of the four fingers for the hand ``geometry``.

    Args:
        geometry: the hand (its spec's thumb base is the one measured).
        cell_mm: grid cell edge [mm].
        thumb_samples: samples per thumb DoF.
        finger_samples: samples along each finger's DoF.
        weights: w_ij as finger -> position -> weight; 1 where not given.
    """
    cell = m_from_mm(cell_mm)
    thumb = _end_effector_cells(geometry, "thumb", thumb_samples, cell)["tip"]
    cell_volume = cell_mm**3
    volumes = {}
    weighted = 0.0
    for finger in FINGERS:
        cells = _end_effector_cells(geometry, finger, finger_samples, cell)
        volumes[finger] = {}
        for position in POSITIONS:
            shared = np.intersect1d(thumb, cells[position], assume_unique=True).size
            volumes[finger][position] = shared * cell_volume
            weight = (weights or {}).get(finger, {}).get(position, 1.0)
            weighted += weight * volumes[finger][position]
    thumb_length = float(mm_from_m(sum(link.length for link in geometry.chain("thumb").links)))
    per_finger = np.array([sum(v.values()) for v in volumes.values()])
    mean = per_finger.mean()
    rsd = float(per_finger.std() / mean * 100.0) if mean > 0 else float("inf")
    return OpposabilityResult(
        toi=weighted / thumb_length**3,
        rsd_percent=rsd,
        thumb_length_mm=thumb_length,
        cell_mm=cell_mm,
        volumes_mm3=volumes,
        thumb_samples=thumb_samples,
        finger_samples=finger_samples,
    )
