"""The torque margin's bisections: the peak-force shortcut, and per-actuator minima that hold."""

import json

import numpy as np
import pytest

from mjhand.grasp.check import check_grasp
from mjhand.grasp.protocol import simulate
from mjhand.grasp.scenario import load_scenario
from mjhand.grasp.scene import build_scene
from mjhand.names import ACTUATOR_NAMES


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


def test_min_torques_of_the_tennis_ball(hand, spec):
    """The torque bisection on one new scenario (the others share its code): the per-actuator
    minima lie below the limits and hold all together. Mutation checked: the bisection
    returning the bracket's lower end (``lo``) reports a set that slips."""
    r = check_grasp(hand, "tennis_ball")
    assert r.passed and 0 < r.min_force_scale < 1
    scene = build_scene(hand, load_scenario("tennis_ball"))
    scales = np.array([r.min_torque_nm[a] for a in ACTUATOR_NAMES]) / scene.force_limits
    assert all(0 < t < spec.actuators.force_limit_nm[a] for a, t in r.min_torque_nm.items())
    assert simulate(scene, scales).passed


def test_a_limit_lowered_to_the_peak_force_changes_no_step(can_scene):
    """The bisections' shortcut: an actuator that never reached its limit in a run (its
    ``peak_torque_nm`` below it) runs the same, step for step, with the limit lowered to that
    peak; 10 % under the peak, the run changes. Mutation checked: the peak taken at the 50 Hz
    checks instead of every step (``np.maximum`` moved out of the stepping loop) leaves
    steps whose force exceeded the recorded peak, and the lowered run's forces differ."""
    full = simulate(can_scene)
    scales = full.peak_torque_nm / can_scene.force_limits
    (unsaturated,) = np.nonzero(scales < 0.9)[0][:1]
    trial = np.ones(len(scales))
    trial[unsaturated] = scales[unsaturated]
    same = simulate(can_scene, trial)
    assert json.dumps(same.as_dict()) == json.dumps(full.as_dict())
    assert np.array_equal(same.peak_torque_nm, full.peak_torque_nm)
    trial[unsaturated] = 0.9 * scales[unsaturated]
    lower = simulate(can_scene, trial)
    assert lower.max_slip_mm != full.max_slip_mm
