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
from mjhand.geometry import Chain

CREASE_JOINTS = ("pip", "dip")
"""Joints whose target is a crease; ``mcp`` and ``tip`` targets are sites."""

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
    q: np.ndarray, r_proximal: float, r_distal: float, palmar: np.ndarray
) -> np.ndarray:
    """The crease in the distal-side link's body frame, shape ``q.shape + (3,)`` [m]."""
    if np.ndim(q) == 0:
        along, normal = _offset_scalar(float(q), r_proximal, r_distal)
        return along * _X + normal * palmar
    along, normal = np.moveaxis(crease_offset(q, r_proximal, r_distal), -1, 0)
    return along[..., None] * _X + normal[..., None] * palmar


def crease_derivative(
    q: float, r_proximal: float, r_distal: float, palmar: np.ndarray
) -> np.ndarray:
    """d crease_point / dq in the body frame [m/rad], by a central difference."""
    q = max(float(q), _H)
    lo = crease_point(q - _H, r_proximal, r_distal, palmar)
    return (crease_point(q + _H, r_proximal, r_distal, palmar) - lo) / (2 * _H)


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

    def local(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """The point in its body frame at the current configuration [m]."""
        if self.offset is not None:
            return self.offset
        q = data.qpos[model.jnt_qposadr[self.joint]]
        return crease_point(np.asarray(q), *self.radii, self.palmar)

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
            jac[:, model.jnt_dofadr[self.joint]] += rot @ crease_derivative(
                q, *self.radii, self.palmar
            )
        return jac


def target_point(model: mujoco.MjModel, name: str) -> TargetPoint:
    """The target called ``name`` on a model that follows mjhand's names.

    ``<finger>_pip_target`` and ``<finger>_dip_target`` are creases (computed from the joint
    ``<finger>_pip|dip``, the capsules ``<link>_collision`` of the two bodies meeting there
    and the joint axis); any other name is a site of the model.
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
        palmar = np.cross(axis, _X)
        palmar /= np.linalg.norm(palmar)
        radii = (_capsule_radius(model, parent), _capsule_radius(model, body))
        return TargetPoint(name, body, None, joint, radii, palmar)
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name)
    if site < 0:
        raise ModelError(
            f"model has no site named {name!r}; accepted: a model following mjhand's naming "
            "scheme (mjhand build writes one)"
        )
    return TargetPoint(name, int(model.site_bodyid[site]), model.site_pos[site].copy())


def _capsule_radius(model: mujoco.MjModel, body: int) -> float:
    name = f"{model.body(body).name}_collision"
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, name)
    if geom < 0:
        raise ModelError(f"model has no collision geom {name!r}; a crease target needs one")
    return float(model.geom_size[geom, 0])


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
    from mjhand.kinematics import link_frames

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
