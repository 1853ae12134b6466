"""Grasp scenarios: the :class:`Scenario` type and its TOML format, validated field by field.

The paper (design-method section 6) only inspected its grasps in CAD. Here each grasp is a
scenario (``mjhand/data/grasps/<name>.toml``) with an object
(``mjhand/data/objects/<object>.xml``, :mod:`mjhand.grasp.objects`), both data.
:func:`load_scenario` reads a shipped one by name, or a scenario file of the same format
(its name is the file's stem); :class:`ScenarioReader`, the project's TOML reader
(:class:`mjhand.config.Reader`) for this format, validates it. Every error is one
:class:`~mjhand.grasp.errors.GraspError` line naming the field, its value and what is accepted.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.grasp.errors import GraspError
from mjhand.grasp.objects import object_names, object_xml
from mjhand.grasp.pinch.pads import PADS, TRIPOD
from mjhand.names import ACTUATOR_NAMES
from mjhand.units import m_from_mm, mm_from_m, rad_from_deg

CHAINS = ("index", "middle", "ring", "little", "thumb", "palm")
"""Per-chain force report: the hand's bodies grouped by the chain they belong to."""


PLACES = ("hook",)
"""The objects placed on each hand by a rule of their own (``[object_pose] place``):
``hook``, a mug carried by its handle (:mod:`mjhand.grasp.hook`)."""
GRASPS = ("wrap", "flat")
"""The power grasps solved on each hand (``[power] grasp``, :mod:`mjhand.grasp.power`): a
cylinder wrapped by the fingers against the palm, the thumb opposite; a flat object held
against the straight fingers by the thumb's pad."""


@dataclass(frozen=True)
class Scenario:
    """One grasp, as read from ``mjhand/data/grasps/<name>.toml`` (SI units here).

    Attributes:
        name: scenario name (the file stem).
        description: one line.
        object: object file stem in ``mjhand/data/objects``.
        support: ``table`` (a pedestal under the object) or ``fixture`` (a weld to the
            world, released once the hand has closed).
        R_world_hand: hand frame orientation at the grasp (3x3).
        p_hand_object: object origin in the hand frame at the grasp [m].
        R_hand_object: object orientation in the hand frame (3x3); for a tripod
            (``[pinch]`` of three pads), ``None`` until :func:`~mjhand.grasp.scene.resolve_pinch`.
        start_offset: hand start position relative to its grasp pose, hand frame [m].
        approach_time: [s]
        preshape: actuator targets during the approach, by actuator name [rad].
        close: actuator targets of the grasp [rad].
        close_time: duration of the ramp from preshape to close [s].
        squeeze_time: time the close command is held before the lift [s].
        view: direction from the object toward the ``closeup`` camera, hand frame (unit);
            ``None``: from the palmar side, behind the fingertips, a little above.
        required: chains (:data:`CHAINS`) that must touch the object, ``[contacts]``.
        forbidden: chains that must not touch it (a precision grasp held by the palm fails).
        design_goal: the hand is designed to make this grasp (``design_goal = true``): the
            grasps check of ``mjhand design`` needs it to pass; the others are the
            repertoire, reported whatever their outcome.
        power: a power grasp solved on each hand (``[power] grasp``, one of
            :data:`GRASPS`); until :func:`~mjhand.grasp.power.resolve_power`,
            ``p_hand_object`` is ``None`` and ``preshape`` and ``close`` are empty.
        pinch: a pad-to-pad pinch solved on each hand (``[pinch]``); until
            :func:`~mjhand.grasp.scene.resolve_pinch`, ``p_hand_object`` is ``None`` and
            ``preshape`` and ``close`` hold only the actuators that do not move the pads.
    """

    name: str
    description: str
    object: str
    support: str
    R_world_hand: np.ndarray
    p_hand_object: np.ndarray
    R_hand_object: np.ndarray
    start_offset: np.ndarray
    approach_time: float
    preshape: dict[str, float]
    close: dict[str, float]
    close_time: float
    squeeze_time: float
    view: np.ndarray | None = None
    required: tuple[str, ...] = ()
    forbidden: tuple[str, ...] = ()
    pinch: PinchPlan | None = None
    design_goal: bool = False
    power: str | None = None
    place: str | None = None
    """``"hook"``: the object's centre is placed on each hand
    (:func:`~mjhand.grasp.hook.resolve_hook`), ``p_hand_object`` ``None`` until then."""
    wrap_place: tuple[float, float] | None = None
    """Where a wrap's object sits, in its radii: beyond the MCPs' mean and below the palm
    (None: the first of :data:`~mjhand.grasp.power.WRAP_PLACES`)."""


@dataclass(frozen=True)
class PinchPlan:
    """A scenario's ``[pinch]``: the object between two pads (a sphere), or a pen on the
    three of a tripod (:data:`mjhand.grasp.pinch.pads.TRIPOD`), solved per hand
    (:func:`mjhand.grasp.pinch.precision.solve_pinch`). Offsets [rad] from the solved pinch,
    per actuator that moves a pad: the preshape opens the pinch, the close presses past it."""

    pads: tuple[str, ...]
    gap: float
    """The object's width between the pads [m]: a ball's diameter, a pen's."""
    preshape: dict[str, float]
    close: dict[str, float]
    length: float = 0.0
    """A tripod's pen length [m], its collision cylinder's (the object file's)."""


def scenario_names() -> list[str]:
    """Names of the grasp scenarios shipped in ``mjhand/data/grasps``."""
    return shipped.names("grasps")


def is_scenario_file(name_or_path: str | Path) -> bool:
    """Whether :func:`load_scenario` reads ``name_or_path`` as a file: a :class:`~pathlib.Path`,
    or a string ending in ``.toml`` or holding a folder separator (no shipped name does)."""
    if isinstance(name_or_path, Path):
        return True
    text = str(name_or_path)
    return text.endswith(".toml") or os.sep in text or "/" in text


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Read and validate a scenario: a shipped one by name (:func:`scenario_names`), or a
    scenario file (:func:`is_scenario_file`), named by its stem."""
    if is_scenario_file(name_or_path):
        path = Path(name_or_path)
        reader = ScenarioReader(str(path), name=path.stem)
        return reader.scenario(reader.loads(read_text(path, reader.what, GraspError)))
    name = str(name_or_path)
    names = scenario_names()
    if name not in names:
        raise GraspError(
            f"grasp scenario {name!r} does not exist; available: {', '.join(names)}; "
            "or a scenario file (.toml)"
        )
    reader = ScenarioReader(name)
    return reader.scenario(reader.loads(shipped.read("grasps", name)))


def parse_scenario(data: dict, name: str) -> Scenario:
    """Validate the parsed TOML ``data`` of scenario ``name``."""
    return ScenarioReader(name).scenario(data)


class ScenarioReader(Reader):
    """The reader of a grasp scenario's TOML. ``source`` names it in messages (the shipped
    scenario's name, or the file's path); ``name`` is the scenario's (default: ``source``),
    which its ``name`` field must repeat."""

    what = "grasp"
    error = GraspError

    def __init__(self, source: str, name: str | None = None):
        super().__init__(source)
        self.name = source if name is None else name

    def scenario(self, data: dict) -> Scenario:
        """The scenario of the parsed TOML ``data``."""
        power = self.power(data["power"]) if "power" in data else None
        self.fields(data, power)
        view = None
        if "view" in data:
            view = self.direction(
                self.table(data["view"], "view", ("direction",))["direction"], "view.direction"
            )
        required: tuple[str, ...] = ()
        forbidden: tuple[str, ...] = ()
        if "contacts" in data:
            required, forbidden = self.contacts(data["contacts"])
        goal = self.identity(data)
        hand = self.table(data["hand"], "hand", ("xaxis", "yaxis"))
        plan: PinchPlan | None = None
        moved: tuple[str, ...] = ()
        if "pinch" in data:
            plan, moved = self.pinch(data["pinch"], data["object"])
        rest = () if power else tuple(a for a in ACTUATOR_NAMES if a not in moved)
        if power and plan:
            raise self.fail("power", ": accepted: [power] or [pinch], not both")
        solved, place, pose = self.object_pose(data, plan, power)
        approach = self.table(data["approach"], "approach", ("start_offset_mm", "duration_s"))
        close = data["close"]
        if not isinstance(close, dict):
            raise self.fail("close", f" = {close!r}: expected a table")
        return Scenario(
            name=self.name,
            description=str(data["description"]),
            object=data["object"],
            support=data["support"],
            **self.poses(hand, pose, solved=solved, given=not (plan or power or place)),
            **self.timing(approach, close, data, power, rest),
            view=view,
            required=required,
            forbidden=forbidden,
            pinch=plan,
            design_goal=goal,
            power=power,
            place=place,
        )

    def fields(self, data: dict, power: str | None) -> None:
        """The scenario's top-level keys: a power grasp has no ``preshape`` (it is solved)."""
        keys = ("name", "description", "object", "support", "hand", "approach")
        optional = ("view", "contacts", "pinch", "design_goal", "object_pose", "power")
        self.table(
            {k: v for k, v in data.items() if k not in optional},
            "scenario",
            (*keys, "close") if power else (*keys, "preshape", "close"),
        )

    def identity(self, data: dict) -> bool:
        """Check ``design_goal``, ``name`` (the scenario's own), ``object`` and ``support``;
        returns ``design_goal``."""
        goal = data.get("design_goal", False)
        if not isinstance(goal, bool):
            raise self.fail("design_goal", f" = {goal!r}: accepted: true, false")
        if data["name"] != self.name:
            raise self.fail("name", f" = {data['name']!r}: accepted: {self.name!r} (the file name)")
        objects = object_names()
        if data["object"] not in objects:
            raise self.fail("object", f" = {data['object']!r}: accepted: {', '.join(objects)}")
        if data["support"] not in ("table", "fixture"):
            raise self.fail("support", f" = {data['support']!r}: accepted: table, fixture")
        return goal

    def object_pose(
        self, data: dict, plan: PinchPlan | None, power: str | None
    ) -> tuple[bool, str | None, dict | None]:
        """``[object_pose]``, what of it the grasp does not solve: whether the whole pose is
        solved (a tripod), the ``place`` rule, and the table read (``None`` if solved)."""
        # A tripod solves the pen's whole pose (its axis along the pads): no [object_pose].
        # A sphere pinch solves the centre: the axes only. Otherwise: the centre and the axes.
        solved = plan is not None and len(plan.pads) == 3
        if solved and "object_pose" in data:
            raise self.fail(
                "object_pose",
                ": a tripod's pen pose is solved on each hand (its axis along the pads); "
                "accepted: no [object_pose]",
            )
        if not solved and "object_pose" not in data:
            raise self.fail("object_pose", ": missing; required: the object's pose")
        place = None
        if not (plan or power) and "place" in data["object_pose"]:
            place = data["object_pose"]["place"]
            if place not in PLACES:
                raise self.fail("object_pose.place", f" = {place!r}: accepted: {', '.join(PLACES)}")
        pose_keys = ("xaxis", "zaxis") if plan or power or place else ("pos_mm", "xaxis", "zaxis")
        optional_pose = ("place",) if place else ()
        pose = (
            None
            if solved
            else self.table(data["object_pose"], "object_pose", pose_keys, optional_pose)
        )
        return solved, place, pose

    def poses(self, hand: dict, pose: dict | None, solved: bool, given: bool) -> dict:
        """The hand's frame and the object's pose in it (``given``: its centre too, else
        solved on each hand; ``solved``: its orientation too): :class:`Scenario` fields."""
        return {
            "R_world_hand": self.frame(
                self.direction(hand["xaxis"], "hand.xaxis"),
                self.direction(hand["yaxis"], "hand.yaxis"),
                "hand",
                other_is_y=True,
            ),
            "p_hand_object": self.position(pose["pos_mm"], "object_pose.pos_mm")
            if given and pose is not None
            else None,
            "R_hand_object": None
            if solved or pose is None  # solved: no [object_pose] was read
            else self.frame(
                self.direction(pose["xaxis"], "object_pose.xaxis"),
                self.direction(pose["zaxis"], "object_pose.zaxis"),
                "object_pose",
                other_is_y=False,
            ),
        }

    def timing(
        self, approach: dict, close: dict, data: dict, power: str | None, rest: tuple[str, ...]
    ) -> dict:
        """The ``approach`` and ``close`` tables' values and ``[preshape]`` (the targets of the
        actuators ``rest``; a power grasp's are solved): :class:`Scenario` fields."""
        return {
            "start_offset": self.position(approach["start_offset_mm"], "approach.start_offset_mm"),
            "approach_time": self.seconds(approach["duration_s"], "approach.duration_s", 0.0),
            "preshape": {} if power else self.targets(data["preshape"], "preshape", names=rest),
            "close": self.targets(close, "close", ("duration_s", "squeeze_s"), names=rest),
            "close_time": self.seconds(close["duration_s"], "close.duration_s", 0.01),
            "squeeze_time": self.seconds(close["squeeze_s"], "close.squeeze_s", 0.0),
        }

    def power(self, value: Any) -> str:
        """``[power]``: the power grasp solved on each hand, one of :data:`GRASPS`."""
        return self.choice(self.table(value, "power", ("grasp",))["grasp"], "power.grasp", GRASPS)

    def contacts(self, value: Any) -> tuple[tuple[str, ...], tuple[str, ...]]:
        """``[contacts]``: the chains required and the chains forbidden, two disjoint lists."""
        contacts = self.table(value, "contacts", (), ("required", "forbidden"))
        required = self.chains(contacts.get("required", []), "contacts.required")
        forbidden = self.chains(contacts.get("forbidden", []), "contacts.forbidden")
        if both := set(required) & set(forbidden):
            raise self.fail(
                "contacts",
                f": {', '.join(sorted(both))} both required and forbidden; "
                "accepted: disjoint lists",
            )
        return required, forbidden

    def pinch(self, value: Any, obj: str) -> tuple[PinchPlan, tuple[str, ...]]:
        """``[pinch]`` on the object ``obj``: the plan, and the actuators that move its pads."""
        pinch = self.table(value, "pinch", ("pads", "gap_mm", "preshape_deg", "close_deg"))
        pads = pinch["pads"]
        tripod = pads == list(TRIPOD)
        if not (
            tripod or (isinstance(pads, list) and len(pads) == 2 and all(p in PADS for p in pads))
        ):
            raise self.fail(
                "pinch.pads",
                f" = {pads!r}: accepted: two of {', '.join(PADS)}; or the "
                f"three of a tripod, {', '.join(TRIPOD)}",
            )
        if not tripod and pads[0].split("_")[0] == pads[1].split("_")[0]:
            raise self.fail("pinch.pads", f" = {pads!r}: accepted: pads of two chains")
        gap = m_from_mm(self.number(pinch["gap_mm"], "pinch.gap_mm", 1.0, 200.0, unit="mm"))
        moved = tuple(a for a in ACTUATOR_NAMES if _moves_pad(a, pads))
        plan = PinchPlan(
            pads=tuple(pads),
            gap=gap,
            preshape=self.targets(pinch["preshape_deg"], "pinch.preshape_deg", names=moved),
            close=self.targets(pinch["close_deg"], "pinch.close_deg", names=moved),
            length=self.pen_length(obj, gap) if tripod else 0.0,
        )
        return plan, moved

    def pen_length(self, name: str, gap: float) -> float:
        """A tripod's pen length [m]: the object's collision geom, a cylinder ``gap`` wide."""
        model = mujoco.MjModel.from_xml_string(object_xml(name))
        pens = [g for g in range(model.ngeom) if model.geom_contype[g]]
        kind = [model.geom_type[g] for g in pens]
        if kind != [mujoco.mjtGeom.mjGEOM_CYLINDER]:
            raise self.fail(
                "pinch.pads",
                f": a tripod holds a pen; object {name!r} is not one "
                "(accepted: one collision cylinder)",
            )
        radius, half = model.geom_size[pens[0], :2]
        if abs(2.0 * radius - gap) > 1e-5:
            raise self.fail(
                "pinch.gap_mm",
                f" = {mm_from_m(gap):g}: accepted: {mm_from_m(2.0 * radius):g} "
                f"(the {name}'s diameter)",
            )
        return float(2.0 * half)

    def targets(
        self,
        value: Any,
        path: str,
        extra: tuple[str, ...] = (),
        names: tuple[str, ...] = ACTUATOR_NAMES,
    ) -> dict[str, float]:
        """Actuator targets [rad] from a table of ``names`` [deg] (and the ``extra`` keys)."""
        t = self.table(value, path, names + extra)
        return {
            a: rad_from_deg(self.number(t[a], join(path, a), -180.0, 180.0, unit="deg"))
            for a in names
        }

    def chains(self, value: Any, path: str) -> tuple[str, ...]:
        """A list of chain names (:data:`CHAINS`)."""
        if not isinstance(value, list) or not all(isinstance(c, str) for c in value):
            raise self.fail(path, f" = {value!r}: expected a list of chain names")
        for chain in value:
            if chain not in CHAINS:
                raise self.fail(path, f": {chain!r}: accepted: {', '.join(CHAINS)}")
        return tuple(value)

    def direction(self, value: Any, path: str) -> np.ndarray:
        """A direction: a list of 3 numbers, not all 0, made a unit vector."""
        if not isinstance(value, list) or len(value) != 3:
            raise self.fail(path, f" = {value!r}: expected a list of 3 numbers")
        v = np.array([self.number(x, f"{path}[{i}]", -1e3, 1e3) for i, x in enumerate(value)])
        norm = np.linalg.norm(v)
        if norm < 1e-9:
            raise self.fail(path, f" = {value!r}: accepted: a non-zero direction")
        return v / norm

    def position(self, value: Any, path: str) -> np.ndarray:
        """A position or offset [m] from a list of 3 numbers [mm], each within 500 mm."""
        return m_from_mm(self.vector(value, path, 3, 500.0, "mm"))

    def seconds(self, value: Any, path: str, lo: float) -> float:
        """A duration [s], from ``lo`` to 10 s."""
        return self.number(value, path, lo, 10.0, unit="s")

    def frame(self, x: np.ndarray, other: np.ndarray, path: str, other_is_y: bool) -> np.ndarray:
        """The rotation whose x axis is ``x`` and whose y (``other_is_y``) or z is ``other``."""
        if abs(float(x @ other)) > 1e-6:
            raise self.fail(path, ": axes not perpendicular; accepted: orthogonal axes")
        if other_is_y:
            return np.column_stack([x, other, np.cross(x, other)])
        return np.column_stack([x, np.cross(other, x), other])


def _moves_pad(actuator: str, pads: list[str]) -> bool:
    """Whether ``actuator`` (``index``, ``thumb_flex``, ...) moves the chain of a pad."""
    return actuator.split("_")[0] in {p.split("_")[0] for p in pads}
