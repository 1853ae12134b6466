"""Gestures solved to poses and checked reachable on one compiled hand model.

Reachable means, kinematically, joints inside their ranges, couplings exact, no hand geom pair
penetrating deeper than ``eps`` (MuJoCo's collision detection) and every check of the gesture
file true (:mod:`mjhand.gestures.library`); and, dynamically, that from ``home`` the 7
position actuators alone bring the hand to the pose (within :data:`DYNAMIC_TOL_DEG` on each
actuated joint within 1 s) and hold it 1 s under gravity, with no MuJoCo warning.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from mjhand.errors import GestureError
from mjhand.gestures.library import THUMB_DOFS, Gesture
from mjhand.gestures.meaning import FINGER_MEANINGS, MeaningProbe, finger_verdict, thumb_verdict
from mjhand.metrics.ik import ContactIK, IKSettings
from mjhand.model.compiled import palm_bodies
from mjhand.model.contacts import DistanceProbe, pair_distances
from mjhand.model.stability import unstable_reason
from mjhand.names import FINGERS
from mjhand.units import deg_from_rad, m_from_mm, mm_from_m, rad_from_deg

FAR_FRACTION = 0.5
"""A site ``far_from_palm`` is at least this fraction of its chain's reach from every palm
geom: the straight length from the chain's MCP to the site (a finger's whole length, the
thumb's two phalanges), so the rule holds for a hand of any size. The child hand: the hooked
index of Chinese 9 keeps its tip 37.7 mm off the palm against 30.2 mm needed."""
NEAR_MM = 8.0
"""A site ``near_palm`` is at most this far from the nearest palm geom [mm]."""
THUMB_GRID_DEG = 10.0
"""Grid step of the search for the nearest clear thumb pose [deg]."""
THUMB_CLEARANCE_MM = 1.0
"""Clearance a fixed-angle thumb pose keeps from the rest of the hand [mm]."""
RELAX_STEP_DEG = 5.0
"""How much less, at a time, the curled fingers of a gesture curl to make room for a thumb
given by its meaning [deg]."""
MAX_RELAX_DEG = 30.0
"""The most they curl less [deg] (the meaning check fails them sooner if they stop reading
curled)."""
LIFT_S = 0.5
"""How long a thumb leaving the web space is lifted before it goes [s]."""
DYNAMIC_TOL_DEG = 3.0
"""How near each actuated joint comes to the pose under the position actuators [deg]."""
REACH_S = 1.0
HOLD_S = 1.0


@dataclass
class GestureCheck:
    """The verdict on one gesture, with its figures."""

    name: str
    joints_deg: dict[str, float]
    kinematic: dict
    dynamic: dict
    failures: list[str] = field(default_factory=list)

    @property
    def reachable(self) -> bool:
        return not self.failures

    def as_dict(self) -> dict:
        return {
            "name": self.name,
            "reachable": self.reachable,
            "joints_deg": {k: round(v, 3) for k, v in self.joints_deg.items()},
            "kinematic": self.kinematic,
            "dynamic": self.dynamic,
            "failures": self.failures,
        }


class GestureSolver:
    """Solves and checks gestures on one compiled hand model."""

    def __init__(
        self,
        model: mujoco.MjModel,
        tol_mm: float = 1.0,
        eps_mm: float = 0.5,
        dynamic: bool = True,
        ik: ContactIK | None = None,
    ):
        """``dynamic=False``: the pose checks only (a described hand, whose actuators are not
        mjhand's position actuators). ``ik``: a contact IK of ``model`` with these
        tolerances to reuse (its seed tables)."""
        self.model = model
        self.tol, self.eps = m_from_mm(tol_mm), m_from_mm(eps_mm)
        self.dynamic = dynamic
        settings = IKSettings(tol=self.tol, eps=self.eps)
        if ik is not None and (ik.model is not model or ik.settings != settings):
            raise GestureError("ik: accepted only a ContactIK of this model with these tolerances")
        self.ik = ContactIK(model, settings) if ik is None else ik
        self.pairs = self.ik.pairs
        palm = palm_bodies(model)
        self.palm_geoms = [
            g for g in range(model.ngeom) if model.geom_bodyid[g] in palm and model.geom_contype[g]
        ]
        self.meaning = MeaningProbe(model, self.palm_geoms)
        self._reach: dict[str, float] = {}
        self.clearance = DistanceProbe(model, m_from_mm(THUMB_CLEARANCE_MM))
        """Screens a candidate thumb pose: every pair MuJoCo considers, at its own speed."""
        key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
        self.home = model.key_qpos[key].copy()
        self.home_ctrl = model.key_ctrl[key].copy()
        followers = {f for f, _, _ in self.ik.couplings}
        self.leading = {
            f: [j for j in ("mcp", "pip", "dip") if self._qadr(f"{f}_{j}") not in followers]
            for f in FINGERS
        }
        """Per finger, the joints that follow no other: a gesture's finger state (one flexion)
        is given to them, the couplings set the rest (mjhand's fingers: the MCP; MyoHand's:
        all three; Adroit's: the MCP and the DIP, which its PIP follows)."""

    def _qadr(self, joint: str) -> int:
        return int(self.model.jnt_qposadr[self.model.joint(joint).id])

    def pose(self, gesture: Gesture, seed: int = 0) -> np.ndarray:
        """The gesture's joint angles [rad], qpos order (contact goals solved by the IK)."""
        q = self._fingers(gesture, relax=0.0)
        if gesture.thumb_contact is not None:
            contact_finger = next((f for f, s in gesture.fingers.items() if s == "contact"), None)
            solution, _ = self.ik.solve(
                gesture.thumb_contact,
                contact_finger,
                self.ik.couple(q),
                np.random.default_rng(seed),
                thumb_site=gesture.thumb_site,
            )
            return solution.q
        if gesture.thumb_deg is not None:
            for dof, value in gesture.thumb_deg.items():
                q[self._qadr(f"thumb_{dof}")] = rad_from_deg(value)
            q = self.ik.couple(q)
            if self._clear(gesture, q, -mm_from_m(self.eps)):
                return q
            found = self._nearest_clear_thumb(gesture, q)
            return q if found is None else found
        return self._thumb_by_meaning(gesture)

    def _fingers(self, gesture: Gesture, relax: float) -> np.ndarray:
        """Home, with the gesture's finger states; ``flexed`` fingers ``relax`` [rad] short of
        their full flexion."""
        q = self.home.copy()
        for finger, state in gesture.fingers.items():
            for joint in self.leading[finger]:
                lo, hi = self.model.joint(f"{finger}_{joint}").range
                if isinstance(state, str):  # one of FINGER_STATES (the reader's check)
                    angle = {"extended": lo, "flexed": hi - relax, "contact": (lo + hi) / 2}[state]
                else:
                    angle = rad_from_deg(state)
                q[self._qadr(f"{finger}_{joint}")] = float(np.clip(angle, lo, hi))
        return q

    def _thumb_by_meaning(self, gesture: Gesture) -> np.ndarray:
        """A thumb given by its meaning alone: the pose nearest the extended thumb (every
        joint at its lower limit) that means it and is clear by :data:`THUMB_CLEARANCE_MM`.

        Where the curled fingers leave the thumb no such pose (on the child hand the curled
        index's tip meets the extended thumb's metacarpal), the ``flexed`` fingers curl
        :data:`RELAX_STEP_DEG` less at a time, as long as they still read curled (the meaning
        check fails them past that). Without any, the extended thumb, whose check says why.
        """
        step = rad_from_deg(RELAX_STEP_DEG)
        extended = None
        for k in range(round(MAX_RELAX_DEG / RELAX_STEP_DEG) + 1):
            q = self._fingers(gesture, relax=k * step)
            for dof in THUMB_DOFS:
                q[self._qadr(f"thumb_{dof}")] = self.model.joint(f"thumb_{dof}").range[0]
            q = self.ik.couple(q)
            extended = q if extended is None else extended
            found = self._nearest_clear_thumb(gesture, q)
            if found is not None:
                return found
        assert extended is not None  # set at k = 0: the loop runs at least once
        return extended

    def _nearest_clear_thumb(self, gesture: Gesture, q: np.ndarray) -> np.ndarray | None:
        """The thumb configuration nearest to ``q``'s (in joint space, on a grid of
        :data:`THUMB_GRID_DEG` over the thumb's three DoFs) that passes every kinematic check
        with :data:`THUMB_CLEARANCE_MM` to spare (a candidate's margin for the motion there),
        or None.

        A gesture file's thumb angles are the pose on the hand it was written for; another
        thumb base or hand keeps the gesture's meaning (its checks) with the nearest pose it
        can take. The check reports the thumb angles used. The meaning is screened first on
        the kinematics alone: it rules out most of the grid.
        """
        adr = [self._qadr(f"thumb_{dof}") for dof in THUMB_DOFS]
        ranges = [self.model.jnt_range[self.model.joint(f"thumb_{dof}").id] for dof in THUMB_DOFS]
        axes = [np.arange(lo, hi + 1e-9, rad_from_deg(THUMB_GRID_DEG)) for lo, hi in ranges]
        grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        order = np.argsort(np.linalg.norm(grid - q[adr], axis=1), kind="stable")
        data = mujoco.MjData(self.model)
        for k in order:
            candidate = q.copy()
            candidate[adr] = grid[k]
            candidate = self.ik.couple(candidate)
            if gesture.thumb_meaning is not None:
                data.qpos[:] = candidate
                mujoco.mj_kinematics(self.model, data)
                if thumb_verdict(gesture.thumb_meaning, self.meaning.measure(data)):
                    continue
            if self.clearance.measure(candidate)[0] < self.clearance.distmax:
                continue
            if self._clear(gesture, candidate, THUMB_CLEARANCE_MM):
                return candidate
        return None

    def _clear(self, gesture: Gesture, q: np.ndarray, margin_mm: float) -> bool:
        """Every kinematic check passes at ``q`` with ``margin_mm`` between all geoms."""
        failures: list[str] = []
        figures = self._kinematic(gesture, q, failures)
        return not failures and figures["min_distance_mm"] >= margin_mm

    def check(self, gesture: Gesture, q: np.ndarray | None = None) -> GestureCheck:
        """Kinematic and dynamic reachability of ``gesture`` (at pose ``q`` if given)."""
        q = self.pose(gesture) if q is None else q
        failures: list[str] = []
        joints = {
            self.model.joint(j).name: float(deg_from_rad(q[self.model.jnt_qposadr[j]]))
            for j in range(self.model.njnt)
        }
        kinematic = self._kinematic(gesture, q, failures)
        dynamic = self._dynamic(q, failures) if self.dynamic else {"skipped": True}
        return GestureCheck(gesture.name, joints, kinematic, dynamic, failures)

    def _kinematic(self, gesture: Gesture, q: np.ndarray, failures: list[str]) -> dict:
        m = self.model
        data = mujoco.MjData(m)
        data.qpos[:] = q
        mujoco.mj_forward(m, data)
        lo, hi = m.jnt_range.T
        outside = [
            f"{m.joint(j).name} = {deg_from_rad(q[m.jnt_qposadr[j]]):.1f} deg outside "
            f"[{deg_from_rad(lo[j]):g}, {deg_from_rad(hi[j]):g}]"
            for j in range(m.njnt)
            if not lo[j] - 1e-9 <= q[m.jnt_qposadr[j]] <= hi[j] + 1e-9
        ]
        failures += [f"joint limits: {o}" for o in outside]
        coupling = max((abs(q[f] - r * q[ld]) for f, ld, r in self.ik.couplings), default=0.0)
        if coupling > 1e-6:
            failures.append(f"couplings: error {coupling:.2e} rad")
        distances = pair_distances(m, data, self.pairs, 0.05)
        k = int(np.argmin(distances))
        pair = (m.geom(self.pairs[k].geom1).name, m.geom(self.pairs[k].geom2).name)
        if distances[k] < -self.eps:
            failures.append(
                f"collision: {pair[0]} / {pair[1]} penetrate {mm_from_m(-distances[k]):.2f} mm "
                f"(accepted {mm_from_m(self.eps):g} mm)"
            )
        palm_distance = {
            site: self._palm_distance(data, site)
            for site in (*gesture.far_from_palm, *gesture.near_palm)
        }
        for site in gesture.far_from_palm:
            far = FAR_FRACTION * self._reach_mm(site)
            if palm_distance[site] < far:
                failures.append(
                    f"far_from_palm: {site} is {palm_distance[site]:.1f} mm from the palm "
                    f"(needs >= {far:.1f}: {FAR_FRACTION:g} of its reach)"
                )
        for site in gesture.near_palm:
            if palm_distance[site] > NEAR_MM:
                failures.append(
                    f"near_palm: {site} is {palm_distance[site]:.1f} mm from the palm "
                    f"(needs <= {NEAR_MM:g})"
                )
        meaning = self.meaning.measure(data)
        for finger, state in gesture.fingers.items():
            if state in FINGER_MEANINGS:
                why = finger_verdict(
                    finger, FINGER_MEANINGS[state], meaning["finger_bend_deg"][finger]
                )
                if why:
                    failures.append(f"meaning: {why}")
        if gesture.thumb_meaning is not None:
            why = thumb_verdict(gesture.thumb_meaning, meaning)
            if why:
                failures.append(f"meaning: {why}")
        touch = {}
        for a, b in gesture.touch:
            gap = mm_from_m(float(np.linalg.norm(data.site(a).xpos - data.site(b).xpos)))
            touch[f"{a}/{b}"] = round(gap, 3)
            if gap > mm_from_m(self.tol):
                failures.append(
                    f"touch: {a} is {gap:.2f} mm from {b} (needs <= {mm_from_m(self.tol):g})"
                )
        return {
            "min_distance_mm": round(mm_from_m(float(distances[k])), 3),
            "closest_pair": list(pair),
            "palm_distance_mm": {s: round(d, 2) for s, d in palm_distance.items()},
            "touch_mm": touch,
            "meaning": {"thumb": gesture.thumb_meaning, **meaning},
        }

    def _reach_mm(self, site: str) -> float:
        """The straight distance [mm] from the MCP of the site's chain (``index_tip``: the
        index; ``thumb_pulp``: the thumb) to the site, every joint at zero (measured once
        per site: the thumb search checks many poses)."""
        if site not in self._reach:
            m = self.model
            data = mujoco.MjData(m)
            mujoco.mj_kinematics(m, data)
            anchor = data.xanchor[m.joint(f"{site.split('_')[0]}_mcp").id]
            self._reach[site] = mm_from_m(float(np.linalg.norm(data.site(site).xpos - anchor)))
        return self._reach[site]

    def _palm_distance(self, data: mujoco.MjData, site: str) -> float:
        """Distance [mm] from a site to the nearest palm collision geom."""
        point = data.site(site).xpos
        best = np.inf
        for g in self.palm_geoms:
            rot = data.geom_xmat[g].reshape(3, 3)
            local = rot.T @ (point - data.geom_xpos[g])
            size = self.model.geom_size[g]
            kind = self.model.geom_type[g]
            if kind == mujoco.mjtGeom.mjGEOM_CAPSULE:  # a described hand's palm
                axis = np.array([0.0, 0.0, np.clip(local[2], -size[1], size[1])])
                distance = max(float(np.linalg.norm(local - axis)) - size[0], 0.0)
            elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
                distance = max(float(np.linalg.norm(local)) - size[0], 0.0)
            elif kind == mujoco.mjtGeom.mjGEOM_MESH:  # a convex mesh: a palm prism
                mesh = self.model.geom_dataid[g]
                adr, n = self.model.mesh_vertadr[mesh], self.model.mesh_vertnum[mesh]
                distance = _to_convex_hull(self.model.mesh_vert[adr : adr + n], local)
            else:
                distance = float(np.linalg.norm(np.maximum(np.abs(local) - size, 0.0)))
            best = min(best, distance)
        return mm_from_m(best)

    def leaves_web_space(self, start: np.ndarray, target: np.ndarray) -> bool:
        """Whether a move from ``start`` to ``target`` takes the thumb out of the web space
        sideways: it starts below its full CMC flexion (the swing into the web space is
        about CMC flexion alone) and its CMC abduction changes. Such a move goes through
        :meth:`lifted` first."""
        flex, abd = self.model.joint("thumb_cmc_flex"), self.model.joint("thumb_cmc_abd")
        low = start[flex.qposadr[0]] < flex.range[1] - rad_from_deg(1.0)
        turns = abs(target[abd.qposadr[0]] - start[abd.qposadr[0]]) > rad_from_deg(1.0)
        return bool(low and turns)

    def lifted(self, q: np.ndarray) -> np.ndarray:
        """``q`` with the thumb's CMC flexion at its upper limit: the thumb swung in front of
        the palm, the way into and out of the web space (a sequence's ``thumb = "lifted"``)."""
        out = q.copy()
        flex = self.model.joint("thumb_cmc_flex")
        out[flex.qposadr[0]] = flex.range[1]
        return self.ik.couple(out)

    def actuator_targets(self, q: np.ndarray) -> np.ndarray:
        """The controls that command pose ``q``: each actuator's joint angle [rad]."""
        return np.array(
            [
                q[self.model.jnt_qposadr[self.model.actuator_trnid[a, 0]]]
                for a in range(self.model.nu)
            ]
        )

    def _dynamic(self, q: np.ndarray, failures: list[str]) -> dict:
        """From home, command the pose; reach it within REACH_S, hold it HOLD_S (after
        :data:`LIFT_S` lifted, when the thumb leaves the web space)."""
        m = self.model
        data = mujoco.MjData(m)
        data.qpos[:] = self.home
        data.ctrl[:] = self.home_ctrl
        mujoco.mj_forward(m, data)
        target = self.actuator_targets(q)
        joints = m.actuator_trnid[:, 0]
        adr = m.jnt_qposadr[joints]
        tol = rad_from_deg(DYNAMIC_TOL_DEG)
        lifted = None
        if self.leaves_web_space(self.home, q):
            # A home with the thumb extended in the web space: it leaves lifted (about its
            # CMC flexion alone) before it goes.
            lifted = self.actuator_targets(self.lifted(self.home))
            data.ctrl[:] = lifted
            for _ in range(round(LIFT_S / m.opt.timestep)):
                mujoco.mj_step(m, data)
        data.ctrl[:] = target
        steps = round((REACH_S + HOLD_S) / m.opt.timestep)
        settle = None
        worst_hold = 0.0
        unstable = None
        for step in range(steps):
            mujoco.mj_step(m, data)
            t = (step + 1) * m.opt.timestep
            unstable = unstable_reason(data)
            if unstable is not None:
                # MuJoCo resets a diverging simulation (and its warning counts): stop here.
                failures.append(
                    f"dynamic: the simulation went unstable at t = {t:.3f} s: {unstable}"
                )
                settle = None
                break
            error = np.abs(data.qpos[adr] - target)
            if settle is None and np.all(error <= tol):
                settle = t
            if settle is not None and not np.all(error <= tol):
                settle = None  # left the band: settling starts over
            if t > REACH_S:
                worst_hold = max(worst_hold, float(error.max()))
        warnings = int(sum(w.number for w in data.warning))
        final = deg_from_rad(np.abs(data.qpos[adr] - target))
        if unstable is None and (settle is None or settle > REACH_S):
            worst = int(np.argmax(final))
            failures.append(
                f"dynamic: {m.actuator(worst).name} ends {final[worst]:.1f} deg from its target "
                f"(needs <= {DYNAMIC_TOL_DEG:g} within {REACH_S:g} s and held {HOLD_S:g} s)"
            )
        if warnings:
            failures.append(f"dynamic: {warnings} MuJoCo warnings")
        return {
            "max_error_deg": round(deg_from_rad(worst_hold), 3),
            "settle_s": None if settle is None else round(settle, 3),
            "lifted_s": LIFT_S if lifted is not None else 0.0,
            "warnings": warnings,
            "unstable": unstable,
        }


def _to_convex_hull(vertices: np.ndarray, point: np.ndarray) -> float:
    """Distance from ``point`` to the convex hull of ``vertices`` (K, 3), 0 inside [m]: the
    nearest convex combination, by non-negative least squares with the weights' sum held to
    1 by a heavy row."""
    from scipy.optimize import nnls

    heavy = 1e3
    a = np.vstack([vertices.T, np.full(len(vertices), heavy)])
    weights, _ = nnls(a, np.append(point, heavy))
    return float(np.linalg.norm(vertices.T @ weights - point))


def gesture_keyframes(
    solver: GestureSolver, gestures: dict[str, Gesture]
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per gesture, its solved pose and the controls that hold it (qpos, ctrl) [rad]: the
    model folder's ``scene.xml`` keyframes."""
    out = {}
    for name, gesture in gestures.items():
        q = solver.pose(gesture)
        out[name] = (q, solver.actuator_targets(q))
    return out
