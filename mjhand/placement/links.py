"""Link lengths and widths of the four fingers for a hand size (design-method section 3):
the child table, the Buchholz fractions, and an override table read with the project's TOML
reader (:class:`mjhand.spec.SpecReader`)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from mjhand.config import read_text
from mjhand.errors import PlacementError
from mjhand.names import FINGER_LINKS, FINGERS
from mjhand.paper import BUCHHOLZ_FRACTIONS
from mjhand.placement.measures import SAME_MM, hand_breadth_mm, hand_length_mm, round_mm
from mjhand.spec import FingerLinks, HandSpec, SpecReader, default_spec


class _LinksReader(SpecReader):
    """Validates an override table, naming the field as ``links SRC: index.length_mm...``."""

    what = "links"
    error = PlacementError


def _read_overrides(links: Mapping | str | Path | None) -> dict[str, dict[str, dict[str, float]]]:
    """``{finger: {"length_mm": {link: mm}, "width_mm": {link: mm}}}``, every level partial."""
    if links is None:
        return {}
    data: object
    if isinstance(links, str | Path):
        reader = _LinksReader(str(links))
        data = reader.loads(read_text(links, "links", PlacementError))
    else:
        data = links
        reader = _LinksReader("<table>")
    if not isinstance(data, Mapping):
        raise PlacementError(
            f"links {reader.source}: {data!r}: expected a table of fingers ({', '.join(FINGERS)})"
        )
    data = dict(data)
    reader.table(data, "", (), FINGERS)
    result: dict[str, dict[str, dict[str, float]]] = {}
    for finger, table in data.items():
        kinds = reader.table(
            dict(table) if isinstance(table, Mapping) else table,
            finger,
            (),
            ("length_mm", "width_mm"),
        )
        result[finger] = {}
        for kind, values in kinds.items():
            path = f"{finger}.{kind}"
            values = reader.table(
                dict(values) if isinstance(values, Mapping) else values, path, (), FINGER_LINKS
            )
            result[finger][kind] = {
                link: reader.number(v, f"{path}.{link}", 0.0, 1000.0, lo_open=True, unit="mm")
                for link, v in values.items()
            }
    return result


def finger_links(
    length_mm: float,
    breadth_mm: float,
    links: Mapping | str | Path | None = None,
    *,
    child: HandSpec | None = None,
) -> dict[str, tuple[FingerLinks, FingerLinks, str]]:
    """Per finger: link lengths, link widths [mm] and where the lengths came from.

    Lengths: the child hand's table (design-method section 3) when ``length_mm`` is the
    child hand's, else the Buchholz fractions of :data:`mjhand.paper.BUCHHOLZ_FRACTIONS`
    (proximal: the child table scaled by the length ratio). Widths: the child hand's scaled
    by the breadth ratio [choice: one scale factor for every width keeps the paper's width
    steps; the paper's own linear bounds are not published], which is the child table itself at the
    child's breadth. ``links`` (a mapping or a TOML file, ``{finger: {length_mm: {link: mm},
    width_mm: {link: mm}}}``, every level optional) wins over both.

    Args:
        length_mm: hand length [mm].
        breadth_mm: hand breadth [mm].
        links: an override table.
        child: the reference child hand (default: the built-in spec).
    """
    child = default_spec() if child is None else child
    overrides = _read_overrides(links)
    child_length = hand_length_mm(child)
    is_child_length = abs(length_mm - child_length) <= SAME_MM
    length_ratio = length_mm / child_length
    width_ratio = breadth_mm / hand_breadth_mm(child)
    result = {}
    reader = _LinksReader("<table>" if not isinstance(links, str | Path) else str(links))
    for name in FINGERS:
        reference = child.finger(name)
        if is_child_length:
            lengths = list(reference.length_mm)
            sources = ["child table"] * 3
        else:
            middle, distal = BUCHHOLZ_FRACTIONS[name]
            lengths = [
                reference.length_mm.proximal * length_ratio,
                middle * length_mm,
                distal * length_mm,
            ]
            sources = ["child table scaled", "Buchholz fractions", "Buchholz fractions"]
        widths = [w * width_ratio for w in reference.width_mm]
        override = overrides.get(name, {})
        for k, link in enumerate(FINGER_LINKS):
            if link in override.get("length_mm", {}):
                lengths[k] = override["length_mm"][link]
                sources[k] = "override"
            if link in override.get("width_mm", {}):
                widths[k] = override["width_mm"][link]
        lengths = [round_mm(v) for v in lengths]
        widths = [round_mm(v) for v in widths]
        reader.tip_fits(lengths[2], widths[2], f"{name}.length_mm.distal")
        unique = list(dict.fromkeys(sources))
        result[name] = (FingerLinks(*lengths), FingerLinks(*widths), " + ".join(unique))
    return result
