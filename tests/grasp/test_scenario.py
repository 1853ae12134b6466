"""Grasp scenarios: shipped as data, and their TOML validated field by field in one line."""

import tomllib

import pytest

from mjhand import data as shipped
from mjhand.grasp.errors import GraspError
from mjhand.grasp.scenario import load_scenario, parse_scenario, scenario_names


def test_scenarios_and_objects_ship_as_data():
    assert scenario_names() == [
        "can",
        "card",
        "mug",
        "pen",
        "phone",
        "table_tennis_ball",
        "tennis_ball",
    ]
    # The grasps the hand is designed for; the rest is the repertoire.
    assert [n for n in scenario_names() if load_scenario(n).design_goal] == ["can", "phone"]
    for name in scenario_names():
        text = shipped.path("grasps", name).read_text()
        assert tomllib.loads(text)["name"] == name


@pytest.mark.parametrize("value", ["yes", 1, [True]])
def test_bad_design_goal_is_one_line(value):
    """Mutation checked: the bool check dropped lets ``"yes"`` through as a goal."""
    text = shipped.path("grasps", "phone").read_text()
    data = tomllib.loads(text)
    data["design_goal"] = value
    with pytest.raises(GraspError, match=r"design_goal = .*: accepted: true, false") as info:
        parse_scenario(data, "phone")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "contacts, match",
    [
        ({"required": ["thumb", "pinky"]}, r"contacts.required: 'pinky': accepted: index, "),
        ({"required": "thumb"}, r"contacts.required = 'thumb': expected a list"),
        ({"requird": ["thumb"]}, r"contacts.requird: unknown key; accepted: required, forbidden"),
        ({"required": ["palm"], "forbidden": ["palm"]}, r"contacts: palm both required"),
        ("thumb", r"contacts = 'thumb': expected a table"),
    ],
)
def test_bad_contacts_table_is_one_line_naming_the_field(contacts, match):
    """Mutation checked: the chain names left unchecked lets 'pinky' through."""
    text = shipped.path("grasps", "phone").read_text()
    data = tomllib.loads(text)
    data["contacts"] = contacts
    with pytest.raises(GraspError, match=match) as info:
        parse_scenario(data, "phone")
    assert "\n" not in str(info.value)


def _text(**changes) -> dict:
    import tomllib

    text = shipped.path("grasps", "table_tennis_ball").read_text()
    data = tomllib.loads(text)
    for path, value in changes.items():
        table, key = path.split(".")
        data[table][key] = value
    return data


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"pinch.pads": ["thumb_pulp"]}, r"pinch.pads = \['thumb_pulp'\]: accepted: two of"),
        ({"pinch.pads": ["thumb_pulp", "thumb_tip"]}, "accepted: two of thumb_pulp, index_"),
        (
            {"pinch.pads": ["index_tip_target", "index_tip_target"]},
            "accepted: pads of two chains",
        ),
        ({"pinch.gap_mm": 0.0}, r"pinch.gap_mm = 0.0: out of range; accepted: >= 1 and <= 200 mm"),
        ({"pinch.close_deg": {"index": 1.0}}, "pinch.close_deg.thumb_abd: missing"),
        ({"object_pose.pos_mm": [0.0, 0.0, 0.0]}, "object_pose.pos_mm: unknown key"),
        ({"preshape.index": 3.0}, "preshape.index: unknown key"),
    ],
)
def test_bad_pinch_tables_raise_one_line(changes, match):
    with pytest.raises(GraspError, match=match) as info:
        parse_scenario(_text(**changes), "table_tennis_ball")
    assert "\n" not in str(info.value)


def _pen(**changes) -> dict:
    import tomllib

    data = tomllib.loads(shipped.path("grasps", "pen").read_text())
    for path, value in changes.items():
        if "." in path:
            table, key = path.split(".")
            data[table][key] = value
        else:
            data[path] = value
    return data


@pytest.mark.parametrize(
    "changes, match",
    [
        (
            {"pinch.pads": ["thumb_pulp", "middle_tip_target", "index_tip_target"]},
            "or the three of a tripod, thumb_pulp, index_tip_target, middle_tip_target",
        ),
        ({"pinch.gap_mm": 10.0}, r"pinch.gap_mm = 10: accepted: 12 \(the marker's diameter\)"),
        ({"object": "table_tennis_ball"}, "a tripod holds a pen; object 'table_tennis_ball'"),
        ({"object_pose": {"xaxis": [1.0, 0.0, 0.0]}}, "accepted: no \\[object_pose\\]"),
        ({"pinch.close_deg": {"index": 1.0}}, "pinch.close_deg.middle: missing"),
    ],
)
def test_bad_tripod_tables_raise_one_line(changes, match):
    """Mutation checked: without the object's diameter check, a 10 mm gap on the 12 mm
    marker parses."""
    with pytest.raises(GraspError, match=match) as info:
        parse_scenario(_pen(**changes), "pen")
    assert "\n" not in str(info.value)


def test_a_sphere_pinch_still_needs_its_object_axes():
    data = _text()
    del data["object_pose"]
    with pytest.raises(GraspError, match="object_pose: missing") as info:
        parse_scenario(data, "table_tennis_ball")
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(
    "changes, match",
    [
        ({"power.grasp": "pinch"}, r"power.grasp = 'pinch': accepted: wrap, flat"),
        ({"object_pose.pos_mm": [72.0, -6.0, -45.0]}, "object_pose.pos_mm: unknown key"),
        ({"close.index": 90.0}, "close.index: unknown key"),
        ({"preshape": {"index": 0.0}}, "preshape: unknown key"),
    ],
)
def test_a_power_grasp_types_no_pose_for_one_hand(changes, match):
    """A ``[power]`` scenario (the can) is solved on each hand: an object position or an
    actuator target in it is refused in one line, as is a grasp the planner does not know."""
    data = tomllib.loads(shipped.path("grasps", "can").read_text())
    for path, value in changes.items():
        table, _, key = path.partition(".")
        if key:
            data[table][key] = value
        else:
            data[table] = value
    with pytest.raises(GraspError, match=match) as info:
        parse_scenario(data, "can")
    assert "\n" not in str(info.value)
    assert load_scenario("can").power == "wrap" and load_scenario("phone").power == "flat"
