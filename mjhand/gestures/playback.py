"""A gesture sequence played through the actuators from ``home``, under gravity."""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.gestures.library import GESTURE_CAMERA, Sequence
from mjhand.gestures.solver import GestureSolver
from mjhand.model.stability import unstable_reason
from mjhand.render import Renderer
from mjhand.trajectory import min_jerk
from mjhand.units import deg_from_rad


def play_sequence(
    solver: GestureSolver,
    sequence: Sequence,
    poses: dict[str, np.ndarray],
    render: bool = False,
    size: tuple[int, int] = (480, 360),
) -> tuple[list[np.ndarray], dict]:
    """Play ``sequence`` through the actuators from ``home``, under gravity.

    Each step moves the controls from where they are to the gesture's along a minimum-jerk
    profile over its transition time, then holds. Frames are rendered at the sequence's
    frame rate when ``render``.

    Returns:
        The frames, and figures: per step the largest actuated-joint error at the end of its
        hold [deg], the MuJoCo warnings and the duration [s].
    """
    m = solver.model
    data = mujoco.MjData(m)
    data.qpos[:] = solver.home
    data.ctrl[:] = solver.home_ctrl
    mujoco.mj_forward(m, data)
    adr = m.jnt_qposadr[m.actuator_trnid[:, 0]]
    frames: list[np.ndarray] = []
    frame_dt = 1.0 / sequence.fps
    renderer = Renderer(m, *size, video=True) if render else None
    t, next_frame = 0.0, 0.0
    step_errors = []
    unstable = None
    try:
        for step in sequence.steps:
            start = data.ctrl.copy()
            pose = poses[step.gesture]
            target = solver.actuator_targets(solver.lifted(pose) if step.lifted else pose)
            now = data.qpos.copy()
            # A thumb leaving the web space sideways goes lifted for the first half of the
            # transition (about its CMC flexion alone), then on.
            via = None
            if solver.leaves_web_space(now, pose):
                via = solver.actuator_targets(solver.lifted(now))
            begin = t
            end = begin + step.transition_s + step.hold_s
            while t < end - 1e-9:
                if renderer is not None and t >= next_frame - 1e-9:
                    frames.append(renderer.render(data, GESTURE_CAMERA))
                    next_frame += frame_dt
                if via is None:
                    s = min_jerk((t - begin) / step.transition_s)
                    data.ctrl[:] = start + s * (target - start)
                elif t - begin < step.transition_s / 2:
                    s = min_jerk((t - begin) / (step.transition_s / 2))
                    data.ctrl[:] = start + s * (via - start)
                else:
                    s = min_jerk((t - begin - step.transition_s / 2) / (step.transition_s / 2))
                    data.ctrl[:] = via + s * (target - via)
                mujoco.mj_step(m, data)
                t += m.opt.timestep
                if unstable is None and (reason := unstable_reason(data)) is not None:
                    unstable = f"at t = {t:.3f} s: {reason}"
            step_errors.append(round(deg_from_rad(np.abs(data.qpos[adr] - target).max()), 3))
    finally:
        if renderer is not None:
            renderer.close()
    figures = {
        "steps": [s.gesture for s in sequence.steps],
        "end_of_hold_error_deg": step_errors,
        # A diverging simulation is reset by MuJoCo, counts included: it counts as one here.
        "warnings": int(sum(w.number for w in data.warning)) + (unstable is not None),
        "unstable": unstable,
        "duration_s": round(sequence.duration_s, 3),
        "frames": len(frames),
        "fps": sequence.fps,
    }
    return frames, figures
