"""Grasp checks with contact physics: the full can and the phone, the repertoire, bad values."""

from dataclasses import replace

import numpy as np
import pytest

from mjhand.errors import MjhandError
from mjhand.grasp.check import check_grasp, run_grasps
from mjhand.grasp.contacts import THUMB_SIDES
from mjhand.grasp.errors import GraspError
from mjhand.grasp.margins import static_force_scale
from mjhand.grasp.protocol import simulate
from mjhand.grasp.result import FORCE_SCALE_RESOLUTION
from mjhand.grasp.scenario import CHAINS, load_scenario
from mjhand.grasp.scene import build_scene
from mjhand.names import ACTUATOR_NAMES

KEYS = {
    "object",
    "passed",
    "max_slip_mm",
    "max_slip_deg",
    "final_slip_mm",
    "contacts",
    "normal_force_n",
    "per_chain_force_n",
    "thumb_force_share",
    "thumb_contacts",
    "min_force_scale",
    "placement",
    "min_torque_nm",
    "force_scale_resolution",
    "static_force_scale",
    "bisection_simulations",
    "warnings",
    "failure",
    "held",
    "per_chain_contacts",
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
    assert set(d["per_chain_force_n"]) == set(CHAINS)
    assert d["per_chain_force_n"]["thumb"] > 0, "the thumb must touch the object"
    assert d["thumb_contacts"], "the thumb must touch the object"
    for contact in d["thumb_contacts"]:
        assert contact["link"].startswith("thumb_")
        assert contact["thumb_contact_side"] in THUMB_SIDES
    palmar = sum(
        c["normal_force_n"] for c in d["thumb_contacts"] if c["thumb_contact_side"] == "palmar"
    )
    assert palmar >= 0.9 * d["per_chain_force_n"]["thumb"], d["thumb_contacts"]
    fingers = sum(d["per_chain_force_n"][f] for f in ("index", "middle", "ring", "little"))
    assert fingers > 0, "the fingers must hold the other side"


def test_the_thumb_carries_at_least_15_percent_of_the_can(results):
    d = results["can"].as_dict()
    share = d["per_chain_force_n"]["thumb"] / d["normal_force_n"]
    assert share >= 0.15, d["per_chain_force_n"]
    assert d["thumb_force_share"] == pytest.approx(share, abs=1e-3)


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
    assert r.bisection_simulations["min_force_scale"] <= 7
    assert set(r.bisection_simulations) == {"min_force_scale", *ACTUATOR_NAMES}


@pytest.mark.parametrize("name", ["can", "phone"])
def test_slips_with_friction_005(hand, name):
    r = check_grasp(hand, name, friction=0.05, torque_margin=False)
    assert not r.passed and r.failure


def test_no_object_fails_with_a_message(hand):
    r = check_grasp(hand, "can", torque_margin=False, with_object=False)
    assert not r.passed
    assert "no object" in r.failure
    assert r.contacts == 0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"names": ["cup"]}, "'cup' does not exist; available: can, card, mug, pen, phone, "),
        ({"names": ["phone", "phone"]}, "grasp scenario 'phone': given twice; accepted: each once"),
        ({"names": ["no_such/can.toml"]}, "grasp no_such/can.toml: no such file"),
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


# --------------------------------------------------------------------------------------
# The repertoire: more objects, the chains each grasp names, epsilon and volume.


@pytest.fixture(scope="module")
def repertoire(hand):
    """The new scenarios at the stated limits, without the bisections (a few seconds)."""
    return {name: check_grasp(hand, name, torque_margin=False) for name in NEW}


@pytest.mark.parametrize("name", NEW)
def test_the_repertoire_is_held_by_the_chains_it_names(repertoire, name):
    """Each new grasp holds through lift, hold and shake, every chain its scenario requires
    presses on the object and none it forbids does. Mutation checked: ``hand_forces``
    counting every contact on the thumb fails the per-chain counts."""
    r = repertoire[name]
    s = load_scenario(name)
    d = r.as_dict()
    assert r.passed and r.held, r.failure
    assert set(d) == KEYS
    assert s.required and "thumb" in s.required
    for chain in s.required:
        assert d["per_chain_force_n"][chain] > 0.05 and d["per_chain_contacts"][chain] >= 1
    for chain in s.forbidden:
        assert d["per_chain_force_n"][chain] <= 0.05, chain
    assert sum(d["per_chain_contacts"].values()) == d["contacts"]
    assert d["warnings"] == {}


def test_the_thumb_pinches_the_table_tennis_ball_with_its_pad(repertoire):
    """Pad opposition: the thumb's distal pad (palmar side) and the index, nothing else.
    Mutation checked: thumb_curl closed to 50 deg (the distal phalanx's back on the ball)."""
    d = repertoire["table_tennis_ball"].as_dict()
    assert [c["link"] for c in d["thumb_contacts"]] == ["thumb_distal"]
    assert all(c["thumb_contact_side"] == "palmar" for c in d["thumb_contacts"])
    assert {c for c, n in d["per_chain_contacts"].items() if n} == {"thumb", "index"}


def test_epsilon_and_volume_of_the_held_grasps(results, repertoire):
    """Every held grasp is in force closure (epsilon L1 and volume > 0), the two-pad pinch
    of the table-tennis ball too: its two contacts resist a torque about the line through
    them by their torsional friction (condim 4, as MuJoCo holds it), which the metric counts
    (soft contacts, :mod:`mjhand.grasp.quality`). epsilon_linf is reported up to three contacts,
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


@pytest.mark.parametrize(
    "base, match",
    [
        (["0", "0", "0", "200"], "--thumb-base 0 0 0 200: thumb base theta_z = 200.0: accepted"),
        (["nan", "2", "-5", "45"], "argument --thumb-base: nan: out of range; accepted: a number"),
    ],
)
def test_bad_thumb_base_flag(capsys, base, match):
    """One line naming the flag, the value and what is accepted; exit 2. Mutation checked:
    the SpecError passed through unwrapped does not name the flag."""
    from tests.conftest import run_cli

    status, err = run_cli(["grasp", "--all", "--no-margin", "--thumb-base", *base], capsys)
    assert status == 2
    assert match in err and err.count("\n") == 1


def test_the_repertoire_on_another_thumb_base(spec):
    """``--thumb-base`` runs the scenarios on another base: the phone's pad lands elsewhere
    and its forces change. Mutation checked: ``run_grasps`` building the default hand
    whatever the spec gives the same forces."""
    (a,) = run_grasps(spec, ["phone"], torque_margin=False)
    (b,) = run_grasps(spec.with_thumb_base(10.0, 2.0, -5.0, 50.0), ["phone"], torque_margin=False)
    assert a.per_chain_force_n != b.per_chain_force_n


def test_a_pinch_the_hand_cannot_make_is_a_failed_grasp(hand, monkeypatch):
    """On a hand where the pinch has no pose (here: a 150 mm ball), the check fails with the
    reason, simulates nothing and raises nothing, so ``mjhand design`` reports it among the
    grasps. Mutation checked: ``check_grasp`` without its ``PinchError`` handler raises."""
    import mjhand.grasp.check as check

    wide = load_scenario("table_tennis_ball")
    wide = replace(wide, pinch=replace(wide.pinch, gap=0.150))
    monkeypatch.setattr(check, "load_scenario", lambda name: wide)
    r = check.check_grasp(hand, "table_tennis_ball")
    assert not r.passed and not r.held and r.duration_s == 0
    assert r.failure.startswith("no grasp pose on this hand: pinch thumb_pulp-index_tip_target")
    assert set(r.as_dict()) >= {"passed", "failure", "quality"}
