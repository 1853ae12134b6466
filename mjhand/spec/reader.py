"""Reading specs: the TOML reader :class:`SpecReader` (on :class:`mjhand.config.Reader`), and
the specs it loads: from a file, from text, shipped inside the package, the default."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from mjhand import data as shipped
from mjhand.config import Reader, join, read_text
from mjhand.errors import MjhandError, SpecError
from mjhand.names import (
    ACTUATOR_NAMES,
    CMC_ORDERS,
    FINGER_JOINTS,
    FINGER_LINKS,
    FINGERS,
    THUMB_JOINTS,
    THUMB_LINKS,
)
from mjhand.spec.types import (
    MAX_LENGTH_MM,
    ActuatorSpec,
    FingerCoupling,
    FingerLinks,
    FingerRanges,
    FingerSpec,
    HandSpec,
    JointSpec,
    MaterialSpec,
    PalmSpec,
    Range,
    ThumbAxes,
    ThumbLinks,
    ThumbRanges,
    ThumbSpec,
)

DEFAULT_SPEC = "child_hand"

# A sanity bound like MAX_LENGTH_MM: it catches unit slips and typos, not designs.
_MAX_DENSITY = 25000.0


def default_spec() -> HandSpec:
    """The built-in child hand (thumb base (12, 2, -5) mm, 45 deg)."""
    return builtin_spec(DEFAULT_SPEC)


def builtin_spec(name: str) -> HandSpec:
    """A spec shipped inside the package, by name."""
    available = builtin_spec_names()
    if name not in available:
        raise SpecError(f"built-in spec {name!r} does not exist; available: {', '.join(available)}")
    text = shipped.read("specs", name)
    spec = parse_spec(text, source=f"{name} (built-in)")
    return dataclasses.replace(spec, builtin=name)


def builtin_spec_names() -> list[str]:
    """Names of the specs shipped inside the package."""
    return shipped.names("specs")


def load_hand_spec(path: str | Path) -> HandSpec:
    """Read and validate a spec file."""
    return parse_spec(read_text(path, "spec", SpecError), source=str(path))


def parse_spec(text: str, source: str = "<string>") -> HandSpec:
    """Validate the TOML ``text`` of a spec; ``source`` names it in error messages."""
    reader = SpecReader(source)
    return reader.hand(reader.loads(text))


class SpecReader(Reader):
    """Validates the parsed TOML tree of a spec, naming each field by its path."""

    what = "spec"
    error: type[MjhandError] = SpecError

    def joint_range(self, value: Any, path: str) -> Range:
        lo, hi = self.vector(value, path, 2, 180.0, "deg")
        if lo >= hi:
            raise self.fail(path, f" = {value!r}: min >= max; accepted: [min, max] with min < max")
        return Range(lo, hi)

    def links(self, value: Any, path: str, names: tuple, what: str) -> tuple[float, ...]:
        table = self.table(value, path, names)
        return tuple(
            self.number(table[n], join(path, n), 0.0, MAX_LENGTH_MM, lo_open=True, unit=what)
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
        required: tuple[str, ...] = ("name", "base_mm", "orientation_deg", "length_mm", "width_mm")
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
            base_mm=self.vector(table["base_mm"], f"{path}.base_mm", 3, MAX_LENGTH_MM, "mm"),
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
        required: tuple[str, ...] = ("base_mm", "theta_z_deg", "length_mm", "width_mm", "range_deg")
        required += ("coupling", "axis", "pulp_deg")
        table = self.table(value, "thumb", required, ("cmc_order",))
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
            base_mm=self.vector(table["base_mm"], "thumb.base_mm", 3, MAX_LENGTH_MM, "mm"),
            theta_z_deg=self.number(
                table["theta_z_deg"], "thumb.theta_z_deg", -180.0, 180.0, unit="deg"
            ),
            length_mm=length,
            width_mm=width,
            range_deg=ranges,
            coupling_ip=coupling_ip,
            axis=axes,
            pulp_deg=self.number(table["pulp_deg"], "thumb.pulp_deg", 0.0, 90.0, unit="deg"),
            cmc_order=self.choice(
                table.get("cmc_order", ThumbSpec.cmc_order), "thumb.cmc_order", CMC_ORDERS
            ),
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
        table = self.table(value, "palm", ("clearance_mm", "dorsal_mm"), ("web_clearance_mm",))
        web = table.get("web_clearance_mm", PalmSpec.web_clearance_mm)
        return PalmSpec(
            clearance_mm=self.number(
                table["clearance_mm"], "palm.clearance_mm", 0.0, 50.0, unit="mm"
            ),
            dorsal_mm=self.number(
                table["dorsal_mm"], "palm.dorsal_mm", 0.0, 200.0, lo_open=True, unit="mm"
            ),
            web_clearance_mm=self.number(web, "palm.web_clearance_mm", 0.0, 50.0, unit="mm"),
        )

    def materials(self, value: Any) -> MaterialSpec:
        keys = ("link_density_kg_m3", "palm_density_kg_m3", "electronics_mass_g")
        table = self.table(value, "materials", keys)

        def density(key: str) -> float:
            return self.number(
                table[key], f"materials.{key}", 0.0, _MAX_DENSITY, lo_open=True, unit="kg/m^3"
            )

        return MaterialSpec(
            link_density_kg_m3=density(keys[0]),
            palm_density_kg_m3=density(keys[1]),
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
