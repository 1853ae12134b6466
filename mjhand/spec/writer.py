"""Specs written back as TOML: :func:`spec_toml` writes any spec, :func:`spec_text` gives the
text a spec was read from while it still reads back to it."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from mjhand import data as shipped
from mjhand.errors import MjhandError
from mjhand.names import THUMB_JOINTS, THUMB_LINKS
from mjhand.spec.reader import parse_spec
from mjhand.spec.types import HandSpec, ThumbSpec


def spec_text(spec: HandSpec) -> str:
    """TOML that reads back to ``spec``: the text it was read from (comments and all) when
    it is still that file's spec, else :func:`spec_toml` (e.g. after ``with_thumb_base``)."""
    try:
        if spec.builtin is not None:
            text = shipped.read("specs", spec.builtin)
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
        *([f"cmc_order = {_str(t.cmc_order)}"] if t.cmc_order != ThumbSpec.cmc_order else []),
        "",
        "[palm]",
        f"clearance_mm = {_num(spec.palm.clearance_mm)}",
        f"dorsal_mm = {_num(spec.palm.dorsal_mm)}",
        f"web_clearance_mm = {_num(spec.palm.web_clearance_mm)}",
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
