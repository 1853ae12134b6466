"""Hand spec loading and validation: every bad input is one line naming the field."""

import dataclasses
import math
import subprocess
import sys

import pytest

from mjhand.cli import main
from mjhand.errors import SpecError
from mjhand.names import ACTUATOR_NAMES, FINGERS
from mjhand.spec.reader import builtin_spec_names, default_spec, load_hand_spec, parse_spec
from mjhand.spec.writer import spec_text
from tests.conftest import run_cli


def test_default_is_the_papers_child_hand(spec):
    assert spec.name == "child_hand"
    assert [f.name for f in spec.fingers] == list(FINGERS)
    assert spec.thumb.base_mm == (12.0, 2.0, -5.0)
    assert spec.thumb.theta_z_deg == 45.0
    index = spec.finger("index")
    assert index.base_mm == (59.3, 18.1, -1.8) and index.orientation_deg == 7.03
    assert index.length_mm.proximal == 26.4 and index.width_mm.distal == 13.0
    assert spec.finger("little").length_mm == (21.4, 13.1, 15.7)
    assert spec.thumb.length_mm == (30.8, 22.6, 20.7)
    assert all(r == (0.0, 90.0) for f in spec.fingers for r in f.range_deg)
    assert all(c == 1.0 for f in spec.fingers for c in f.coupling) and spec.thumb.coupling_ip == 1
    assert set(spec.actuators.force_limit_nm) == set(ACTUATOR_NAMES)
    for axis in spec.thumb.axis:
        assert math.isclose(math.hypot(*axis), 1.0)


def test_load_from_file_equals_builtin(tmp_path, spec):
    path = tmp_path / "hand.toml"
    path.write_text(spec_text(spec))
    loaded = load_hand_spec(path)
    assert loaded.fingers == spec.fingers and loaded.thumb == spec.thumb
    assert loaded.source == str(path)
    assert "child_hand" in builtin_spec_names()


def test_a_shipped_spec_is_marked_by_a_field_not_by_its_source(tmp_path, spec):
    """``builtin`` names the shipped spec it was read from; a file whose path ends like a
    shipped spec's ``source`` is still that file, and its own text is what ``spec_text`` gives.

    Mutation checked: ``spec_text`` testing ``spec.source.endswith(" (built-in)")`` again
    (as it did) fails here: it reads the shipped file and writes the spec anew."""
    assert spec.builtin == "child_hand" and spec.source == "child_hand (built-in)"
    path = tmp_path / "child_hand (built-in)"
    path.write_text("# my own copy\n" + spec_text(spec))
    mine = load_hand_spec(path)
    assert mine.builtin is None and mine == dataclasses.replace(spec, source=str(path))
    assert spec_text(mine) == path.read_text()


def _finger_table(name: str) -> str:
    """The default TOML's ``[[fingers]]`` table of ``name``, to its blank line."""
    text = spec_text(default_spec())
    start = text.index(f'[[fingers]]\nname = "{name}"')
    return text[start : text.index("\n\n", start) + 2]


_LITTLE_TABLE = _finger_table("little")


# (edit of the default TOML, text expected in the message)
BAD_SPECS = {
    "unknown key": (
        ("theta_z_deg = 45.0", "theta_z_deg = 45.0\ntheta_x_deg = 3.0"),
        "thumb.theta_x_deg: unknown key; accepted: base_mm",
    ),
    "unknown top-level key": (
        ('name = "child_hand"', 'name = "child_hand"\ncolour = 1'),
        "colour: unknown key",
    ),
    "missing key": (("theta_z_deg = 45.0\n", ""), "thumb.theta_z_deg: missing"),
    # The little finger's whole [[fingers]] table removed (replacing its name by another's
    # would be "listed twice", not this branch).
    "missing finger": (
        (_LITTLE_TABLE, ""),
        "fingers: 'little' is missing; required: index, middle, ring, little",
    ),
    "finger listed twice": (
        ('name = "middle"', 'name = "index"'),
        "fingers[1].name = 'index': listed twice",
    ),
    "unknown finger": (
        ('name = "middle"', 'name = "thumb"'),
        "fingers[1].name = 'thumb': accepted: index, middle, ring, little",
    ),
    "negative length": (
        ("proximal = 26.4", "proximal = -26.4"),
        "fingers[0].length_mm.proximal = -26.4: out of range; accepted: > 0",
    ),
    "zero width": (
        ("width_mm = { proximal = 15.0", "width_mm = { proximal = 0.0"),
        "fingers[0].width_mm.proximal = 0.0: out of range",
    ),
    "nan length": (("distal = 20.7", "distal = nan"), "thumb.length_mm.distal = nan: out of range"),
    "infinite base": (
        ("base_mm = [12.0, 2.0, -5.0]", "base_mm = [12.0, inf, -5.0]"),
        "thumb.base_mm[1] = inf: out of range",
    ),
    "min > max range": (
        ("mcp = [0.0, 90.0]", "mcp = [90.0, 0.0]"),
        "fingers[0].range_deg.mcp = [90.0, 0.0]: min >= max",
    ),
    "coupling beyond range": (
        ("coupling = { ip = 1.0 }", "coupling = { ip = 1.5 }"),
        "thumb.coupling.ip = 1.5: drives the joint over [0, 135] deg",
    ),
    "string for a number": (
        ("orientation_deg = 7.03", 'orientation_deg = "7.03"'),
        "fingers[0].orientation_deg = '7.03': expected a number",
    ),
    "boolean for a number": (
        ("kp_nm_per_rad = 2.0", "kp_nm_per_rad = true"),
        "actuators.kp_nm_per_rad = True: expected a number",
    ),
    "number for a table": (
        ("coupling = { ip = 1.0 }", "coupling = 1.0"),
        "thumb.coupling = 1.0: expected a table",
    ),
    "short vector": (
        ("base_mm = [12.0, 2.0, -5.0]", "base_mm = [12.0, 2.0]"),
        "thumb.base_mm = [12.0, 2.0]: expected a list of 3 numbers",
    ),
    "zero armature": (
        ("armature_kg_m2 = 1e-4", "armature_kg_m2 = 0.0"),
        "joints.armature_kg_m2 = 0.0: out of range; accepted: > 0",
    ),
    "flexion axis along the thumb": (
        ("cmc_flex = [-0.1262, 0.8482, -0.5144]", "cmc_flex = [1.0, 0.0, 0.0]"),
        "thumb.axis.cmc_flex = [1.0, 0.0, 0.0]: (nearly) parallel",
    ),
    "pulp past the tip": (
        ("pulp_deg = 70.0", "pulp_deg = 95.0"),
        "thumb.pulp_deg = 95.0: out of range; accepted: >= 0 and <= 90 deg",
    ),
    "unknown CMC order": (
        ("pulp_deg = 70.0", 'pulp_deg = 70.0\ncmc_order = "flex_first"'),
        "thumb.cmc_order = 'flex_first': accepted: abd_flex, flex_abd",
    ),
    "missing pulp": (
        ("pulp_deg = 70.0", ""),
        "thumb.pulp_deg: missing",
    ),
    "distal shorter than its radius": (
        ("distal = 15.7", "distal = 5.0"),
        "fingers[3].length_mm.distal = 5.0: shorter than",
    ),
    "missing actuator limit": (
        (", thumb_curl = 0.5 }", " }"),
        "actuators.force_limit_nm.thumb_curl: missing",
    ),
    "not TOML": (("[thumb]", "[thumb"), "not valid TOML"),
}


def _bad_text(spec, edit):
    old, new = edit
    text = spec_text(spec)
    assert old in text, f"test edit does not apply: {old!r}"
    return text.replace(old, new, 1)


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_is_one_line_naming_the_field(spec, case):
    edit, expected = BAD_SPECS[case]
    with pytest.raises(SpecError) as info:
        parse_spec(_bad_text(spec, edit), source="bad.toml")
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("spec bad.toml: ")
    assert expected in message, message


@pytest.mark.parametrize("case", ["negative length", "finger listed twice", "unknown key"])
def test_cli_bad_spec_exits_2_and_writes_nothing(tmp_path, spec, capsys, case):
    edit, expected = BAD_SPECS[case]
    path = tmp_path / "bad.toml"
    path.write_text(_bad_text(spec, edit))
    out = tmp_path / "out"
    assert main(["build", "--spec", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and expected in err
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml"]


def test_cli_bad_spec_has_no_traceback(tmp_path, spec):
    path = tmp_path / "bad.toml"
    path.write_text(_bad_text(spec, BAD_SPECS["nan length"][0]))
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "mjhand",
            "build",
            "--spec",
            str(path),
            "--out",
            str(tmp_path / "o"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 2
    assert result.stderr.strip().splitlines() == [
        f"mjhand build: error: spec {path}: thumb.length_mm.distal = nan: out of range; "
        "accepted: > 0 and <= 1000 mm"
    ]
    assert not (tmp_path / "o").exists()


def test_missing_spec_file(tmp_path, capsys):
    status, err = run_cli(
        ["build", "--spec", str(tmp_path / "nope.toml"), "--out", str(tmp_path / "o")], capsys
    )
    assert status == 2 and "no such file" in err
