"""The grasp objects: each file states its real size and mass; the inertia is recomputed here."""

import mujoco
import numpy as np
import pytest

from mjhand.grasp.objects import object_xml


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
