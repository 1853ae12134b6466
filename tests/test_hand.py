"""Hand descriptions: mjhand's own hand through its description, a renamed hand, bad files."""

import json
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjhand.hand.compare import HandFigures, markdown
from mjhand.hand.description import description_text, parse_description, prepare, prepared
from mjhand.metrics.ik import ContactIK
from mjhand.metrics.kapandji import run_kapandji, thumb_base_of
from mjhand.metrics.opposability import model_opposability, thumb_opposability
from mjhand.metrics.targets import target_point
from mjhand.model.geometry import hand_geometry
from mjhand.names import FINGER_JOINTS, FINGERS

from conftest import REPO, run_cli

CHILD = REPO / "models" / "child_hand"


@pytest.fixture(scope="module")
def child_through_description():
    return prepared("child_hand")


@pytest.fixture(scope="module")
def kapandji_both(scene_model, child_through_description):
    model = child_through_description.model
    by_spec = run_kapandji(scene_model, thumb_base=thumb_base_of(scene_model))
    by_description = run_kapandji(model, thumb_base=thumb_base_of(model))
    return by_spec, by_description


def test_the_child_hand_gives_the_same_kapandji_json_through_its_description(kapandji_both):
    """Every target recomputed from the description's links (not read from the model's
    sites) lands on the model's own, bit for bit, and so the whole JSON is the same.

    Mutation checked: the MCP target one radius * 1.01 out (hand._add_targets) changes the
    JSON (errors and poses of the four MCP targets).
    """
    by_spec, by_description = kapandji_both
    assert json.dumps(by_description.as_dict()) == json.dumps(by_spec.as_dict())
    assert by_spec.reached == 16


@pytest.fixture(scope="module")
def analytic_toi(spec):
    return thumb_opposability(hand_geometry(spec))


def test_the_child_hand_gives_the_same_toi_json_through_its_description(
    analytic_toi, child_through_description
):
    """The TOI read from the model (any hand) equals the analytic one (mjhand's spec).

    Mutation checked: the thumb ball one radius back along the link dropped (its centre on
    the tip) changes the volumes and the TOI.
    """
    analytic = analytic_toi
    from_model = model_opposability(child_through_description.model)
    assert json.dumps(from_model.as_dict()) == json.dumps(analytic.as_dict())


def test_build_writes_the_description_beside_the_model():
    """The committed model folder's hand.toml is the one ``mjhand build`` writes."""
    assert (CHILD / "hand.toml").read_text() == description_text("child_hand", "scene.xml")
    hand = prepared(CHILD)
    assert hand.name == "child_hand"
    assert hand.model.nq == 16


# -- a hand that is neither mjhand's nor MyoHand: the child hand's MJCF renamed ------------

LINKS = ("proximal", "middle", "distal")


def _renamed_names() -> dict[str, str]:
    names = {"palm": "base_link"}
    for k, f in enumerate(FINGERS):
        for i, (joint, link) in enumerate(zip(FINGER_JOINTS, LINKS, strict=True)):
            names[f"{f}_{joint}"] = f"f{k}_j{i}"
            names[f"{f}_{link}"] = f"f{k}_link{i}"
            names[f"{f}_{link}_collision"] = f"f{k}_shell{i}"
    for i, joint in enumerate(("cmc_abd", "cmc_flex", "mcp", "ip")):
        names[f"thumb_{joint}"] = f"t_j{i}"
    for i, link in enumerate(("metacarpal", "proximal", "distal")):
        names[f"thumb_{link}"] = f"t_link{i}"
        names[f"thumb_{link}_collision"] = f"t_shell{i}"
    names["thumb_pulp"] = "t_contact"
    return names


@pytest.fixture(scope="module")
def renamed(tmp_path_factory):
    """The child hand's hand.xml with its bodies, joints and collision geoms renamed and
    every target site (and fingertip site) deleted: the description must place them."""
    names = _renamed_names()
    xml = (CHILD / "hand.xml").read_text()
    xml = re.sub(r'\n\s*<site name="\w+_(target|tip)"[^>]*/>', "", xml)
    xml = re.sub(r'="(\w+)"', lambda m: f'="{names.get(m.group(1), m.group(1))}"', xml)
    folder = tmp_path_factory.mktemp("renamed")
    (folder / "robot.xml").write_text(xml)
    lines = ['name = "renamed"', "[source]", 'model = "robot.xml"', "[palm]"]
    lines += ['body = "base_link"', "x = [1, 0, 0]", "y = [0, 1, 0]"]
    lines += ["[fingers]", 'motion = "coupled"']
    for k, f in enumerate(FINGERS):
        lines += [
            f"[fingers.{f}]",
            f'joints = ["f{k}_j0", "f{k}_j1", "f{k}_j2"]',
            f'bodies = ["f{k}_link0", "f{k}_link1", "f{k}_link2"]',
            f'collision = ["f{k}_shell0", "f{k}_shell1", "f{k}_shell2"]',
        ]
    lines += [
        "[thumb]",
        'joints = ["t_j0", "t_j1", "t_j2", "t_j3"]',
        'bodies = ["t_link0", "t_link1", "t_link2"]',
        'collision = ["t_shell0", "t_shell1", "t_shell2"]',
        'pulp_site = "t_contact"',
    ]
    (folder / "renamed.toml").write_text("\n".join(lines) + "\n")
    assert "index_mcp" not in xml and "thumb_pulp" not in xml and "_target" not in xml
    return prepared(folder / "renamed.toml")


def test_a_renamed_hand_gets_the_same_targets(renamed):
    """The renamed hand's targets, placed by the description's rules on a model that has no
    target site, are the child hand's (sites within 1e-9 m, creases at random flexions).

    Mutation checked: the MCP target placed 1.01 radii out (hand._add_targets) fails the
    site check.
    """
    child = mujoco.MjModel.from_xml_path(str(CHILD / "hand.xml"))
    model = renamed.model
    for f in FINGERS:
        for site in (f"{f}_mcp_target", f"{f}_tip_target", f"{f}_tip"):
            assert np.allclose(model.site(site).pos, child.site(site).pos, atol=1e-9), site
    for site in ("index_middle_lateral_target", "index_distal_lateral_target", "thumb_pulp"):
        assert np.allclose(model.site(site).pos, child.site(site).pos, atol=1e-9), site
    # The added palm body carries the child's palm frame: the crease lands where it did.
    data, data_child = mujoco.MjData(model), mujoco.MjData(child)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_kinematics(child, data_child)
    assert np.allclose(
        data.site("palm_crease_target").xpos, data_child.site("palm_crease_target").xpos, atol=1e-9
    )
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = child.key("home").qpos + rng.uniform(0, 1.5, child.nq)
        for d, m in ((data, model), (data_child, child)):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
        for f in FINGERS:
            for j in ("pip", "dip"):
                a = target_point(model, f"{f}_{j}_target").position(model, data)
                b = target_point(child, f"{f}_{j}_target").position(child, data_child)
                assert np.allclose(a, b, atol=1e-9)


def test_a_renamed_hand_passes_the_test_as_the_child_hand_does(renamed, kapandji_both):
    """Two targets through the renamed hand: the same verdicts and errors as the child.

    The renamed tendon coupling of the thumb IP (rebuilt by the description) holds: a
    missing coupling would let the IP move freely and change the poses.
    """
    by_spec, _ = kapandji_both
    targets = ["index_pip", "little_tip"]
    result = run_kapandji(renamed.model, targets=targets)
    expected = {f"{t.finger}_{t.position}": t for t in by_spec.targets}
    for t in result.targets:
        e = expected[f"{t.finger}_{t.position}"]
        assert t.reached == e.reached
        assert t.error_mm == pytest.approx(e.error_mm, abs=1e-6)
    ik = ContactIK(renamed.model)
    assert len(ik.couplings) == 9


def test_coupled_motion_adds_the_couplings_a_model_lacks(renamed, tmp_path):
    """The renamed hand without its eight finger equalities, described as coupled: mjhand
    adds them (1:1), and ``home`` keeps them; described as free, the fingers stay free.

    Mutation checked: the equality's polycoef [0, 1, ...] written as [1, 0, ...] (an offset,
    no ratio) fails the ratio check.
    """
    folder = Path(renamed.description.model).parent
    xml = (folder / "robot.xml").read_text()
    xml = re.sub(r'\n\s*<joint name="\w+_coupling"[^>]*/>', "", xml)
    (tmp_path / "robot.xml").write_text(xml)
    text = (folder / "renamed.toml").read_text()
    for motion, couplings in (("coupled", 9), ("free", 1)):
        path = tmp_path / f"{motion}.toml"
        path.write_text(text.replace('motion = "coupled"', f'motion = "{motion}"'))
        hand = prepared(path)
        found = ContactIK(hand.model).couplings
        assert len(found) == couplings
        home = hand.home()
        for follower, leader, ratio in found:
            assert ratio == 1.0 and home[follower] == home[leader]


# -- bad descriptions ------------------------------------------------------------------------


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
    ({"[source]": "[source]\ninstall = 3"}, "source.install = 3: expected a string"),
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


def test_a_missing_loader_module_says_how_to_install_it(tmp_path, capsys):
    text = _child_description(
        **{
            f'model = "{CHILD / "scene.xml"}"': 'loader = "no_such_module_q:load"\n'
            "install = \"pip install 'mjhand[human]'\""
        }
    )
    path = tmp_path / "hand.toml"
    path.write_text(text)
    status, err = run_cli(["toi", "--hand", str(path)], capsys)
    assert status == 2
    assert err.count("\n") == 1
    assert "no_such_module_q" in err and "pip install 'mjhand[human]'" in err


def test_unknown_hand_name(capsys):
    status, err = run_cli(["toi", "--hand", "no_such_hand"], capsys)
    assert status == 2 and "myohand" in err and err.count("\n") == 1


def test_a_chain_joint_cannot_be_fixed():
    text = _child_description(**{"[palm]": "[fixed]\nthumb_cmc_abd = 10.0\n\n[palm]"})
    with pytest.raises(Exception, match=r"fixed.thumb_cmc_abd: a finger or thumb joint"):
        prepare(parse_description(text, "t"))


def test_compare_table_states_each_hands_figures(kapandji_both, analytic_toi):
    """The Markdown table has one column per hand and the figures of the JSON."""
    by_spec, _ = kapandji_both
    toi = analytic_toi.as_dict()
    sizes = {"length_mm": 127.5, "breadth_mm": 63.2}
    a = HandFigures("a", by_spec.as_dict(), toi, sizes, {"kapandji": 1.0, "toi": 2.0})
    b = HandFigures("b", by_spec.as_dict(), {**toi, "toi": 0.5}, sizes, {"kapandji": 1, "toi": 2})
    table = markdown([a, b])
    assert table.splitlines()[0] == "| | a | b |"
    assert f"| 16-target Kapandji test | {by_spec.reached}/16 | {by_spec.reached}/16 |" in table
    assert f"| TOI | {toi['toi']:.4f} | 0.5000 |" in table
    assert "| hand length [mm] | 127.5 | 127.5 |" in table
    assert a.as_dict()["targets"]["index_mcp"]["reached"] == by_spec.targets[0].reached


def test_a_description_file_resolves_relative_to_itself(tmp_path):
    """``source.model`` is read relative to the description, not the working folder."""
    d = parse_description(description_text("x", "scene.xml"), "t", base=CHILD)
    assert d.model == CHILD / "scene.xml"
    assert Path(d.model).is_file()
