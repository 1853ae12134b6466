"""A spec written as TOML reads back to itself, every field."""

import dataclasses

from mjhand.spec.reader import parse_spec
from mjhand.spec.writer import spec_toml


def test_spec_toml_round_trips_every_field(spec):
    """``parse_spec(spec_toml(s)) == s`` for the default and for a spec whose every kind of
    field differs from it (non-unit couplings, uneven floats, other ranges, axes, limits).

    Mutations checked: ``spec_toml`` writing ``_num`` with ``:.6g`` (loses 12.3456789) and
    writing a finger's coupling as ``{pip, pip}``: both fail this test.
    """
    index = spec.finger("index")
    odd_finger = dataclasses.replace(
        index,
        base_mm=(59.31234567, 18.1, -1.8),
        orientation_deg=-3.3333333333,
        length_mm=index.length_mm._replace(middle=17.125),
        range_deg=index.range_deg._replace(dip=type(index.range_deg.dip)(0.0, 80.0)),
        coupling=index.coupling._replace(pip=0.8, dip=0.6),
    )
    thumb = spec.thumb
    odd = dataclasses.replace(
        spec.with_thumb_base(12.3456789, -2.5, -5.125, 47.5),
        name="odd_hand",
        description='an "odd" hand: every field moved',
        fingers=(odd_finger, *spec.fingers[1:]),
        actuators=dataclasses.replace(
            spec.actuators, force_limit_nm={**spec.actuators.force_limit_nm, "ring": 0.3125}
        ),
    )
    odd = dataclasses.replace(
        odd,
        thumb=dataclasses.replace(
            odd.thumb,
            coupling_ip=0.75,
            pulp_deg=62.5,
            axis=thumb.axis._replace(mcp=(0.6, -0.8, 0.0)),
            cmc_order="flex_abd",
        ),
    )
    for original in (spec, odd):
        text = spec_toml(original)
        again = parse_spec(text, source=original.source)
        assert again == original
        assert spec_toml(again) == text
    assert odd != spec and odd.finger("index").coupling == (0.8, 0.6)
    # The default CMC order is not written: the shipped specs' text is unchanged.
    assert "cmc_order" not in spec_toml(spec) and 'cmc_order = "flex_abd"' in spec_toml(odd)
