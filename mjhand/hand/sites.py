"""Where mjhand's tests look on a described hand: the hand frame and the target sites.

:func:`hand_frame`: the frame of the body ``palm`` that :func:`mjhand.hand.preparation.prepare`
adds when the palm body has another name. :func:`add_targets` and :func:`add_palm_crease`:
the targets, placed by the rules mjhand's own hands follow (:mod:`mjhand.model.geometry`),
from the model's joints and links:

- MCP target: the palmar surface over the MCP axis (anchor + palmar * r_proximal);
- fingertip pad: the distal end cap's centre + palmar * r_distal;
- PIP and DIP: creases, computed by :mod:`mjhand.metrics.targets` as for every hand;
- Kapandji positions 1, 2: the radial side of the index middle and distal phalanges, halfway;
- position 10, the distal palmar crease: between the ring and little MCPs, one little-finger
  width behind the little MCP, on the palm's palmar surface (a ray cast onto the palm geoms).

A link's direction runs from its joint to the next joint (or the fingertip); its palmar
direction is axis x link, the way its points move when it flexes. Every error is one line
naming the file, the field, the value and what is accepted
(:class:`mjhand.errors.HandError`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from mjhand.errors import HandError
from mjhand.hand.description import Chain, HandDescription
from mjhand.metrics.targets import link_radius, numeric_field
from mjhand.model.compiled import palm_bodies
from mjhand.names import FINGER_JOINTS, FINGER_LINKS, FINGERS
from mjhand.units import m_from_mm, mm_from_m

_CAPSULES = (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER))


def hand_frame(model, home, d: HandDescription, renames) -> tuple[np.ndarray, np.ndarray]:
    """The hand frame in the palm body's frame: origin at the wrist (the wrist joint, else the
    palm body's origin); x toward the middle MCP, y toward the thumb side across the index and
    little MCPs (or the description's palm.x, palm.y), made orthonormal; z = x * y (dorsal:
    the palmar side is -z)."""
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_kinematics(model, data)
    body = model.body(renames["body"].get(d.palm, d.palm)).id
    rot, pos = data.xmat[body].reshape(3, 3), data.xpos[body]

    def local(p):
        return (p - pos) @ rot

    anchor = {f: local(data.xanchor[model.joint(f"{f}_mcp").id]) for f in FINGERS}
    origin = np.zeros(3)
    if d.wrist_joint is not None:
        origin = local(data.xanchor[model.joint(d.wrist_joint).id])
    if d.palm_axes is not None:
        x, y = (np.array(v, dtype=float) for v in d.palm_axes)
        x /= np.linalg.norm(x)
    else:
        x = anchor["middle"] - origin
        x /= np.linalg.norm(x)
        y = anchor["index"] - anchor["little"]
        if d.side == "left":
            y = -y
    y = y - (y @ x) * x
    y /= np.linalg.norm(y)
    z = np.cross(x, y)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.column_stack([x, y, z]).ravel())
    return origin, quat


def _anchor_in(model: mujoco.MjModel, joint: int, body: int) -> np.ndarray:
    """A joint's anchor in the frame of ``body`` (its own body or that body's parent)."""
    own = int(model.jnt_bodyid[joint])
    if own == body:
        return model.jnt_pos[joint].copy()
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.body_quat[own])
    return model.body_pos[own] + rot.reshape(3, 3) @ model.jnt_pos[joint]


def _distal_cap(model: mujoco.MjModel, body: int, anchor: np.ndarray, chain: Chain, where: str):
    """(end-cap centre, unit link direction) of a distal link in its body frame."""
    if chain.tip_mm is not None:
        tip = m_from_mm(np.array(chain.tip_mm))
        link = (tip - anchor) / np.linalg.norm(tip - anchor)
        return tip - link_radius(model, body) * link, link
    geom = model.geom(f"{model.body(body).name}_collision")
    if int(model.geom_type[geom.id]) not in _CAPSULES:
        raise HandError(
            f"{where}: {geom.name!r} is not a capsule; give tip_mm to place the fingertip"
        )
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.geom_quat[geom.id])
    axis = rot.reshape(3, 3)[:, 2]
    ends = [model.geom_pos[geom.id] + s * model.geom_size[geom.id, 1] * axis for s in (-1, 1)]
    cap = max(ends, key=lambda e: float(np.linalg.norm(e - anchor)))
    return cap, (cap - anchor) / np.linalg.norm(cap - anchor)


def _link_of(model, bodies: list[int], joints: list[int], k: int) -> np.ndarray:
    """Unit direction of link k (0 proximal, 1 middle) of a finger: joint k to joint k + 1."""
    a = model.jnt_pos[joints[k]]
    b = _anchor_in(model, joints[k + 1], bodies[k])
    return (b - a) / np.linalg.norm(b - a)


def _surface(model: mujoco.MjModel, body: int, point: np.ndarray, direction: np.ndarray) -> float:
    """How far from ``point`` (body frame), along the unit ``direction``, the link's surface
    lies [m]: its collision capsule's radius plus the offset of the capsule's axis (at its
    point nearest ``point``) along ``direction``; the link's radius when it has no capsule.
    Rounded to a picometre (as the sites)."""
    radius = link_radius(model, body)
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{model.body(body).name}_collision")
    numeric = mujoco.mj_name2id(
        model, mujoco.mjtObj.mjOBJ_NUMERIC, f"{model.body(body).name}_radius"
    )
    if geom < 0 or numeric >= 0 or int(model.geom_type[geom]) not in _CAPSULES:
        return radius
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.geom_quat[geom])
    axis = rot.reshape(3, 3)[:, 2]
    centre, half = model.geom_pos[geom], model.geom_size[geom, 1]
    nearest = centre + np.clip((point - centre) @ axis, -half, half) * axis
    return float(np.round(radius + (nearest - point) @ direction, 12)) + 0.0


def _palmar(model: mujoco.MjModel, joint: int, link: np.ndarray, body: int) -> np.ndarray:
    given = numeric_field(model, f"{model.body(body).name}_palmar", 3)
    palmar = np.cross(model.jnt_axis[joint], link) if given is None else given
    return palmar / np.linalg.norm(palmar)


def _set_site(spec: mujoco.MjSpec, body: str, name: str, pos: np.ndarray) -> None:
    """Place a site, rounded to a picometre: the frame arithmetic's noise (1e-17 m) does not
    show, and mjhand's own hands get their sites back bit for bit."""
    pos = np.round(np.asarray(pos, dtype=float), 12) + 0.0
    site = next((s for s in spec.sites if s.name == name), None)
    if site is not None and site.parent.name == body:
        site.pos = pos
        return
    if site is not None:
        spec.delete(site)
    spec.body(body).add_site(name=name, pos=pos, group=4, size=[0.0015, 0, 0])


def add_targets(spec: mujoco.MjSpec, model: mujoco.MjModel, d: HandDescription, home) -> None:
    """Pulp, MCP and fingertip targets, fingertips and the index's lateral targets."""
    where = f"hand description {d.source}"
    for finger in FINGERS:
        chain = d.fingers[finger]
        bodies = [model.body(f"{finger}_{b}").id for b in FINGER_LINKS]
        joints = [model.joint(f"{finger}_{j}").id for j in FINGER_JOINTS]
        mcp = model.jnt_pos[joints[0]].copy()
        pip = _anchor_in(model, joints[1], bodies[0])
        link = (pip - mcp) / np.linalg.norm(pip - mcp)
        palmar = _palmar(model, joints[0], link, bodies[0])
        r = [link_radius(model, b) for b in bodies]
        r_mcp = _surface(model, bodies[0], mcp, palmar)
        _set_site(spec, f"{finger}_proximal", f"{finger}_mcp_target", mcp + palmar * r_mcp)
        dip = _anchor_in(model, joints[2], bodies[1])
        own = model.jnt_pos[joints[1]]
        cap, link_d = _distal_cap(model, bodies[2], model.jnt_pos[joints[2]], chain, where)
        palmar_d = _palmar(model, joints[2], link_d, bodies[2])
        link_m = (dip - own) / np.linalg.norm(dip - own)
        palmar_m = _palmar(model, joints[1], link_m, bodies[1])
        # The creases' radii: each link's palmar surface from the joint axis (a capsule off
        # the joint axis moves it); mjhand.metrics.targets reads them as <joint>_radii.
        for k, palmar_k in ((1, palmar_m), (2, palmar_d)):
            joint = joints[k]
            before = _anchor_in(model, joint, bodies[k - 1])
            palmar_before = _palmar(
                model, joints[k - 1], _link_of(model, bodies, joints, k - 1), bodies[k - 1]
            )
            radii = [
                _surface(model, bodies[k - 1], before, palmar_before),
                _surface(model, bodies[k], model.jnt_pos[joint], palmar_k),
            ]
            if radii != [r[k - 1], r[k]]:
                spec.add_numeric(name=f"{model.joint(joint).name}_radii", data=radii)
        _set_site(spec, f"{finger}_distal", f"{finger}_tip_target", cap + palmar_d * r[2])
        _set_site(spec, f"{finger}_distal", f"{finger}_tip", cap + r[2] * link_d)
        if finger == "index":
            sign = 1.0 if d.side == "right" else -1.0
            lateral_m = sign * np.cross(link_m, palmar_m)
            middle = own + np.linalg.norm(dip - own) / 2 * link_m
            middle = middle + lateral_m * _surface(model, bodies[1], middle, lateral_m)
            _set_site(spec, "index_middle", "index_middle_lateral_target", middle)
            base = model.jnt_pos[joints[2]]
            lateral_d = sign * np.cross(link_d, palmar_d)
            distal = base + (cap - base) / 2
            distal = distal + lateral_d * _surface(model, bodies[2], distal, lateral_d)
            _set_site(spec, "index_distal", "index_distal_lateral_target", distal)
    thumb = model.body("thumb_distal").id
    ip = model.joint("thumb_ip").id
    cap, link = _distal_cap(model, thumb, model.jnt_pos[ip], d.thumb, where)
    _set_site(spec, "thumb_distal", "thumb_tip", cap + link_radius(model, thumb) * link)
    if d.thumb.pulp_mm is not None:
        _set_site(spec, "thumb_distal", "thumb_pulp", m_from_mm(np.array(d.thumb.pulp_mm)))
    elif d.thumb.pulp_site != "thumb_pulp":
        site = model.site(d.thumb.pulp_site)
        if model.site_bodyid[site.id] != thumb:
            raise HandError(
                f"{where}: thumb.pulp_site = {d.thumb.pulp_site!r} is not on the thumb's "
                "distal body"
            )
        _set_site(spec, "thumb_distal", "thumb_pulp", model.site_pos[site.id].copy())


def add_palm_crease(spec, model, data, palm: int, held: frozenset[int] = frozenset()) -> None:
    """Kapandji position 10 on the palm's palmar surface (see the module docstring); ``held``:
    bodies between the palm and a finger whose joints are held fixed (a knuckle, the little
    finger's metacarpal), palm as well."""
    rot, origin = data.xmat[palm].reshape(3, 3), data.xpos[palm]
    ring = (data.xanchor[model.joint("ring_mcp").id] - origin) @ rot
    little = (data.xanchor[model.joint("little_mcp").id] - origin) @ rot
    r_little = link_radius(model, model.body("little_proximal").id)
    point = np.array([little[0] - 2 * r_little, (ring[1] + little[1]) / 2.0, 0.0])
    # A ray from far on the palmar side (-z) toward +z; the first palm geom it meets.
    start = origin + rot @ (point - np.array([0.0, 0.0, 0.5]))
    direction = rot[:, 2].copy()
    bodies = palm_bodies(model) | held
    best = np.inf
    for g in range(model.ngeom):
        if model.geom_bodyid[g] not in bodies:
            continue
        if not (model.geom_contype[g] or model.geom_conaffinity[g]):
            continue
        if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:  # a palm prism
            hit = mujoco.mj_rayMesh(model, data, g, start, direction)
        else:
            hit = mujoco.mju_rayGeom(
                data.geom_xpos[g],
                data.geom_xmat[g],
                model.geom_size[g],
                start,
                direction,
                int(model.geom_type[g]),
            )
        if hit >= 0:
            best = min(best, hit)
    if not np.isfinite(best):
        raise HandError(
            f"{model.body(palm).name}: no palm collision geom under the distal palmar crease "
            f"({', '.join(f'{v:.1f}' for v in mm_from_m(point[:2]))} mm in the hand frame)"
        )
    point[2] = best - 0.5
    body = model.body(palm).name
    _set_site(spec, body, "palm_crease_target", point)
