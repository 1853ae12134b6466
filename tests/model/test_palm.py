"""The palm's prisms and its first web space: the extended thumb lies clear beside the palm
on any base, the pieces tile the uncut columns, and the numpy distances agree with MuJoCo."""

import mujoco
import numpy as np
import pytest

from mjhand.model.contacts import collision_pairs, pair_distances
from mjhand.model.geometry import hand_geometry
from mjhand.model.mjcf import model_root, xml_text
from mjhand.model.palm import palm_pieces, point_distances, segment_distances, web_space
from mjhand.search import default_space

PAPER_BASE = (12.0, 2.0, -5.0, 45.0)
BEST_BASE = (15.0, -1.0, -12.0, 55.0)
"""The default search's best base, as ``mjhand design`` reports it."""


def _zero_pose_clearance(spec) -> tuple[float, tuple[str, str]]:
    """The least distance [mm] between the extended thumb's links and the palm, every joint at
    0 (the fingers straight), and the pair."""
    model = mujoco.MjModel.from_xml_string(xml_text(model_root(hand_geometry(spec))))
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    thumb = {model.body(n).id for n in ("thumb_proximal", "thumb_distal")}
    palm = model.body("palm").id
    pairs = [
        p
        for p in collision_pairs(model)
        if {model.geom_bodyid[p.geom1], model.geom_bodyid[p.geom2]} & thumb
        and palm in (model.geom_bodyid[p.geom1], model.geom_bodyid[p.geom2])
    ]
    d = pair_distances(model, data, pairs, 0.05)
    k = int(np.argmin(d))
    return float(d[k]) * 1e3, (model.geom(pairs[k].geom1).name, model.geom(pairs[k].geom2).name)


@pytest.mark.parametrize("base", [PAPER_BASE, BEST_BASE])
def test_the_extended_thumb_clears_the_palm_by_1_mm(spec, base):
    """The paper's zero pose, the thumb flat beside the palm, is at least 1 mm from every palm
    geom (MuJoCo's distance), at the paper's base and at the search's best base.

    Mutation checked: ``web_clearance_mm = 0`` leaves 0.0 mm and fails; no cut at all (the
    old boxes) overlaps 9.8 mm."""
    clearance, pair = _zero_pose_clearance(spec.with_thumb_base(*base))
    assert clearance >= 1.0, (clearance, pair)


def test_the_web_space_follows_any_base_of_the_search_space(spec):
    """On bases drawn from the default search space, the extended thumb clears the palm by
    the clearance the spec asks for, less 0.1 mm for MuJoCo's mesh distance."""
    space = default_space(spec)
    rng = np.random.default_rng(7)
    bases = space.candidates()[rng.choice(space.size, 6, replace=False)]
    for base in bases:
        clearance, pair = _zero_pose_clearance(spec.with_thumb_base(*base))
        assert clearance >= spec.palm.web_clearance_mm - 0.1, (tuple(base), clearance, pair)


def test_a_column_the_cut_misses_stays_one_box(spec):
    """The ring and little columns, which the web space misses, stay boxes; what is left of
    the index and middle columns tiles each column less the notch: full-thickness pieces and
    relieved ones (palmar face raised), with no overlap (their areas add up)."""
    geometry = hand_geometry(spec)
    assert [p.is_box for p in geometry.palm if p.finger in ("ring", "little")] == [True, True]
    far = spec.with_thumb_base(-100.0, -100.0, -5.0, -135.0)  # a thumb far from the palm
    top = max(p.top for p in geometry.palm)
    uncut = palm_pieces(far, hand_geometry(far).chain("thumb"), geometry.palm_face, top)
    assert all(p.is_box for p in uncut) and len(uncut) == 4
    columns = [p.outline for p in uncut]
    web = web_space(spec, geometry.chain("thumb"), columns, geometry.palm_face, top)
    for finger in ("index", "middle"):
        column = next(p for p in uncut if p.finger == finger)
        pieces = [p for p in geometry.palm if p.finger == finger]
        assert len(pieces) >= 2 and not any(p.is_box for p in pieces)
        assert {p.bottom for p in pieces} == {geometry.palm_face, max(p.bottom for p in pieces)}
        lo, hi = column.outline.min(axis=0), column.outline.max(axis=0)
        grid = np.meshgrid(*(np.arange(a, b, 2e-4) + 1e-4 for a, b in zip(lo, hi, strict=True)))
        points = np.column_stack([g.ravel() for g in grid])
        notch = web.notch.contains(points).mean() * column.area
        assert sum(p.area for p in pieces) == pytest.approx(column.area - notch, rel=0.01)


def test_numpy_distances_match_mujoco(hand):
    """point_distances against mj_geomDistance from a 0.1 mm sphere, at 60 seeded points
    around the palm (outside: within 1e-5 m; inside: 0 where MuJoCo finds penetration), and
    segment_distances against a dense sampling of each segment."""
    geometry = hand.geometry
    mjspec = mujoco.MjSpec.from_string(hand.hand_xml)
    probe = mjspec.worldbody.add_body(name="probe", mocap=True)
    probe.add_geom(name="probe", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[1e-4, 0, 0])
    model = mjspec.compile()
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    lo = np.min([p.lo for p in geometry.palm], axis=0) - 0.01
    hi = np.max([p.hi for p in geometry.palm], axis=0) + 0.01
    points = rng.uniform(lo, hi, size=(60, 3))
    ours = point_distances(geometry.palm, points)
    palm = model.body("palm").id
    geoms = [model.geom(f"{p.name}_collision").id for p in geometry.palm]
    fromto = np.zeros(6)
    for point, distance in zip(points, ours, strict=True):
        mujoco.mj_kinematics(model, data)
        data.mocap_pos[0] = data.xpos[palm] + data.xmat[palm].reshape(3, 3) @ point
        mujoco.mj_kinematics(model, data)
        theirs = min(
            mujoco.mj_geomDistance(model, data, g, model.geom("probe").id, 0.1, fromto)
            for g in geoms
        )
        assert max(theirs + 1e-4, 0.0) == pytest.approx(distance, abs=1e-5), point
    q = rng.uniform(lo, hi, size=(60, 3))
    seg = segment_distances(geometry.palm, points, q)
    along = np.linspace(0.0, 1.0, 2001)
    for k in range(0, 60, 5):
        dense = point_distances(geometry.palm, points[k] + along[:, None] * (q[k] - points[k]))
        assert seg[k] == pytest.approx(dense.min(), abs=2e-6)


def test_every_mcp_target_stands_out_of_the_palm_of_a_placed_adult_hand():
    """A 190 x 85 mm hand's little finger is set back behind the ring column and low: the
    palm's face stays 1 mm above its MCP's palmar surface (not at the fingertip plane, 4.5 mm
    lower), so the thumb reaches the little MCP target at the design's base.

    Mutation checked: the face at the fingertip plane alone buries the target and the thumb
    misses it by 3.9 mm (``palm_ring_collision`` in the way)."""
    from mjhand.metrics.kapandji import run_kapandji
    from mjhand.model import build_model
    from mjhand.placement import place_fingers

    spec = place_fingers(190.0, 85.0).spec.with_thumb_base(28.0, 12.0, -24.0, 45.0)
    geometry = hand_geometry(spec)
    surfaces = [f.base_mm[2] - f.width_mm.proximal / 2 for f in spec.fingers]
    face = geometry.palm_face * 1e3
    assert face == pytest.approx(min(surfaces) + spec.palm.clearance_mm, abs=1e-6)
    assert face > geometry.fingertip_plane * 1e3 + spec.palm.clearance_mm
    model = build_model(spec).compile(scene=True)
    (result,) = run_kapandji(model, targets=["little_mcp"], clinical=False).targets
    assert result.reached, (result.error_mm, result.closest_pair)
