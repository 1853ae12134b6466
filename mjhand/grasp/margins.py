"""The torque margin of a grasp: the smallest force limits at which the check still holds.

The smallest common scale on the actuators' force limits at which the check still passes is
found by bisection (:func:`min_common_scale`) from a static estimate
(:func:`static_force_scale`: weight and shake over friction); then each actuator's own
limit is bisected down from there in turn (:func:`min_torques`), in [N m], to
:data:`~mjhand.grasp.result.FORCE_SCALE_RESOLUTION` of the limits: the designer's motor
requirement, a set that holds all together. :func:`mjhand.grasp.check.check_grasp` adds
them to its result.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from mjhand.grasp.protocol import simulate
from mjhand.grasp.result import FORCE_SCALE_RESOLUTION, GraspResult
from mjhand.grasp.scenario import CHAINS
from mjhand.grasp.scene import Scene
from mjhand.grasp.timeline import SHAKE_AMPLITUDE, SHAKE_FREQUENCY
from mjhand.names import ACTUATOR_NAMES


def static_force_scale(
    scene: Scene, full: GraspResult, scales: np.ndarray | None = None, k: int | None = None
) -> float:
    """A static lower estimate of the force scale the grasp needs, from a full-force run.

    The grip must carry the object's weight and the protocol's peak acceleration by
    friction: ``mu N >= m (g + a)``, ``a`` the shake's ``A (2 pi f)^2`` (3.2 m/s^2; the
    lift's peak is 0.6 m/s^2), ``mu`` the largest sliding friction of a hand or object geom
    (MuJoCo takes the larger of a pair). A chain pressing with torque ``tau`` over its lever
    arm ``r`` (joint to contact [m]) gives ``N = tau / r``; the full-force run measures
    ``sum tau / r`` per chain at the end of its hold (``per_chain_force_n``; the lever arms
    are where the contacts settled), so at a scale ``s`` a chain presses ``s`` times that.

    Args:
        scene: the grasp.
        full: a passing run at a common scale (normally 1).
        scales: with ``k``, the current per-actuator scales.
        k: an actuator index: the estimate of its own scale with the others kept at
            ``scales`` (a chain at the smallest scale of its actuators); 0 when they carry
            the load without it.

    Returns:
        The force scale, a fraction of the full force limits.
    """
    model = scene.model
    geoms = [*scene.chain_of_geom, *scene.object_geoms]
    mu = float(model.geom_friction[geoms, 0].max())
    acceleration = SHAKE_AMPLITUDE * (2 * math.pi * SHAKE_FREQUENCY) ** 2
    needed = float(model.body_mass[scene.object_body]) * (
        float(np.linalg.norm(model.opt.gravity)) + acceleration
    )
    chain_of = [a if a in CHAINS else "thumb" for a in ACTUATOR_NAMES]
    per_scale = {c: full.per_chain_force_n[c] / full.force_scale for c in CHAINS if c != "palm"}
    if k is None:
        return needed / mu / max(sum(per_scale.values()), 1e-9)
    assert scales is not None, "static_force_scale: k is given with the current scales"
    others = sum(
        per_scale[c] * min(scales[j] for j, cj in enumerate(chain_of) if cj == c)
        for c in per_scale
        if c != chain_of[k]
    )
    own = per_scale[chain_of[k]]
    if own <= 0:
        return 0.0
    return float(np.clip((needed / mu - others) / own, 0.0, scales[k]))


def _smallest_scale(
    holds: Callable[[float], float | None], estimate: float, hi: float
) -> tuple[float, int]:
    """Smallest scale in [0, ``hi``] that passes, to :data:`FORCE_SCALE_RESOLUTION`, given
    that ``hi`` passes; ``estimate``, a lower estimate of it, is tried first. When the
    estimate fails, the bracket grows from it by doubling until a scale passes (the answer
    is usually within twice the estimate); when it passes it is the upper end, 0 the lower.

    ``holds(x)`` simulates at ``x``: ``None`` when the check fails, else the smallest scale
    known to pass with it (``x``, or less when the run never needed ``x``: see
    :func:`_same_run_scale`). Assumes a scale that holds holds at every larger one. The
    smallest scale tried (and reported) is the resolution: [0, resolution] is bracket
    enough, and a motor of no torque at all is no requirement. Returns (scale, simulations).
    """
    grow = estimate > FORCE_SCALE_RESOLUTION  # doubling from the resolution is blind
    estimate = max(estimate, FORCE_SCALE_RESOLUTION)
    lo, runs = 0.0, 0

    def trial(x: float) -> bool:
        """Simulate at ``x``: the bracket's upper end if it holds, else its lower end."""
        nonlocal lo, hi, runs
        runs += 1
        held = holds(x)
        if held is not None:
            hi = held
            return True
        lo = x
        return False

    if estimate < hi and not trial(estimate):
        while grow and 2 * lo < hi - FORCE_SCALE_RESOLUTION:
            if trial(2 * lo):
                break
    while hi - lo > FORCE_SCALE_RESOLUTION + 1e-12:
        trial((lo + hi) / 2.0)
    return hi, runs


def _same_run_scale(scene: Scene, run: GraspResult, scale: float, k: int | None) -> float:
    """The smallest scale, for actuator ``k`` (every actuator together: ``None``), at which
    the passing ``run`` (``scale`` there) would be the same run, step for step.

    A force limit clamps an actuator only where its force reaches it: a limit lowered to the
    run's peak torque (:attr:`~mjhand.grasp.result.GraspResult.peak_torque_nm`) changes no
    step. The common scale can drop to the largest peak of all, one actuator's to its own;
    not below the resolution.
    """
    used = run.peak_torque_nm / scene.force_limits
    peak = float(used.max() if k is None else used[k])
    return min(scale, max(peak, FORCE_SCALE_RESOLUTION))


def min_common_scale(scene: Scene, full: GraspResult) -> tuple[float, float, int, GraspResult]:
    """The smallest common scale on the force limits at which the check passes, given the
    passing full-force run ``full``: bisected from :func:`static_force_scale` (a few
    simulations) to :data:`FORCE_SCALE_RESOLUTION`.

    Returns:
        (the scale, the static estimate, the simulations the bisection ran, the run at the
        scale found or one the same step for step).
    """
    estimate = min(static_force_scale(scene, full), 1.0)
    hi = _same_run_scale(scene, full, 1.0, None)
    same_as = {hi: full}
    scale, runs = _smallest_scale(_holds(scene, None, None, same_as), estimate, hi)
    return scale, estimate, runs, same_as[scale]


def _holds(
    scene: Scene, scales: np.ndarray | None, k: int | None, same_as: dict[float, GraspResult]
) -> Callable[[float], float | None]:
    """``holds(x)`` for :func:`_smallest_scale`: the check with every force limit at ``x``
    (``k`` ``None``), or actuator ``k``'s at ``x`` and the others at ``scales``. Each passing
    run is kept in ``same_as`` under the scale it stands for (:func:`_same_run_scale`)."""

    def holds(x: float) -> float | None:
        trial: float | np.ndarray = x
        if k is not None:
            assert scales is not None, "_holds: k is given with the current scales"
            trial = scales.copy()
            trial[k] = x
        run = simulate(scene, trial)
        if not run.passed:
            return None
        low = _same_run_scale(scene, run, x, k)
        same_as[low] = run
        return low

    return holds


def min_torques(
    scene: Scene, common_scale: float, full: GraspResult, common: GraspResult | None = None
) -> tuple[np.ndarray, list[int]]:
    """Per-actuator force limits [N m] that still hold, starting from the common minimum.

    Each actuator in turn is bisected down from ``common_scale`` times its limit (or from
    the peak torque it used, when lower: the same run), from its own static estimate
    (:func:`static_force_scale` with ``k``), with the ones already lowered kept at their new
    values and the rest at ``common_scale``: the returned set passes the check all together
    (the bisection's upper end always held). ``full`` is the full-force run the estimates
    use; ``common``, the passing run at ``common_scale`` if known (else it is simulated).
    Returns the limits and each bisection's simulations.
    """
    scales = np.full(len(scene.force_limits), common_scale)
    current = common if common is not None else simulate(scene, scales)
    runs = []
    for k in range(len(scales)):
        hi = _same_run_scale(scene, current, scales[k], k)
        same_as = {hi: current}
        estimate = static_force_scale(scene, full, scales, k)
        scales[k], n = _smallest_scale(_holds(scene, scales, k, same_as), estimate, hi)
        current = same_as[scales[k]]
        runs.append(n)
    # Rounded up to 0.1 mN m, so that the reported set is no weaker than the one that held.
    return np.ceil(scales * scene.force_limits * 1e4 - 1e-9) / 1e4, runs
