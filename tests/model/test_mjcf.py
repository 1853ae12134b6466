"""The generated MJCF: structure, names, dynamics, couplings, mass."""

import mujoco
import numpy as np
import pytest

from mjhand.build import step_check
from mjhand.model.mjcf import CAMERAS
from mjhand.names import FINGERS
from mjhand.units import mm_from_m

JOINTS = [f"{f}_{j}" for f in FINGERS for j in ("mcp", "pip", "dip")] + [
    "thumb_cmc_abd",
    "thumb_cmc_flex",
    "thumb_mcp",
    "thumb_ip",
]


ACTUATORS = ["index", "middle", "ring", "little", "thumb_abd", "thumb_flex", "thumb_curl"]


COUPLING_TOL = 0.02  # [rad]


def _names(model, obj, count):
    return [mujoco.mj_id2name(model, obj, i) for i in range(count)]


def test_structure(scene_model):
    m = scene_model
    assert _names(m, mujoco.mjtObj.mjOBJ_JOINT, m.njnt) == JOINTS
    assert all(m.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE for i in range(m.njnt))
    assert _names(m, mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu) == ACTUATORS
    assert m.nu == 7
    eq_types = [m.eq_type[i] for i in range(m.neq)]
    assert eq_types.count(mujoco.mjtEq.mjEQ_JOINT) == 8
    assert eq_types.count(mujoco.mjtEq.mjEQ_TENDON) == 1
    assert m.ntendon == 1
    # Position actuators with ctrlrange equal to their joint's range.
    for i in range(m.nu):
        joint = m.actuator_trnid[i, 0]
        np.testing.assert_allclose(m.actuator_ctrlrange[i], m.jnt_range[joint])
        assert m.actuator_forcelimited[i] and m.actuator_forcerange[i, 1] > 0
    assert all(m.dof_armature > 0) and all(m.dof_damping > 0)


def test_everything_is_named(scene_model):
    m = scene_model
    for obj, count in (
        (mujoco.mjtObj.mjOBJ_BODY, m.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, m.njnt),
        (mujoco.mjtObj.mjOBJ_GEOM, m.ngeom),
        (mujoco.mjtObj.mjOBJ_SITE, m.nsite),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu),
        (mujoco.mjtObj.mjOBJ_EQUALITY, m.neq),
        (mujoco.mjtObj.mjOBJ_TENDON, m.ntendon),
        (mujoco.mjtObj.mjOBJ_CAMERA, m.ncam),
    ):
        names = _names(m, obj, count)[1 if obj == mujoco.mjtObj.mjOBJ_BODY else 0 :]
        assert all(names), f"unnamed {obj}: {names}"


def test_sites_and_cameras(scene_model):
    m = scene_model
    sites = set(_names(m, mujoco.mjtObj.mjOBJ_SITE, m.nsite))
    for finger in FINGERS:
        for position in ("mcp", "tip"):
            assert f"{finger}_{position}_target" in sites
        # The PIP and DIP targets are creases that move with the joint: not sites.
        assert not {f"{finger}_pip_target", f"{finger}_dip_target"} & sites
        assert f"{finger}_tip" in sites and f"{finger}_nail" in sites
    assert {"thumb_pulp", "thumb_tip"} <= sites
    assert all(m.site_group[i] >= 3 for i in range(m.nsite)), "sites must be hidden"
    assert set(CAMERAS) >= {"front", "palm", "side"}
    assert set(_names(m, mujoco.mjtObj.mjOBJ_CAMERA, m.ncam)) == set(CAMERAS)


def test_geom_groups(scene_model):
    m = scene_model
    for i in range(m.ngeom):
        name = m.geom(i).name
        if name.endswith("_collision"):
            assert m.geom_group[i] == 3 and m.geom_contype[i] == 1
            # Capsules for the links, boxes and convex meshes (the prisms of the palm's web
            # space) for the palm.
            kinds = [mujoco.mjtGeom.mjGEOM_CAPSULE]
            if m.geom_bodyid[i] == m.body("palm").id:
                kinds += [mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_MESH]
            assert m.geom_type[i] in [int(k) for k in kinds], name
        elif name.endswith("_visual"):
            assert m.geom_group[i] == 2 and m.geom_contype[i] == 0 and m.geom_conaffinity[i] == 0


def test_no_exclusion_between_thumb_and_fingers(scene_model):
    m = scene_model
    thumb = {m.body(n).id for n in ("thumb_metacarpal", "thumb_proximal", "thumb_distal")}
    for signature in m.exclude_signature:
        b1, b2 = signature >> 16, signature & 0xFFFF
        assert m.body(b1).name == "palm" or m.body(b2).name == "palm"
        assert not ({b1, b2} & thumb and {b1, b2} - thumb - {m.body("palm").id})


def test_menagerie_step_under_pseudo_random_controls(hand, scene_model):
    """2 s of Halton-sequence controls: no MuJoCo warning, couplings held throughout."""
    check = step_check(hand, scene_model)
    assert check.warnings == 0
    assert check.finite
    assert check.coupling_error_rad <= COUPLING_TOL, f"coupling error {check.coupling_error_rad}"
    assert check.passed


def _settle(model, data, seconds=1.0):
    for _ in range(round(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)


@pytest.mark.parametrize("actuator", ACTUATORS)
def test_each_actuator_drives_its_joints(hand, scene_model, home_data, actuator):
    """From home, drive one actuator across its range; its joints, and only they, move.

    An actuator at the top of its range at home (``thumb_flex``: the thumb stands out in
    front of the palm) is driven a quarter of its range back instead: farther, the thumb
    lands on the flexed-in fingers' side.
    """
    m, d = scene_model, home_data
    a = m.actuator(actuator).id
    lo, hi = m.actuator_ctrlrange[a]
    leader = m.actuator(actuator).trnid[0]
    start = d.qpos.copy()
    target = hi - (hi - lo) / 4 if np.isclose(d.ctrl[a], hi) else hi
    d.ctrl[a] = target
    _settle(m, d)
    ratio = {
        c.follower: c.ratio for c in hand.geometry.couplings if c.leader == m.joint(leader).name
    }
    moved = {m.joint(leader).name, *ratio}
    travel = abs(d.qpos[m.jnt_qposadr[leader]] - start[m.jnt_qposadr[leader]])
    assert abs(d.qpos[m.jnt_qposadr[leader]] - target) < np.radians(3.0)
    for j in range(m.njnt):
        change = abs(d.qpos[m.jnt_qposadr[j]] - start[m.jnt_qposadr[j]])
        if m.joint(j).name in moved:
            assert change > 0.8 * travel * ratio.get(m.joint(j).name, 1.0)
        else:
            assert change < np.radians(2.0), m.joint(j).name
    assert sum(w.number for w in d.warning) == 0


def test_flexed_fingertips_land_on_one_plane(hand, scene_model, home_data):
    """Fist from home: index, middle and ring tips within 1.5 mm of the palm's tip plane."""
    m, d = scene_model, home_data
    for finger in FINGERS:
        d.ctrl[m.actuator(finger).id] = m.actuator_ctrlrange[m.actuator(finger).id, 1]
    _settle(m, d)
    rot, pos = d.body("palm").xmat.reshape(3, 3), d.body("palm").xpos
    z = {f: float(mm_from_m(((d.site(f"{f}_tip").xpos - pos) @ rot)[2])) for f in FINGERS}
    plane = float(mm_from_m(hand.geometry.fingertip_plane))
    for finger in ("index", "middle", "ring"):
        assert abs(z[finger] - plane) <= 1.5, (finger, z, plane)
    # The paper's little-finger base height puts its tip 1 mm below the others
    # (design-method.md section 4): reported, not hidden.
    assert z["little"] < plane
    assert abs(z["little"] - plane) < 1.5
    assert d.ncon == 0 or all(c.dist > -5e-4 for c in d.contact[: d.ncon])


def test_mass_is_plausible(scene_model):
    mass = scene_model.body_mass.sum()
    assert 0.1 < mass < 0.6, f"{mass:.3f} kg"
