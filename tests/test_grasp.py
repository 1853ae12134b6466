"""Grasp checks with contact physics: the full can and the phone, and negative controls."""

import json
import tomllib
from importlib import resources

import mujoco
import numpy as np
import pytest

from mjhand.errors import MjhandError
from mjhand.grasp import (
    GraspError,
    build_scene,
    check_grasp,
    load_scenario,
    object_xml,
    run_grasps,
    scenario_names,
    simulate,
)
from mjhand.spec import ACTUATOR_NAMES

KEYS = {
    "object",
    "passed",
    "max_slip_mm",
    "max_slip_deg",
    "final_slip_mm",
    "contacts",
    "normal_force_n",
    "per_finger_force_n",
    "min_force_scale",
    "min_torque_nm",
    "warnings",
    "failure",
}


@pytest.fixture(scope="module")
def results(spec):
    """Both scenarios at the stated limits, with the torque-margin bisections (about 2.5 min)."""
    return {r.object: r for r in run_grasps(spec)}


@pytest.fixture(scope="module")
def can_scene(hand):
    return build_scene(hand, load_scenario("can"))


def test_scenarios_and_objects_ship_as_data():
    assert scenario_names() == ["can", "phone"]
    for name in scenario_names():
        text = resources.files("mjhand.grasps").joinpath(f"{name}.toml").read_text("utf-8")
        assert tomllib.loads(text)["name"] == name


@pytest.mark.parametrize("name", ["can", "phone"])
def test_the_default_hand_holds_through_lift_hold_and_shake(results, name):
    r = results[name]
    assert r.passed, r.failure
    assert set(r.as_dict()) == KEYS
    assert r.max_slip_mm < 5.0 and r.max_slip_deg < 5.0
    assert r.contacts >= 3 and r.normal_force_n > 0
    assert r.per_finger_force_n["thumb"] > 0, "the thumb must oppose the fingers"
    assert r.warnings == {}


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


def test_can_slips_with_five_percent_of_the_force(can_scene):
    r = simulate(can_scene, force_scale=0.05)
    assert not r.passed and r.failure
    assert r.max_slip_mm >= 5.0 or r.max_slip_deg >= 5.0 or "touched" in r.failure


def test_can_slips_with_friction_005(spec):
    r = check_grasp(spec, "can", friction=0.05, torque_margin=False)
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
        ({"names": ["cup"]}, "'cup' does not exist; available: can, phone"),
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
