"""Hand specification: the proportions a designer gives mjhand, in the paper's units.

A spec is a TOML file (see ``mjhand/specs/child_hand.toml``, the built-in default) that
:func:`load_spec` reads into a frozen :class:`HandSpec`. Lengths are in [mm], angles in
[deg], densities in [kg/m^3], masses in [g], torques in [N m]; :mod:`mjhand.units` turns them
into SI where the model is built. Every validation error is a :class:`SpecError` whose one-line
message names the file, the field path, the value and what is accepted.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.errors import MjhandError, SpecError
from mjhand.names import (
    ACTUATOR_NAMES,
    FINGER_JOINTS,
    FINGER_LINKS,
    FINGERS,
    THUMB_JOINTS,
    THUMB_LINKS,
)

DEFAULT_SPEC = "child_hand"

# Sanity bounds: they catch unit slips (metres typed as millimetres) and typos, not designs.
_MAX_LENGTH_MM = 1000.0
_MAX_DENSITY = 25000.0


class Range(NamedTuple):
    """A closed joint range in [deg]."""

    lo: float
    hi: float


class FingerLinks(NamedTuple):
    proximal: float
    middle: float
    distal: float


class FingerRanges(NamedTuple):
    mcp: Range
    pip: Range
    dip: Range


class FingerCoupling(NamedTuple):
    """Transmission ratios: q_pip = pip * q_mcp, q_dip = dip * q_mcp."""

    pip: float
    dip: float


class ThumbLinks(NamedTuple):
    metacarpal: float
    proximal: float
    distal: float


class ThumbRanges(NamedTuple):
    cmc_abd: Range
    cmc_flex: Range
    mcp: Range
    ip: Range


class ThumbAxes(NamedTuple):
    """Unit joint axes in the thumb base frame at the zero pose."""

    cmc_abd: tuple[float, float, float]
    cmc_flex: tuple[float, float, float]
    mcp: tuple[float, float, float]
    ip: tuple[float, float, float]


@dataclass(frozen=True)
class FingerSpec:
    """One finger: 3 parallel hinges (MCP, PIP, DIP) coupled to the MCP.

    Attributes:
        name: one of ``index, middle, ring, little``.
        base_mm: MCP joint position in the hand frame [mm].
        orientation_deg: rotation of the finger base about the hand z axis [deg].
        length_mm: link lengths joint to joint; the distal one joint to fingertip [mm].
        width_mm: link widths, the diameters of their collision capsules [mm].
        range_deg: joint ranges [deg].
        coupling: PIP and DIP transmission ratios to the MCP.
    """

    name: str
    base_mm: tuple[float, float, float]
    orientation_deg: float
    length_mm: FingerLinks
    width_mm: FingerLinks
    range_deg: FingerRanges
    coupling: FingerCoupling


@dataclass(frozen=True)
class ThumbSpec:
    """The thumb: 4 joints, 3 DoFs (CMC abduction and flexion, MCP with the IP coupled).

    Attributes:
        base_mm: CMC joint position in the hand frame [mm].
        theta_z_deg: rotation of the thumb base about the hand z axis [deg].
        length_mm: metacarpal, proximal and distal lengths (distal: joint to tip) [mm].
        width_mm: link widths [mm].
        range_deg: joint ranges [deg].
        coupling_ip: IP transmission ratio to the MCP (through a tendon).
        axis: joint axes in the thumb base frame at the zero pose (unit vectors).
        pulp_deg: where the thumb's contact point (its pulp) sits on the distal end cap:
            the angle from the cap's palmar side toward the tip [deg] (0: the middle of the
            pad's side, 90: the very tip).
    """

    base_mm: tuple[float, float, float]
    theta_z_deg: float
    length_mm: ThumbLinks
    width_mm: ThumbLinks
    range_deg: ThumbRanges
    coupling_ip: float
    axis: ThumbAxes
    pulp_deg: float


@dataclass(frozen=True)
class PalmSpec:
    """Palm shape.

    Attributes:
        clearance_mm: gap between the palmar face and the plane where the fully flexed
            fingertips land [mm].
        dorsal_mm: height of the dorsal face above the finger base plane z = 0 [mm].
    """

    clearance_mm: float
    dorsal_mm: float


@dataclass(frozen=True)
class MaterialSpec:
    """Densities [kg/m^3] and lumped masses [g]."""

    link_density_kg_m3: float
    palm_density_kg_m3: float
    electronics_mass_g: float


@dataclass(frozen=True)
class ActuatorSpec:
    """Motors: one per DoF, carried in the palm.

    Attributes:
        mass_g: mass of one motor [g].
        force_limit_nm: torque limit per actuator [N m], keyed by actuator name.
        kp_nm_per_rad: position servo stiffness [N m / rad].
    """

    mass_g: float
    force_limit_nm: Mapping[str, float]
    kp_nm_per_rad: float


@dataclass(frozen=True)
class JointSpec:
    """Joint dynamics shared by all 16 hinges."""

    armature_kg_m2: float
    damping_nms_per_rad: float


@dataclass(frozen=True)
class HandSpec:
    """A whole hand. ``source`` says where it was read from (a path or the built-in name)."""

    name: str
    description: str
    fingers: tuple[FingerSpec, ...]
    thumb: ThumbSpec
    palm: PalmSpec
    materials: MaterialSpec
    actuators: ActuatorSpec
    joints: JointSpec
    source: str

    def finger(self, name: str) -> FingerSpec:
        """The finger called ``name``."""
        for finger in self.fingers:
            if finger.name == name:
                return finger
        raise SpecError(f"finger {name!r} does not exist; accepted: {', '.join(FINGERS)}")

    def with_thumb_base(
        self, x_mm: float, y_mm: float, z_mm: float, theta_z_deg: float
    ) -> HandSpec:
        """The same hand with another thumb base [mm] and orientation [deg]."""
        values = {"x": x_mm, "y": y_mm, "z": z_mm, "theta_z": theta_z_deg}
        for key, value in values.items():
            if not (isinstance(value, int | float) and math.isfinite(value)):
                raise SpecError(f"thumb base {key} = {value!r}: expected a finite number")
        if abs(theta_z_deg) > 180.0:
            raise SpecError(f"thumb base theta_z = {theta_z_deg!r}: accepted -180..180 deg")
        for key in ("x", "y", "z"):
            if abs(values[key]) > _MAX_LENGTH_MM:
                raise SpecError(
                    f"thumb base {key} = {values[key]!r}: accepted -{_MAX_LENGTH_MM:g}.."
                    f"{_MAX_LENGTH_MM:g} mm"
                )
        thumb = dataclasses.replace(
            self.thumb, base_mm=(float(x_mm), float(y_mm), float(z_mm)), theta_z_deg=theta_z_deg
        )
        return dataclasses.replace(self, thumb=thumb)


# --------------------------------------------------------------------------------------
# Loading


def default_spec() -> HandSpec:
    """The built-in child hand (thumb base (12, 2, -5) mm, 45 deg)."""
    return builtin_spec(DEFAULT_SPEC)


def builtin_spec(name: str) -> HandSpec:
    """A spec shipped inside the package, by name."""
    available = builtin_spec_names()
    if name not in available:
        raise SpecError(f"built-in spec {name!r} does not exist; available: {', '.join(available)}")
    text = shipped.read("specs", name)
    return parse_spec(text, source=f"{name} (built-in)")


def builtin_spec_names() -> list[str]:
    """Names of the specs shipped inside the package."""
    return shipped.names("specs")


def spec_text(spec: HandSpec) -> str:
    """TOML that reads back to ``spec``: the text it was read from (comments and all) when
    it is still that file's spec, else :func:`spec_toml` (e.g. after ``with_thumb_base``)."""
    try:
        if spec.source.endswith(" (built-in)"):
            name = spec.source[: -len(" (built-in)")]
            text = shipped.read("specs", name)
        else:
            text = Path(spec.source).read_text(encoding="utf-8")
        if parse_spec(text, spec.source) == spec:
            return text
    except (OSError, MjhandError):
        pass
    return spec_toml(spec, [f"Derived from {spec.source}."])


def _num(value: float) -> str:
    value = float(value)
    if value == int(value) and abs(value) < 1e15:
        return f"{value:.1f}"
    return repr(value)


def _str(value: str) -> str:
    return json.dumps(value, ensure_ascii=False)


def _inline(table: Mapping[str, Any]) -> str:
    items = []
    for key, value in table.items():
        if isinstance(value, tuple | list):
            items.append(f"{key} = [{', '.join(_num(v) for v in value)}]")
        else:
            items.append(f"{key} = {_num(value)}")
    return "{ " + ", ".join(items) + " }"


def spec_toml(spec: HandSpec, comments: Sequence[str] = ()) -> str:
    """A spec file ``parse_spec`` reads back to ``spec``."""
    out = [f"# {line}".rstrip() for line in comments]
    out += ["", f"name = {_str(spec.name)}", f"description = {_str(spec.description)}", ""]
    for f in spec.fingers:
        out += [
            "[[fingers]]",
            f"name = {_str(f.name)}",
            f"base_mm = [{', '.join(_num(v) for v in f.base_mm)}]",
            f"orientation_deg = {_num(f.orientation_deg)}",
            f"length_mm = {_inline(f.length_mm._asdict())}",
            f"width_mm = {_inline(f.width_mm._asdict())}",
            f"range_deg = {_inline({j: tuple(r) for j, r in f.range_deg._asdict().items()})}",
            f"coupling = {_inline(f.coupling._asdict())}",
            "",
        ]
    t = spec.thumb
    out += [
        "[thumb]",
        f"base_mm = [{', '.join(_num(v) for v in t.base_mm)}]",
        f"theta_z_deg = {_num(t.theta_z_deg)}",
        f"length_mm = {_inline(dict(zip(THUMB_LINKS, t.length_mm, strict=True)))}",
        f"width_mm = {_inline(dict(zip(THUMB_LINKS, t.width_mm, strict=True)))}",
        "range_deg = "
        + _inline({j: tuple(r) for j, r in zip(THUMB_JOINTS, t.range_deg, strict=True)}),
        f"coupling = {_inline({'ip': t.coupling_ip})}",
        f"axis = {_inline(dict(zip(THUMB_JOINTS, t.axis, strict=True)))}",
        f"pulp_deg = {_num(t.pulp_deg)}",
        "",
        "[palm]",
        f"clearance_mm = {_num(spec.palm.clearance_mm)}",
        f"dorsal_mm = {_num(spec.palm.dorsal_mm)}",
        "",
        "[materials]",
        f"link_density_kg_m3 = {_num(spec.materials.link_density_kg_m3)}",
        f"palm_density_kg_m3 = {_num(spec.materials.palm_density_kg_m3)}",
        f"electronics_mass_g = {_num(spec.materials.electronics_mass_g)}",
        "",
        "[actuators]",
        f"mass_g = {_num(spec.actuators.mass_g)}",
        f"force_limit_nm = {_inline(dict(spec.actuators.force_limit_nm))}",
        f"kp_nm_per_rad = {_num(spec.actuators.kp_nm_per_rad)}",
        "",
        "[joints]",
        f"armature_kg_m2 = {_num(spec.joints.armature_kg_m2)}",
        f"damping_nms_per_rad = {_num(spec.joints.damping_nms_per_rad)}",
    ]
    return "\n".join(out) + "\n"


def load_spec(path: str | Path) -> HandSpec:
    """Read and validate a spec file."""
    return parse_spec(read_text(path, "spec", SpecError), source=str(path))


def parse_spec(text: str, source: str = "<string>") -> HandSpec:
    """Validate the TOML ``text`` of a spec; ``source`` names it in error messages."""
    reader = SpecReader(source)
    return reader.hand(reader.loads(text))


class SpecReader(Reader):
    """Validates the parsed TOML tree of a spec, naming each field by its path."""

    what = "spec"
    error = SpecError

    def joint_range(self, value: Any, path: str) -> Range:
        lo, hi = self.vector(value, path, 2, 180.0, "deg")
        if lo >= hi:
            raise self.fail(path, f" = {value!r}: min >= max; accepted: [min, max] with min < max")
        return Range(lo, hi)

    def links(self, value: Any, path: str, names: tuple, what: str) -> tuple[float, ...]:
        table = self.table(value, path, names)
        return tuple(
            self.number(table[n], join(path, n), 0.0, _MAX_LENGTH_MM, lo_open=True, unit=what)
            for n in names
        )

    # The spec's sections ------------------------------------------------------------

    def hand(self, data: dict) -> HandSpec:
        required = ("name", "fingers", "thumb", "palm", "materials", "actuators", "joints")
        self.table(data, "", required, ("description",))
        fingers = self.fingers(data["fingers"])
        return HandSpec(
            name=self.string(data["name"], "name", r"[A-Za-z][A-Za-z0-9_]*"),
            description=self.string(data.get("description", ""), "description"),
            fingers=fingers,
            thumb=self.thumb(data["thumb"]),
            palm=self.palm(data["palm"]),
            materials=self.materials(data["materials"]),
            actuators=self.actuators(data["actuators"]),
            joints=self.joint_dynamics(data["joints"]),
            source=self.source,
        )

    def fingers(self, value: Any) -> tuple[FingerSpec, ...]:
        if not isinstance(value, list):
            raise self.fail("fingers", f" = {value!r}: expected an array of [[fingers]] tables")
        by_name: dict[str, FingerSpec] = {}
        for i, item in enumerate(value):
            finger = self.finger(item, f"fingers[{i}]")
            if finger.name in by_name:
                raise self.fail(
                    f"fingers[{i}].name",
                    f" = {finger.name!r}: listed twice; each of {', '.join(FINGERS)} once",
                )
            by_name[finger.name] = finger
        missing = [name for name in FINGERS if name not in by_name]
        if missing:
            raise self.fail(
                "fingers", f": {missing[0]!r} is missing; required: {', '.join(FINGERS)}"
            )
        return tuple(by_name[name] for name in FINGERS)

    def finger(self, value: Any, path: str) -> FingerSpec:
        required = ("name", "base_mm", "orientation_deg", "length_mm", "width_mm")
        required += ("range_deg", "coupling")
        table = self.table(value, path, required)
        name = self.string(table["name"], f"{path}.name")
        if name not in FINGERS:
            raise self.fail(f"{path}.name", f" = {name!r}: accepted: {', '.join(FINGERS)}")
        length = FingerLinks(
            *self.links(table["length_mm"], f"{path}.length_mm", FINGER_LINKS, "mm")
        )
        width = FingerLinks(*self.links(table["width_mm"], f"{path}.width_mm", FINGER_LINKS, "mm"))
        self.tip_fits(length.distal, width.distal, f"{path}.length_mm.distal")
        ranges_table = self.table(table["range_deg"], f"{path}.range_deg", FINGER_JOINTS)
        ranges = FingerRanges(
            *(self.joint_range(ranges_table[j], f"{path}.range_deg.{j}") for j in FINGER_JOINTS)
        )
        coupling_table = self.table(table["coupling"], f"{path}.coupling", ("pip", "dip"))
        coupling = FingerCoupling(
            *(
                self.coupling(coupling_table[j], f"{path}.coupling.{j}", ranges.mcp, ranges[k])
                for k, j in ((1, "pip"), (2, "dip"))
            )
        )
        return FingerSpec(
            name=name,
            base_mm=self.vector(table["base_mm"], f"{path}.base_mm", 3, _MAX_LENGTH_MM, "mm"),
            orientation_deg=self.number(
                table["orientation_deg"], f"{path}.orientation_deg", -90.0, 90.0, unit="deg"
            ),
            length_mm=length,
            width_mm=width,
            range_deg=ranges,
            coupling=coupling,
        )

    def tip_fits(self, length: float, width: float, path: str) -> None:
        if length <= width / 2.0:
            raise self.fail(
                path,
                f" = {length!r}: shorter than the link's half width ({width / 2.0:g} mm); "
                "accepted: longer than half the width",
            )

    def coupling(self, value: Any, path: str, leader: Range, follower: Range) -> float:
        ratio = self.number(value, path, 0.0, 5.0, lo_open=True)
        lo, hi = ratio * leader.lo, ratio * leader.hi
        if lo < follower.lo - 1e-9 or hi > follower.hi + 1e-9:
            raise self.fail(
                path,
                f" = {ratio!r}: drives the joint over [{lo:g}, {hi:g}] deg, outside its range "
                f"[{follower.lo:g}, {follower.hi:g}]; accepted: ratios keeping it inside",
            )
        return ratio

    def thumb(self, value: Any) -> ThumbSpec:
        required = ("base_mm", "theta_z_deg", "length_mm", "width_mm", "range_deg")
        required += ("coupling", "axis", "pulp_deg")
        table = self.table(value, "thumb", required)
        length = ThumbLinks(*self.links(table["length_mm"], "thumb.length_mm", THUMB_LINKS, "mm"))
        width = ThumbLinks(*self.links(table["width_mm"], "thumb.width_mm", THUMB_LINKS, "mm"))
        self.tip_fits(length.distal, width.distal, "thumb.length_mm.distal")
        ranges_table = self.table(table["range_deg"], "thumb.range_deg", THUMB_JOINTS)
        ranges = ThumbRanges(
            *(self.joint_range(ranges_table[j], f"thumb.range_deg.{j}") for j in THUMB_JOINTS)
        )
        coupling_table = self.table(table["coupling"], "thumb.coupling", ("ip",))
        coupling_ip = self.coupling(
            coupling_table["ip"], "thumb.coupling.ip", ranges.mcp, ranges.ip
        )
        axis_table = self.table(table["axis"], "thumb.axis", THUMB_JOINTS)
        axes = ThumbAxes(*(self.axis(axis_table[j], f"thumb.axis.{j}", j) for j in THUMB_JOINTS))
        return ThumbSpec(
            base_mm=self.vector(table["base_mm"], "thumb.base_mm", 3, _MAX_LENGTH_MM, "mm"),
            theta_z_deg=self.number(
                table["theta_z_deg"], "thumb.theta_z_deg", -180.0, 180.0, unit="deg"
            ),
            length_mm=length,
            width_mm=width,
            range_deg=ranges,
            coupling_ip=coupling_ip,
            axis=axes,
            pulp_deg=self.number(table["pulp_deg"], "thumb.pulp_deg", 0.0, 90.0, unit="deg"),
        )

    def axis(self, value: Any, path: str, joint: str) -> tuple[float, float, float]:
        x, y, z = self.vector(value, path, 3, 1e6, "unitless")
        norm = math.sqrt(x * x + y * y + z * z)
        if norm < 1e-9:
            raise self.fail(path, f" = {value!r}: zero vector; accepted: a non-zero 3-vector")
        # A flexion axis along the link would turn the link about itself: no flexion, and no
        # palmar side for the pulp and the targets.
        if joint != "cmc_abd" and math.hypot(y, z) / norm < 0.1:
            raise self.fail(
                path,
                f" = {value!r}: (nearly) parallel to the thumb's long axis x; accepted: axes "
                "at least 6 deg away from x",
            )
        return (x / norm, y / norm, z / norm)

    def palm(self, value: Any) -> PalmSpec:
        table = self.table(value, "palm", ("clearance_mm", "dorsal_mm"))
        return PalmSpec(
            clearance_mm=self.number(
                table["clearance_mm"], "palm.clearance_mm", 0.0, 50.0, unit="mm"
            ),
            dorsal_mm=self.number(
                table["dorsal_mm"], "palm.dorsal_mm", 0.0, 200.0, lo_open=True, unit="mm"
            ),
        )

    def materials(self, value: Any) -> MaterialSpec:
        keys = ("link_density_kg_m3", "palm_density_kg_m3", "electronics_mass_g")
        table = self.table(value, "materials", keys)
        return MaterialSpec(
            link_density_kg_m3=self.number(
                table[keys[0]],
                f"materials.{keys[0]}",
                0.0,
                _MAX_DENSITY,
                lo_open=True,
                unit="kg/m^3",
            ),
            palm_density_kg_m3=self.number(
                table[keys[1]],
                f"materials.{keys[1]}",
                0.0,
                _MAX_DENSITY,
                lo_open=True,
                unit="kg/m^3",
            ),
            electronics_mass_g=self.number(
                table[keys[2]], f"materials.{keys[2]}", 0.0, 10000.0, unit="g"
            ),
        )

    def actuators(self, value: Any) -> ActuatorSpec:
        table = self.table(value, "actuators", ("mass_g", "force_limit_nm", "kp_nm_per_rad"))
        limits = self.table(table["force_limit_nm"], "actuators.force_limit_nm", ACTUATOR_NAMES)
        return ActuatorSpec(
            mass_g=self.number(table["mass_g"], "actuators.mass_g", 0.0, 5000.0, unit="g"),
            force_limit_nm={
                name: self.number(
                    limits[name],
                    f"actuators.force_limit_nm.{name}",
                    0.0,
                    100.0,
                    lo_open=True,
                    unit="N m",
                )
                for name in ACTUATOR_NAMES
            },
            kp_nm_per_rad=self.number(
                table["kp_nm_per_rad"],
                "actuators.kp_nm_per_rad",
                0.0,
                1000.0,
                lo_open=True,
                unit="N m/rad",
            ),
        )

    def joint_dynamics(self, value: Any) -> JointSpec:
        table = self.table(value, "joints", ("armature_kg_m2", "damping_nms_per_rad"))
        return JointSpec(
            # Light links without armature diverge: both must be strictly positive.
            armature_kg_m2=self.number(
                table["armature_kg_m2"],
                "joints.armature_kg_m2",
                0.0,
                1.0,
                lo_open=True,
                unit="kg m^2",
            ),
            damping_nms_per_rad=self.number(
                table["damping_nms_per_rad"],
                "joints.damping_nms_per_rad",
                0.0,
                100.0,
                lo_open=True,
                unit="N m s/rad",
            ),
        )
