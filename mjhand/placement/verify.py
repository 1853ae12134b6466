"""The placed hand checked again where the rest of mjhand will use it: it builds with
:func:`mjhand.model.build_model`, its kept angles are clear on that model, and a hand that does
not build is one line saying why (:func:`verify_task`)."""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.errors import ModelError
from mjhand.model import build_model
from mjhand.model.contacts import collision_pairs, pair_distances
from mjhand.names import THUMB_LINKS
from mjhand.placement.checks import PlacementError
from mjhand.placement.inclination import (
    DISTMAX,
    InclinationScan,
    neighbour_distance_mm,
    search_model,
)
from mjhand.spec import HandSpec
from mjhand.units import mm_from_m


def verify_task(
    spec: HandSpec, scans: dict[str, InclinationScan], flexion_step: float, clearance: float
) -> None:
    """The placed spec builds with build_model, and its kept angles are clear there too."""
    try:
        model = build_model(spec).compile(scene=True)
    except ModelError:  # the home keyframe search found no contact-free pose
        raise PlacementError(f"place: {_build_failure(spec)}") from None
    for scan in scans.values():
        distance = neighbour_distance_mm(
            model, spec, scan.finger, scan.neighbour, flexion_step_deg=flexion_step
        )
        if distance < clearance:
            raise RuntimeError(
                f"placement check: {scan.finger} is {distance:.4f} mm from {scan.neighbour} "
                f"in the built model at {scan.inclination_deg} deg"
            )


_HOME_MARGIN_MM = 1.0
"""The clearance :func:`mjhand.model.build_model` asks of its home pose [mm]."""


def _build_failure(spec: HandSpec) -> str:
    """Why build_model found no home pose: the closest pair without the thumb, extended."""
    model = search_model(spec)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    thumb = {model.body(f"thumb_{link}").id for link in THUMB_LINKS}
    pairs = [
        p
        for p in collision_pairs(model)
        if model.geom_bodyid[p.geom1] not in thumb and model.geom_bodyid[p.geom2] not in thumb
    ]
    distances = pair_distances(model, data, pairs, DISTMAX)
    j = int(np.argmin(distances))
    closest = float(mm_from_m(distances[j]))
    if closest < _HOME_MARGIN_MM:
        names = f"{model.geom(pairs[j].geom1).name} and {model.geom(pairs[j].geom2).name}"
        return (
            f"the placed hand {spec.name} does not build: {names} are {closest:.3f} mm apart "
            f"with the fingers extended, mjhand.model needs {_HOME_MARGIN_MM:g} mm for its "
            "home pose; accepted: a narrower hand (or override the widths)"
        )
    return (
        f"the placed hand {spec.name} does not build: its thumb finds no home pose "
        f"{_HOME_MARGIN_MM:g} mm clear of the fingers; accepted: a base spec (or thumb "
        "'scaled') whose thumb clears them"
    )
