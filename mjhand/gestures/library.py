"""Scripted gestures: load, solve to a pose, check reachability, play through the actuators.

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

``far_from_palm``: the site is at least :data:`FAR_MM` from every palm geom; ``near_palm``:
within :data:`NEAR_MM`; ``touch``: the two sites within ``tol``. A finger in ``contact`` state
is moved by the contact IK together with the thumb (it must be the finger the contact site
is on). Reachable means, kinematically, joints inside their ranges, couplings exact, no
hand geom pair penetrating deeper than ``eps`` (MuJoCo's collision detection) and every check
true; and, dynamically, that from ``home`` the 7 position actuators alone bring the hand to
the pose (within :data:`DYNAMIC_TOL_DEG` on each actuated joint within 1 s) and hold it 1 s
under gravity, with no MuJoCo warning.

A sequence (``gestures/sequences/*.toml``) is a timeline of gestures with transition and
hold times, played through the actuators.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from mjhand import data as shipped
from mjhand.config import read_text
from mjhand.errors import MjhandError
from mjhand.metrics.ik import ContactIK, IKSettings, palm_bodies
from mjhand.model.contacts import pair_distances
from mjhand.model.stability import unstable_reason
from mjhand.names import FINGERS
from mjhand.render import write_video
from mjhand.trajectory import min_jerk
from mjhand.units import deg_from_rad, rad_from_deg

FINGER_STATES = ("extended", "flexed", "contact")
THUMB_DOFS = ("cmc_abd", "cmc_flex", "mcp")
FAR_MM = 30.0
"""A site ``far_from_palm`` is at least this far from every palm geom [mm]."""
NEAR_MM = 8.0
"""A site ``near_palm`` is at most this far from the nearest palm geom [mm]."""
THUMB_GRID_DEG = 10.0
"""Grid step of the search for the nearest clear thumb pose [deg]."""
THUMB_CLEARANCE_MM = 1.0
"""Clearance a fixed-angle thumb pose keeps from the rest of the hand [mm]."""
DYNAMIC_TOL_DEG = 3.0
REACH_S = 1.0
HOLD_S = 1.0


class GestureError(MjhandError):
    """A gesture or sequence file is malformed."""


@dataclass(frozen=True)
class Gesture:
    name: str
    description: str
    fingers: dict[str, str | float]
    """finger -> "extended" | "flexed" | "contact" | MCP angle [deg]."""
    thumb_deg: dict[str, float] | None
    """cmc_abd, cmc_flex, mcp [deg]; None when the thumb has a contact goal."""
    thumb_contact: str | None
    far_from_palm: tuple[str, ...] = ()
    near_palm: tuple[str, ...] = ()
    touch: tuple[tuple[str, str], ...] = ()
    thumb_site: str = "thumb_pulp"
    """The thumb site that makes the contact (``thumb_pulp`` or ``thumb_tip``)."""
    camera: str = "front"
    """The camera the gesture reads best from, for a person facing the robot."""
    source: str = "<memory>"


@dataclass(frozen=True)
class SequenceStep:
    gesture: str
    transition_s: float
    hold_s: float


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


@dataclass
class GestureCheck:
    """The verdict on one gesture, with its figures."""

    name: str
    joints_deg: dict[str, float]
    kinematic: dict
    dynamic: dict
    failures: list[str] = field(default_factory=list)

    @property
    def reachable(self) -> bool:
        return not self.failures

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "reachable": self.reachable,
            "joints_deg": {k: round(v, 3) for k, v in self.joints_deg.items()},
            "kinematic": self.kinematic,
            "dynamic": self.dynamic,
            "failures": self.failures,
        }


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
            raise GestureError(
                f"{path}: name = {gesture.name!r}: already defined in "
                f"{gestures[gesture.name].source}; accepted: unique names"
            )
        gestures[gesture.name] = gesture
    sequences: dict[str, Sequence] = {}
    for path in sorted((directory / "sequences").glob("*.toml")):
        sequence = load_sequence(path, set(gestures))
        if sequence.name in sequences:
            raise GestureError(f"{path}: name = {sequence.name!r}: already defined")
        sequences[sequence.name] = sequence
    return gestures, sequences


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


def _read(path: Path) -> dict:
    text = read_text(path, "gesture", GestureError)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise GestureError(f"{path}: not valid TOML: {exc}") from None


def _keys(path, table, where, required, optional=()):
    if not isinstance(table, dict):
        raise GestureError(f"{path}: {where} = {table!r}: expected a table")
    for key in table:
        if key not in (*required, *optional):
            raise GestureError(
                f"{path}: {where}.{key}: unknown key; accepted: {', '.join((*required, *optional))}"
            )
    for key in required:
        if key not in table:
            raise GestureError(f"{path}: {where}.{key}: missing")


def load_gesture(path: Path, model: mujoco.MjModel, cameras: bool = True) -> Gesture:
    """Read and validate one gesture file against ``model``'s joints and sites (and its
    cameras, unless ``cameras`` is False: a described hand checked for poses only)."""
    data = _read(path)
    _keys(path, data, "(top)", ("name", "description", "fingers", "thumb", "checks"), ("camera",))
    camera = data.get("camera", "front")
    if not isinstance(camera, str) or (
        cameras and mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera) < 0
    ):
        names = [model.camera(i).name for i in range(model.ncam)]
        raise GestureError(f"{path}: camera = {camera!r}: accepted: {', '.join(names)}")
    name = data["name"]
    if not isinstance(name, str) or not name.replace("_", "").isalnum():
        raise GestureError(f"{path}: name = {name!r}: accepted: letters, digits and _")
    _keys(path, data["fingers"], "fingers", FINGERS)
    fingers: dict[str, str | float] = {}
    for finger in FINGERS:
        state = data["fingers"][finger]
        where = f"fingers.{finger}"
        if isinstance(state, str):
            if state not in FINGER_STATES:
                raise GestureError(
                    f"{path}: {where} = {state!r}: accepted: {', '.join(FINGER_STATES)} or an "
                    "angle in degrees"
                )
            fingers[finger] = state
        else:
            fingers[finger] = _angle(path, where, state, model, f"{finger}_mcp")
    thumb = data["thumb"]
    if not isinstance(thumb, dict):
        raise GestureError(f"{path}: thumb = {thumb!r}: expected a table")
    thumb_deg, contact, thumb_site = None, None, "thumb_pulp"
    if "contact" in thumb:
        _keys(path, thumb, "thumb", ("contact",), ("using",))
        contact = _site(path, "thumb.contact", thumb["contact"], model)
        thumb_site = thumb.get("using", "thumb_pulp")
        if thumb_site not in ("thumb_pulp", "thumb_tip"):
            raise GestureError(
                f"{path}: thumb.using = {thumb_site!r}: accepted: thumb_pulp, thumb_tip"
            )
        contact_finger = _finger_of(contact)
        contact_fingers = [f for f, s in fingers.items() if s == "contact"]
        if contact_finger is None and not contact.startswith("palm"):
            raise GestureError(
                f"{path}: thumb.contact = {contact!r}: the thumb pulp cannot touch its own "
                "chain; accepted: a site on a finger or on the palm"
            )
        if contact_fingers and contact_fingers != [contact_finger]:
            raise GestureError(
                f"{path}: fingers.{contact_fingers[0]} = 'contact': only the finger of "
                f"thumb.contact ({contact_finger}) can move with the thumb"
            )
    else:
        _keys(path, thumb, "thumb", THUMB_DOFS)
        thumb_deg = {
            dof: _angle(path, f"thumb.{dof}", thumb[dof], model, f"thumb_{dof}")
            for dof in THUMB_DOFS
        }
        stray = [f for f, s in fingers.items() if s == "contact"]
        if stray:
            raise GestureError(
                f"{path}: fingers.{stray[0]} = 'contact': accepted only with a thumb.contact"
            )
    checks = data["checks"]
    _keys(path, checks, "checks", (), ("far_from_palm", "near_palm", "touch"))
    far = tuple(
        _site(path, f"checks.far_from_palm[{i}]", s, model)
        for i, s in enumerate(_list(path, "checks.far_from_palm", checks.get("far_from_palm", [])))
    )
    near = tuple(
        _site(path, f"checks.near_palm[{i}]", s, model)
        for i, s in enumerate(_list(path, "checks.near_palm", checks.get("near_palm", [])))
    )
    touch = []
    for i, pair in enumerate(_list(path, "checks.touch", checks.get("touch", []))):
        where = f"checks.touch[{i}]"
        if not (isinstance(pair, list) and len(pair) == 2):
            raise GestureError(f"{path}: {where} = {pair!r}: expected a pair of site names")
        a, b = (_site(path, where, s, model) for s in pair)
        chains = {_chain_of(a), _chain_of(b)}
        if len(chains) == 1:
            raise GestureError(
                f"{path}: {where} = {pair!r}: both sites are on the {chains.pop()}, which "
                "cannot touch itself; accepted: sites on two different chains"
            )
        touch.append((a, b))
    return Gesture(
        name=name,
        description=str(data["description"]),
        fingers=fingers,
        thumb_deg=thumb_deg,
        thumb_contact=contact,
        far_from_palm=far,
        near_palm=near,
        touch=tuple(touch),
        thumb_site=thumb_site,
        camera=camera,
        source=str(path),
    )


def _list(path, where, value) -> list:
    if not isinstance(value, list):
        raise GestureError(f"{path}: {where} = {value!r}: expected a list")
    return value


def _angle(path, where, value, model, joint) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise GestureError(f"{path}: {where} = {value!r}: expected an angle in degrees")
    lo, hi = deg_from_rad(model.joint(joint).range)
    if not lo - 1e-9 <= value <= hi + 1e-9:
        raise GestureError(
            f"{path}: {where} = {value!r}: outside the joint range; accepted: {lo:g}..{hi:g} deg"
        )
    return float(value)


def _site(path, where, value, model) -> str:
    if not isinstance(value, str) or mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, value) < 0:
        names = [model.site(i).name for i in range(model.nsite)]
        raise GestureError(
            f"{path}: {where} = {value!r}: no such site; accepted: {', '.join(names)}"
        )
    return value


def _finger_of(site: str) -> str | None:
    finger = site.split("_", 1)[0]
    return finger if finger in FINGERS else None


def _chain_of(site: str) -> str:
    return site.split("_", 1)[0]


def load_sequence(path: Path, gestures: set[str]) -> Sequence:
    """Read a sequence file; every step must name a known gesture."""
    data = _read(path)
    _keys(path, data, "(top)", ("name", "description", "steps"), ("fps",))
    fps = data.get("fps", 30)
    if isinstance(fps, bool) or not isinstance(fps, int) or not 1 <= fps <= 120:
        raise GestureError(f"{path}: fps = {fps!r}: accepted: an integer 1..120")
    steps = []
    for i, step in enumerate(_list(path, "steps", data["steps"])):
        where = f"steps[{i}]"
        _keys(path, step, where, ("gesture", "transition_s", "hold_s"))
        if step["gesture"] not in gestures:
            raise GestureError(
                f"{path}: {where}.gesture = {step['gesture']!r}: no such gesture; accepted: "
                + ", ".join(sorted(gestures))
            )
        times = []
        for key in ("transition_s", "hold_s"):
            value = step[key]
            if isinstance(value, bool) or not isinstance(value, int | float) or not 0 < value <= 60:
                raise GestureError(f"{path}: {where}.{key} = {value!r}: accepted: > 0 and <= 60 s")
            times.append(float(value))
        steps.append(SequenceStep(step["gesture"], *times))
    if not steps:
        raise GestureError(f"{path}: steps: empty; accepted: at least one step")
    return Sequence(str(data["name"]), str(data["description"]), tuple(steps), fps, str(path))


# -- solving and checking ----------------------------------------------------------------


class GestureSolver:
    """Solves and checks gestures on one compiled hand model."""

    def __init__(
        self,
        model: mujoco.MjModel,
        tol_mm: float = 1.0,
        eps_mm: float = 0.5,
        dynamic: bool = True,
        ik: ContactIK | None = None,
    ):
        """``dynamic=False``: the pose checks only (a described hand, whose actuators are not
        mjhand's position actuators). ``ik``: a contact IK of ``model`` with these
        tolerances to reuse (its seed tables)."""
        self.model = model
        self.tol, self.eps = tol_mm * 1e-3, eps_mm * 1e-3
        self.dynamic = dynamic
        settings = IKSettings(tol=self.tol, eps=self.eps)
        if ik is not None and (ik.model is not model or ik.settings != settings):
            raise GestureError("ik: accepted only a ContactIK of this model with these tolerances")
        self.ik = ContactIK(model, settings) if ik is None else ik
        self.pairs = self.ik.pairs
        palm = palm_bodies(model)
        self.palm_geoms = [
            g for g in range(model.ngeom) if model.geom_bodyid[g] in palm and model.geom_contype[g]
        ]
        key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
        self.home = model.key_qpos[key].copy()
        self.home_ctrl = model.key_ctrl[key].copy()
        followers = {f for f, _, _ in self.ik.couplings}
        self.free_fingers = {f for f in FINGERS if self._qadr(f"{f}_pip") not in followers}
        """Fingers whose PIP and DIP do not follow the MCP: a gesture's finger state (one
        flexion) is given to all three joints, 1:1 as on mjhand's fingers."""

    def _qadr(self, joint: str) -> int:
        return int(self.model.jnt_qposadr[self.model.joint(joint).id])

    def pose(self, gesture: Gesture, seed: int = 0) -> np.ndarray:
        """The gesture's joint angles [rad], qpos order (contact goals solved by the IK)."""
        q = self.home.copy()
        for finger, state in gesture.fingers.items():
            joints = ["mcp", "pip", "dip"] if finger in self.free_fingers else ["mcp"]
            for joint in joints:
                lo, hi = self.model.joint(f"{finger}_{joint}").range
                angle = {"extended": lo, "flexed": hi, "contact": (lo + hi) / 2}.get(state)
                angle = angle if angle is not None else rad_from_deg(state)
                q[self._qadr(f"{finger}_{joint}")] = float(np.clip(angle, lo, hi))
        if gesture.thumb_deg is not None:
            for dof, value in gesture.thumb_deg.items():
                q[self._qadr(f"thumb_{dof}")] = rad_from_deg(value)
            return self._nearest_clear_thumb(gesture, self.ik.couple(q))
        contact_finger = next((f for f, s in gesture.fingers.items() if s == "contact"), None)
        solution, _ = self.ik.solve(
            gesture.thumb_contact,
            contact_finger,
            self.ik.couple(q),
            np.random.default_rng(seed),
            thumb_site=gesture.thumb_site,
        )
        return solution.q

    def _nearest_clear_thumb(self, gesture: Gesture, q: np.ndarray) -> np.ndarray:
        """``q``, or, when its thumb collides or fails a check on this hand, the thumb
        configuration nearest to the file's angles (in joint space, on a grid of
        :data:`THUMB_GRID_DEG` over the thumb's three DoFs) that passes every kinematic check
        with :data:`THUMB_CLEARANCE_MM` to spare (a candidate's margin for the motion there).

        A gesture file's thumb angles are the pose on the hand it was written for; another
        thumb base or hand keeps the gesture's meaning (its checks) with the nearest pose it
        can take. The check reports the thumb angles used.
        """
        if self._clear(gesture, q, -self.eps * 1e3):
            return q
        adr = [self._qadr(f"thumb_{dof}") for dof in THUMB_DOFS]
        ranges = [self.model.jnt_range[self.model.joint(f"thumb_{dof}").id] for dof in THUMB_DOFS]
        axes = [np.arange(lo, hi + 1e-9, rad_from_deg(THUMB_GRID_DEG)) for lo, hi in ranges]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        order = np.argsort(np.linalg.norm(grid - q[adr], axis=1), kind="stable")
        for k in order:
            candidate = q.copy()
            candidate[adr] = grid[k]
            candidate = self.ik.couple(candidate)
            if self._clear(gesture, candidate, THUMB_CLEARANCE_MM):
                return candidate
        return q

    def _clear(self, gesture: Gesture, q: np.ndarray, margin_mm: float) -> bool:
        """Every kinematic check passes at ``q`` with ``margin_mm`` between all geoms."""
        failures: list[str] = []
        figures = self._kinematic(gesture, q, failures)
        return not failures and figures["min_distance_mm"] >= margin_mm

    def check(self, gesture: Gesture, q: np.ndarray | None = None) -> GestureCheck:
        """Kinematic and dynamic reachability of ``gesture`` (at pose ``q`` if given)."""
        q = self.pose(gesture) if q is None else q
        failures: list[str] = []
        joints = {
            self.model.joint(j).name: float(deg_from_rad(q[self.model.jnt_qposadr[j]]))
            for j in range(self.model.njnt)
        }
        kinematic = self._kinematic(gesture, q, failures)
        dynamic = self._dynamic(q, failures) if self.dynamic else {"skipped": True}
        return GestureCheck(gesture.name, joints, kinematic, dynamic, failures)

    def _kinematic(self, gesture: Gesture, q: np.ndarray, failures: list[str]) -> dict:
        m = self.model
        data = mujoco.MjData(m)
        data.qpos[:] = q
        mujoco.mj_forward(m, data)
        lo, hi = m.jnt_range.T
        outside = [
            f"{m.joint(j).name} = {np.degrees(q[m.jnt_qposadr[j]]):.1f} deg outside "
            f"[{np.degrees(lo[j]):g}, {np.degrees(hi[j]):g}]"
            for j in range(m.njnt)
            if not lo[j] - 1e-9 <= q[m.jnt_qposadr[j]] <= hi[j] + 1e-9
        ]
        failures += [f"joint limits: {o}" for o in outside]
        coupling = max((abs(q[f] - r * q[ld]) for f, ld, r in self.ik.couplings), default=0.0)
        if coupling > 1e-6:
            failures.append(f"couplings: error {coupling:.2e} rad")
        distances = pair_distances(m, data, self.pairs, 0.05)
        k = int(np.argmin(distances))
        pair = (m.geom(self.pairs[k].geom1).name, m.geom(self.pairs[k].geom2).name)
        if distances[k] < -self.eps:
            failures.append(
                f"collision: {pair[0]} / {pair[1]} penetrate {-distances[k] * 1e3:.2f} mm "
                f"(accepted {self.eps * 1e3:g} mm)"
            )
        palm_distance = {
            site: self._palm_distance(data, site)
            for site in (*gesture.far_from_palm, *gesture.near_palm)
        }
        for site in gesture.far_from_palm:
            if palm_distance[site] < FAR_MM:
                failures.append(
                    f"far_from_palm: {site} is {palm_distance[site]:.1f} mm from the palm "
                    f"(needs >= {FAR_MM:g})"
                )
        for site in gesture.near_palm:
            if palm_distance[site] > NEAR_MM:
                failures.append(
                    f"near_palm: {site} is {palm_distance[site]:.1f} mm from the palm "
                    f"(needs <= {NEAR_MM:g})"
                )
        touch = {}
        for a, b in gesture.touch:
            gap = float(np.linalg.norm(data.site(a).xpos - data.site(b).xpos)) * 1e3
            touch[f"{a}/{b}"] = round(gap, 3)
            if gap > self.tol * 1e3:
                failures.append(
                    f"touch: {a} is {gap:.2f} mm from {b} (needs <= {self.tol * 1e3:g})"
                )
        return {
            "min_distance_mm": round(float(distances[k]) * 1e3, 3),
            "closest_pair": list(pair),
            "palm_distance_mm": {s: round(d, 2) for s, d in palm_distance.items()},
            "touch_mm": touch,
        }

    def _palm_distance(self, data: mujoco.MjData, site: str) -> float:
        """Distance [mm] from a site to the nearest palm collision geom."""
        point = data.site(site).xpos
        best = np.inf
        for g in self.palm_geoms:
            rot = data.geom_xmat[g].reshape(3, 3)
            local = rot.T @ (point - data.geom_xpos[g])
            size = self.model.geom_size[g]
            kind = self.model.geom_type[g]
            if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:  # a described hand's palm
                axis = np.array([0.0, 0.0, np.clip(local[2], -size[1], size[1])])
                distance = max(float(np.linalg.norm(local - axis)) - size[0], 0.0)
            elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                distance = max(float(np.linalg.norm(local)) - size[0], 0.0)
            else:
                distance = float(np.linalg.norm(np.maximum(np.abs(local) - size, 0.0)))
            best = min(best, distance)
        return best * 1e3

    def actuator_targets(self, q: np.ndarray) -> np.ndarray:
        """The controls that command pose ``q``: each actuator's joint angle [rad]."""
        return np.array(
            [
                q[self.model.jnt_qposadr[self.model.actuator_trnid[a, 0]]]
                for a in range(self.model.nu)
            ]
        )

    def _dynamic(self, q: np.ndarray, failures: list[str]) -> dict:
        """From home, command the pose; reach it within REACH_S, hold it HOLD_S."""
        m = self.model
        data = mujoco.MjData(m)
        data.qpos[:] = self.home
        data.ctrl[:] = self.home_ctrl
        mujoco.mj_forward(m, data)
        target = self.actuator_targets(q)
        joints = m.actuator_trnid[:, 0]
        adr = m.jnt_qposadr[joints]
        tol = np.radians(DYNAMIC_TOL_DEG)
        data.ctrl[:] = target
        steps = round((REACH_S + HOLD_S) / m.opt.timestep)
        settle = None
        worst_hold = 0.0
        unstable = None
        for step in range(steps):
            mujoco.mj_step(m, data)
            t = (step + 1) * m.opt.timestep
            unstable = unstable_reason(data)
            if unstable is not None:
                # MuJoCo resets a diverging simulation (and its warning counts): stop here.
                failures.append(
                    f"dynamic: the simulation went unstable at t = {t:.3f} s: {unstable}"
                )
                settle = None
                break
            error = np.abs(data.qpos[adr] - target)
            if settle is None and np.all(error <= tol):
                settle = t
            if settle is not None and not np.all(error <= tol):
                settle = None  # left the band: settling starts over
            if t > REACH_S:
                worst_hold = max(worst_hold, float(error.max()))
        warnings = int(sum(w.number for w in data.warning))
        final = np.degrees(np.abs(data.qpos[adr] - target))
        if unstable is None and (settle is None or settle > REACH_S):
            worst = int(np.argmax(final))
            failures.append(
                f"dynamic: {m.actuator(worst).name} ends {final[worst]:.1f} deg from its target "
                f"(needs <= {DYNAMIC_TOL_DEG:g} within {REACH_S:g} s and held {HOLD_S:g} s)"
            )
        if warnings:
            failures.append(f"dynamic: {warnings} MuJoCo warnings")
        return {
            "max_error_deg": round(float(np.degrees(worst_hold)), 3),
            "settle_s": None if settle is None else round(settle, 3),
            "warnings": warnings,
            "unstable": unstable,
        }


# -- playback and renders ------------------------------------------------------------------

GESTURE_CAMERA = "front"
"""The camera a person facing the robot sees the hand from."""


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
    from mjhand.render import Renderer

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
            target = solver.actuator_targets(poses[step.gesture])
            begin = t
            end = begin + step.transition_s + step.hold_s
            while t < end - 1e-9:
                if renderer is not None and t >= next_frame - 1e-9:
                    frames.append(renderer.render(data, GESTURE_CAMERA))
                    next_frame += frame_dt
                s = min_jerk((t - begin) / step.transition_s)
                data.ctrl[:] = start + s * (target - start)
                mujoco.mj_step(m, data)
                t += m.opt.timestep
                if unstable is None and (reason := unstable_reason(data)) is not None:
                    unstable = f"at t = {t:.3f} s: {reason}"
            step_errors.append(round(float(np.degrees(np.abs(data.qpos[adr] - target).max())), 3))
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


def render_gesture(
    model: mujoco.MjModel,
    q: np.ndarray,
    camera: str = GESTURE_CAMERA,
    size: tuple[int, int] = (480, 360),
) -> np.ndarray:
    """The gesture at pose ``q`` seen by a person facing the robot."""
    from mjhand.render import render_configuration

    return render_configuration(model, q, camera, *size)


def write_gesture_renders(
    solver: GestureSolver,
    gestures: dict[str, Gesture],
    sequences: dict[str, Sequence],
    out_dir: Path,
) -> list[Path]:
    """Every gesture's PNG, a gallery, and each sequence as MP4 and GIF, into ``out_dir``."""
    from mjhand.render import contact_sheet, write_png

    out_dir = Path(out_dir)
    poses = {name: solver.pose(g) for name, g in gestures.items()}
    paths, images = [], []
    for name in gestures:
        image = render_gesture(solver.model, poses[name], gestures[name].camera)
        images.append(image)
        paths.append(write_png(image, out_dir / f"{name}.png"))
    small = [img[::2, ::2] for img in images]
    paths.append(
        write_png(contact_sheet(small, list(gestures), columns=6), out_dir / "gallery.png")
    )
    for name, sequence in sequences.items():
        frames, _ = play_sequence(solver, sequence, poses, render=True, size=(320, 240))
        paths.append(write_video(frames, out_dir / f"{name}.mp4", sequence.fps))
        paths.append(write_video(frames[::2], out_dir / f"{name}.gif", sequence.fps // 2))
    return paths
