"""Grasp quality: the Ferrari-Canny epsilon (L1 and L-infinity) and the grasp wrench space volume.

A grasp is a set of point contacts with Coulomb friction on an object: contact i at p_i [m],
its normal n_i (unit, pointing *into* the object) and friction coefficient mu_i. The object's
reference point is its centre of mass c [m]; torques are divided by a characteristic length L
[m] (the object's radius of gyration) so that force and torque share units.

Friction cone: each contact's cone is linearised as a pyramid of ``EDGES`` = 8 edges

    f_ik = n_i + mu_i (cos a_k t1_i + sin a_k t2_i),   a_k = 2 pi k / 8,

with (t1_i, t2_i) an orthonormal tangent basis (t2 = n x t1). Every edge has *unit normal
component* (f . n = 1; its length is sqrt(1 + mu^2)): the GraspIt / Ferrari-Canny
normalisation, one newton of normal force per contact. The primitive wrenches are

    w_ik = (f_ik, (p_i - c) x f_ik / L)   in R^6 [N, N m / m = N].

Soft contacts: a contact that also resists spinning about its normal (MuJoCo's ``condim``
4 or 6: torsional friction, coefficient gamma_i [m], a torque of at most gamma_i times the
normal force) adds two edges, the normal force with that torque either way,

    w_i+- = (n_i, ((p_i - c) x n_i +- gamma_i n_i) / L).

The 8 sliding edges and these two lie on the surface of MuJoCo's elliptic cone for
condim 4, ``(f_t / mu)^2 + (tau_n / gamma)^2 <= f_n^2``, so their hull is inside it: a
conservative linearisation, as the 8-edge pyramid is of the circular cone. Two pads
pinching a ball resist a torque about the line through them this way and no other; with
point contacts (gamma 0) that grasp has no force closure.

Grasp wrench spaces (GWS) and metrics, all in newtons per newton of normal force (the
wrenches are built from unit normal forces, so epsilon is the largest disturbance wrench,
in any direction of R^6, that the grasp resists with normal forces of at most one unit):

- L1 GWS: the convex hull of the union of all primitive wrenches (sum of the normal forces
  at most 1). ``epsilon_l1`` is the radius of the largest origin-centred ball inside it: the
  minimum over the hull's facets of the origin's distance to the facet plane.
- L-infinity GWS: the convex hull of the Minkowski sum over contacts of
  {0} u {w_i1 .. w_i8} (each contact's normal force at most 1, and a contact may push with
  none of it). The zero wrench is in each contact's set as in GraspIt's ``LInfGWS``: it is
  what the constraint max_i f_i.n <= 1 allows, it keeps the set full-dimensional for
  frictionless contacts (without it their sum is a single point), it makes
  ``epsilon_linf >= epsilon_l1``, and adding a contact can only grow the set. The sum is
  built one contact at a time (partial sums reduced to their hull vertices while flat)
  rather than as all 9^N sums; ``epsilon_linf`` is its inscribed radius, as for L1. The
  6-D hull of such a sum is costly (its facets grow fast: ~4 x 10^5 simplices for four
  contacts with friction), so beyond :data:`LINF_MAX_POINTS` points, i.e. in practice
  more than three contacts with friction, ``epsilon_linf`` is ``None``: not computed.
- ``volume``: the 6-D volume of the L1 GWS [N^6 per N^6 of normal force].

Force closure fails (the origin is not inside the hull's interior) when the wrenches span
fewer than 6 dimensions (rank < 6, or qhull finds the input flat) or when the origin lies
outside or on the boundary of the hull (the smallest facet distance <= ``ORIGIN_TOL``).
Then both epsilons are 0 and so is the volume: GraspIt reports the GWS volume whatever,
but here "no force closure" reads the same on every metric (a held grasp has them all
> 0, a failed one all 0; ``epsilon_linf`` is 0, never ``None``, without force closure).
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass
from typing import NamedTuple

import mujoco
import numpy as np
from scipy.spatial import ConvexHull, QhullError

EDGES = 8
"""Edges of the linearised friction cone."""
ORIGIN_TOL = 1e-10
"""A facet closer to the origin than this (relative to the largest wrench) counts as
passing through it: the origin is on the boundary, not inside [N per N]."""
RANK_TOL = 1e-9
"""Singular values below this times the largest one count as zero (flat wrench sets)."""
LINF_MAX_POINTS = 5000
"""Largest point set the L-infinity sum may reach before it is hulled. A 6-D hull's facets
grow fast with its vertices: with friction, three contacts (9 x ~80 points) take about a
second, a fourth (~9 x 600 vertices) some 20 s and a fifth minutes. So ``epsilon_linf``
is computed for up to three contacts with friction (a frictionless contact, one wrench,
at most doubles the set) and is ``None`` (not computed) beyond the limit."""


@dataclass(frozen=True)
class GraspQuality:
    epsilon_l1: float
    """Inscribed radius of the L1 GWS [N per N of total normal force]."""
    epsilon_linf: float | None
    """Inscribed radius of the L-infinity GWS [N per N of normal force per contact];
    ``None`` when not computed (too many contacts, see :data:`LINF_MAX_POINTS`)."""
    volume: float
    """6-D volume of the L1 GWS; 0 without force closure."""
    contacts: int
    """Contacts the metrics were computed from."""

    @property
    def force_closure(self) -> bool:
        return self.epsilon_l1 > 0.0

    def as_dict(self) -> dict:
        return {
            "epsilon_l1": round(self.epsilon_l1, 6),
            "epsilon_linf": None if self.epsilon_linf is None else round(self.epsilon_linf, 6),
            "volume": float(f"{self.volume:.6g}"),
            "contacts": self.contacts,
            "force_closure": self.force_closure,
        }


class Contacts(NamedTuple):
    """Contacts on an object, as arrays (N rows each)."""

    positions: np.ndarray
    """(N, 3) contact points [m]."""
    normals: np.ndarray
    """(N, 3) unit normals pointing into the object."""
    tangents: np.ndarray
    """(N, 3) first tangent t1 of each contact's friction pyramid (unit, normal to n)."""
    friction: np.ndarray
    """(N,) Coulomb coefficients."""
    geoms: np.ndarray
    """(N,) the id of the other geom at each contact (the one touching the object)."""
    torsion: np.ndarray
    """(N,) torsional friction coefficients [m] (0 for a contact that cannot resist spin)."""


def tangent_basis(normals: np.ndarray, tangents: np.ndarray | None = None) -> np.ndarray:
    """(N, 2, 3) orthonormal tangents (t1, t2 = n x t1) of unit ``normals`` (N, 3).

    Given ``tangents`` are projected onto each tangent plane and normalised. Without them,
    t1 is the world axis least aligned with n (the first on ties), projected: deterministic,
    but not rotation-equivariant; pass the tangents along when the grasp is rotated.
    """
    normals = np.asarray(normals, dtype=float)
    if tangents is None:
        tangents = np.eye(3)[np.argmin(np.abs(normals), axis=1)]
    t1 = np.asarray(tangents, dtype=float)
    t1 = t1 - np.sum(t1 * normals, axis=1, keepdims=True) * normals
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    return np.stack([t1, np.cross(normals, t1)], axis=1)


def primitive_wrenches(
    positions: np.ndarray,
    normals: np.ndarray,
    friction: float | np.ndarray,
    centre: np.ndarray,
    length: float,
    tangents: np.ndarray | None = None,
    torsion: float | np.ndarray | None = None,
) -> np.ndarray:
    """(N, 8, 6) wrenches (f, (p - c) x f / L) of the pyramid edges, unit normal force each.

    ``normals`` are normalised here; ``friction`` is one coefficient or one per contact.
    With ``torsion`` (gamma [m], one or per contact), (N, 10, 6): each contact's two soft
    edges follow its eight (for a contact with gamma 0 they are its pure normal wrench, the
    mean of its eight: inside their hull, so they change nothing).
    """
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    normals = np.atleast_2d(np.asarray(normals, dtype=float))
    normals = normals / np.linalg.norm(normals, axis=1, keepdims=True)
    mu = np.broadcast_to(np.asarray(friction, dtype=float), (len(normals),))
    if np.any(mu < 0) or length <= 0:
        raise ValueError(f"friction must be >= 0 and length > 0, got {mu} and {length}")
    basis = tangent_basis(normals, tangents)
    angles = 2 * np.pi * np.arange(EDGES) / EDGES
    ring = np.stack([np.cos(angles), np.sin(angles)], axis=1)  # (8, 2)
    forces = normals[:, None, :] + mu[:, None, None] * np.einsum("ke,nec->nkc", ring, basis)
    arms = (positions - np.asarray(centre, dtype=float))[:, None, :]
    torques = np.cross(np.broadcast_to(arms, forces.shape), forces) / length
    wrenches = np.concatenate([forces, torques], axis=2)
    if torsion is None:
        return wrenches
    gamma = np.broadcast_to(np.asarray(torsion, dtype=float), (len(normals),))
    if np.any(gamma < 0):
        raise ValueError(f"torsion must be >= 0, got {gamma}")
    spin = np.array([1.0, -1.0])[None, :, None] * (gamma[:, None, None] * normals[:, None, :])
    pure = np.cross(arms[:, 0, :], normals)[:, None, :] + spin
    soft = np.concatenate([np.repeat(normals[:, None, :], 2, axis=1), pure / length], axis=2)
    return np.concatenate([wrenches, soft], axis=1)


def _rank(points: np.ndarray) -> int:
    """Dimension of the affine hull of ``points`` (K, d)."""
    if len(points) < 2:
        return 0
    s = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
    return int(np.sum(s > RANK_TOL * max(s[0], 1e-300)))


def _hull(points: np.ndarray) -> ConvexHull | None:
    """The 6-D hull of ``points``, or ``None`` when they are flat (rank < 6 or qhull says so)."""
    if _rank(points) < points.shape[1]:
        return None
    try:
        return ConvexHull(points)
    except QhullError:
        return None


def _inscribed_radius(hull: ConvexHull | None, scale: float) -> float:
    """Origin's distance to the nearest facet plane; 0 unless strictly inside the hull.

    scipy's facet equations are (unit normal, offset) with normal . x + offset <= 0 inside,
    so the origin's distance to facet k is -offset_k, negative for a facet it is outside of.
    """
    if hull is None:
        return 0.0
    radius = float(np.min(-hull.equations[:, -1]))
    return radius if radius > ORIGIN_TOL * scale else 0.0


def _extreme_points(points: np.ndarray) -> np.ndarray:
    """The vertices of the convex hull of ``points`` (K, d), in whatever dimension they span.

    Flat sets (the first contacts' partial sums) are hulled in their own affine hull: the
    points are expressed in an orthonormal basis of it (from the SVD) first.
    """
    points = np.unique(points, axis=0)
    rank = _rank(points)
    if rank == 0:
        return points[:1]
    centred = points - points.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    local = centred @ vt[:rank].T
    if rank == 1:
        return points[[np.argmin(local[:, 0]), np.argmax(local[:, 0])]]
    try:
        return points[np.sort(ConvexHull(local).vertices)]
    except QhullError:  # nearly flat in the last direction kept: keep every point
        return points


def linf_hull(wrenches: np.ndarray, max_points: int = LINF_MAX_POINTS) -> ConvexHull | bool | None:
    """The 6-D hull of the L-infinity GWS: the sum over contacts of {0} u W_i.

    ``wrenches`` is (N, E, 6), E edges per contact. The sum is built one contact at a time.
    While a partial sum is flat (rank < 6: the first two or three contacts) it is reduced to
    its hull vertices in its own affine hull, which is cheap (the hull of A + B is the hull
    of (vertices of A) + B); once full-dimensional only repeated points are dropped, and the
    final set is hulled once. ``None`` when the sum is flat, ``False`` when it would exceed
    ``max_points`` points (too costly to hull: not computed).
    """
    total = np.zeros((1, wrenches.shape[2]))
    for contact in wrenches:
        choices = np.unique(np.vstack([np.zeros((1, contact.shape[1])), contact]), axis=0)
        if len(total) * len(choices) > max_points:
            return False
        total = (total[:, None, :] + choices[None, :, :]).reshape(-1, wrenches.shape[2])
        total = np.unique(total, axis=0)
        if _rank(total) < total.shape[1]:
            total = _extreme_points(total)
    return _hull(total)


def wrench_quality(wrenches: np.ndarray, linf_max_points: int = LINF_MAX_POINTS) -> GraspQuality:
    """Epsilon L1, epsilon L-infinity and L1 volume of primitive ``wrenches`` (N, E, 6).

    ``epsilon_linf`` is ``None`` when the L-infinity sum grows beyond ``linf_max_points``
    points before it is hulled (see :data:`LINF_MAX_POINTS`).
    """
    wrenches = np.asarray(wrenches, dtype=float)
    if wrenches.size == 0:
        return GraspQuality(0.0, 0.0, 0.0, 0)
    union = wrenches.reshape(-1, 6)
    scale = float(np.max(np.linalg.norm(union, axis=1)))
    l1 = _hull(union)
    epsilon_l1 = _inscribed_radius(l1, scale)
    if epsilon_l1 == 0.0:
        # Both GWS contain the L1 one and lie in the cone the wrenches positively span: the
        # origin is interior to either exactly when that cone is all of R^6, so a failed L1
        # test settles both.
        return GraspQuality(0.0, 0.0, 0.0, len(wrenches))
    linf = linf_hull(wrenches, linf_max_points)
    epsilon_linf = None if linf is False else _inscribed_radius(linf, scale)
    assert l1 is not None  # a flat hull (None) has epsilon_l1 0, returned above
    return GraspQuality(epsilon_l1, epsilon_linf, float(l1.volume), len(wrenches))


def grasp_quality(
    positions: np.ndarray,
    normals: np.ndarray,
    friction: float | np.ndarray,
    centre: np.ndarray,
    length: float,
    tangents: np.ndarray | None = None,
    torsion: float | np.ndarray | None = None,
) -> GraspQuality:
    """Ferrari-Canny epsilons and the L1 GWS volume of point contacts with friction.

    ``positions`` (N, 3) [m], ``normals`` (N, 3) pointing into the object, ``friction`` (one
    coefficient or N), ``centre`` (3,) the torque reference [m], ``length`` L [m] the torque
    scale, ``tangents`` (N, 3) optional first pyramid edge directions (see
    :func:`tangent_basis`), ``torsion`` the soft contacts' gamma [m] (one or N; ``None``:
    point contacts). See the module docstring for the definitions and units.
    """
    return wrench_quality(
        primitive_wrenches(positions, normals, friction, centre, length, tangents, torsion)
    )


def radius_of_gyration(model: mujoco.MjModel, body: int) -> float:
    """The body's radius of gyration about its centre of mass, sqrt(trace(I) / (2 m)) [m].

    That is the root-mean-square distance of its mass from the centre of mass:
    trace(I) = 2 * integral |r|^2 dm. For a solid sphere of radius r it is sqrt(3/5) r.
    (GraspIt uses the largest centre-to-surface distance instead.)
    """
    mass = float(model.body_mass[body])
    if mass <= 0:
        raise ValueError(f"body {body} has mass {mass}: no radius of gyration")
    return float(np.sqrt(np.sum(model.body_inertia[body]) / (2 * mass)))


def object_contacts(model: mujoco.MjModel, data: mujoco.MjData, body: int) -> Contacts:
    """The contacts touching ``body``'s geoms in ``data`` (after ``mj_forward`` or a step).

    Kept: contacts between one of the body's geoms and any geom of another body with
    ``dist <= 0`` (touching or penetrating) and not excluded by MuJoCo (``exclude == 0``).
    Contacts inside the margin but apart (``dist > 0``) push nothing and are left out.
    MuJoCo's normal ``frame[:3]`` points from geom1 to geom2: it is used as is when the
    object is geom2 and flipped when it is geom1, so it points into the object. t1 is
    ``frame[3:6]``; friction is ``friction[0]``, 0 for a frictionless (``dim == 1``) contact;
    torsion is ``friction[2]`` for a contact with torsional friction (``dim >= 4``), else 0.
    """
    own = set(np.flatnonzero(model.geom_bodyid == body).tolist())
    rows = []
    for i in range(data.ncon):
        contact = data.contact[i]
        g1, g2 = int(contact.geom1), int(contact.geom2)
        if (g1 in own) == (g2 in own) or contact.dist > 0 or contact.exclude != 0:
            continue
        normal = np.array(contact.frame[:3])
        other = g1
        if g1 in own:
            normal, other = -normal, g2
        mu = 0.0 if contact.dim == 1 else float(contact.friction[0])
        gamma = float(contact.friction[2]) if contact.dim >= 4 else 0.0
        rows.append((np.array(contact.pos), normal, np.array(contact.frame[3:6]), mu, other, gamma))
    if not rows:
        empty = np.zeros((0, 3))
        return Contacts(empty, empty, empty, np.zeros(0), np.zeros(0, dtype=int), np.zeros(0))
    pos, normal, tangent, mu, other, gamma = zip(*rows, strict=True)
    return Contacts(
        np.array(pos),
        np.array(normal),
        np.array(tangent),
        np.array(mu),
        np.array(other),
        np.array(gamma),
    )


def from_mujoco(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    body: int,
    friction: float | None = None,
    length: float | None = None,
    touching: Collection[int] | None = None,
) -> GraspQuality:
    """Grasp quality of the contacts on ``body`` in ``data`` (see :func:`object_contacts`).

    The torque reference is the body's centre of mass ``data.xipos[body]``, the torque
    scale its :func:`radius_of_gyration` unless ``length`` [m] is given, and the friction
    each contact's own unless ``friction`` is given. ``touching``: only the contacts with
    these geom ids (the hand's, leaving out a table the object still stands on).
    """
    contacts = object_contacts(model, data, body)
    if touching is not None:
        keep = np.isin(contacts.geoms, np.fromiter(touching, dtype=int))
        contacts = Contacts(*(a[keep] for a in contacts))
    if len(contacts.positions) == 0:
        return GraspQuality(0.0, 0.0, 0.0, 0)
    mu = contacts.friction if friction is None else friction
    return grasp_quality(
        contacts.positions,
        contacts.normals,
        mu,
        np.array(data.xipos[body]),
        radius_of_gyration(model, body) if length is None else length,
        contacts.tangents,
        contacts.torsion if contacts.torsion.any() else None,
    )
