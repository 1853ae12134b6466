"""Finger placement (design-method sections 3-4): links, bases, z rule, inclination scan."""

import dataclasses
import json
import math

import mujoco
import numpy as np
import pytest

from mjhand.errors import MjhandError
from mjhand.model import build_model
from mjhand.model.geometry import MOUNT_POS, MOUNT_ROT
from mjhand.names import FINGERS
from mjhand.paper import PAPER_BASES
from mjhand.placement import layout as placement
from mjhand.placement.layout import (
    DEFAULT_SPREAD_DEG,
    Placement,
    base_layout,
    finger_links,
    hand_breadth_mm,
    hand_length_mm,
    neighbour_distance_mm,
    place_fingers,
    placement_table,
    scan_inclinations,
    write_placement,
)
from mjhand.spec import default_spec, load_spec, parse_spec, spec_text, spec_toml
from mjhand.units import mm_from_m, rad_from_deg

from conftest import run_cli

CHILD_LENGTH = 127.5
CHILD_BREADTH = 63.2


@pytest.fixture(scope="module")
def child() -> Placement:
    return place_fingers(CHILD_LENGTH, CHILD_BREADTH)


@pytest.fixture(scope="module")
def adult() -> Placement:
    return place_fingers(180.0, 80.0)


def test_child_sizes_are_the_default_specs(spec):
    assert hand_length_mm(spec) == pytest.approx(CHILD_LENGTH)
    assert hand_breadth_mm(spec) == pytest.approx(CHILD_BREADTH)


def test_child_hand_uses_the_section_3_table(child, spec):
    assert child.child
    for finger in child.fingers:
        assert finger.length_mm == spec.finger(finger.name).length_mm
        assert finger.width_mm == spec.finger(finger.name).width_mm
        assert finger.links_source == "child table"
    # The thumb, palm and materials are the base spec's (scaling by 1 leaves the thumb).
    assert child.spec.thumb == spec.thumb
    assert child.spec.palm == spec.palm and child.spec.materials == spec.materials


def test_child_z_rule_against_the_paper(child):
    z = {f.name: f.base_mm[2] for f in child.fingers}
    assert z["middle"] == 0.0
    assert abs(z["index"] - PAPER_BASES["index"][0][2]) <= 0.2  # rule -1.9, table -1.8
    assert abs(z["ring"] - PAPER_BASES["ring"][0][2]) <= 0.2  # rule -2.7, table -2.7
    # The rule gives -5.8 for the little finger; the paper's table says -6.8.
    assert z["little"] == pytest.approx(21.4 - 15.7 - (29.7 - 18.2))
    assert z["little"] - PAPER_BASES["little"][0][2] == pytest.approx(1.0)
    assert child.tip_plane_mm == pytest.approx(18.2 - 29.7)


def test_child_bases_beside_the_paper(child):
    middle = child.finger("middle").base_mm
    assert middle == (60.5, 0.0, 0.0)
    errors = {}
    for finger in child.fingers:
        x, y, _ = PAPER_BASES[finger.name][0]
        errors[finger.name] = math.hypot(finger.base_mm[0] - x, finger.base_mm[1] - y)
    # One spread angle for the whole arch: within 3 mm of each of the paper's bases.
    assert max(errors.values()) < 3.0
    assert hand_breadth_mm(child.spec) == pytest.approx(CHILD_BREADTH, abs=2e-3)
    assert hand_length_mm(child.spec) == pytest.approx(CHILD_LENGTH)


def test_default_spread_is_the_best_fit_to_the_paper(spec):
    widths = {f.name: f.width_mm.proximal for f in spec.fingers}

    def rms(spread):
        xy, _ = base_layout(60.5, widths, hand_breadth_mm(spec), spread)
        d2 = [
            (xy[n][0] - PAPER_BASES[n][0][0]) ** 2 + (xy[n][1] - PAPER_BASES[n][0][1]) ** 2
            for n in ("index", "ring", "little")
        ]
        return math.sqrt(sum(d2) / 3)

    grid = np.round(np.arange(0.0, 45.0, 0.1), 1)
    best = grid[int(np.argmin([rms(s) for s in grid]))]
    assert best == DEFAULT_SPREAD_DEG
    assert rms(DEFAULT_SPREAD_DEG) == pytest.approx(1.62, abs=0.01)


def test_child_inclinations_beside_the_paper(child):
    print()
    print(placement_table(child))
    found = {f.name: f.inclination_deg for f in child.fingers}
    # Measured (MuJoCo capsules, 0.1 deg steps): the paper's signs, fanning outward, but
    # larger angles than the paper's 7.03 / -5.1 / -7.27 before the flexed fingers touch.
    assert found["middle"] == 0.0
    assert found["index"] > 0 and found["ring"] < 0 and found["little"] < 0
    assert found["index"] == pytest.approx(12.9, abs=0.2)
    assert found["ring"] == pytest.approx(-12.3, abs=0.2)
    assert found["little"] == pytest.approx(-25.1, abs=0.2)
    for name in ("index", "ring"):
        scan = child.finger(name).scan
        assert scan.neighbour == "middle" and scan.clear_from_deg == 0.0
        assert scan.first_collision_deg == pytest.approx(found[name] + scan.sign * 0.1)
        assert scan.collision_flexion_deg == 90.0
    # The ring, fanned out, already overlaps the parallel little finger when extended:
    # the little clears it from about -8 deg and then fans on until the flexed fingers touch.
    little = child.finger("little").scan
    assert little.neighbour == "ring"
    assert -10.0 < little.clear_from_deg < -6.0


def test_inward_fanning_collides_at_once_when_extended(child):
    """Outward is where the room is: turned inward the extended fingers meet within 6 deg."""
    spec = child.spec
    model = placement._search_model(spec)
    assert neighbour_distance_mm(model, spec, "index", "middle", -6.0) < 0.0
    assert neighbour_distance_mm(model, spec, "ring", "middle", 6.0) < 0.0


def test_paper_bases_scanned_by_mujoco(spec):
    """The same scan on the paper's own bases and links, for comparison with its angles."""
    scans = scan_inclinations(spec)
    print()
    for name, scan in scans.items():
        print(
            f"{name}: paper {PAPER_BASES[name][1]:+.2f} deg, MuJoCo scan on the paper's bases "
            f"{scan.inclination_deg:+.1f} deg (clear from {scan.clear_from_deg:+.1f})"
        )
    assert scans["index"].inclination_deg > PAPER_BASES["index"][1] > 0
    assert scans["ring"].inclination_deg < PAPER_BASES["ring"][1] < 0
    assert scans["little"].inclination_deg < 0


def _contacts_while_flexing(model, spec, finger, neighbour, step_deg=0.5):
    """MuJoCo contacts between two fingers while all fingers flex together."""
    data = mujoco.MjData(model)
    bodies = {
        name: {model.body(f"{name}_{link}").id for link in ("proximal", "middle", "distal")}
        for name in (finger, neighbour)
    }
    count = 0
    for q in rad_from_deg(np.arange(0.0, 90.0 + 1e-9, step_deg)):
        for f in spec.fingers:
            for joint in ("mcp", "pip", "dip"):
                data.qpos[model.joint(f"{f.name}_{joint}").qposadr[0]] = q
        mujoco.mj_forward(model, data)
        for contact in data.contact[: data.ncon]:
            b1, b2 = (model.geom_bodyid[g] for g in contact.geom)
            if (b1 in bodies[finger] and b2 in bodies[neighbour]) or (
                b2 in bodies[finger] and b1 in bodies[neighbour]
            ):
                count += 1
    return count


@pytest.mark.parametrize("name", ["index", "ring", "little"])
def test_kept_angle_is_clear_and_one_degree_more_collides(child, name):
    scan = child.finger(name).scan
    kept = child.spec
    model = build_model(kept).compile(scene=True)
    assert _contacts_while_flexing(model, kept, name, scan.neighbour) == 0
    assert neighbour_distance_mm(model, kept, name, scan.neighbour) >= 0.0
    more = kept.finger(name).orientation_deg + scan.sign * 1.0
    further = dataclasses.replace(
        kept,
        fingers=tuple(
            dataclasses.replace(f, orientation_deg=more) if f.name == name else f
            for f in kept.fingers
        ),
    )
    model = build_model(further).compile(scene=True)
    assert _contacts_while_flexing(model, further, name, scan.neighbour) > 0


def test_body_quat_equals_a_rebuilt_model(child):
    """The scan turns fingers on the compiled model; that equals generating the MJCF."""
    spec = child.spec
    flat = dataclasses.replace(
        spec, fingers=tuple(dataclasses.replace(f, orientation_deg=0.0) for f in spec.fingers)
    )
    built = build_model(spec).compile(scene=True)
    for name, neighbour in (("index", "middle"), ("ring", "middle")):
        turned = placement._search_model(flat)
        angle = spec.finger(name).orientation_deg
        got = neighbour_distance_mm(turned, flat, name, neighbour, angle)
        want = neighbour_distance_mm(built, spec, name, neighbour)
        assert got == pytest.approx(want, abs=1e-6)


def test_skipping_certain_steps_keeps_the_small_step_answer(child):
    kwargs = {"flexion_step_deg": 2.0}
    fast = scan_inclinations(child.spec, **kwargs)
    plain = scan_inclinations(child.spec, skip_certain=False, **kwargs)
    for name in fast:
        a, b = fast[name], plain[name]
        assert (a.inclination_deg, a.clear_from_deg, a.first_collision_deg) == (
            b.inclination_deg,
            b.clear_from_deg,
            b.first_collision_deg,
        )
        assert a.evaluations < b.evaluations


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


@pytest.mark.parametrize(
    ("length", "breadth", "field"),
    [
        (5.0, 50.0, "length_mm"),
        (5000.0, 50.0, "length_mm"),
        (0.0, 50.0, "length_mm"),
        (-120.0, 60.0, "length_mm"),
        (float("nan"), 60.0, "length_mm"),
        (float("inf"), 60.0, "length_mm"),
        ("120", 60.0, "length_mm"),
        (True, 60.0, "length_mm"),
        (127.5, 0.0, "breadth_mm"),
        (127.5, -3.0, "breadth_mm"),
        (127.5, 5000.0, "breadth_mm"),
        (127.5, float("nan"), "breadth_mm"),
        (200.0, 25.0, "breadth_mm / length_mm"),
        (100.0, 60.0, "breadth_mm / length_mm"),
    ],
)
def test_bad_sizes_raise_one_line(length, breadth, field):
    with pytest.raises(MjhandError) as info:
        place_fingers(length, breadth)
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith(f"place: {field} = ")
    assert "accepted: " in message


def test_bad_settings_raise_one_line():
    with pytest.raises(MjhandError, match=r"^place: spread_deg = -1.0: out of range"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, spread_deg=-1.0)
    with pytest.raises(MjhandError, match=r"^place: thumb = 'big': accepted: scaled, base$"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, thumb="big")
    with pytest.raises(MjhandError, match=r"^place: name = '1x'"):
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, name="1x")


def test_link_overrides_win(tmp_path):
    links = finger_links(150.0, 70.0, {"index": {"length_mm": {"distal": 20.0}}})
    lengths, widths, source = links["index"]
    assert widths.proximal == pytest.approx(15.0 * 70.0 / CHILD_BREADTH, abs=1e-3)
    assert lengths.distal == 20.0 and lengths.middle == pytest.approx(0.143 * 150.0)
    assert "override" in source and "Buchholz fractions" in source
    assert links["middle"][2] == "child table scaled + Buchholz fractions"
    path = tmp_path / "links.toml"
    path.write_text("[little]\nwidth_mm = { proximal = 12.5 }\n")
    child_links = finger_links(CHILD_LENGTH, CHILD_BREADTH, path)
    assert child_links["little"][1].proximal == 12.5
    assert child_links["little"][0] == default_spec().finger("little").length_mm


@pytest.mark.parametrize(
    ("links", "match"),
    [
        ({"thumb": {}}, r"^links <table>: thumb: unknown key; accepted: index, middle"),
        (
            {"index": {"length_mm": {"distal": -1}}},
            r"^links <table>: index\.length_mm\.distal = -1\.0: out of range",
        ),
        ({"index": {"length": {}}}, r"^links <table>: index\.length: unknown key"),
        (
            {"ring": {"length_mm": {"distal": 5.0}}},
            r"^links <table>: ring\.length_mm\.distal = 5\.0: shorter than",
        ),
        ("/nonexistent/links.toml", r"^links /nonexistent/links\.toml: no such file$"),
    ],
)
def test_bad_link_overrides_raise_one_line(links, match):
    with pytest.raises(MjhandError, match=match) as info:
        place_fingers(CHILD_LENGTH, CHILD_BREADTH, links=links)
    assert "\n" not in str(info.value)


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


def test_deterministic(child):
    again = place_fingers(CHILD_LENGTH, CHILD_BREADTH)
    assert again.text == child.text
    assert again.as_dict() == child.as_dict()


def test_table_and_figures(child, adult):
    table = placement_table(child)
    assert "(59.3, 18.1, -1.8)" in table and "+7.03" in table and "-7.27" in table
    assert "(56.7, 17.7, -1.9)" in table and "+12.90" in table
    assert "rule -5.8 mm, table -6.8 mm" in table
    assert "paper" not in placement_table(adult)
    figures = json.loads(json.dumps(child.as_dict()))
    assert figures["fingers"][0]["paper"]["inclination_deg"] == 7.03
    assert figures["fingers"][3]["scan"]["neighbour"] == "ring"


def test_cli_places_and_writes_a_spec_or_refuses_with_one_line(tmp_path, capsys):
    out = tmp_path / "placed.toml"
    status, err = run_cli(
        ["place", "--length", "150", "--breadth", "70", "--out", str(out)], capsys
    )
    assert status == 0, err
    placed = load_spec(out)
    assert placed.finger("middle").base_mm[0] + sum(placed.finger("middle").length_mm) == (
        pytest.approx(150.0, abs=0.01)
    )
    status, err = run_cli(["place", "--length", "5000", "--breadth", "2000"], capsys)
    assert status == 2 and err.count("\n") == 1 and "length_mm = 5000" in err


def test_a_placed_hand_that_does_not_build_is_one_line_saying_why(spec):
    """``verify_task`` turns build_model's ModelError into a PlacementError naming the cause:
    fingers too close at rest (the pair and its distance), or a thumb with no home pose.

    Mutation checked: ``except RuntimeError`` around ``build_model`` (as it was) lets the
    ModelError through and fails this test.
    """
    crowded = dataclasses.replace(
        spec,
        fingers=tuple(
            dataclasses.replace(f, base_mm=(59.3, 14.0, -1.8)) if f.name == "index" else f
            for f in spec.fingers
        ),
    )
    with pytest.raises(placement.PlacementError) as info:
        placement.verify_task(crowded, {}, 5.0, 1.0)
    message = str(info.value)
    assert "\n" not in message and message.startswith("place: the placed hand child_hand")
    assert "index_proximal_collision and middle_proximal_collision are -0.834 mm apart" in message
    # The README's base whose thumb blocks the fist: no home pose.
    with pytest.raises(placement.PlacementError, match="its thumb finds no home pose 1 mm"):
        placement.verify_task(spec.with_thumb_base(20, 8, -12, 40), {}, 5.0, 1.0)
