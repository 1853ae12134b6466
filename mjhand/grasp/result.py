"""The outcome of a grasp check: :class:`GraspResult`, and its JSON (``as_dict``,
:func:`write_result`)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mjhand.grasp.quality import GraspQuality
from mjhand.io import atomic_path

FORCE_SCALE_RESOLUTION = 0.02
"""The torque bisections stop when the bracket on a force scale is no wider than this (a
fraction of the full force limit: 0.01 N m on a 0.5 N m limit). The reported minimum holds;
one resolution step below it may or may not."""


@dataclass(frozen=True)
class GraspResult:
    """The outcome of one grasp check. Lengths in [mm], angles [deg], forces [N]. Built whole
    (:func:`dataclasses.replace` adds to a run's result), never changed after."""

    object: str
    passed: bool
    max_slip_mm: float
    max_slip_deg: float
    final_slip_mm: float
    contacts: int
    """Hand-object contacts at the end of the hold (or at the failure, if it came before)."""
    normal_force_n: float
    """Sum of the hand-object normal forces, same moment."""
    per_chain_force_n: dict[str, float]
    """Normal force per chain (:data:`~mjhand.grasp.scenario.CHAINS`: each finger, the thumb,
    the palm), same moment."""
    warnings: dict[str, int]
    failure: str | None
    min_force_scale: float | None = None
    min_torque_nm: dict[str, float] | None = None
    force_scale: float | np.ndarray = 1.0
    """The run's scale on the force limits: one for all, or one per actuator (a torque
    bisection's run, :func:`~mjhand.grasp.margins.min_torques`)."""
    duration_s: float = 0.0
    """Simulated time until the end of the check or the failure."""
    thumb_contacts: list[dict] = field(default_factory=list)
    """Each thumb-object contact, same moment: ``link`` (the thumb body),
    ``thumb_contact_side`` (``palmar``, ``dorsal`` or ``lateral``,
    :func:`~mjhand.grasp.contacts.contact_side`) and ``normal_force_n``."""
    static_force_scale: float | None = None
    """The static lower estimate the common bisection started from
    (:func:`~mjhand.grasp.margins.static_force_scale`)."""
    bisection_simulations: dict[str, int] = field(default_factory=dict)
    """Simulations each torque bisection ran: ``min_force_scale``, then one per actuator."""
    held: bool = False
    """The lift, hold and shake passed (slip, support, warnings), whichever chains held it;
    ``passed`` also needs the scenario's ``[contacts]``."""
    per_chain_contacts: dict[str, int] = field(default_factory=dict)
    """Hand-object contacts per chain, at the moment of ``per_chain_force_n``."""
    quality: GraspQuality | None = None
    """Epsilon and volume of the hand's contacts (:func:`mjhand.grasp.quality.from_mujoco`, each
    contact's friction as MuJoCo uses it) at the held pose: the start of the lift, after the
    squeeze (and, with a fixture, after its release and the settle: the hand alone holds the
    object), the contacts of the last step; a table still under the object is left out.
    ``None`` when not computed (the bisections' runs)."""
    pinch: dict | None = None
    """For a ``[pinch]`` scenario, the pinch solved on this hand
    (:meth:`~mjhand.grasp.pinch.pads.Pinch.as_dict`)."""
    placement: dict | None = None
    """For a power grasp (``[power]``), where it was solved on this hand: ``object_pos_mm``
    (the object's centre in the hand frame) and, for a wrap, ``wrap_offset_radii`` and
    ``wrap_gap_radii`` (:data:`~mjhand.grasp.power.WRAP_PLACES`)."""
    design_goal: bool = False
    """The scenario is one the hand is designed for
    (:attr:`~mjhand.grasp.scenario.Scenario.design_goal`)."""
    peak_torque_nm: np.ndarray | None = None
    """Each actuator's largest torque over every step of the run [N m], actuator order. An
    actuator whose peak stays under its limit was never clamped: the same run with its limit
    lowered to the peak is the same run, step for step (the bisections use it)."""

    @property
    def thumb_force_share(self) -> float:
        """The thumb's part of the total hand-object normal force (0 when there is none)."""
        total = self.normal_force_n
        return self.per_chain_force_n.get("thumb", 0.0) / total if total > 0 else 0.0

    def as_dict(self) -> dict:
        return {
            "object": self.object,
            "passed": self.passed,
            "held": self.held,
            "max_slip_mm": round(self.max_slip_mm, 3),
            "max_slip_deg": round(self.max_slip_deg, 3),
            "final_slip_mm": round(self.final_slip_mm, 3),
            "contacts": self.contacts,
            "normal_force_n": round(self.normal_force_n, 3),
            "per_chain_force_n": {k: round(v, 3) for k, v in self.per_chain_force_n.items()},
            "per_chain_contacts": dict(self.per_chain_contacts),
            "quality": None if self.quality is None else self.quality.as_dict(),
            "pinch": self.pinch,
            "placement": self.placement,
            "design_goal": self.design_goal,
            "thumb_force_share": round(self.thumb_force_share, 3),
            "thumb_contacts": [
                {**c, "normal_force_n": round(c["normal_force_n"], 3)} for c in self.thumb_contacts
            ],
            "min_force_scale": self.min_force_scale,
            "min_torque_nm": self.min_torque_nm,
            "force_scale_resolution": FORCE_SCALE_RESOLUTION,
            "static_force_scale": self.static_force_scale,
            "bisection_simulations": dict(self.bisection_simulations),
            "warnings": dict(self.warnings),
            "failure": self.failure,
        }


def write_result(result: GraspResult, path: str | Path) -> Path:
    """Write ``result``'s JSON (:meth:`GraspResult.as_dict`, as ``mjhand grasp --json`` prints
    each) to ``path``, atomically: the whole file or, on a failure, the previous one."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(result.as_dict(), indent=2) + "\n", encoding="utf-8")
    return path
