"""The contact IK's mink tasks and limits: the thumb site onto its target
(:class:`ContactTask`), the model's couplings as hard rows (:class:`CouplingTask`), a joint
step cap that can change between iterations (:class:`StepLimit`) and the collision-avoidance
limit between the thumb, the moving finger and the rest of the hand (:func:`collision_limit`).
:class:`mjhand.metrics.ik.ContactIK` solves with them.
"""

from __future__ import annotations

import mink
import mujoco
import numpy as np

from mjhand.metrics.targets import TargetPoint


class ContactTask(mink.Task):
    """The thumb site onto a target point: error p_site - p_target, Jacobian J_site - J_target.

    The target may move on its link with the configuration (a crease): its Jacobian
    includes that motion (:meth:`TargetPoint.jacobian`). Its norm is the Euclidean distance.
    """

    def __init__(self, model: mujoco.MjModel, site: str, target: TargetPoint):
        super().__init__(cost=np.ones(3), gain=1.0)
        self.model, self.site, self.target = model, model.site(site).id, target

    def compute_error(self, configuration: mink.Configuration) -> np.ndarray:
        data = configuration.data
        return data.site_xpos[self.site] - self.target.position(self.model, data)

    def compute_jacobian(self, configuration: mink.Configuration) -> np.ndarray:
        data = configuration.data
        jac = np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, data, jac, None, self.site)
        return jac - self.target.jacobian(self.model, data)


class CouplingTask(mink.Task):
    """The model's couplings as hard rows: q_follower - ratio * q_leader = 0.

    The rows come from the model's own joint equalities and fixed-tendon equalities
    (:func:`mjhand.model.compiled.joint_couplings`); they are linear, so the Jacobian is
    constant. A test holds them equal, row for row up to sign, to the equality rows
    ``mj_forward`` puts in ``efc_J``.
    mink's ``EqualityConstraintTask`` would build the same rows from ``efc_J`` at every
    step (and, in mink 1.3.0, gets the tendon row wrong: ``Configuration.update`` never
    calls ``mj_tendon``).
    """

    def __init__(self, model: mujoco.MjModel, couplings: list[tuple[int, int, float]]):
        super().__init__(cost=np.ones(len(couplings)), gain=1.0)
        dof = {int(model.jnt_qposadr[j]): int(model.jnt_dofadr[j]) for j in range(model.njnt)}
        self._follower = np.array([f for f, _, _ in couplings], dtype=int)
        self._leader = np.array([ld for _, ld, _ in couplings], dtype=int)
        self._ratio = np.array([r for _, _, r in couplings])
        self._jacobian = np.zeros((len(couplings), model.nv))
        for row, (f, ld, r) in enumerate(couplings):
            self._jacobian[row, dof[f]] += 1.0
            self._jacobian[row, dof[ld]] -= r

    def compute_error(self, configuration: mink.Configuration) -> np.ndarray:
        q = configuration.q
        return q[self._follower] - self._ratio * q[self._leader]

    def compute_jacobian(self, configuration: mink.Configuration) -> np.ndarray:
        return self._jacobian


class StepLimit(mink.Limit):
    """At most ``cap`` [rad] of change per iteration on each of the given DoFs.

    mink's ``VelocityLimit`` with a cap that can change between iterations (the contact IK
    adapts it to the distance left) without being rebuilt.
    """

    def __init__(self, model: mujoco.MjModel, dofs: list[int], cap: float = 0.0):
        self.cap = cap
        projection = np.eye(model.nv)[dofs]
        self._G = np.vstack([projection, -projection])

    def compute_qp_inequalities(self, configuration, dt: float) -> mink.Constraint:
        return mink.Constraint(G=self._G, h=np.full(len(self._G), dt * self.cap))


def collision_limit(
    model: mujoco.MjModel,
    geoms: dict[str, list[int]],
    finger: str | None,
    eps: float,
    detection_distance: float,
) -> mink.CollisionAvoidanceLimit:
    """Thumb against the rest of the hand, and the moving finger against the others.

    ``geoms``: the colliding geoms of each chain and of the palm (keys ``thumb``, the
    fingers, ``palm``); ``eps``: the accepted overlap [m]; pairs closer than
    ``detection_distance`` [m] enter the limit.
    """
    names = {k: [model.geom(g).name for g in gs] for k, gs in geoms.items()}
    pairs = [(names["thumb"], [g for k, gs in names.items() if k != "thumb" for g in gs])]
    if finger:
        others = [g for k, gs in names.items() if k not in ("thumb", finger) for g in gs]
        pairs.append((names[finger], others))
    return mink.CollisionAvoidanceLimit(
        model,
        geom_pairs=pairs,
        gain=0.85,
        minimum_distance_from_collisions=-(eps - 0.1e-3),
        collision_detection_distance=detection_distance,
    )
