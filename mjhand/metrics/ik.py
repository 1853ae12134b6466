"""Contact IK: mink differential IK that brings a thumb site onto a finger site.

Both chains move at once, as in the paper's two-chain solver (design-method.md section 5a):
the task is the position of ``thumb_pulp`` relative to the target site, so its Jacobian is
J_pulp - J_target and the thumb and the opposed finger share the motion. Other fingers are
frozen where they stand. The model's couplings are hard constraints (:class:`CouplingTask`),
joint limits and a cap on the joint step per iteration are limits, and a collision-avoidance
limit keeps every thumb geom at least ``-eps`` from every finger and palm geom (``eps`` is
the accepted overlap of soft finger surfaces); these tasks and limits are in
:mod:`mjhand.metrics.ik_tasks`. Each solution is then re-checked by :func:`verify_contact` in
a fresh ``MjData`` with MuJoCo's own collision detection.

Each target starts from the sampled poses nearest it (:mod:`mjhand.metrics.seeds`), a few mm
away; the step cap grows with the distance left, so a near start closes in a few steps. Only
when no seed converges does the solver walk from the given start and random ones.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import mink
import mujoco
import numpy as np

from mjhand.errors import ModelError
from mjhand.metrics.ik_tasks import ContactTask, CouplingTask, StepLimit, collision_limit
from mjhand.metrics.seeds import SeedTable
from mjhand.metrics.targets import TargetPoint, target_point
from mjhand.model.compiled import joint_couplings, palm_bodies
from mjhand.model.contacts import DistanceProbe, GeomPair, collision_pairs, pair_distances
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, PULP
from mjhand.units import rad_from_deg


@dataclass(frozen=True)
class IKSettings:
    """Solver settings. Lengths in [m], angles in [rad]."""

    tol: float = 1e-3
    """Largest pulp-to-target distance that counts as reached [m]."""
    converge: float = 0.25e-3
    """A start iterates until the pulp is this close [m], well inside ``tol``, so that a
    verdict does not sit on the tolerance."""
    eps: float = 0.5e-3
    """Accepted overlap between thumb and hand geoms (soft finger surfaces) [m]."""
    max_step: float = rad_from_deg(1.5)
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
    seeded: bool = True
    """Start from the sampled poses nearest the target (:mod:`mjhand.metrics.seeds`) before the
    given and random starts, and end at the first start whose answer is reached. False:
    the given and random starts only, until one converges (the reference solver). Later
    starts can only lower the error of a reached answer, never change the verdict; a
    crease, where a convex pulp meets a concave corner, often cannot get within
    ``converge`` without exceeding ``eps``, and would run every start."""
    seed_starts: int = 6
    """How many clear seeds are walked before falling back to the given and random starts."""
    seed_stall_iterations: int = 2
    """A seeded start ends after this many iterations without progress: it starts a few
    mm from the answer and converges in a few steps, or is blocked."""
    step_lever: float = 10e-3
    """The step cap adapts to the distance left: at least ``error / step_lever`` [rad], a
    lever shorter than any of the thumb's, so a near start closes in a few steps [m]."""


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
        self.couplings = joint_couplings(model)
        bodies = {name: {model.body(b).id for b in bs} for name, bs in CHAIN_BODIES.items()}
        bodies["palm"] = palm_bodies(model)
        self._geoms = {
            name: [
                g
                for g in range(model.ngeom)
                if model.geom_bodyid[g] in ids
                and (model.geom_contype[g] or model.geom_conaffinity[g])
            ]
            for name, ids in bodies.items()
        }
        self.pairs: list[GeomPair] = collision_pairs(model)
        """Every geom pair MuJoCo's collision detection considers: the verdict checks all."""
        self._config_limit = mink.ConfigurationLimit(model, gain=0.95)
        self._coupling = CouplingTask(model, self.couplings)
        self._targets: dict[str, TargetPoint] = {}
        self._seeds: SeedTable | None = None
        self._probe = DistanceProbe(model, self.settings.detection_distance)
        self._configuration = mink.Configuration(model)
        self._verify_data = mujoco.MjData(model)
        self.scratch = mujoco.MjData(model)
        """A ``MjData`` for kinematics of the moment (the seeds' start pose; callers may use
        it between solves)."""
        self._limits: dict[str | None, mink.CollisionAvoidanceLimit] = {}
        chain_joints = {model.joint(j).id for js in CHAIN_JOINTS.values() for j in js}
        self._other_dofs = [
            int(model.jnt_dofadr[j]) + k
            for j in range(model.njnt)
            if j not in chain_joints
            for k in range(_DOFS[int(model.jnt_type[j])])
        ]

    # -- checks --------------------------------------------------------------------------

    def couple(self, q: np.ndarray) -> np.ndarray:
        """``q`` with every follower joint set from its leader."""
        q = np.array(q, dtype=float)
        for follower, leader, ratio in self.couplings:
            q[follower] = ratio * q[leader]
        return q

    def target(self, name: str) -> TargetPoint:
        """The target point called ``name`` (a site, or a crease; see
        :mod:`mjhand.metrics.targets`)."""
        if name not in self._targets:
            self._targets[name] = target_point(self.model, name)
        return self._targets[name]

    def check(self, q: np.ndarray, site: str, target: str) -> ContactCheck:
        """Re-check a pose in a fresh ``MjData`` with ``mj_forward``."""
        return verify_contact(
            self.model, q, site, self.target(target), self.pairs, self.couplings, self._verify_data
        )

    # -- solving -------------------------------------------------------------------------

    def solve(
        self,
        target: str,
        finger: str | None,
        q_start: np.ndarray,
        rng: np.random.Generator,
        thumb_site: str = PULP,
    ) -> tuple[IKSolution, ContactCheck]:
        """Bring ``thumb_site`` (the pulp by default) onto the target ``target``.

        Args:
            target: a target name: a site (on ``finger``, or on the palm when ``finger`` is
                None) or a crease ``<finger>_<pip|dip>_target``.
            finger: the opposed finger that moves with the thumb, or None (thumb alone).
            q_start: the given start [rad]; non-moving fingers stay where it puts them.
            rng: source of the random starts tried after the given one.

        Returns:
            The best solution (reached first, then the smallest error) and its check. Starts
            are tried until one reaches the target (``settings.seeded``), or reaches it
            within ``settings.converge``.
        """
        _require(self.model, mujoco.mjtObj.mjOBJ_SITE, [thumb_site])
        point = self.target(target)
        moving = list(CHAIN_JOINTS["thumb"]) + (list(CHAIN_JOINTS[finger]) if finger else [])
        s = self.settings
        best: tuple[IKSolution, ContactCheck] | None = None
        total = 0
        for name, q0 in self._starts(q_start, moving, finger, target, rng, thumb_site):
            q, iterations = self._solve_from(
                q0, point, moving, finger, thumb_site, near=name.startswith("seed")
            )
            total += iterations
            check = self.check(q, thumb_site, target)
            ok = check.reached(s.tol, s.eps)
            if best is None or (ok, -check.error) > (
                best[1].reached(s.tol, s.eps),
                -best[1].error,
            ):
                best = (IKSolution(q, total, name), check)
            if ok and (s.seeded or check.error <= s.converge):
                break
        assert best is not None
        return best[0]._replace(iterations=total), best[1]

    def _starts(self, q_start, moving, finger, target, rng, thumb_site):
        """Seeds nearest the target (if ``settings.seeded``), then the given start, then
        seeded random ones (moving joints uniform in range). Lazy: a start is made only
        when the ones before it did not converge, and the random stream is drawn in the
        same order either way."""
        given = self.couple(q_start)
        if self.settings.seeded:
            yield from self._seeded(given, finger, target, thumb_site)
        if self.check(given, thumb_site, target).min_distance >= -self.settings.eps:
            # The collision limit only forbids going deeper: a penetrating start is stuck.
            yield "given", given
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
            yield f"random{k}", q

    def _seeded(self, given, finger, target, thumb_site):
        """The clear candidates of :class:`SeedTable`, nearest first."""
        model = self.model
        data = self.scratch
        data.qpos[:] = given
        mujoco.mj_kinematics(model, data)
        if self._seeds is None:
            thumb = [model.joint(j).id for j in CHAIN_JOINTS["thumb"]]
            self._seeds = SeedTable(model, thumb, self.couplings)
        fjoints = [model.joint(j).id for j in CHAIN_JOINTS[finger]] if finger else None
        site = model.site(thumb_site).id
        thumb_adr = [int(model.jnt_qposadr[model.joint(j).id]) for j in CHAIN_JOINTS["thumb"]]
        walked = 0
        for k, (q_thumb, q_finger, _) in enumerate(
            self._seeds.candidates(site, self.target(target), fjoints, data)
        ):
            q = given.copy()
            q[thumb_adr] = q_thumb
            for adr, value in q_finger:
                q[adr] = value
            if self._min_distance_at(q) < -self.settings.eps:
                continue
            yield f"seed{k}", q
            walked += 1
            if walked >= self.settings.seed_starts:
                return

    def _collision_limit(self, finger: str | None) -> mink.CollisionAvoidanceLimit:
        """Thumb against the rest of the hand, and the moving finger against the others."""
        if finger not in self._limits:
            s = self.settings
            self._limits[finger] = collision_limit(
                self.model, self._geoms, finger, s.eps, s.detection_distance
            )
        return self._limits[finger]

    def _solve_from(
        self,
        q0: np.ndarray,
        target: TargetPoint,
        moving: list[str],
        finger: str | None,
        thumb_site: str,
        near: bool,
    ) -> tuple[np.ndarray, int]:
        """Walk from ``q0``. A ``near`` start (a seed) adapts its step cap to the distance
        left and ends after ``seed_stall_iterations`` without progress; any other start
        walks as the unseeded solver does, so that the fallback finds what it found."""
        s, model = self.settings, self.model
        configuration = self._configuration
        configuration.update(q0)
        task = ContactTask(model, thumb_site, target)
        frozen = [
            int(model.jnt_dofadr[model.joint(j).id])
            for chain in CHAIN_JOINTS.values()
            for j in chain
            if j not in moving
        ]
        # Joints of no chain (a described hand's wrist, finger abduction) stay as given.
        frozen += self._other_dofs
        constraints: list[mink.Task] = [self._coupling]
        if frozen:
            constraints.append(mink.DofFreezingTask(model, dof_indices=frozen))
        collision = self._collision_limit(finger)
        step = StepLimit(model, [int(model.jnt_dofadr[model.joint(j).id]) for j in moving])
        stall = s.seed_stall_iterations if near else s.stall_iterations
        best, best_iteration = np.inf, 0
        iteration = 0
        for iteration in range(s.max_iterations):
            error = float(np.linalg.norm(task.compute_error(configuration)))
            if error <= s.converge:
                break
            if error < best - s.stall_progress:
                best, best_iteration = error, iteration
            elif iteration - best_iteration > stall:
                break
            step.cap = max(s.max_step, error / s.step_lever) if near else s.max_step
            limits = [self._config_limit, step, collision]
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
                if self._min_distance_at(configuration.q) >= -(s.eps - 0.05e-3):
                    break
                configuration.update(q_previous)
                velocity = 0.5 * velocity
            else:
                break
        return self.couple(configuration.q), iteration

    def _min_distance_at(self, q: np.ndarray) -> float:
        """The smallest distance over all collision pairs at pose ``q`` [m]."""
        return self._probe.measure(q)[0]


def verify_contact(
    model: mujoco.MjModel,
    q: np.ndarray,
    site: str,
    target: TargetPoint | str,
    pairs: list[GeomPair] | None = None,
    couplings: list[tuple[int, int, float]] | None = None,
    data: mujoco.MjData | None = None,
) -> ContactCheck:
    """Measure a pose in a fresh ``MjData`` after ``mj_forward``.

    ``data``, if given, is reset first (``mj_resetData``): nothing of a previous use
    carries over, as in a new one.

    Distance between the site and the target point (a site, or a crease computed at this
    pose), the smallest signed distance of ``pairs`` (default: every pair MuJoCo's collision
    detection considers) from ``mj_geomDistance``, joint limits and couplings.
    """
    if isinstance(target, str):
        target = target_point(model, target)
    pairs = collision_pairs(model) if pairs is None else pairs
    if data is None:
        data = mujoco.MjData(model)
    else:
        mujoco.mj_resetData(model, data)
    data.qpos[:] = q
    mujoco.mj_forward(model, data)
    error = float(np.linalg.norm(data.site(site).xpos - target.position(model, data)))
    distances = pair_distances(model, data, pairs, 0.05)
    k = int(np.argmin(distances))
    closest = (model.geom(pairs[k].geom1).name, model.geom(pairs[k].geom2).name)
    lo, hi = model.jnt_range.T
    limited = model.jnt_limited.astype(bool)
    qpos = q[model.jnt_qposadr]
    within = bool(np.all((qpos >= lo - 1e-9) & (qpos <= hi + 1e-9) | ~limited))
    couplings = joint_couplings(model) if couplings is None else couplings
    coupling_error = max((abs(q[f] - r * q[ld]) for f, ld, r in couplings), default=0.0)
    return ContactCheck(error, float(distances[k]), closest, within, float(coupling_error))


_DOFS = {
    int(mujoco.mjtJoint.mjJNT_FREE): 6,
    int(mujoco.mjtJoint.mjJNT_BALL): 3,
    int(mujoco.mjtJoint.mjJNT_SLIDE): 1,
    int(mujoco.mjtJoint.mjJNT_HINGE): 1,
}


def _require(model: mujoco.MjModel, kind: mujoco.mjtObj, names: list[str]) -> None:
    for name in names:
        if mujoco.mj_name2id(model, kind, name) < 0:
            what = str(kind).split("_")[-1].lower()
            raise ModelError(
                f"model has no {what} named {name!r}; accepted: a model following mjhand's "
                "naming scheme (mjhand build writes one)"
            )
