"""The placed hand checked again where the rest of mjhand will use it: it builds with
:func:`mjhand.model.build_model`, its kept angles are clear on that model, and a hand that does
not build is one line saying why (:func:`verify_task`)."""

from __future__ import annotations

from mjhand.errors import HomePoseError, PlacementError
from mjhand.model import build_model
from mjhand.model.home import HOME_CLEARANCE_MM
from mjhand.placement.inclination import (
    InclinationScan,
    neighbour_distance_mm,
)
from mjhand.spec import HandSpec


def verify_task(
    spec: HandSpec, scans: dict[str, InclinationScan], flexion_step: float, clearance: float
) -> None:
    """The placed spec builds with build_model, and its kept angles are clear there too."""
    try:
        model = build_model(spec).compile(scene=True)
    except HomePoseError as exc:  # the home keyframe search found no contact-free pose
        raise PlacementError(f"place: {_build_failure(spec, exc)}") from None
    for scan in scans.values():
        distance = neighbour_distance_mm(
            model, spec, scan.finger, scan.neighbour, flexion_step_deg=flexion_step
        )
        if distance < clearance:
            raise RuntimeError(
                f"placement check: {scan.finger} is {distance:.4f} mm from {scan.neighbour} "
                f"in the built model at {scan.inclination_deg} deg"
            )


def _build_failure(spec: HandSpec, exc: HomePoseError) -> str:
    """Why build_model found no home pose: two fingers too close at rest, or the thumb."""
    if exc.fingers is not None:
        a, b, mm = exc.fingers
        return (
            f"the placed hand {spec.name} does not build: {a} and {b} are {mm:.3f} mm apart "
            f"with the fingers extended, mjhand.model needs {HOME_CLEARANCE_MM:g} mm for its "
            "home pose; accepted: a narrower hand (or override the widths)"
        )
    return (
        f"the placed hand {spec.name} does not build: its thumb finds no home pose "
        f"{HOME_CLEARANCE_MM:g} mm clear of the fingers; accepted: a base spec (or thumb "
        "'scaled') whose thumb clears them"
    )
