"""Renaming a hand onto mjhand's names: a hand that is neither mjhand's nor MyoHand (the
child hand's MJCF renamed, its target sites deleted) gets the child's targets, verdicts and
couplings; a chain joint cannot be fixed."""

import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from mjhand.hand.description import parse_description
from mjhand.hand.own import description_text
from mjhand.hand.preparation import prepare, prepared
from mjhand.metrics.ik import ContactIK
from mjhand.metrics.kapandji import run_kapandji
from mjhand.metrics.targets import target_point
from mjhand.names import FINGER_JOINTS, FINGERS
from tests.conftest import REPO

CHILD = REPO / "models" / "child_hand"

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

    Mutation checked: the MCP target placed 1.01 radii out (mjhand.hand.sites.add_targets) fails
    the site check.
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


def test_a_renamed_hand_passes_the_test_as_the_child_hand_does(renamed, default_kapandji):
    """Two targets through the renamed hand: the same verdicts and errors as the child.

    The renamed tendon coupling of the thumb IP (rebuilt by the description) holds: a
    missing coupling would let the IP move freely and change the poses.
    """
    by_spec = default_kapandji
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


def test_a_chain_joint_cannot_be_fixed():
    text = description_text("child_hand", str(CHILD / "scene.xml"))
    assert "[palm]" in text
    text = text.replace("[palm]", "[fixed]\nthumb_cmc_abd = 10.0\n\n[palm]")
    with pytest.raises(Exception, match=r"fixed.thumb_cmc_abd: a finger or thumb joint"):
        prepare(parse_description(text, "t"))
