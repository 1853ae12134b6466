"""Vectorised forward kinematics of a hand, in numpy.

A batch of joint configurations in, site positions out, in the hand frame or the world.
It reads the same :class:`~mjhand.model.geometry.HandGeometry` the MJCF generator reads, and a
test holds it equal to MuJoCo's ``site_xpos``; the thumb-base search relies on it for speed.
Joint vectors are in qpos order (:attr:`HandGeometry.joint_names`) [rad]; positions in [m].
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from mjhand.model.geometry import MOUNT_POS, MOUNT_ROT, Chain, HandGeometry


def _skew(axis: np.ndarray) -> np.ndarray:
    x, y, z = axis
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def times(rot: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``rot @ matrix`` for a stack ``rot`` (N, 3, 3) and one ``matrix`` (3, 3) or (3,).

    As one (3N x 3) matrix product, far faster than N small ones.
    """
    n = rot.shape[0]
    if matrix.ndim == 1:
        return (rot @ matrix) if n < 8 else np.einsum("nij,j->ni", rot, matrix, optimize=True)
    return (rot.reshape(3 * n, 3) @ matrix).reshape(n, 3, 3)


def site_positions(
    geometry: HandGeometry,
    q: np.ndarray,
    frame: Literal["hand", "world"] = "hand",
    sites: tuple[str, ...] | None = None,
) -> dict[str, np.ndarray]:
    """Positions of the hand's sites for each configuration.

    Args:
        geometry: the hand.
        q: joint angles, shape (N, 16) or (16,) [rad].
        frame: ``hand`` (the palm frame) or ``world`` (through the fixed mount).
        sites: the sites wanted; all by default.

    Returns:
        site name -> positions (N, 3) [m] (or (3,) for a single configuration).
    """
    q = np.asarray(q, dtype=float)
    single = q.ndim == 1
    q = np.atleast_2d(q)
    if q.shape[1] != len(geometry.joint_names):
        raise ValueError(f"q has {q.shape[1]} columns; expected {len(geometry.joint_names)}")
    wanted = set(geometry.site_names if sites is None else sites)
    out: dict[str, np.ndarray] = {}
    column = 0
    for chain in geometry.chains:
        columns = slice(column, column + len(chain.joints))
        column += len(chain.joints)
        if not wanted.intersection(site.name for link in chain.links for site in link.sites):
            continue
        for link, (rot, pos) in zip(chain.links, link_frames(chain, q[:, columns]), strict=True):
            for site in link.sites:
                if site.name in wanted:
                    out[site.name] = pos + times(rot, site.pos)
    if frame == "world":
        out = {name: p @ MOUNT_ROT.T + MOUNT_POS for name, p in out.items()}
    if single:
        out = {name: p[0] for name, p in out.items()}
    return out


def turned(rot: np.ndarray, axis: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Frames ``rot`` (N, 3, 3) turned by ``angles`` (N,) [rad] about their own unit ``axis``:
    R @ Rodrigues(a, q) = R + sin q (R K) + (1 - cos q) (R K^2), K = [a]x."""
    k = _skew(axis)
    return (
        rot
        + np.sin(angles)[:, None, None] * times(rot, k)
        + (1.0 - np.cos(angles))[:, None, None] * times(rot, k @ k)
    )


def link_frames(chain: Chain, q: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each link's frame in the hand frame: (rotations (N, 3, 3), origins (N, 3)) [m].

    Args:
        chain: one chain of the geometry.
        q: that chain's joint angles, shape (N, joints of the chain) [rad].
    """
    n = q.shape[0]
    rot = np.broadcast_to(np.eye(3), (n, 3, 3)).copy()
    pos = np.zeros((n, 3))
    frames = []
    column = 0
    for link in chain.links:
        pos = pos + times(rot, link.pos)
        rot = times(rot, link.rot)
        for joint in link.joints:
            rot = turned(rot, joint.axis, q[:, column])
            column += 1
        frames.append((rot, pos))
    return frames


def expand_actuated(geometry: HandGeometry, u: ArrayLike) -> np.ndarray:
    """Joint angles (N, 16) from actuated joint angles (N, 7), through the couplings [rad]."""
    u = np.atleast_2d(np.asarray(u, dtype=float))
    index = {name: i for i, name in enumerate(geometry.joint_names)}
    q = np.zeros((u.shape[0], len(index)))
    for k, actuator in enumerate(geometry.actuators):
        q[:, index[actuator.joint]] = u[:, k]
    for coupling in geometry.couplings:
        q[:, index[coupling.follower]] = coupling.ratio * q[:, index[coupling.leader]]
    return q


def sample_configurations(geometry: HandGeometry, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` configurations (n, 16) uniform over the actuated ranges, couplings exact [rad]."""
    lo = np.array([a.range[0] for a in geometry.actuators])
    hi = np.array([a.range[1] for a in geometry.actuators])
    return expand_actuated(geometry, rng.uniform(lo, hi, size=(n, len(lo))))


def chain_grid(
    geometry: HandGeometry, chain: Chain, step: float | None = None, samples: int | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """A regular grid over a chain's actuated DoFs, followers set through the couplings.

    Give either the largest ``step`` [rad] or the number of ``samples`` per DoF; each DoF's
    range is split evenly (both ends included).

    Returns:
        joint angles (N, joints of the chain) [rad], and per joint the samples of the DoF
        that drives it.
    """
    names = [j.name for j in chain.joints]
    leader_of = {c.follower: c for c in geometry.couplings if c.follower in names}
    leaders = [j for j in chain.joints if j.name not in leader_of]
    if step is not None:
        counts = [int(np.ceil((j.range[1] - j.range[0]) / step - 1e-9)) + 1 for j in leaders]
    elif samples is not None:
        counts = [samples] * len(leaders)
    else:
        raise TypeError("chain_grid: accepted: a step or a number of samples")
    axes = [np.linspace(j.range[0], j.range[1], n) for j, n in zip(leaders, counts, strict=True)]
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(leaders))
    q = np.zeros((mesh.shape[0], len(names)))
    per_joint = {}
    for k, joint in enumerate(leaders):
        q[:, names.index(joint.name)] = mesh[:, k]
        per_joint[joint.name] = counts[k]
    for name, c in leader_of.items():
        q[:, names.index(name)] = c.ratio * q[:, names.index(c.leader)]
        per_joint[name] = per_joint[c.leader]
    return q, np.array([per_joint[n] for n in names])


def grid_points(
    geometry: HandGeometry, chain: Chain, step: float, link: int, point: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """A point fixed on one link, over :func:`chain_grid` of the chain, in the same order.

    The grid is a product: the first link's DoFs times the others'. The first link's frames
    over its own DoFs and the point's positions in that frame over the others' are
    computed apart and combined, N1 + N2 evaluations instead of N1 x N2 (the thumb's
    1-degree grid: 91^2 + 91 instead of 91^3).

    Returns:
        the positions (N, 3) [m] and, per joint, the samples of its DoF (as chain_grid).
    """
    q, samples = chain_grid(geometry, chain, step)
    first = len(chain.links[0].joints)
    names = [j.name for j in chain.joints]
    followers = {c.follower: c.leader for c in geometry.couplings if c.follower in names}
    crosses = any(
        (names.index(f) < first) != (names.index(ld) < first) for f, ld in followers.items()
    )
    if link == 0 or crosses or first == len(names):
        rot, pos = link_frames(chain, q)[link]
        return pos + times(rot, point), samples
    leaders = [k for k, name in enumerate(names) if name not in followers]
    outer = int(np.prod([samples[k] for k in leaders if k >= first]))
    # The grid runs the first link's DoFs slowest: rows a * outer + b.
    head = q[::outer]
    tail = q[:outer]
    only_first = np.concatenate([head[:, :first], np.zeros((len(head), len(names) - first))], 1)
    rot0, pos0 = link_frames(chain, only_first)[0]
    zero = np.concatenate([np.zeros((outer, first)), tail[:, first:]], axis=1)
    frames = link_frames(chain, zero)
    base_rot, base_pos = frames[0][0][0], frames[0][1][0]
    rot, pos = frames[link]
    local = (pos + times(rot, point) - base_pos) @ base_rot  # in the first link's frame
    points = pos0[:, None, :] + np.einsum("aij,bj->abi", rot0, local)
    return points.reshape(-1, 3), samples
