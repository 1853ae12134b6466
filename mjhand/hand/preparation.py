"""A described hand compiled under mjhand's names: :func:`prepare`, :class:`PreparedHand`.

:func:`prepare` turns a description into a compiled ``MjModel`` that follows mjhand's names:
the mapped joints, bodies and per-link collision geoms are renamed (every reference to them
follows), a body ``palm`` carrying the hand frame is added when the palm body has another
name, the collision bits and exclusions are set, the 1:1 couplings added as joint
equalities, a ``home`` keyframe holds the fixed joints, and the targets are placed by the
rules mjhand's own hands follow (:mod:`mjhand.hand.sites`).

The steps: the source's model (:mod:`mjhand.hand.source`), renamed
(:mod:`mjhand.hand.renaming`), its frame and targets placed (:mod:`mjhand.hand.sites`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from mjhand.errors import HandError
from mjhand.hand.description import HandDescription, resolve
from mjhand.hand.renaming import check_names, name_map, own_palm_frame, rename
from mjhand.hand.sites import add_palm_crease, add_targets, hand_frame
from mjhand.hand.source import compile_spec, load_mjspec
from mjhand.metrics.targets import link_radius
from mjhand.model.compiled import joint_couplings
from mjhand.names import CHAIN_JOINTS, FINGER_JOINTS, FINGERS
from mjhand.units import deg_from_rad, m_from_mm, mm_from_m, rad_from_deg

_SKIN = [0.86, 0.7, 0.6, 1.0]


@dataclass
class PreparedHand:
    """A described hand compiled with mjhand's names; see :func:`prepare`."""

    description: HandDescription
    model: mujoco.MjModel
    renamed: dict[str, str] = field(default_factory=dict)
    """source name -> mjhand name, for joints and bodies."""
    spec: mujoco.MjSpec | None = field(default=None, repr=False, compare=False)
    """The spec ``model`` was compiled from, for scenes that put the hand in a world (the
    grasp arena, :mod:`mjhand.grasp.described`); copy it before changing it."""

    @property
    def name(self) -> str:
        return self.description.name

    def home(self) -> np.ndarray:
        return self.model.key_qpos[self.model.key("home").id].copy()

    def sizes_mm(self) -> dict[str, float]:
        """Hand length (wrist to the extended middle fingertip, along the hand's x axis) and
        breadth (across the MCPs, the index and little proximal radii included) [mm]."""
        model = self.model
        data = mujoco.MjData(model)
        q = self.home()
        for f in FINGERS:
            for j in FINGER_JOINTS:
                joint = model.joint(f"{f}_{j}")
                q[joint.qposadr[0]] = np.clip(0.0, *model.jnt_range[joint.id])
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        rot, origin = data.body("palm").xmat.reshape(3, 3), data.body("palm").xpos

        def local(point):
            return (point - origin) @ rot

        tip = local(data.site("middle_tip").xpos)
        index = local(data.xanchor[model.joint("index_mcp").id])
        little = local(data.xanchor[model.joint("little_mcp").id])
        r_index = link_radius(model, model.body("index_proximal").id)
        r_little = link_radius(model, model.body("little_proximal").id)
        breadth = abs(index[1] - little[1]) + r_index + r_little
        return {"length_mm": float(mm_from_m(tip[0])), "breadth_mm": float(mm_from_m(breadth))}


def prepare(description: HandDescription) -> PreparedHand:
    """Compile the described hand with mjhand's names, targets and the fixed joints."""
    d = description
    spec = load_mjspec(d)
    where = f"hand description {d.source}"
    renames = name_map(d)
    check_names(spec, d, where)
    rename(spec, renames, where)
    if d.collision_geoms is not None:
        wanted = {renames["geom"].get(g, g) for g in d.collision_geoms}
        for geom in spec.geoms:
            on = geom.name in wanted
            geom.contype, geom.conaffinity = int(on), int(on)
            if on:
                # Renders show what the tests check: the collision geoms, skin-coloured.
                geom.group, geom.material, geom.rgba = 2, "", _SKIN
            elif geom.parent.name == "world":
                geom.material, geom.rgba = "", [0.0, 0.0, 0.0, 0.0]
    for e in d.exclusions:
        a, b = (renames["body"].get(n, n) for n in e.bodies)
        spec.add_exclude(bodyname1=a, bodyname2=b)
    for chain in (*d.fingers.values(), d.thumb):
        for k, body in enumerate(chain.bodies):
            name = renames["body"][body]
            if chain.radius_mm is not None:
                spec.add_numeric(name=f"{name}_radius", data=[m_from_mm(chain.radius_mm[k])])
            if chain.palmar is not None:
                spec.add_numeric(name=f"{name}_palmar", data=list(chain.palmar[k]))
    model = compile_spec(spec, where)
    for tendon in d.coupling_tendons:
        _hold_tendon(spec, model, d, tendon, where)
    if d.coupling_tendons:
        model = compile_spec(spec, where)
    if d.motion == "coupled":
        have = {(f, ld) for f, ld, _ in joint_couplings(model)}
        for finger in FINGERS:
            mcp = model.joint(f"{finger}_mcp")
            for j in FINGER_JOINTS[1:]:
                follower = model.joint(f"{finger}_{j}")
                if (follower.qposadr[0], mcp.qposadr[0]) not in have:
                    spec.add_equality(
                        type=mujoco.mjtEq.mjEQ_JOINT,
                        name1=follower.name,
                        name2=mcp.name,
                        data=[0, 1, 0, 0, 0] + [0] * 7,
                    )
        model = compile_spec(spec, where)
    home = _home(model, d, renames)
    if not _has_palm(model, d):
        frame = hand_frame(model, home, d, renames)
        spec.body(renames["body"].get(d.palm, d.palm)).add_body(
            name="palm", pos=frame[0], quat=frame[1]
        )
        model = compile_spec(spec, where)
    add_targets(spec, model, d, home)
    key = spec.key("home") if "home" in [k.name for k in spec.keys] else None
    if key is None:
        spec.add_key(name="home", qpos=home)
    else:
        key.qpos = home
    model = compile_spec(spec, where)
    palm = model.body("palm").id
    data = mujoco.MjData(model)
    data.qpos[:] = home
    mujoco.mj_kinematics(model, data)
    add_palm_crease(spec, model, data, palm, _held_bodies(model, d, renames))
    model = compile_spec(spec, where)
    if d.collision_geoms is not None:
        model.tendon_rgba[:, 3] = 0.0  # muscle paths hide the contacts in renders
    renamed = {**renames["joint"], **renames["body"]}
    return PreparedHand(d, model, {k: v for k, v in renamed.items() if k != v}, spec)


def prepared(name_or_path: str | Path) -> PreparedHand:
    """:func:`mjhand.hand.description.resolve` then :func:`prepare`."""
    return prepare(resolve(name_or_path))


def _home(model: mujoco.MjModel, d: HandDescription, renames) -> np.ndarray:
    """The model's ``home`` (or qpos0), the fixed joints at their values, couplings applied,
    every hinge inside its range."""
    key = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
    q = model.key_qpos[key].copy() if key >= 0 else model.qpos0.copy()
    for joint, value in d.fixed.items():
        j = model.joint(joint)
        lo, hi = model.jnt_range[j.id]
        v = float(rad_from_deg(value))
        if model.jnt_limited[j.id] and not lo - 1e-9 <= v <= hi + 1e-9:
            raise HandError(
                f"hand description {d.source}: fixed.{joint} = {value:g}: out of the joint's "
                f"range; accepted: {deg_from_rad(lo):.4g} .. {deg_from_rad(hi):.4g} deg"
            )
        q[j.qposadr[0]] = v
    for j in range(model.njnt):
        if model.jnt_type[j] == int(mujoco.mjtJoint.mjJNT_HINGE) and model.jnt_limited[j]:
            adr = model.jnt_qposadr[j]
            q[adr] = np.clip(q[adr], *model.jnt_range[j])
    for follower, leader, ratio in joint_couplings(model):
        q[follower] = ratio * q[leader]
    return q


def _held_bodies(model: mujoco.MjModel, d: HandDescription, renames) -> frozenset[int]:
    """The bodies between the palm and each finger's proximal link (knuckles, metacarpals):
    their joints are all held fixed (:func:`mjhand.hand.renaming.check_names`)."""
    palm = model.body(renames["body"].get(d.palm, d.palm)).id
    held = set()
    for finger in FINGERS:
        b = int(model.body_parentid[model.body(f"{finger}_proximal").id])
        while b not in (palm, 0):
            held.add(b)
            b = int(model.body_parentid[b])
    return frozenset(held)


def _has_palm(model: mujoco.MjModel, d: HandDescription) -> bool:
    if own_palm_frame(d):
        return True
    if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "palm") >= 0:
        raise HandError(
            f"hand description {d.source}: palm.body = {d.palm!r}, but the model has another "
            "body named 'palm'; mjhand needs that name for the hand frame"
        )
    return False


def _hold_tendon(spec, model, d: HandDescription, name: str, where: str) -> None:
    """A coupling tendon of the model (a fixed tendon over two joints of one chain, limited
    to a narrow range about zero length) held at zero length by a tendon equality, so that
    its follower joint follows its leader as :func:`mjhand.model.compiled.joint_couplings`
    reads it; the model's own range holds it only loosely."""
    t = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, name)
    path = f"{where}: couplings.tendons: {name!r}"
    if t < 0:
        raise HandError(f"{path}: the model has no tendon of that name")
    adr, num = model.tendon_adr[t], model.tendon_num[t]
    kinds = set(model.wrap_type[adr : adr + num].tolist())
    coefs = model.wrap_prm[adr : adr + num]
    if num != 2 or kinds != {int(mujoco.mjtWrap.mjWRAP_JOINT)} or coefs[0] * coefs[1] >= 0:
        raise HandError(
            f"{path}: accepted: a fixed tendon over two joints with coefficients of opposite "
            "signs (one joint follows the other)"
        )
    joints = {model.joint(int(j)).name for j in model.wrap_objid[adr : adr + num]}
    chains = [f for f in (*FINGERS, "thumb") if joints <= set(CHAIN_JOINTS[f])]
    if not chains:
        raise HandError(
            f"{path} couples {', '.join(sorted(joints))}; accepted: two joints of one chain"
        )
    lo, hi = model.tendon_range[t] if model.tendon_limited[t] else (0.0, 0.0)
    if abs(lo + hi) > 1e-12:
        raise HandError(
            f"{path}: its range {lo:g} .. {hi:g} is not centred on zero length; accepted: a "
            "coupling tendon whose range is centred on the joints' zero"
        )
    spec.add_equality(
        type=mujoco.mjtEq.mjEQ_TENDON,
        name1=name,
        data=[0, 0, 0, 0, 0] + [0] * 7,
        name=f"{name}_held",
    )
