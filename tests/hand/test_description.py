"""Hand descriptions read and found: bad files (one line, exit status 2), unknown names,
a model file relative to its description."""

from pathlib import Path

import pytest

from mjhand.hand.description import parse_description
from mjhand.hand.own import description_text
from tests.conftest import REPO, run_cli

CHILD = REPO / "models" / "child_hand"


def _child_description(**replace) -> str:
    text = description_text("child_hand", str(CHILD / "scene.xml"))
    for old, new in replace.items():
        assert old in text
        text = text.replace(old, new)
    return text


BAD = [
    (
        {'"index_pip", ': '"index_pip_x", '},
        "fingers.index.joints[1] = 'index_pip_x': the model has no joint of that name",
    ),
    (
        {'"ring_middle", ': '"ring_mid", '},
        "fingers.ring.bodies[1] = 'ring_mid': the model has no body of that name",
    ),
    ({'motion = "coupled"': 'motion = "loose"'}, "fingers.motion = 'loose': accepted"),
    ({'pulp_site = "thumb_pulp"\n': ""}, "thumb.pulp_mm: give exactly one of pulp_mm"),
    ({'[palm]\nbody = "palm"\n': ""}, "palm: missing; required"),
    (
        {'"middle_mcp", "middle_pip"': '"middle_pip", "middle_mcp"'},
        "fingers.middle.joints[0] = 'middle_pip' moves body 'middle_middle'",
    ),
    ({'side = "right"': 'side = "up"'}, "side = 'up': accepted: right, left"),
    ({"[source]": "[source]\ninstall = 3"}, "source.install: unknown key; accepted: model"),
]


@pytest.mark.parametrize("replace, expected", BAD)
def test_a_bad_description_is_one_line_and_exit_status_2(tmp_path, capsys, replace, expected):
    """Each mistake is named by its field; the CLI exits 2 with one line, no traceback."""
    path = tmp_path / "hand.toml"
    path.write_text(_child_description(**replace))
    status, err = run_cli(["kapandji", "--hand", str(path), "--target", "index_tip"], capsys)
    assert status == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert expected in err


def test_unknown_hand_name(capsys):
    status, err = run_cli(["toi", "--hand", "no_such_hand"], capsys)
    assert status == 2 and "myohand" in err and err.count("\n") == 1


def test_a_description_file_resolves_relative_to_itself(tmp_path):
    """``source.model`` is read relative to the description, not the working folder."""
    d = parse_description(description_text("x", "scene.xml"), "t", base=CHILD)
    assert d.model == CHILD / "scene.xml"
    assert Path(d.model).is_file()
