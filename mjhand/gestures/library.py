"""The gesture library: the gesture and sequence types, and their files read and validated.

A gesture is a TOML file in ``gestures/`` (one gesture per file):

    name = "ok"
    description = "..."
    [fingers]              # each finger: "extended", "flexed", "contact" or an MCP angle [deg]
    index = "contact"
    middle = "extended"
    ring = "extended"
    little = "extended"
    [thumb]                # either the three thumb DoFs [deg] ...
    contact = "index_tip_target"   # ... or a site the thumb pulp must touch (contact IK)
    [checks]               # what defines the gesture, besides the joint angles
    far_from_palm = ["middle_tip", "ring_tip", "little_tip"]
    near_palm = []
    touch = [["thumb_pulp", "index_tip_target"]]

``far_from_palm``: the site is at least :data:`~mjhand.gestures.solver.FAR_FRACTION` of its
chain's reach from every palm geom; ``near_palm``: within
:data:`~mjhand.gestures.solver.NEAR_MM`; ``touch``: the two sites within ``tol``. A finger in
``contact`` state is moved by the contact IK together with the thumb (it must be the finger
the contact site is on). What reachable means is
:mod:`mjhand.gestures.solver`'s.

A sequence (``gestures/sequences/*.toml``) is a timeline of gestures with transition and
hold times, played through the actuators (:mod:`mjhand.gestures.playback`).

Files are read by :class:`GestureReader`, the project's one TOML reader
(:class:`mjhand.config.Reader`) with the gesture sections: every error is one line naming
the file, the field, its value and what is accepted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.errors import GestureError, MjhandError
from mjhand.gestures.meaning import THUMB_MEANINGS
from mjhand.names import FINGERS
from mjhand.units import deg_from_rad

FINGER_STATES = ("extended", "flexed", "contact")
THUMB_DOFS = ("cmc_abd", "cmc_flex", "mcp")
GESTURE_CAMERA = "front"
"""The camera a person facing the robot sees the hand from."""


@dataclass(frozen=True)
class Gesture:
    name: str
    description: str
    fingers: dict[str, str | float]
    """finger -> "extended" | "flexed" | "contact" | MCP angle [deg]."""
    thumb_deg: dict[str, float] | None
    """cmc_abd, cmc_flex, mcp [deg]; None when the thumb has a contact goal or is given by
    its meaning alone."""
    thumb_contact: str | None
    far_from_palm: tuple[str, ...] = ()
    near_palm: tuple[str, ...] = ()
    touch: tuple[tuple[str, str], ...] = ()
    thumb_meaning: str | None = None
    """What a person facing the hand reads in the thumb: ``out``, ``folded`` or ``up``
    (:mod:`mjhand.gestures.meaning`); a thumb given by its meaning alone is solved per hand."""
    thumb_site: str = "thumb_pulp"
    """The thumb site that makes the contact (``thumb_pulp`` or ``thumb_tip``)."""
    camera: str = GESTURE_CAMERA
    """The camera the gesture reads best from, for a person facing the robot."""
    source: str = "<memory>"
    label: str = ""
    """What the gesture means, as the gallery says it ("one (European): thumb")."""


def counting_order(names) -> list[str]:
    """``names`` in counting order: their numbers compared as numbers (``count_cn_2`` before
    ``count_cn_10``)."""

    def key(name: str):
        return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", name)]

    return sorted(names, key=key)


@dataclass(frozen=True)
class SequenceStep:
    gesture: str
    transition_s: float
    hold_s: float
    lifted: bool = False
    """A waypoint: the gesture with the thumb's CMC flexion at its upper limit (swung in
    front of the palm), the way into and out of the web space where the thumb lies
    extended."""


@dataclass(frozen=True)
class Sequence:
    name: str
    description: str
    steps: tuple[SequenceStep, ...]
    fps: int = 30
    source: str = "<memory>"

    @property
    def duration_s(self) -> float:
        return sum(s.transition_s + s.hold_s for s in self.steps)


# -- files -------------------------------------------------------------------------------


def gesture_dir() -> Path:
    """The built-in library: the repo's ``gestures/``, installed as ``mjhand/data/gestures``."""
    return shipped.folder("gestures")


def load_library(
    model: mujoco.MjModel, directory: Path | None = None
) -> tuple[dict[str, Gesture], dict[str, Sequence]]:
    """All gestures and sequences of ``directory`` (default: the built-in library)."""
    directory = gesture_dir() if directory is None else Path(directory)
    gestures: dict[str, Gesture] = {}
    for path in sorted(directory.glob("*.toml")):
        gesture = load_gesture(path, model)
        if gesture.name in gestures:
            raise GestureReader(str(path)).fail(
                "name",
                f" = {gesture.name!r}: already defined in "
                f"{gestures[gesture.name].source}; accepted: unique names",
            )
        gestures[gesture.name] = gesture
    sequences: dict[str, Sequence] = {}
    for path in sorted((directory / "sequences").glob("*.toml")):
        sequence = load_sequence(path, set(gestures))
        if sequence.name in sequences:
            raise GestureReader(str(path)).fail("name", f" = {sequence.name!r}: already defined")
        sequences[sequence.name] = sequence
    return gestures, sequences


def library_names(directory: Path | None = None) -> tuple[list[str], list[str]]:
    """The names of the gestures and of the sequences in ``directory`` (default: the
    built-in library), read without a model, so that a command refuses an unknown name
    before any work. A file that does not read is left out (:func:`load_library` says why)."""
    directory = gesture_dir() if directory is None else Path(directory)

    def names(paths) -> list[str]:
        found = []
        for path in paths:
            reader = GestureReader(str(path))
            try:
                name = reader.loads(read_text(path, "gesture", GestureError)).get("name")
            except MjhandError:
                continue
            if isinstance(name, str):
                found.append(name)
        return found

    return names(sorted(directory.glob("*.toml"))), names(
        sorted((directory / "sequences").glob("*.toml"))
    )


def map_library(
    model: mujoco.MjModel, directory: Path | None = None
) -> tuple[dict[str, Gesture], dict[str, str]]:
    """The gestures of ``directory`` that map onto ``model`` (a described hand: their joints
    and sites exist, their angles lie in its ranges; cameras are not needed for the pose
    checks), and, by file name, why each other one does not (its one-line error)."""
    directory = gesture_dir() if directory is None else Path(directory)
    gestures: dict[str, Gesture] = {}
    unmapped: dict[str, str] = {}
    for path in sorted(directory.glob("*.toml")):
        try:
            gesture = load_gesture(path, model, cameras=False)
        except GestureError as exc:
            unmapped[path.stem] = str(exc)
            continue
        gestures[gesture.name] = gesture
    return gestures, unmapped


def load_gesture(path: Path, model: mujoco.MjModel, cameras: bool = True) -> Gesture:
    """Read and validate one gesture file against ``model``'s joints and sites (and its
    cameras, unless ``cameras`` is False: a described hand checked for poses only)."""
    reader = GestureReader(str(path), model, cameras)
    return reader.gesture(reader.loads(read_text(path, reader.what, reader.error)))


def load_sequence(path: Path, gestures: set[str]) -> Sequence:
    """Read a sequence file; every step must name a known gesture."""
    reader = GestureReader(str(path))
    return reader.sequence(reader.loads(read_text(path, reader.what, reader.error)), gestures)


def _finger_of(site: str) -> str | None:
    finger = site.split("_", 1)[0]
    return finger if finger in FINGERS else None


def _chain_of(site: str) -> str:
    return site.split("_", 1)[0]


class GestureReader(Reader):
    """Validates the parsed TOML tree of a gesture or sequence file, naming each field by its
    path; a gesture's joints, sites and cameras are checked against ``model``."""

    what = "gesture"
    error = GestureError

    def __init__(self, source: str, model: mujoco.MjModel | None = None, cameras: bool = True):
        super().__init__(source)
        self.model = model
        self.cameras = cameras

    @property
    def hand(self) -> mujoco.MjModel:
        """The model a gesture is checked against (only a sequence's reader has none)."""
        assert self.model is not None, "a gesture is read against a model (load_gesture)"
        return self.model

    def array(self, value: Any, path: str) -> list:
        if not isinstance(value, list):
            raise self.fail(path, f" = {value!r}: expected a list")
        return value

    def angle(self, value: Any, path: str, joint: str) -> float:
        """An angle [deg] inside the range of ``model``'s ``joint``."""
        value = self.number(value, path, unit="deg")
        lo, hi = deg_from_rad(self.hand.joint(joint).range)
        if not lo - 1e-9 <= value <= hi + 1e-9:
            raise self.fail(
                path, f" = {value!r}: outside the joint range; accepted: {lo:g}..{hi:g} deg"
            )
        return value

    def site(self, value: Any, path: str) -> str:
        """The name of one of ``model``'s sites."""
        model = self.hand
        site = mujoco.mjtObj.mjOBJ_SITE
        if not isinstance(value, str) or mujoco.mj_name2id(model, site, value) < 0:
            names = [model.site(i).name for i in range(model.nsite)]
            raise self.fail(path, f" = {value!r}: no such site; accepted: {', '.join(names)}")
        return value

    def sites(self, checks: dict, key: str) -> tuple[str, ...]:
        """The list of site names ``checks[key]`` (default empty)."""
        path = join("checks", key)
        names = self.array(checks.get(key, []), path)
        return tuple(self.site(s, f"{path}[{i}]") for i, s in enumerate(names))

    # The files' sections ---------------------------------------------------------------

    def gesture(self, data: dict) -> Gesture:
        model = self.hand
        self.table(
            data, "", ("name", "description", "fingers", "thumb", "checks"), ("camera", "label")
        )
        camera = data.get("camera", GESTURE_CAMERA)
        if not isinstance(camera, str) or (
            self.cameras and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0
        ):
            names = [model.camera(i).name for i in range(model.ncam)]
            raise self.fail("camera", f" = {camera!r}: accepted: {', '.join(names)}")
        name = self.string(data["name"], "name")
        if not name.replace("_", "").isalnum():
            raise self.fail("name", f" = {name!r}: accepted: letters, digits and _")
        fingers = self.fingers(data["fingers"])
        thumb_deg, contact, thumb_site, meaning = self.thumb(data["thumb"], fingers)
        checks = self.table(data["checks"], "checks", (), ("far_from_palm", "near_palm", "touch"))
        label = self.string(data.get("label", name), "label")
        return Gesture(
            name=name,
            description=str(data["description"]),
            label=label,
            fingers=fingers,
            thumb_deg=thumb_deg,
            thumb_contact=contact,
            thumb_meaning=meaning,
            far_from_palm=self.sites(checks, "far_from_palm"),
            near_palm=self.sites(checks, "near_palm"),
            touch=self.touch(checks.get("touch", [])),
            thumb_site=thumb_site,
            camera=camera,
            source=self.source,
        )

    def fingers(self, value: Any) -> dict[str, str | float]:
        table = self.table(value, "fingers", FINGERS)
        fingers: dict[str, str | float] = {}
        for finger in FINGERS:
            state = table[finger]
            where = f"fingers.{finger}"
            if isinstance(state, str):
                if state not in FINGER_STATES:
                    raise self.fail(
                        where,
                        f" = {state!r}: accepted: {', '.join(FINGER_STATES)} or an angle in "
                        "degrees",
                    )
                fingers[finger] = state
            else:
                fingers[finger] = self.angle(state, where, f"{finger}_mcp")
        return fingers

    def thumb(
        self, thumb: Any, fingers: dict[str, str | float]
    ) -> tuple[dict[str, float] | None, str | None, str, str | None]:
        """The thumb's angles [deg] (or None: solved from its meaning), or its contact site
        and the thumb site making it; and its meaning."""
        if not isinstance(thumb, dict):
            raise self.fail("thumb", f" = {thumb!r}: expected a table")
        meaning = thumb.get("meaning")
        if meaning is not None and meaning not in THUMB_MEANINGS:
            raise self.fail(
                "thumb.meaning", f" = {meaning!r}: accepted: {', '.join(THUMB_MEANINGS)}"
            )
        if "contact" not in thumb:
            stray = [f for f, s in fingers.items() if s == "contact"]
            if stray:
                raise self.fail(
                    f"fingers.{stray[0]}", " = 'contact': accepted only with a thumb.contact"
                )
            if meaning is not None and set(thumb) == {"meaning"}:
                return None, None, "thumb_pulp", meaning
            self.table(thumb, "thumb", THUMB_DOFS, ("meaning",))
            thumb_deg = {
                dof: self.angle(thumb[dof], f"thumb.{dof}", f"thumb_{dof}") for dof in THUMB_DOFS
            }
            return thumb_deg, None, "thumb_pulp", meaning
        self.table(thumb, "thumb", ("contact",), ("using", "meaning"))
        contact = self.site(thumb["contact"], "thumb.contact")
        thumb_site = thumb.get("using", "thumb_pulp")
        if thumb_site not in ("thumb_pulp", "thumb_tip"):
            raise self.fail("thumb.using", f" = {thumb_site!r}: accepted: thumb_pulp, thumb_tip")
        contact_finger = _finger_of(contact)
        contact_fingers = [f for f, s in fingers.items() if s == "contact"]
        if contact_finger is None and not contact.startswith("palm"):
            raise self.fail(
                "thumb.contact",
                f" = {contact!r}: the thumb pulp cannot touch its own chain; accepted: a site "
                "on a finger or on the palm",
            )
        if contact_fingers and contact_fingers != [contact_finger]:
            raise self.fail(
                f"fingers.{contact_fingers[0]}",
                f" = 'contact': only the finger of thumb.contact ({contact_finger}) can move "
                "with the thumb",
            )
        return None, contact, thumb_site, meaning

    def touch(self, value: Any) -> tuple[tuple[str, str], ...]:
        touch = []
        for i, pair in enumerate(self.array(value, "checks.touch")):
            where = f"checks.touch[{i}]"
            if not (isinstance(pair, list) and len(pair) == 2):
                raise self.fail(where, f" = {pair!r}: expected a pair of site names")
            a, b = (self.site(s, where) for s in pair)
            chains = {_chain_of(a), _chain_of(b)}
            if len(chains) == 1:
                raise self.fail(
                    where,
                    f" = {pair!r}: both sites are on the {chains.pop()}, which cannot touch "
                    "itself; accepted: sites on two different chains",
                )
            touch.append((a, b))
        return tuple(touch)

    def sequence(self, data: dict, gestures: set[str]) -> Sequence:
        self.table(data, "", ("name", "description", "steps"), ("fps",))
        fps = data.get("fps", 30)
        if isinstance(fps, bool) or not isinstance(fps, int) or not 1 <= fps <= 120:
            raise self.fail("fps", f" = {fps!r}: accepted: an integer 1..120")
        steps = []
        for i, step in enumerate(self.array(data["steps"], "steps")):
            where = f"steps[{i}]"
            self.table(step, where, ("gesture", "transition_s", "hold_s"), ("thumb",))
            gesture = self.string(step["gesture"], f"{where}.gesture")
            if gesture not in gestures:
                raise self.fail(
                    f"{where}.gesture",
                    f" = {gesture!r}: no such gesture; accepted: {', '.join(sorted(gestures))}",
                )
            times = [
                self.number(step[key], f"{where}.{key}", 0.0, 60.0, lo_open=True, unit="s")
                for key in ("transition_s", "hold_s")
            ]
            thumb = step.get("thumb")
            if thumb not in (None, "lifted"):
                raise self.fail(f"{where}.thumb", f" = {thumb!r}: accepted: 'lifted'")
            transition_s, hold_s = times
            steps.append(SequenceStep(gesture, transition_s, hold_s, lifted=thumb == "lifted"))
        if not steps:
            raise self.fail("steps", ": empty; accepted: at least one step")
        return Sequence(str(data["name"]), str(data["description"]), tuple(steps), fps, self.source)
