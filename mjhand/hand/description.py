"""Hand descriptions: the same tests on any MuJoCo hand, mjhand's own or not.

mjhand's tests (Kapandji, TOI, gestures) read a model through mjhand's names
(``index_mcp``, ``thumb_distal``, ``thumb_pulp``, ...). A hand description is a TOML file that
maps any MJCF hand onto those names (see ``mjhand/hands/myohand.toml``):

    name = "myohand"
    side = "right"                     # the thumb is on the hand frame's +y (right) or -y side
    [source]                           # an MJCF file (relative to this file) ...
    model = "hand.xml"
    # ... or a loader "module:function" returning an mujoco.MjSpec, and its arguments
    # loader = "myo_sim:load_spec"
    # args = ["myohand"]
    # install = "pip install 'mjhand[human]'"   # said when the module is missing
    [fixed]                            # joints held still in every test, and where [deg]
    flexion_r = 0.0
    [palm]
    body = "capitate_r"                # its bodies welded to it are the palm
    wrist_joint = "flexion_r"          # optional: the wrist centre, where the length starts
    # x = [1, 0, 0]                    # optional: the hand frame's x (toward the fingers) and
    # y = [0, 1, 0]                    # y (toward the thumb) in the palm body's frame
    [fingers]
    motion = "free"                    # "coupled": PIP and DIP follow the MCP 1:1
    [fingers.index]
    joints = ["mcp2_flexion_r", "pm2_flexion_r", "md2_flexion_r"]   # MCP, PIP, DIP
    bodies = ["2proxph_r", "midph2_r", "distph2_r"]                 # their links
    collision = ["proxph2_coll_r", "midph2_coll_r", "distph2_coll_r"]  # radii read here
    # radius_mm = [9.0, 8.0, 7.0]      # or given (then no paper sphere criterion)
    # palmar = [[x, y, z], ...]        # per link, in its body frame (default: axis x link)
    # tip_mm = [x, y, z]               # fingertip in the distal body (default: the capsule's)
    [thumb]
    joints = ["cmc_abduction_r", "cmc_flexion_r", "mp_flexion_r", "ip_flexion_r"]
    bodies = ["firstmc_r", "proximal_thumb_r", "distal_thumb_r"]
    collision = [...]
    pulp_mm = [x, y, z]                # the pulp in the distal body frame, or
    # pulp_site = "thumb_pulp"         # a site of the model
    [collision]
    geoms = [...]                      # the geoms that collide; omitted: the model's own
    exclude = [{ bodies = ["a", "b"], reason = "why they may overlap" }]

:func:`prepare` turns a description into a compiled ``MjModel`` that follows mjhand's names:
the mapped joints, bodies and per-link collision geoms are renamed (every reference to them
follows), a body ``palm`` carrying the hand frame is added when the palm body has another
name, the collision bits and exclusions are set, the 1:1 couplings added as joint
equalities, a ``home`` keyframe holds the fixed joints, and the targets are placed by the
rules mjhand's own hands follow (:mod:`mjhand.geometry`), from the model's joints and links:

- MCP target: the palmar surface over the MCP axis (anchor + palmar * r_proximal);
- fingertip pad: the distal end cap's centre + palmar * r_distal;
- PIP and DIP: creases, computed by :mod:`mjhand.targets` as for every hand;
- Kapandji positions 1, 2: the radial side of the index middle and distal phalanges, halfway;
- position 10, the distal palmar crease: between the ring and little MCPs, one little-finger
  width behind the little MCP, on the palm's palmar surface (a ray cast onto the palm geoms).

A link's direction runs from its joint to the next joint (or the fingertip); its palmar
direction is axis x link, the way its points move when it flexes. Every error is one line
naming the file, the field, the value and what is accepted (:class:`HandError`).
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.errors import MjhandError
from mjhand.metrics.ik import joint_couplings
from mjhand.metrics.targets import numeric_field
from mjhand.names import FINGER_JOINTS, FINGER_LINKS, FINGERS, THUMB_JOINTS, THUMB_LINKS
from mjhand.units import deg_from_rad, m_from_mm, mm_from_m, rad_from_deg

MOTIONS = ("coupled", "free")
SIDES = ("right", "left")
DESCRIPTION_FILE = "hand.toml"
"""The description ``mjhand build`` writes beside ``hand.xml``."""

_MAX_MM = 1000.0
_SKIN = [0.86, 0.7, 0.6, 1.0]
_CAPSULES = (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER))
_X = np.array([1.0, 0.0, 0.0])


class HandError(MjhandError):
    """A hand description is malformed, or names what its model does not have."""


@dataclass(frozen=True)
class Chain:
    """One finger or the thumb: its joints and link bodies, root first, source names."""

    joints: tuple[str, ...]
    bodies: tuple[str, ...]
    collision: tuple[str, ...] | None = None
    radius_mm: tuple[float, ...] | None = None
    palmar: tuple[tuple[float, float, float], ...] | None = None
    tip_mm: tuple[float, float, float] | None = None
    pulp_mm: tuple[float, float, float] | None = None
    pulp_site: str | None = None


@dataclass(frozen=True)
class Exclusion:
    bodies: tuple[str, str]
    reason: str


@dataclass(frozen=True)
class HandDescription:
    name: str
    side: str
    model: Path | None
    """An MJCF file; or None when ``loader`` builds the model."""
    loader: str | None
    args: tuple[Any, ...]
    install: str | None
    fixed: dict[str, float]
    """joint -> value [deg]."""
    palm: str
    wrist_joint: str | None
    palm_axes: tuple[tuple[float, float, float], tuple[float, float, float]] | None
    motion: str
    fingers: dict[str, Chain]
    thumb: Chain
    collision_geoms: tuple[str, ...] | None
    exclusions: tuple[Exclusion, ...] = ()
    source: str = "<string>"


# -- reading -----------------------------------------------------------------------------


class _DescriptionReader(Reader):
    what = "hand description"
    error = HandError

    def names(self, value: Any, path: str, size: int | None = None) -> tuple[str, ...]:
        if (
            not isinstance(value, list)
            or (size is not None and len(value) != size)
            or not all(isinstance(v, str) and v for v in value)
        ):
            count = f"{size} " if size is not None else ""
            raise self.fail(path, f" = {value!r}: expected a list of {count}names")
        return tuple(value)

    def point(self, value: Any, path: str) -> tuple[float, float, float]:
        return self.vector(value, path, 3, _MAX_MM, "mm")

    def direction(self, value: Any, path: str) -> tuple[float, float, float]:
        vector = self.vector(value, path, 3, 1e6, "")
        if math.hypot(*vector) < 1e-9:
            raise self.fail(path, f" = {value!r}: a zero vector; accepted: a direction")
        return vector


def parse_description(text: str, source: str = "<string>", base: Path | None = None):
    """Validate the TOML ``text`` of a hand description; ``base`` resolves ``source.model``."""
    reader = _DescriptionReader(source)
    data = reader.loads(text)
    top = reader.table(
        data,
        "",
        ("name", "source", "palm", "fingers", "thumb"),
        ("side", "fixed", "collision"),
    )
    name = reader.string(top["name"], "name", r"[A-Za-z0-9_][A-Za-z0-9_.-]*")
    side = reader.string(top.get("side", "right"), "side")
    if side not in SIDES:
        raise reader.fail("side", f" = {side!r}: accepted: {', '.join(SIDES)}")
    src = reader.table(top["source"], "source", (), ("model", "loader", "args", "install"))
    if ("model" in src) == ("loader" in src):
        raise reader.fail("source", ": give exactly one of model (an MJCF file) or loader")
    model = loader = None
    if "model" in src:
        model = Path(reader.string(src["model"], "source.model"))
        if not model.is_absolute():
            model = (base or Path.cwd()) / model
    else:
        loader = reader.string(src["loader"], "source.loader", r"[A-Za-z_][\w.]*:[A-Za-z_]\w*")
    args = src.get("args", [])
    if not isinstance(args, list):
        raise reader.fail("source.args", f" = {args!r}: expected a list")
    install = reader.string(src["install"], "source.install") if "install" in src else None

    fixed = {}
    raw_fixed = top.get("fixed", {})
    if not isinstance(raw_fixed, dict):
        raise reader.fail("fixed", f" = {raw_fixed!r}: expected a table of joint = deg")
    for joint, value in raw_fixed.items():
        fixed[joint] = reader.number(value, join("fixed", joint), -360.0, 360.0, unit="deg")

    palm = reader.table(top["palm"], "palm", ("body",), ("wrist_joint", "x", "y"))
    if ("x" in palm) != ("y" in palm):
        raise reader.fail("palm.x", ": give the hand frame's x and y together, or neither")
    axes = None
    if "x" in palm:
        axes = (reader.direction(palm["x"], "palm.x"), reader.direction(palm["y"], "palm.y"))
        x, y = np.array(axes[0]), np.array(axes[1])
        if np.linalg.norm(np.cross(x / np.linalg.norm(x), y / np.linalg.norm(y))) < 0.1:
            raise reader.fail(
                "palm.y", f" = {palm['y']!r}: parallel to palm.x; accepted: a direction across it"
            )
    fingers_table = reader.table(top["fingers"], "fingers", FINGERS, ("motion",))
    motion = reader.string(fingers_table.get("motion", "coupled"), "fingers.motion")
    if motion not in MOTIONS:
        raise reader.fail("fingers.motion", f" = {motion!r}: accepted: {', '.join(MOTIONS)}")
    fingers = {f: _chain(reader, fingers_table[f], f"fingers.{f}", 3, False) for f in FINGERS}
    thumb = _chain(reader, top["thumb"], "thumb", 4, True)

    collision = reader.table(top.get("collision", {}), "collision", (), ("geoms", "exclude"))
    geoms = reader.names(collision["geoms"], "collision.geoms") if "geoms" in collision else None
    exclusions = []
    raw = collision.get("exclude", [])
    if not isinstance(raw, list):
        raise reader.fail("collision.exclude", f" = {raw!r}: expected a list of tables")
    for k, item in enumerate(raw):
        path = f"collision.exclude[{k}]"
        item = reader.table(item, path, ("bodies", "reason"))
        bodies = reader.names(item["bodies"], join(path, "bodies"), 2)
        reason = reader.string(item["reason"], join(path, "reason"))
        if not reason.strip():
            raise reader.fail(join(path, "reason"), ": empty; say why the pair may overlap")
        exclusions.append(Exclusion((bodies[0], bodies[1]), reason))
    return HandDescription(
        name=name,
        side=side,
        model=model,
        loader=loader,
        args=tuple(args),
        install=install,
        fixed=fixed,
        palm=reader.string(palm["body"], "palm.body"),
        palm_axes=axes,
        wrist_joint=reader.string(palm["wrist_joint"], "palm.wrist_joint")
        if "wrist_joint" in palm
        else None,
        motion=motion,
        fingers=fingers,
        thumb=thumb,
        collision_geoms=geoms,
        exclusions=tuple(exclusions),
        source=source,
    )


def _chain(reader: _DescriptionReader, value: Any, path: str, joints: int, thumb: bool):
    optional = ("collision", "radius_mm", "palmar", "tip_mm")
    optional += ("pulp_mm", "pulp_site") if thumb else ()
    table = reader.table(value, path, ("joints", "bodies"), optional)
    collision = radius = palmar = tip = pulp = pulp_site = None
    if "collision" in table:
        collision = reader.names(table["collision"], join(path, "collision"), 3)
    if "radius_mm" in table:
        raw = table["radius_mm"]
        if not isinstance(raw, list) or len(raw) != 3:
            raise reader.fail(join(path, "radius_mm"), f" = {raw!r}: expected 3 radii (mm)")
        radius = tuple(
            reader.number(r, f"{path}.radius_mm[{i}]", 0.0, 200.0, lo_open=True, unit="mm")
            for i, r in enumerate(raw)
        )
    if collision is None and radius is None:
        raise reader.fail(
            join(path, "collision"), ": missing; give collision (3 geoms) or radius_mm"
        )
    if "palmar" in table:
        raw = table["palmar"]
        if not isinstance(raw, list) or len(raw) != 3:
            raise reader.fail(join(path, "palmar"), f" = {raw!r}: expected 3 directions")
        palmar = tuple(reader.direction(v, f"{path}.palmar[{i}]") for i, v in enumerate(raw))
    if "tip_mm" in table:
        tip = reader.point(table["tip_mm"], join(path, "tip_mm"))
    if thumb:
        if ("pulp_mm" in table) == ("pulp_site" in table):
            raise reader.fail(join(path, "pulp_mm"), ": give exactly one of pulp_mm or pulp_site")
        if "pulp_mm" in table:
            pulp = reader.point(table["pulp_mm"], join(path, "pulp_mm"))
        else:
            pulp_site = reader.string(table["pulp_site"], join(path, "pulp_site"))
    if collision is None and tip is None:
        raise reader.fail(join(path, "tip_mm"), ": missing; radius_mm needs the fingertip")
    return Chain(
        joints=reader.names(table["joints"], join(path, "joints"), joints),
        bodies=reader.names(table["bodies"], join(path, "bodies"), 3),
        collision=collision,
        radius_mm=radius,
        palmar=palmar,
        tip_mm=tip,
        pulp_mm=pulp,
        pulp_site=pulp_site,
    )


def load_description(path: str | Path) -> HandDescription:
    """Read and validate a hand description file."""
    path = Path(path)
    text = read_text(path, "hand description", HandError)
    return parse_description(text, source=str(path), base=path.resolve().parent)


def builtin_names() -> list[str]:
    """The descriptions shipped in ``mjhand/data/hands``."""
    return shipped.names("hands")


def resolve(name_or_path: str | Path) -> HandDescription:
    """A description file, or a shipped one by name (``myohand``; ``child_hand`` is the
    committed ``models/child_hand`` build, or mjhand's default spec built on the fly)."""
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if path.is_dir():
            path = path / DESCRIPTION_FILE
        return load_description(path)
    name = str(name_or_path)
    if name in builtin_names():
        return load_description(shipped.path("hands", name))
    accepted = ", ".join([*builtin_names(), "a .toml file", "a folder with hand.toml"])
    raise HandError(f"--hand {name}: no such file or shipped hand; accepted: {accepted}")


# -- preparing the model -----------------------------------------------------------------


@dataclass
class PreparedHand:
    """A described hand compiled with mjhand's names; see :func:`prepare`."""

    description: HandDescription
    model: mujoco.MjModel
    renamed: dict[str, str] = field(default_factory=dict)
    """source name -> mjhand name, for joints and bodies."""

    @property
    def name(self) -> str:
        return self.description.name

    def home(self) -> np.ndarray:
        return self.model.key_qpos[self.model.key("home").id].copy()

    def sizes_mm(self) -> dict[str, float]:
        """Hand length (wrist to the extended middle fingertip, along the hand's x axis) and
        breadth (across the MCPs, the index and little proximal radii included) [mm]."""
        model = self.model
        data = mujoco.MjData(model)
        q = self.home()
        for f in FINGERS:
            for j in FINGER_JOINTS:
                joint = model.joint(f"{f}_{j}")
                q[joint.qposadr[0]] = np.clip(0.0, *model.jnt_range[joint.id])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        rot, origin = data.body("palm").xmat.reshape(3, 3), data.body("palm").xpos

        def local(point):
            return (point - origin) @ rot

        tip = local(data.site("middle_tip").xpos)
        index = local(data.xanchor[model.joint("index_mcp").id])
        little = local(data.xanchor[model.joint("little_mcp").id])
        r_index = _radius(model, model.body("index_proximal").id)
        r_little = _radius(model, model.body("little_proximal").id)
        breadth = abs(index[1] - little[1]) + r_index + r_little
        return {"length_mm": float(mm_from_m(tip[0])), "breadth_mm": float(mm_from_m(breadth))}


def load_spec(description: HandDescription) -> mujoco.MjSpec:
    """The description's model as an editable ``MjSpec`` (its file, or its loader's)."""
    d = description
    where = f"hand description {d.source}: source"
    if d.model is not None:
        if not d.model.is_file():
            raise HandError(f"{where}.model = {str(d.model)!r}: no such file")
        try:
            return mujoco.MjSpec.from_file(str(d.model))
        except ValueError as exc:
            raise HandError(f"{where}.model {d.model}: does not load: {_one_line(exc)}") from None
    module_name, function_name = d.loader.split(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError:
        hint = f"; install it: {d.install}" if d.install else ""
        raise HandError(
            f"hand {d.name!r} needs the Python module {module_name!r}, not installed{hint}"
        ) from None
    function = getattr(module, function_name, None)
    if not callable(function):
        raise HandError(f"{where}.loader = {d.loader!r}: {module_name} has no {function_name}")
    with _quiet():
        try:
            result = function(*d.args)
        except Exception as exc:  # a third-party loader: any failure is the source's
            raise HandError(
                f"{where}.loader = {d.loader!r} failed: {type(exc).__name__}: {_one_line(exc)}"
            ) from None
    if isinstance(result, tuple) and result:
        result = result[0]
    if not isinstance(result, mujoco.MjSpec):
        raise HandError(
            f"{where}.loader = {d.loader!r} returned {type(result).__name__}; accepted: a "
            "function returning an mujoco.MjSpec (mjhand adds its sites before compiling)"
        )
    return result


def prepare(description: HandDescription) -> PreparedHand:
    """Compile the described hand with mjhand's names, targets and the fixed joints."""
    d = description
    spec = load_spec(d)
    where = f"hand description {d.source}"
    renames = _renames(d)
    _check_names(spec, d, where)
    _rename(spec, renames, where)
    if d.collision_geoms is not None:
        wanted = {renames["geom"].get(g, g) for g in d.collision_geoms}
        for geom in spec.geoms:
            on = geom.name in wanted
            geom.contype, geom.conaffinity = int(on), int(on)
            if on:
                # Renders show what the tests check: the collision geoms, skin-coloured.
                geom.group, geom.material, geom.rgba = 2, "", _SKIN
            elif geom.parent.name == "world":
                geom.material, geom.rgba = "", [0.0, 0.0, 0.0, 0.0]
    for e in d.exclusions:
        a, b = (renames["body"].get(n, n) for n in e.bodies)
        spec.add_exclude(bodyname1=a, bodyname2=b)
    for chain in (*d.fingers.values(), d.thumb):
        for k, body in enumerate(chain.bodies):
            name = renames["body"][body]
            if chain.radius_mm is not None:
                spec.add_numeric(name=f"{name}_radius", data=[m_from_mm(chain.radius_mm[k])])
            if chain.palmar is not None:
                spec.add_numeric(name=f"{name}_palmar", data=list(chain.palmar[k]))
    model = _compile(spec, where)
    if d.motion == "coupled":
        have = {(f, ld) for f, ld, _ in joint_couplings(model)}
        for finger in FINGERS:
            mcp = model.joint(f"{finger}_mcp")
            for j in FINGER_JOINTS[1:]:
                follower = model.joint(f"{finger}_{j}")
                if (follower.qposadr[0], mcp.qposadr[0]) not in have:
                    spec.add_equality(
                        type=mujoco.mjtEq.mjEQ_JOINT,
                        name1=follower.name,
                        name2=mcp.name,
                        data=[0, 1, 0, 0, 0] + [0] * 7,
                    )
        model = _compile(spec, where)
    home = _home(model, d, renames)
    if not _has_palm(model, d):
        frame = _hand_frame(model, home, d, renames)
        spec.body(renames["body"].get(d.palm, d.palm)).add_body(
            name="palm", pos=frame[0], quat=frame[1]
        )
        model = _compile(spec, where)
    _add_targets(spec, model, d, home)
    key = spec.key("home") if "home" in [k.name for k in spec.keys] else None
    if key is None:
        spec.add_key(name="home", qpos=home)
    else:
        key.qpos = home
    model = _compile(spec, where)
    palm = model.body("palm").id
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_kinematics(model, data)
    _add_palm_crease(spec, model, data, palm)
    model = _compile(spec, where)
    if d.collision_geoms is not None:
        model.tendon_rgba[:, 3] = 0.0  # muscle paths hide the contacts in renders
    renamed = {**renames["joint"], **renames["body"]}
    return PreparedHand(d, model, {k: v for k, v in renamed.items() if k != v})


def _renames(d: HandDescription) -> dict[str, dict[str, str]]:
    joints, bodies, geoms = {}, {}, {}
    for finger, chain in d.fingers.items():
        joints.update(zip(chain.joints, (f"{finger}_{j}" for j in FINGER_JOINTS), strict=True))
        bodies.update(zip(chain.bodies, (f"{finger}_{b}" for b in FINGER_LINKS), strict=True))
    joints.update(zip(d.thumb.joints, (f"thumb_{j}" for j in THUMB_JOINTS), strict=True))
    bodies.update(zip(d.thumb.bodies, (f"thumb_{b}" for b in THUMB_LINKS), strict=True))
    for chain in (*d.fingers.values(), d.thumb):
        if chain.collision is not None:
            for body, geom in zip(chain.bodies, chain.collision, strict=True):
                geoms[geom] = f"{bodies[body]}_collision"
    return {"joint": joints, "body": bodies, "geom": geoms}


def _check_names(spec: mujoco.MjSpec, d: HandDescription, where: str) -> None:
    joints = {j.name for j in spec.joints}
    bodies = {b.name for b in spec.bodies}
    geoms = {g.name for g in spec.geoms}
    sites = {s.name for s in spec.sites}

    def need(names, have, path, what):
        for k, name in enumerate(names):
            if name not in have:
                raise HandError(
                    f"{where}: {path}[{k}] = {name!r}: the model has no {what} of that name"
                )

    for finger, chain in d.fingers.items():
        _check_chain(chain, f"fingers.{finger}", need, joints, bodies, geoms)
    _check_chain(d.thumb, "thumb", need, joints, bodies, geoms)
    need(list(d.fixed), joints, "fixed", "joint")
    need([d.palm], bodies, "palm.body", "body")
    if d.wrist_joint is not None:
        need([d.wrist_joint], joints, "palm.wrist_joint", "joint")
    if d.collision_geoms is not None:
        need(d.collision_geoms, geoms, "collision.geoms", "geom")
    for k, e in enumerate(d.exclusions):
        need(e.bodies, bodies, f"collision.exclude[{k}].bodies", "body")
    if d.thumb.pulp_site is not None:
        need([d.thumb.pulp_site], sites, "thumb.pulp_site", "site")
    mapped = [j for c in (*d.fingers.values(), d.thumb) for j in c.joints]
    for joint in d.fixed:
        if joint in mapped:
            raise HandError(f"{where}: fixed.{joint}: a finger or thumb joint; it cannot be fixed")
    for k, joint in enumerate(mapped):
        if mapped.index(joint) != k:
            raise HandError(f"{where}: joint {joint!r} is mapped twice; each joint once")
    by_name = {j.name: j for j in spec.joints}
    for chain, path in [(c, f"fingers.{f}") for f, c in d.fingers.items()] + [(d.thumb, "thumb")]:
        homes = [by_name[j].parent.name for j in chain.joints]
        expected = (
            list(chain.bodies) if len(chain.joints) == 3 else [chain.bodies[0], *chain.bodies]
        )
        for k, (joint, body, want) in enumerate(zip(chain.joints, homes, expected, strict=True)):
            if body != want:
                raise HandError(
                    f"{where}: {path}.joints[{k}] = {joint!r} moves body {body!r}; accepted: a "
                    f"joint of {want!r} ({path}.bodies in order, the thumb's first two on its "
                    "first body)"
                )
            if by_name[joint].type != mujoco.mjtJoint.mjJNT_HINGE:
                raise HandError(f"{where}: {path}.joints[{k}] = {joint!r}: accepted: hinges")


def _check_chain(chain: Chain, path: str, need, joints, bodies, geoms) -> None:
    need(chain.joints, joints, f"{path}.joints", "joint")
    need(chain.bodies, bodies, f"{path}.bodies", "body")
    if chain.collision is not None:
        need(chain.collision, geoms, f"{path}.collision", "geom")


def _rename(spec: mujoco.MjSpec, renames: dict[str, dict[str, str]], where: str) -> None:
    """Rename joints, bodies and geoms, and every reference to them."""
    changed = {k: {o: n for o, n in m.items() if o != n} for k, m in renames.items()}
    fixed_tendons = _fixed_tendons(spec, changed["joint"], changed["geom"], where)
    kinds = {"joint": spec.joints, "body": spec.bodies, "geom": spec.geoms}
    for kind, mapping in renames.items():
        elements = {e.name: e for e in kinds[kind]}
        for old, new in mapping.items():
            if new != old and new in elements and new not in mapping:
                raise HandError(
                    f"{where}: the model already has a {kind} named {new!r} that the "
                    f"description does not map; mjhand needs that name for {old!r}"
                )
        # Through temporary names, so that a mapping may swap two names.
        moved = {old: new for old, new in mapping.items() if old != new}
        for k, old in enumerate(moved):
            elements[old].name = f"__mjhand_{kind}_{k}"
        for old, new in moved.items():
            elements[old].name = new
    joint, body = renames["joint"], renames["body"]
    for e in spec.excludes:
        e.bodyname1 = body.get(e.bodyname1, e.bodyname1)
        e.bodyname2 = body.get(e.bodyname2, e.bodyname2)
    for e in spec.equalities:
        mapping = joint if e.type == mujoco.mjtEq.mjEQ_JOINT else body
        e.name1 = mapping.get(e.name1, e.name1)
        e.name2 = mapping.get(e.name2, e.name2)
    for a in spec.actuators:
        mapping = {mujoco.mjtTrn.mjTRN_JOINT: joint, mujoco.mjtTrn.mjTRN_BODY: body}
        a.target = mapping.get(a.trntype, {}).get(a.target, a.target)
    _restore_tendons(spec, fixed_tendons)
    for s in spec.sensors:
        for attr, kind in (("objname", "objtype"), ("refname", "reftype")):
            mapping = {mujoco.mjtObj.mjOBJ_JOINT: joint, mujoco.mjtObj.mjOBJ_BODY: body}.get(
                getattr(s, kind), {}
            )
            setattr(s, attr, mapping.get(getattr(s, attr), getattr(s, attr)))


def _fixed_tendons(spec: mujoco.MjSpec, joints: dict, geoms: dict, where: str) -> list:
    """Fixed tendons over renamed joints, taken out to be rebuilt (a wrap's target has no
    setter); a spatial tendon over a renamed geom is refused."""
    out = []
    for t in list(spec.tendons):
        wraps = [(w.type, w.target.name if w.target is not None else "", w.coef) for w in t.path]
        if any(kind != mujoco.mjtWrap.mjWRAP_JOINT for kind, _, _ in wraps):
            if any(name in geoms for _, name, _ in wraps):
                raise HandError(f"{where}: tendon {t.name!r} wraps a renamed collision geom")
            continue
        if not any(name in joints for _, name, _ in wraps):
            continue
        attrs = {
            a: getattr(t, a)
            for a in dir(t)
            if not a.startswith("_")
            and a not in ("path", "id", "signature", "info", "default", "compiler")
            and not callable(getattr(t, a))
        }
        out.append((attrs, [(joints.get(n, n), c) for _, n, c in wraps]))
        spec.delete(t)
    return out


def _restore_tendons(spec: mujoco.MjSpec, tendons: list) -> None:
    for attrs, wraps in tendons:
        t = spec.add_tendon()
        for a, v in attrs.items():
            try:
                setattr(t, a, v)
            except (AttributeError, TypeError):
                pass
        for name, coef in wraps:
            t.wrap_joint(name, coef)


def _compile(spec: mujoco.MjSpec, where: str) -> mujoco.MjModel:
    try:
        with _quiet():
            return spec.compile()
    except ValueError as exc:
        raise HandError(f"{where}: the model does not compile: {_one_line(exc)}") from None


@contextlib.contextmanager
def _quiet():
    """No MuJoCo warning while a loader builds or a spec compiles (myo-sim's "Attaching a
    spec with an empty prefix" on every compile, through Python warnings, absl logging and
    MuJoCo's own handler)."""
    logger = logging.getLogger("absl")
    level = logger.level
    handler = mujoco.get_mju_user_warning()
    logger.setLevel(logging.ERROR)
    # Else MuJoCo prints it and appends it to MUJOCO_LOG.TXT in the working folder.
    mujoco.set_mju_user_warning(_ignore)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            yield
    finally:
        mujoco.set_mju_user_warning(handler)
        logger.setLevel(level)


def _ignore(message: str) -> None:
    pass


def _one_line(exc: Exception) -> str:
    return " ".join(str(exc).split())


def _home(model: mujoco.MjModel, d: HandDescription, renames) -> np.ndarray:
    """The model's ``home`` (or qpos0), the fixed joints at their values, couplings applied,
    every hinge inside its range."""
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    q = model.key_qpos[key].copy() if key >= 0 else model.qpos0.copy()
    for joint, value in d.fixed.items():
        j = model.joint(joint)
        lo, hi = model.jnt_range[j.id]
        v = float(rad_from_deg(value))
        if model.jnt_limited[j.id] and not lo - 1e-9 <= v <= hi + 1e-9:
            raise HandError(
                f"hand description {d.source}: fixed.{joint} = {value:g}: out of the joint's "
                f"range; accepted: {deg_from_rad(lo):.4g} .. {deg_from_rad(hi):.4g} deg"
            )
        q[j.qposadr[0]] = v
    for j in range(model.njnt):
        if model.jnt_type[j] == int(mujoco.mjtJoint.mjJNT_HINGE) and model.jnt_limited[j]:
            adr = model.jnt_qposadr[j]
            q[adr] = np.clip(q[adr], *model.jnt_range[j])
    for follower, leader, ratio in joint_couplings(model):
        q[follower] = ratio * q[leader]
    return q


def _has_palm(model: mujoco.MjModel, d: HandDescription) -> bool:
    if d.palm == "palm":
        return True
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "palm") >= 0:
        raise HandError(
            f"hand description {d.source}: palm.body = {d.palm!r}, but the model has another "
            "body named 'palm'; mjhand needs that name for the hand frame"
        )
    return False


def _hand_frame(model, home, d: HandDescription, renames) -> tuple[np.ndarray, np.ndarray]:
    """The hand frame in the palm body's frame: origin at the wrist (the wrist joint, else the
    palm body's origin); x toward the middle MCP, y toward the thumb side across the index and
    little MCPs (or the description's palm.x, palm.y), made orthonormal; z = x * y (dorsal:
    the palmar side is -z)."""
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_kinematics(model, data)
    body = model.body(renames["body"].get(d.palm, d.palm)).id
    rot, pos = data.xmat[body].reshape(3, 3), data.xpos[body]

    def local(p):
        return (p - pos) @ rot

    anchor = {f: local(data.xanchor[model.joint(f"{f}_mcp").id]) for f in FINGERS}
    origin = np.zeros(3)
    if d.wrist_joint is not None:
        origin = local(data.xanchor[model.joint(d.wrist_joint).id])
    if d.palm_axes is not None:
        x, y = (np.array(v, dtype=float) for v in d.palm_axes)
        x /= np.linalg.norm(x)
    else:
        x = anchor["middle"] - origin
        x /= np.linalg.norm(x)
        y = anchor["index"] - anchor["little"]
        if d.side == "left":
            y = -y
    y = y - (y @ x) * x
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([x, y, z]).ravel())
    return origin, quat


def _radius(model: mujoco.MjModel, body: int) -> float:
    from mjhand.metrics.targets import link_radius

    return link_radius(model, body)


def _anchor_in(model: mujoco.MjModel, joint: int, body: int) -> np.ndarray:
    """A joint's anchor in the frame of ``body`` (its own body or that body's parent)."""
    own = int(model.jnt_bodyid[joint])
    if own == body:
        return model.jnt_pos[joint].copy()
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.body_quat[own])
    return model.body_pos[own] + rot.reshape(3, 3) @ model.jnt_pos[joint]


def _distal_cap(model: mujoco.MjModel, body: int, anchor: np.ndarray, chain: Chain, where: str):
    """(end-cap centre, unit link direction) of a distal link in its body frame."""
    if chain.tip_mm is not None:
        tip = m_from_mm(np.array(chain.tip_mm))
        link = (tip - anchor) / np.linalg.norm(tip - anchor)
        return tip - _radius(model, body) * link, link
    geom = model.geom(f"{model.body(body).name}_collision")
    if int(model.geom_type[geom.id]) not in _CAPSULES:
        raise HandError(
            f"{where}: {geom.name!r} is not a capsule; give tip_mm to place the fingertip"
        )
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.geom_quat[geom.id])
    axis = rot.reshape(3, 3)[:, 2]
    ends = [model.geom_pos[geom.id] + s * model.geom_size[geom.id, 1] * axis for s in (-1, 1)]
    cap = max(ends, key=lambda e: float(np.linalg.norm(e - anchor)))
    return cap, (cap - anchor) / np.linalg.norm(cap - anchor)


def _link_of(model, bodies: list[int], joints: list[int], k: int) -> np.ndarray:
    """Unit direction of link k (0 proximal, 1 middle) of a finger: joint k to joint k + 1."""
    a = model.jnt_pos[joints[k]]
    b = _anchor_in(model, joints[k + 1], bodies[k])
    return (b - a) / np.linalg.norm(b - a)


def _surface(model: mujoco.MjModel, body: int, point: np.ndarray, direction: np.ndarray) -> float:
    """How far from ``point`` (body frame), along the unit ``direction``, the link's surface
    lies [m]: its collision capsule's radius plus the offset of the capsule's axis (at its
    point nearest ``point``) along ``direction``; the link's radius when it has no capsule.
    Rounded to a picometre (as the sites)."""
    radius = _radius(model, body)
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{model.body(body).name}_collision")
    numeric = mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_NUMERIC, f"{model.body(body).name}_radius"
    )
    if geom < 0 or numeric >= 0 or int(model.geom_type[geom]) not in _CAPSULES:
        return radius
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.geom_quat[geom])
    axis = rot.reshape(3, 3)[:, 2]
    centre, half = model.geom_pos[geom], model.geom_size[geom, 1]
    nearest = centre + np.clip((point - centre) @ axis, -half, half) * axis
    return float(np.round(radius + (nearest - point) @ direction, 12)) + 0.0


def _palmar(model: mujoco.MjModel, joint: int, link: np.ndarray, body: int) -> np.ndarray:
    given = numeric_field(model, f"{model.body(body).name}_palmar", 3)
    palmar = np.cross(model.jnt_axis[joint], link) if given is None else given
    return palmar / np.linalg.norm(palmar)


def _set_site(spec: mujoco.MjSpec, body: str, name: str, pos: np.ndarray) -> None:
    """Place a site, rounded to a picometre: the frame arithmetic's noise (1e-17 m) does not
    show, and mjhand's own hands get their sites back bit for bit."""
    pos = np.round(np.asarray(pos, dtype=float), 12) + 0.0
    site = next((s for s in spec.sites if s.name == name), None)
    if site is not None and site.parent.name == body:
        site.pos = pos
        return
    if site is not None:
        spec.delete(site)
    spec.body(body).add_site(name=name, pos=pos, group=4, size=[0.0015, 0, 0])


def _add_targets(spec: mujoco.MjSpec, model: mujoco.MjModel, d: HandDescription, home) -> None:
    """Pulp, MCP and fingertip targets, fingertips and the index's lateral targets."""
    where = f"hand description {d.source}"
    for finger in FINGERS:
        chain = d.fingers[finger]
        bodies = [model.body(f"{finger}_{b}").id for b in FINGER_LINKS]
        joints = [model.joint(f"{finger}_{j}").id for j in FINGER_JOINTS]
        mcp = model.jnt_pos[joints[0]].copy()
        pip = _anchor_in(model, joints[1], bodies[0])
        link = (pip - mcp) / np.linalg.norm(pip - mcp)
        palmar = _palmar(model, joints[0], link, bodies[0])
        r = [_radius(model, b) for b in bodies]
        r_mcp = _surface(model, bodies[0], mcp, palmar)
        _set_site(spec, f"{finger}_proximal", f"{finger}_mcp_target", mcp + palmar * r_mcp)
        dip = _anchor_in(model, joints[2], bodies[1])
        own = model.jnt_pos[joints[1]]
        cap, link_d = _distal_cap(model, bodies[2], model.jnt_pos[joints[2]], chain, where)
        palmar_d = _palmar(model, joints[2], link_d, bodies[2])
        link_m = (dip - own) / np.linalg.norm(dip - own)
        palmar_m = _palmar(model, joints[1], link_m, bodies[1])
        # The creases' radii: each link's palmar surface from the joint axis (a capsule off
        # the joint axis moves it); mjhand.targets reads them as <joint>_radii.
        for k, palmar_k in ((1, palmar_m), (2, palmar_d)):
            joint = joints[k]
            before = _anchor_in(model, joint, bodies[k - 1])
            palmar_before = _palmar(
                model, joints[k - 1], _link_of(model, bodies, joints, k - 1), bodies[k - 1]
            )
            radii = [
                _surface(model, bodies[k - 1], before, palmar_before),
                _surface(model, bodies[k], model.jnt_pos[joint], palmar_k),
            ]
            if radii != [r[k - 1], r[k]]:
                spec.add_numeric(name=f"{model.joint(joint).name}_radii", data=radii)
        _set_site(spec, f"{finger}_distal", f"{finger}_tip_target", cap + palmar_d * r[2])
        _set_site(spec, f"{finger}_distal", f"{finger}_tip", cap + r[2] * link_d)
        if finger == "index":
            sign = 1.0 if d.side == "right" else -1.0
            lateral_m = sign * np.cross(link_m, palmar_m)
            middle = own + np.linalg.norm(dip - own) / 2 * link_m
            middle = middle + lateral_m * _surface(model, bodies[1], middle, lateral_m)
            _set_site(spec, "index_middle", "index_middle_lateral_target", middle)
            base = model.jnt_pos[joints[2]]
            lateral_d = sign * np.cross(link_d, palmar_d)
            distal = base + (cap - base) / 2
            distal = distal + lateral_d * _surface(model, bodies[2], distal, lateral_d)
            _set_site(spec, "index_distal", "index_distal_lateral_target", distal)
    thumb = model.body("thumb_distal").id
    ip = model.joint("thumb_ip").id
    cap, link = _distal_cap(model, thumb, model.jnt_pos[ip], d.thumb, where)
    _set_site(spec, "thumb_distal", "thumb_tip", cap + _radius(model, thumb) * link)
    if d.thumb.pulp_mm is not None:
        _set_site(spec, "thumb_distal", "thumb_pulp", m_from_mm(np.array(d.thumb.pulp_mm)))
    elif d.thumb.pulp_site != "thumb_pulp":
        site = model.site(d.thumb.pulp_site)
        if model.site_bodyid[site.id] != thumb:
            raise HandError(
                f"{where}: thumb.pulp_site = {d.thumb.pulp_site!r} is not on the thumb's "
                "distal body"
            )
        _set_site(spec, "thumb_distal", "thumb_pulp", model.site_pos[site.id].copy())


def _add_palm_crease(spec, model, data, palm: int) -> None:
    """Kapandji position 10 on the palm's palmar surface (see the module docstring)."""
    from mjhand.metrics.ik import palm_bodies

    rot, origin = data.xmat[palm].reshape(3, 3), data.xpos[palm]
    ring = (data.xanchor[model.joint("ring_mcp").id] - origin) @ rot
    little = (data.xanchor[model.joint("little_mcp").id] - origin) @ rot
    r_little = _radius(model, model.body("little_proximal").id)
    point = np.array([little[0] - 2 * r_little, (ring[1] + little[1]) / 2.0, 0.0])
    # A ray from far on the palmar side (-z) toward +z; the first palm geom it meets.
    start = origin + rot @ (point - np.array([0.0, 0.0, 0.5]))
    direction = rot[:, 2].copy()
    bodies = palm_bodies(model)
    best = np.inf
    for g in range(model.ngeom):
        if model.geom_bodyid[g] not in bodies:
            continue
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        hit = mujoco.mju_rayGeom(
            data.geom_xpos[g],
            data.geom_xmat[g],
            model.geom_size[g],
            start,
            direction,
            int(model.geom_type[g]),
        )
        if hit >= 0:
            best = min(best, hit)
    if not np.isfinite(best):
        raise HandError(
            f"{model.body(palm).name}: no palm collision geom under the distal palmar crease "
            f"({', '.join(f'{v * 1e3:.1f}' for v in point[:2])} mm in the hand frame)"
        )
    point[2] = best - 0.5
    body = model.body(palm).name
    _set_site(spec, body, "palm_crease_target", point)


def prepared(name_or_path: str | Path) -> PreparedHand:
    """:func:`resolve` then :func:`prepare`."""
    return prepare(resolve(name_or_path))


def spec_model(spec: str = "child_hand") -> mujoco.MjSpec:
    """The scene of one of mjhand's own hands as an ``MjSpec``: a built-in spec's name or a
    spec TOML (the loader of the shipped ``child_hand`` description)."""
    from mjhand.model import HAND_FILE, build_model
    from mjhand.spec import builtin_spec, builtin_spec_names, load_spec

    hand = build_model(builtin_spec(spec) if spec in builtin_spec_names() else load_spec(spec))
    return mujoco.MjSpec.from_string(hand.scene_xml, include={HAND_FILE: hand.hand_xml.encode()})


def description_text(name: str, model_file: str | None = None) -> str:
    """The description of one of mjhand's own hands, whose names map onto themselves: its
    model file (``mjhand build`` writes ``scene.xml`` beside it), else the built-in spec
    ``name`` built on the fly."""
    source = (
        [f'model = "{model_file}"']
        if model_file
        else [
            'loader = "mjhand.hand:spec_model"',
            f'args = ["{name}"]',
        ]
    )
    lines = [
        f"# The hand description of {name}: mjhand's own names map onto themselves, so the",
        "# tests read it as they read the model (mjhand kapandji --hand, mjhand compare).",
        f'name = "{name}"',
        'side = "right"',
        "",
        "[source]",
        *source,
        "",
        "[palm]",
        'body = "palm"',
        "",
        "[fingers]",
        'motion = "coupled"',
    ]
    for f in FINGERS:
        lines += [
            "",
            f"[fingers.{f}]",
            "joints = [" + ", ".join(f'"{f}_{j}"' for j in FINGER_JOINTS) + "]",
            "bodies = [" + ", ".join(f'"{f}_{b}"' for b in FINGER_LINKS) + "]",
            "collision = [" + ", ".join(f'"{f}_{b}_collision"' for b in FINGER_LINKS) + "]",
        ]
    lines += [
        "",
        "[thumb]",
        "joints = [" + ", ".join(f'"thumb_{j}"' for j in THUMB_JOINTS) + "]",
        "bodies = [" + ", ".join(f'"thumb_{b}"' for b in THUMB_LINKS) + "]",
        "collision = [" + ", ".join(f'"thumb_{b}_collision"' for b in THUMB_LINKS) + "]",
        'pulp_site = "thumb_pulp"',
        "",
    ]
    return "\n".join(lines)
