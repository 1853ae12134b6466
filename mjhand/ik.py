"""Contact IK: mink differential IK that brings a thumb site onto a finger site.

Both chains move at once, as in the paper's two-chain solver (design-method.md section 5a):
the task is the position of ``thumb_pulp`` relative to the target site, so its Jacobian is
J_pulp - J_target and the thumb and the opposed finger share the motion. Other fingers are
frozen where they stand. The model's couplings are hard constraints, joint limits and a cap
on the joint step per iteration are limits, and a collision-avoidance limit keeps every
thumb geom at least ``-eps`` from every finger and palm geom (``eps`` is the accepted
overlap of soft finger surfaces). Each solution is then re-checked by
:func:`verify_contact` in a fresh ``MjData`` with MuJoCo's own collision detection.

mink 1.3.0 never calls ``mj_tendon`` in ``Configuration.update``, so tendon equality rows
are wrong inside mink; :class:`TendonConfiguration` adds the call (a test holds its coupling
Jacobian equal to ``mj_forward``'s and to finite differences).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import mink
import mujoco
import numpy as np

from mjhand.contacts import GeomPair, collision_pairs, pair_distances
from mjhand.errors import ModelError

FINGERS = ("index", "middle", "ring", "little")
CHAIN_JOINTS = {
    **{f: (f"{f}_mcp", f"{f}_pip", f"{f}_dip") for f in FINGERS},
    "thumb": ("thumb_cmc_abd", "thumb_cmc_flex", "thumb_mcp", "thumb_ip"),
}
CHAIN_BODIES = {
    **{f: (f"{f}_proximal", f"{f}_middle", f"{f}_distal") for f in FINGERS},
    "thumb": ("thumb_metacarpal", "thumb_proximal", "thumb_distal"),
}
PULP = "thumb_pulp"


@dataclass(frozen=True)
class IKSettings:
    """Solver settings. Lengths in [m], angles in [rad]."""

    tol: float = 1e-3
    """Pulp-to-target distance at which a start stops [m]."""
    eps: float = 0.5e-3
    """Accepted overlap between thumb and hand geoms (soft finger surfaces) [m]."""
    max_step: float = np.radians(1.5)
    """Largest joint change per iteration [rad]: about 1.5 mm at the pulp."""
    max_iterations: int = 600
    detection_distance: float = 10e-3
    """Pairs closer than this enter the collision limit [m]; far more than one step."""
    damping: float = 1e-6
    """Levenberg-Marquardt damping (4 moving DoFs, 3 task rows)."""
    stall_iterations: int = 60
    stall_progress: float = 1e-5
    """A start ends when the error has not dropped by this [m] in ``stall_iterations``."""
    random_starts: int = 4


class IKSolution(NamedTuple):
    q: np.ndarray
    """Joint angles, qpos order [rad]."""
    iterations: int
    start: str
    """Which start produced it: ``given`` or ``random<k>``."""


class ContactCheck(NamedTuple):
    """A pose as MuJoCo sees it in a fresh ``MjData``. Lengths in [m]."""

    error: float
    """Distance between the two sites."""
    min_distance: float
    """Smallest signed distance of the checked geom pairs (negative: penetration)."""
    closest_pair: tuple[str, str]
    within_limits: bool
    coupling_error: float
    """Largest |follower - ratio * leader| [rad]."""

    def reached(self, tol: float, eps: float) -> bool:
        return (
            self.error <= tol
            and self.min_distance >= -eps
            and self.within_limits
            and self.coupling_error < 1e-6
        )


class TendonConfiguration(mink.Configuration):
    """A mink ``Configuration`` whose ``update`` also computes tendons (mink 1.3.0 bug)."""

    def update(self, q: np.ndarray | None = None) -> None:
        if q is not None:
            self.data.qpos = q
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)
        mujoco.mj_tendon(self.model, self.data)
        if self.model.neq > 0:
            mujoco.mj_makeConstraint(self.model, self.data)


def _couplings(model: mujoco.MjModel) -> list[tuple[int, int, float]]:
    """(follower qpos address, leader qpos address, ratio) of every coupling of the model."""
    out = []
    for i in range(model.neq):
        if model.eq_type[i] == mujoco.mjtEq.mjEQ_JOINT:
            follower, leader = model.eq_obj1id[i], model.eq_obj2id[i]
            out.append(
                (model.jnt_qposadr[follower], model.jnt_qposadr[leader], model.eq_data[i, 1])
            )
        elif model.eq_type[i] == mujoco.mjtEq.mjEQ_TENDON:
            # A fixed tendon ratio * q_leader - q_follower held at zero length.
            tendon = model.eq_obj1id[i]
            adr, num = model.tendon_adr[tendon], model.tendon_num[tendon]
            joints = model.wrap_objid[adr : adr + num]
            coefs = model.wrap_prm[adr : adr + num]
            (leader, ratio), (follower, _) = sorted(
                zip(joints, coefs, strict=True), key=lambda jc: jc[1] < 0
            )
            out.append((model.jnt_qposadr[follower], model.jnt_qposadr[leader], ratio))
    return out


class ContactIK:
    """Contact IK on one compiled hand model (a hand.xml or scene.xml following mjhand's names).

    Args:
        model: the model; it must have the joints, bodies and sites mjhand generates.
        settings: solver settings.
    """

    def __init__(self, model: mujoco.MjModel, settings: IKSettings | None = None):
        self.model = model
        self.settings = settings or IKSettings()
        _require(model, mujoco.mjtObj.mjOBJ_SITE, [PULP])
        _require(model, mujoco.mjtObj.mjOBJ_JOINT, [j for js in CHAIN_JOINTS.values() for j in js])
        _require(model, mujoco.mjtObj.mjOBJ_BODY, [b for bs in CHAIN_BODIES.values() for b in bs])
        self.couplings = _couplings(model)
        bodies = {name: {model.body(b).id for b in bs} for name, bs in CHAIN_BODIES.items()}
        bodies["palm"] = {model.body("palm").id}
        self._geoms = {
            name: [g for g in range(model.ngeom) if model.geom_bodyid[g] in ids]
            for name, ids in bodies.items()
        }
        thumb = set(self._geoms["thumb"])
        hand = {g for name, gs in self._geoms.items() if name != "thumb" for g in gs}
        self.pairs: list[GeomPair] = collision_pairs(model)
        """Every geom pair MuJoCo's collision detection considers."""
        self.thumb_pairs: list[GeomPair] = [
            p
            for p in self.pairs
            if (p.geom1 in thumb and p.geom2 in hand) or (p.geom2 in thumb and p.geom1 in hand)
        ]
        self._config_limit = mink.ConfigurationLimit(model, gain=0.95)
        self._equality = mink.EqualityConstraintTask(model, cost=1.0)

    # -- checks --------------------------------------------------------------------------

    def couple(self, q: np.ndarray) -> np.ndarray:
        """``q`` with every follower joint set from its leader."""
        q = np.array(q, dtype=float)
        for follower, leader, ratio in self.couplings:
            q[follower] = ratio * q[leader]
        return q

    def check(self, q: np.ndarray, site_a: str, site_b: str) -> ContactCheck:
        """Re-check a pose in a fresh ``MjData`` with ``mj_forward``."""
        return verify_contact(self.model, q, site_a, site_b, self.thumb_pairs, self.couplings)

    # -- solving -------------------------------------------------------------------------

    def solve(
        self,
        target: str,
        finger: str | None,
        q_start: np.ndarray,
        rng: np.random.Generator,
        thumb_site: str = PULP,
    ) -> tuple[IKSolution, ContactCheck]:
        """Bring ``thumb_site`` (the pulp by default) onto the site ``target``.

        Args:
            target: a site name (on ``finger``, or on the palm when ``finger`` is None).
            finger: the opposed finger that moves with the thumb, or None (thumb alone).
            q_start: the given start [rad]; non-moving fingers stay where it puts them.
            rng: source of the random starts tried after the given one.

        Returns:
            The best solution (reached first; else the smallest error) and its check.
        """
        _require(self.model, mujoco.mjtObj.mjOBJ_SITE, [target, thumb_site])
        moving = list(CHAIN_JOINTS["thumb"]) + (list(CHAIN_JOINTS[finger]) if finger else [])
        best: tuple[IKSolution, ContactCheck] | None = None
        total = 0
        for name, q0 in self._starts(q_start, moving, target, rng, thumb_site):
            q, iterations = self._solve_from(q0, target, moving, thumb_site)
            total += iterations
            check = self.check(q, thumb_site, target)
            ok = check.reached(self.settings.tol, self.settings.eps)
            if best is None or (ok, -check.error) > (
                best[1].reached(self.settings.tol, self.settings.eps),
                -best[1].error,
            ):
                best = (IKSolution(q, total, name), check)
            if ok:
                break
        assert best is not None
        return best[0]._replace(iterations=total), best[1]

    def _starts(self, q_start, moving, target, rng, thumb_site):
        """The given start, then seeded random ones (moving joints uniform in range)."""
        given = self.couple(q_start)
        starts = []
        if self.check(given, thumb_site, target).min_distance >= -self.settings.eps:
            # The collision limit only forbids going deeper: a penetrating start is stuck.
            starts.append(("given", given))
        leaders = [self.model.joint(j).id for j in moving]
        leaders = [
            j for j in leaders if all(self.model.jnt_qposadr[j] != f for f, _, _ in self.couplings)
        ]
        for k in range(self.settings.random_starts):
            for _ in range(100):
                q = given.copy()
                for j in leaders:
                    q[self.model.jnt_qposadr[j]] = rng.uniform(*self.model.jnt_range[j])
                q = self.couple(q)
                if self.check(q, thumb_site, target).min_distance >= -self.settings.eps:
                    break
            starts.append((f"random{k}", q))
        return starts

    def _solve_from(
        self, q0: np.ndarray, target: str, moving: list[str], thumb_site: str
    ) -> tuple[np.ndarray, int]:
        s, model = self.settings, self.model
        configuration = TendonConfiguration(model, q0)
        pulp, goal = model.site(thumb_site).id, model.site(target).id
        task = mink.RelativeFrameTask(
            thumb_site, "site", target, "site", position_cost=1.0, orientation_cost=0.0, gain=1.0
        )
        frozen = [
            int(model.jnt_dofadr[model.joint(j).id])
            for chain in CHAIN_JOINTS.values()
            for j in chain
            if j not in moving
        ]
        constraints = [self._equality]
        if frozen:
            constraints.append(mink.DofFreezingTask(model, dof_indices=frozen))
        moving_geoms = [model.geom(g).name for g in self._geoms["thumb"]]
        other_geoms = [
            model.geom(g).name
            for name, gs in self._geoms.items()
            if name != "thumb"
            for g in gs
            if model.geom_contype[g] or model.geom_conaffinity[g]
        ]
        limits = [
            self._config_limit,
            mink.VelocityLimit(model, {j: s.max_step for j in moving}),
            mink.CollisionAvoidanceLimit(
                model,
                geom_pairs=[(moving_geoms, other_geoms)],
                gain=0.85,
                minimum_distance_from_collisions=-(s.eps - 0.1e-3),
                collision_detection_distance=s.detection_distance,
            ),
        ]
        best, best_iteration = np.inf, 0
        iteration = 0
        for iteration in range(s.max_iterations):
            error = float(
                np.linalg.norm(
                    configuration.data.site_xpos[pulp] - configuration.data.site_xpos[goal]
                )
            )
            if error <= s.tol:
                break
            if error < best - s.stall_progress:
                best, best_iteration = error, iteration
            elif iteration - best_iteration > s.stall_iterations:
                break
            # Target: the current relative rotation with zero translation, so the task error
            # is exactly the pulp-to-target vector (its norm the Euclidean distance).
            relative = configuration.get_transform(thumb_site, "site", target, "site")
            task.set_target(mink.SE3.from_rotation(relative.rotation()))
            velocity = mink.solve_ik(
                configuration,
                [task],
                1.0,
                "daqp",
                damping=s.damping,
                limits=limits,
                constraints=constraints,
            )
            # The linearised limit can still creep past eps along curved or box surfaces:
            # halve the step up to three times, else end this start.
            q_previous = configuration.q.copy()
            for _ in range(4):
                configuration.integrate_inplace(velocity, 1.0)
                if self._min_distance(configuration.data) >= -(s.eps - 0.05e-3):
                    break
                configuration.update(q_previous)
                velocity = 0.5 * velocity
            else:
                break
        return self.couple(configuration.q), iteration

    def _min_distance(self, data: mujoco.MjData) -> float:
        return float(
            pair_distances(
                self.model, data, self.thumb_pairs, self.settings.detection_distance
            ).min()
        )


def verify_contact(
    model: mujoco.MjModel,
    q: np.ndarray,
    site_a: str,
    site_b: str,
    pairs: list[GeomPair],
    couplings: list[tuple[int, int, float]] | None = None,
) -> ContactCheck:
    """Measure a pose in a fresh ``MjData`` after ``mj_forward``.

    Distance between the two sites from ``site_xpos``, the smallest signed distance of
    ``pairs`` from MuJoCo's collision detection, joint limits and couplings.
    """
    data = mujoco.MjData(model)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    error = float(np.linalg.norm(data.site(site_a).xpos - data.site(site_b).xpos))
    distances = pair_distances(model, data, pairs, 0.05)
    k = int(np.argmin(distances))
    closest = (model.geom(pairs[k].geom1).name, model.geom(pairs[k].geom2).name)
    lo, hi = model.jnt_range.T
    limited = model.jnt_limited.astype(bool)
    qpos = q[model.jnt_qposadr]
    within = bool(np.all((qpos >= lo - 1e-9) & (qpos <= hi + 1e-9) | ~limited))
    couplings = _couplings(model) if couplings is None else couplings
    coupling_error = max((abs(q[f] - r * q[ld]) for f, ld, r in couplings), default=0.0)
    return ContactCheck(error, float(distances[k]), closest, within, float(coupling_error))


def _require(model: mujoco.MjModel, kind: mujoco.mjtObj, names: list[str]) -> None:
    for name in names:
        if mujoco.mj_name2id(model, kind, name) < 0:
            what = str(kind).split("_")[-1].lower()
            raise ModelError(
                f"model has no {what} named {name!r}; accepted: a model following mjhand's "
                "naming scheme (mjhand build writes one)"
            )
