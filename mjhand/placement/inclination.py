"""Each finger's inclination about the hand z axis (design-method section 4), found by MuJoCo:
turned away from its inner neighbour in small steps while all fingers flex together, the last
angle at which their collision capsules stay clear is kept (:func:`scan_inclinations`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from mjhand.errors import PlacementError
from mjhand.model import model_root, xml_text
from mjhand.model.contacts import GeomPair, collision_pairs, pair_distances
from mjhand.model.geometry import hand_geometry
from mjhand.names import FINGER_JOINTS, FINGER_LINKS, FINGERS
from mjhand.placement.measures import REFERENCE_FINGER
from mjhand.spec import FingerSpec, HandSpec
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

DISTMAX = 0.05
"""Distances are measured up to this [m]; farther pairs read as this far."""


@dataclass(frozen=True)
class InclinationScan:
    """What the small-step scan found for one finger.

    Attributes:
        finger: the finger turned.
        neighbour: its inner neighbour, the finger it was checked against.
        sign: +1 when outward (away from the neighbour) is a positive rotation about z.
        inclination_deg: the kept angle, the last collision-free one [deg].
        clear_from_deg: the first collision-free angle walking out from 0 (0 unless the
            finger already touches its neighbour at 0 deg) [deg].
        first_collision_deg: the first colliding angle after ``clear_from_deg``, or None
            when none was found up to the scan's limit [deg].
        collision_flexion_deg: the MCP flexion at which that collision appears [deg].
        collision_geoms: the two geoms that collide there.
        min_distance_mm: the smallest signed distance to the neighbour over the flexion at
            the kept angle [mm].
        evaluations: inclinations whose flexion sweep was actually run.
    """

    finger: str
    neighbour: str
    sign: int
    inclination_deg: float
    clear_from_deg: float
    first_collision_deg: float | None
    collision_flexion_deg: float | None
    collision_geoms: tuple[str, str] | None
    min_distance_mm: float
    evaluations: int


def search_model(spec: HandSpec) -> mujoco.MjModel:
    """The hand of ``spec`` compiled from the MJCF generator, without the home keyframe.

    The keyframe search of :func:`mjhand.model.build_model` asks for 1 mm between every pair
    at the extended pose, which a hand with parallel fingers (the scan's start) need not
    have; the scan sets its own poses and only reads finger-vs-finger distances.
    """
    # The same generator build_model uses (dm_control.mjcf), minus the keyframe.
    root = model_root(hand_geometry(spec))
    return mujoco.MjModel.from_xml_string(xml_text(root))


class _Scanner:
    """Finger-vs-neighbour distances while all fingers flex together, for given inclinations.

    Inclinations are set on the compiled model (``body_quat`` of each finger's proximal
    body, relative to the palm), not by regenerating the MJCF; a test holds this equal to a
    model built with the orientation.
    """

    def __init__(self, model: mujoco.MjModel, spec: HandSpec, flexion_step_deg: float):
        self.model = model
        self.data = mujoco.MjData(model)
        self.spec = spec
        self.bodies = {
            f.name: {model.body(f"{f.name}_{link}").id for link in FINGER_LINKS}
            for f in spec.fingers
        }
        self.base_body = {f.name: model.body(f"{f.name}_proximal").id for f in spec.fingers}
        self.pairs = collision_pairs(model)
        spans = [f.range_deg.mcp.hi - f.range_deg.mcp.lo for f in spec.fingers]
        n = max(2, math.ceil(max(spans) / flexion_step_deg - 1e-9) + 1)
        self.t = np.linspace(0.0, 1.0, n)
        addresses, columns = [], []
        for finger in spec.fingers:
            lo, hi = rad_from_deg(np.array(finger.range_deg.mcp))
            mcp = lo + self.t * (hi - lo)
            ratios = (1.0, finger.coupling.pip, finger.coupling.dip)
            for joint, ratio in zip(FINGER_JOINTS, ratios, strict=True):
                addresses.append(model.joint(f"{finger.name}_{joint}").qposadr[0])
                columns.append(ratio * mcp)
        self.qpos_addresses = np.array(addresses)
        self.qpos_values = np.array(columns).T  # (n, 12)
        self.mcp_deg = {
            f.name: f.range_deg.mcp.lo + self.t * (f.range_deg.mcp.hi - f.range_deg.mcp.lo)
            for f in spec.fingers
        }

    def finger_pairs(self, finger: str, neighbour: str) -> list[GeomPair]:
        own, other = self.bodies[finger], self.bodies[neighbour]
        body = self.model.geom_bodyid
        return [
            p
            for p in self.pairs
            if (body[p.geom1] in own and body[p.geom2] in other)
            or (body[p.geom2] in own and body[p.geom1] in other)
        ]

    def set_inclination(self, finger: str, angle_deg: float) -> None:
        half = rad_from_deg(angle_deg) / 2.0
        self.model.body_quat[self.base_body[finger]] = [math.cos(half), 0.0, 0.0, math.sin(half)]

    def sweep(
        self, pairs: list[GeomPair], threshold: float, first: int = 0
    ) -> tuple[float, int, int]:
        """Smallest signed distance [m] over the flexion, its sample and pair.

        Stops at the first sample closer than ``threshold`` [m] (a collision), trying the
        sample ``first`` before the others.
        """
        order = [first, *(k for k in range(len(self.t)) if k != first)]
        best, best_k, best_pair = math.inf, 0, 0
        for k in order:
            self.data.qpos[self.qpos_addresses] = self.qpos_values[k]
            mujoco.mj_kinematics(self.model, self.data)
            distances = pair_distances(self.model, self.data, pairs, DISTMAX)
            j = int(np.argmin(distances))
            if distances[j] < best:
                best, best_k, best_pair = float(distances[j]), k, j
            if best < threshold:
                break
        return best, best_k, best_pair


def _reach_m(finger: FingerSpec) -> float:
    """An upper bound on any point of the finger's capsules from its base [m]."""
    return m_from_mm(sum(finger.length_mm) + max(finger.width_mm) / 2.0)


def scan_inclinations(
    spec: HandSpec,
    *,
    inclination_step_deg: float = 0.1,
    flexion_step_deg: float = 0.25,
    clearance_mm: float = 0.0,
    max_inclination_deg: float = 45.0,
    model: mujoco.MjModel | None = None,
    skip_certain: bool = True,
) -> dict[str, InclinationScan]:
    """Find each finger's inclination on the bases of ``spec`` (design-method section 4).

    The reference (middle) finger keeps its spec orientation; the others start at 0 deg.
    Walking outward from the middle (index; then ring, then little), each finger is turned
    away from its inner neighbour in ``inclination_step_deg`` steps, ``k * step`` for
    k = 0, 1, 2, ..., while all fingers flex together over their ranges (every
    ``flexion_step_deg`` of MCP flexion). A step collides when the signed distance between
    any of the finger's collision capsules and the neighbour's is below ``clearance_mm``
    (0: MuJoCo would report a contact). If the finger already collides at 0 deg, the walk
    first continues until it is clear. The last collision-free angle before the first
    collision is kept; the finger is then fixed there before its outer neighbour is scanned.

    Steps that cannot collide are skipped without changing the answer: turning a finger by
    ``d`` moves none of its points by more than ``reach * d`` [rad], so after a sweep with
    smallest distance ``D`` the next ``floor((D - clearance) / (reach * step))`` steps are
    certain to stay clear (the answer is the plain small-step scan's; a test checks it).

    Args:
        spec: the hand; its finger bases, links, ranges and couplings are used.
        inclination_step_deg: the scan step [deg].
        flexion_step_deg: flexion sampling step [deg].
        clearance_mm: smallest accepted distance between neighbouring fingers [mm].
        max_inclination_deg: the scan stops here [deg].
        model: the compiled hand of ``spec`` (built when not given); it is modified.
        skip_certain: skip the steps certain to stay clear (False sweeps every step).

    Returns:
        finger name -> scan, for every finger but the reference.
    """
    model = search_model(spec) if model is None else model
    scanner = _Scanner(model, spec, flexion_step_deg)
    walk = _Walk(
        threshold=m_from_mm(clearance_mm),
        step=inclination_step_deg,
        n_max=math.floor(max_inclination_deg / inclination_step_deg + 1e-9),
        skip_certain=skip_certain,
    )
    for name in FINGERS:
        if name != REFERENCE_FINGER:
            scanner.set_inclination(name, 0.0)
    # Each finger is fixed at its inclination before its outer neighbour is scanned.
    return {
        name: _scan_finger(scanner, spec, name, neighbour, walk)
        for name, neighbour in _outward_order()
    }


@dataclass(frozen=True)
class _Walk:
    """A scan's settings: collision threshold [m], step [deg], last step, skipping."""

    threshold: float
    step: float
    n_max: int
    skip_certain: bool

    def angle(self, k: int, sign: int) -> float:
        """The inclination of step ``k`` outward [deg] (no -0.0)."""
        return round(sign * k * self.step, 9) + 0.0


def _outward_order() -> list[tuple[str, str]]:
    """(finger, inner neighbour) walking outward from the reference finger: index; then
    ring, then little."""
    centre = FINGERS.index(REFERENCE_FINGER)
    order = []
    for distance in range(1, len(FINGERS)):
        for k in (centre - distance, centre + distance):
            if 0 <= k < len(FINGERS):
                order.append((FINGERS[k], FINGERS[k + (1 if k < centre else -1)]))
    return order


def _scan_finger(
    scanner: _Scanner, spec: HandSpec, name: str, neighbour: str, walk: _Walk
) -> InclinationScan:
    """Scan one finger against its inner neighbour and leave it at the kept inclination."""
    finger = spec.finger(name)
    sign = 1 if finger.base_mm[1] > spec.finger(REFERENCE_FINGER).base_mm[1] else -1
    pairs = scanner.finger_pairs(name, neighbour)
    if not pairs:
        raise PlacementError(f"place: {name} and {neighbour} have no collision pairs to test")
    per_step = _reach_m(finger) * rad_from_deg(walk.step)
    clear_from, kept, collision, evaluations = _walk_out(scanner, name, pairs, sign, per_step, walk)
    if clear_from is None:
        raise PlacementError(
            f"place: the {name} finger touches the {neighbour} finger at every inclination "
            f"0 .. {walk.angle(walk.n_max, sign):g} deg; accepted: hands whose fingers can "
            "clear (a larger breadth or narrower links)"
        )
    assert kept is not None  # _walk_out keeps a step from the first clear one on
    scanner.set_inclination(name, walk.angle(kept, sign))
    kept_distance, _, _ = scanner.sweep(pairs, -math.inf)
    if collision is None:
        first, flexion, geoms = None, None, None
    else:
        c_k, c_sample, c_pair = collision
        first = walk.angle(c_k, sign)
        flexion = float(scanner.mcp_deg[name][c_sample])
        geoms = (scanner.model.geom(c_pair.geom1).name, scanner.model.geom(c_pair.geom2).name)
    return InclinationScan(
        finger=name,
        neighbour=neighbour,
        sign=sign,
        inclination_deg=walk.angle(kept, sign),
        clear_from_deg=walk.angle(clear_from, sign),
        first_collision_deg=first,
        collision_flexion_deg=flexion,
        collision_geoms=geoms,
        min_distance_mm=float(mm_from_m(kept_distance)),
        evaluations=evaluations,
    )


def _walk_out(
    scanner: _Scanner,
    name: str,
    pairs: list[GeomPair],
    sign: int,
    per_step: float,
    walk: _Walk,
) -> tuple[int | None, int | None, tuple[int, int, GeomPair] | None, int]:
    """Turn finger ``name`` outward step by step until it collides after clearing:
    (first clear step, kept step, (step, sample, pair) of the collision, sweeps made)."""
    k, first_sample = 0, 0
    clear_from = kept = collision = None
    evaluations = 0
    while k <= walk.n_max:
        scanner.set_inclination(name, walk.angle(k, sign))
        distance, sample, pair = scanner.sweep(pairs, walk.threshold, first_sample)
        evaluations += 1
        first_sample = sample
        if distance < walk.threshold:
            if clear_from is not None:
                collision = (k, sample, pairs[pair])
                break
            k += 1
            continue
        if clear_from is None:
            clear_from = k
        # The next `safe` steps are certain to stay clear: keep the last of them.
        safe = math.floor((distance - walk.threshold) / per_step * (1.0 - 1e-9))
        safe = safe if walk.skip_certain else 0
        kept = min(k + max(safe, 0), walk.n_max)
        k = kept + 1
    return clear_from, kept, collision, evaluations


def neighbour_distance_mm(
    model: mujoco.MjModel,
    spec: HandSpec,
    finger: str,
    neighbour: str,
    inclination_deg: float | None = None,
    flexion_step_deg: float = 0.25,
) -> float:
    """Smallest signed distance [mm] between two fingers' capsules while all fingers flex.

    ``inclination_deg`` (when given) is set on ``finger`` first (on ``model``, which is
    modified); the other fingers keep the model's orientations.
    """
    scanner = _Scanner(model, spec, flexion_step_deg)
    if inclination_deg is not None:
        scanner.set_inclination(finger, inclination_deg)
    distance, _, _ = scanner.sweep(scanner.finger_pairs(finger, neighbour), -math.inf)
    return float(mm_from_m(distance))
