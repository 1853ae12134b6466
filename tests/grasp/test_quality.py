"""Grasp quality: Ferrari-Canny epsilon (L1, L-infinity), the L1 GWS volume, MuJoCo contacts.

Each test's docstring names the mistake in ``mjhand/grasp/quality.py`` it catches.
"""

import json
import math

import mujoco
import numpy as np
import pytest

from mjhand.grasp.quality import (
    GraspQuality,
    from_mujoco,
    grasp_quality,
    object_contacts,
    primitive_wrenches,
    radius_of_gyration,
)

E = np.eye(3)
ORIGIN = np.zeros(3)


def _support(wrenches: np.ndarray, directions: np.ndarray) -> np.ndarray:
    """h(d) = max_k d . w_k over the union of the primitive wrenches, per direction."""
    return (directions @ wrenches.reshape(-1, 6).T).max(axis=1)


def _unit_directions(count: int, seed: int = 0) -> np.ndarray:
    d = np.random.default_rng(seed).normal(size=(count, 6))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _sphere_grasp(directions, mu, radius=1.0):
    """Contacts on a sphere about the origin, normals through its centre (into it)."""
    u = np.asarray(directions, dtype=float)
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    return radius * u, -u, mu


def _cube_grasp(a: float, half: float = 0.7):
    """12 frictionless contacts, two per face of a cube about the origin (L = 1).

    On face sigma e_j the two contacts sit at half sigma e_j +- a e_k (k = j + 1 mod 3),
    pushing along -sigma e_j.
    """
    positions, normals = [], []
    for j in range(3):
        for sigma in (1, -1):
            for side in (1, -1):
                positions.append(half * sigma * E[j] + side * a * E[(j + 1) % 3])
                normals.append(-sigma * E[j])
    return np.array(positions), np.array(normals)


def _octahedral_grasp(mu: float):
    """Six contacts at +-e_j on the unit sphere, t1 = e_(j+1): pyramid edges on the axes."""
    positions, normals, tangents = [], [], []
    for j in range(3):
        for sigma in (1, -1):
            positions.append(sigma * E[j])
            normals.append(-sigma * E[j])
            tangents.append(E[(j + 1) % 3])
    return np.array(positions), np.array(normals), np.array(tangents)


def test_a_frictionless_antipodal_pair_is_not_force_closure():
    """Guards: a flat (rank < 6) wrench set not reported as 0 (e.g. qhull's error escaping,
    or a joggled hull of a degenerate set returning a spurious radius or volume)."""
    positions, normals, mu = _sphere_grasp([E[0], -E[0]], 0.0)
    quality = grasp_quality(positions, normals, mu, ORIGIN, 1.0)
    assert quality == GraspQuality(0.0, 0.0, 0.0, 2)
    # With friction the pair still cannot resist a torque about the line joining it.
    quality = grasp_quality(positions, normals, 0.5, ORIGIN, 1.0)
    assert (quality.epsilon_l1, quality.epsilon_linf, quality.volume) == (0.0, 0.0, 0.0)


def test_frictionless_cube_grasp_matches_its_closed_form():
    """Guards: a wrong torque (sign, lever arm, missing 1 / L), a facet offset read with the
    wrong sign, the L-infinity set summed without each contact's zero wrench (for
    frictionless contacts that sum is one point: epsilon_linf 0), a volume from the wrong
    hull.

    Derivation. On face sigma e_j at half sigma e_j + s b e_k, pushing along
    f = -sigma e_j, the torque (p - c) x f / L = -sigma s (b / L) e_k x e_j: the half size
    drops out, and with a = b / L the 12 wrenches are (+-1, +-a), all four signs, in each of
    three orthogonal coordinate planes B_1 = (f_x, t_z), B_2 = (f_y, t_x), B_3 = (f_z, t_y).
    Write a unit direction d as (x_j, y_j) in plane B_j, with rho_j = |(x_j, y_j)|.

    L1: h(d) = max_j (|x_j| + a |y_j|). On a circle of radius rho, |x| + a|y| is smallest at
    an axis: >= min(1, a) rho. So h(d) >= min(1, a) max_j rho_j >= min(1, a) / sqrt(3),
    with equality for rho_j = 1/sqrt(3) along the cheaper axis of each plane:
    epsilon_l1 = min(1, a) / sqrt(3).

    L-infinity: each contact's set {0, w_i} is a segment, so the GWS is the zonotope
    sum_i [0, w_i]; the w_i come in opposite pairs (sum 0), so h(d) = sum_i max(0, d.w_i)
    = 1/2 sum_i |d.w_i|. In plane B_j the four (+-1, +-a) give 2 (|x + a y| + |x - a y|)
    = 4 max(|x|, a|y|), so h(d) = 2 sum_j max(|x_j|, a|y_j|). On a circle of radius rho,
    max(|x|, a|y|) is smallest where |x| = a|y|: rho a / sqrt(1 + a^2); and
    sum_j rho_j >= 1 (sum rho_j^2 = 1), equality with all of d in one plane:
    epsilon_linf = 2 a / sqrt(1 + a^2).

    Volume: the L1 hull is the convex hull of three rectangles [-1, 1] x [-a, a] (area 4a)
    in orthogonal planes, each containing the origin: the free sum, whose volume is
    2! 2! 2! / 6! times the product of the areas: (4a)^3 / 90 = 32 a^3 / 45.
    """
    for a in (0.5, 2.0):
        positions, normals = _cube_grasp(a)
        quality = grasp_quality(positions, normals, 0.0, ORIGIN, 1.0)
        assert quality.epsilon_l1 == pytest.approx(min(1.0, a) / math.sqrt(3), abs=1e-6)
        assert quality.epsilon_linf == pytest.approx(2 * a / math.sqrt(1 + a * a), abs=1e-6)
        assert quality.volume == pytest.approx(32 * a**3 / 45, abs=1e-6)
    # A longer torque scale L shrinks a: the same grasp with L = 2 is the a / 2 case.
    positions, normals = _cube_grasp(1.0)
    assert grasp_quality(positions, normals, 0.0, ORIGIN, 2.0).epsilon_l1 == pytest.approx(
        0.5 / math.sqrt(3), abs=1e-6
    )


def test_frictionless_cube_closed_form_by_brute_force():
    """Guards the derivation above: the support functions, computed straight from the
    wrenches (no hull), are never below the closed forms over 200,000 random directions
    and reach them at the minimisers named in the derivation."""
    a = 0.5
    positions, normals = _cube_grasp(a)
    wrenches = primitive_wrenches(positions, normals, 0.0, ORIGIN, 1.0)[:, 0, :]  # (12, 6)
    d = _unit_directions(200_000)
    l1 = (d @ wrenches.T).max(axis=1)
    linf = np.clip(d @ wrenches.T, 0, None).sum(axis=1)
    assert l1.min() >= a / math.sqrt(3) - 1e-12
    assert linf.min() >= 2 * a / math.sqrt(1 + a * a) - 1e-12
    # L1 minimiser: 1/sqrt(3) along each plane's torque axis (t_z, t_x, t_y) [a < 1].
    best = np.array([0, 0, 0, 1, 1, 1]) / math.sqrt(3)
    assert (wrenches @ best).max() == pytest.approx(a / math.sqrt(3), abs=1e-12)
    # L-infinity minimiser: in plane (f_x, t_z), |x| = a |y|.
    best = np.array([a, 0, 0, 0, 0, 1]) / math.sqrt(1 + a * a)
    assert np.clip(wrenches @ best, 0, None).sum() == pytest.approx(
        2 * a / math.sqrt(1 + a * a), abs=1e-12
    )


def test_octahedral_grasp_with_friction_matches_mu_sqrt_two_thirds():
    """Guards: the pyramid edges' normalisation (unit normal force: edges n + mu s, not unit
    length) and the 8 edge angles (a_k = 2 pi k / 8 from t1), and the torque's sign
    (r x f, not f x r: a mirrored grasp, with the same quality, so only the explicit
    wrench below can tell).

    Six contacts at +-e_j on a sphere of radius L (L = 1) about c, normals -sigma e_j
    through the centre, t1 = e_(j+1): the edges are s in {+-e_a, +-e_b, (+-e_a +- e_b) /
    sqrt 2} (a, b the other axes). With d = (g, q): d.w = -sigma g_j + mu s.(g + sigma
    q x e_j).

    Upper bound: q* = (1, 1, 1) / sqrt 3, g = 0. Contact (j, sigma) gives
    mu sigma s.(q* x e_j); q* x e_j has components +-1/sqrt 3 on the two other axes, so the
    best edge is the diagonal along it, mu sqrt(2/3). Every contact reaches it with exactly
    one edge: a supporting hyperplane through 6 wrenches, so epsilon <= mu sqrt(2/3).

    Lower bound, pure torques (g = 0): h = mu max over axis pairs of O(q_a, q_b), with
    O(x, y) = max(|x|, |y|, (|x| + |y|) / sqrt 2) the octagon's support. With
    |q_1| >= |q_2| >= |q_3| and t = |q_2| / |q_1|: h / (mu |q|) >= max(1, (1 + t) / sqrt 2)
    / sqrt(1 + 2 t^2), which is >= sqrt(2/3) for t <= 1/2 (1 + 2t^2 <= 3/2) and for
    t in [1/2, 1] since (1 + t)^2 / 2 - 2/3 (1 + 2t^2) = (5t - 1)(1 - t) / 6 >= 0; equality
    only at t = 1, q = q*. Mixed force and torque: point reflection through c maps the
    grasp to itself and (f, t) to (-f, t), so h(g, q) = h(-g, q) >= h(0, q) by convexity;
    that the force part never lowers h below mu sqrt(2/3) |(g, q)| is checked by brute
    force here (200,000 random directions), not proved.
    """
    positions, normals, tangents = _octahedral_grasp(0.5)
    # Contact at +e_x, edge 0 (along t1 = e_y): f = (-1, mu, 0), torque e_x x f = (0, 0, mu).
    assert primitive_wrenches(positions, normals, 0.5, ORIGIN, 1.0, tangents)[0, 0] == (
        pytest.approx([-1, 0.5, 0, 0, 0, 0.5], abs=1e-15)
    )
    for mu in (0.2, 0.5, 1.0):
        positions, normals, tangents = _octahedral_grasp(mu)
        quality = grasp_quality(positions, normals, mu, ORIGIN, 1.0, tangents)
        assert quality.epsilon_l1 == pytest.approx(mu * math.sqrt(2 / 3), abs=1e-6)
        wrenches = primitive_wrenches(positions, normals, mu, ORIGIN, 1.0, tangents)
        assert _support(wrenches, _unit_directions(200_000, seed=1)).min() >= (
            mu * math.sqrt(2 / 3) - 1e-12
        )
        best = np.array([[0, 0, 0, 1, 1, 1]]) / math.sqrt(3)
        assert _support(wrenches, best)[0] == pytest.approx(mu * math.sqrt(2 / 3), abs=1e-12)
        assert quality.volume > 0


def _random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def test_rotating_and_translating_the_grasp_changes_nothing():
    """Guards: torques taken about the world origin instead of the reference point c, and a
    world-fixed tangent basis instead of the contacts' own (both break the invariance);
    also checks epsilon_linf >= epsilon_l1 (the L-infinity set contains the L1 one)."""
    rng = np.random.default_rng(3)
    theta = 2 * np.pi * np.arange(3) / 3 + rng.normal(scale=0.1, size=3)
    u = np.stack([np.cos(theta), np.sin(theta), rng.normal(scale=0.2, size=3)], axis=1)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    centre = np.array([0.01, -0.02, 0.03])
    positions = centre + 0.04 * u
    normals = -u + rng.normal(scale=0.1, size=(3, 3))
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    tangents = np.cross(normals, rng.normal(size=(3, 3)))
    base = grasp_quality(positions, normals, 0.6, centre, 0.03, tangents)
    assert base.epsilon_l1 > 0 and base.epsilon_linf >= base.epsilon_l1
    rotation, shift = _random_rotation(rng), np.array([0.5, -1.0, 2.0])
    moved = grasp_quality(
        positions @ rotation.T + shift,
        normals @ rotation.T,
        0.6,
        rotation @ centre + shift,
        0.03,
        tangents @ rotation.T,
    )
    for name in ("epsilon_l1", "epsilon_linf", "volume"):
        assert getattr(moved, name) == pytest.approx(getattr(base, name), rel=1e-9), name


def test_another_contact_never_lowers_epsilon_l1():
    """Guards: wrenches (or epsilon) normalised by the number of contacts, or contacts
    dropped from the union: with more contacts the L1 hull can only grow."""
    rng = np.random.default_rng(5)
    u = rng.normal(size=(9, 3))
    positions, normals, _ = _sphere_grasp(u, 0.4)
    previous = 0.0
    for n in range(2, 10):
        quality = grasp_quality(positions[:n], normals[:n], 0.4, ORIGIN, 1.0)
        assert quality.epsilon_l1 >= previous - 1e-12
        previous = quality.epsilon_l1
    assert previous > 0


def test_contacts_all_pushing_up_have_no_force_closure():
    """Guards: the clamp at 0 (the distance to the nearest facet returned with the origin
    outside the hull: abs(min offset)) and the volume reported without
    force closure. Five contacts on the lower hemisphere, normals tilted at random but all
    pushing up: every wrench has f_z > 0, so the origin is outside the hull."""
    rng = np.random.default_rng(7)
    azimuth = 2 * np.pi * np.arange(5) / 5 + rng.normal(scale=0.2, size=5)
    polar = np.radians(40.0 + rng.normal(scale=5.0, size=5))  # from the south pole
    u = np.stack(
        [np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), -np.cos(polar)],
        axis=1,
    )
    positions, normals, mu = _sphere_grasp(u, 0.3)
    normals = normals + rng.normal(scale=0.15, size=(5, 3))
    assert np.all(primitive_wrenches(positions, normals, mu, ORIGIN, 1.0)[..., 2] > 0)
    assert grasp_quality(positions, normals, mu, ORIGIN, 1.0) == GraspQuality(0.0, 0.0, 0.0, 5)


def _held_sphere_xml(touching: int, condim: int = 3) -> str:
    """A free sphere (r = 30 mm, centred at the origin, its body frame 10 mm above) with
    four fixed geoms at the tetrahedron's corners.

    Two are spheres, declared before the object (MuJoCo then makes the object geom2), two
    are boxes (a box's type comes after a sphere's: the object is geom1), so both normal
    orientations are exercised. The first ``touching`` press 1 mm into the object; the
    others stand 2 mm off, inside their 5 mm margin (contacts with dist > 0).
    """
    corners = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3)
    radius, size = 0.03, 0.01
    geoms = []
    for k, corner in enumerate(corners):
        gap = -0.001 if k < touching else 0.002
        centre = corner * (radius + size + gap)
        pos = " ".join(f"{x:.9f}" for x in centre)
        axis = " ".join(f"{x:.9f}" for x in corner)
        if k < 2:
            geoms.append(f'<geom name="finger{k}" type="sphere" size="{size}" pos="{pos}"/>')
        else:
            geoms.append(
                f'<geom name="finger{k}" type="box" size="0.02 0.02 {size}" pos="{pos}" '
                f'zaxis="{axis}"/>'
            )
    fingers = "\n    ".join(geoms[:2])
    pads = "\n    ".join(geoms[2:])
    return f"""
<mujoco>
  <option gravity="0 0 0"/>
  <default><geom friction="0.5 0.005 0.0001" margin="0.005" condim="{condim}"/></default>
  <worldbody>
    {fingers}
    <body name="object" pos="0 0 0.01">
      <freejoint/>
      <geom name="ball" type="sphere" size="{radius}" pos="0 0 -0.01" mass="0.1"/>
    </body>
    {pads}
  </worldbody>
</mujoco>"""


def _forward(touching: int, condim: int = 3):
    model = mujoco.MjModel.from_xml_string(_held_sphere_xml(touching, condim))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data, mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")


def test_from_mujoco_reads_a_held_sphere():
    """Guards: MuJoCo's geom1 -> geom2 normal used without flipping when the object is
    geom1 (or flipped when it is geom2), the body frame ``xpos`` taken for the centre of
    mass ``xipos`` (they differ by 10 mm here), friction not taken from the contact, and
    the radius of gyration's definition sqrt(trace(I) / (2 m))."""
    model, data, body = _forward(touching=4)
    contacts = object_contacts(model, data, body)
    assert len(contacts.positions) == 4
    ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "ball")
    sides = {int(data.contact[i].geom1 == ball) for i in range(data.ncon)}
    assert sides == {0, 1}  # the object is geom1 in some contacts and geom2 in others
    centre = data.xipos[body]
    inward = np.sum(contacts.normals * (centre - contacts.positions), axis=1)
    assert np.all(inward > 0.99 * np.linalg.norm(centre - contacts.positions, axis=1))
    assert np.allclose(contacts.friction, 0.5)
    assert radius_of_gyration(model, body) == pytest.approx(math.sqrt(0.6) * 0.03, rel=1e-9)
    quality = from_mujoco(model, data, body)
    assert not np.allclose(data.xpos[body], centre)
    expected = grasp_quality(
        contacts.positions,
        contacts.normals,
        0.5,
        data.geom_xpos[ball],
        math.sqrt(0.6) * 0.03,
        contacts.tangents,
    )
    for name in ("epsilon_l1", "volume"):
        assert getattr(quality, name) == pytest.approx(getattr(expected, name), rel=1e-12)
    assert quality.contacts == 4 and quality.epsilon_l1 > 0 and quality.volume > 0
    assert json.loads(json.dumps(quality.as_dict()))["force_closure"] is True
    # A frictionless override: 4 contacts through the centre cannot resist any torque.
    assert from_mujoco(model, data, body, friction=0.0).epsilon_l1 == 0.0


def test_from_mujoco_leaves_out_contacts_within_the_margin():
    """Guards: contacts with dist > 0 (inside the margin, not touching) counted as pushing:
    with one geom touching, the three standing off would otherwise make a force closure."""
    model, data, body = _forward(touching=1)
    assert data.ncon == 4 and int(np.sum(data.contact.dist[:4] > 0)) == 3
    assert len(object_contacts(model, data, body).positions) == 1
    assert from_mujoco(model, data, body) == GraspQuality(0.0, 0.0, 0.0, 1)


def test_from_mujoco_keeps_only_the_contacts_with_the_geoms_it_is_given():
    """``touching`` leaves out the other contacts (in a grasp scene: the table under the
    object). Mutation checked: the mask inverted keeps the others instead."""
    model, data, body = _forward(touching=4)
    fingers = [mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"finger{k}") for k in (0, 1)]
    assert from_mujoco(model, data, body, touching=fingers).contacts == 2
    assert from_mujoco(model, data, body, touching=[]) == GraspQuality(0.0, 0.0, 0.0, 0)
    assert from_mujoco(model, data, body, touching=range(model.ngeom)).contacts == 4


@pytest.mark.parametrize("mu, gamma", [(1.0, 0.3), (0.5, 0.2), (0.3, 0.05), (1.0, 1.0)])
def test_a_soft_antipodal_pair_matches_its_closed_form(mu, gamma):
    """Two soft contacts face to face on a unit sphere (r = L = 1), torsional friction
    gamma: no force closure without it, and with it (coordinates fx, the torque about the
    contacts' axis, and per contact the plane of its sliding edges and their torques) the
    nearest facet is the nearer of two:
    - the torque about the axis mixed with both contacts' sliding, at the octagon's edge
      mid-direction: 1 / sqrt(1 / gamma^2 + 1 / (mu cos(pi/8))^2);
    - the force along the axis mixed with one contact's sliding:
      1 / sqrt(1 + 2 / (mu cos(pi/8))^2).
    Mutation checked: the soft edges' torque ``gamma n`` divided by L twice (or not at all
    with L = 2 in the second call) misses the closed form."""
    positions = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    normals = -positions
    tangents = np.array([E[1], E[1]])
    c8 = math.cos(math.pi / 8)
    expected = min(
        1 / math.sqrt(1 / gamma**2 + 1 / (mu * c8) ** 2), 1 / math.sqrt(1 + 2 / (mu * c8) ** 2)
    )
    point = grasp_quality(positions, normals, mu, ORIGIN, 1.0, tangents)
    assert point.epsilon_l1 == 0 and point.volume == 0
    soft = grasp_quality(positions, normals, mu, ORIGIN, 1.0, tangents, torsion=gamma)
    assert soft.epsilon_l1 == pytest.approx(expected, abs=1e-9)
    assert soft.volume > 0 and soft.epsilon_linf >= soft.epsilon_l1
    # Everything in metres twice as large, L too: the same figures.
    scaled = grasp_quality(2 * positions, normals, mu, ORIGIN, 2.0, tangents, torsion=2 * gamma)
    assert scaled.epsilon_l1 == pytest.approx(expected, abs=1e-9)


def test_from_mujoco_reads_the_torsional_friction():
    """condim 4 contacts carry their torsional coefficient (``friction[2]`` of the contact,
    the geoms' 0.005 m) into the metric; condim 3 ones carry none. Mutation checked:
    ``friction[1]`` (the second sliding coefficient, 0.5) read instead."""
    model, data, body = _forward(touching=4, condim=4)  # 4 contacts: no L-infinity hull
    contacts = object_contacts(model, data, body)
    assert len(contacts.torsion) == 4 and np.allclose(contacts.torsion, 0.005)
    length = radius_of_gyration(model, body)
    args = (contacts.positions, contacts.normals, 0.5, data.xipos[body], length, contacts.tangents)
    soft = from_mujoco(model, data, body)
    assert soft.epsilon_l1 == pytest.approx(grasp_quality(*args, torsion=0.005).epsilon_l1)
    assert soft.epsilon_l1 > grasp_quality(*args).epsilon_l1
    model, data, body = _forward(touching=4)
    assert not object_contacts(model, data, body).torsion.any()
