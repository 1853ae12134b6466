"""Grasp checks with contact physics: the full can and the phone, and negative controls."""

import copy
import json
import tomllib
from dataclasses import replace

import imageio.v3 as iio
import mujoco
import numpy as np
import pytest

from mjhand import data as shipped
from mjhand.errors import MjhandError
from mjhand.grasp import quality
from mjhand.grasp.protocol import (
    CHAINS,
    FORCE_SCALE_RESOLUTION,
    THUMB_SIDES,
    GraspError,
    build_scene,
    check_grasp,
    contact_side,
    load_scenario,
    object_xml,
    parse_scenario,
    run_grasps,
    scenario_names,
    simulate,
    static_force_scale,
)
from mjhand.model.geometry import rot_z
from mjhand.names import ACTUATOR_NAMES

from conftest import REPO, assert_no_drift

KEYS = {
    "object",
    "passed",
    "max_slip_mm",
    "max_slip_deg",
    "final_slip_mm",
    "contacts",
    "normal_force_n",
    "per_finger_force_n",
    "thumb_force_share",
    "thumb_contacts",
    "min_force_scale",
    "min_torque_nm",
    "force_scale_resolution",
    "static_force_scale",
    "bisection_simulations",
    "warnings",
    "failure",
    "held",
    "contacts_per_chain",
    "quality",
    "pinch",
    "design_goal",
}
NEW = ["table_tennis_ball", "tennis_ball"]
"""The repertoire beyond the can and the phone (their verdicts without the bisections)."""


@pytest.fixture(scope="module")
def results(spec):
    """Both scenarios at the stated limits, with the torque-margin bisections (about 1 min)."""
    return {r.object: r for r in run_grasps(spec, ["can", "phone"])}


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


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


@pytest.mark.parametrize("name", ["can", "phone"])
def test_the_default_hand_holds_through_lift_hold_and_shake(results, name):
    r = results[name]
    assert r.passed, r.failure
    assert set(r.as_dict()) == KEYS
    assert r.max_slip_mm < 5.0 and r.max_slip_deg < 5.0
    assert r.contacts >= 3 and r.normal_force_n > 0
    assert r.warnings == {}


@pytest.mark.parametrize("name", ["can", "phone"])
def test_the_thumb_opposes_the_fingers_with_its_palmar_side(results, name):
    """The thumb touches the object with its pad or the palmar surface of its phalanges,
    and the fingers press from the other side."""
    d = results[name].as_dict()
    assert set(d["per_finger_force_n"]) == set(CHAINS)
    assert d["per_finger_force_n"]["thumb"] > 0, "the thumb must touch the object"
    assert d["thumb_contacts"], "the thumb must touch the object"
    for contact in d["thumb_contacts"]:
        assert contact["link"].startswith("thumb_")
        assert contact["thumb_contact_side"] in THUMB_SIDES
    palmar = sum(
        c["normal_force_n"] for c in d["thumb_contacts"] if c["thumb_contact_side"] == "palmar"
    )
    assert palmar >= 0.9 * d["per_finger_force_n"]["thumb"], d["thumb_contacts"]
    fingers = sum(d["per_finger_force_n"][f] for f in ("index", "middle", "ring", "little"))
    assert fingers > 0, "the fingers must hold the other side"


def test_the_thumb_carries_at_least_15_percent_of_the_can(results):
    d = results["can"].as_dict()
    share = d["per_finger_force_n"]["thumb"] / d["normal_force_n"]
    assert share >= 0.15, d["per_finger_force_n"]
    assert d["thumb_force_share"] == pytest.approx(share, abs=1e-3)


def test_a_thumb_left_flat_is_seen(hand):
    """The thumb report is not a constant: with the thumb left flat beside the palm (its
    targets 0 on the approach and the close), the can gets no force from it and the
    fingers alone push it away."""
    s = load_scenario("can")
    thumb = ("thumb_abd", "thumb_flex", "thumb_curl")
    preshape = {a: (0.0 if a in thumb else v) for a, v in s.preshape.items()}
    close = {a: (0.0 if a in thumb else v) for a, v in s.close.items()}
    r = simulate(build_scene(hand, replace(s, preshape=preshape, close=close)))
    assert not r.passed, "the fingers alone push the can away"
    assert r.per_finger_force_n["thumb"] < 0.15 * max(r.normal_force_n, 1e-9)
    assert not any(c["side"] == "palmar" and c["normal_force_n"] > 0.5 for c in r.thumb_contacts)


@pytest.mark.parametrize(
    "normal, side",
    [
        ([0.0, 0.0, -1.0], "palmar"),  # straight onto the pad side
        ([0.0, 0.0, 1.0], "dorsal"),  # the back of the link
        ([0.0, 1.0, 0.0], "lateral"),  # a flank
        ([0.0, 0.7, -0.71], "palmar"),  # 45 deg round from the palmar side
        ([0.0, 0.87, -0.5], "lateral"),  # 60.1 deg round
        ([0.0, -0.9, 0.4], "lateral"),  # 66 deg from the back
        ([0.0, -0.5, 0.87], "dorsal"),
        ([0.94, 0.0, -0.34], "palmar"),  # the pulp on the end cap, 70 deg toward the tip
        ([1.0, 0.0, -0.05], "lateral"),  # the very end of the tip faces neither way
    ],
)
def test_contact_side_rule(normal, side):
    """Seen along the link (x), a normal within 60 deg of the palmar direction is palmar,
    within 60 deg of its opposite dorsal, else lateral; within 15 deg of the axis, lateral."""
    palmar = np.array([0.0, 0.0, -1.0])
    assert contact_side(np.array(normal), np.eye(3), palmar) == side
    # The same contact seen in a turned link: the rule works in the link's own frame.
    R = rot_z(0.7) @ np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
    assert contact_side(R @ np.array(normal), R, palmar) == side


@pytest.mark.parametrize("name", ["can", "phone"])
def test_min_torque_is_below_the_stated_limits(results, spec, name):
    r = results[name]
    assert r.min_force_scale is not None and 0 < r.min_force_scale < 1.0
    assert set(r.min_torque_nm) == set(spec.actuators.force_limit_nm)
    for actuator, torque in r.min_torque_nm.items():
        assert 0 < torque < spec.actuators.force_limit_nm[actuator]


def test_the_per_actuator_torques_hold_together(results, can_scene):
    """The reported per-actuator minima, applied all at once, still hold the can."""
    torques = results["can"].min_torque_nm
    scales = np.array([torques[a] for a in ACTUATOR_NAMES]) / can_scene.force_limits
    assert simulate(can_scene, scales).passed
    assert min(torques.values()) < max(torques.values()), "per actuator, not one common scale"


@pytest.mark.parametrize("name", ["can", "phone"])
def test_slips_with_five_percent_of_the_force(hand, name):
    r = simulate(build_scene(hand, load_scenario(name)), force_scale=0.05)
    assert not r.passed and r.failure
    assert r.max_slip_mm >= 5.0 or r.max_slip_deg >= 5.0 or "touched" in r.failure


@pytest.mark.parametrize("name", ["can", "phone"])
def test_slips_with_friction_005(hand, name):
    r = check_grasp(hand, name, friction=0.05, torque_margin=False)
    assert not r.passed and r.failure


def test_no_object_fails_with_a_message(hand):
    r = check_grasp(hand, "can", torque_margin=False, with_object=False)
    assert not r.passed
    assert "no object" in r.failure
    assert r.contacts == 0


def test_same_inputs_same_json(can_scene):
    a = simulate(can_scene).as_dict()
    b = simulate(can_scene).as_dict()
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"names": ["cup"]}, "'cup' does not exist; available: can, card, mug, pen, phone, "),
        ({"force_scale": 0.0}, "force scale 0.0"),
        ({"force_scale": float("nan")}, "force scale nan"),
        ({"force_scale": -1.0}, "force scale -1.0"),
        ({"friction": 0.0}, "friction 0.0"),
        ({"friction": -0.5}, "friction -0.5"),
    ],
)
def test_bad_values_raise_one_line(spec, kwargs, match):
    with pytest.raises(GraspError, match=match) as info:
        run_grasps(spec, torque_margin=False, **kwargs)
    assert isinstance(info.value, MjhandError)
    assert "\n" not in str(info.value)


def _inertia_of(name):
    model = mujoco.MjModel.from_xml_string(object_xml(name))
    body = model.body("object")
    return float(body.mass[0]), body.ipos.copy(), body.inertia.copy()


def test_can_mass_distribution_is_shell_plus_liquid():
    r, h, shell, liquid, r_liquid = 0.033, 0.115, 0.015, 0.330, 0.0329
    side = shell * (2 * np.pi * r * h) / (2 * np.pi * r * h + 2 * np.pi * r * r)
    end = (shell - side) / 2
    h_liquid = 330e-6 / (np.pi * r_liquid**2)
    z_liquid = -h / 2 + h_liquid / 2
    mass = shell + liquid
    z_com = liquid * z_liquid / mass
    i_zz = side * r * r + 2 * end * r * r / 2 + liquid * r_liquid**2 / 2
    i_xx = (
        side * (r * r / 2 + h * h / 12)
        + 2 * (end * r * r / 4 + end * (h / 2) ** 2)
        + liquid * (3 * r_liquid**2 + h_liquid**2) / 12
        + liquid * z_liquid**2
        - mass * z_com**2
    )
    m, ipos, inertia = _inertia_of("can")
    assert m == pytest.approx(0.345)
    np.testing.assert_allclose(ipos, [0, 0, z_com], atol=1e-6)
    np.testing.assert_allclose(inertia, [i_xx, i_xx, i_zz], rtol=1e-3)


def test_phone_is_a_uniform_box():
    a, b, c, mass = 0.1381, 0.067, 0.0069, 0.129
    m, ipos, inertia = _inertia_of("phone")
    assert m == pytest.approx(mass)
    np.testing.assert_allclose(ipos, 0, atol=1e-9)
    expected = mass / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    np.testing.assert_allclose(inertia, expected, rtol=1e-3)
    model = mujoco.MjModel.from_xml_string(object_xml("phone"))
    np.testing.assert_allclose(2 * model.geom("collision").size, [0.1381, 0.067, 0.0069], atol=1e-9)


def test_scene_is_composed_with_scoped_names_and_pads(can_scene):
    m = can_scene.model
    assert m.body("hand/palm").id > 0 and m.body("object/object").id > 0
    for finger in ("index", "middle", "ring", "little", "thumb"):
        assert m.geom_friction[m.geom(f"hand/{finger}_distal_collision").id, 0] == 1.0
    assert m.nmocap == 1


@pytest.mark.parametrize("name", ["can", "phone"])
def test_the_reported_minimum_scale_is_a_true_bracket(results, hand, name):
    """The grasp holds at the reported common force scale and slips one resolution step
    below it, so the figure is the threshold to within FORCE_SCALE_RESOLUTION. Mutations
    checked: returning ``lo`` instead of ``hi`` from the bisection reports a scale that
    slips; stopping the bisection at twice the resolution leaves a scale one step below
    which still holds."""
    r = results[name]
    scene = build_scene(hand, load_scenario(name))
    assert r.as_dict()["force_scale_resolution"] == FORCE_SCALE_RESOLUTION
    assert simulate(scene, r.min_force_scale).passed
    assert not simulate(scene, r.min_force_scale - FORCE_SCALE_RESOLUTION).passed


@pytest.mark.parametrize("name", ["can", "phone"])
def test_the_static_estimate_is_below_the_minimum(results, hand, name):
    """The bisection starts from a static estimate (weight and shake over friction and the
    full-force grip) that is below the minimum it finds, and needs a few simulations from
    there. Mutations checked: the shake amplitude taken in mm (20 instead of 0.020 m), and
    the grip's N = tau / r with the lever arms r in mm (the per-chain forces 1000x too
    small), each put the estimate far above the minimum."""
    r = results[name]
    scene = build_scene(hand, load_scenario(name))
    estimate = static_force_scale(scene, simulate(scene))
    assert 0 < estimate < r.min_force_scale
    assert r.static_force_scale == pytest.approx(estimate, abs=1e-4)
    assert r.simulations["min_force_scale"] <= 7
    assert set(r.simulations) == {"min_force_scale", *ACTUATOR_NAMES}


def test_committed_grasp_render_matches_a_fresh_one(can_scene):
    """renders/grasps/can.png is what this code draws (the thumb on the can, end of hold)."""
    from mjhand.grasp.protocol import held_image

    committed = iio.imread(REPO / "renders" / "grasps" / "can.png")
    assert_no_drift(
        committed, held_image(can_scene), "renders/grasps drifted: mjhand grasp --renders"
    )


# --------------------------------------------------------------------------------------
# The repertoire: more objects, the chains each grasp names, epsilon and volume.


@pytest.fixture(scope="module")
def repertoire(hand):
    """The new scenarios at the stated limits, without the bisections (a few seconds)."""
    return {name: check_grasp(hand, name, torque_margin=False) for name in NEW}


@pytest.mark.parametrize("name", NEW)
def test_the_repertoire_is_held_by_the_chains_it_names(repertoire, name):
    """Each new grasp holds through lift, hold and shake, every chain its scenario requires
    presses on the object and none it forbids does. Mutation checked: ``_hand_forces``
    counting every contact on the thumb fails the per-chain counts."""
    r = repertoire[name]
    s = load_scenario(name)
    d = r.as_dict()
    assert r.passed and r.held, r.failure
    assert set(d) == KEYS
    assert s.required and "thumb" in s.required
    for chain in s.required:
        assert d["per_finger_force_n"][chain] > 0.05 and d["contacts_per_chain"][chain] >= 1
    for chain in s.forbidden:
        assert d["per_finger_force_n"][chain] <= 0.05, chain
    assert sum(d["contacts_per_chain"].values()) == d["contacts"]
    assert d["warnings"] == {}


def test_the_thumb_pinches_the_table_tennis_ball_with_its_pad(repertoire):
    """Pad opposition: the thumb's distal pad (palmar side) and the index, nothing else.
    Mutation checked: thumb_curl closed to 50 deg (the distal phalanx's back on the ball)."""
    d = repertoire["table_tennis_ball"].as_dict()
    assert [c["link"] for c in d["thumb_contacts"]] == ["thumb_distal"]
    assert all(c["thumb_contact_side"] == "palmar" for c in d["thumb_contacts"])
    assert {c for c, n in d["contacts_per_chain"].items() if n} == {"thumb", "index"}


def test_epsilon_and_volume_of_the_held_grasps(results, repertoire):
    """Every held grasp is in force closure (epsilon L1 and volume > 0), the two-pad pinch
    of the table-tennis ball too: its two contacts resist a torque about the line through
    them by their torsional friction (condim 4, as MuJoCo holds it), which the metric counts
    (soft contacts, :mod:`mjhand.quality`). epsilon_linf is reported up to three contacts,
    ``None`` beyond. Mutation checked: the quality computed with ``touching`` set to the
    object's own geoms (no contact kept) gives 0 for all; without the torsion edges the
    pinch's epsilon is 0."""
    for name, r in {**results, **repertoire}.items():
        q = r.as_dict()["quality"]
        assert r.held, name
        assert q["contacts"] >= (2 if name == "table_tennis_ball" else 3), (name, q)
        assert q["force_closure"], (name, q)
        assert q["epsilon_l1"] > 0 and q["volume"] > 0, (name, q)
        if q["contacts"] > 3:
            assert q["epsilon_linf"] is None
        else:
            assert q["epsilon_linf"] >= q["epsilon_l1"]


def test_the_ball_touched_by_the_index_alone(hand):
    """Negative control: the tennis ball with the thumb left flat and only the index closing
    fails, the failure naming the thumb, and the index's contacts alone have no force
    closure (epsilon and volume 0). The index presses the ball onto the palm: those two
    soft contacts, nearly opposed, have a closure 18 times smaller than the pinch's
    (epsilon 0.007 against 0.134) and the ball turns out of them in the hold. Mutation
    checked: ``chain_failure`` skipping the required chains leaves a failure that names
    only the slip."""
    s = load_scenario("tennis_ball")
    close = {a: (s.close["index"] if a == "index" else 0.0) for a in s.close}
    preshape = {a: 0.0 for a in s.preshape}
    scene = build_scene(hand, replace(s, preshape=preshape, close=close))
    lift: list[mujoco.MjData] = []

    def at_lift(data, phase):
        if phase == "lift" and not lift:
            lift.append(copy.copy(data))

    r = simulate(scene, on_frame=at_lift, fps=50.0, with_quality=True)
    assert not r.passed and "the thumb does not touch the object" in r.failure
    assert r.per_chain_contacts["index"] >= 1 and r.per_chain_contacts["palm"] >= 1
    assert 0 < r.quality.epsilon_l1 < 0.02
    index = [g for g, chain in scene.chain_of_geom.items() if chain == "index"]
    alone = quality.from_mujoco(scene.model, lift[0], scene.object_body, touching=index)
    assert alone.contacts >= 1, "the index touches the ball"
    assert alone.epsilon_l1 == 0 and alone.volume == 0


def test_a_grasp_held_by_a_forbidden_chain_fails(hand):
    """The pinch held all the same, but with the index forbidden (as a palm is in a precision
    grasp) the check fails, naming it, and still says it held. Mutation checked: ``passed``
    taken from the protocol alone (``held``) passes it."""
    s = load_scenario("table_tennis_ball")
    r = simulate(build_scene(hand, replace(s, required=("thumb",), forbidden=("index",))))
    assert r.held and not r.passed
    assert r.failure.startswith("the index touches the object")


def test_min_torques_of_the_tennis_ball(hand, spec):
    """The torque bisection on one new scenario (the others share its code): the per-actuator
    minima lie below the limits and hold all together. Mutation checked: the bisection
    returning the bracket's lower end (``lo``) reports a set that slips."""
    r = check_grasp(hand, "tennis_ball")
    assert r.passed and 0 < r.min_force_scale < 1
    scene = build_scene(hand, load_scenario("tennis_ball"))
    scales = np.array([r.min_torque_nm[a] for a in ACTUATOR_NAMES]) / scene.force_limits
    assert all(0 < t < spec.actuators.force_limit_nm[a] for a, t in r.min_torque_nm.items())
    assert simulate(scene, scales).passed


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


@pytest.mark.parametrize(
    "base, match",
    [
        (["0", "0", "0", "200"], "--thumb-base 0 0 0 200: thumb base theta_z = 200.0: accepted"),
        (["nan", "2", "-5", "45"], "--thumb-base nan 2 -5 45: thumb base x = nan: expected a"),
    ],
)
def test_bad_thumb_base_flag(capsys, base, match):
    """One line naming the flag, the value and what is accepted; exit 2. Mutation checked:
    the SpecError passed through unwrapped does not name the flag."""
    from conftest import run_cli

    status, err = run_cli(["grasp", "--all", "--no-margin", "--thumb-base", *base], capsys)
    assert status == 2
    assert match in err and err.count("\n") == 1


def test_the_repertoire_on_another_thumb_base(spec):
    """``--thumb-base`` runs the scenarios on another base: the phone's pad lands elsewhere
    and its forces change. Mutation checked: ``run_grasps`` building the default hand
    whatever the spec gives the same forces."""
    (a,) = run_grasps(spec, ["phone"], torque_margin=False)
    (b,) = run_grasps(spec.with_thumb_base(10.0, 2.0, -5.0, 50.0), ["phone"], torque_margin=False)
    assert a.per_finger_force_n != b.per_finger_force_n


def _shell(m, outer, inner):
    return 0.4 * m * (outer**5 - inner**5) / (outer**3 - inner**3)


@pytest.mark.parametrize(
    "name, mass, inertia, size",
    [
        ("tennis_ball", 0.058, [_shell(0.058, 0.0335, 0.030)] * 3, [0.0335]),
        ("table_tennis_ball", 0.0027, [_shell(0.0027, 0.020, 0.0196)] * 3, [0.020]),
        (
            "marker",
            0.015,
            [0.015 * (3 * 0.006**2 + 0.13**2) / 12] * 2 + [0.015 * 0.006**2 / 2],
            [0.006, 0.065],
        ),
        (
            "card",
            0.005,
            0.005
            / 12
            * np.array([0.054**2 + 0.00076**2, 0.0856**2 + 0.00076**2, 0.0856**2 + 0.054**2]),
            [0.0428, 0.02699, 0.00038],
        ),
    ],
)
def test_new_objects_have_their_stated_size_and_mass(name, mass, inertia, size):
    """Each object's file states its real size and mass; the inertia is recomputed here.
    Mutation checked: the tennis ball's inertia as a solid sphere (2/5 m R^2)."""
    m, ipos, got = _inertia_of(name)
    assert m == pytest.approx(mass)
    np.testing.assert_allclose(ipos, 0, atol=1e-9)
    np.testing.assert_allclose(got, inertia, rtol=2e-3)
    model = mujoco.MjModel.from_xml_string(object_xml(name))
    np.testing.assert_allclose(model.geom("collision").size[: len(size)], size, atol=1e-9)


@pytest.mark.parametrize("name", NEW)
def test_committed_repertoire_renders_match_fresh_ones(hand, name):
    """renders/grasps/<name>.png is what this code draws (end of the hold): the same guard
    as the can's (a changed scene, pose or camera drifts)."""
    from mjhand.grasp.protocol import held_image

    committed = iio.imread(REPO / "renders" / "grasps" / f"{name}.png")
    scene = build_scene(hand, load_scenario(name))
    assert_no_drift(committed, held_image(scene), "renders/grasps drifted: mjhand grasp --renders")


def test_mug_has_its_stated_size_mass_and_handle():
    """The mug (no scenario yet): 80 mm x 95 mm, 300 g of uniform stoneware as a wall, a
    bottom and a handle of three rods; its inertia (with the handle's Ixz) recomputed here
    from the parts, and the handle's opening (25 x 70 mm) from its geoms. Mutation checked:
    the inertia of the body alone (the handle's 27.5 g dropped, COM on the axis) fails."""
    rho = 0.300 / (
        np.pi * (0.04**2 - 0.036**2) * 0.095
        + np.pi * 0.036**2 * 0.006
        + np.pi * 0.005**2 * (0.080 + 2 * 0.034)
    )

    def rod(r, h, pos, axis, ri=0.0):
        m = rho * np.pi * (r * r - ri * ri) * h
        a, t = m * (r * r + ri * ri) / 2, m * (3 * (r * r + ri * ri) + h * h) / 12
        return m, np.array(pos), np.diag([t, t, a] if axis == "z" else [a, t, t])

    parts = [
        rod(0.040, 0.095, [0, 0, 0], "z", 0.036),
        rod(0.036, 0.006, [0, 0, -0.0445], "z"),
        rod(0.005, 0.080, [0.070, 0, 0], "z"),
        rod(0.005, 0.034, [0.053, 0, 0.040], "x"),
        rod(0.005, 0.034, [0.053, 0, -0.040], "x"),
    ]
    mass = sum(m for m, _, _ in parts)
    com = sum(m * p for m, p, _ in parts) / mass
    inertia = sum(
        i + m * ((p - com) @ (p - com) * np.eye(3) - np.outer(p - com, p - com))
        for m, p, i in parts
    )
    model = mujoco.MjModel.from_xml_string(object_xml("mug"))
    body = model.body("object")
    assert body.mass[0] == pytest.approx(0.300) and mass == pytest.approx(0.300)
    np.testing.assert_allclose(body.ipos, com, atol=1e-6)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, body.iquat)
    R = R.reshape(3, 3)
    np.testing.assert_allclose(R @ np.diag(body.inertia) @ R.T, inertia, atol=2e-7)
    np.testing.assert_allclose(model.geom("collision").size[:2], [0.040, 0.0475], atol=1e-9)
    bar, top = model.geom("handle_bar"), model.geom("handle_top")
    assert bar.pos[0] - bar.size[0] - 0.040 == pytest.approx(0.025)
    assert 2 * (top.pos[2] - top.size[0]) == pytest.approx(0.070)


def test_a_limit_lowered_to_the_peak_force_changes_no_step(can_scene):
    """The bisections' shortcut: an actuator that never reached its limit in a run (its
    ``peak_force_nm`` below it) runs the same, step for step, with the limit lowered to that
    peak; 10 % under the peak, the run changes. Mutation checked: the peak taken at the 50 Hz
    checks instead of every step (``np.maximum`` moved out of the stepping loop) leaves
    steps whose force exceeded the recorded peak, and the lowered run's forces differ."""
    full = simulate(can_scene)
    scales = full.peak_force_nm / can_scene.force_limits
    (unsaturated,) = np.nonzero(scales < 0.9)[0][:1]
    trial = np.ones(len(scales))
    trial[unsaturated] = scales[unsaturated]
    same = simulate(can_scene, trial)
    assert json.dumps(same.as_dict()) == json.dumps(full.as_dict())
    assert np.array_equal(same.peak_force_nm, full.peak_force_nm)
    trial[unsaturated] = 0.9 * scales[unsaturated]
    lower = simulate(can_scene, trial)
    assert lower.max_slip_mm != full.max_slip_mm
