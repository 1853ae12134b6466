"""Grasp checks with contact physics: will the hand hold a full soda can and a smartphone?

A grasp is a scenario (:mod:`~mjhand.grasp.scenario`, shipped TOML) holding an object
(:mod:`~mjhand.grasp.objects`). A pinch or a tripod is solved on each hand
(:mod:`~mjhand.grasp.pinch`: :mod:`~mjhand.grasp.pinch.precision`,
:mod:`~mjhand.grasp.pinch.tripod`). :mod:`~mjhand.grasp.scene` composes the hand, the
object, its support and the mocap wrist. :mod:`~mjhand.grasp.protocol` runs the approach,
close, lift, hold and shake, and gives the verdict
(:class:`~mjhand.grasp.result.GraspResult`). :mod:`~mjhand.grasp.margins` bisects the force
limits for the torque margin. :mod:`~mjhand.grasp.check` is the entry point, and
:mod:`~mjhand.grasp.renders` writes the images and videos. :mod:`~mjhand.grasp.quality`
gives the grasp's epsilon and volume. :mod:`~mjhand.grasp.errors` holds the package's
exceptions.
"""

from mjhand.grasp.check import check_grasp, run_grasps
from mjhand.grasp.contacts import contact_side
from mjhand.grasp.errors import GraspError, PinchError
from mjhand.grasp.margins import min_torques, static_force_scale
from mjhand.grasp.pinch.pads import Pinch
from mjhand.grasp.pinch.precision import solve_pinch
from mjhand.grasp.pinch.tripod import solve_tripod
from mjhand.grasp.protocol import simulate
from mjhand.grasp.renders import held_image, write_grasp_renders
from mjhand.grasp.result import FORCE_SCALE_RESOLUTION, GraspResult, write_result
from mjhand.grasp.scenario import (
    CHAINS,
    Scenario,
    load_scenario,
    parse_scenario,
    scenario_names,
)
from mjhand.grasp.scene import Scene, build_scene

__all__ = [
    "CHAINS",
    "FORCE_SCALE_RESOLUTION",
    "GraspError",
    "GraspResult",
    "Pinch",
    "PinchError",
    "Scenario",
    "Scene",
    "build_scene",
    "check_grasp",
    "contact_side",
    "held_image",
    "load_scenario",
    "min_torques",
    "parse_scenario",
    "run_grasps",
    "scenario_names",
    "simulate",
    "solve_pinch",
    "solve_tripod",
    "static_force_scale",
    "write_grasp_renders",
    "write_result",
]
