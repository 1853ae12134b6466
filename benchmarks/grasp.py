"""Real-time factor of the grasp checks against a bare stepping loop, and the torque
bisections' wall time.

For the can and the phone: one check at the stated force limits (approach, close, lift,
hold, shake: about 10.6 s simulated) against a bare loop of the same scene: the same steps
with the same open-loop inputs (the check's actuator targets, mocap wrist and fixture
release), replayed by ``mujoco.rollout`` with no Python work between the steps, so the
ratio is what the check's own Python work costs. Best of several runs taken in turn, in
one process, on one core. Then ``run_grasps`` as ``mjhand design`` calls it (each scenario
with its torque bisections): its wall time and the simulations each bisection needed.
Then the whole repertoire: its real-time factor (simulated over wall time, one check per
scenario in turn), and its wall time with the bisections on two worker processes (one
scenario each at a time, as ``mjhand design`` runs them), the simulations and the epsilon.

    python benchmarks/grasp.py
"""

from __future__ import annotations

import os
import time
from concurrent.futures import ProcessPoolExecutor

os.environ.setdefault("MUJOCO_GL", "egl")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import mujoco
import numpy as np
from mujoco import rollout

from mjhand.grasp.check import check_grasp
from mjhand.grasp.protocol import controls, simulate
from mjhand.grasp.result import FORCE_SCALE_RESOLUTION
from mjhand.grasp.scenario import load_scenario, scenario_names
from mjhand.grasp.scene import build_scene
from mjhand.grasp.timeline import phases
from mjhand.model import build_model
from mjhand.spec import default_spec

REPEATS = 5
INPUTS = (
    mujoco.mjtState.mjSTATE_CTRL | mujoco.mjtState.mjSTATE_EQ_ACTIVE
) | mujoco.mjtState.mjSTATE_MOCAP_POS
FULL = mujoco.mjtState.mjSTATE_FULLPHYSICS


def _best(*runs) -> list[float]:
    """Wall time [s] of the fastest of REPEATS calls of each of ``runs``, taken in turn (so
    that a load on the machine weighs on each alike)."""
    best = [float("inf")] * len(runs)
    for _ in range(REPEATS):
        for i, run in enumerate(runs):
            start = time.perf_counter()
            run()
            best[i] = min(best[i], time.perf_counter() - start)
    return best


def _replay(scene) -> tuple[np.ndarray, np.ndarray]:
    """The check's open-loop inputs, one row per step (its controls, the fixture's
    release), and its initial state, for ``mujoco.rollout``."""
    model = scene.model
    dt = model.opt.timestep
    timeline = {p.name: p for p in phases(scene.scenario)}
    steps = round(max(p.end for p in timeline.values()) / dt)
    ctrl, wrist = controls(scene, np.arange(steps) * dt)
    eq = np.tile(model.eq_active0.astype(float), (steps, 1))
    if scene.fixture is not None:
        eq[round(timeline["settle"].start / dt) :, scene.fixture] = 0.0
    data = mujoco.MjData(model)
    data.qpos[:] = scene.qpos_start
    state = np.empty(mujoco.mj_stateSize(model, FULL))
    mujoco.mj_getState(model, data, state, FULL)
    return np.hstack([ctrl, eq, wrist])[None], state  # in mjtState's bit order


def _check(name: str):
    return check_grasp(default_spec(), name)


def main() -> None:
    spec = default_spec()
    hand = build_model(spec)
    simulated_total = wall_total = 0.0
    for name in scenario_names():
        scene = build_scene(hand, load_scenario(name))
        model = scene.model
        final = []

        def keep(data: mujoco.MjData, phase: str, final: list = final) -> None:
            final[:] = [data.qpos.copy()]

        # One frame at the start and one at the end: the end state.
        end = max(p.end for p in phases(scene.scenario))
        simulated = simulate(scene, on_frame=keep, fps=1.0 / end).duration_s
        control, state = _replay(scene)
        data = mujoco.MjData(model)

        def replay(model=model, data=data, state=state, control=control) -> np.ndarray:
            return rollout.rollout(model, data, state, control, control_spec=INPUTS)[0]

        wall, bare = _best(lambda scene=scene: simulate(scene), replay)
        simulated_total += simulated
        wall_total += wall
        # The replay is the check's own trajectory: the same state at the end.
        states = replay()
        qpos = states[0, -1, 1 : 1 + model.nq]
        print(
            f"{name} check: {simulated:.2f} s simulated in {wall:.3f} s: "
            f"{simulated / wall:.1f}x real time; bare loop ({control.shape[1]} steps, "
            f"mujoco.rollout) {bare:.3f} s, {simulated / bare:.1f}x; the check takes "
            f"{wall / bare:.2f}x the bare loop (final qpos within "
            f"{np.abs(qpos - final[0]).max():.1e} of the check's)"
        )
    names = scenario_names()
    print(
        f"repertoire ({len(names)} scenarios), one check each: {simulated_total:.1f} s simulated "
        f"in {wall_total:.2f} s: {simulated_total / wall_total:.1f}x real time"
    )
    start = time.perf_counter()
    with ProcessPoolExecutor(2) as pool:
        results = list(pool.map(_check, names))
    wall = time.perf_counter() - start
    total = 0
    for result in results:
        runs = dict(result.bisection_simulations)
        common = runs.pop("min_force_scale", 0)
        total += 1 + common + sum(runs.values())
        q = result.quality
        print(
            f"check_grasp {result.object}: {'held' if result.passed else result.failure}, "
            f"{1 + common + sum(runs.values())} simulations: full force 1, common scale "
            f"{common} (static estimate {result.static_force_scale}, found "
            f"{result.min_force_scale}), per actuator {sum(runs.values())} {runs}; "
            + (
                "no quality (failed before the lift)"
                if q is None
                else f"epsilon L1 {q.epsilon_l1:.3f}, Linf {q.epsilon_linf}, volume {q.volume:.3g}"
            )
        )
    print(
        f"the repertoire with its bisections on 2 workers: {wall:.1f} s wall, {total} "
        f"simulations, to {FORCE_SCALE_RESOLUTION} of the force limits"
    )


if __name__ == "__main__":
    main()
