"""Hand descriptions: the same tests on any MuJoCo hand, mjhand's own or not.

mjhand's tests (Kapandji, TOI, gestures) read a model through mjhand's names
(``index_mcp``, ``thumb_distal``, ``thumb_pulp``, ...). A hand description is a TOML file that
maps any MJCF hand onto those names (see ``mjhand/data/hands/myohand.toml``):

    name = "myohand"
    side = "right"                     # the thumb is on the hand frame's +y (right) or -y side
    [source]                           # an MJCF file or a model folder (relative to
    model = "hand.xml"                 # this file) ...
    # ... or a named loader (mjhand.hand.loaders: shipped, or an installed package's
    # mjhand.hands entry point) returning an mujoco.MjSpec, and its arguments
    # loader = "myo_sim"
    # args = ["myohand"]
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
    bodies = ["firstmc_r", "proximal_thumb_r", "distal_thumb_r"]   # metacarpal, prox., distal
    collision = [...]
    # A chain's links may sit on a path of other bodies (a finger's knuckle, a thumb of five
    # bodies): each mapped joint lies between the link before it and its own link (the
    # thumb's CMC two between the palm and the metacarpal link), in order, and every other
    # joint on the path from the palm to the distal link is held in [fixed].
    pulp_mm = [x, y, z]                # the pulp in the distal body frame, or
    # pulp_site = "thumb_pulp"         # a site of the model
    [couplings]                        # optional: the model's own coupling tendons, held
    tendons = ["T_FFJ1c"]              # at the middle of their range (its equalities are
                                       # always kept)
    [collision]
    geoms = [...]                      # the geoms that collide; omitted: the model's own
    exclude = [{ bodies = ["a", "b"], reason = "why they may overlap" }]

The description's types, its TOML reader (the project's one reader,
:class:`mjhand.config.Reader`) and where a description is found (:func:`resolve`: a file,
a folder with ``hand.toml`` or a shipped hand). :func:`mjhand.hand.preparation.prepare`
compiles the described hand under mjhand's names. Every error is one line naming the file,
the field, the value and what is accepted (:class:`HandError`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.errors import HandError
from mjhand.hand.loaders import check_loader
from mjhand.names import FINGERS

MOTIONS = ("coupled", "free")
SIDES = ("right", "left")
DESCRIPTION_FILE = "hand.toml"
"""The description ``mjhand build`` writes beside ``hand.xml``."""
MODEL_FOLDER_FILE = "scene.xml"
"""The MJCF file of a model folder named as ``source.model`` (a Menagerie folder's, and the
one ``mjhand build`` writes)."""

_MAX_MM = 1000.0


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
    """A loader's name (:mod:`mjhand.hand.loaders`), checked to be one."""
    args: tuple[Any, ...]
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
    coupling_tendons: tuple[str, ...] = ()
    """The model's own coupling tendons (fixed, over two joints of one chain) that mjhand
    holds at the middle of their range, as the model's limits hold them loosely."""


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
        ("side", "fixed", "collision", "couplings"),
    )
    name = reader.string(top["name"], "name", r"[A-Za-z0-9_][A-Za-z0-9_.-]*")
    side = reader.string(top.get("side", "right"), "side")
    if side not in SIDES:
        raise reader.fail("side", f" = {side!r}: accepted: {', '.join(SIDES)}")
    model, loader, args = _source(reader, top["source"], base)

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
    couplings = reader.table(top.get("couplings", {}), "couplings", (), ("tendons",))
    tendons: tuple[str, ...] = ()
    if "tendons" in couplings:
        tendons = reader.names(couplings["tendons"], "couplings.tendons")
    return HandDescription(
        name=name,
        side=side,
        model=model,
        loader=loader,
        args=args,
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
        coupling_tendons=tendons,
    )


def _source(reader: _DescriptionReader, value: Any, base: Path | None):
    """``[source]``: an MJCF file or model folder, or a loader's name and its arguments. A
    loader that is not a name mjhand knows is refused here, before anything is imported."""
    src = reader.table(value, "source", (), ("model", "loader", "args"))
    if ("model" in src) == ("loader" in src):
        raise reader.fail(
            "source", ": give exactly one of model (an MJCF file or model folder) or loader"
        )
    args = src.get("args", [])
    if not isinstance(args, list) or not all(
        isinstance(a, str | int | float) and not isinstance(a, bool) for a in args
    ):
        raise reader.fail("source.args", f" = {args!r}: expected a list of strings and numbers")
    if "model" in src:
        if args:
            raise reader.fail("source.args", ": accepted only with source.loader")
        model = Path(reader.string(src["model"], "source.model"))
        if not model.is_absolute():
            model = (base or Path.cwd()) / model
        return (model / MODEL_FOLDER_FILE if model.is_dir() else model), None, ()
    loader = reader.string(src["loader"], "source.loader")
    refused = check_loader(loader)
    if refused is not None:
        raise reader.fail("source.loader", f" = {loader!r}: {refused}")
    return None, loader, tuple(args)


def _chain(reader: _DescriptionReader, value: Any, path: str, joints: int, thumb: bool):
    optional: tuple[str, ...] = ("collision", "radius_mm", "palmar", "tip_mm")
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
