"""``mjhand build``: a model folder (hand.xml, scene.xml, README.md model card, hand.png,
and hand.toml, its hand description: :mod:`mjhand.hand`).

The folder is Menagerie-shaped: the robot alone in ``hand.xml``, a ``scene.xml`` including
it, a README whose first line names the model, an image, and the ``spec.toml`` it came from.
Files are staged in a temporary folder and renamed into place only when all are written.
"""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import mujoco
import numpy as np

from mjhand import __version__
from mjhand import data as shipped
from mjhand.hand import DESCRIPTION_FILE, description_text
from mjhand.io import output_errors
from mjhand.model import HAND_FILE, SCENE_FILE, HandModel, build_model, scene_xml
from mjhand.model.kinematics import site_positions
from mjhand.names import THUMB_JOINTS
from mjhand.spec import HandSpec, spec_text
from mjhand.templating import markdown_template
from mjhand.units import deg_from_rad, g_from_kg, mm_from_m

IMAGE_FILE = "hand.png"
CARD_FILE = "README.md"
SPEC_FILE = "spec.toml"
IMAGE_CAMERA = "perspective"
IMAGE_SIZE = (800, 600)


@dataclass(frozen=True)
class ModelSummary:
    """The figures a designer checks first. Lengths in [mm], mass in [kg]."""

    name: str
    dofs: int
    joints: int
    actuators: int
    mass_kg: float
    length_mm: float
    breadth_mm: float

    def as_dict(self) -> dict:
        return {
            "dofs": self.dofs,
            "joints": self.joints,
            "actuators": self.actuators,
            "mass_kg": round(self.mass_kg, 4),
            "length_mm": round(self.length_mm, 2),
            "breadth_mm": round(self.breadth_mm, 2),
        }


def summarize(hand: HandModel, model: mujoco.MjModel | None = None) -> ModelSummary:
    """Count DoFs, measure mass, length (wrist to extended middle tip) and breadth."""
    model = hand.compile(scene=False) if model is None else model
    geometry = hand.geometry
    tips = site_positions(geometry, np.zeros(len(geometry.joint_names)))
    lo = min(p.lo[1] for p in geometry.palm)
    hi = max(p.hi[1] for p in geometry.palm)
    return ModelSummary(
        name=geometry.spec.name,
        # Each equality removes one DoF from the 16 hinges: the 7 actuators drive the rest.
        dofs=model.njnt - model.neq,
        joints=model.njnt,
        actuators=model.nu,
        mass_kg=float(model.body_mass[1:].sum()),
        length_mm=float(mm_from_m(tips["middle_tip"][0])),
        breadth_mm=float(mm_from_m(hi - lo)),
    )


def build_model_dir(
    spec: HandSpec, out: str | Path, hand: HandModel | None = None
) -> tuple[Path, ModelSummary]:
    """Write the model folder of ``spec`` into ``out``; return the folder and its summary.

    ``hand``: ``build_model(spec)`` if the caller already has it.
    """
    from mjhand.gestures import GestureSolver, gesture_keyframes, load_library
    from mjhand.render import Renderer, write_png

    out = Path(out)
    hand = build_model(spec) if hand is None else hand
    robot = hand.compile(scene=False)
    keyframes = gesture_keyframes(GestureSolver(robot, dynamic=False), load_library(robot)[0])
    hand = replace(hand, scene_xml=scene_xml(spec.name, keyframes=keyframes))
    model = hand.compile(scene=True)
    summary = summarize(hand)
    with output_errors(out):
        out.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}."))
        try:
            (staging / HAND_FILE).write_text(hand.hand_xml, encoding="utf-8")
            (staging / SCENE_FILE).write_text(hand.scene_xml, encoding="utf-8")
            (staging / SPEC_FILE).write_text(spec_text(spec), encoding="utf-8")
            (staging / DESCRIPTION_FILE).write_text(
                description_text(spec.name, SCENE_FILE), encoding="utf-8"
            )
            (staging / CARD_FILE).write_text(model_card(hand, model, summary), encoding="utf-8")
            data = mujoco.MjData(model)
            mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
            mujoco.mj_forward(model, data)
            with Renderer(model, *IMAGE_SIZE) as renderer:
                write_png(renderer.render(data, IMAGE_CAMERA), staging / IMAGE_FILE)
            out.mkdir(parents=True, exist_ok=True)
            for name in (HAND_FILE, SCENE_FILE, SPEC_FILE, DESCRIPTION_FILE, CARD_FILE, IMAGE_FILE):
                (staging / name).replace(out / name)
        finally:
            shutil.rmtree(staging, ignore_errors=True)
    return out, summary


def model_card(hand: HandModel, model: mujoco.MjModel, summary: ModelSummary) -> str:
    """The model folder's README: what the model is, its joints, actuators, mass, sizes
    (template ``model_card.md``, :mod:`mjhand.templating`)."""
    geometry = hand.geometry
    spec = geometry.spec
    notes = None  # a shipped spec's design notes: why its numbers are what they are
    if spec.builtin is not None and spec.builtin in shipped.names("notes"):
        notes = shipped.read("notes", spec.builtin).strip()
    return markdown_template("model_card.md").render(
        version=__version__,
        notes=notes,
        spec=spec,
        summary=summary,
        spec_file=SPEC_FILE,
        image_file=IMAGE_FILE,
        flexed_tops=[(n, mm_from_m(z)) for n, z in geometry.flexed_tops.items()],
        palm_face=mm_from_m(geometry.palm_face),
        joints=_joint_rows(geometry),
        thumb=_thumb_rows(spec, geometry, model),
        actuators=[(a, *deg_from_rad(np.array(a.range))) for a in geometry.actuators],
        palm=[
            (piece, None if piece.is_box else len(piece.outline), mm_from_m(piece.bottom))
            for piece in geometry.palm
        ],
        mass_g=g_from_kg(summary.mass_kg),
        bodies=[(model.body(b).name, g_from_kg(model.body_mass[b])) for b in range(1, model.nbody)],
        lumped=[(m.name, g_from_kg(m.mass)) for m in geometry.lumped_masses],
        sites=[*geometry.site_names, *(s.name for s in geometry.palm_sites)],
        cameras=[model.camera(i).name for i in range(model.ncam)],
        keyframes=[model.key(i).name for i in range(model.nkey) if model.key(i).name != "home"],
    )


def _joint_rows(geometry) -> list[tuple]:
    """(joint, range [deg] from, to, what drives it: an actuator's name or a coupling)."""
    drivers: dict = {a.joint: a.name for a in geometry.actuators}
    for coupling in geometry.couplings:
        drivers[coupling.follower] = coupling
    return [
        (joint, *deg_from_rad(np.array(joint.range)), drivers[joint.name])
        for joint in geometry.joints
    ]


def _thumb_rows(spec: HandSpec, geometry, model: mujoco.MjModel) -> list[tuple]:
    """(joint name, axis, what it does, home [deg]) of each thumb joint."""
    home = {
        joint.name: float(deg_from_rad(q))
        for joint, q in zip(geometry.joints, model.key("home").qpos, strict=True)
    }
    return [
        (f"thumb_{name}", axis, THUMB_ROLES[name], home[f"thumb_{name}"])
        for name, axis in zip(THUMB_JOINTS, spec.thumb.axis, strict=True)
    ]


THUMB_ROLES = {
    "cmc_abd": "swings the thumb's working plane from the radial side toward the little finger",
    "cmc_flex": "palmar abduction: lifts the metacarpal out of the palm plane, in front of it",
    "mcp": "counter-flexion toward the fingers' palmar surfaces (opposition)",
    "ip": "follows the MCP through the tendon",
}
"""What each thumb joint does, in a hand designer's words (model card, README)."""

COUPLING_TOL_RAD = 0.02
"""Largest follower - ratio * leader error a coupling may show while driven [rad]."""


@dataclass(frozen=True)
class StepCheck:
    """The Menagerie step test: seconds of pseudo-random controls from ``home``."""

    seconds: float
    warnings: int
    finite: bool
    coupling_error_rad: float

    @property
    def passed(self) -> bool:
        return self.warnings == 0 and self.finite and self.coupling_error_rad <= COUPLING_TOL_RAD

    def as_dict(self) -> dict:
        return {
            "passed": self.passed,
            "seconds": self.seconds,
            "warnings": self.warnings,
            "finite": self.finite,
            "coupling_error_rad": round(self.coupling_error_rad, 6),
        }


def step_check(hand: HandModel, model: mujoco.MjModel, seconds: float = 2.0) -> StepCheck:
    """Drive every actuator with Halton-sequence targets (a new one each 50 ms) from
    ``home``; count MuJoCo warnings, and the worst coupling error on the way."""
    from scipy.stats import qmc

    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    lo, hi = model.actuator_ctrlrange.T
    per_target = round(0.05 / model.opt.timestep)
    steps = round(seconds / model.opt.timestep)
    targets = qmc.Halton(d=model.nu, scramble=False).random(steps // per_target + 1)
    couplings = [
        (data.joint(c.follower), data.joint(c.leader), c.ratio) for c in hand.geometry.couplings
    ]
    worst = 0.0
    for step in range(steps):
        data.ctrl[:] = lo + targets[step // per_target] * (hi - lo)
        mujoco.mj_step(model, data)
        worst = max(worst, *(abs(f.qpos[0] - r * lead.qpos[0]) for f, lead, r in couplings))
    return StepCheck(
        seconds=seconds,
        warnings=int(sum(w.number for w in data.warning)),
        finite=bool(np.all(np.isfinite(data.qpos))),
        coupling_error_rad=float(worst),
    )
