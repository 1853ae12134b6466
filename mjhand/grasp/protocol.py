"""The grasp protocol: one run of a grasp in its scene, and its verdict.

:func:`simulate` runs the protocol under gravity, in the world frame, on a scene
(:func:`mjhand.grasp.scene.build_scene`; :func:`mjhand.grasp.check.check_grasp` runs a
scenario by name), on the timeline of :mod:`mjhand.grasp.timeline`:

1. approach: the mocap wrist moves from ``start_offset_mm`` onto the grasp pose, the hand
   in its ``preshape``;
2. close: the actuator targets ramp to the ``close`` command, then are held (``squeeze_s``);
   a fixture is released here;
3. lift 100 mm in 1 s (minimum-jerk), hold 2 s, then shake +-20 mm at 2 Hz for 2 s along
   world x, y and z in turn.

The object's pose in the palm frame is measured at 50 Hz (:data:`CHECK_PERIOD`) from the
moment the hand carries it (the start of the lift on a table, the release of a fixture).
The check passes when that pose never moves by 5 mm or turns by 5 deg, the object never
touches the table or the floor after lift-off, and MuJoCo raises no warning. It stops at
the first failure.

At the end of the hold (or at the failure, if it comes first) the result reports the normal
force the object takes from each chain (the four fingers, the thumb, the palm), the thumb's
share of the total, and for each thumb contact the link and the side of it that presses on
the object (:func:`mjhand.grasp.contacts.contact_side`): ``palmar`` is a thumb that opposes
the fingers with its pad or the palmar surface of its phalanges.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from mjhand.grasp import quality
from mjhand.grasp.contacts import chain_failure, hand_forces, touches_support
from mjhand.grasp.result import GraspResult
from mjhand.grasp.scenario import CHAINS
from mjhand.grasp.scene import Scene
from mjhand.grasp.timeline import phases, wrist_target
from mjhand.model.stability import unstable_reason
from mjhand.names import ACTUATOR_NAMES
from mjhand.units import deg_from_rad, mm_from_m

LIFT_OFF = 0.005
"""The object has left its table once it has risen this much [m]; from then on it must not
touch the table or the floor again."""

MAX_SLIP = 0.005
"""[m]"""
MAX_SLIP_DEG = 5.0

CHECK_PERIOD = 0.02
"""Slip, support contacts and MuJoCo warnings are checked every 20 ms (50 Hz), not every
step; in between, the only Python work of a step is setting its actuator targets and mocap
wrist from precomputed arrays (a few us against the step's 100 us).

The controls stay per step: held for 10 ms chunks, they turn a phone grasp on the edge
(the per-actuator minima the per-step check found) from 4.94 deg of slip to 5.0 to 5.4 deg,
a verdict changed, and sampling them 1 ms late gives 5.08 deg. The trajectory is the one
the per-step check simulated, step for step.

What the 50 Hz slip gives against a per-step one: a sample of the same trajectory, so its
maximum is a lower bound of the per-step maximum, short of it by at most the slip's change
within 10 ms of a sample. The slip follows the 2 Hz shake (25 samples a period: a sampled
sine peak is short by 1 - cos(pi / 25) = 0.8 %) and the object's creep, slow next to
10 ms. Measured on the default hand against the per-step slip of the same run: the can's
peaks (1.659 mm, 1.124 deg) and the phone's 0.785 mm are the same, its 2.157 deg 0.006 deg
short; on the edge (the phone at its per-actuator minima) 4.910 deg against 4.942.
A failure is seen at the first check past it, up to 20 ms late, so a failed run's time,
contacts and forces are those of that check. Warnings are counted by MuJoCo at every step
(``data.warning``) and are all seen at the next check."""

VIDEO_FPS = 15
"""Frames per simulated second of a grasp video: 7.5 a period of the 2 Hz shake. Each frame
costs a CPU render (about 0.1 s here, see :data:`mjhand.render.VIDEO_SAMPLES`)."""


def _pose_in_palm(data: mujoco.MjData, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    R_world_palm = data.xmat[scene.palm_body].reshape(3, 3)
    R_world_object = data.xmat[scene.object_body].reshape(3, 3)
    p = R_world_palm.T @ (data.xpos[scene.object_body] - data.xpos[scene.palm_body])
    return p, R_world_palm.T @ R_world_object


def _angle_deg(R: np.ndarray) -> float:
    return deg_from_rad(math.acos(min(1.0, max(-1.0, (np.trace(R) - 1.0) / 2.0))))


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {
        mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(data.warning) if w.number
    }


def controls(scene: Scene, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Actuator targets [rad] and mocap wrist positions [m] at ``times`` [s], one row each."""
    s = scene.scenario
    if scene.targets is not None:
        preshape, close = scene.targets
    else:
        preshape = np.array([s.preshape[a] for a in ACTUATOR_NAMES])
        close = np.array([s.close[a] for a in ACTUATOR_NAMES])
    timeline = {p.name: p for p in phases(s)}
    ramp = np.clip((times - timeline["close"].start) / s.close_time, 0.0, 1.0)
    ctrl = preshape + np.outer(ramp, close - preshape)
    return ctrl, scene.p_world_grasp + wrist_target(s, timeline, times)


def simulate(
    scene: Scene,
    force_scale: float | np.ndarray = 1.0,
    on_frame: Callable[[mujoco.MjData, str], None] | None = None,
    fps: float = VIDEO_FPS,
    with_quality: bool = False,
    on_hold: Callable[[mujoco.MjData], None] | None = None,
) -> GraspResult:
    """Run the protocol once on ``scene``; stop at the first failure of the lift, hold and
    shake. Chains touching the object against the scenario's ``[contacts]``
    (:func:`~mjhand.grasp.contacts.chain_failure`, at the end of the hold) fail it too, but
    the protocol runs on, so that ``held`` still says whether it held.

    The checks run every :data:`CHECK_PERIOD` (see there for what that means for the slip
    figures), at the start of the carry and at the end of the hold; the controls, computed
    for every step beforehand, are set at every step.

    Args:
        scene: from :func:`mjhand.grasp.scene.build_scene`.
        force_scale: multiplies every actuator's force limit (one scale, or one per actuator).
        on_frame: called with the data and the phase name ``fps`` times per simulated second.
        with_quality: compute :attr:`~mjhand.grasp.result.GraspResult.quality` (up to a
            second or so: the L-infinity hull of three contacts).
        on_hold: called with the data at the end of the hold, if the run gets there.
    """
    run = _Run(scene, force_scale)
    timeline, dt = run.timeline, run.dt
    next_frame = 0.0
    phase_names = list(timeline)
    phase = phase_names[0]
    step = 0
    while True:
        t = step * dt
        while t >= timeline[phase].end and phase != phase_names[-1]:
            phase = phase_names[phase_names.index(phase) + 1]
        run.events(step, with_quality)
        run.check(step, t, phase)
        if on_hold is not None and step == run.hold_end:
            on_hold(run.data)
        if on_frame is not None and t >= next_frame - 1e-9:
            on_frame(run.data, phase)
            next_frame += 1.0 / fps
        if run.failure is not None or step == run.steps:
            break
        step = run.advance(step, next_frame if on_frame is not None else None)
    return run.result(force_scale)


class _Run:
    """One run of the protocol on a scene: the simulation, its events, its checks and what
    they measured so far (:func:`simulate` drives it)."""

    def __init__(self, scene: Scene, force_scale: float | np.ndarray):
        self.scene = scene
        s = scene.scenario
        model = self.model = scene.model
        model.actuator_forcerange[:] = np.outer(scene.force_limits * force_scale, [-1.0, 1.0])
        data = self.data = mujoco.MjData(model)
        data.qpos[:] = scene.qpos_start
        timeline = self.timeline = {p.name: p for p in phases(s)}
        dt = self.dt = model.opt.timestep
        self.steps = round(max(p.end for p in timeline.values()) / dt)
        self.check_every = max(1, round(CHECK_PERIOD / dt))
        self.ctrl, self.wrist = controls(scene, np.arange(self.steps) * dt)
        mujoco.mj_forward(model, data)
        self.carry_phase = "settle" if s.support == "fixture" else "lift"
        self.carry_start = round(timeline[self.carry_phase].start / dt)
        self.lift_start = round(timeline["lift"].start / dt)
        self.hold_end = round(timeline["hold"].end / dt)
        self.has_object = scene.object_body >= 0
        self.reference: tuple[np.ndarray, np.ndarray] | None = None
        """The object's pose at the start of the carry (position, rotation)."""
        self.z_reference = 0.0
        self.max_slip = self.max_deg = self.slip = 0.0
        self.lifted_off = False
        self.failure: str | None = None
        self.contacts = dict.fromkeys(CHAINS, 0)
        self.per_chain: dict[str, float] = dict.fromkeys(CHAINS, 0.0)
        self.thumb: list[dict] = []
        self.wrong_chains: str | None = None
        self.quality: quality.GraspQuality | None = None
        self.peak = np.zeros(model.nu)

    def events(self, step: int, with_quality: bool) -> None:
        """The grasp's quality at the start of the lift; at the start of the carry, the
        fixture released and the object's reference pose taken."""
        scene, data = self.scene, self.data
        if step == self.lift_start and with_quality and self.has_object:
            # The contacts of the last step, with the hand alone (not the table).
            self.quality = quality.from_mujoco(
                self.model, data, scene.object_body, touching=scene.chain_of_geom
            )
        if step == self.carry_start:
            if scene.fixture is not None:
                data.eq_active[scene.fixture] = 0
            if self.has_object:
                self.reference = _pose_in_palm(data, scene)
                self.z_reference = data.xpos[scene.object_body][2]

    def check(self, step: int, t: float, phase: str) -> None:
        """At a check (every :data:`CHECK_PERIOD`, the carry's start, the hold's end, the
        last step): the slip, the support contacts and MuJoCo's warnings; at the hold's end
        (or the failure before it), the forces per chain."""
        scene, data = self.scene, self.data
        checked = step % self.check_every == 0 or step in (
            self.carry_start,
            self.hold_end,
            self.steps,
        )
        if self.reference is not None and checked:
            self.check_slip(t, phase)
        # The cheap test first: unstable_reason lists the warnings in 0.4 ms.
        if (
            checked
            and self.failure is None
            and (data.warning.number.any() or not np.isfinite(data.qacc).all())
        ):
            self.failure = f"{unstable_reason(data)} at t = {t:.2f} s ({phase})"
        if self.has_object and (
            step == self.hold_end or (self.failure is not None and step < self.hold_end)
        ):
            self.contacts, self.per_chain, self.thumb = hand_forces(data, scene)
            self.wrong_chains = chain_failure(scene.scenario, self.per_chain)

    def check_slip(self, t: float, phase: str) -> None:
        """The object's slip from its reference pose, and whether it touched the support or
        the floor after lift-off."""
        scene, data = self.scene, self.data
        p, R = _pose_in_palm(data, scene)
        assert self.reference is not None  # taken at the carry's start, before any check
        slip = self.slip = float(np.linalg.norm(p - self.reference[0]))
        angle = _angle_deg(self.reference[1].T @ R)
        self.max_slip, self.max_deg = max(self.max_slip, slip), max(self.max_deg, angle)
        touching = touches_support(data, scene)
        rise = data.xpos[scene.object_body][2] - self.z_reference
        if not self.lifted_off and (scene.fixture is not None or rise > LIFT_OFF):
            self.lifted_off = True
        if self.lifted_off and touching:
            self.failure = f"the object touched the support or the floor at t = {t:.2f} s ({phase})"
        elif slip >= MAX_SLIP:
            mm, limit = mm_from_m(slip), mm_from_m(MAX_SLIP)
            self.failure = f"slip {mm:.1f} mm >= {limit:g} mm at t = {t:.2f} s ({phase})"
        elif angle >= MAX_SLIP_DEG:
            self.failure = (
                f"slip {angle:.1f} deg >= {MAX_SLIP_DEG:g} deg at t = {t:.2f} s ({phase})"
            )

    def advance(self, step: int, next_frame: float | None) -> int:
        """Step to the next check, event or frame (``next_frame`` [s], ``None``: no frames),
        whichever comes first, setting the controls at every step; returns that step."""
        model, data = self.model, self.data
        check = self.check_every
        stop = min((step // check + 1) * check, self.steps)
        for event in (self.carry_start, self.hold_end):
            if step < event < stop:
                stop = event
        if next_frame is not None:
            stop = min(stop, max(step + 1, math.ceil((next_frame - 1e-9) / self.dt)))
        for i in range(step, stop):
            data.ctrl[:] = self.ctrl[i]
            data.mocap_pos[0] = self.wrist[i]
            mujoco.mj_step(model, data)
            np.maximum(self.peak, np.abs(data.actuator_force), out=self.peak)
        return stop

    def result(self, force_scale: float | np.ndarray) -> GraspResult:
        """The verdict and what the run measured."""
        failure = self.failure
        if failure is None and not self.has_object:
            # The whole protocol still runs (the benchmark's contact-free baseline).
            start = self.timeline[self.carry_phase].start
            failure = f"no object in the hand when the lift began (t = {start:.2f} s)"
        held = failure is None
        if self.wrong_chains is not None:
            failure = self.wrong_chains if held else f"{failure}; {self.wrong_chains}"
        return GraspResult(
            object=self.scene.scenario.name,
            passed=failure is None,
            held=held,
            max_slip_mm=mm_from_m(self.max_slip),
            max_slip_deg=self.max_deg,
            final_slip_mm=mm_from_m(self.slip),
            contacts=sum(self.contacts.values()),
            per_chain_contacts=self.contacts,
            quality=self.quality,
            normal_force_n=sum(self.per_chain.values()),
            per_chain_force_n=self.per_chain,
            warnings=_warnings(self.data),
            failure=failure,
            force_scale=force_scale,
            duration_s=self.data.time,
            thumb_contacts=self.thumb,
            peak_torque_nm=self.peak,
        )
