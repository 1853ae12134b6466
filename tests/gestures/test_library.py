"""The gesture library is complete, and bad gesture and sequence files fail with one line."""

import pytest

from mjhand.cli import main
from mjhand.errors import GestureError
from mjhand.gestures.library import (
    gesture_dir,
    load_gesture,
    load_library,
    load_sequence,
)
from tests.conftest import REPO, run_cli
from tests.gestures import gesture_fixtures

REQUIRED = (
    {"pointing", "thumb_up", "ok"}
    | {f"count_eu_{i}" for i in range(1, 6)}
    | {f"count_cn_{i}" for i in range(1, 11)}
)

# The shared fixtures (gesture_fixtures.py).
library = gesture_fixtures.library


def test_library_is_complete(library):
    gestures, sequences = library
    assert REQUIRED <= set(gestures)
    assert {"count_eu", "count_cn", "greeting"} <= set(sequences)
    assert gesture_dir() == REPO / "gestures"


BAD = {
    "unknown finger": (
        'index = "contact"',
        'thumbling = "extended"\nindex = "contact"',
        "fingers.thumbling: unknown key",
    ),
    "bad state": ('middle = "extended"', 'middle = "curled"', "fingers.middle = 'curled'"),
    "angle out of range": (
        'middle = "extended"',
        "middle = 120.0",
        "fingers.middle = 120.0: outside the joint range; accepted: 0..90",
    ),
    "unknown site": ('"middle_tip"', '"middle_knuckle"', "= 'middle_knuckle': no such site"),
    "contact that cannot touch": (
        'touch = [["thumb_pulp", "index_tip_target"]]',
        'touch = [["index_tip", "index_mcp_target"]]',
        "both sites are on the index, which cannot touch itself",
    ),
    "unknown thumb meaning": (
        'using = "thumb_pulp"',
        'using = "thumb_pulp"\nmeaning = "sideways"',
        "thumb.meaning = 'sideways': accepted: out, folded, up",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_gesture_file(scene_model, tmp_path, case):
    old, new, expected = BAD[case]
    text = (REPO / "gestures" / "ok.toml").read_text()
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(GestureError) as info:
        load_gesture(path, scene_model)
    assert expected in str(info.value) and "\n" not in str(info.value)
    assert str(path) in str(info.value)


STEPS = '[{ gesture = "ok", transition_s = 0.5, hold_s = 1.0 }]'
SEQUENCE = f"""
name = "bad"
description = "One step."
steps = {STEPS}
"""
BAD_SEQUENCE = {
    "unknown gesture": (
        'gesture = "ok"',
        'gesture = "wink"',
        "steps[0].gesture = 'wink': no such gesture; accepted: ok, pointing",
    ),
    "hold out of range": (
        "hold_s = 1.0",
        "hold_s = 0",
        "steps[0].hold_s = 0.0: out of range; accepted: > 0 and <= 60 s",
    ),
    "no steps": (STEPS, "[]", "steps: empty; accepted: at least one step"),
    "unknown thumb": (
        "hold_s = 1.0",
        'hold_s = 1.0, thumb = "raised"',
        "steps[0].thumb = 'raised': accepted: 'lifted'",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_SEQUENCE))
def test_bad_sequence_file(tmp_path, case):
    """One line in the Reader's form: ``gesture <file>: <field> = <value>: ...; accepted``."""
    old, new, expected = BAD_SEQUENCE[case]
    assert old in SEQUENCE
    path = tmp_path / "bad.toml"
    path.write_text(SEQUENCE.replace(old, new, 1))
    with pytest.raises(GestureError) as info:
        load_sequence(path, {"ok", "pointing"})
    assert str(info.value) == f"gesture {path}: {expected}"


def test_cli_bad_gesture_file_exits_2(tmp_path, capsys):
    text = (REPO / "gestures" / "ok.toml").read_text().replace('ring = "extended"', "ring = 95.0")
    (tmp_path / "bad.toml").write_text(text)
    status, err = run_cli(["gesture", "--library", str(tmp_path), "check", "--all"], capsys)
    assert status == 2 and err.count("\n") == 1
    assert "bad.toml: fingers.ring = 95.0: outside the joint range; accepted: 0..90 deg" in err


def test_duplicate_gesture_names(scene_model, tmp_path):
    for name in ("a", "b"):
        (tmp_path / f"{name}.toml").write_text((REPO / "gestures" / "ok.toml").read_text())
    with pytest.raises(GestureError, match="already defined in"):
        load_library(scene_model, tmp_path)


def test_cli_bad_gesture_name(capsys):
    assert main(["gesture", "check", "wink"]) == 2
    err = capsys.readouterr().err
    assert "gesture 'wink' does not exist" in err and err.count("\n") == 1
