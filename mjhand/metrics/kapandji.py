"""The Kapandji test (design-method.md section 5a): can the thumb touch all 16 targets?

For each opposing finger (index, middle, ring, little) and each position on its palmar
surface (MCP, PIP, DIP, fingertip pad) the contact IK (:mod:`mjhand.metrics.ik`) moves the thumb and
that finger together until ``thumb_pulp`` is on ``<finger>_<position>_target``. A target
counts as reached only when a fresh ``mj_forward`` measures the pulp within ``tol`` of it and
no thumb-vs-finger or thumb-vs-palm geom pair penetrating deeper than ``eps``.

Beside it, the clinical Kapandji score (Kapandji 1986), numbered as in design-method.md:
1 radial side of the index middle phalanx, 2 radial side of the index distal phalanx,
3 index tip, 4 middle tip, 5 ring tip, 6 little tip, 7 little DIP crease, 8 little PIP
crease, 9 little MCP crease, 10 distal palmar crease. Positions 3-9 are the pad and joint
targets of the 16-target test; 1 and 2 are the sites ``index_middle_lateral_target`` and
``index_distal_lateral_target`` on the thumb side of those phalanges; 10 is the site
``palm_crease_target`` on the palmar face (the thumb moves alone). The score is the highest
position k such that positions 1..k are all reached.

The results (:class:`~mjhand.metrics.kapandji_results.KapandjiResult` and its parts) are in
:mod:`mjhand.metrics.kapandji_results`.
"""

from __future__ import annotations

import time
from pathlib import Path

import mujoco
import numpy as np

from mjhand.errors import MjhandError, check_name
from mjhand.metrics.ik import ContactIK, IKSettings
from mjhand.metrics.kapandji_results import (
    KapandjiResult,
    KapandjiSettings,
    PaperCriterion,
    TargetResult,
)
from mjhand.metrics.targets import target_point
from mjhand.names import CHAIN_BODIES, CHAIN_JOINTS, FINGERS, POSITIONS
from mjhand.spec import ThumbBase
from mjhand.units import deg_from_rad, m_from_mm, mm_from_m, rad_from_deg

CLINICAL_POSITIONS = (
    (1, "index_middle_lateral_target", "index"),
    (2, "index_distal_lateral_target", "index"),
    (3, "index_tip_target", "index"),
    (4, "middle_tip_target", "middle"),
    (5, "ring_tip_target", "ring"),
    (6, "little_tip_target", "little"),
    (7, "little_dip_target", "little"),
    (8, "little_pip_target", "little"),
    (9, "little_mcp_target", "little"),
    (10, "palm_crease_target", None),
)
"""(Kapandji position, site, finger that moves with the thumb)."""

START_FINGER_DEG = 45.0
"""The given start: the hand at ``home`` with the opposed finger flexed this much [deg]."""


def run_kapandji(
    model: mujoco.MjModel,
    *,
    settings: KapandjiSettings | None = None,
    thumb_base: ThumbBase | None = None,
    targets: list[str] | None = None,
    clinical: bool = True,
    order: list[str] | None = None,
    stop_on_failure: bool = False,
    seeded: bool = True,
    ik: ContactIK | None = None,
) -> KapandjiResult:
    """Run the 16-target test (and the clinical score) on a compiled hand model.

    Args:
        model: a model following mjhand's naming scheme (a built hand or its scene).
        settings: the tolerance, the accepted overlap and the seed (default:
            :class:`~mjhand.metrics.kapandji_results.KapandjiSettings`' own).
        thumb_base: the base the model was built on (e.g. ``spec.thumb.base``), reported
            with the result; None when unknown.
        targets: only these, as ``<finger>_<position>`` (default: all 16); a subset skips
            the clinical score.
        clinical: also run positions 1, 2 and 10 of the clinical score.
        order: try the targets in this order (each keeps its own random stream, so its
            result does not depend on the order).
        stop_on_failure: stop at the first target not reached; the result then holds only
            the targets tried (the test is failed either way).
        seeded: start each target from the nearest sampled pose (:mod:`mjhand.metrics.seeds`);
            False runs the given and random starts only, the reference solver.
        ik: a contact IK of ``model`` with these settings to reuse (its seed tables are
            built once per model); by default a new one.
    """
    all_targets = [f"{f}_{p}" for f in FINGERS for p in POSITIONS]
    for name in targets or []:
        check_name("target", name, all_targets)
    wanted = set(targets or all_targets)
    clinical = clinical and targets is None
    settings = settings or KapandjiSettings()
    solver = IKSettings(
        tol=m_from_mm(settings.tol_mm), eps=m_from_mm(settings.eps_mm), seeded=seeded
    )
    if ik is None:
        ik = ContactIK(model, solver)
    elif ik.model is not model or ik.settings != solver:
        raise MjhandError("ik: accepted only a ContactIK of this model with these settings")

    # Each target draws its random starts from its own stream (seed, target number), so a
    # target's result does not depend on which other targets run.
    def rng(number: int) -> np.random.Generator:
        return np.random.default_rng([settings.seed, number])

    home = _home(model)
    results = {}
    first = [t for t in order or [] if t in wanted]
    for name in first + [t for t in all_targets if t in wanted and t not in first]:
        finger, position = name.split("_")
        result = _solve(ik, model, home, finger, position, rng(all_targets.index(name)))
        results[f"{name}_target"] = result
        if stop_on_failure and not result.reached:
            clinical = False
            break
    clinical_results = []
    if clinical:
        for number, site, moving in CLINICAL_POSITIONS:
            if site not in results:
                results[site] = _solve(ik, model, home, moving, site, rng(100 + number))
            clinical_results.append((number, results[site]))
    done = tuple(results[f"{n}_target"] for n in all_targets if f"{n}_target" in results)
    return KapandjiResult(thumb_base, done, tuple(clinical_results), settings)


def thumb_base_of(model: mujoco.MjModel) -> ThumbBase:
    """The thumb base as a model file has it, the metacarpal body in the palm frame: for a
    model without its spec (``mjhand kapandji --model`` or ``--hand``); a model built from a
    spec has ``spec.thumb.base``."""
    body = model.body("thumb_metacarpal")
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, body.quat)
    theta = deg_from_rad(np.arctan2(rot[3], rot[0]))
    x, y, z = (round(float(v), 6) for v in mm_from_m(body.pos))
    return ThumbBase(x, y, z, round(theta, 6))


# Where a Kapandji render looks from, in the hand frame: the thumb side, below the palm.
_VIEW_DIRECTION_HAND = np.array([-0.25, 0.8, -0.55])
_VIEW_DISTANCE = 0.10  # [m]
_MARKER_RADIUS = 1.6e-3  # [m]


def render_kapandji(
    model: mujoco.MjModel,
    result: KapandjiResult,
    out_dir: str | Path,
    size: tuple[int, int] = (480, 360),
) -> list[Path]:
    """One PNG per target (``index_tip.png``, ...) looking at the contact, and a 4x4 sheet;
    with the clinical score, one per clinical position (``clinical_1.png`` ...) and their
    sheet (``clinical_sheet.png``).

    Files are written atomically; returns their paths, each sheet after its images.
    """
    from mjhand.render import Renderer, contact_sheet, write_png

    out_dir = Path(out_dir)
    paths = []
    with Renderer(model, *size) as renderer:
        images, labels = [], []
        for target in result.targets:
            images.append(_contact_image(renderer, model, target))
            paths.append(write_png(images[-1], out_dir / f"{target.finger}_{target.position}.png"))
            labels.append(f"{target.finger} {target.position}: {_verdict(target)}")
        paths.append(
            write_png(
                contact_sheet(images, labels, columns=len(POSITIONS)), out_dir / "contact_sheet.png"
            )
        )
        if result.clinical:
            images, labels = [], []
            for number, target in result.clinical:
                images.append(_contact_image(renderer, model, target))
                paths.append(write_png(images[-1], out_dir / f"clinical_{number}.png"))
                labels.append(f"clinical {number}: {_verdict(target)}")
            sheet = contact_sheet(images, labels, columns=5)
            paths.append(write_png(sheet, out_dir / "clinical_sheet.png"))
    return paths


def _verdict(target: TargetResult) -> str:
    verdict = "reached" if target.reached else "NOT reached"
    return f"{verdict}, {target.error_mm:.2f} mm, min {target.min_distance_mm:.2f} mm"


def _contact_image(renderer, model: mujoco.MjModel, target: TargetResult) -> np.ndarray:
    """The contact at ``target``'s pose, seen from the palm's side, the thumb translucent so
    that its pulp shows on the target (a red dot)."""
    from mjhand.render import look_at

    data = mujoco.MjData(model)
    data.qpos[:] = target.q
    mujoco.mj_forward(model, data)
    thumb = {model.body(b).id for b in CHAIN_BODIES["thumb"]}
    palm_rot = data.body("palm").xmat.reshape(3, 3)
    point = target_point(model, target.site).position(model, data)
    camera = look_at(point, palm_rot @ _VIEW_DIRECTION_HAND, _VIEW_DISTANCE)
    return renderer.render(data, camera, markers=[(point, _MARKER_RADIUS)], see_through=thumb)


def _home(model: mujoco.MjModel) -> np.ndarray:
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    return model.key_qpos[key].copy() if key >= 0 else model.qpos0.copy()


def _solve(
    ik: ContactIK,
    model: mujoco.MjModel,
    home: np.ndarray,
    finger: str | None,
    position: str,
    rng: np.random.Generator,
) -> TargetResult:
    site = position if position.endswith("_target") else f"{finger}_{position}_target"
    start = home.copy()
    if finger is not None:
        start[model.jnt_qposadr[model.joint(f"{finger}_mcp").id]] = rad_from_deg(START_FINGER_DEG)
    began = time.perf_counter()
    solution, check = ik.solve(site, finger, start, rng)
    seconds = time.perf_counter() - began
    q = solution.q

    def angle(joint: str) -> float:
        return round(float(deg_from_rad(q[model.jnt_qposadr[model.joint(joint).id]])), 6) + 0.0

    paper = None
    # A finger's own positions (POSITIONS) always name the finger; clinical sites do not.
    if finger is not None and position in POSITIONS:
        paper = _paper_criterion(ik, q, finger, position, check.error)
    return TargetResult(
        finger=finger or "palm",
        position=position,
        reached=check.reached(ik.settings.tol, ik.settings.eps),
        error_mm=float(mm_from_m(check.error)),
        min_distance_mm=float(mm_from_m(check.min_distance)),
        closest_pair=check.closest_pair,
        q=q,
        q_thumb_deg=(angle("thumb_cmc_abd"), angle("thumb_cmc_flex"), angle("thumb_mcp")),
        q_finger_deg=angle(f"{finger}_mcp") if finger else 0.0,
        iterations=solution.iterations,
        seconds=seconds,
        paper=paper,
        joints_deg={
            j: angle(j)
            for j in CHAIN_JOINTS["thumb"] + (CHAIN_JOINTS.get(finger, ()) if finger else ())
        },
    )


def _paper_criterion(
    ik: ContactIK,
    q: np.ndarray,
    finger: str,
    position: str,
    error: float,
) -> PaperCriterion | None:
    """The paper's sphere check at pose ``q`` (see :class:`PaperCriterion`); None when the
    thumb or the finger has no collision capsules ``<link>_collision`` to take spheres from
    (a described hand that gives its radii as numbers)."""
    model, data = ik.model, ik.scratch
    data.qpos[:] = q
    mujoco.mj_kinematics(model, data)
    thumb_center, r_t = _cap_sphere(model, data, "thumb_distal")
    if position == "tip":
        center, r_f = _cap_sphere(model, data, f"{finger}_distal")
    else:
        joint = model.joint(f"{finger}_{position}")
        center = data.xanchor[joint.id].copy()
        body = int(model.jnt_bodyid[joint.id])
        radii = [_capsule(model, b)[1] for b in (body, int(model.body_parentid[body]))]
        # At the MCP the parent is the palm (a box): the joint's width is the proximal link's.
        r_f = max((r for r in radii if r is not None), default=None)
    if r_t is None or r_f is None:
        return None
    distance = float(np.linalg.norm(thumb_center - center))
    required = r_t + r_f - ik.settings.eps
    passed = error <= ik.settings.tol and distance >= required
    return PaperCriterion(passed, float(mm_from_m(distance)), float(mm_from_m(required)))


def _capsule(model: mujoco.MjModel, body: int) -> tuple[int, float | None]:
    """(geom id, radius) of a body's collision capsule; radius None if it has none."""
    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{model.body(body).name}_collision")
    if geom < 0 or model.geom_type[geom] != mujoco.mjtGeom.mjGEOM_CAPSULE:
        return geom, None
    return geom, float(model.geom_size[geom, 0])


def _cap_sphere(
    model: mujoco.MjModel, data: mujoco.MjData, body: str
) -> tuple[np.ndarray, float | None]:
    """Centre [m] and radius [m] of the far end cap of a link's capsule (its tip sphere);
    radius None when the link has no capsule."""
    geom, radius = _capsule(model, model.body(body).id)
    if radius is None:
        return np.zeros(3), None
    axis = data.geom_xmat[geom].reshape(3, 3)[:, 2]
    # The capsule runs along its z axis from the link's origin; the far cap is the end away
    # from the body origin.
    ends = [data.geom_xpos[geom] + s * model.geom_size[geom, 1] * axis for s in (-1, 1)]
    origin = data.xpos[model.body(body).id]
    center = max(ends, key=lambda e: float(np.linalg.norm(e - origin)))
    return center, radius
