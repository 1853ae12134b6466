"""Placement text and files: the table beside the paper's, the figures, the spec written."""

import json

from mjhand.placement.text import placement_table, write_placement
from mjhand.spec import parse_spec, spec_text, spec_toml


def test_spec_text_round_trips_and_is_written_atomically(child, adult, tmp_path):
    """The placed spec written by ``spec_toml`` parses back to the same spec, field for
    field, for the child and for a scaled hand whose figures are uneven floats.

    Mutation checked: ``spec_toml`` writing a finger's ``base_mm`` as ``round(v, 1)`` fails
    it. The placement itself is parsed from ``spec_toml``'s text, so a lossy writer is
    self-consistent there; the last assertion (the adult's bases keep their three decimals)
    is what catches it (test_spec.py's round trip covers the other fields).
    """
    for placed in (child, adult):
        again = parse_spec(spec_toml(placed.spec), source=placed.spec.source)
        assert again == placed.spec
    assert any(v != round(v, 1) for f in adult.spec.fingers for v in f.base_mm)
    path = tmp_path / "placed" / "hand.toml"
    written = write_placement(child, path)
    assert written.fingers == child.spec.fingers and written.source == str(path)
    assert spec_text(written) == child.text
    assert [p.name for p in path.parent.iterdir()] == ["hand.toml"]


def test_table_and_figures(child, adult):
    table = placement_table(child)
    assert "(59.3, 18.1, -1.8)" in table and "+7.03" in table and "-7.27" in table
    assert "(56.7, 17.7, -1.9)" in table and "+12.90" in table
    assert "rule -5.8 mm, table -6.8 mm" in table
    assert "paper" not in placement_table(adult)
    figures = json.loads(json.dumps(child.as_dict()))
    assert figures["fingers"][0]["paper"]["inclination_deg"] == 7.03
    assert figures["fingers"][3]["scan"]["neighbour"] == "ring"
