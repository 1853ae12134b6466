"""place_fingers end to end: the child hand, another size, settings, determinism, the CLI."""

import mujoco
import pytest

from mjhand.errors import MjhandError
from mjhand.model import build_model
from mjhand.model.geometry import MOUNT_POS, MOUNT_ROT
from mjhand.names import FINGERS
from mjhand.placement.inclination import neighbour_distance_mm
from mjhand.placement.measures import hand_breadth_mm, hand_length_mm
from mjhand.placement.place import place_fingers
from mjhand.spec import load_hand_spec
from mjhand.units import mm_from_m, rad_from_deg
from tests.conftest import run_cli

CHILD_LENGTH = 127.5
CHILD_BREADTH = 63.2


def test_child_hand_uses_the_section_3_table(child, spec):
    assert child.child
    for finger in child.fingers:
        assert finger.length_mm == spec.finger(finger.name).length_mm
        assert finger.width_mm == spec.finger(finger.name).width_mm
        assert finger.links_source == "child table"
    # The thumb, palm and materials are the base spec's (scaling by 1 leaves the thumb).
    assert child.spec.thumb == spec.thumb
    assert child.spec.palm == spec.palm and child.spec.materials == spec.materials


def test_another_hand_size_compiles_and_tips_share_a_plane(adult):
    assert not adult.child
    spec = adult.spec
    assert hand_length_mm(spec) == pytest.approx(180.0)
    assert hand_breadth_mm(spec) == pytest.approx(80.0, abs=2e-3)
    middle = spec.finger("middle")
    assert middle.length_mm.middle == pytest.approx(0.170 * 180.0)
    assert middle.length_mm.distal == pytest.approx(0.108 * 180.0)
    assert middle.length_mm.proximal == pytest.approx(29.7 * 180.0 / CHILD_LENGTH, abs=1e-3)
    assert middle.width_mm.proximal == pytest.approx(15.0 * 80.0 / CHILD_BREADTH, abs=1e-3)
    model = build_model(spec).compile(scene=True)
    data = mujoco.MjData(model)
    for f in spec.fingers:
        for joint, r in zip(("mcp", "pip", "dip"), f.range_deg, strict=True):
            data.qpos[model.joint(f"{f.name}_{joint}").qposadr[0]] = rad_from_deg(r.hi)
    mujoco.mj_kinematics(model, data)
    tips_z = [
        mm_from_m(MOUNT_ROT.T @ (data.site(f"{name}_tip").xpos - MOUNT_POS))[2] for name in FINGERS
    ]
    assert max(tips_z) - min(tips_z) < 1e-3
    assert tips_z[0] == pytest.approx(adult.tip_plane_mm, abs=1e-3)
    for f in adult.fingers:
        if f.scan:
            assert f.scan.first_collision_deg is not None
            assert neighbour_distance_mm(model, spec, f.name, f.scan.neighbour) >= 0.0


def test_bad_settings_raise_one_line():
    with pytest.raises(MjhandError, match=r"^place: spread_deg = -1.0: out of range"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, spread_deg=-1.0)
    with pytest.raises(MjhandError, match=r"^place: thumb = 'big': accepted: scaled, base$"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, thumb="big")
    with pytest.raises(MjhandError, match=r"^place: name = '1x'"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, name="1x")


def test_deterministic(child):
    again = place_fingers(CHILD_LENGTH, CHILD_BREADTH)
    assert again.text == child.text
    assert again.as_dict() == child.as_dict()


def test_cli_places_and_writes_a_spec_or_refuses_with_one_line(tmp_path, capsys):
    out = tmp_path / "placed.toml"
    status, err = run_cli(
        ["place", "--length", "150", "--breadth", "70", "--out", str(out)], capsys
    )
    assert status == 0, err
    placed = load_hand_spec(out)
    assert placed.finger("middle").base_mm[0] + sum(placed.finger("middle").length_mm) == (
        pytest.approx(150.0, abs=0.01)
    )
    status, err = run_cli(["place", "--length", "5000", "--breadth", "2000"], capsys)
    assert status == 2 and err.count("\n") == 1 and "argument --length: 5000: out of range" in err
