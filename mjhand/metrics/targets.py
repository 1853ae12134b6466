"""The Kapandji targets on a finger, as points that move with the finger.

The MCP and fingertip targets are fixed on one link: the palmar surface over the MCP axis,
and the middle of the fingertip pad. They are sites of the model (``<finger>_mcp_target``,
``<finger>_tip_target``).

A PIP or DIP target is the palmar *crease* of that joint. When the joint flexes by q, the
palmar surfaces of the two links meeting there cross; the crease is where they cross, on the
palmar side. A point fixed on one link would sink about r (1 - cos q) into the other link's
capsule as the joint flexes, and could not be touched without penetration. In the flexion
plane of the joint, in the distal-side link's frame (x along that link, n its palmar side),
with r_p and r_d the capsule radii of the proximal-side and distal-side links:

- equal radii r: on the bisector, r / cos(q/2) from the joint axis;
- unequal radii: where the two links' palmar lines (each offset by its radius from its
  link's axis) intersect;
- at small flexion, where those lines meet only beyond the thicker link's end-cap sphere
  (centred on the joint): the point where the thinner link's palmar line leaves that sphere.

The point moves with q; :func:`crease_offset` gives it and :func:`crease_derivative` its
derivative, which the contact IK adds to its Jacobian. Nothing here touches an
``MjModel``: the target is computed, never written into a shared model.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from mjhand.errors import ModelError
from mjhand.model.geometry import Chain
from mjhand.names import CREASE_JOINTS

_X = np.array([1.0, 0.0, 0.0])
_H = 1e-6
"""Finite-difference step of the crease derivative [rad]."""


def crease_offset(q: np.ndarray, r_proximal: float, r_distal: float) -> np.ndarray:
    """The crease in the distal-side link's frame, as (along x, along palmar) [m].

    Args:
        q: joint flexion (any shape) [rad], 0 or more.
        r_proximal: capsule radius of the link before the joint [m].
        r_distal: capsule radius of the link after the joint [m].

    Returns:
        array of shape ``q.shape + (2,)``.
    """
    if np.ndim(q) == 0:
        return np.array(_offset_scalar(float(q), r_proximal, r_distal))
    q = np.asarray(q, dtype=float)
    if r_proximal >= r_distal:
        t = _exit(q, r_proximal, r_distal)
        return np.stack([t, np.full_like(q, r_distal)], axis=-1)
    # Mirror image: the proximal-side link's palmar line leaving the distal link's end cap,
    # at s behind the joint along the proximal link.
    s = _exit(q, r_distal, r_proximal)
    c, n = np.cos(q), np.sin(q)
    return np.stack([-s * c + r_proximal * n, s * n + r_proximal * c], axis=-1)


def _exit(q: np.ndarray, r_thick: float, r_thin: float) -> np.ndarray:
    """How far along the thinner link's palmar line it leaves the thicker capsule [m]."""
    s, c = np.sin(q), np.cos(q)
    cap = np.sqrt(max(r_thick**2 - r_thin**2, 0.0))
    with np.errstate(divide="ignore", invalid="ignore"):
        line = (r_thick - r_thin * c) / s
        # Where the lines cross, measured along the thicker link from the joint: behind the
        # joint (<= 0) the thicker link's palmar surface is its cylinder, else its end cap.
        behind = line * c - r_thin * s
    use_line = (s > 1e-9) & (behind <= 0.0)
    return np.where(use_line, line, cap)


def _offset_scalar(q: float, r_proximal: float, r_distal: float) -> tuple[float, float]:
    """:func:`crease_offset` for one angle, without array overhead (the IK's inner loop)."""
    if r_proximal >= r_distal:
        return _exit_scalar(q, r_proximal, r_distal), r_distal
    t = _exit_scalar(q, r_distal, r_proximal)
    c, n = math.cos(q), math.sin(q)
    return -t * c + r_proximal * n, t * n + r_proximal * c


def _exit_scalar(q: float, r_thick: float, r_thin: float) -> float:
    s, c = math.sin(q), math.cos(q)
    if s > 1e-9:
        line = (r_thick - r_thin * c) / s
        if line * c - r_thin * s <= 0.0:
            return line
    return math.sqrt(max(r_thick**2 - r_thin**2, 0.0))


def crease_point(
    q: np.ndarray | float,
    r_proximal: float,
    r_distal: float,
    palmar: np.ndarray,
    link: np.ndarray = _X,
) -> np.ndarray:
    """The crease in the distal-side link's body frame, shape ``q.shape + (3,)`` [m],
    from the joint; ``link`` is the unit direction of that link (its body x for mjhand's
    hands)."""
    if np.ndim(q) == 0:
        along, normal = _offset_scalar(float(q), r_proximal, r_distal)
        return along * link + normal * palmar
    along, normal = np.moveaxis(crease_offset(np.asarray(q), r_proximal, r_distal), -1, 0)
    return along[..., None] * link + normal[..., None] * palmar


def crease_derivative(
    q: float,
    r_proximal: float,
    r_distal: float,
    palmar: np.ndarray,
    link: np.ndarray = _X,
) -> np.ndarray:
    """d crease_point / dq in the body frame [m/rad], by a central difference."""
    q = max(float(q), _H)
    lo = crease_point(q - _H, r_proximal, r_distal, palmar, link)
    return (crease_point(q + _H, r_proximal, r_distal, palmar, link) - lo) / (2 * _H)


@dataclass(frozen=True)
class TargetPoint:
    """A target on a compiled hand model: a site, or a joint crease that moves with q.

    Build with :func:`target_point`.
    """

    name: str
    body: int
    """Body the point moves with."""
    offset: np.ndarray | None
    """A fixed point in the body frame [m] (sites), or None for a crease."""
    joint: int = -1
    """The crease's joint (its qpos and dof address come from it)."""
    radii: tuple[float, float] = (0.0, 0.0)
    """(proximal-side, distal-side) capsule radii at the crease [m]."""
    palmar: np.ndarray | None = None
    """Palmar direction of the crease's link in its body frame."""
    link: np.ndarray | None = None
    """Unit direction of the crease's link (the distal-side one) in its body frame (None:
    its x axis)."""
    anchor: np.ndarray | None = None
    """The crease joint's position in the body frame [m] (None: the body origin)."""

    @property
    def crease_palmar(self) -> np.ndarray:
        """A crease's palmar direction (:func:`target_point` gives every crease one)."""
        assert self.palmar is not None, f"{self.name!r} is a site, not a crease"
        return self.palmar

    def local(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The point in its body frame at the current configuration [m]."""
        if self.offset is not None:
            return self.offset
        q = data.qpos[model.jnt_qposadr[self.joint]]
        return self.crease(np.asarray(q))

    def crease(self, q: np.ndarray) -> np.ndarray:
        """The crease at joint angles ``q`` (any shape) [rad], body frame, ``q.shape + (3,)``
        [m]."""
        point = crease_point(
            q, *self.radii, self.crease_palmar, _X if self.link is None else self.link
        )
        return point if self.anchor is None else point + self.anchor

    def position(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """World position (needs ``mj_kinematics`` or ``mj_forward`` first) [m]."""
        rot = data.xmat[self.body].reshape(3, 3)
        return data.xpos[self.body] + rot @ self.local(model, data)

    def jacobian(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """d position / d qvel, (3, nv) (needs ``mj_comPos`` too, as after ``mj_forward``)."""
        jac = np.zeros((3, model.nv))
        mujoco.mj_jac(model, data, jac, None, self.position(model, data), self.body)
        if self.offset is None:
            q = data.qpos[model.jnt_qposadr[self.joint]]
            rot = data.xmat[self.body].reshape(3, 3)
            link = _X if self.link is None else self.link
            jac[:, model.jnt_dofadr[self.joint]] += rot @ crease_derivative(
                q, *self.radii, self.crease_palmar, link
            )
        return jac


def target_point(model: mujoco.MjModel, name: str) -> TargetPoint:
    """The target called ``name`` on a model that follows mjhand's names.

    ``<finger>_pip_target`` and ``<finger>_dip_target`` are creases (computed from the joint
    ``<finger>_pip|dip``, the radii of the two bodies meeting there (:func:`link_radius`, or
    the custom numeric ``<joint>_radii``: a hand description's, where a link's surface is not
    one radius from the joint axis), the joint axis and the link's direction); any other
    name is a site of the model.

    The link's direction is from the joint to the next one (``<finger>_dip``) or to the
    fingertip site ``<finger>_tip``, made perpendicular to the axis (body x when neither
    exists); the palmar direction is axis x link, the way a point of the link moves when the
    joint flexes, unless the model holds a custom numeric ``<body>_palmar`` (3 values, a
    hand description's override).
    """
    finger, _, rest = name.partition("_")
    joint_name = f"{finger}_{rest.removesuffix('_target')}"
    if rest in (f"{j}_target" for j in CREASE_JOINTS):
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, joint_name)
        if joint < 0:
            raise ModelError(
                f"model has no joint named {joint_name!r} for the crease target {name!r}; "
                "accepted: a model following mjhand's naming scheme (mjhand build writes one)"
            )
        body = int(model.jnt_bodyid[joint])
        parent = int(model.body_parentid[body])
        axis = model.jnt_axis[joint]
        anchor = model.jnt_pos[joint].copy()
        link = _link_direction(model, finger, rest.removesuffix("_target"), body, anchor, axis)
        palmar = numeric_field(model, f"{model.body(body).name}_palmar", 3)
        if palmar is None:
            palmar = np.cross(axis, link)
        palmar = palmar / np.linalg.norm(palmar)
        custom = numeric_field(model, f"{joint_name}_radii", 2)
        r_proximal, r_distal = (
            (link_radius(model, parent), link_radius(model, body)) if custom is None else custom
        )
        radii = (float(r_proximal), float(r_distal))
        return TargetPoint(
            name, body, None, joint, radii, palmar, link, anchor if anchor.any() else None
        )
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if site < 0:
        raise ModelError(
            f"model has no site named {name!r}; accepted: a model following mjhand's naming "
            "scheme (mjhand build writes one)"
        )
    return TargetPoint(name, int(model.site_bodyid[site]), model.site_pos[site].copy())


def link_radius(model: mujoco.MjModel, body: int) -> float:
    """A link's radius [m]: the custom numeric ``<body>_radius`` if the model has one (a hand
    description's), else the radius of its collision geom ``<body>_collision``."""
    name = model.body(body).name
    radius = numeric_field(model, f"{name}_radius", 1)
    if radius is not None:
        return float(radius[0])
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{name}_collision")
    if geom < 0:
        raise ModelError(
            f"model has no collision geom {name + '_collision'!r}; a crease target needs one"
        )
    return float(model.geom_size[geom, 0])


def numeric_field(model: mujoco.MjModel, name: str, size: int) -> np.ndarray | None:
    k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, name)
    if k < 0:
        return None
    adr, n = model.numeric_adr[k], model.numeric_size[k]
    if n != size:
        raise ModelError(f"model numeric {name!r} has {n} values; accepted: {size}")
    return model.numeric_data[adr : adr + n].copy()


def _link_direction(
    model: mujoco.MjModel,
    finger: str,
    joint: str,
    body: int,
    anchor: np.ndarray,
    axis: np.ndarray,
) -> np.ndarray:
    """The crease link's unit direction in its body frame, perpendicular to ``axis``."""
    if joint == "pip":
        nxt = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"{finger}_dip")
        if nxt < 0 or model.body_parentid[model.jnt_bodyid[nxt]] != body:
            return _X
        child = int(model.jnt_bodyid[nxt])
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.body_quat[child])
        end = model.body_pos[child] + rot.reshape(3, 3) @ model.jnt_pos[nxt]
    else:
        tip = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{finger}_tip")
        if tip < 0 or model.site_bodyid[tip] != body:
            return _X
        end = model.site_pos[tip]
    link = end - anchor
    link = link - (link @ axis) * axis
    return link / np.linalg.norm(link)


def chain_target(chain: Chain, position: str) -> tuple[int, Callable[[np.ndarray], np.ndarray]]:
    """A finger's target for the numpy kinematics: (link index, local(q_chain)).

    ``local`` maps the chain's joint angles (N, 3) [rad] to the target in that link's frame
    (N, 3) [m]; for ``mcp`` and ``tip`` it is the fixed site.
    """
    if position in CREASE_JOINTS:
        k = 1 + CREASE_JOINTS.index(position)
        radii = (chain.links[k - 1].radius, chain.links[k].radius)
        palmar = chain.links[k].palmar
        return k, lambda q: crease_point(q[:, k], *radii, palmar)
    k, pos = chain.site(f"{chain.name}_{position}_target")
    return k, lambda q: np.broadcast_to(pos, (len(q), 3))


def target_positions(geometry, q: np.ndarray, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Kapandji targets ``<finger>_<mcp|pip|dip|tip>`` for configurations ``q`` (N, 16) [rad],
    in the hand frame (N, 3) [m]: the numpy counterpart of :func:`target_point`."""
    from mjhand.model.kinematics import link_frames

    q = np.atleast_2d(q)
    out, column = {}, 0
    for chain in geometry.chains:
        columns = q[:, column : column + len(chain.joints)]
        column += len(chain.joints)
        wanted = [n for n in names if n.startswith(f"{chain.name}_")]
        if not wanted:
            continue
        frames = link_frames(chain, columns)
        for name in wanted:
            k, local = chain_target(chain, name.split("_", 1)[1])
            rot, pos = frames[k]
            out[name] = pos + np.einsum("nij,nj->ni", rot, local(columns))
    return out
