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
centre visits (:mod:`mjhand.metrics.cells`); the centre is sampled on a regular grid of the
joint space (``samples`` per actuated DoF, the couplings applied), fine enough that
successive centres are closer than a cell (a test doubles the sampling and bounds the change
in TOI).

Balance: v_i = sum_j v_ij per finger, and the relative standard deviation
sigma / v_bar * 100 over the four fingers. (The paper prints sigma^2 / v_bar * 100, which has
units; it is read as a typo for sigma / v_bar.)
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from mjhand.metrics.cells import dilate, dilated_cells, shared_cells, swept_cells
from mjhand.model.geometry import HandGeometry, rot_z
from mjhand.model.kinematics import chain_grid, link_frames
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, FINGERS, POSITIONS
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

DEFAULT_CELL_MM = 2.0
"""The default cell size of the opposability grid [mm]."""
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


def _centres(geometry: HandGeometry, chain, samples: int) -> dict[str, tuple[np.ndarray, float]]:
    """Each end-effector's ball centres over the chain's joint grid [m], and its radius."""
    q, _ = chain_grid(geometry, chain, samples=samples)
    frames = link_frames(chain, q)
    out = {}
    for name, (k, point, radius) in _centre_points(geometry, chain.name).items():
        rot, pos = frames[k]
        out[name] = (pos + rot @ point, radius)
    return out


class Opposability:
    """The TOI of one hand for any thumb base.

    What does not depend on the thumb base is computed once: the fingers' swept cells, and
    the thumb tip's ball centres in the thumb base frame. A base then moves those centres
    rigidly (a rotation theta about the hand z axis and a translation), which is exactly the
    forward kinematics of the thumb on that base; only the cells the fingers occupy (and a
    ball radius around them) are examined.
    """

    def __init__(
        self,
        geometry: HandGeometry,
        *,
        cell_mm: float = DEFAULT_CELL_MM,
        thumb_samples: int = DEFAULT_THUMB_SAMPLES,
        finger_samples: int = DEFAULT_FINGER_SAMPLES,
        weights: dict[str, dict[str, float]] | None = None,
    ):
        self.cell_mm = cell_mm
        self.thumb_samples = thumb_samples
        self.finger_samples = finger_samples
        self._cell = m_from_mm(cell_mm)
        self._weights = {
            f: {p: (weights or {}).get(f, {}).get(p, 1.0) for p in POSITIONS} for f in FINGERS
        }
        cells = {}
        for finger in FINGERS:
            ends = _centres(geometry, geometry.chain(finger), finger_samples)
            cells[finger] = {
                p: swept_cells(c, radius, self._cell) for p, (c, radius) in ends.items()
            }
        thumb = geometry.chain("thumb")
        centres, radius = _centres(geometry, thumb.in_base_frame(), thumb_samples)["tip"]
        self._thumb_centres_mm = mm_from_m(centres)
        self._radius_cells = radius / self._cell
        self._pad = int(np.ceil(self._radius_cells)) + 1
        self._finger_cells = cells
        self._group_names = [(f, p) for f, cs in cells.items() for p in cs]
        self._cells = np.concatenate([cells[f][p] for f, p in self._group_names])
        self._box = (self._cells.min(axis=0), self._cells.max(axis=0))
        sizes = [len(cells[f][p]) for f, p in self._group_names]
        self._groups = np.repeat(np.arange(len(sizes)), sizes)
        self._starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        self._swept_cache: OrderedDict = OrderedDict()
        self._lock = threading.Lock()
        self.thumb_length_mm = float(mm_from_m(sum(link.length for link in thumb.links)))

    _CACHE = 64

    def _swept(self, theta_deg: float, fraction: tuple[float, float, float]):
        """The thumb tip's swept cells for a base turned ``theta_deg`` and shifted by
        ``fraction`` of a cell: (origin, boolean grid with a border of empty cells) in
        cells; the origin is the index of the first cell inside the border.

        A base's shift splits into whole cells, which move the grid exactly, and a fraction;
        bases sharing theta and the fraction share this grid (a grid space has a handful).
        """
        key = (theta_deg, *fraction)
        with self._lock:  # measure_many may run in several threads (the search's TOI)
            if key in self._swept_cache:
                self._swept_cache.move_to_end(key)
                return self._swept_cache[key]
        rot = rot_z(rad_from_deg(theta_deg))
        scaled = self._thumb_centres_mm @ rot.T / self.cell_mm + np.array(fraction)
        index = np.floor(scaled).astype(np.int64)
        origin = index.min(axis=0) - self._pad
        shape = index.max(axis=0) - origin + self._pad + 1
        # One layer of empty cells around the grid: cells outside it are clipped onto it.
        entry = (origin, np.pad(dilate(index - origin, shape, self._radius_cells), 1))
        with self._lock:
            self._swept_cache[key] = entry
            if len(self._swept_cache) > self._CACHE:
                self._swept_cache.popitem(last=False)
        return entry

    def measure(self, x_mm: float, y_mm: float, z_mm: float, theta_deg: float):
        """The TOI with the thumb base at (x, y, z) [mm], turned theta [deg] about hand z."""
        return self.measure_many(np.array([[x_mm, y_mm, z_mm, theta_deg]], dtype=float))[0]

    def measure_many(self, bases: np.ndarray, chunk: int = 16) -> list[OpposabilityResult]:
        """The TOI of each base (N, 4): x, y, z [mm], theta [deg].

        A cell is the thumb tip's when its centre lies within the tip radius of the cell
        of a sampled ball centre: cell index floor((R(theta) p + t) / cell), computed as
        floor(R(theta) p / cell + frac(t / cell)) + whole(t / cell). Bases sharing theta
        and the fraction share one swept grid and are counted together.
        """
        bases = np.atleast_2d(np.asarray(bases, dtype=float))
        shift = bases[:, :3] / self.cell_mm
        whole = np.floor(shift)
        keys = [(float(b[3]), *map(float, f)) for b, f in zip(bases, shift - whole, strict=True)]
        counts = np.zeros((len(bases), len(self._group_names)), dtype=np.int64)
        for key in dict.fromkeys(keys):
            rows = np.array([i for i, k in enumerate(keys) if k == key])
            theta_deg, *fraction = key
            fx, fy, fz = fraction
            origin, swept = self._swept(theta_deg, (fx, fy, fz))
            corners = whole[rows].astype(np.int64) + origin - 1  # each base's border cell
            # A finger cell c of a base with corner k falls on swept cell c - k. Lay the
            # swept grid (zero outside) over the box of every such difference, so that the
            # lookup is one subtraction of linear indices per cell.
            lo = self._box[0] - corners.max(axis=0)
            hi = self._box[1] - corners.min(axis=0)
            box = np.zeros(hi - lo + 1, dtype=bool)
            a = np.maximum(lo, 0)
            b = np.minimum(hi + 1, swept.shape)
            if np.all(b > a):
                box[tuple(slice(i - j, k - j) for i, j, k in zip(a, lo, b, strict=True))] = swept[
                    tuple(slice(i, k) for i, k in zip(a, b, strict=True))
                ]
            strides = np.array([box.shape[1] * box.shape[2], box.shape[2], 1])
            cell_index = (self._cells - lo) @ strides
            base_index = corners @ strides
            flat_box = box.ravel()
            for start in range(0, len(rows), chunk):
                hits = flat_box[cell_index[None] - base_index[start : start + chunk, None]]
                counts[rows[start : start + chunk]] = np.add.reduceat(hits, self._starts, axis=1)
        return [self._result(row) for row in counts]

    def _result(self, counts: np.ndarray) -> OpposabilityResult:
        cell_volume = self.cell_mm**3
        volumes: dict[str, dict[str, float]] = {f: {} for f in self._finger_cells}
        for (f, p), n in zip(self._group_names, counts, strict=True):
            volumes[f][p] = int(n) * cell_volume
        weighted = sum(self._weights[f][p] * v for f, vs in volumes.items() for p, v in vs.items())
        per_finger = np.array([sum(v.values()) for v in volumes.values()])
        mean = per_finger.mean()
        rsd = float(per_finger.std() / mean * 100.0) if mean > 0 else float("inf")
        return OpposabilityResult(
            toi=weighted / self.thumb_length_mm**3,
            rsd_percent=rsd,
            thumb_length_mm=self.thumb_length_mm,
            cell_mm=self.cell_mm,
            volumes_mm3=volumes,
            thumb_samples=self.thumb_samples,
            finger_samples=self.finger_samples,
        )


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
    thumb = geometry.spec.thumb
    return Opposability(
        geometry,
        cell_mm=cell_mm,
        thumb_samples=thumb_samples,
        finger_samples=finger_samples,
        weights=weights,
    ).measure(*thumb.base_mm, thumb.theta_z_deg)


# -- any hand, from its compiled model -------------------------------------------------------

COARSE_THUMB_SAMPLES = 24
"""Per thumb DoF when the thumb has more than mjhand's three (a free IP): 24^4 = 331,776."""
COARSE_FINGER_SAMPLES = 46
"""Per finger DoF when a finger's joints are free (2 deg steps over 90 deg): 46^3 = 97,336.
Successive ball centres are then at most about a cell apart at the fingertip, and the balls
(radius 3 cells or more) fill the gaps."""


def model_opposability(
    model,
    *,
    cell_mm: float = DEFAULT_CELL_MM,
    thumb_samples: int | None = None,
    finger_samples: int | None = None,
    weights: dict[str, dict[str, float]] | None = None,
) -> OpposabilityResult:
    """The TOI of a compiled hand that follows mjhand's names (built, or described by
    :mod:`mjhand.hand`), by forward kinematics of the model itself
    (:func:`~mjhand.metrics.seeds.body_frames`).

    The same balls as :func:`thumb_opposability` (see the module docstring), read from the
    model: the thumb's at its distal end cap (the ``thumb_tip`` site one radius back along
    the link), a finger's at its joints' anchors and its end cap; radii from
    :func:`mjhand.metrics.targets.link_radius`. Joints of no chain stay at ``home``; couplings hold.
    Samples per actuated DoF: mjhand's (48 thumb, 181 finger) when the chain has mjhand's
    DoFs, else :data:`COARSE_THUMB_SAMPLES` / :data:`COARSE_FINGER_SAMPLES`, unless given.
    Positions are taken in the ``palm`` body's frame, where mjhand's hands measure theirs.
    """
    sweep = _ModelSweep(model, cell_mm)
    thumb_cells = sweep.cells(
        "thumb",
        {"tip": sweep.cap("thumb", "thumb_ip")},
        DEFAULT_THUMB_SAMPLES,
        COARSE_THUMB_SAMPLES,
        thumb_samples,
    )["tip"]
    weights = {f: {p: (weights or {}).get(f, {}).get(p, 1.0) for p in POSITIONS} for f in FINGERS}
    volumes = {}
    for finger in FINGERS:
        cells = sweep.cells(
            finger,
            sweep.finger_points(finger),
            DEFAULT_FINGER_SAMPLES,
            COARSE_FINGER_SAMPLES,
            finger_samples,
        )
        volumes[finger] = {p: shared_cells(thumb_cells, c) * cell_mm**3 for p, c in cells.items()}
    return _model_result(model, volumes, weights, cell_mm, sweep.used)


class _ModelSweep:
    """A compiled hand at its home pose (couplings known, positions in the palm's frame),
    marking the cells its chains' balls sweep; ``used`` records the samples per DoF."""

    def __init__(self, model, cell_mm: float):
        import mujoco

        from mjhand.model.compiled import joint_couplings

        self.model = model
        self.cell = m_from_mm(cell_mm)
        self.couplings = joint_couplings(model)
        self.data = data = mujoco.MjData(model)
        key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
        data.qpos[:] = model.key_qpos[key] if key >= 0 else model.qpos0
        mujoco.mj_kinematics(model, data)
        palm = model.body("palm").id
        self.palm_rot, self.palm_pos = data.xmat[palm].reshape(3, 3), data.xpos[palm]
        self.used = {"thumb": 0, "finger": 0}

    def site(self, name: str):
        """A site's body and its position in that body."""
        k = self.model.site(name).id
        return int(self.model.site_bodyid[k]), self.model.site_pos[k].copy()

    def anchor(self, joint: str):
        """A joint's body and its anchor in that body."""
        j = self.model.joint(joint).id
        return int(self.model.jnt_bodyid[j]), self.model.jnt_pos[j].copy()

    def cap(self, chain: str, last_joint: str):
        """The ball at a chain's distal end cap: its body, centre and radius."""
        from mjhand.metrics.targets import link_radius

        body, tip = self.site(f"{chain}_tip")
        base = self.anchor(last_joint)[1]
        radius = link_radius(self.model, body)
        return body, tip - radius * (tip - base) / np.linalg.norm(tip - base), radius

    def finger_points(self, finger: str) -> dict:
        """A finger's balls: at its three joints and its end cap."""
        from mjhand.metrics.targets import link_radius

        r = [link_radius(self.model, self.model.body(b).id) for b in CHAIN_BODIES[finger]]
        return {
            "mcp": (*self.anchor(f"{finger}_mcp"), r[0]),
            "pip": (*self.anchor(f"{finger}_pip"), max(r[0], r[1])),
            "dip": (*self.anchor(f"{finger}_dip"), max(r[1], r[2])),
            "tip": self.cap(finger, f"{finger}_dip"),
        }

    def cells(self, chain: str, points: dict, default: int, coarse: int, given: int | None):
        """point name -> the cells its ball sweeps over ``chain``'s joint space."""
        from mjhand.metrics.seeds import body_frames, chain_path

        model, data, cell = self.model, self.data, self.cell
        joints = [model.joint(j).id for j in CHAIN_JOINTS[chain]]
        adr = [int(model.jnt_qposadr[j]) for j in joints]
        follows = {f: (ld, r) for f, ld, r in self.couplings if f in adr}
        leaders = [k for k, a in enumerate(adr) if a not in follows]
        mjhand_dofs = 3 if chain == "thumb" else 1
        n = given or (default if len(leaders) <= mjhand_dofs else coarse)
        self.used["thumb" if chain == "thumb" else "finger"] = n
        ranges = [model.jnt_range[joints[k]] for k in leaders]
        axes = [np.linspace(lo, hi, n) for lo, hi in ranges]
        # The links and the bodies between them, from the first joint's (a described
        # thumb's base rotation may turn a body above its first link).
        bodies = chain_path(
            model,
            [int(model.jnt_bodyid[j]) for j in joints]
            + [model.body(b).id for b in CHAIN_BODIES[chain]],
        )
        parent = int(model.body_parentid[bodies[0]])
        rot = self.palm_rot.T @ data.xmat[parent].reshape(3, 3)
        pos = (data.xpos[parent] - self.palm_pos) @ self.palm_rot
        marked: dict[str, list[np.ndarray]] = {name: [] for name in points}
        for q in _coupled_samples(axes, leaders, adr, follows):
            frames = body_frames(model, bodies, joints, q)
            for name, (body, local, _) in points.items():
                brot, bpos = frames[body]
                centres = (bpos + brot @ local) @ rot.T + pos
                marked[name].append(np.unique(np.floor(centres / cell).astype(np.int64), axis=0))
        return {
            name: dilated_cells(np.unique(np.concatenate(marked[name]), axis=0), r / cell)
            for name, (_, _, r) in points.items()
        }


def _coupled_samples(axes: list, leaders: list[int], adr: list[int], follows: dict):
    """A chain's joint-space grid (one column per joint, followers from their leaders), in
    chunks of the first DoF's samples, the others' grid in each: memory stays small."""
    grid = np.zeros((1, 0))
    if len(axes) > 1:
        grid = np.stack(np.meshgrid(*axes[1:], indexing="ij"), -1).reshape(-1, len(axes) - 1)
    chunks = [axes[0]] if len(axes) == 1 else [[v] for v in axes[0]]
    for values in chunks:
        q = np.zeros((len(values) * len(grid), len(adr)))
        q[:, leaders[0]] = np.repeat(values, len(grid))
        q[:, leaders[1:]] = np.tile(grid, (len(values), 1))
        for k, a in enumerate(adr):
            if a in follows:
                leader, ratio = follows[a]
                q[:, k] = ratio * q[:, adr.index(leader)]
        yield q


def _model_result(model, volumes: dict, weights: dict, cell_mm: float, used: dict):
    """TOI and balance from the shared volumes, over the thumb length of ``model``."""
    lengths = _thumb_lengths(model)
    thumb_length = float(mm_from_m(sum(lengths)))
    weighted = sum(weights[f][p] * v for f, vs in volumes.items() for p, v in vs.items())
    per_finger = np.array([sum(v.values()) for v in volumes.values()])
    mean = per_finger.mean()
    return OpposabilityResult(
        toi=weighted / thumb_length**3,
        rsd_percent=float(per_finger.std() / mean * 100.0) if mean > 0 else float("inf"),
        thumb_length_mm=thumb_length,
        cell_mm=cell_mm,
        volumes_mm3=volumes,
        thumb_samples=used["thumb"],
        finger_samples=used["finger"],
    )


def _thumb_lengths(model) -> list[float]:
    """The thumb's three link lengths [m]: CMC to MCP, MCP to IP, IP to the tip site."""
    import mujoco

    def point_in(joint_or_site: str, body: str, kind) -> np.ndarray:
        b = model.body(body).id
        if kind == "site":
            k = model.site(joint_or_site).id
            own, local = int(model.site_bodyid[k]), model.site_pos[k]
        else:
            k = model.joint(joint_or_site).id
            own, local = int(model.jnt_bodyid[k]), model.jnt_pos[k]
        if own == b:
            return local.copy()
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.body_quat[own])
        return model.body_pos[own] + rot.reshape(3, 3) @ local

    cmc = point_in("thumb_cmc_abd", "thumb_metacarpal", "joint")
    mcp = point_in("thumb_mcp", "thumb_metacarpal", "joint")
    ip_a = point_in("thumb_ip", "thumb_proximal", "joint")
    mcp_p = point_in("thumb_mcp", "thumb_proximal", "joint")
    ip_d = point_in("thumb_ip", "thumb_distal", "joint")
    tip = point_in("thumb_tip", "thumb_distal", "site")
    return [
        float(np.linalg.norm(mcp - cmc)),
        float(np.linalg.norm(ip_a - mcp_p)),
        float(np.linalg.norm(tip - ip_d)),
    ]
